#pragma once
// MoveIt SRDF (semantic robot description): planning groups, end effectors, named poses and the
// link pairs whose collisions are disabled. Read beside a URDF (ROBOT.srdf) or given explicitly.

#include "marionette/model.hpp"
#include "marionette/result.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace marionette {

struct RobotRoles;

struct Srdf {
    struct Group {
        std::string name;
        std::vector<std::string> links;
        std::vector<std::string> joints;
        std::vector<std::pair<std::string, std::string>> chains; // base link → tip link
        std::vector<std::string> subgroups;
    };
    struct EndEffector {
        std::string name;
        std::string parentLink;
        std::string group;       // the group of the effector itself (e.g. the gripper)
        std::string parentGroup; // the group it is attached to (e.g. the arm), may be empty
    };
    struct GroupState {
        std::string name;
        std::string group;
        std::vector<std::pair<std::string, double>> joints; // joint name → value (rad or m)
    };
    struct DisabledCollision {
        std::string link1;
        std::string link2;
        std::string reason; // "Adjacent", "Never", ...
    };

    std::string robotName;
    std::vector<Group> groups;
    std::vector<EndEffector> endEffectors;
    std::vector<GroupState> groupStates;
    std::vector<DisabledCollision> disabledCollisions; // for the collision model: pairs never checked
};

// Reads SRDF text; errors name `sourceName`, the element with its line and the reason.
Result<Srdf> readSrdfString(std::string_view xml, const std::string& sourceName);
Result<Srdf> readSrdfFile(const std::string& path);

// The SRDF beside a URDF: ROBOT.srdf next to ROBOT.urdf, or ../srdf/ROBOT.srdf (ROS layout);
// empty when there is none.
std::string findSrdfBeside(const std::string& urdfPath);

// SRDF links and joints the model does not have, as warnings (the SRDF may be for another robot).
std::vector<Warning> checkSrdf(const Model& model, const Srdf& srdf, const std::string& file);

// Overwrites the guessed roles with what the SRDF says: the tip link of a group named like a leg,
// arm, hand or head ("left_leg", "right_arm", "head"...), and each end effector's parent link as
// a tool (or a foot or hand by its name). Returns what it changed, one line each.
std::vector<std::string> applySrdfRoles(const Model& model, const Srdf& srdf, RobotRoles& roles);

} // namespace marionette
