// The feasibility check of baked clips and the uniform timing fix.

#include "marionette/feasibility.hpp"

#include "marionette/avoidance.hpp"
#include "marionette/collision.hpp"
#include "marionette/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace marionette {

std::string_view toString(ViolationKind kind)
{
    switch (kind) {
    case ViolationKind::PositionLimit: return "position_limit";
    case ViolationKind::VelocityLimit: return "velocity_limit";
    case ViolationKind::AccelerationLimit: return "acceleration_limit";
    case ViolationKind::Balance: return "balance";
    case ViolationKind::LoopClosure: return "loop_closure";
    case ViolationKind::TaskResidual: return "task_residual";
    case ViolationKind::SelfCollision: return "self_collision";
    }
    return "unknown";
}

bool FeasibilityReport::onlyTiming() const
{
    return std::all_of(violations.begin(), violations.end(), [](const Violation& v) {
        return v.kind == ViolationKind::VelocityLimit || v.kind == ViolationKind::AccelerationLimit;
    });
}

int pinLevel(const Project& project)
{
    int top = std::numeric_limits<int>::max();
    for (const Task& task : project.stack.stack.tasks)
        if (task.kind != TaskKind::LoopClosure)
            top = std::min(top, task.level);
    return top;
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points)
{
    // Andrew's monotone chain
    std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    points.erase(std::unique(points.begin(), points.end()), points.end());
    if (points.size() < 3)
        return points;
    auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
    };
    std::vector<Eigen::Vector2d> hull(2 * points.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0)
            --k;
        hull[k++] = points[i];
    }
    for (std::size_t i = points.size() - 1, lower = k + 1; i > 0; --i) {
        while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0)
            --k;
        hull[k++] = points[i - 1];
    }
    hull.resize(k - 1);
    return hull;
}

double signedDistanceInside(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& point)
{
    if (hull.empty())
        return -std::numeric_limits<double>::infinity();
    if (hull.size() == 1)
        return -(point - hull[0]).norm();
    double nearest = std::numeric_limits<double>::infinity();
    bool inside = hull.size() >= 3;
    for (std::size_t i = 0; i < hull.size(); ++i) {
        const Eigen::Vector2d& a = hull[i];
        const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
        const Eigen::Vector2d edge = b - a;
        const double along = std::clamp((point - a).dot(edge) / edge.squaredNorm(), 0.0, 1.0);
        nearest = std::min(nearest, (a + along * edge - point).norm());
        // counter-clockwise: inside is to the left of every edge
        if (edge.x() * (point.y() - a.y()) - edge.y() * (point.x() - a.x()) < 0)
            inside = false;
    }
    return inside ? nearest : -nearest;
}

namespace {

// Collects intervals of consecutive violating frames for one subject.
class IntervalCollector {
public:
    IntervalCollector(std::vector<Violation>& out, const BakedClip& baked, ViolationKind kind, std::string subject, std::string unit)
        : m_out(out), m_baked(baked), m_kind(kind), m_subject(std::move(subject)), m_unit(std::move(unit))
    {
    }
    ~IntervalCollector() { close(); }

    // `excess` > 0 means the frame violates; the worst frame has the largest excess
    void frame(int f, double value, double limit, double excess)
    {
        if (!(excess > 0.0)) {
            close();
            return;
        }
        if (!m_open) {
            m_current = Violation{m_kind, m_subject, f, f, m_baked.time(f), m_baked.time(f), f, m_baked.time(f), value, limit, m_unit};
            m_worstExcess = excess;
            m_open = true;
        }
        m_current.lastFrame = f;
        m_current.endTime = m_baked.time(f);
        if (excess > m_worstExcess) {
            m_worstExcess = excess;
            m_current.worstFrame = f;
            m_current.worstTime = m_baked.time(f);
            m_current.worstValue = value;
            m_current.limit = limit;
        }
    }

    void close()
    {
        if (m_open)
            m_out.push_back(m_current);
        m_open = false;
    }

private:
    std::vector<Violation>& m_out;
    const BakedClip& m_baked;
    ViolationKind m_kind;
    std::string m_subject;
    std::string m_unit;
    Violation m_current;
    double m_worstExcess = 0.0;
    bool m_open = false;
};

std::string formatNumber(double value, int digits = 4)
{
    std::ostringstream text;
    text << std::setprecision(digits) << value;
    return text.str();
}

std::string_view describe(ViolationKind kind)
{
    switch (kind) {
    case ViolationKind::PositionLimit: return "position limit";
    case ViolationKind::VelocityLimit: return "velocity limit";
    case ViolationKind::AccelerationLimit: return "acceleration limit";
    case ViolationKind::Balance: return "balance";
    case ViolationKind::LoopClosure: return "loop closure";
    case ViolationKind::TaskResidual: return "task residual";
    case ViolationKind::SelfCollision: return "self-collision";
    }
    return "";
}

// Every checked link pair at every frame: intervals where a pair is in contact, and the closest
// approach of the whole clip.
void checkSelfCollision(const Project& project, const Model& model, const BakedClip& baked, const CollisionModel& collision, FeasibilityReport& report)
{
    report.collisionChecked = true;
    report.smallestCollisionDistance = std::numeric_limits<double>::infinity();
    const double within = std::max(project.collision.influence, project.collision.margin);
    KinematicsData data(model);
    CollisionData workspace(collision);
    std::vector<PairDistance> distances;
    std::vector<double> perPair(collision.pairs.size());
    // the margins avoidance keeps, when it is on
    std::vector<double> margins;
    if (project.collision.avoid) {
        const Task* rest = project.stack.stack.restPoseTask(model.dofCount());
        AvoidanceSettings settings;
        settings.margin = project.collision.margin;
        margins = pairMargins(model, collision, settings, rest ? rest->restPose : Eigen::VectorXd::Zero(model.dofCount()));
    }
    std::vector<std::vector<double>> byFrame(collision.pairs.size());
    for (int f = 0; f < baked.frameCount(); ++f) {
        forwardKinematics(model, data, baked.positions.col(f));
        placeShapes(collision, data, workspace);
        pairDistances(collision, workspace, within, distances);
        std::fill(perPair.begin(), perPair.end(), std::numeric_limits<double>::infinity());
        for (const PairDistance& d : distances) {
            perPair[d.pair] = d.distance;
            if (!margins.empty() && margins[d.pair] - d.distance > report.marginShortfall) {
                report.marginShortfall = margins[d.pair] - d.distance;
                const CollisionPair& pair = collision.pairs[d.pair];
                report.shortfallPair = model.links[pair.first].name + " / " + model.links[pair.second].name;
            }
            if (d.distance < report.smallestCollisionDistance) {
                report.smallestCollisionDistance = d.distance;
                const CollisionPair& pair = collision.pairs[d.pair];
                report.closestPair = model.links[pair.first].name + " / " + model.links[pair.second].name;
                report.closestTime = baked.time(f);
            }
        }
        for (std::size_t p = 0; p < perPair.size(); ++p)
            byFrame[p].push_back(perPair[p]);
    }
    for (std::size_t p = 0; p < collision.pairs.size(); ++p) {
        const CollisionPair& pair = collision.pairs[p];
        if (!checked(pair.state))
            continue;
        IntervalCollector contact(report.violations, baked, ViolationKind::SelfCollision, model.links[pair.first].name + " / " + model.links[pair.second].name, "m");
        for (int f = 0; f < baked.frameCount(); ++f)
            contact.frame(f, byFrame[p][f], 0.0, -byFrame[p][f]);
    }
    if (!std::isfinite(report.smallestCollisionDistance))
        report.smallestCollisionDistance = within; // no pair came within the influence distance
}

} // namespace

FeasibilityReport checkFeasibility(const Project& project, const Model& model, const BakedClip& baked, const CollisionModel* collision)
{
    FeasibilityReport report;
    report.clipId = baked.clipId;
    report.clipName = baked.clipName;
    report.frames = baked.frameCount();
    report.duration = baked.duration();
    report.rate = baked.rate;
    const int frames = baked.frameCount();
    const int dofs = model.dofCount();
    const SolverOptions& options = project.stack.options;
    const Eigen::VectorXd lower = options.lowerLimits.size() == dofs ? options.lowerLimits : model.lowerLimits();
    const Eigen::VectorXd upper = options.upperLimits.size() == dofs ? options.upperLimits : model.upperLimits();
    constexpr double slack = 1e-9; // rounding, not motion

    double timing = 1.0;
    for (int d = 0; d < dofs; ++d) {
        const Joint& joint = model.joints[model.dofJoints[d]];
        const bool prismatic = joint.type == JointType::Prismatic;
        const std::string unit = prismatic ? "m" : "rad";
        {
            IntervalCollector limits(report.violations, baked, ViolationKind::PositionLimit, joint.name, unit);
            for (int f = 0; f < frames; ++f) {
                const double q = baked.positions(d, f);
                const double below = lower[d] - q, above = q - upper[d];
                limits.frame(f, q, below > above ? lower[d] : upper[d], std::max(below, above) - slack);
            }
        }
        const double vmax = joint.limits.velocity;
        {
            IntervalCollector velocity(report.violations, baked, ViolationKind::VelocityLimit, joint.name, unit + "/s");
            for (int f = 0; f < frames; ++f) {
                const double v = std::abs(baked.velocities(d, f));
                if (std::isfinite(vmax) && vmax > 0.0)
                    timing = std::max(timing, v / vmax);
                velocity.frame(f, v, vmax, v - vmax * (1 + slack) - slack);
            }
        }
        const auto listed = project.feasibility.accelerationLimits.find(joint.name);
        const double amax = listed != project.feasibility.accelerationLimits.end() ? listed->second : project.feasibility.defaultAccelerationLimit;
        {
            IntervalCollector acceleration(report.violations, baked, ViolationKind::AccelerationLimit, joint.name, unit + "/s^2");
            for (int f = 0; f < frames; ++f) {
                const double a = std::abs(baked.accelerations(d, f));
                if (std::isfinite(amax) && amax > 0.0)
                    timing = std::max(timing, std::sqrt(a / amax));
                acceleration.frame(f, a, amax, a - amax * (1 + slack) - slack);
            }
        }
    }
    report.timingFactor = timing;

    // the centre of mass over the support polygon of the feet that carry the robot
    if (!project.contacts.empty()) {
        report.balanceChecked = true;
        report.smallestSupportDistance = std::numeric_limits<double>::infinity();
        KinematicsData data(model);
        const Anchor anchor{baked.anchorLink, baked.anchorInWorld};
        IntervalCollector balance(report.violations, baked, ViolationKind::Balance, "center_of_mass", "m");
        // each sole's outline reduced to its hull once, in its link's frame: a rigid motion and the
        // projection on the ground are affine, so the hull of the moved points is the hull of the moved
        // hull vertices, and each frame costs the hull of a few vertices, not of the whole outline
        std::vector<std::vector<Eigen::Vector2d>> outlines;
        std::vector<int> contactLinks;
        for (const ContactSurface& contact : project.contacts) {
            outlines.push_back(convexHull(contact.polygon));
            contactLinks.push_back(model.findLink(contact.link));
        }
        std::vector<Eigen::Vector2d> points;
        for (int f = 0; f < frames; ++f) {
            const auto supporting = supportingContacts(project, model, [&](int t) { return !std::isnan(baked.residuals(t, f)); });
            forwardKinematics(model, data, baked.positions.col(f));
            placeInWorld(model, data, anchor);
            points.clear();
            for (const int c : supporting) {
                const Eigen::Isometry3d& linkInWorld = data.linkInWorld[contactLinks[c]];
                for (const Eigen::Vector2d& p : outlines[c])
                    points.push_back((linkInWorld * Eigen::Vector3d(p.x(), p.y(), 0.0)).head<2>());
                if (outlines[c].empty())
                    points.push_back(linkInWorld.translation().head<2>());
            }
            const Eigen::Vector3d com = data.linkInWorld[0] * centerOfMass(model, data, 0);
            const double distance = signedDistanceInside(convexHull(points), com.head<2>());
            const double shown = std::isfinite(distance) ? distance : -1.0; // no foot carries the robot
            report.smallestSupportDistance = std::min(report.smallestSupportDistance, shown);
            balance.frame(f, shown, project.feasibility.supportMargin, project.feasibility.supportMargin - shown);
        }
    }

    // residuals: loop closures always, pins always, the other tasks where the frame was solved
    const int top = pinLevel(project);
    for (int t = 0; t < static_cast<int>(baked.taskIds.size()); ++t) {
        const Task* task = project.stack.stack.find(baked.taskIds[t]);
        if (!task || task->kind == TaskKind::Posture)
            continue;
        const bool loop = task->kind == TaskKind::LoopClosure;
        const auto listed = project.feasibility.taskTolerances.find(task->id);
        const double tolerance = loop ? project.feasibility.loopClosureTolerance
                               : listed != project.feasibility.taskTolerances.end() ? listed->second : project.feasibility.taskTolerance;
        IntervalCollector residual(report.violations, baked, loop ? ViolationKind::LoopClosure : ViolationKind::TaskResidual, task->id, "m or rad");
        for (int f = 0; f < frames; ++f) {
            const double r = baked.residuals(t, f);
            const bool checked = !std::isnan(r) && (loop || task->level == top || baked.spaces[f] == InterpolationSpace::Task);
            if (!checked) {
                residual.frame(f, 0.0, tolerance, -1.0);
                continue;
            }
            if (r > report.worstTaskResidual) {
                report.worstTaskResidual = r;
                report.worstTask = task->id;
            }
            residual.frame(f, r, tolerance, r - tolerance);
        }
    }
    if (collision)
        checkSelfCollision(project, model, baked, *collision, report);
    if (!report.balanceChecked)
        report.smallestSupportDistance = 0.0;
    std::stable_sort(report.violations.begin(), report.violations.end(), [](const Violation& a, const Violation& b) {
        return a.kind != b.kind ? a.kind < b.kind : a.subject != b.subject ? a.subject < b.subject : a.firstFrame < b.firstFrame;
    });
    return report;
}

nlohmann::json reportToJson(const FeasibilityReport& report)
{
    nlohmann::json violations = nlohmann::json::array();
    for (const Violation& v : report.violations)
        violations.push_back({{"kind", std::string(toString(v.kind))},
                              {"subject", v.subject},
                              {"first_frame", v.firstFrame},
                              {"last_frame", v.lastFrame},
                              {"start_s", v.startTime},
                              {"end_s", v.endTime},
                              {"worst_frame", v.worstFrame},
                              {"worst_time_s", v.worstTime},
                              {"worst", v.worstValue},
                              {"limit", v.limit},
                              {"unit", v.unit}});
    return {{"clip", {{"id", report.clipId}, {"name", report.clipName}}},
            {"feasible", report.feasible()},
            {"frames", report.frames},
            {"duration_s", report.duration},
            {"rate_hz", report.rate},
            {"worst_task_residual", report.worstTaskResidual},
            {"worst_task", report.worstTask},
            {"balance_checked", report.balanceChecked},
            {"support_distance_m", report.smallestSupportDistance},
            {"timing_factor", report.timingFactor},
            {"collision_checked", report.collisionChecked},
            {"collision_distance_m", report.smallestCollisionDistance},
            {"closest_pair", report.closestPair},
            {"closest_time_s", report.closestTime},
            {"margin_shortfall_m", report.shortfallPair.empty() ? nlohmann::json(nullptr) : nlohmann::json(report.marginShortfall)},
            {"shortfall_pair", report.shortfallPair},
            {"violations", violations}};
}

std::string reportToText(const FeasibilityReport& report)
{
    std::ostringstream text;
    text << "clip '" << report.clipName << "' (" << report.clipId << "): " << report.frames << " frames, " << formatNumber(report.duration)
         << " s at " << formatNumber(report.rate) << " Hz: ";
    if (report.feasible())
        text << "feasible\n";
    else
        text << "NOT feasible, " << report.violations.size() << (report.violations.size() == 1 ? " violation\n" : " violations\n");
    for (const Violation& v : report.violations) {
        text << "  " << describe(v.kind) << "  " << v.subject << "  " << formatNumber(v.startTime) << " s to " << formatNumber(v.endTime)
             << " s (frames " << v.firstFrame << " to " << v.lastFrame << "): worst " << formatNumber(v.worstValue) << " " << v.unit << " at "
             << formatNumber(v.worstTime) << " s, limit " << formatNumber(v.limit) << " " << v.unit << "\n";
    }
    text << "  worst task residual " << formatNumber(report.worstTaskResidual, 3);
    if (!report.worstTask.empty())
        text << " (" << report.worstTask << ")";
    text << "\n";
    if (report.balanceChecked)
        text << "  centre of mass at least " << formatNumber(report.smallestSupportDistance, 3) << " m inside the support polygon\n";
    if (report.collisionChecked) {
        if (report.closestPair.empty())
            text << "  no checked link pair comes within " << formatNumber(report.smallestCollisionDistance, 3) << " m\n";
        else
            text << "  closest link pair " << report.closestPair << ": " << formatNumber(report.smallestCollisionDistance, 3) << " m at "
                 << formatNumber(report.closestTime) << " s\n";
        if (!report.shortfallPair.empty()) {
            if (report.marginShortfall <= 0.0)
                text << "  avoidance: every checked pair keeps its margin\n";
            else
                text << "  avoidance: " << report.shortfallPair << " comes " << formatNumber(report.marginShortfall * 1e3, 2) << " mm inside its margin\n";
        }
    }
    if (report.timingFactor > 1.0)
        text << "  timing: playing " << formatNumber(report.timingFactor, 5)
             << " times slower would meet every velocity and acceleration limit (--fix-timing)\n";
    return text.str();
}

Result<TimingFix> fixTiming(const Project& project, const Model& model, Clip& clip, const SolveFunction& solve, const BakeOptions& options)
{
    TimingFix fix;
    for (int round = 0; round < 6; ++round) {
        auto baked = bakeClip(project, model, clip, solve, options);
        if (!baked)
            return baked.error();
        fix.baked = std::move(baked.value());
        fix.report = checkFeasibility(project, model, fix.baked);
        if (fix.report.timingFactor <= 1.0 + 1e-12 || round == 5)
            break;
        // a hair more than needed: finite-difference derivatives of re-solved frames shift a little
        const double step = fix.report.timingFactor * (1.0 + 1e-3);
        clip.speed /= step;
        fix.factor *= step;
    }
    return fix;
}

} // namespace marionette
