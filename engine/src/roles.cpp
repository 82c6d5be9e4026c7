// The body roles of motion reuse, from the robot setup's.

#include "marionette/roles.hpp"

#include "marionette/kinematics.hpp"
#include "marionette/project.hpp"
#include "marionette/setup.hpp"
#include "marionette/srdf.hpp"

#include <algorithm>

namespace marionette {

namespace {

// the segments from the shoulder down to the hand, summed
double robotArmLength(const Model& model, const KinematicsData& data, const BodyRoles& roles, int hand)
{
    double length = 0.0;
    for (int link = hand, shoulder = shoulderOf(model, roles, hand); shoulder >= 0 && link != shoulder; link = model.links[link].parentLink)
        length += data.linkInParent[link].translation().norm();
    return length;
}

// height of the hip (the first link below the feet's common ancestor) above the sole
double robotLegLength(const Model& model, const KinematicsData& data, int sole, int otherSole)
{
    const int common = model.commonAncestor(sole, otherSole);
    const std::vector<int> path = pathFromRoot(model, sole);
    for (const int link : path)
        if (link != common && model.isAncestorOrSelf(common, link) && link != sole)
            return relativeTransform(model, data, sole, link).translation().z();
    return relativeTransform(model, data, sole, common).translation().z();
}

} // namespace

BodyRoles bodyRoles(const Model& model, const RobotRoles& roles)
{
    BodyRoles body;
    auto footLink = [&](int index) { return index >= 0 && index < int(roles.feet.size()) ? roles.feet[index].link : -1; };
    body.leftFoot = footLink(roles.leftFoot);
    body.rightFoot = footLink(roles.rightFoot);
    body.leftHand = roles.leftHand;
    body.rightHand = roles.rightHand;
    body.head = roles.head;
    // the hands are seen from what both arms hang from: a chest moves them, as it does a person's
    if (body.hasHands())
        body.trunk = model.commonAncestor(body.leftHand, body.rightHand);
    else
        body.trunk = roles.trunk;
    if (body.trunk < 0)
        body.trunk = 0;
    return body;
}

BodyRoles bodyRoles(const Model& model, const Srdf* srdf)
{
    RobotRoles roles = detectRoles(model);
    if (srdf)
        applySrdfRoles(model, *srdf, roles);
    return bodyRoles(model, roles);
}

BodyRoles bodyRoles(const Model& model, const Project& project)
{
    if (auto saved = projectRoles(model, project))
        return bodyRoles(model, saved.value());
    return bodyRoles(model);
}

double legLength(const Model& model, const BodyRoles& roles)
{
    if (!roles.hasFeet())
        return 0.0;
    KinematicsData data(model);
    forwardKinematics(model, data, model.clamp(Eigen::VectorXd::Zero(model.dofCount())));
    return 0.5 * (robotLegLength(model, data, roles.leftFoot, roles.rightFoot) + robotLegLength(model, data, roles.rightFoot, roles.leftFoot));
}

double armReach(const Model& model, const BodyRoles& roles)
{
    if (!roles.hasHands())
        return 0.0;
    KinematicsData data(model);
    forwardKinematics(model, data, model.clamp(Eigen::VectorXd::Zero(model.dofCount())));
    return 0.5 * (robotArmLength(model, data, roles, roles.leftHand) + robotArmLength(model, data, roles, roles.rightHand));
}

int shoulderOf(const Model& model, const BodyRoles& roles, int hand)
{
    if (!roles.hasHands())
        return -1;
    const int common = model.commonAncestor(roles.leftHand, roles.rightHand);
    for (const int link : pathFromRoot(model, hand))
        if (!model.isAncestorOrSelf(link, common) && model.isAncestorOrSelf(common, link))
            return link;
    return -1;
}

std::vector<int> pathFromRoot(const Model& model, int link)
{
    std::vector<int> path;
    for (int l = link; l >= 0; l = model.links[l].parentLink)
        path.push_back(l);
    std::reverse(path.begin(), path.end());
    return path;
}

} // namespace marionette
