// Pose: a point on a link at a target position and the link turned as a target orientation,
// both in the base link's frame: the position rows first, then the orientation rows.

#include "support.hpp"

namespace marionette::kinds {

namespace {

class PoseKind final : public LinkKindBehaviour {
public:
    PoseKind() : LinkKindBehaviour(TaskKind::Pose, "pose", "pose", TaskSubject::Link, ErrorUnit::Mixed, TargetPosition | TargetOrientation) {}

    int dimension(const Model&, const Task& task) const override { return task.linearAxes.count() + task.angularAxes.count(); }

    void error(const Model&, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::VectorXd> error, double*) const override
    {
        const Eigen::Isometry3d current = inBase(data, task.base, task.link);
        const int row = selectVector(task.linearAxes, task.targetPosition - current * task.pointInLink, error, 0);
        selectVector(task.angularAxes, rotationVector(task.targetOrientation.normalized().toRotationMatrix() * current.linear().transpose()), error, row);
    }

    void jacobian(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::MatrixXd> jacobian) const override
    {
        auto& full = scratch(model.dofCount());
        frameJacobian(model, data, task.base, task.link, task.pointInLink, full);
        const int row = selectJacobian(task.linearAxes, full.topRows<3>(), jacobian, 0);
        selectJacobian(task.angularAxes, full.bottomRows<3>(), jacobian, row);
    }

    std::optional<std::string> validate(const Model& model, const Task& task) const override { return validateOnLink(model, task); }

    std::optional<Error> readJson(const StackReader& reader, const nlohmann::json&, const nlohmann::json& target, const std::string& path,
                                  Task& out) const override
    {
        if (auto e = readTargetPosition(reader, target, path, out))
            return e;
        const std::string targetPath = path + ".target";
        if (auto e = reader.need(target, targetPath, "orientation"))
            return e;
        return reader.quat(target["orientation"], targetPath + ".orientation", out.targetOrientation);
    }

    void writeJson(const Model& model, const Task& task, nlohmann::json& out, nlohmann::json& target) const override
    {
        writeLinkPoint(model, task, out);
        out["angular_axes"] = stack_format::selectionToJson(task.angularAxes);
        target["position"] = stack_format::vector3(task.targetPosition);
        target["orientation"] = stack_format::quaternion(task.targetOrientation);
    }

    void blendTarget(const TargetBlend& blend, const Task&, Task& task) const override
    {
        task.targetPosition = blendPosition(blend);
        task.targetOrientation = blendOrientation(blend);
    }
};

} // namespace

const TaskKindBehaviour& poseKind()
{
    static const PoseKind kind;
    return kind;
}

} // namespace marionette::kinds
