// Self-collision avoidance: one-sided distance constraints in the stack, re-linearised at every kinematics pass.

#include "marionette/avoidance.hpp"

#include "marionette/project.hpp"
#include "marionette/setup.hpp"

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
constexpr double kPushBeyond = 1e-3; // m: how far beyond the margin a constraint pushes a pair inside it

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

std::vector<double> pairMargins(const Model& model, const CollisionModel& collision, const AvoidanceSettings& settings, const Eigen::VectorXd& restPose)
{
    std::vector<double> margins(collision.pairs.size(), settings.margin);
    KinematicsData data(model);
    CollisionData workspace(collision);
    forwardKinematics(model, data, restPose);
    placeShapes(collision, data, workspace);
    std::vector<PairDistance> distances;
    pairDistances(collision, workspace, settings.margin + 1e-4, distances);
    // a pair closer than its margin at rest (the samples' hips and thighs, 4.7 mm apart) is kept
    // no closer than a tenth of a millimetre less than it is there
    constexpr double below = 1e-4;
    for (const PairDistance& d : distances)
        if (d.distance < margins[d.pair] + below)
            margins[d.pair] = std::min(margins[d.pair], d.distance - below);
    return margins;
}

const std::vector<double>& AvoidingSolver::marginsFor(const TaskStack& stack)
{
    // once per rest pose: a drag solves with the same one, and compares it without a copy
    const int n = m_model->dofCount();
    const Task* rest = stack.restPoseTask(n);
    const bool same = rest ? m_marginsRest.size() == n && m_marginsRest == rest->restPose
                           : m_marginsRest.size() == n && m_marginsRest.isZero(0.0);
    if (m_margins.empty() || !same) {
        m_marginsRest = rest ? rest->restPose : Eigen::VectorXd::Zero(n);
        m_margins = pairMargins(*m_model, *m_collision, m_settings, m_marginsRest);
    }
    return m_margins;
}

void AvoidingSolver::placeConstraint(Task& constraint, const KinematicsData& data, const PairDistance& d, double margin) const
{
    const CollisionPair& pair = m_collision->pairs[std::size_t(d.pair)];
    const Eigen::Isometry3d& firstInRoot = data.linkInRoot[pair.first];
    const Eigen::Isometry3d& secondInRoot = data.linkInRoot[pair.second];
    // the normal from the second link's witness to the first's (penetrating: reversed)
    Eigen::Vector3d normal = d.pointOnFirst - d.pointOnSecond;
    if (!std::isfinite(d.distance) || normal.norm() < 1e-9) {
        // out of reach of the query, or witness points that give no direction: nothing asked,
        // the plane a metre behind the point (its rows are zero)
        constraint.pointInLink = Eigen::Vector3d::Zero();
        constraint.linearAxes = AxisSelection::axis(0);
        constraint.targetPosition = secondInRoot.inverse() * firstInRoot.translation() - Eigen::Vector3d::UnitX();
        return;
    }
    normal.normalize();
    if (d.distance < 0)
        normal = -normal;
    constraint.pointInLink = firstInRoot.inverse() * d.pointOnFirst;
    const Eigen::Vector3d normalInSecond = secondInRoot.linear().transpose() * normal;
    constraint.linearAxes = AxisSelection::axis(0, frameAlong(normalInSecond));
    // the point on the first link along the normal, from the second's witness: the distance.
    // It asks nothing down to the margin; inside it, it pushes the pair out to a millimetre
    // beyond, so that the levels below can move the pair by the second-order drift of their
    // steps (the witness points slide) without the step-size control reading it as the
    // constraint's level growing
    constraint.targetPosition = secondInRoot.inverse() * d.pointOnSecond + (margin + kPushBeyond) * normalInSecond;
    constraint.oneSidedSlack = kPushBeyond;
}

Result<SolveResult> AvoidingSolver::solve(const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options)
{
    const Model& model = *m_model;
    const std::vector<double>& margins = marginsFor(stack);
    // the constraints' level: right below the support pins (a standing robot's feet: a
    // self-collision is never avoided by lifting a foot), else above every task; the user's
    // levels below it move one down
    int support = 0;
    for (const Task& task : stack.tasks)
        if (task.enabled && task.kind != TaskKind::LoopClosure &&
            std::find(m_settings.supportLinks.begin(), m_settings.supportLinks.end(), task.link) != m_settings.supportLinks.end())
            support = support == 0 ? task.level : std::min(support, task.level);
    const int constraintLevel = support + 1;
    m_stack.tasks = stack.tasks;
    for (Task& task : m_stack.tasks)
        if (task.kind != TaskKind::LoopClosure && task.level >= constraintLevel)
            ++task.level;
    const std::size_t userTasks = m_stack.tasks.size();
    m_constrained.clear(); // pair indices with a constraint, in the order of their tasks
    m_closest = ClosestPair{};
    Result<SolveResult> solved = Error{"", "", "no solve was made"};
    // The constraints follow the solve: after every kinematics pass they move to their pairs'
    // witness points there, so that each one's error is its pair's true shortfall from the
    // margin and its row the distance's gradient (a nonlinear inequality the solver's line search
    // measures as it is, not a plane fixed where a previous solve ended).
    SolverOptions constrainedOptions = options;
    constrainedOptions.beforeTasks = [this, userTasks, &margins](const KinematicsData& data) {
        placeShapes(*m_collision, data, *m_workspace);
        pairDistances(*m_collision, *m_workspace, m_settings.influence, m_constrained, m_refreshed);
        for (std::size_t c = 0; c < m_constrained.size(); ++c)
            placeConstraint(m_stack.tasks[userTasks + c], data, m_refreshed[c], margins[std::size_t(m_constrained[c])]);
    };
    // the rounds share the caller's time budget (the editor's frame): each gets what is left,
    // and none starts once it is spent
    const auto start = std::chrono::steady_clock::now();
    bool shifted = false; // the last solve was of the shifted stack, with constraints at constraintLevel
    const auto spentMs = [&] { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count(); };
    auto inside = [&](const PairDistance& d) { return d.distance < margins[std::size_t(d.pair)] - kInsideSlack; };
    for (int round = 0; round < m_settings.maxRounds; ++round) {
        if (round > 0 && std::isfinite(options.timeBudgetMs)) {
            constrainedOptions.timeBudgetMs = options.timeBudgetMs - spentMs();
            if (constrainedOptions.timeBudgetMs <= 0.0) {
                // constraints joined that no solve has met yet: the pose is unfinished
                solved->status = SolveStatus::BudgetExhausted;
                solved->note = "the time budget ran out before the self-collision constraints were solved";
                break;
            }
        }
        solved = round == 0 ? m_solver.solve(stack, seed, options) : m_solver.solve(m_stack, seed, constrainedOptions);
        shifted = round > 0;
        ++m_closest.rounds;
        if (!solved)
            return solved;
        forwardKinematics(model, m_data, solved->q);
        placeShapes(*m_collision, m_data, *m_workspace);
        pairDistances(*m_collision, *m_workspace, m_settings.influence, m_distances);
        if (!m_distances.empty()) {
            const auto nearest = std::min_element(m_distances.begin(), m_distances.end(), [](const PairDistance& a, const PairDistance& b) { return a.distance < b.distance; });
            m_closest.distance = nearest->distance;
            m_closest.first = m_collision->pairs[nearest->pair].first;
            m_closest.second = m_collision->pairs[nearest->pair].second;
            m_closest.pointOnFirst = nearest->pointOnFirst;
            m_closest.pointOnSecond = nearest->pointOnSecond;
        }
        if (std::none_of(m_distances.begin(), m_distances.end(), inside))
            break;
        // every pair within the influence distance of this solution joins (those inside, and
        // those the next solve could push inside); a pair already constrained that is still
        // inside could not be kept out by a solve that saw it: another round will not either
        bool joined = false;
        for (const PairDistance& d : m_distances) {
            if (std::find(m_constrained.begin(), m_constrained.end(), d.pair) != m_constrained.end())
                continue;
            const CollisionPair& pair = m_collision->pairs[std::size_t(d.pair)];
            Task constraint;
            constraint.id = "self_collision:" + model.links[pair.first].name + "/" + model.links[pair.second].name;
            constraint.name = constraint.id;
            constraint.kind = TaskKind::Position;
            constraint.level = constraintLevel;
            constraint.base = pair.second;
            constraint.link = pair.first;
            constraint.oneSided = true;
            placeConstraint(constraint, m_data, d, margins[std::size_t(d.pair)]);
            m_stack.tasks.push_back(std::move(constraint));
            m_constrained.push_back(d.pair);
            joined = true;
        }
        m_closest.constraints = static_cast<int>(m_constrained.size());
        if (!joined)
            break;
    }
    // the reports name the user's tasks at their own levels
    if (solved) {
        auto& reports = solved->tasks;
        reports.erase(std::remove_if(reports.begin(), reports.end(), [](const TaskReport& r) { return r.id.rfind("self_collision:", 0) == 0; }), reports.end());
        if (shifted) {
            for (TaskReport& report : reports)
                if (report.level > constraintLevel)
                    --report.level;
            // and the levels are the user's: the constraints' level leaves the report
            auto& levels = solved->levels;
            levels.erase(std::remove_if(levels.begin(), levels.end(), [&](const LevelReport& l) { return l.level == constraintLevel; }), levels.end());
            for (LevelReport& level : levels)
                if (level.level > constraintLevel)
                    --level.level;
        }
    }
    return solved;
}

std::vector<int> supportLinksOf(const RobotRoles& roles)
{
    std::vector<int> links;
    for (const Foot& foot : roles.feet)
        links.push_back(foot.link);
    return links;
}

AvoidanceSettings avoidanceSettingsOf(const Project& project, const Model& model)
{
    AvoidanceSettings settings;
    settings.margin = project.collision.margin;
    settings.influence = project.collision.influence;
    // the project's roles, or those the robot's tree and geometry give
    auto roles = projectRoles(model, project);
    settings.supportLinks = supportLinksOf(roles ? *roles : detectRoles(model));
    return settings;
}

SolveFunction avoidingSolverFunction(AvoidingSolver& solver)
{
    return [&solver](const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options) { return solver.solve(stack, seed, options); };
}

} // namespace marionette
