// The clip evaluator shared by the editor's preview and the bake.

#include "marionette/evaluate.hpp"

#include "marionette/bake.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace marionette {

std::optional<Error> evaluateClip(const Project& project, const Model& model, const Clip& clip, double clipTime, const SolveFunction& solve,
                                  ClipEvaluation& out, const EvaluateOptions& options)
{
    const std::string what = "clip '" + clip.name + "'";
    if (clip.keyframes.empty())
        return Error{"", what, "has no keyframes"};
    if (std::isnan(clipTime))
        return Error{"", what, "the time to evaluate is not a number"};
    clipTime = std::clamp(clipTime, 0.0, clip.duration);

    // the targets: the project's tasks with the clip's interpolated targets and active tasks
    const TaskStack& reference = project.stack.stack;
    bool sameTasks = out.stack.tasks.size() == reference.tasks.size();
    for (std::size_t i = 0; sameTasks && i < reference.tasks.size(); ++i)
        sameTasks = out.stack.tasks[i].id == reference.tasks[i].id && out.stack.tasks[i].kind == reference.tasks[i].kind;
    if (!sameTasks)
        out.stack = reference; // the workspace is set up once per stack, then only its targets change
    applyKeyframes(clip, clipTime, reference, out.stack);

    // the pose: the joint-space interpolation, which also seeds a task-space frame
    sampleJointSpace(clip, clipTime, out.q, &out.qd, &out.qdd);
    if (out.q.size() != model.dofCount())
        return Error{"", what, "its keys hold " + std::to_string(out.q.size()) + " joint values for a robot with " + std::to_string(model.dofCount())};
    out.solved = false;
    out.finished = true;
    out.solve.reset();
    if (!solvedAt(clip, clipTime))
        return std::nullopt;
    if (!solve)
        return Error{"", what, "has task-space segments but no solver was given"};
    SolverOptions solverOptions = project.stack.options;
    solverOptions.timeBudgetMs = options.timeBudgetMs;
    auto solved = solve(out.stack, out.q, solverOptions);
    if (!solved)
        return Error{"", what, "the solver failed: " + solved.error().message()};
    out.q = solved->q;
    out.qd.setZero();
    out.qdd.setZero();
    out.solved = true;
    // a solve cut short by the clock (not by the iteration limit the bake shares) is unfinished
    out.finished = !(solved->status == SolveStatus::BudgetExhausted && solved->iterations < solverOptions.maxIterations);
    out.solve = std::move(solved.value());
    return std::nullopt;
}

} // namespace marionette
