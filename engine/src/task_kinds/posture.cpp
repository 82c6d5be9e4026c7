// Posture: every degree of freedom toward a rest pose (the thesis's default value task), each
// row scaled by how firmly the rest pose holds its joint (restWeights, applied by the solver).

#include "support.hpp"

namespace marionette::kinds {

namespace {

class PostureKind final : public TaskKindBehaviour {
public:
    PostureKind() : TaskKindBehaviour(TaskKind::Posture, "posture", "rest pose", TaskSubject::AllJoints, ErrorUnit::Mixed, TargetRestPose) {}

    int dimension(const Model& model, const Task&) const override { return model.dofCount(); }

    void error(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::VectorXd> error, double*) const override
    {
        for (int d = 0; d < model.dofCount(); ++d)
            error[d] = task.restPose[d] - data.jointValues[model.dofJoints[d]];
    }

    void jacobian(const Model&, const KinematicsData&, const Task&, Eigen::Ref<Eigen::MatrixXd> jacobian) const override
    {
        jacobian.setIdentity();
    }

    std::optional<std::string> validate(const Model& model, const Task& task) const override
    {
        const int n = model.dofCount();
        if (task.restPose.size() != n)
            return "rest pose has " + std::to_string(task.restPose.size()) + " values, the robot " + std::to_string(n) + " degrees of freedom";
        if (!task.restPose.allFinite())
            return "rest pose is not finite";
        if (task.restWeights.size() && (task.restWeights.size() != n || !task.restWeights.allFinite() || (task.restWeights.array() <= 0.0).any()))
            return "rest weights need one finite positive value per degree of freedom";
        return std::nullopt;
    }

    std::optional<Error> readJson(const StackReader& reader, const nlohmann::json& value, const nlohmann::json& target, const std::string& path,
                                  Task& out) const override
    {
        out.restPose = Eigen::VectorXd::Zero(reader.model().dofCount());
        if (target.contains("rest"))
            if (auto e = reader.jointNumbers(target["rest"], path + ".target.rest", false, 0.0, out.restPose))
                return e;
        // how firmly the rest pose holds each joint (relative, > 0); joints left out: 1
        if (value.contains("rest_weights"))
            if (auto e = reader.jointNumbers(value["rest_weights"], path + ".rest_weights", true, 1.0, out.restWeights))
                return e;
        return std::nullopt;
    }

    void writeJson(const Model& model, const Task& task, nlohmann::json& out, nlohmann::json& target) const override
    {
        auto dofName = [&](int d) { return model.joints[model.dofJoints[d]].name; };
        nlohmann::json rest = nlohmann::json::object();
        for (int d = 0; d < model.dofCount() && d < task.restPose.size(); ++d)
            rest[dofName(d)] = task.restPose[d];
        target["rest"] = rest;
        if (task.restWeights.size() == model.dofCount()) {
            nlohmann::json weights = nlohmann::json::object();
            for (int d = 0; d < model.dofCount(); ++d)
                weights[dofName(d)] = task.restWeights[d];
            out["rest_weights"] = weights;
        }
    }

    // a key of the current pose keeps the rest pose the task has
    void currentTarget(const Model&, const KinematicsData&, const Eigen::VectorXd&, const Task&, TaskTarget&) const override {}

    // the rest pose stays where the user put it when the pose changes
    void followConfiguration(const Model&, const KinematicsData&, const Eigen::VectorXd&, Task&) const override {}

    void blendTarget(const TargetBlend& blend, const Task& reference, Task& task) const override
    {
        // a key whose rest pose is not the stack's size leaves the task's own
        if (blend.from().restPose.size() == reference.restPose.size() && blend.to().restPose.size() == reference.restPose.size())
            task.restPose = blend.holding() ? blend.from().restPose : blend.vector([](const TaskTarget& t) { return t.restPose; });
    }
};

} // namespace

const TaskKindBehaviour& postureKind()
{
    static const PostureKind kind;
    return kind;
}

} // namespace marionette::kinds
