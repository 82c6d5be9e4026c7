// Loop closure (thesis ch. 6): `otherLink` held where it is, seen from `link`, when the loop is
// closed (closureOffset), in position, orientation or both. Always solved first, whatever its
// level; it has no keyframe target.

#include "support.hpp"

namespace marionette::kinds {

namespace {

class LoopClosureKind final : public TaskKindBehaviour {
public:
    LoopClosureKind()
        : TaskKindBehaviour(TaskKind::LoopClosure, "loop_closure", "loop closure", TaskSubject::LinkPair, ErrorUnit::Mixed, 0,
                            /*solvedFirst=*/true)
    {
    }

    int dimension(const Model&, const Task& task) const override
    {
        return (task.closePosition ? task.linearAxes.count() : 0) + (task.closeOrientation ? task.angularAxes.count() : 0);
    }

    void error(const Model&, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::VectorXd> error, double*) const override
    {
        // the other link as seen from the first, against the closed loop's offset
        const Eigen::Isometry3d current = inBase(data, task.link, task.otherLink);
        int row = 0;
        if (task.closePosition)
            row = selectVector(task.linearAxes, task.closureOffset.translation() - current.translation(), error, row);
        if (task.closeOrientation)
            selectVector(task.angularAxes, rotationVector(task.closureOffset.linear() * current.linear().transpose()), error, row);
    }

    void jacobian(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::MatrixXd> jacobian) const override
    {
        auto& full = scratch(model.dofCount());
        auto top = full.topRows<3>();
        auto bottom = full.bottomRows<3>();
        int row = 0;
        if (task.closePosition) {
            pointJacobian(model, data, task.link, task.otherLink, Eigen::Vector3d::Zero(), top);
            row = selectJacobian(task.linearAxes, top, jacobian, row);
        }
        if (task.closeOrientation) {
            angularJacobian(model, data, task.link, task.otherLink, bottom);
            selectJacobian(task.angularAxes, bottom, jacobian, row);
        }
    }

    std::optional<std::string> validate(const Model& model, const Task& task) const override
    {
        if (auto error = unknownLink(model, task.link, "first"))
            return error;
        if (auto error = unknownLink(model, task.otherLink, "second"))
            return error;
        if (!task.closureOffset.matrix().allFinite())
            return "closure offset is not finite";
        return std::nullopt;
    }

    std::optional<Error> readJson(const StackReader& reader, const nlohmann::json& value, const nlohmann::json&, const std::string& path,
                                  Task& out) const override
    {
        if (!value.contains("other_link"))
            return reader.error(path + ".other_link", "a loop closure needs the other link");
        if (auto e = reader.link(value["other_link"], path + ".other_link", out.otherLink))
            return e;
        out.base = out.link;
        out.level = 0;
        if (value.contains("offset")) {
            const nlohmann::json& offset = value["offset"];
            if (!offset.is_object())
                return reader.error(path + ".offset", "expected {\"position\": [...], \"orientation\": {...}}");
            Eigen::Vector3d position = Eigen::Vector3d::Zero();
            Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
            if (offset.contains("position"))
                if (auto e = reader.vector(offset["position"], path + ".offset.position", position))
                    return e;
            if (offset.contains("orientation"))
                if (auto e = reader.quat(offset["orientation"], path + ".offset.orientation", orientation))
                    return e;
            out.closureOffset = Eigen::Isometry3d::Identity();
            out.closureOffset.linear() = orientation.toRotationMatrix();
            out.closureOffset.translation() = position;
        }
        if (auto e = reader.boolean(value, "close_position", path, out.closePosition))
            return e;
        return reader.boolean(value, "close_orientation", path, out.closeOrientation);
    }

    void writeJson(const Model& model, const Task& task, nlohmann::json& out, nlohmann::json&) const override
    {
        out["link"] = model.links[task.link].name;
        out["other_link"] = model.links[task.otherLink].name;
        out["offset"] = {{"position", stack_format::vector3(task.closureOffset.translation())},
                         {"orientation", stack_format::quaternion(Eigen::Quaterniond(task.closureOffset.linear()))}};
        out["close_position"] = task.closePosition;
        out["close_orientation"] = task.closeOrientation;
        out["axes"] = stack_format::selectionToJson(task.linearAxes);
        out["angular_axes"] = stack_format::selectionToJson(task.angularAxes);
    }

    // no keyframe target: the loop is closed at every key
    void currentTarget(const Model&, const KinematicsData&, const Eigen::VectorXd&, const Task&, TaskTarget&) const override {}
    void followConfiguration(const Model&, const KinematicsData&, const Eigen::VectorXd&, Task&) const override {}
    void blendTarget(const TargetBlend&, const Task&, Task&) const override {}
};

} // namespace

const TaskKindBehaviour& loopClosureKind()
{
    static const LoopClosureKind kind;
    return kind;
}

} // namespace marionette::kinds
