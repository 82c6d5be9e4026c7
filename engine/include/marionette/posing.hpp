#pragma once
// Posing helpers: mirroring a pose left ↔ right.
//
// The mirror is the reflection y → −y of the root link's frame (the sagittal plane of a robot
// that faces +x with z up). A joint's partner is found from its name (l_/r_, _l/_r, left/right,
// Left/Right, L/R before a capital), and the value is carried over with the sign that makes the
// partner move as the mirror image: for revolute joints +1 when the partner's axis is −M·axis
// (M the reflection), −1 when it is +M·axis; a joint on the plane partners itself.

#include "marionette/model.hpp"

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace marionette {

struct MirrorMap {
    std::vector<int> partner; // per degree of freedom: the partner's degree of freedom
    std::vector<double> sign; // per degree of freedom: partner value = sign · this value
};

// The name with its side swapped (l_hip → r_hip, LeftArm → RightArm, LShoulder → RShoulder),
// or the name itself when it names no side.
std::string mirroredName(std::string_view name);

// Pairs of joints found by name; a joint without a partner pairs with itself.
MirrorMap detectMirrorMap(const Model& model);
// The map from explicit pairs of joint names (an edited mapping); unknown names are ignored.
MirrorMap mirrorMapFromPairs(const Model& model, const std::vector<std::pair<std::string, std::string>>& pairs);
// The named pairs of a map (each pair once, self pairs left out), for showing and editing.
std::vector<std::pair<std::string, std::string>> mirrorPairs(const Model& model, const MirrorMap& map);

// The mirror image of pose q (rad or m per degree of freedom), clamped into the URDF limits.
Eigen::VectorXd mirrorPose(const Model& model, const MirrorMap& map, const Eigen::VectorXd& q);

} // namespace marionette
