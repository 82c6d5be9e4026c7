#pragma once
// Self-collision avoidance around the whole-body solver: an inequality d ≥ margin for every
// checked link pair (collision.hpp), above the user's tasks, handled by an active set. A pair
// closer than the influence distance is watched; when the solved pose brings it inside the
// margin, a one-dimensional constraint joins the stack at a new top level (the user's levels
// move down by one): the pair's witness point on the first link is held the margin away from
// the witness point on the second along their normal (Kanoun's inequality tasks as an active
// set). The solve is repeated until no watched pair is inside the margin (at most a few rounds;
// a pair still inside has its constraint moved to its new witness points);
// constraints are dropped again at the next call, so a pair moving apart is released.
//
// Distances in metres.

#include "marionette/bake.hpp"
#include "marionette/collision.hpp"
#include "marionette/solver.hpp"

#include <limits>
#include <memory>
#include <string>

namespace marionette {

struct AvoidanceSettings {
    double margin = 0.01;    // m
    double influence = 0.05; // m, > margin
    int maxRounds = 8;       // solves per call at most
};

struct ClosestPair {
    double distance = std::numeric_limits<double>::infinity(); // m; infinity when no pair is within the influence distance
    int first = -1, second = -1; // link indices
    Eigen::Vector3d pointOnFirst = Eigen::Vector3d::Zero();  // the pair's witness points, root link frame (m)
    Eigen::Vector3d pointOnSecond = Eigen::Vector3d::Zero();
    int constraints = 0;         // active constraints in the final solve
    int rounds = 0;              // solves made
};

// The closest checked pair at q within `within` metres (distance infinity when none).
ClosestPair closestPair(const Model& model, const CollisionModel& collision, KinematicsData& data, CollisionData& workspace, const Eigen::VectorXd& q,
                        double within);

// A solver that keeps every checked pair at least the margin apart.
class AvoidingSolver {
public:
    AvoidingSolver(std::shared_ptr<const Model> model, std::shared_ptr<const CollisionModel> collision, AvoidanceSettings settings);
    ~AvoidingSolver();

    Result<SolveResult> solve(const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options = {});
    // of the last solve
    const ClosestPair& closest() const { return m_closest; }
    std::string pairName(const ClosestPair& pair) const;

private:
    std::shared_ptr<const Model> m_model;
    std::shared_ptr<const CollisionModel> m_collision;
    AvoidanceSettings m_settings;
    Solver m_solver;
    KinematicsData m_data;
    std::unique_ptr<CollisionData> m_workspace;
    std::vector<PairDistance> m_distances;
    TaskStack m_stack; // the user's tasks one level down, and the constraints at level 1
    ClosestPair m_closest;
};

struct Project;
// The margin and influence distance the project asks for.
AvoidanceSettings avoidanceSettingsOf(const Project& project);

// Wraps an AvoidingSolver (which must outlive the function) for bakeClip.
SolveFunction avoidingSolverFunction(AvoidingSolver& solver);

} // namespace marionette
