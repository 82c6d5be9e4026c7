// Keyframes, segments and their interpolation.

#include "marionette/motion.hpp"

#include "marionette/kinematics.hpp"
#include "marionette/task_kind.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

namespace marionette {

namespace {

constexpr double keySnap = 1e-9; // s: a time this close to a key is on the key

} // namespace

std::string_view toString(Interpolation interpolation)
{
    switch (interpolation) {
    case Interpolation::Step: return "step";
    case Interpolation::Linear: return "linear";
    case Interpolation::Smooth: return "smooth";
    case Interpolation::MinimumJerk: return "minimum_jerk";
    }
    return "smooth";
}

std::string_view toString(InterpolationSpace space)
{
    return space == InterpolationSpace::Joint ? "joint" : "task";
}

std::optional<Interpolation> interpolationFromString(std::string_view text)
{
    for (const Interpolation kind : {Interpolation::Step, Interpolation::Linear, Interpolation::Smooth, Interpolation::MinimumJerk})
        if (toString(kind) == text)
            return kind;
    return std::nullopt;
}

std::optional<InterpolationSpace> interpolationSpaceFromString(std::string_view text)
{
    if (text == "joint")
        return InterpolationSpace::Joint;
    if (text == "task")
        return InterpolationSpace::Task;
    return std::nullopt;
}

TaskTarget targetOf(const Task& task)
{
    TaskTarget target;
    target.position = task.targetPosition;
    target.orientation = task.targetOrientation;
    target.direction = task.targetDirection;
    target.value = task.targetValue;
    target.restPose = task.restPose;
    return target;
}

void applyTarget(const TaskTarget& target, Task& task)
{
    task.targetPosition = target.position;
    task.targetOrientation = target.orientation;
    task.targetDirection = target.direction;
    task.targetValue = target.value;
    if (behaviourOf(task.kind).targetParts & TargetRestPose)
        task.restPose = target.restPose;
}

bool Keyframe::isActive(const std::string& taskId) const
{
    return std::binary_search(activeTasks.begin(), activeTasks.end(), taskId);
}

Keyframe Clip::keyframeFor(double time, const Eigen::VectorXd& q) const
{
    if (const Keyframe* existing = keyframeAt(time)) {
        Keyframe key = *existing;
        key.q = q;
        return key;
    }
    Keyframe key;
    key.id = freshKeyframeId();
    key.time = time;
    key.q = q;
    // a new key inherits the intent of the key before it
    auto next = std::upper_bound(keyframes.begin(), keyframes.end(), time, [](double t, const Keyframe& k) { return t < k.time; });
    if (next != keyframes.begin()) {
        const Keyframe& previous = *(next - 1);
        key.targets = previous.targets;
        key.activeTasks = previous.activeTasks;
        key.interpolation = previous.interpolation;
        key.space = previous.space;
    }
    return key;
}

Keyframe& Clip::setKeyframe(double time, const Eigen::VectorXd& q)
{
    return putKeyframe(keyframeFor(time, q));
}

Keyframe& Clip::putKeyframe(Keyframe key)
{
    if (Keyframe* existing = findKeyframe(key.id)) {
        *existing = std::move(key);
        return *existing;
    }
    auto next = std::upper_bound(keyframes.begin(), keyframes.end(), key.time, [](double t, const Keyframe& k) { return t < k.time; });
    return *keyframes.insert(next, std::move(key));
}

Eigen::VectorXd Clip::value(double time) const
{
    Eigen::VectorXd q;
    sampleJointSpace(*this, time, q);
    return q;
}

Keyframe* Clip::keyframeAt(double time)
{
    return const_cast<Keyframe*>(std::as_const(*this).keyframeAt(time));
}

const Keyframe* Clip::keyframeAt(double time) const
{
    for (const Keyframe& key : keyframes)
        if (std::abs(key.time - time) <= keySnap)
            return &key;
    return nullptr;
}

Keyframe* Clip::findKeyframe(const std::string& keyId)
{
    for (Keyframe& key : keyframes)
        if (key.id == keyId)
            return &key;
    return nullptr;
}

const Keyframe* Clip::findKeyframe(const std::string& keyId) const
{
    return const_cast<Clip*>(this)->findKeyframe(keyId);
}

std::string Clip::freshKeyframeId() const
{
    for (int i = 1;; ++i) {
        const std::string candidate = "k" + std::to_string(i);
        if (!findKeyframe(candidate))
            return candidate;
    }
}

int keyIndex(const Clip& clip, int virtualIndex)
{
    const int n = static_cast<int>(clip.keyframes.size());
    if (!clip.loop)
        return std::clamp(virtualIndex, 0, n - 1);
    return ((virtualIndex % n) + n) % n;
}

double keyTime(const Clip& clip, int virtualIndex)
{
    const int n = static_cast<int>(clip.keyframes.size());
    if (!clip.loop)
        return clip.keyframes[keyIndex(clip, virtualIndex)].time;
    const int wraps = virtualIndex >= 0 ? virtualIndex / n : -((-virtualIndex + n - 1) / n);
    return clip.keyframes[keyIndex(clip, virtualIndex)].time + wraps * clip.duration;
}

SegmentPosition locate(const Clip& clip, double time)
{
    const int n = static_cast<int>(clip.keyframes.size());
    SegmentPosition where;
    if (n <= 1)
        return where;
    const auto& keys = clip.keyframes;
    double u = time;
    int last = n - 1; // the last virtual segment start
    if (clip.loop) {
        // fold the time into one period starting at the first key
        u = keys.front().time + std::fmod(time - keys.front().time, clip.duration);
        if (u < keys.front().time)
            u += clip.duration;
        last = n - 1;
    } else {
        if (u <= keys.front().time + keySnap) {
            where.from = where.to = 0;
            return where;
        }
        if (u >= keys.back().time - keySnap) {
            where.from = where.to = n - 1;
            return where;
        }
        last = n - 2;
    }
    // the last key at or before u
    int i = static_cast<int>(std::upper_bound(keys.begin(), keys.end(), u, [](double t, const Keyframe& k) { return t < k.time; }) - keys.begin()) - 1;
    i = std::clamp(i, 0, last);
    // a time a hair before a key is on that key
    while (i < last && keyTime(clip, i + 1) - u <= keySnap)
        ++i;
    if (clip.loop && i == last && keyTime(clip, i + 1) - u <= keySnap) {
        where.from = where.to = 0;
        return where;
    }
    where.from = i;
    where.to = i + 1;
    where.length = keyTime(clip, i + 1) - keyTime(clip, i);
    if (where.length <= 0.0) {
        where.to = where.from;
        where.length = 0.0;
        return where;
    }
    where.tau = std::clamp((u - keyTime(clip, i)) / where.length, 0.0, 1.0);
    if (where.tau * where.length <= keySnap)
        where.tau = 0.0;
    return where;
}

void sampleJointSpace(const Clip& clip, double time, Eigen::VectorXd& q, Eigen::VectorXd* qd, Eigen::VectorXd* qdd)
{
    assert(!clip.keyframes.empty());
    const SegmentPosition where = locate(clip, time);
    interpolate(clip, where, [&](int k) -> const Eigen::VectorXd& { return clip.keyframes[k].q; }, q, qd, qdd);
}

Profile profile(Interpolation interpolation, double tau)
{
    const double t = tau, t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
    switch (interpolation) {
    case Interpolation::Step: return {0.0, 0.0, 0.0};
    case Interpolation::Linear: return {t, 1.0, 0.0};
    case Interpolation::Smooth: return {3 * t2 - 2 * t3, 6 * t - 6 * t2, 6 - 12 * t};
    case Interpolation::MinimumJerk:
        return {10 * t3 - 15 * t4 + 6 * t5, 30 * t2 - 60 * t3 + 30 * t4, 60 * t - 180 * t2 + 120 * t3};
    }
    return {t, 1.0, 0.0};
}

namespace {

// The target of `taskId` in real key k: its own, the closest earlier key's, or the stack's.
const TaskTarget& keyTarget(const Clip& clip, int k, const std::string& taskId, const TaskTarget& fallback)
{
    for (int i = k; i >= 0; --i) {
        const auto found = clip.keyframes[i].targets.find(taskId);
        if (found != clip.keyframes[i].targets.end())
            return found->second;
    }
    return fallback;
}

// A task's key target between the keys of one segment, interpolated as the joint values are.
class KeyBlend final : public TargetBlend {
public:
    KeyBlend(const Clip& clip, const SegmentPosition& where, int a, int b, double s, const std::string& taskId, TaskTarget fallback)
        : m_clip(clip), m_where(where), m_s(s), m_taskId(taskId), m_fallback(std::move(fallback)),
          m_from(keyTarget(clip, a, taskId, m_fallback)), m_to(keyTarget(clip, b, taskId, m_fallback))
    {
    }

    bool holding() const override { return m_where.from == m_where.to || m_where.tau == 0.0; }
    const TaskTarget& from() const override { return m_from; }
    const TaskTarget& to() const override { return m_to; }
    double s() const override { return m_s; }

    Eigen::VectorXd vector(Eigen::VectorXd (*member)(const TaskTarget&)) const override
    {
        Eigen::VectorXd p;
        interpolate(
            m_clip, m_where, [&](int k) -> Eigen::VectorXd { return member(keyTarget(m_clip, k, m_taskId, m_fallback)); }, p, nullptr, nullptr);
        return p;
    }

private:
    const Clip& m_clip;
    const SegmentPosition& m_where;
    double m_s;
    const std::string& m_taskId;
    const TaskTarget m_fallback; // the stack's own target, for keys without one
    const TaskTarget& m_from;
    const TaskTarget& m_to;
};

} // namespace

void applyKeyframes(const Clip& clip, double time, const TaskStack& reference, TaskStack& stack)
{
    assert(stack.tasks.size() == reference.tasks.size());
    if (clip.keyframes.empty())
        return;
    const SegmentPosition where = locate(clip, time);
    const int a = keyIndex(clip, where.from);
    const int b = keyIndex(clip, where.to);
    const Keyframe& from = clip.keyframes[a];
    const Profile shape = profile(from.interpolation, where.tau);
    for (std::size_t i = 0; i < reference.tasks.size(); ++i) {
        const Task& base = reference.tasks[i];
        const TaskKindBehaviour& behaviour = behaviourOf(base.kind);
        Task& task = stack.tasks[i];
        task.enabled = behaviour.keyable() ? from.isActive(base.id) : base.enabled;
        if (!behaviour.keyable())
            continue;
        const KeyBlend blend(clip, where, a, b, shape.s, base.id, targetOf(base));
        behaviour.blendTarget(blend, base, task);
    }
}

std::map<std::string, TaskTarget> targetsAt(const Model& model, const TaskStack& stack, const Eigen::VectorXd& q)
{
    KinematicsData data(model);
    forwardKinematics(model, data, q);
    std::map<std::string, TaskTarget> targets;
    for (const Task& task : stack.tasks) {
        const TaskKindBehaviour& behaviour = behaviourOf(task.kind);
        if (!behaviour.keyable())
            continue;
        TaskTarget target = targetOf(task);
        behaviour.currentTarget(model, data, q, task, target);
        targets[task.id] = target;
    }
    return targets;
}

} // namespace marionette
