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

// The robot's proportions, m: the height of the hips (the first links below the feet's common
// ancestor) above the soles at the zero pose (clamped into the limits), averaged over both legs,
// and an arm's reach (from the shoulder to the hand, the arm as straight as its limits allow),
// averaged over both arms. 0 when the roles are missing.
double legLength(const Model& model, const BodyRoles& roles);
double armReach(const Model& model, const BodyRoles& roles);

// The shoulder of a hand's arm: the first link on the way from what both arms hang from to the
// hand (`hand` is roles.leftHand or roles.rightHand), -1 without both hands.
int shoulderOf(const Model& model, const BodyRoles& roles, int hand);

// Links from the root to `link`, both included.
std::vector<int> pathFromRoot(const Model& model, int link);

// A source joint's counterpart on another humanoid, and how its values carry over.
struct JointMatch {
    int dof = -1;       // the target's degree of freedom, -1 when none corresponds
    double sign = 1.0;  // -1 where the target turns the other way about the same axis
    bool byName = false; // matched by name (else by limb, axis and order)
};

// The joints of two humanoids that move the body the same way. Each joint's axis is seen in its
// robot's left sole frame at the zero pose (forward, left, up on every humanoid) and classed as
// roll, pitch or yaw when it lies within 30° of x, y or z; its limb is the set of roles (feet,
// hands, head) it moves. A source joint matches the target joint of the same name when their axes
// share a class, else the target joint of the same limb and class at the same place in the chain
// (the second pitch joint of the left leg is the knee on both); the sign says whether the axes
// point the same way. One entry per source degree of freedom.
std::vector<JointMatch> matchJoints(const Model& source, const BodyRoles& sourceRoles, const Model& target, const BodyRoles& targetRoles);

} // namespace marionette
