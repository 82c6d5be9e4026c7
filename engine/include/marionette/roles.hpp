#pragma once
// The body parts a motion is described by (feet, hands, head, trunk), found on a robot. Motion
// reuse (BVH import, retargeting) asks robotRoles and nothing else, so that the lookup can be
// replaced by the robot setup's without touching its callers.

#include "marionette/model.hpp"

#include <string>
#include <vector>

namespace marionette {

struct RobotRoles {
    int leftFoot = -1, rightFoot = -1; // the soles (links whose frame lies on the ground plane)
    int leftHand = -1, rightHand = -1;
    int head = -1;
    int trunk = -1; // the link the legs and arms hang from (torso), else the root

    bool hasFeet() const { return leftFoot >= 0 && rightFoot >= 0; }
    bool hasHands() const { return leftHand >= 0 && rightHand >= 0; }
    bool isHumanoid() const { return hasFeet() && hasHands(); }
};

// Roles by link names: l_/left_/_l and r_/right_/_r sides; "sole" before "foot" before "ankle",
// "hand" before "wrist" before "gripper"; "head"; "torso", "trunk", "chest" or the root.
RobotRoles robotRoles(const Model& model);

// The robot's proportions at its zero pose (clamped into the limits), m: the height of the hips
// (the first links below the feet's common ancestor) above the soles, averaged over both legs,
// and an arm's reach (the segments below the shoulder, summed), averaged over both arms.
// 0 when the roles are missing.
double legLength(const Model& model, const RobotRoles& roles);
double armReach(const Model& model, const RobotRoles& roles);

// Links from the root to `link`, both included.
std::vector<int> pathFromRoot(const Model& model, int link);

} // namespace marionette
