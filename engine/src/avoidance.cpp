// Self-collision avoidance: an active set of one-dimensional distance constraints above the stack.

#include "marionette/avoidance.hpp"

#include "marionette/project.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace marionette {

ClosestPair closestPair(const Model& model, const CollisionModel& collision, KinematicsData& data, CollisionData& workspace, const Eigen::VectorXd& q,
                        double within)
{
    forwardKinematics(model, data, q);
    placeShapes(collision, data, workspace);
    std::vector<PairDistance> distances;
    pairDistances(collision, workspace, within, distances);
    ClosestPair closest;
    for (const PairDistance& d : distances)
        if (d.distance < closest.distance) {
            closest.distance = d.distance;
            closest.first = collision.pairs[d.pair].first;
            closest.second = collision.pairs[d.pair].second;
            closest.pointOnFirst = d.pointOnFirst;
            closest.pointOnSecond = d.pointOnSecond;
        }
    return closest;
}

AvoidingSolver::AvoidingSolver(std::shared_ptr<const Model> model, std::shared_ptr<const CollisionModel> collision, AvoidanceSettings settings)
    : m_model(model), m_collision(std::move(collision)), m_settings(settings), m_solver(model), m_data(*model),
      m_workspace(std::make_unique<CollisionData>(*m_collision))
{
}

AvoidingSolver::~AvoidingSolver() = default;

std::string AvoidingSolver::pairName(const ClosestPair& pair) const
{
    if (pair.first < 0)
        return {};
    return m_model->links[pair.first].name + " / " + m_model->links[pair.second].name;
}

namespace {

constexpr double kInsideSlack = 1e-4; // m: a pair this little inside the margin counts as on it

// An orthonormal frame whose first axis is `normal`.
Eigen::Matrix3d frameAlong(const Eigen::Vector3d& normal)
{
    Eigen::Matrix3d frame;
    frame.col(0) = normal;
    const Eigen::Vector3d helper = std::abs(normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    frame.col(1) = normal.cross(helper).normalized();
    frame.col(2) = normal.cross(frame.col(1));
    return frame;
}

} // namespace

Result<SolveResult> AvoidingSolver::solve(const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options)
{
    const Model& model = *m_model;
    // the user's tasks one level down: level 1 is the constraints'
    m_stack.tasks = stack.tasks;
    for (Task& task : m_stack.tasks)
        if (task.kind != TaskKind::LoopClosure)
            ++task.level;
    const std::size_t userTasks = m_stack.tasks.size();
    std::vector<int> constrained; // pair indices with a constraint
    m_closest = ClosestPair{};
    Result<SolveResult> solved = Error{"", "", "no solve was made"};
    // the constraints are linearised at each round's solution: a level's Newton steps, which
    // follow the curvature of its Lagrangian much further, would slide the links along the
    // constraints' planes into contacts the next round has to catch, and the rounds run out
    SolverOptions gaussNewton = options;
    gaussNewton.newtonSteps = false;
    // the rounds share the caller's time budget (the editor's frame): each gets what is left,
    // and none starts once it is spent
    const auto start = std::chrono::steady_clock::now();
    bool shifted = false; // the last solve was of the shifted stack, with constraints at level 1
    const auto spentMs = [&] { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count(); };
    for (int round = 0; round < m_settings.maxRounds; ++round) {
        if (round > 0 && std::isfinite(options.timeBudgetMs)) {
            gaussNewton.timeBudgetMs = options.timeBudgetMs - spentMs();
            if (gaussNewton.timeBudgetMs <= 0.0) {
                // constraints joined that no solve has met yet: the pose is unfinished
                solved->status = SolveStatus::BudgetExhausted;
                solved->note = "the time budget ran out before the self-collision constraints were solved";
                break;
            }
        }
        solved = m_solver.solve(round == 0 ? stack : m_stack, seed, gaussNewton);
        shifted = round > 0;
        ++m_closest.rounds;
        if (!solved)
            return solved;
        // pairs inside the margin at the solution join the active set
        forwardKinematics(model, m_data, solved->q);
        placeShapes(*m_collision, m_data, *m_workspace);
        pairDistances(*m_collision, *m_workspace, m_settings.influence, m_distances);
        bool added = false;
        double smallest = std::numeric_limits<double>::infinity();
        for (const PairDistance& d : m_distances) {
            smallest = std::min(smallest, d.distance);
            if (d.distance >= m_settings.margin - kInsideSlack)
                continue;
            const CollisionPair& pair = m_collision->pairs[d.pair];
            // the normal from the second link's witness to the first's (penetrating: reversed)
            Eigen::Vector3d normal = d.pointOnFirst - d.pointOnSecond;
            if (normal.norm() < 1e-9)
                continue;
            normal.normalize();
            if (d.distance < 0)
                normal = -normal;
            const Eigen::Isometry3d& firstInRoot = m_data.linkInRoot[pair.first];
            const Eigen::Isometry3d& secondInRoot = m_data.linkInRoot[pair.second];
            Task constraint;
            constraint.id = "self_collision:" + model.links[pair.first].name + "/" + model.links[pair.second].name;
            constraint.name = constraint.id;
            constraint.kind = TaskKind::Position;
            constraint.level = 1;
            constraint.base = pair.second;
            constraint.link = pair.first;
            constraint.pointInLink = firstInRoot.inverse() * d.pointOnFirst;
            const Eigen::Vector3d normalInSecond = secondInRoot.linear().transpose() * normal;
            constraint.linearAxes = AxisSelection::axis(0, frameAlong(normalInSecond));
            constraint.targetPosition = secondInRoot.inverse() * d.pointOnSecond + m_settings.margin * normalInSecond;
            // a pair constrained already is still inside: its constraint moves to the new witnesses
            const auto known = std::find(constrained.begin(), constrained.end(), d.pair);
            if (known != constrained.end())
                m_stack.tasks[userTasks + std::size_t(known - constrained.begin())] = std::move(constraint);
            else {
                m_stack.tasks.push_back(std::move(constraint));
                constrained.push_back(d.pair);
            }
            added = true;
        }
        if (!m_distances.empty()) {
            const auto nearest = std::min_element(m_distances.begin(), m_distances.end(), [](const PairDistance& a, const PairDistance& b) { return a.distance < b.distance; });
            m_closest.distance = nearest->distance;
            m_closest.first = m_collision->pairs[nearest->pair].first;
            m_closest.second = m_collision->pairs[nearest->pair].second;
            m_closest.pointOnFirst = nearest->pointOnFirst;
            m_closest.pointOnSecond = nearest->pointOnSecond;
        }
        m_closest.constraints = static_cast<int>(m_stack.tasks.size() - userTasks);
        if (!added)
            break;
    }
    // the reports name the user's tasks at their own levels
    if (solved) {
        auto& reports = solved->tasks;
        reports.erase(std::remove_if(reports.begin(), reports.end(), [](const TaskReport& r) { return r.id.rfind("self_collision:", 0) == 0; }), reports.end());
        if (shifted) {
            for (TaskReport& report : reports)
                if (report.level > 1)
                    --report.level;
            // and the levels are the user's: the constraints' level 1 leaves the report
            auto& levels = solved->levels;
            levels.erase(std::remove_if(levels.begin(), levels.end(), [](const LevelReport& l) { return l.level == 1; }), levels.end());
            for (LevelReport& level : levels)
                if (level.level > 1)
                    --level.level;
        }
    }
    return solved;
}

AvoidanceSettings avoidanceSettingsOf(const Project& project)
{
    AvoidanceSettings settings;
    settings.margin = project.collision.margin;
    settings.influence = project.collision.influence;
    return settings;
}

SolveFunction avoidingSolverFunction(AvoidingSolver& solver)
{
    return [&solver](const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options) { return solver.solve(stack, seed, options); };
}

} // namespace marionette
