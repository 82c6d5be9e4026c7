#pragma once
// Random hand targets for a humanoid's default whole-body stack (4 levels: the right sole's pose
// pinned in the left sole's frame | centre of mass x/y where it is at the start | one hand's
// position | rest pose), solved from the start pose, and what a user would notice of each solve:
// its iterations and status, whether it settled (10 more iterations from where it stopped move
// the configuration by less than 1e-9), whether a level ended worse than it started, whether a level ended where a
// step allowed by the levels above still lowers it. Used by tests/bench/bench_reach.
// Lengths in metres in the left sole's frame, angles in radians.

#include <marionette/kinematics.hpp>
#include <marionette/model.hpp>
#include <marionette/solver.hpp>
#include <marionette/tasks.hpp>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace marionette::test {

struct Humanoid {
    std::string name;
    std::string urdf;  // relative to robots/ (bundled) or ../shared/robots (shared)
    bool shared = false;
    std::string leftSole, rightSole, hand;
};

inline std::vector<Humanoid> humanoids()
{
    return {{"kid", "kid/kid.urdf", false, "l_sole", "r_sole", "l_hand"},
            {"wolfgang", "wolfgang/wolfgang_description/urdf/robot.urdf", true, "l_sole", "r_sole", "l_wrist"},
            {"icub", "icub/example-robot-data/robots/icub_description/robots/icub.urdf", true, "l_sole", "r_sole", "l_hand"}};
}

// the zero pose brought inside the joint limits
inline Eigen::VectorXd startPose(const Model& model)
{
    return Eigen::VectorXd::Zero(model.dofCount()).cwiseMax(model.lowerLimits()).cwiseMin(model.upperLimits());
}

inline TaskStack defaultWholeBodyStack(const Model& model, const Humanoid& robot, const Eigen::Vector3d& handTarget)
{
    const Eigen::VectorXd start = startPose(model);
    const int lSole = model.findLink(robot.leftSole);
    KinematicsData data(model);
    forwardKinematics(model, data, start);
    const Eigen::Isometry3d sole = data.linkInRoot[lSole].inverse();
    Task foot;
    foot.id = "right_foot";
    foot.kind = TaskKind::Pose;
    foot.level = 1;
    foot.base = lSole;
    foot.link = model.findLink(robot.rightSole);
    const Eigen::Isometry3d pinned = sole * data.linkInRoot[foot.link];
    foot.targetPosition = pinned.translation();
    foot.targetOrientation = Eigen::Quaterniond(pinned.linear());
    Task balance;
    balance.id = "com";
    balance.kind = TaskKind::CenterOfMass;
    balance.level = 2;
    balance.base = lSole;
    balance.linearAxes = AxisSelection::line(2); // x and y
    balance.targetPosition = centerOfMass(model, data, lSole);
    Task hand;
    hand.id = "hand";
    hand.kind = TaskKind::Position;
    hand.level = 3;
    hand.base = lSole;
    hand.link = model.findLink(robot.hand);
    hand.targetPosition = handTarget;
    Task rest;
    rest.id = "rest";
    rest.kind = TaskKind::Posture;
    rest.level = 4;
    rest.restPose = start;
    rest.weight = 0.1;
    TaskStack stack;
    stack.tasks = {foot, balance, hand, rest};
    return stack;
}

// 2 × count targets: `count` within 0.4 D of the hand's start position (reachable or just out of
// reach), `count` between 2 D and 3 D from the left sole (out of reach), D the farthest any link
// origin is from the left sole at the start pose (about the robot's height)
inline std::vector<Eigen::Vector3d> handTargets(const Model& model, const Humanoid& robot, int count, unsigned seed)
{
    KinematicsData data(model);
    forwardKinematics(model, data, startPose(model));
    const Eigen::Isometry3d sole = data.linkInRoot[model.findLink(robot.leftSole)].inverse();
    double extent = 0.0;
    for (int link = 0; link < model.linkCount(); ++link)
        extent = std::max(extent, (sole * data.linkInRoot[link].translation()).norm());
    const Eigen::Vector3d hand = sole * data.linkInRoot[model.findLink(robot.hand)].translation();
    std::mt19937 random(seed);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto direction = [&] {
        const Eigen::Vector3d v(normal(random), normal(random), normal(random));
        return Eigen::Vector3d(v.normalized());
    };
    std::vector<Eigen::Vector3d> targets;
    for (int i = 0; i < count; ++i) {
        targets.push_back(hand + 0.4 * extent * std::cbrt(unit(random)) * direction());
        targets.push_back((2.0 + unit(random)) * extent * direction());
    }
    return targets;
}

// √(Σ w‖e‖²) of the enabled tasks of one level at q, from taskError alone
inline double levelValue(const Model& model, KinematicsData& data, const TaskStack& stack, const Eigen::VectorXd& q, int level)
{
    forwardKinematics(model, data, q);
    double sum = 0.0;
    for (const Task& task : stack.tasks) {
        if (!task.enabled || task.level != level)
            continue;
        Eigen::VectorXd error(task.dimension(model));
        taskError(model, data, task, error);
        sum += task.weight * error.squaredNorm();
    }
    return std::sqrt(sum);
}

struct SweepCase {
    Eigen::Vector3d target;
    SolveStatus status = SolveStatus::Converged;
    int iterations = 0;
    double timeMs = 0.0;
    double lastMotion = 0.0;   // max |Δq| over 10 more iterations from the end (rad or m)
    bool settled = true;       // converged, or lastMotion < 1e-9
    int worseLevel = 0;        // a level that ended worse than it started while no level above improved; 0 if none
    int descentLevel = 0;      // a level a step allowed by the levels above still lowers; 0 if none
    double handResidual = 0.0; // m
};

// Whether a step along the descent direction of level k, projected into the nullspace of the
// levels above (and off the joints at a limit), lowers level k by more than a relative 1e-6
// while no level above grows by more than 1e-13: the end is then no stationary point of level k.
inline bool descentLeft(const Model& model, KinematicsData& data, const TaskStack& stack, const Eigen::VectorXd& q, int k, int levels)
{
    const int n = model.dofCount();
    const Eigen::VectorXd lower = model.lowerLimits(), upper = model.upperLimits();
    forwardKinematics(model, data, q);
    Eigen::MatrixXd above(0, n);
    Eigen::MatrixXd jk(0, n);
    Eigen::VectorXd ek(0);
    for (const Task& task : stack.tasks) {
        if (!task.enabled || task.level > k)
            continue;
        const int dim = task.dimension(model);
        Eigen::MatrixXd j(dim, n);
        Eigen::VectorXd e(dim);
        taskJacobian(model, data, task, j);
        taskError(model, data, task, e);
        const double w = std::sqrt(task.weight);
        Eigen::MatrixXd& into = task.level < k ? above : jk;
        into.conservativeResize(into.rows() + dim, n);
        into.bottomRows(dim) = w * j;
        if (task.level == k) {
            ek.conservativeResize(ek.size() + dim);
            ek.tail(dim) = w * e;
        }
    }
    for (int i = 0; i < n; ++i)
        if (q[i] <= lower[i] + 1e-12 || q[i] >= upper[i] - 1e-12) {
            above.conservativeResize(above.rows() + 1, n);
            above.bottomRows(1).setZero();
            above(above.rows() - 1, i) = 1.0; // a joint at its limit is held
        }
    Eigen::VectorXd g = jk.transpose() * ek; // −gradient of ½‖e‖² (e = target − current)
    if (above.rows() > 0) {
        Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(above);
        g -= cod.pseudoInverse() * (above * g);
    }
    if (!(g.norm() > 0.0))
        return false;
    g.normalize();
    std::vector<double> before(levels + 1);
    for (int level = 1; level <= levels; ++level)
        before[level] = levelValue(model, data, stack, q, level);
    for (double t = 1e-1; t >= 1e-8; t *= 0.1) {
        const Eigen::VectorXd trial = (q + t * g).cwiseMax(lower).cwiseMin(upper);
        bool aboveHeld = true;
        for (int level = 1; level < k && aboveHeld; ++level)
            aboveHeld = levelValue(model, data, stack, trial, level) <= before[level] + 1e-13;
        if (aboveHeld && levelValue(model, data, stack, trial, k) < before[k] * (1.0 - 1e-6))
            return true;
    }
    return false;
}

inline SweepCase sweepCase(Solver& solver, const Model& model, const Humanoid& robot, const Eigen::Vector3d& target, const SolverOptions& options = {})
{
    const TaskStack stack = defaultWholeBodyStack(model, robot, target);
    const Eigen::VectorXd start = startPose(model);
    KinematicsData data(model);
    SweepCase out;
    out.target = target;
    const auto result = solver.solve(stack, start, options);
    if (!result.ok())
        return out;
    out.status = result->status;
    out.iterations = result->iterations;
    out.timeMs = result->timeMs;
    for (const TaskReport& task : result->tasks)
        if (task.id == "hand")
            out.handResidual = task.residual;
    // 10 more iterations from where the solve stopped: a settled solve returns a fixed point
    SolverOptions further = options;
    further.maxIterations = 10;
    const auto after = solver.solve(stack, result->q, further);
    out.lastMotion = after.ok() ? (after->q - result->q).lpNorm<Eigen::Infinity>() : INFINITY;
    out.settled = result->status == SolveStatus::Converged || out.lastMotion < 1e-9;
    bool aboveImproved = false;
    for (int level = 1; level <= 4; ++level) {
        const double first = levelValue(model, data, stack, start, level);
        const double last = levelValue(model, data, stack, result->q, level);
        if (!aboveImproved && last > first + 1e-9 && out.worseLevel == 0)
            out.worseLevel = level;
        aboveImproved |= last < first - 1e-9;
    }
    if (result->status == SolveStatus::ClosestReachable)
        for (int level = 1; level <= 4 && out.descentLevel == 0; ++level)
            if (descentLeft(model, data, stack, result->q, level, 4))
                out.descentLevel = level;
    return out;
}

} // namespace marionette::test
