// Centre of mass: the whole robot's centre of mass at a target point of the base link's frame
// (m), along the selected axes (usually x/y over a support foot). With two controlled axes it
// may hold a region instead of a point: a convex polygon of offsets from the target, inside
// which the task asks nothing.

#include "support.hpp"

#include <algorithm>
#include <limits>

namespace marionette {

namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// the point of a convex counter-clockwise polygon nearest to `u`, and how deep inside `u` is
// (0 outside or on the edge)
Eigen::Vector2d nearestInPolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& u, double& depth)
{
    bool inside = true;
    double nearest = std::numeric_limits<double>::infinity();
    Eigen::Vector2d best = u;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const Eigen::Vector2d& a = polygon[i];
        const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
        const Eigen::Vector2d edge = b - a;
        if (cross(edge, u - a) < 0.0)
            inside = false;
        const double t = std::clamp((u - a).dot(edge) / std::max(edge.squaredNorm(), 1e-300), 0.0, 1.0);
        const Eigen::Vector2d onEdge = a + t * edge;
        const double distance = (u - onEdge).norm();
        if (distance < nearest) {
            nearest = distance;
            best = onEdge;
        }
    }
    depth = inside ? nearest : 0.0;
    return inside ? u : best;
}

} // namespace

bool validRegion(const Task& task)
{
    if (task.region.empty())
        return true;
    if (task.kind != TaskKind::CenterOfMass || task.linearAxes.count() != 2 || task.region.size() < 3)
        return false;
    const std::size_t n = task.region.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d& a = task.region[i];
        const Eigen::Vector2d& b = task.region[(i + 1) % n];
        const Eigen::Vector2d& c = task.region[(i + 2) % n];
        // convex, counter-clockwise, and the target inside
        if (!a.allFinite() || cross(b - a, c - b) < 0.0 || cross(b - a, -a) < 0.0 || (b - a).norm() < 1e-9)
            return false;
    }
    return true;
}

namespace kinds {

namespace {

class CenterOfMassKind final : public TaskKindBehaviour {
public:
    CenterOfMassKind()
        : TaskKindBehaviour(TaskKind::CenterOfMass, "center_of_mass", "centre of mass", TaskSubject::CenterOfMass, ErrorUnit::Length,
                            TargetPosition)
    {
    }

    int dimension(const Model&, const Task& task) const override { return task.linearAxes.count(); }

    void error(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::VectorXd> error,
               double* regionDepth) const override
    {
        selectVector(task.linearAxes, task.targetPosition - centerOfMass(model, data, task.base), error, 0);
        if (!task.region.empty() && error.size() == 2) {
            // the offset from the target, and the way back into the region
            const Eigen::Vector2d offset = -error.head<2>();
            double depth = 0.0;
            const Eigen::Vector2d allowed = nearestInPolygon(task.region, offset, depth);
            error.head<2>() = allowed - offset;
            if (regionDepth)
                *regionDepth = depth;
        }
    }

    void jacobian(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::MatrixXd> jacobian) const override
    {
        auto top = scratch(model.dofCount()).topRows<3>();
        centerOfMassJacobian(model, data, task.base, top);
        selectJacobian(task.linearAxes, top, jacobian, 0);
    }

    std::optional<std::string> validate(const Model& model, const Task& task) const override
    {
        if (!task.targetPosition.allFinite())
            return "target position is not finite";
        if (model.totalMass <= 0.0)
            return "the robot has no mass";
        if (!validRegion(task))
            return "region is not a convex counter-clockwise polygon around the target, on two controlled axes";
        return std::nullopt;
    }

    // the region (region_m) is read with the members every kind may have, before the target
    std::optional<Error> readJson(const StackReader& reader, const nlohmann::json&, const nlohmann::json& target, const std::string& path,
                                  Task& out) const override
    {
        return readTargetPosition(reader, target, path, out);
    }

    void writeJson(const Model&, const Task& task, nlohmann::json& out, nlohmann::json& target) const override
    {
        out["axes"] = stack_format::selectionToJson(task.linearAxes);
        target["position"] = stack_format::vector3(task.targetPosition);
        if (!task.region.empty()) {
            nlohmann::json region = nlohmann::json::array();
            for (const Eigen::Vector2d& corner : task.region)
                region.push_back({corner.x(), corner.y()});
            out["region_m"] = region;
        }
    }

    void currentTarget(const Model& model, const KinematicsData& data, const Eigen::VectorXd&, const Task& task,
                       TaskTarget& target) const override
    {
        target.position = centerOfMass(model, data, task.base);
    }

    void followConfiguration(const Model& model, const KinematicsData& data, const Eigen::VectorXd&, Task& task) const override
    {
        task.targetPosition = centerOfMass(model, data, task.base);
    }

    void blendTarget(const TargetBlend& blend, const Task&, Task& task) const override { task.targetPosition = blendPosition(blend); }
};

} // namespace

const TaskKindBehaviour& centerOfMassKind()
{
    static const CenterOfMassKind kind;
    return kind;
}

} // namespace kinds

} // namespace marionette
