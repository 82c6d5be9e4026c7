// The document's edits of the pose and the tasks, and the drag session.
#include "marionette/editor/document.hpp"

#include "documentinternal.hpp"

#include <marionette/bake.hpp>
#include <marionette/task_kind.hpp>

#include <QCoreApplication>
#include <QUndoCommand>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace marionette::editor {

namespace {

// Targets are re-expressed when the anchor changes: T maps the old base frame into the new one.
void reexpressTarget(Task& task, const Eigen::Isometry3d& oldBaseInNewBase)
{
    task.targetPosition = oldBaseInNewBase * task.targetPosition;
    task.targetOrientation = Eigen::Quaterniond(oldBaseInNewBase.linear() * task.targetOrientation.toRotationMatrix());
    task.targetDirection = oldBaseInNewBase.linear() * task.targetDirection;
}

} // namespace

// ---- edits ----------------------------------------------------------------------------------

namespace {

// Applies a structural edit to the authored tasks and to the shown ones alike.
template <typename Edit>
void editTasks(DocumentState& state, Edit&& edit)
{
    edit(state.stack.stack);
    edit(state.shown);
}

// A rest pose covers every joint: a level below it has no freedom left. The rest poses on the
// last level (as the robot setup places them) stay last when a task is added or moved to their
// level or below: they move down one past the lowest other task. Returns the new level, 0 when
// nothing moved.
std::vector<std::string> lastRestPoses(const TaskStack& stack)
{
    int last = 0;
    for (const Task& task : stack.tasks)
        if (task.kind != TaskKind::LoopClosure)
            last = std::max(last, task.level);
    std::vector<std::string> ids;
    for (const Task& task : stack.tasks)
        if (task.kind == TaskKind::Posture && task.level == last)
            ids.push_back(task.id);
    return ids;
}

int keepRestPosesLast(TaskStack& stack, const std::vector<std::string>& restPoses, const std::string& moved)
{
    auto isRest = [&](const Task& task) { return task.id != moved && std::find(restPoses.begin(), restPoses.end(), task.id) != restPoses.end(); };
    int lowest = 0;
    for (const Task& task : stack.tasks)
        if (task.kind != TaskKind::LoopClosure && !isRest(task))
            lowest = std::max(lowest, task.level);
    int level = 0;
    for (Task& task : stack.tasks)
        if (isRest(task) && task.level <= lowest)
            task.level = level = lowest + 1;
    return level;
}

QString restPoseNote(int level) { return level > 0 ? QCoreApplication::translate("Document", " (the rest pose stays last, at level %1)").arg(level) : QString(); }

} // namespace

void Document::addTask(Task task)
{
    if (task.id.empty() || stack().find(task.id))
        task.id = freshTaskId(task.id.empty() ? std::string(toString(task.kind)) : task.id);
    DocumentState next = state();
    int restLevel = 0;
    editTasks(next, [&](TaskStack& stack) {
        const auto restPoses = lastRestPoses(stack);
        stack.tasks.push_back(task);
        restLevel = keepRestPosesLast(stack, restPoses, task.id);
    });
    const QString text = tr("Add task %1").arg(QString::fromStdString(task.name.empty() ? task.id : task.name)) + restPoseNote(restLevel);
    pushState(text, solvedState(std::move(next)));
}

void Document::removeTask(const std::string& taskId)
{
    const Task* existing = stack().find(taskId);
    if (!existing)
        return;
    const QString text = tr("Remove task %1").arg(QString::fromStdString(existing->name.empty() ? existing->id : existing->name));
    DocumentState next = state();
    editTasks(next, [&](TaskStack& stack) { std::erase_if(stack.tasks, [&](const Task& t) { return t.id == taskId; }); });
    if (m_selectedTask == taskId)
        selectTask({});
    pushState(text, solvedState(std::move(next)));
}

void Document::moveTask(const std::string& taskId, int level, int indexInStack)
{
    const auto& shown = stack().tasks;
    const auto it = std::find_if(shown.begin(), shown.end(), [&](const Task& t) { return t.id == taskId; });
    if (it == shown.end() || it->kind == TaskKind::LoopClosure)
        return;
    level = std::max(1, level); // level 1 is the most important a user task can have
    if (it->level == level && indexInStack == int(it - shown.begin()))
        return;
    const QString name = QString::fromStdString(it->name.empty() ? it->id : it->name);
    DocumentState next = state();
    int restLevel = 0;
    editTasks(next, [&](TaskStack& stack) {
        auto& tasks = stack.tasks;
        const auto found = std::find_if(tasks.begin(), tasks.end(), [&](const Task& t) { return t.id == taskId; });
        if (found == tasks.end())
            return;
        const auto restPoses = lastRestPoses(stack);
        Task moved = *found;
        moved.level = level;
        tasks.erase(found);
        tasks.insert(tasks.begin() + std::clamp(indexInStack, 0, int(tasks.size())), moved);
        restLevel = keepRestPosesLast(stack, restPoses, taskId);
    });
    pushState(tr("Move %1 to level %2").arg(name).arg(level) + restPoseNote(restLevel), solvedState(std::move(next)));
}

void Document::editTask(const Task& task, const QString& text)
{
    if (!stack().find(task.id))
        return;
    DocumentState next = state();
    editTasks(next, [&](TaskStack& stack) {
        if (Task* existing = stack.find(task.id))
            *existing = task;
    });
    pushState(text, solvedState(std::move(next)));
}

void Document::setTaskEnabled(const std::string& taskId, bool enabled)
{
    const Task* task = stack().find(taskId);
    if (!task || task->enabled == enabled)
        return;
    const QString name = QString::fromStdString(task->name.empty() ? task->id : task->name);
    DocumentState next = state();
    editTasks(next, [&](TaskStack& stack) {
        if (Task* existing = stack.find(taskId))
            existing->enabled = enabled;
    });
    pushState(enabled ? tr("Enable %1").arg(name) : tr("Disable %1").arg(name), solvedState(std::move(next)));
}

std::string Document::pinOf(int link) const
{
    for (const Task& task : stack().tasks)
        if (task.link == link && task.id.rfind("pin_", 0) == 0)
            return task.id;
    return {};
}

void Document::pinLink(int link, PinMode mode)
{
    if (link < 0 || link >= m_model->linkCount() || link == m_anchor.link)
        return;
    DocumentState next = state();
    const Eigen::Isometry3d placement = relativeTransform(*m_model, m_kinematics, m_anchor.link, link);
    Task task;
    const std::string existing = pinOf(link);
    task.id = existing.empty() ? freshTaskId("pin_" + m_model->links[link].name) : existing;
    task.name = "pin " + m_model->links[link].name;
    task.kind = mode == PinMode::Position ? TaskKind::Position : mode == PinMode::Orientation ? TaskKind::Orientation : TaskKind::Pose;
    task.level = 1; // the most important user level; only loop closures come first
    task.base = m_anchor.link;
    task.link = link;
    task.targetPosition = placement.translation();
    task.targetOrientation = Eigen::Quaterniond(placement.linear());
    editTasks(next, [&](TaskStack& stack) {
        std::erase_if(stack.tasks, [&](const Task& t) { return t.id == task.id; });
        stack.tasks.insert(stack.tasks.begin(), task);
    });
    pushState(tr("Pin %1").arg(QString::fromStdString(m_model->links[link].name)), solvedState(std::move(next)));
}

void Document::unpinLink(int link)
{
    const std::string id = pinOf(link);
    if (!id.empty())
        removeTask(id);
}

void Document::setAnchor(int link)
{
    if (link < 0 || link >= m_model->linkCount() || link == m_anchor.link)
        return;
    DocumentState next = state();
    const int oldAnchor = m_anchor.link;
    // the tasks seen from the old anchor keep their world targets, seen from the new one
    const Eigen::Isometry3d oldInNew = relativeTransform(*m_model, m_kinematics, link, oldAnchor);
    editTasks(next, [&](TaskStack& stack) {
        for (Task& task : stack.tasks) {
            if (task.base == oldAnchor && behaviourOf(task.kind).seenFromBase()) {
                task.base = link;
                reexpressTarget(task, oldInNew);
            }
        }
        // a pin on the new anchor is now meaningless: the anchor is fixed anyway
        std::erase_if(stack.tasks, [&](const Task& t) { return t.link == link && t.id.rfind("pin_", 0) == 0; });
    });
    next.anchorLink = m_model->links[link].name;
    next.anchorInWorld = m_kinematics.linkInWorld[link];
    pushState(tr("Anchor %1").arg(QString::fromStdString(m_model->links[link].name)), std::move(next));
}

void Document::setMirrorMap(const MirrorMap& map)
{
    if (map.partner.size() != std::size_t(m_model->dofCount()) || map.sign.size() != map.partner.size())
        return;
    if (map.partner == m_mirror.partner && map.sign == m_mirror.sign)
        return;
    DocumentState next = state();
    next.mirror = map;
    pushState(tr("Mirror mapping"), std::move(next));
}

double Document::restTarget(int dof) const
{
    if (dof < 0 || dof >= m_model->dofCount())
        return std::numeric_limits<double>::quiet_NaN();
    const Task* rest = m_shown.restPoseTask(m_model->dofCount());
    return rest ? rest->restPose[dof] : std::numeric_limits<double>::quiet_NaN();
}

void Document::setSoftLimits(int dof, double lower, double upper)
{
    if (dof < 0 || dof >= m_model->dofCount() || !std::isfinite(lower) || !std::isfinite(upper))
        return;
    const JointLimits& urdf = m_model->joints[m_model->dofJoints[dof]].limits;
    lower = std::clamp(lower, urdf.lower, urdf.upper);
    upper = std::clamp(upper, urdf.lower, urdf.upper);
    if (lower > upper)
        std::swap(lower, upper);
    DocumentState next = state();
    auto& options = next.stack.options;
    if (options.lowerLimits.size() != m_model->dofCount())
        options.lowerLimits = m_model->lowerLimits();
    if (options.upperLimits.size() != m_model->dofCount())
        options.upperLimits = m_model->upperLimits();
    options.lowerLimits[dof] = lower;
    options.upperLimits[dof] = upper;
    next.q[dof] = std::clamp(next.q[dof], lower, upper);
    pushState(tr("Limit %1").arg(QString::fromStdString(m_model->joints[m_model->dofJoints[dof]].name)), solvedState(std::move(next)));
}

void Document::setJointLocked(int dof, bool locked)
{
    if (dof < 0 || dof >= m_model->dofCount())
        return;
    DocumentState next = state();
    next.stack.options.locked.resize(m_model->dofCount(), false);
    next.stack.options.locked[dof] = locked;
    const QString name = QString::fromStdString(m_model->joints[m_model->dofJoints[dof]].name);
    pushState(locked ? tr("Lock %1").arg(name) : tr("Unlock %1").arg(name), std::move(next));
}

void Document::setJointWeight(int dof, double weight)
{
    if (dof < 0 || dof >= m_model->dofCount() || !std::isfinite(weight) || weight <= 0.0)
        return;
    DocumentState next = state();
    if (next.stack.options.jointWeights.size() != m_model->dofCount())
        next.stack.options.jointWeights = Eigen::VectorXd::Ones(m_model->dofCount());
    next.stack.options.jointWeights[dof] = weight;
    pushState(tr("Weight %1").arg(QString::fromStdString(m_model->joints[m_model->dofJoints[dof]].name)), std::move(next));
}

} // namespace marionette::editor
