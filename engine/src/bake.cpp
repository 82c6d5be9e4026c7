// Baking a clip into a joint trajectory.

#include "marionette/bake.hpp"
#include "marionette/input.hpp"

#include "marionette/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace marionette {

SolveFunction solverFunction(Solver& solver)
{
    return [&solver](const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options) { return solver.solve(stack, seed, options); };
}

namespace {

constexpr double gridSnap = 1e-9; // s: an end this close to a tick of the frame grid is on it

// The ticks of the 1/rate grid inside the playback, 0 included.
int ticksOf(double playback, double rate)
{
    return static_cast<int>(std::floor(playback * rate + 1e-9)) + 1;
}

bool endOffGrid(double playback, double rate)
{
    return playback - (ticksOf(playback, rate) - 1) / rate > gridSnap;
}

} // namespace

int frameCountOf(const Clip& clip, double rate)
{
    const double playback = clip.playbackDuration();
    return ticksOf(playback, rate) + (endOffGrid(playback, rate) ? 1 : 0);
}

bool needsSolver(const Clip& clip)
{
    for (const Keyframe& key : clip.keyframes)
        if (key.space == InterpolationSpace::Task)
            return true;
    return false;
}

double BakedClip::worstResidual(const Project& project, std::string* taskId) const
{
    double worst = 0.0;
    for (int t = 0; t < residuals.rows(); ++t) {
        const Task* task = project.stack.stack.find(taskIds[t]);
        if (!task || task->kind == TaskKind::Posture)
            continue;
        for (int f = 0; f < residuals.cols(); ++f) {
            const double r = residuals(t, f);
            if (!std::isnan(r) && r > worst) {
                worst = r;
                if (taskId)
                    *taskId = taskIds[t];
            }
        }
    }
    return worst;
}

namespace {

std::string formatTime(double seconds)
{
    std::ostringstream text;
    text.precision(6);
    text << seconds << " s";
    return text.str();
}

// Whether frames at this position are solved: the segment it lies on, or the one ending at the key
// it sits on, is in task space.
bool inTaskSpace(const Clip& clip, const SegmentPosition& where)
{
    const int n = static_cast<int>(clip.keyframes.size());
    const int k = keyIndex(clip, where.from);
    const bool onKey = where.from == where.to || where.tau == 0.0;
    if (!onKey)
        return clip.keyframes[k].space == InterpolationSpace::Task;
    const bool hasNext = n >= 2 && (clip.loop || k < n - 1);
    const bool hasPrevious = n >= 2 && (clip.loop || k > 0);
    return (hasNext && clip.keyframes[k].space == InterpolationSpace::Task) ||
           (hasPrevious && clip.keyframes[keyIndex(clip, k - 1)].space == InterpolationSpace::Task);
}


// Playback time → clip time, w(t), with ẇ (clip s per playback s) and ẅ. An end that must rest
// eases in over a ramp of length h where ẇ rises as c·smoothstep from 0 to c, so that
// q̇ = q'·ẇ and q̈ = q''·ẇ² + q'·ẅ vanish there; c > speed is chosen so that w(T) is the clip's
// end: the middle plays a little faster than the clip's own pace.
class TimeWarp {
public:
    struct Sample {
        double clipTime = 0.0;     // s
        double rate = 0.0;         // clip s per playback s
        double acceleration = 0.0; // clip s per playback s²
    };

    TimeWarp(double clipDuration, double playback, bool restStart, bool restEnd)
        : m_duration(clipDuration), m_playback(playback), m_restStart(restStart), m_restEnd(restEnd)
    {
        m_ramp = std::min(restRampSeconds, playback / 10.0);
        const double lost = ((restStart ? 1 : 0) + (restEnd ? 1 : 0)) * m_ramp / 2; // ∫(1 − smoothstep) over the ramps
        m_scale = clipDuration / (playback - lost);
    }

    Sample at(double t) const
    {
        const double h = m_ramp;
        // R(t) = ∫₀ᵗ r, with r the rate profile in [0, 1]; smoothstep's integral is h(u³ − u⁴/2)
        double r = 1.0, dr = 0.0, integral = m_restStart ? t - h / 2 : t;
        if (m_restStart && t < h) {
            const double u = t / h;
            r = u * u * (3 - 2 * u);
            dr = 6 * u * (1 - u) / h;
            integral = h * (u * u * u - u * u * u * u / 2);
        }
        if (m_restEnd && t > m_playback - h) {
            const double v = std::max(0.0, (m_playback - t) / h);
            const double total = m_playback - ((m_restStart ? 1 : 0) + 1) * h / 2;
            r = v * v * (3 - 2 * v);
            dr = -6 * v * (1 - v) / h;
            integral = total - h * (v * v * v - v * v * v * v / 2);
        }
        if (t >= m_playback)
            return {m_duration, m_restEnd ? 0.0 : m_scale, 0.0};
        return {std::clamp(m_scale * integral, 0.0, m_duration), m_scale * r, m_scale * dr};
    }

private:
    double m_duration, m_playback;
    bool m_restStart, m_restEnd;
    double m_ramp = 0.0;
    double m_scale = 1.0;
};

// Whether the clip's own interpolation is at rest (zero velocity and acceleration, exactly) at its
// start (or, with `atEnd`, arriving at its end). Solved frames are never known to be.
bool clipRestsAt(const Clip& clip, bool atEnd)
{
    const int n = static_cast<int>(clip.keyframes.size());
    SegmentPosition where = locate(clip, atEnd ? clip.duration : 0.0);
    if (!clip.loop && n >= 2 && atEnd && clip.keyframes.back().time >= clip.duration - 1e-9) {
        // arriving at the last key: the end of the last segment, not the hold after it
        where = SegmentPosition{n - 2, n - 1, 1.0, keyTime(clip, n - 1) - keyTime(clip, n - 2)};
        if (where.length <= 0.0)
            return true;
    }
    if (!clip.loop && n >= 2 && !atEnd && clip.keyframes.front().time <= 1e-9) {
        // leaving the first key: the start of the first segment
        where = SegmentPosition{0, 1, 0.0, keyTime(clip, 1) - keyTime(clip, 0)};
        if (where.length <= 0.0)
            return true;
    }
    if (inTaskSpace(clip, where))
        return false;
    Eigen::VectorXd q, qd, qdd;
    interpolate(clip, where, [&](int k) -> const Eigen::VectorXd& { return clip.keyframes[k].q; }, q, &qd, &qdd);
    return qd.isZero(0.0) && qdd.isZero(0.0);
}

} // namespace

bool solvedAt(const Clip& clip, double time)
{
    return !clip.keyframes.empty() && inTaskSpace(clip, locate(clip, time));
}

Result<BakedClip> bakeClip(const Project& project, const Model& model, const Clip& clip, const SolveFunction& solve, const BakeOptions& options)
{
    const double rate = options.rate > 0.0 ? options.rate : project.exports.rate;
    const std::string what = "clip '" + clip.name + "'";
    if (!std::isfinite(rate) || rate <= 0.0)
        return Error{"", what, "the bake rate must be a positive number of hertz"};
    if (clip.keyframes.empty())
        return Error{"", what, "has no keyframes to bake"};
    if (!(clip.speed > 0.0) || !(clip.duration > 0.0))
        return Error{"", what, "needs a positive duration and speed"};
    for (const Keyframe& key : clip.keyframes)
        if (key.q.size() != model.dofCount())
            return Error{"", what + ", keyframe '" + key.id + "'", "holds " + std::to_string(key.q.size()) + " joint values for a robot with " +
                                                                    std::to_string(model.dofCount())};
    const int anchor = model.findLink(project.anchorLink);
    if (anchor < 0)
        return Error{"", "anchor", "the robot has no link '" + project.anchorLink + "'"};
    if (needsSolver(clip) && !solve)
        return Error{"", what, "has task-space segments but no solver was given"};
    if (std::isnan(options.startTime) || std::isnan(options.endTime) || options.endTime < options.startTime)
        return Error{"", what, "the time range to bake must run forward (from " + formatTime(options.startTime) + " to " + formatTime(options.endTime) + ")"};

    // the frame count is checked in floating point before anything of that size is allocated
    auto number = [](double value) {
        std::ostringstream text;
        text.precision(6);
        text << value;
        return text.str();
    };
    if (rate > limits::maxSampleRateHz)
        return Error{"", what, "a bake rate of " + number(rate) + " Hz is above the limit of " + number(limits::maxSampleRateHz) + " Hz (docs/limits.md)"};
    if (const double samples = clip.playbackDuration() * rate; !(samples < double(limits::maxSamples)))
        return Error{"", what, formatTime(clip.playbackDuration()) + " of playback at " + number(rate) + " Hz is more than the limit of " +
                                   std::to_string(limits::maxSamples) + " samples (docs/limits.md)"};
    const int frames = frameCountOf(clip, rate);
    const int dofs = model.dofCount();
    const double playback = clip.playbackDuration();
    const bool keep = options.keepEndVelocities || project.exports.keepEndVelocities;
    const bool restStart = clipRestsAt(clip, false), restEnd = clipRestsAt(clip, true);
    const TimeWarp warp(clip.duration, playback, !keep && !restStart, !keep && !restEnd);
    const TaskStack& reference = project.stack.stack;
    const int taskCount = static_cast<int>(reference.tasks.size());

    BakedClip baked;
    baked.clipId = clip.id;
    baked.clipName = clip.name;
    baked.rate = rate;
    baked.speed = clip.speed;
    baked.loop = clip.loop;
    baked.urdfSha256 = project.robot.sha256;
    baked.anchorLink = anchor;
    baked.anchorInWorld = project.anchorInWorld;
    if (endOffGrid(playback, rate))
        baked.lastTime = playback;
    baked.restsAtStart = !keep || restStart;
    baked.restsAtEnd = !keep || restEnd;
    for (const int j : model.dofJoints)
        baked.jointNames.push_back(model.joints[j].name);
    for (const Task& task : reference.tasks)
        baked.taskIds.push_back(task.id);
    baked.positions.resize(dofs, frames);
    baked.velocities.setZero(dofs, frames);
    baked.accelerations.setZero(dofs, frames);
    baked.residuals.setConstant(taskCount, frames, std::numeric_limits<double>::quiet_NaN());
    baked.spaces.assign(frames, InterpolationSpace::Joint);
    baked.clipTimes.assign(frames, 0.0);

    // the workspace of the whole bake, set up once
    ClipEvaluation frame;
    frame.stack = reference;
    KinematicsData data(model);
    std::vector<Eigen::VectorXd> errors(taskCount);
    for (int t = 0; t < taskCount; ++t)
        errors[t].resize(reference.tasks[t].dimension(model));

    for (int i = 0; i < frames; ++i) {
        // the frame as the editor shows it (one evaluator, one seeding rule, no clock), at the clip
        // time of the time warp that brings the clip to rest at its ends
        const TimeWarp::Sample timing = warp.at(baked.time(i));
        const double clipTime = timing.clipTime;
        baked.clipTimes[i] = clipTime;
        if (auto error = evaluateClip(project, model, clip, clipTime, solve, frame))
            return Error{"", what + " at " + formatTime(baked.time(i)), error->reason};
        const Eigen::VectorXd& q = frame.q;
        const TaskStack& stack = frame.stack;
        if (frame.solved) {
            ++baked.solves;
            baked.solverIterations += frame.solve->iterations;
            baked.spaces[i] = InterpolationSpace::Task;
        } else {
            // joint-space derivatives straight from the interpolation, in playback time
            baked.velocities.col(i) = frame.qd * timing.rate;
            baked.accelerations.col(i) = frame.qdd * (timing.rate * timing.rate) + frame.qd * timing.acceleration;
        }
        baked.positions.col(i) = q;

        // residual of every active task at this frame's targets
        forwardKinematics(model, data, q);
        for (int t = 0; t < taskCount; ++t) {
            const Task& task = stack.tasks[t];
            if (!task.enabled || errors[t].size() == 0)
                continue;
            taskError(model, data, task, errors[t]);
            baked.residuals(t, i) = errors[t].norm();
        }
        if (options.progress)
            options.progress(i + 1, frames);
        if (options.cancelled && options.cancelled())
            return Error{"", what, "baking was cancelled at " + formatTime(baked.time(i))};
    }

    // solved frames: velocities and accelerations by central differences of the positions, on
    // the frames' own times (the last interval may be shorter)
    const bool wrap = baked.loop && !baked.restsAtStart && !baked.restsAtEnd; // the last frame repeats the first
    auto timeOf = [&](int f) {
        if (wrap && f < 0)
            return baked.time(f + frames - 1) - baked.time(frames - 1);
        if (wrap && f >= frames)
            return baked.time(frames - 1) + baked.time(f - frames + 1);
        return baked.time(f);
    };
    auto column = [&](int f) -> Eigen::VectorXd {
        if (wrap)
            f = f < 0 ? f + frames - 1 : f >= frames ? f - frames + 1 : f;
        return baked.positions.col(std::clamp(f, 0, frames - 1));
    };
    for (int i = 0; i < frames; ++i) {
        if (baked.spaces[i] != InterpolationSpace::Task || frames < 3)
            continue;
        int c = i;
        if (!wrap)
            c = std::clamp(i, 1, frames - 2); // one-sided at the ends
        const Eigen::VectorXd previous = column(c - 1), current = column(c), next = column(c + 1);
        const double h1 = timeOf(c) - timeOf(c - 1), h2 = timeOf(c + 1) - timeOf(c);
        if (!wrap && i != c)
            baked.velocities.col(i) = i == 0 ? Eigen::VectorXd((current - previous) / h1) : Eigen::VectorXd((next - current) / h2);
        else
            baked.velocities.col(i) = (h1 * h1 * (next - current) + h2 * h2 * (current - previous)) / (h1 * h2 * (h1 + h2));
        baked.accelerations.col(i) = 2 * (h1 * (next - current) - h2 * (current - previous)) / (h1 * h2 * (h1 + h2));
    }
    // at a resting end ẇ = ẅ = 0: the velocity and acceleration are zero, exactly
    if (baked.restsAtStart) {
        baked.velocities.col(0).setZero();
        baked.accelerations.col(0).setZero();
    }
    if (baked.restsAtEnd) {
        baked.velocities.col(frames - 1).setZero();
        baked.accelerations.col(frames - 1).setZero();
    }
    if (options.startTime > 0.0 || options.endTime < baked.duration()) {
        // the frames inside the range, by their index on the clip's frame grid
        const int first = std::max(0, static_cast<int>(std::ceil(options.startTime * rate - 1e-9)));
        const int last = options.endTime >= baked.duration() - gridSnap
                             ? frames - 1
                             : std::min(frames - 1, static_cast<int>(std::floor(options.endTime * rate + 1e-9)));
        if (first > last)
            return Error{"", what, "no frame lies between " + formatTime(options.startTime) + " and " + formatTime(options.endTime) +
                                       " (the clip plays for " + formatTime(baked.duration()) + ")"};
        return cropFrames(baked, first, last);
    }
    return baked;
}

BakedClip cropFrames(const BakedClip& baked, int first, int last)
{
    BakedClip cropped = baked;
    const int count = last - first + 1;
    cropped.positions = baked.positions.middleCols(first, count);
    cropped.velocities = baked.velocities.middleCols(first, count);
    cropped.accelerations = baked.accelerations.middleCols(first, count);
    cropped.residuals = baked.residuals.middleCols(first, count);
    cropped.spaces.assign(baked.spaces.begin() + first, baked.spaces.begin() + last + 1);
    cropped.loop = baked.loop && first == 0 && last == baked.frameCount() - 1;
    if (baked.time(last) != last / baked.rate) // the clip's end, off the grid
        cropped.lastTime = baked.time(last) - baked.time(first);
    cropped.restsAtStart = baked.restsAtStart && first == 0;
    cropped.restsAtEnd = baked.restsAtEnd && last == baked.frameCount() - 1;
    return cropped;
}

} // namespace marionette
