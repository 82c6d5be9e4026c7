// Robot roles by link names.

#include "marionette/roles.hpp"

#include "marionette/kinematics.hpp"

#include <algorithm>
#include <cctype>

namespace marionette {

namespace {

std::string lowercase(const std::string& text)
{
    std::string out = text;
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return out;
}

enum class Side { None, Left, Right };

Side sideOf(const std::string& name)
{
    const std::string n = lowercase(name);
    auto starts = [&](const char* prefix) { return n.rfind(prefix, 0) == 0; };
    auto ends = [&](const char* suffix) {
        const std::string s = suffix;
        return n.size() > s.size() && n.compare(n.size() - s.size(), s.size(), s) == 0;
    };
    if (starts("l_") || starts("left") || ends("_l") || ends("_left"))
        return Side::Left;
    if (starts("r_") || starts("right") || ends("_r") || ends("_right"))
        return Side::Right;
    return Side::None;
}

// the first link whose name (without its side) is one of `words`, in the order of `words`
int findPart(const Model& model, Side side, const std::vector<std::string>& words)
{
    for (const std::string& word : words)
        for (int l = 0; l < model.linkCount(); ++l) {
            const std::string name = lowercase(model.links[l].name);
            if (sideOf(name) != side)
                continue;
            std::string bare = name;
            for (const char* affix : {"l_", "r_", "left_", "right_", "left", "right"})
                if (bare.rfind(affix, 0) == 0) {
                    bare = bare.substr(std::string(affix).size());
                    break;
                }
            for (const char* affix : {"_l", "_r", "_left", "_right"}) {
                const std::string s = affix;
                if (bare.size() > s.size() && bare.compare(bare.size() - s.size(), s.size(), s) == 0) {
                    bare = bare.substr(0, bare.size() - s.size());
                    break;
                }
            }
            if (bare == word)
                return l;
        }
    return -1;
}

double robotArmLength(const Model& model, const KinematicsData& data, int hand, int otherHand)
{
    const int common = model.commonAncestor(hand, otherHand);
    const std::vector<int> path = pathFromRoot(model, hand);
    double length = 0.0;
    bool belowShoulder = false;
    for (std::size_t k = 0; k < path.size(); ++k) {
        if (!model.isAncestorOrSelf(path[k], common) && model.isAncestorOrSelf(common, path[k])) {
            if (belowShoulder)
                length += data.linkInParent[path[k]].translation().norm();
            belowShoulder = true;
        }
    }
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

RobotRoles robotRoles(const Model& model)
{
    RobotRoles roles;
    const std::vector<std::string> feet = {"sole", "foot", "ankle"};
    const std::vector<std::string> hands = {"hand", "wrist", "gripper", "palm"};
    roles.leftFoot = findPart(model, Side::Left, feet);
    roles.rightFoot = findPart(model, Side::Right, feet);
    roles.leftHand = findPart(model, Side::Left, hands);
    roles.rightHand = findPart(model, Side::Right, hands);
    roles.head = findPart(model, Side::None, {"head"});
    roles.trunk = findPart(model, Side::None, {"torso", "trunk", "chest", "base_link"});
    if (roles.trunk < 0)
        roles.trunk = 0;
    return roles;
}

double legLength(const Model& model, const RobotRoles& roles)
{
    if (!roles.hasFeet())
        return 0.0;
    KinematicsData data(model);
    forwardKinematics(model, data, model.clamp(Eigen::VectorXd::Zero(model.dofCount())));
    return 0.5 * (robotLegLength(model, data, roles.leftFoot, roles.rightFoot) + robotLegLength(model, data, roles.rightFoot, roles.leftFoot));
}

double armReach(const Model& model, const RobotRoles& roles)
{
    if (!roles.hasHands())
        return 0.0;
    KinematicsData data(model);
    forwardKinematics(model, data, model.clamp(Eigen::VectorXd::Zero(model.dofCount())));
    return 0.5 * (robotArmLength(model, data, roles.leftHand, roles.rightHand) + robotArmLength(model, data, roles.rightHand, roles.leftHand));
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
