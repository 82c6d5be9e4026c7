#include "marionette/posing.hpp"

#include "marionette/kinematics.hpp"

#include <array>
#include <cctype>
#include <cmath>

namespace marionette {

namespace {

bool startsWith(std::string_view text, std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; }
bool endsWith(std::string_view text, std::string_view suffix)
{
    return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

// Replaces the first occurrence of `from` by `to`; false when there is none.
bool replaceOnce(std::string& text, std::string_view from, std::string_view to)
{
    const auto at = text.find(from);
    if (at == std::string::npos)
        return false;
    text.replace(at, from.size(), to);
    return true;
}

// Joint axes at the zero pose in the root frame (the mirror acts there).
std::vector<Eigen::Vector3d> axesAtZero(const Model& model)
{
    KinematicsData data(model);
    forwardKinematics(model, data, Eigen::VectorXd::Zero(model.dofCount()));
    std::vector<Eigen::Vector3d> axes(model.dofCount());
    for (int d = 0; d < model.dofCount(); ++d) {
        const Joint& joint = model.joints[model.dofJoints[d]];
        axes[d] = data.linkInRoot[joint.childLink].linear() * joint.axis;
    }
    return axes;
}

double mirrorSign(const Model& model, const std::vector<Eigen::Vector3d>& axes, int a, int b)
{
    const Eigen::Vector3d reflected(axes[a].x(), -axes[a].y(), axes[a].z()); // M·axis
    const bool prismatic = model.joints[model.dofJoints[a]].type == JointType::Prismatic;
    // a rotation about w mirrors into a rotation about −M·w; a translation along d into M·d
    const double alignment = axes[b].dot(prismatic ? reflected : Eigen::Vector3d(-reflected));
    return alignment < 0.0 ? -1.0 : 1.0;
}

} // namespace

std::string mirroredName(std::string_view view)
{
    std::string name(view);
    // prefixes and suffixes first: l_hip, r_hip; hip_l, hip_r; L_hip, R_hip
    static const std::array<std::pair<std::string_view, std::string_view>, 4> prefixes{{{"l_", "r_"}, {"r_", "l_"}, {"L_", "R_"}, {"R_", "L_"}}};
    for (const auto& [from, to] : prefixes)
        if (startsWith(name, from))
            return std::string(to) + name.substr(from.size());
    static const std::array<std::pair<std::string_view, std::string_view>, 4> suffixes{{{"_l", "_r"}, {"_r", "_l"}, {"_L", "_R"}, {"_R", "_L"}}};
    for (const auto& [from, to] : suffixes)
        if (endsWith(name, from))
            return name.substr(0, name.size() - from.size()) + std::string(to);
    // whole words anywhere: left/right in three cases, and _l_/_r_ inside a name
    static const std::array<std::pair<std::string_view, std::string_view>, 10> words{{{"left", "right"},
                                                                                       {"right", "left"},
                                                                                       {"Left", "Right"},
                                                                                       {"Right", "Left"},
                                                                                       {"LEFT", "RIGHT"},
                                                                                       {"RIGHT", "LEFT"},
                                                                                       {"_l_", "_r_"},
                                                                                       {"_r_", "_l_"},
                                                                                       {"_L_", "_R_"},
                                                                                       {"_R_", "_L_"}}};
    for (const auto& [from, to] : words) {
        std::string candidate = name;
        if (replaceOnce(candidate, from, to))
            return candidate;
    }
    // LShoulder / RShoulder
    if (name.size() > 1 && (name[0] == 'L' || name[0] == 'R') && std::isupper(static_cast<unsigned char>(name[1])))
        return std::string(1, name[0] == 'L' ? 'R' : 'L') + name.substr(1);
    return name;
}

MirrorMap detectMirrorMap(const Model& model)
{
    std::vector<std::pair<std::string, std::string>> pairs;
    for (int d = 0; d < model.dofCount(); ++d) {
        const std::string& name = model.joints[model.dofJoints[d]].name;
        pairs.emplace_back(name, mirroredName(name));
    }
    return mirrorMapFromPairs(model, pairs);
}

MirrorMap mirrorMapFromPairs(const Model& model, const std::vector<std::pair<std::string, std::string>>& pairs)
{
    const int n = model.dofCount();
    MirrorMap map;
    map.partner.resize(n);
    for (int d = 0; d < n; ++d)
        map.partner[d] = d;
    for (const auto& [first, second] : pairs) {
        const int a = model.findDof(first);
        const int b = model.findDof(second);
        if (a < 0 || b < 0)
            continue;
        map.partner[a] = b;
        map.partner[b] = a;
    }
    const auto axes = axesAtZero(model);
    map.sign.resize(n);
    for (int d = 0; d < n; ++d)
        map.sign[d] = mirrorSign(model, axes, d, map.partner[d]);
    return map;
}

std::vector<std::pair<std::string, std::string>> mirrorPairs(const Model& model, const MirrorMap& map)
{
    std::vector<std::pair<std::string, std::string>> pairs;
    for (int d = 0; d < model.dofCount(); ++d)
        if (map.partner[d] > d)
            pairs.emplace_back(model.joints[model.dofJoints[d]].name, model.joints[model.dofJoints[map.partner[d]]].name);
    return pairs;
}

Eigen::VectorXd mirrorPose(const Model& model, const MirrorMap& map, const Eigen::VectorXd& q)
{
    Eigen::VectorXd mirrored = q;
    for (int d = 0; d < model.dofCount(); ++d)
        mirrored[map.partner[d]] = map.sign[d] * q[d];
    return model.clamp(mirrored);
}

} // namespace marionette
