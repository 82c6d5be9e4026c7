// Axis alignment: one axis of a link pointing along a target direction of the base link's
// frame (the thesis's "dimension"). Its two rows are the misalignment's rotation vector in the
// plane perpendicular to the target direction: the turn about the direction itself is free.

#include "support.hpp"

#include <cmath>

namespace marionette::kinds {

namespace {

// the target direction's two orthonormal complements (the rows of the task)
Eigen::Matrix<double, 3, 2> complementBasis(const Eigen::Vector3d& direction)
{
    Eigen::Matrix<double, 3, 2> basis;
    basis.col(0) = direction.unitOrthogonal();
    basis.col(1) = direction.cross(basis.col(0));
    return basis;
}

// misalignment of `current` to `target` (units), as the rotation vector taking one onto the other
Eigen::Vector3d alignmentRotation(const Eigen::Vector3d& current, const Eigen::Vector3d& target)
{
    const Eigen::Vector3d cross = current.cross(target);
    const double sine = cross.norm();
    const double cosine = current.dot(target);
    const double angle = std::atan2(sine, cosine);
    if (sine > 1e-12)
        return cross * (angle / sine);
    if (cosine > 0.0)
        return cross; // aligned: first order
    return angle * target.unitOrthogonal(); // antipodal: any axis ⊥ target turns it back
}

class AxisAlignmentKind final : public LinkKindBehaviour {
public:
    AxisAlignmentKind()
        : LinkKindBehaviour(TaskKind::AxisAlignment, "axis_alignment", "axis alignment", TaskSubject::Link, ErrorUnit::Angle, TargetDirection)
    {
    }

    int dimension(const Model&, const Task&) const override { return 2; } // the misalignment's rotation vector lies in the plane ⊥ target

    void error(const Model&, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::VectorXd> error, double*) const override
    {
        const Eigen::Vector3d current = inBase(data, task.base, task.link).linear() * task.axisInLink.normalized();
        const Eigen::Vector3d target = task.targetDirection.normalized();
        error.noalias() = complementBasis(target).transpose() * alignmentRotation(current, target);
    }

    void jacobian(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::MatrixXd> jacobian) const override
    {
        // the axis moves with ω × d; the misalignment's rotation vector with (I − d dᵀ) ω = d × (ω × d)
        auto top = scratch(model.dofCount()).topRows<3>();
        const Eigen::Vector3d axis = task.axisInLink.normalized();
        const Eigen::Vector3d current = inBase(data, task.base, task.link).linear() * axis;
        axisJacobian(model, data, task.base, task.link, axis, top);
        Eigen::Matrix3d cross;
        cross << 0, -current.z(), current.y(), current.z(), 0, -current.x(), -current.y(), current.x(), 0;
        const Eigen::Matrix<double, 2, 3> rows = complementBasis(task.targetDirection.normalized()).transpose() * cross;
        jacobian.noalias() = rows * top;
    }

    std::optional<std::string> validate(const Model& model, const Task& task) const override
    {
        if (auto error = validateOnLink(model, task))
            return error;
        if (!task.axisInLink.allFinite() || task.axisInLink.norm() < 1e-9)
            return "link axis is not a finite non-zero vector";
        if (!task.targetDirection.allFinite() || task.targetDirection.norm() < 1e-9)
            return "target direction is not a finite non-zero vector";
        return std::nullopt;
    }

    std::optional<Error> readJson(const StackReader& reader, const nlohmann::json&, const nlohmann::json& target, const std::string& path,
                                  Task& out) const override
    {
        const std::string targetPath = path + ".target";
        if (auto e = reader.need(target, targetPath, "direction"))
            return e;
        if (auto e = reader.vector(target["direction"], targetPath + ".direction", out.targetDirection))
            return e;
        if (out.targetDirection.norm() < 1e-9)
            return reader.error(targetPath + ".direction", "must not be zero");
        out.targetDirection.normalize();
        return std::nullopt;
    }

    void writeJson(const Model& model, const Task& task, nlohmann::json& out, nlohmann::json& target) const override
    {
        out["link"] = model.links[task.link].name;
        out["axis"] = stack_format::vector3(task.axisInLink);
        target["direction"] = stack_format::vector3(task.targetDirection);
    }

    void followConfiguration(const Model& model, const KinematicsData& data, const Eigen::VectorXd&, Task& task) const override
    {
        task.targetDirection = relativeTransform(model, data, task.base, task.link).linear() * task.axisInLink;
    }

    void blendTarget(const TargetBlend& blend, const Task&, Task& task) const override { task.targetDirection = blendDirection(blend); }
};

} // namespace

const TaskKindBehaviour& axisAlignmentKind()
{
    static const AxisAlignmentKind kind;
    return kind;
}

} // namespace marionette::kinds
