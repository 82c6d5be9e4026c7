#pragma once
// The whole-body inverse-kinematics solver: a prioritised stack of tasks solved by damped least
// squares through the SVD (thesis eq. 3.24), lower levels in the nullspace of all higher ones
// with the optimal (J N)† and its N³ stabilisation (eq. 5.6–5.10, listing 5.2), joint limits
// by clamping and handing the remaining error to the free joints (ch. 7), and damping per singular
// direction, and Newton steps for levels that converge linearly (developer guide).

#include "marionette/kinematics.hpp"
#include "marionette/model.hpp"
#include "marionette/result.hpp"
#include "marionette/tasks.hpp"

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace marionette {

struct SolverOptions {
    int maxIterations = 200;
    double tolerance = 1e-6;      // converged when every task's residual is below (m or rad)
    double timeBudgetMs = std::numeric_limits<double>::infinity();
    // per degree of freedom; empty means the URDF limits. Must lie inside the URDF's.
    Eigen::VectorXd lowerLimits;  // rad or m
    Eigen::VectorXd upperLimits;  // rad or m
    Eigen::VectorXd jointWeights; // the thesis's W (eq. 3.5) as a diagonal; empty means all 1
    std::vector<bool> locked;     // per degree of freedom; empty means none locked
    // closes every closing_<name>_1 / closing_<name>_2 pair of the model (loopClosureTasks at the
    // zero pose) unless the stack already has a loop-closure task for that pair
    bool closeLoops = true;
    // a level that converges linearly (a target out of reach, an optimum at a singularity) takes
    // Newton steps with the finite-difference Hessian of its Lagrangian once Gauss–Newton slows
    bool newtonSteps = true;
    // Called after every forward-kinematics pass of the solve, before the tasks' errors and
    // Jacobians are taken there: a caller re-linearises tasks of a stack it owns at the new
    // kinematics (avoidance.hpp moves its self-collision constraints to each pair's witness
    // points at that configuration, so that their error is the pair's true distance). It may
    // change the tasks' targets, points and axes, never their kinds or dimensions; the stack
    // must outlive the solve. No Newton steps are taken while it is set (their finite-difference
    // Hessians would not see it).
    std::function<void(const KinematicsData&)> beforeTasks;
};

enum class SolveStatus {
    Converged,            // every enabled task within tolerance
    ClosestReachable,     // stalled: some target is out of reach, the residual no longer falls
    LimitedByJointLimits, // stalled with joints at their limits holding a task back
    BudgetExhausted,      // iteration or time budget spent while still improving
};

std::string_view toString(SolveStatus status);

struct TaskReport {
    std::string id;
    int level = 0;
    double residual = 0.0; // norm of the task's selected error (m, rad, or mixed for poses)
};

struct LevelReport {
    int level = 0;           // the tasks' level; 0 for the loop closures
    int rows = 0;            // stacked task dimensions
    int rank = 0;            // numerical rank of the level's Jacobian within the nullspace above
    double rankDefect = 0.0; // rows − trace of the damped range projector (section 3.4, eq. 3.27)
};

struct SolveResult {
    Eigen::VectorXd q;       // one value per degree of freedom (rad or m), inside the limits
    SolveStatus status = SolveStatus::Converged;
    int iterations = 0;
    double timeMs = 0.0;
    std::vector<TaskReport> tasks;   // enabled tasks, in stack order
    std::vector<LevelReport> levels; // in priority order, loop closures first
    // why the budget ran out before the solve could finish what it had started (empty otherwise):
    // a step too costly for what was left of the time budget
    std::string note;
};

// The solver and its workspace for one model. Not thread-safe: use one per thread.
class Solver {
public:
    explicit Solver(std::shared_ptr<const Model> model);
    ~Solver();
    Solver(Solver&&) noexcept;
    Solver& operator=(Solver&&) noexcept;

    const Model& model() const;

    // Solves the stack from `seed`. Rejects (with an error naming the task) a NaN or infinite
    // target, weight or seed, an unknown link or joint, and options of the wrong size.
    Result<SolveResult> solve(const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options = {});

    // The step the given level (a task level, or 0 for the loop closures) takes at q in the first
    // iteration, before the step-size control: the damped least-squares step of its tasks in the
    // nullspace of all levels above (with N³, eq. 5.9), inside the joint limits, the free joints
    // taking over what the clamped ones leave. One value per degree of freedom (rad or m).
    Result<Eigen::VectorXd> levelStep(const TaskStack& stack, const Eigen::VectorXd& q, int level, const SolverOptions& options = {});

private:
    std::optional<Error> prepare(const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options, int& lastGroup,
                                 std::string* unaffordable);
    struct Workspace;
    std::shared_ptr<const Model> m_model;
    std::unique_ptr<Workspace> m_workspace;
};

} // namespace marionette
