// Baking a clip into a joint trajectory.

#include "marionette/bake.hpp"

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

int frameCountOf(const Clip& clip, double rate)
{
    return static_cast<int>(std::floor(clip.playbackDuration() * rate + 1e-9)) + 1;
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

    const int frames = frameCountOf(clip, rate);
    const int dofs = model.dofCount();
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
    for (const int j : model.dofJoints)
        baked.jointNames.push_back(model.joints[j].name);
    for (const Task& task : reference.tasks)
        baked.taskIds.push_back(task.id);
    baked.positions.resize(dofs, frames);
    baked.velocities.setZero(dofs, frames);
    baked.accelerations.setZero(dofs, frames);
    baked.residuals.setConstant(taskCount, frames, std::numeric_limits<double>::quiet_NaN());
    baked.spaces.assign(frames, InterpolationSpace::Joint);

    // the workspace of the whole bake, set up once
    ClipEvaluation frame;
    frame.stack = reference;
    KinematicsData data(model);
    std::vector<Eigen::VectorXd> errors(taskCount);
    for (int t = 0; t < taskCount; ++t)
        errors[t].resize(reference.tasks[t].dimension(model));

    for (int i = 0; i < frames; ++i) {
        // the frame as the editor shows it: one evaluator, one seeding rule, no clock
        const double clipTime = std::min(clip.duration, baked.time(i) * clip.speed);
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
            baked.velocities.col(i) = frame.qd * clip.speed;
            baked.accelerations.col(i) = frame.qdd * (clip.speed * clip.speed);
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

    // solved frames: velocities and accelerations by central differences of the positions
    const double dt = 1.0 / rate;
    auto column = [&](int f) -> Eigen::VectorXd {
        if (baked.loop) // the last frame repeats the first
            f = f < 0 ? f + frames - 1 : f >= frames ? f - frames + 1 : f;
        return baked.positions.col(std::clamp(f, 0, frames - 1));
    };
    for (int i = 0; i < frames; ++i) {
        if (baked.spaces[i] != InterpolationSpace::Task || frames < 3)
            continue;
        int c = i;
        if (!baked.loop)
            c = std::clamp(i, 1, frames - 2); // one-sided at the ends
        const Eigen::VectorXd previous = column(c - 1), current = column(c), next = column(c + 1);
        if (!baked.loop && i != c)
            baked.velocities.col(i) = i == 0 ? Eigen::VectorXd((current - previous) / dt) : Eigen::VectorXd((next - current) / dt);
        else
            baked.velocities.col(i) = (next - previous) / (2 * dt);
        baked.accelerations.col(i) = (next - 2 * current + previous) / (dt * dt);
    }
    if (options.startTime > 0.0 || options.endTime < baked.duration()) {
        // the frames inside the range, by their index on the clip's frame grid
        const int first = std::max(0, static_cast<int>(std::ceil(options.startTime * rate - 1e-9)));
        const int last = std::min(frames - 1, static_cast<int>(std::floor(std::min(options.endTime, 1e9) * rate + 1e-9)));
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
    return cropped;
}

} // namespace marionette
