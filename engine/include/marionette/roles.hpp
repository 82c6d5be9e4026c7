#pragma once
// The body parts a motion is described by (feet, hands, head, trunk), for motion reuse (BVH import,
// retargeting). They are the robot setup's roles (setup.hpp: detectRoles, with an SRDF's roles or a
// project's saved ones winning), so that a motion is carried over by the same feet and hands the
// editor pins and drags.

#include "marionette/model.hpp"

#include <string>
#include <vector>

namespace marionette {

struct Project;
struct RobotRoles;
struct Srdf;

struct BodyRoles {
    int leftFoot = -1, rightFoot = -1; // the soles (links whose frame lies on the ground plane)
    int leftHand = -1, rightHand = -1;
    int head = -1;
    int trunk = -1; // the link both arms hang from (a torso or chest), else the setup's trunk, else the root

    bool hasFeet() const { return leftFoot >= 0 && rightFoot >= 0; }
    bool hasHands() const { return leftHand >= 0 && rightHand >= 0; }
    bool isHumanoid() const { return hasFeet() && hasHands(); }
};

// The body roles of a setup's roles.
BodyRoles bodyRoles(const Model& model, const RobotRoles& roles);
// The roles the robot setup finds (an SRDF's winning when given).
BodyRoles bodyRoles(const Model& model, const Srdf* srdf = nullptr);
// A project's saved roles (its robot setup, as the user left it), else the ones the setup finds.
BodyRoles bodyRoles(const Model& model, const Project& project);

// The robot's proportions at its zero pose (clamped into the limits), m: the height of the hips
// (the first links below the feet's common ancestor) above the soles, averaged over both legs,
// and an arm's reach (the segments below the shoulder, summed), averaged over both arms.
// 0 when the roles are missing.
double legLength(const Model& model, const BodyRoles& roles);
double armReach(const Model& model, const BodyRoles& roles);

// The shoulder of a hand's arm: the first link on the way from what both arms hang from to the
// hand (`hand` is roles.leftHand or roles.rightHand), -1 without both hands.
int shoulderOf(const Model& model, const BodyRoles& roles, int hand);

// Links from the root to `link`, both included.
std::vector<int> pathFromRoot(const Model& model, int link);

} // namespace marionette
