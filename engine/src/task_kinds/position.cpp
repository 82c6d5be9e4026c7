// Position: a point on a link, at a target point of the base link's frame (m), along the
// selected axes; one-sided with one axis (Task::oneSided): at least at the target along it.

#include "support.hpp"

#include <algorithm>

namespace marionette::kinds {

namespace {

class PositionKind final : public LinkKindBehaviour {
public:
    PositionKind() : LinkKindBehaviour(TaskKind::Position, "position", "position", TaskSubject::Link, ErrorUnit::Length, TargetPosition) {}

    int dimension(const Model&, const Task& task) const override { return task.linearAxes.count(); }

    void error(const Model&, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::VectorXd> error, double* freeDepth) const override
    {
        const Eigen::Vector3d current = inBase(data, task.base, task.link) * task.pointInLink;
        selectVector(task.linearAxes, task.targetPosition - current, error, 0);
        if (task.oneSided && error.size() == 1) {
            // short by at most the slack, or beyond the target: nothing asked (Task::oneSided)
            if (freeDepth)
                *freeDepth = std::max(0.0, task.oneSidedSlack - error[0]);
            error[0] = error[0] > task.oneSidedSlack ? error[0] : 0.0;
        }
    }

    void jacobian(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::MatrixXd> jacobian) const override
    {
        auto top = scratch(model.dofCount()).topRows<3>();
        pointJacobian(model, data, task.base, task.link, task.pointInLink, top);
        selectJacobian(task.linearAxes, top, jacobian, 0);
    }

    std::optional<std::string> validate(const Model& model, const Task& task) const override { return validateOnLink(model, task); }

    std::optional<Error> readJson(const StackReader& reader, const nlohmann::json&, const nlohmann::json& target, const std::string& path,
                                  Task& out) const override
    {
        return readTargetPosition(reader, target, path, out);
    }

    void writeJson(const Model& model, const Task& task, nlohmann::json& out, nlohmann::json& target) const override
    {
        writeLinkPoint(model, task, out);
        target["position"] = stack_format::vector3(task.targetPosition);
    }

    void blendTarget(const TargetBlend& blend, const Task&, Task& task) const override { task.targetPosition = blendPosition(blend); }
};

} // namespace

const TaskKindBehaviour& positionKind()
{
    static const PositionKind kind;
    return kind;
}

} // namespace marionette::kinds
