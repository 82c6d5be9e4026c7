#pragma once
// The clip evaluator: the pose and the targets a clip gives at one clip time. Scrubbing, playback,
// onion skin, ghosts, `render --clip`, `bake` and `check` all call it, so the pose shown at a frame
// is the pose baked there.
//
// The seeding rule: a solved (task-space) frame is solved from the joint-space interpolation at its
// own time, never from the frame before. Every frame is then a function of the clip and the time
// alone, whatever order frames are asked for in (scrubbing backwards, jumping, baking).

#include "marionette/model.hpp"
#include "marionette/motion.hpp"
#include "marionette/project.hpp"
#include "marionette/solver.hpp"

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <optional>

namespace marionette {

// Solves one stack from a seed; usually Solver::solve (see solverFunction in bake.hpp).
using SolveFunction = std::function<Result<SolveResult>(const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options)>;

// What evaluateClip writes; reuse one across frames so that nothing is allocated per frame.
struct ClipEvaluation {
    Eigen::VectorXd q;   // rad or m per degree of freedom
    Eigen::VectorXd qd;  // clip-time derivatives (rad/s or m/s); joint-space frames only
    Eigen::VectorXd qdd; // rad/s² or m/s²; joint-space frames only
    // the project's tasks with the clip's targets and active tasks at that time; kept from call to
    // call while its task ids and kinds match the project's (clear it after editing the tasks)
    TaskStack stack;
    bool solved = false; // a task-space frame: q was solved for the targets
    // false when a time budget stopped the solver before it finished (the GUI's preview): such a
    // frame is not the baked one and is shown as unfinished until evaluated without a budget
    bool finished = true;
    std::optional<SolveResult> solve; // the solve of a task-space frame
};

struct EvaluateOptions {
    // ms; infinite for the exact frame (bake, check, render, the idle GUI)
    double timeBudgetMs = std::numeric_limits<double>::infinity();
};

// Evaluates `clip` at clip time `clipTime` (clamped into the clip) into `out`. `solve` may be empty
// when the frame is in joint space. Errors: a clip without keys, keys that do not fit the model,
// no solver for a task-space frame, or the solver's own error.
std::optional<Error> evaluateClip(const Project& project, const Model& model, const Clip& clip, double clipTime, const SolveFunction& solve,
                                  ClipEvaluation& out, const EvaluateOptions& options = {});

} // namespace marionette
