#pragma once
// The motion model: clips are named timelines of keyframes. A keyframe keeps the puppeteer's
// intent (the task targets, by task id, and which tasks and pins are active) next to the solved
// joint configuration, so editing one joint never silently moves another.
//
// Times are clip times in seconds. Playback time = clip time / speed. Joint values in rad or m,
// one per degree of freedom of the model the project is bound to. Targets are expressed in
// their task's base link frame (see tasks.hpp).

#include "marionette/tasks.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace marionette {

// How a keyframe's values move on to the next keyframe's.
enum class Interpolation {
    Step,        // hold until the next key
    Linear,      // constant velocity
    Smooth,      // cubic Hermite with Catmull-Rom tangents: C¹ through the keys
    MinimumJerk, // 10τ³ − 15τ⁴ + 6τ⁵: starts and ends at rest (zero velocity and acceleration)
};

// What is interpolated along a segment.
enum class InterpolationSpace {
    Joint, // the joint values
    Task,  // the task targets (orientations by slerp); the whole body is re-solved per sample
};

std::string_view toString(Interpolation interpolation);
std::string_view toString(InterpolationSpace space);
std::optional<Interpolation> interpolationFromString(std::string_view text);
std::optional<InterpolationSpace> interpolationSpaceFromString(std::string_view text);

// The target of one task at a keyframe, in the task's base link frame. Which members count
// depends on the task's kind: position (Position, CenterOfMass; m), orientation (Orientation),
// both (Pose), direction (AxisAlignment; unit), value (JointValue; rad or m), restPose (Posture).
struct TaskTarget {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
    Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
    double value = 0.0;
    Eigen::VectorXd restPose; // one value per degree of freedom
};

// The target a task holds now.
TaskTarget targetOf(const Task& task);
// Writes the target into the task's target members.
void applyTarget(const TaskTarget& target, Task& task);

struct Keyframe {
    std::string id;   // stable and unique within its clip
    double time = 0.0; // s, clip time
    Eigen::VectorXd q; // the solved configuration, per degree of freedom
    std::map<std::string, TaskTarget> targets; // by task id; tasks absent here keep the stack's
    std::vector<std::string> activeTasks;      // ids of the enabled tasks and pins, sorted
    Interpolation interpolation = Interpolation::Smooth; // toward the next keyframe
    InterpolationSpace space = InterpolationSpace::Joint; // of the segment toward the next keyframe
    nlohmann::json extra = nlohmann::json::object(); // fields this version does not know

    bool isActive(const std::string& taskId) const;
};

struct Clip {
    std::string id;   // stable and unique within its project
    std::string name; // for people
    double duration = 1.0;  // s, clip time
    double frameRate = 30.0; // frames per second: the editor's timeline grid
    double speed = 1.0;      // playback speed factor: playback time = clip time / speed
    bool loop = false;       // after the last key, interpolate back to the first at `duration`
    std::vector<Keyframe> keyframes; // sorted by time, times inside [0, duration]
    nlohmann::json extra = nlohmann::json::object();

    // Glaxnimate-style: sets the joint values at `time`, replacing a key at the same time
    // (within 1e-9 s) or inserting a new one with a fresh id. Returns the key.
    Keyframe& setKeyframe(double time, const Eigen::VectorXd& q);
    // The key setKeyframe(time, q) would leave, without changing the clip.
    Keyframe keyframeFor(double time, const Eigen::VectorXd& q) const;
    // Replaces the key with key.id, or inserts it where its time sorts (after keys at the same
    // time). Returns the key in the clip.
    Keyframe& putKeyframe(Keyframe key);
    // The joint values at clip time `time`.
    Eigen::VectorXd value(double time) const;

    Keyframe* keyframeAt(double time); // the key within 1e-9 s of `time`, or null
    const Keyframe* keyframeAt(double time) const;
    Keyframe* findKeyframe(const std::string& id);
    const Keyframe* findKeyframe(const std::string& id) const;
    // "k1", "k2", ...: the first id not yet taken
    std::string freshKeyframeId() const;
    // playback length, s
    double playbackDuration() const { return duration / speed; }
};

// Where a clip time falls: on the segment between two keys (virtual indices that wrap around a
// looping clip), at the fraction tau in [0, 1). `from == to` holds a single key.
struct SegmentPosition {
    int from = 0;       // virtual key index; key = from mod n
    int to = 0;         // from + 1, or from when holding
    double tau = 0.0;   // fraction of the segment
    double length = 0.0; // s, clip time; 0 when holding
};

SegmentPosition locate(const Clip& clip, double time);
// The real key index of a virtual one.
int keyIndex(const Clip& clip, int virtualIndex);
// The time of a virtual key (a looping clip repeats its keys every `duration` seconds).
double keyTime(const Clip& clip, int virtualIndex);

// Values p, dp/dt and d²p/dt² (per clip second) interpolated between keys, for any quantity
// that has one vector per key (joint values, a target's position, ...): `valueOf(k)` gives the
// vector of real key k. Any of `velocity`, `acceleration` may be null.
template <typename ValueOf>
void interpolate(const Clip& clip, const SegmentPosition& where, ValueOf&& valueOf, Eigen::VectorXd& position,
                 Eigen::VectorXd* velocity, Eigen::VectorXd* acceleration);

// The joint values with their first and second clip-time derivatives at clip time `time`.
void sampleJointSpace(const Clip& clip, double time, Eigen::VectorXd& q, Eigen::VectorXd* qd = nullptr, Eigen::VectorXd* qdd = nullptr);

// The profile s(τ) of a segment's interpolation with ds/dτ and d²s/dτ²; Smooth uses this only
// for orientations (zero angular velocity at the keys).
struct Profile {
    double s = 0.0, ds = 0.0, dds = 0.0;
};
Profile profile(Interpolation interpolation, double tau);

// Targets of every task in `stack` at clip time `time` (task-space interpolation: vectors as the
// joint values are, orientations and directions by slerp), written into `stack`'s tasks, and the
// tasks enabled as the segment's first key says. Tasks without a target in a key keep the
// closest earlier key's target, or the stack's own.
void applyKeyframes(const Clip& clip, double time, const TaskStack& reference, TaskStack& stack);

// The targets the tasks of `stack` have reached at configuration q: what a keyframe records when
// the current pose is keyed. Posture tasks keep their rest pose; loop closures have no target.
std::map<std::string, TaskTarget> targetsAt(const Model& model, const TaskStack& stack, const Eigen::VectorXd& q);

// ---- implementation of the template ----

namespace detail {
// Hermite tangent at virtual key `k`, given the interpolation of the segments on each side.
template <typename ValueOf>
Eigen::VectorXd tangentAt(const Clip& clip, int k, ValueOf&& valueOf)
{
    const int n = static_cast<int>(clip.keyframes.size());
    const auto& p = valueOf(keyIndex(clip, k));
    const bool hasPrevious = clip.loop || k > 0;
    const bool hasNext = clip.loop || k < n - 1;
    if (!hasPrevious || !hasNext || n < 2)
        return Eigen::VectorXd::Zero(p.size()); // a clip starts and ends at rest
    const Interpolation before = clip.keyframes[keyIndex(clip, k - 1)].interpolation;
    const Interpolation after = clip.keyframes[keyIndex(clip, k)].interpolation;
    const auto& previous = valueOf(keyIndex(clip, k - 1));
    const auto& next = valueOf(keyIndex(clip, k + 1));
    const double t0 = keyTime(clip, k - 1), t1 = keyTime(clip, k), t2 = keyTime(clip, k + 1);
    if (before == Interpolation::Smooth && after == Interpolation::Smooth)
        return (next - previous) / (t2 - t0); // Catmull-Rom on non-uniform knots
    // meet a linear neighbour with its slope and a resting one at rest: C¹ at the key
    const Interpolation other = before == Interpolation::Smooth ? after : before;
    if (other == Interpolation::Linear)
        return before == Interpolation::Smooth ? Eigen::VectorXd((next - p) / (t2 - t1)) : Eigen::VectorXd((p - previous) / (t1 - t0));
    return Eigen::VectorXd::Zero(p.size());
}
} // namespace detail

template <typename ValueOf>
void interpolate(const Clip& clip, const SegmentPosition& where, ValueOf&& valueOf, Eigen::VectorXd& position,
                 Eigen::VectorXd* velocity, Eigen::VectorXd* acceleration)
{
    const int a = keyIndex(clip, where.from);
    const auto& p0 = valueOf(a);
    if (where.from == where.to || where.tau == 0.0) {
        // exactly on a key (or holding one): its value, bit for bit
        position = p0;
        if (where.from == where.to || clip.keyframes[a].interpolation == Interpolation::Step) {
            if (velocity)
                velocity->setZero(p0.size());
            if (acceleration)
                acceleration->setZero(p0.size());
            return;
        }
    }
    const auto& p1 = valueOf(keyIndex(clip, where.to));
    const double h = where.length, t = where.tau;
    const Interpolation kind = clip.keyframes[a].interpolation;
    if (kind == Interpolation::Smooth) {
        const Eigen::VectorXd m0 = detail::tangentAt(clip, where.from, valueOf);
        const Eigen::VectorXd m1 = detail::tangentAt(clip, where.to, valueOf);
        // cubic Hermite basis and its derivatives in τ
        const double t2 = t * t, t3 = t2 * t;
        const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
        const double d00 = 6 * t2 - 6 * t, d10 = 3 * t2 - 4 * t + 1, d01 = -6 * t2 + 6 * t, d11 = 3 * t2 - 2 * t;
        const double e00 = 12 * t - 6, e10 = 6 * t - 4, e01 = -12 * t + 6, e11 = 6 * t - 2;
        if (where.tau != 0.0)
            position = h00 * p0 + h10 * h * m0 + h01 * p1 + h11 * h * m1;
        if (velocity)
            *velocity = (d00 * p0 + d10 * h * m0 + d01 * p1 + d11 * h * m1) / h;
        if (acceleration)
            *acceleration = (e00 * p0 + e10 * h * m0 + e01 * p1 + e11 * h * m1) / (h * h);
        return;
    }
    const Profile s = profile(kind, t);
    if (where.tau != 0.0)
        position = p0 + s.s * (p1 - p0);
    if (velocity)
        *velocity = (s.ds / h) * (p1 - p0);
    if (acceleration)
        *acceleration = (s.dds / (h * h)) * (p1 - p0);
}

} // namespace marionette
