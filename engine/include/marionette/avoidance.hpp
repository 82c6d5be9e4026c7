#pragma once
// Self-collision avoidance around the whole-body solver: an inequality d ≥ margin for every
// checked link pair (collision.hpp), above the user's tasks but below the support pins of a
// standing robot (a collision is never avoided by lifting a foot). The stack is solved first as it
// is; if the solution brings a pair inside its margin, every pair within the influence distance
// joins a new level as a one-sided constraint (Kanoun's inequality tasks, Task::oneSided): the
// pair's distance at least its margin, its row the distance's gradient. A constraint whose pair
// keeps its margin has zero rows and leaves the user's tasks free, like the balance region; one
// whose pair is inside it pushes the pair a millimetre beyond. The stack is solved again
// from the seed, the constraints re-linearised at the pairs' witness points after every
// kinematics pass (SolverOptions::beforeTasks), and again with the pairs that solution brings
// near, at most a few rounds. Constraints are dropped at the next call.
//
// A pair that sits closer than the margin at the stack's rest pose (the sample projects' hips and
// thighs, 4.7 mm apart) is kept no closer than it is there, rather than pushed apart: turning
// avoidance on leaves the rest pose as the user made it.
//
// Distances in metres.

#include "marionette/bake.hpp"
#include "marionette/collision.hpp"
#include "marionette/solver.hpp"

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace marionette {

struct AvoidanceSettings {
    double margin = 0.01;    // m
    double influence = 0.05; // m, > margin
    int maxRounds = 8;       // solves per call at most
    // links the robot stands on (its feet; empty for an arm): the level of the tasks that pin
    // them stays above the constraints
    std::vector<int> supportLinks;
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

// The margin each checked pair is kept at, by pair index: the settings' margin, or a tenth of a
// millimetre less than the pair's distance at `restPose` where that is smaller (m; negative for a
// pair overlapping there).
std::vector<double> pairMargins(const Model& model, const CollisionModel& collision, const AvoidanceSettings& settings, const Eigen::VectorXd& restPose);

// A solver that keeps every checked pair at least its margin apart (pairMargins at the stack's
// rest pose, the zero pose when it has none).
class AvoidingSolver {
public:
    AvoidingSolver(std::shared_ptr<const Model> model, std::shared_ptr<const CollisionModel> collision, AvoidanceSettings settings);
    ~AvoidingSolver();

    Result<SolveResult> solve(const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options = {});
    // of the last solve
    const ClosestPair& closest() const { return m_closest; }
    // the margins of the last solve, by pair index (pairMargins)
    const std::vector<double>& margins() const { return m_margins; }
    std::string pairName(const ClosestPair& pair) const;

private:
    std::shared_ptr<const Model> m_model;
    std::shared_ptr<const CollisionModel> m_collision;
    AvoidanceSettings m_settings;
    Solver m_solver;
    KinematicsData m_data;
    std::unique_ptr<CollisionData> m_workspace;
    std::vector<PairDistance> m_distances;
    std::vector<int> m_constrained;          // pairs with a constraint, in the order of their tasks
    std::vector<PairDistance> m_refreshed;   // their distances at the solver's last kinematics
    TaskStack m_stack; // the user's tasks, those below the constraints' level one down, and the constraints
    std::vector<double> m_margins; // pairMargins at m_marginsRest
    Eigen::VectorXd m_marginsRest;
    const std::vector<double>& marginsFor(const TaskStack& stack);
    // a constraint's point, normal and target from its pair's witness points at `data`
    void placeConstraint(Task& constraint, const KinematicsData& data, const PairDistance& distance, double margin) const;
    ClosestPair m_closest;
};

struct Project;
struct RobotRoles;
// The links a robot with these roles stands on: its feet (none for an arm).
std::vector<int> supportLinksOf(const RobotRoles& roles);
// The margin and influence distance the project asks for, and the feet of its robot setup (or of
// the roles detectRoles finds when it has none).
AvoidanceSettings avoidanceSettingsOf(const Project& project, const Model& model);

// Wraps an AvoidingSolver (which must outlive the function) for bakeClip.
SolveFunction avoidingSolverFunction(AvoidingSolver& solver);

} // namespace marionette
