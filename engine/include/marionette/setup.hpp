#pragma once
// Automatic robot setup: what a robot is (humanoid, quadruped, arm...), which links play which
// role (feet with their soles and contact polygons, hands or tools, head, trunk, left/right), where
// it stands (the lowest sole on the ground, a foot as the anchor) and the default stack that makes
// it ready to pose.
//
//   RobotRoles roles = detectRoles(model);              // 1. classify and find the roles
//   applySrdfRoles(model, srdf, roles);                 //    (optional: an SRDF's roles win)
//   RobotSetup setup = buildSetup(model, roles);         // 2. ground, anchor, support, stack
//   // or both at once: RobotSetup setup = setupRobot(model);
//
// Everything is computed at the zero pose (clamped into the joint limits), in the root link's
// frame, whose axes are the world's (z up, the robot faces +x, its left is +y). Lengths in metres,
// angles in radians. Links are indices into Model::links; -1 where a robot has no such part.
//
// The default stack (docs/stack-format.md), every task seen from the anchor:
//   legged  level 1 every other foot pinned (pose for a flat foot, position for a point foot),
//           level 2 centre of mass over the support polygon (world x/y), level 3 hands and head
//           (quadrupeds: the trunk) ready for dragging, level 4 the rest posture;
//   arm     the base is the anchor; level 1 each tool's pose; level 2 the rest posture;
//   other   level 1 the rest posture.

#include "marionette/collision.hpp"
#include "marionette/kinematics.hpp"
#include "marionette/model.hpp"
#include "marionette/result.hpp"
#include "marionette/stack_json.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

namespace marionette {

struct Srdf;
struct Project;

enum class RobotKind {
    Humanoid,    // two legs (arms and head when it has them)
    Quadruped,   // four legs
    MultiLegged, // three, five or more legs
    Wheeled,     // wheels on the ground, the base is the anchor
    Arm,         // fixed base, one or more tools
    Other,       // none of the above: anchored at the root, rest posture only
};

std::string_view toString(RobotKind kind);          // "humanoid", "quadruped", "multi_legged", "wheeled", "arm", "other"
bool robotKindFromString(std::string_view text, RobotKind& kind);

// A foot: the link whose sole touches the ground, the sole point on it and the contact polygon.
struct Foot {
    int link = -1;                                          // the sole frame (a "sole" link when there is one)
    Eigen::Vector3d soleInLink = Eigen::Vector3d::Zero();   // m, the sole point in the link's frame
    std::vector<Eigen::Vector3d> contactInLink;             // m, the contact polygon's corners in the link's frame
    bool flat = true; // a flat foot is pinned in position and orientation, a point foot in position only
};

struct RobotRoles {
    RobotKind kind = RobotKind::Other;
    int trunk = -1;      // pelvis or body the legs hang from (legged); -1 for arms
    int base = 0;        // the link fixed in the world for arms and wheeled robots (usually the root)
    int head = -1;
    int leftFoot = -1, rightFoot = -1; // indices into `feet`, humanoids only
    int leftHand = -1, rightHand = -1; // links, humanoids (and any robot with a left/right pair of arms)
    std::vector<Foot> feet;            // every foot, in the order of the URDF
    std::vector<int> tools;            // hands or tools: arm tips that are not feet or head, in URDF order
    std::vector<int> wheels;           // wheel links on the ground (wheeled robots)
    int anchorFoot = 0;                // index into `feet` of the foot that is the anchor (legged)
    std::vector<std::string> notes;    // how each role was found ("left foot: l_sole, the lowest link of a leg")
};

// Named poses (an SRDF's group_state) offered as rest poses: joint name → value (rad or m).
struct NamedPose {
    std::string name;
    std::vector<std::pair<std::string, double>> joints;
};

struct RobotSetup {
    RobotRoles roles;
    Anchor anchor;                              // the anchor link and its placement: the lowest sole at z = 0
    // the zero pose clamped into the limits, the hands' and head's chains moved off their limits
    // (ready to drag), or a named pose
    Eigen::VectorXd restPose;
    std::vector<Eigen::Vector2d> supportPolygon; // m, world x/y, counter-clockwise convex hull of the feet's contacts
    StackDocument stack;                        // the default stack (above)
    std::vector<NamedPose> namedPoses;           // rest poses offered by an SRDF
    std::string restPoseName;                   // the named pose restPose is, empty for the zero pose
    std::vector<Warning> warnings;              // roles that could not be found, point contacts guessed
};

struct SetupOptions {
    // Reads the vertices of meshes other than STL (COLLADA, OBJ...; render::meshPointsReader reads
    // them through assimp). Empty: such a mesh counts by its link frame only, so a foot made of one
    // gets a point contact.
    MeshPointsReader readMesh;
};

// Classifies the robot and finds its roles from the kinematic tree, its geometry at the zero pose
// and the link names. STL meshes are read for their lowest points, other meshes through
// options.readMesh.
RobotRoles detectRoles(const Model& model, const SetupOptions& options = {});

// The foot a link makes (its sole point and contact polygon from the geometry of the link and of
// the links fixed to it), for roles edited by hand.
Foot footOfLink(const Model& model, int link, const SetupOptions& options = {});

// The anchor, support polygon and default stack for these roles. `restPose` (one value per degree
// of freedom) replaces the ready pose (see RobotSetup::restPose) as the posture target when given.
RobotSetup buildSetup(const Model& model, const RobotRoles& roles, const Eigen::VectorXd& restPose = {}, const SetupOptions& options = {});

// The configuration of a named pose: the zero pose with the pose's joints set, clamped into the
// limits. Joints the robot lacks are skipped (checkSrdf reports them).
Eigen::VectorXd namedPoseConfiguration(const Model& model, const NamedPose& pose);

// detectRoles, then the SRDF's roles (when `srdf` is not null) and buildSetup.
RobotSetup setupRobot(const Model& model, const Srdf* srdf = nullptr, const SetupOptions& options = {});

// Roles and setup as JSON: {"kind", "roles": {"left_foot", ..., "feet": [...], "tools": [...]},
// "support": [[x, y], ...], "anchor": {"link", "position", "orientation"}, "stack": {...}}
// (link names, keys absent where the robot has no such part), and back (for projects).
nlohmann::json rolesToJson(const Model& model, const RobotRoles& roles);
Result<RobotRoles> rolesFromJson(const Model& model, const nlohmann::json& json, const std::string& file, const std::string& jsonPath);
nlohmann::json setupToJson(const Model& model, const RobotSetup& setup);

// Writes the setup into a project: the anchor and its placement, the default stack after the
// project's loop closures, the feet's contact surfaces and the roles (the project's "setup" member).
void applySetup(const Model& model, const RobotSetup& setup, Project& project);
// The roles a project saved with applySetup (or edited since); an error when it has none.
Result<RobotRoles> projectRoles(const Model& model, const Project& project);
// The named poses a project saved with applySetup, and the one that is its rest pose (empty:
// the zero pose); none when the project has no setup or they cannot be read.
std::vector<NamedPose> projectNamedPoses(const Project& project);
std::string projectRestPoseName(const Project& project);

// Is the point (m, world x/y) inside the convex polygon, or within `tolerance` of it?
bool insidePolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& point, double tolerance = 0.0);

} // namespace marionette
