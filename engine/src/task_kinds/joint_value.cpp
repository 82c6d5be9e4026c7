// Joint value: one degree of freedom toward a target value (rad or m).

#include "support.hpp"

#include <cmath>

namespace marionette::kinds {

namespace {

class JointValueKind final : public TaskKindBehaviour {
public:
    JointValueKind()
        : TaskKindBehaviour(TaskKind::JointValue, "joint_value", "joint value", TaskSubject::Joint, ErrorUnit::JointUnit, TargetValue)
    {
    }

    int dimension(const Model&, const Task&) const override { return 1; }

    void error(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::VectorXd> error, double*) const override
    {
        error[0] = task.targetValue - data.jointValues[model.dofJoints[task.dof]];
    }

    void jacobian(const Model&, const KinematicsData&, const Task& task, Eigen::Ref<Eigen::MatrixXd> jacobian) const override
    {
        jacobian.setZero();
        jacobian(0, task.dof) = 1.0;
    }

    std::optional<std::string> validate(const Model& model, const Task& task) const override
    {
        if (task.dof < 0 || task.dof >= model.dofCount())
            return "unknown degree of freedom " + std::to_string(task.dof);
        if (!std::isfinite(task.targetValue))
            return "target value is not finite";
        return std::nullopt;
    }

    std::optional<Error> readJson(const StackReader& reader, const nlohmann::json& value, const nlohmann::json& target, const std::string& path,
                                  Task& out) const override
    {
        if (!value.contains("joint"))
            return reader.error(path + ".joint", "a joint value task needs a joint");
        if (auto e = reader.dof(value["joint"], path + ".joint", out.dof))
            return e;
        const std::string targetPath = path + ".target";
        if (auto e = reader.need(target, targetPath, "value"))
            return e;
        return reader.number(target["value"], targetPath + ".value", out.targetValue);
    }

    void writeJson(const Model& model, const Task& task, nlohmann::json& out, nlohmann::json& target) const override
    {
        out["joint"] = model.joints[model.dofJoints[task.dof]].name;
        target["value"] = task.targetValue;
    }

    void currentTarget(const Model&, const KinematicsData&, const Eigen::VectorXd& q, const Task& task, TaskTarget& target) const override
    {
        target.value = task.dof >= 0 ? q[task.dof] : task.targetValue;
    }

    void followConfiguration(const Model&, const KinematicsData&, const Eigen::VectorXd& q, Task& task) const override
    {
        if (task.dof >= 0)
            task.targetValue = q[task.dof];
    }

    void blendTarget(const TargetBlend& blend, const Task&, Task& task) const override { task.targetValue = blendValue(blend); }
};

} // namespace

const TaskKindBehaviour& jointValueKind()
{
    static const JointValueKind kind;
    return kind;
}

} // namespace marionette::kinds
