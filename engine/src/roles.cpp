// The body roles of motion reuse, from the robot setup's.

#include "marionette/roles.hpp"

#include "marionette/kinematics.hpp"
#include "marionette/project.hpp"
#include "marionette/setup.hpp"
#include "marionette/srdf.hpp"

#include <algorithm>
#include <cmath>

namespace marionette {

namespace {

// The distance from the shoulder to the hand with the arm as straight as its limits let it be:
// the joints below the shoulder raised one at a time, each to the value on a grid of its range
// that takes the hand furthest, for a few sweeps. Summing the segments instead counts the
// sideways offsets of an arm like iCub's, 15 mm (5 %) more than it reaches.
double robotArmLength(const Model& model, const BodyRoles& roles, int hand)
{
    const int shoulder = shoulderOf(model, roles, hand);
    if (shoulder < 0)
        return 0.0;
    std::vector<int> dofs;
    for (int link = hand; link != shoulder && link >= 0; link = model.links[link].parentLink)
        if (const int joint = model.links[link].parentJoint; joint >= 0)
            if (const int dof = model.findDof(model.joints[joint].name); dof >= 0)
                dofs.push_back(dof);
    KinematicsData data(model);
    Eigen::VectorXd q = model.clamp(Eigen::VectorXd::Zero(model.dofCount())), trial = q;
    auto reach = [&](const Eigen::VectorXd& config) {
        forwardKinematics(model, data, config);
        return (data.linkInRoot[hand].translation() - data.linkInRoot[shoulder].translation()).norm();
    };
    double best = reach(q);
    constexpr int kSweeps = 4, kSteps = 64;
    for (int sweep = 0; sweep < kSweeps; ++sweep)
        for (const int dof : dofs) {
            const JointLimits& limits = model.joints[model.dofJoints[dof]].limits;
            const double lower = std::max(limits.lower, -M_PI), upper = std::min(limits.upper, M_PI);
            for (int i = 0; i <= kSteps; ++i) {
                trial = q;
                trial[dof] = lower + (upper - lower) * i / kSteps;
                if (const double distance = reach(trial); distance > best) {
                    best = distance;
                    q = trial;
                }
            }
        }
    return best;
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
    return 0.5 * (robotArmLength(model, roles, roles.leftHand) + robotArmLength(model, roles, roles.rightHand));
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

namespace {

// A joint as matchJoints compares it: its axis class (0 roll, 1 pitch, 2 yaw, -1 oblique) and
// direction, its limb (a bit per role it moves) and its place among the limb's joints of its class
struct JointPlace {
    int axisClass = -1;
    double direction = 1.0;
    unsigned limb = 0;
    int ordinal = 0;
};

std::vector<JointPlace> jointPlaces(const Model& model, const BodyRoles& roles)
{
    const int dofs = model.dofCount();
    std::vector<JointPlace> places(dofs);
    KinematicsData data(model);
    forwardKinematics(model, data, model.clamp(Eigen::VectorXd::Zero(dofs)));
    const Eigen::Matrix3d sole = data.linkInRoot[roles.leftFoot].linear();
    const int ends[] = {roles.leftFoot, roles.rightFoot, roles.leftHand, roles.rightHand, roles.head};
    for (int d = 0; d < dofs; ++d) {
        const Joint& joint = model.joints[model.dofJoints[d]];
        JointPlace& place = places[d];
        const Eigen::Vector3d axis = (sole.transpose() * data.linkInRoot[joint.childLink].linear() * joint.axis).normalized();
        Eigen::Index largest = 0;
        const double component = axis.cwiseAbs().maxCoeff(&largest);
        if (component >= std::cos(M_PI / 6.0)) {
            place.axisClass = int(largest);
            place.direction = axis[largest] > 0.0 ? 1.0 : -1.0;
        }
        for (int r = 0; r < 5; ++r)
            if (ends[r] >= 0 && model.isAncestorOrSelf(joint.childLink, ends[r]))
                place.limb |= 1u << r;
    }
    // the place in the chain: joints of the same limb and class nearer the root come first
    for (int d = 0; d < dofs; ++d)
        for (int other = 0; other < dofs; ++other)
            if (other != d && places[other].limb == places[d].limb && places[other].axisClass == places[d].axisClass &&
                model.isAncestorOrSelf(model.joints[model.dofJoints[other]].childLink, model.joints[model.dofJoints[d]].childLink))
                ++places[d].ordinal;
    return places;
}

} // namespace

std::vector<JointMatch> matchJoints(const Model& source, const BodyRoles& sourceRoles, const Model& target, const BodyRoles& targetRoles)
{
    std::vector<JointMatch> matches(source.dofCount());
    if (sourceRoles.leftFoot < 0 || targetRoles.leftFoot < 0)
        return matches;
    const std::vector<JointPlace> from = jointPlaces(source, sourceRoles), to = jointPlaces(target, targetRoles);
    std::vector<bool> taken(target.dofCount(), false);
    // by name first, then by place, each target joint once
    for (const bool byName : {true, false})
        for (int d = 0; d < source.dofCount(); ++d) {
            const JointPlace& a = from[d];
            if (a.axisClass < 0 || matches[d].dof >= 0 || (!byName && a.limb == 0))
                continue;
            const int named = byName ? target.findDof(source.joints[source.dofJoints[d]].name) : -1;
            for (int t = 0; t < target.dofCount(); ++t) {
                const bool candidate = byName ? t == named : to[t].limb == a.limb && to[t].ordinal == a.ordinal;
                if (candidate && !taken[t] && to[t].axisClass == a.axisClass) {
                    matches[d] = {t, a.direction * to[t].direction, byName};
                    taken[t] = true;
                    break;
                }
            }
        }
    return matches;
}

} // namespace marionette
