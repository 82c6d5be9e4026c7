#include "marionette/tasks.hpp"

#include "marionette/task_kind.hpp"

#include "task_kinds/support.hpp"

#include <cassert>
#include <limits>

namespace marionette {

std::string_view toString(TaskKind kind)
{
    return behaviourOf(kind).name;
}

AxisSelection AxisSelection::all(const Eigen::Matrix3d& frame)
{
    return AxisSelection{frame, {true, true, true}};
}

AxisSelection AxisSelection::axis(int index, const Eigen::Matrix3d& frame)
{
    assert(index >= 0 && index < 3);
    AxisSelection selection{frame, {false, false, false}};
    selection.axes[index] = true;
    return selection;
}

AxisSelection AxisSelection::line(int along, const Eigen::Matrix3d& frame)
{
    assert(along >= 0 && along < 3);
    AxisSelection selection{frame, {true, true, true}};
    selection.axes[along] = false;
    return selection;
}

AxisSelection AxisSelection::plane(int normal, const Eigen::Matrix3d& frame)
{
    return axis(normal, frame);
}

int Task::dimension(const Model& model) const
{
    return behaviourOf(kind).dimension(model, *this);
}

void taskError(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::VectorXd> error, double* regionDepth)
{
    assert(error.size() == task.dimension(model));
    if (regionDepth)
        *regionDepth = std::numeric_limits<double>::infinity();
    behaviourOf(task.kind).error(model, data, task, error, regionDepth);
}

void taskJacobian(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::MatrixXd> jacobian)
{
    assert(jacobian.rows() == task.dimension(model) && jacobian.cols() == model.dofCount());
    behaviourOf(task.kind).jacobian(model, data, task, jacobian);
}

Task* TaskStack::find(const std::string& id)
{
    for (Task& task : tasks)
        if (task.id == id)
            return &task;
    return nullptr;
}

const Task* TaskStack::restPoseTask(int dofCount) const
{
    for (const Task& task : tasks)
        if (task.enabled && task.kind == TaskKind::Posture && task.restPose.size() == dofCount)
            return &task;
    return nullptr;
}

const Task* TaskStack::find(const std::string& id) const
{
    for (const Task& task : tasks)
        if (task.id == id)
            return &task;
    return nullptr;
}

std::vector<Task> loopClosureTasks(const Model& model, const Eigen::VectorXd& q)
{
    std::vector<Task> tasks;
    if (model.loopFrames.empty())
        return tasks;
    KinematicsData data(model);
    forwardKinematics(model, data, q);
    for (const Model::LoopFrames& loop : model.loopFrames) {
        Task task;
        task.id = "loop:" + loop.name;
        task.name = "loop " + loop.name;
        task.kind = TaskKind::LoopClosure;
        task.level = 0;
        task.base = loop.first;
        task.link = loop.first;
        task.otherLink = loop.second;
        task.closureOffset = kinds::inBase(data, loop.first, loop.second);
        // closing frames are meant to coincide: snap rounding noise to the identity
        if (task.closureOffset.translation().norm() < 1e-9 && kinds::rotationVector(task.closureOffset.linear()).norm() < 1e-9)
            task.closureOffset = Eigen::Isometry3d::Identity();
        tasks.push_back(std::move(task));
    }
    return tasks;
}

} // namespace marionette
