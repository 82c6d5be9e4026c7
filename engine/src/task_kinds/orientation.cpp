// Orientation: a link's frame turned as a target orientation of the base link's frame, about
// the selected axes.

#include "support.hpp"

namespace marionette::kinds {

namespace {

class OrientationKind final : public LinkKindBehaviour {
public:
    OrientationKind()
        : LinkKindBehaviour(TaskKind::Orientation, "orientation", "orientation", TaskSubject::Link, ErrorUnit::Angle, TargetOrientation)
    {
    }

    int dimension(const Model&, const Task& task) const override { return task.angularAxes.count(); }

    void error(const Model&, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::VectorXd> error, double*) const override
    {
        const Eigen::Matrix3d current = inBase(data, task.base, task.link).linear();
        // eq. 4.x: rotation vector of R_target R_currentᵀ, in the base frame, matched by the angular Jacobian
        selectVector(task.angularAxes, rotationVector(task.targetOrientation.normalized().toRotationMatrix() * current.transpose()), error, 0);
    }

    void jacobian(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::MatrixXd> jacobian) const override
    {
        auto top = scratch(model.dofCount()).topRows<3>();
        angularJacobian(model, data, task.base, task.link, top);
        selectJacobian(task.angularAxes, top, jacobian, 0);
    }

    std::optional<std::string> validate(const Model& model, const Task& task) const override { return validateOnLink(model, task); }

    std::optional<Error> readJson(const StackReader& reader, const nlohmann::json&, const nlohmann::json& target, const std::string& path,
                                  Task& out) const override
    {
        const std::string targetPath = path + ".target";
        if (auto e = reader.need(target, targetPath, "orientation"))
            return e;
        return reader.quat(target["orientation"], targetPath + ".orientation", out.targetOrientation);
    }

    void writeJson(const Model& model, const Task& task, nlohmann::json& out, nlohmann::json& target) const override
    {
        out["link"] = model.links[task.link].name;
        out["angular_axes"] = stack_format::selectionToJson(task.angularAxes);
        target["orientation"] = stack_format::quaternion(task.targetOrientation);
    }

    void blendTarget(const TargetBlend& blend, const Task&, Task& task) const override { task.targetOrientation = blendOrientation(blend); }
};

} // namespace

const TaskKindBehaviour& orientationKind()
{
    static const OrientationKind kind;
    return kind;
}

} // namespace marionette::kinds
