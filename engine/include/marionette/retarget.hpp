#pragma once
// Retargeting: a project made for one robot played by another, in task space. Tasks are mapped by
// the links' roles (roles.hpp: feet, hands, head, trunk; links of the same name otherwise), their
// targets carried over as displacements from each robot's zero pose, seen from the task's base
// (the support for feet, centre of mass and trunk; the trunk for the hands):
//
//   target' = target'₀ + scale · (target − target₀)          positions, m
//   R'      = (R · R₀ᵀ) · R'₀                                orientations, turned as seen from the base
//
// with scale = leg length ratio for feet, trunk, head and centre of mass, arm reach ratio for the
// hands. A hand's position is carried from its shoulder instead (zero poses differ: Wolfgang's
// forearms point forward where the kid's hang), through the left soles' axes (forward, left, up on
// every humanoid) since the trunks' own axes differ:
//
//   target' = shoulder' + scale · R'ᵀ R (target − shoulder)  R, R' the bases' axes in the left sole's at zero
//
// The centre of mass keeps its place between the feet: its sideways offset is a fraction of
// the feet's spacing. Every key is re-solved on the new robot from the key before; a target it
// cannot reach is replaced by what it reaches (the closest pose), and listed.

#include "marionette/collision.hpp"
#include "marionette/model.hpp"
#include "marionette/project.hpp"
#include "marionette/result.hpp"
#include "marionette/roles.hpp"

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace marionette {

struct UnmetTarget {
    std::string clip;
    std::string key;
    double time = 0.0; // s, clip time
    std::string task;
    double residual = 0.0; // m or rad (mixed for poses): how far the closest reachable pose is
};

// A task-space segment the target robot cannot follow, played in joint space instead: a target
// between its keys lies out of reach (where the closest reachable pose may switch from one branch
// of a limb to another between two frames), or its baked frames jump past a joint's position,
// velocity or acceleration limit. It follows the branch task space would through keys added
// between the two (viaKeys), or, where that branch moves faster than the joints can even twice as
// slow, the blend of the two keys' poses (no keys added).
struct JointSpaceSegment {
    std::string clip;
    std::string fromKey, toKey;
    double from = 0.0, to = 0.0; // s, clip time
    std::string subject;         // the task out of reach, or the joint that jumps
    double value = 0.0;          // by how much the task misses (m or rad, mixed for poses), or the joint's worst value (its limit's unit)
    double at = 0.0;             // s, clip time of the worst frame
    std::string why;             // "out of reach", or the kind of limit the jump breaks
    std::vector<std::string> viaKeys; // ids of the keys added between the two, on the branch followed
};

struct RetargetReport {
    std::vector<std::pair<std::string, std::string>> links; // source link → target link, by role or name
    std::vector<std::pair<std::string, std::string>> tasks; // task id → what became of it
    std::vector<std::string> dropped;                       // tasks and settings left out, with the reason
    double sourceLeg = 0.0, targetLeg = 0.0, legScale = 1.0; // m, m, ratio
    double sourceArm = 0.0, targetArm = 0.0, armScale = 1.0; // m, m, ratio
    int keys = 0;
    std::vector<UnmetTarget> unmet;
    std::vector<JointSpaceSegment> jointSegments;
    // link pairs ("a / b") in contact at the target's rest pose, which the project leaves unchecked
    std::vector<std::string> restContacts;
    // clips that keep within the target's joint velocity and acceleration limits only played
    // slower: clip id → the factor (what check --fix-timing applies)
    std::vector<std::pair<std::string, double>> slower;
};

// The project for the robot at `urdfPath`, to be saved at `projectPath`. `tolerance` (m or rad):
// a key whose task misses its target by more is listed and its target moved to the reached one.
// Fails when the source robot's hands or feet have no counterpart on the target. `progress`, when
// given, is called with (steps done, steps in all) after each key re-solved and each segment
// between two keys settled, and while a segment's branch is followed; answering false cancels.
// The roles (roles.hpp) are the robot setup's: the source project's saved roles when it has them,
// and `targetRoles` for the target (its setup's, with an SRDF's roles applied), detected when null.
// `readMesh` reads the target's mesh files for its collision model (STL is read without it).
using ReuseProgress = std::function<bool(int done, int total)>;
Result<Project> retargetProject(const Project& source, const Model& sourceModel, const std::shared_ptr<const Model>& target,
                                const std::string& urdfPath, const std::string& projectPath, RetargetReport* report = nullptr,
                                double tolerance = 1e-3, const ReuseProgress& progress = {}, const RobotRoles* targetRoles = nullptr,
                                const MeshPointsReader& readMesh = {});

std::string retargetReportText(const RetargetReport& report);
nlohmann::json retargetReportJson(const RetargetReport& report);

} // namespace marionette
