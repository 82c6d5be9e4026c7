#pragma once
// The feasibility check of a baked clip, frame by frame: joint position limits (the project's
// soft limits where set, else the URDF's), URDF velocity limits, acceleration limits (project,
// with a default), the centre of mass's ground projection inside the support polygon of the
// pinned feet (with a margin), loop-closure residuals and task residuals. Violations are
// reported as intervals of consecutive frames with the worst value and the limit.

#include "marionette/bake.hpp"
#include "marionette/model.hpp"
#include "marionette/project.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace marionette {

enum class ViolationKind {
    PositionLimit,     // subject: joint; value and limit in rad or m
    VelocityLimit,     // subject: joint; |q̇| against the URDF's velocity, rad/s or m/s
    AccelerationLimit, // subject: joint; |q̈| against the project's limit, rad/s² or m/s²
    Balance,           // subject: "center_of_mass"; value: signed distance to the support polygon's edge (m, positive inside), limit: the margin
    LoopClosure,       // subject: task id; residual, m or rad
    TaskResidual,      // subject: task id; residual, m or rad (mixed for poses)
    SelfCollision,     // subject: "link_a / link_b"; value: the pair's smallest distance (m, negative: penetration depth), limit 0
};

std::string_view toString(ViolationKind kind);

struct Violation {
    ViolationKind kind = ViolationKind::PositionLimit;
    std::string subject;  // joint name, task id or "center_of_mass"
    int firstFrame = 0;
    int lastFrame = 0;    // inclusive
    double startTime = 0.0; // s, playback time of the first frame
    double endTime = 0.0;   // s, playback time of the last frame
    int worstFrame = 0;
    double worstTime = 0.0;  // s, playback time of the worst frame
    double worstValue = 0.0; // the value furthest past the limit
    double limit = 0.0;
    std::string unit;     // "rad", "m", "rad/s", "m/s", "rad/s^2", "m/s^2", "m or rad"
};

struct FeasibilityReport {
    std::string clipId;
    std::string clipName;
    int frames = 0;
    double duration = 0.0; // s, playback
    double rate = 0.0;     // Hz
    std::vector<Violation> violations; // by kind, then subject, then time
    double worstTaskResidual = 0.0;    // over checked tasks and frames
    std::string worstTask;
    double smallestSupportDistance = 0.0; // m, of the centre of mass inside the support polygon (negative: outside); 0 without contacts
    bool balanceChecked = false;
    // Uniform time scale (≥ 1: the clip plays this many times slower) after which every velocity
    // and acceleration limit holds; 1 when they already do.
    double timingFactor = 1.0;
    bool collisionChecked = false;
    double smallestCollisionDistance = 0.0; // m, between any checked link pair over the clip (within the influence distance)
    std::string closestPair;                // "link_a / link_b", empty when no pair came within it
    double closestTime = 0.0;               // s, playback time of that approach
    // with avoidance on: the most any checked pair comes inside its own margin over the clip (m,
    // pairMargins at the stack's rest pose; ≤ 0 when every pair keeps it), and which pair
    double marginShortfall = -std::numeric_limits<double>::infinity();
    std::string shortfallPair;

    bool feasible() const { return violations.empty(); }
    // whether scaling time would remove every violation (only velocity and acceleration ones)
    bool onlyTiming() const;
};

struct CollisionModel;

// Checks a clip baked from `project` for `model`; with a collision model, also that no checked
// link pair comes into contact (distance ≤ 0) at any frame.
FeasibilityReport checkFeasibility(const Project& project, const Model& model, const BakedClip& baked, const CollisionModel* collision = nullptr);

nlohmann::json reportToJson(const FeasibilityReport& report);
std::string reportToText(const FeasibilityReport& report);

// Convex hull of points (counter-clockwise, no repeated point) and the signed distance of a point
// to its boundary, positive inside. Exposed for tests.
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points);
double signedDistanceInside(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& point);

// Which contacts of the project carry the robot at a frame: the anchor's, and those whose link an
// active top-priority pose or position task pins. `active(taskIndex)` says if a task is active.
template <typename Active>
std::vector<int> supportingContacts(const Project& project, const Model& model, Active&& active);

struct TimingFix {
    double factor = 1.0; // time was scaled by this (the clip's speed divided by it)
    BakedClip baked;
    FeasibilityReport report;
};

// Scales the clip's time uniformly until velocity and acceleration limits hold (a few rounds,
// because solved frames' derivatives are finite differences), re-baking each time. Changes
// `clip.speed`.
Result<TimingFix> fixTiming(const Project& project, const Model& model, Clip& clip, const SolveFunction& solve, const BakeOptions& options = {});

// ---- template implementation ----

int pinLevel(const Project& project); // the most important level among non-loop tasks

template <typename Active>
std::vector<int> supportingContacts(const Project& project, const Model& model, Active&& active)
{
    std::vector<int> supporting;
    const int top = pinLevel(project);
    const auto& tasks = project.stack.stack.tasks;
    for (int c = 0; c < static_cast<int>(project.contacts.size()); ++c) {
        const int link = model.findLink(project.contacts[c].link);
        bool carries = project.contacts[c].link == project.anchorLink;
        for (int t = 0; !carries && t < static_cast<int>(tasks.size()); ++t) {
            const Task& task = tasks[t];
            carries = active(t) && task.level == top && (task.kind == TaskKind::Pose || task.kind == TaskKind::Position) && task.link == link;
        }
        if (carries)
            supporting.push_back(c);
    }
    return supporting;
}

} // namespace marionette
