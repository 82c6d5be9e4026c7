// The document's edits of the pose and the tasks, and the drag session.
#include "marionette/editor/document.hpp"

#include "documentinternal.hpp"

#include <marionette/bake.hpp>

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

// ---- the drag session -----------------------------------------------------------------------

std::string Document::dragTask() const
{
    return m_drag ? m_drag->task : std::string();
}

std::string Document::beginDrag(int link, const Eigen::Vector3d& pointInLink)
{
    if (m_drag)
        cancelDrag();
    if (link < 0 || link >= m_model->linkCount() || !pointInLink.allFinite())
        return {};
    auto drag = std::make_unique<Drag>();
    drag->before = state();
    // a task already on this link, or on a frame fixed to it (a hand on its forearm), is the one
    // the user means to move; pins are moved only by re-pinning
    for (const Task& task : m_shown.tasks) {
        if (!task.enabled || task.id.rfind("pin_", 0) == 0 || task.link < 0 || (task.kind != TaskKind::Position && task.kind != TaskKind::Pose))
            continue;
        int carrier = task.link;
        while (carrier != link && carrier > 0 && m_model->joints[m_model->links[carrier].parentJoint].type == JointType::Fixed)
            carrier = m_model->links[carrier].parentLink;
        if (carrier == link) {
            drag->task = task.id;
            drag->name = QString::fromStdString(task.name.empty() ? task.id : task.name);
            break;
        }
    }
    if (drag->task.empty()) {
        // a temporary task carries the link for the length of the drag only
        Task task;
        task.kind = TaskKind::Position;
        task.id = freshTaskId("drag_" + m_model->links[link].name);
        task.name = m_model->links[link].name;
        task.level = 3; // feet pinned first (1), balance second (2), hands third
        task.base = m_anchor.link;
        task.link = link;
        task.pointInLink = pointInLink;
        task.targetPosition = relativeTransform(*m_model, m_kinematics, m_anchor.link, link) * pointInLink;
        m_shown.tasks.push_back(task);
        drag->task = task.id;
        drag->temporary = true;
        drag->name = QString::fromStdString(task.name);
    }
    m_drag = std::move(drag);
    return m_drag->task;
}

void Document::dragTo(const Eigen::Vector3d& targetInBase)
{
    Task* task = m_drag ? m_shown.find(m_drag->task) : nullptr;
    if (!task || !targetInBase.allFinite())
        return;
    task->targetPosition = targetInBase;
    m_drag->moved = true;
    auto result = solveFrom(m_shown, m_q, frameBudgetMs);
    if (result) {
        m_q = result->q;
        m_lastSolve = std::move(result.value());
    }
    updateKinematics();
    emit taskChanged(m_drag->task);
    emit configurationChanged();
    emit solved();
}

void Document::dragOrientation(const Eigen::Quaterniond& orientationInBase)
{
    Task* task = m_drag ? m_shown.find(m_drag->task) : nullptr;
    if (!task || !orientationInBase.coeffs().allFinite() || orientationInBase.norm() < 1e-9)
        return;
    if (task->kind == TaskKind::Position) {
        // a position task cannot hold a turn: for the drag, and after it, it holds its orientation
        task->kind = TaskKind::Pose;
        m_drag->becamePose = !m_drag->temporary;
        m_eval.stack = {};
        if (m_drag->becamePose)
            emit message(tr("%1 now holds its orientation as well as its position (a pose task); undo to make it a position task again")
                             .arg(m_drag->name));
        emit stackChanged();
    }
    task->targetOrientation = orientationInBase.normalized();
    m_drag->moved = true;
    auto result = solveFrom(m_shown, m_q, frameBudgetMs);
    if (result) {
        m_q = result->q;
        m_lastSolve = std::move(result.value());
    }
    updateKinematics();
    emit taskChanged(m_drag->task);
    emit configurationChanged();
    emit solved();
}

void Document::commitDrag()
{
    if (!m_drag)
        return;
    std::unique_ptr<Drag> drag = std::move(m_drag);
    if (!drag->moved) {
        // a click: nothing changes
        applyState(drag->before);
        return;
    }
    // finish the frame of the last update without the clock, as a bake would
    if (m_lastSolve && m_lastSolve->status == SolveStatus::BudgetExhausted) {
        if (auto result = solveFrom(m_shown, m_q, std::numeric_limits<double>::infinity())) {
            m_q = result->q;
            m_lastSolve = std::move(result.value());
        }
    }
    DocumentState after = drag->before; // the project as before, with what the drag changed
    after.q = m_q;
    after.lastSolve = m_lastSolve;
    after.shown = m_shown;
    if (drag->temporary) // the temporary task ends with the drag: nothing stiff is left behind
        std::erase_if(after.shown.tasks, [&](const Task& task) { return task.id == drag->task; });
    if (drag->becamePose)
        if (Task* authored = after.stack.stack.find(drag->task))
            authored->kind = TaskKind::Pose;
    placeEdit(after);
    QString text = drag->becamePose ? tr("Turn %1 (now a pose task)").arg(drag->name) : tr("Move %1").arg(drag->name);
    if (after.unkeyed)
        text += tr(" (unkeyed)");
    // the command's redo applies `after` over the live drag state
    pushCommand(text, std::move(drag->before), std::move(after));
    if (m_unkeyed)
        emit message(tr("Unkeyed change: key it (K) to keep it; it goes when the time changes"));
}

void Document::cancelDrag()
{
    if (!m_drag)
        return;
    std::unique_ptr<Drag> drag = std::move(m_drag);
    applyState(drag->before);
}

// ---- edits ----------------------------------------------------------------------------------

namespace {

// Whether `joint` lies between the URDF's root and `link`: it moves the link relative to the root.
bool jointMovesLink(const Model& model, int joint, int link)
{
    while (link >= 0) {
        const int parent = model.links[link].parentJoint;
        if (parent < 0)
            return false;
        if (parent == joint)
            return true;
        link = model.joints[parent].parentLink;
    }
    return false;
}

// The shown targets of the tasks below level 1 whose link `joint` moves and whose base it does
// not, set to where state.q puts their links (base link frame).
void carryTargets(const Model& model, int joint, DocumentState& state)
{
    KinematicsData data(model);
    bool computed = false;
    for (Task& task : state.shown.tasks) {
        if (task.link < 0 || task.level <= 1 || task.kind == TaskKind::LoopClosure)
            continue;
        if (!jointMovesLink(model, joint, task.link) || jointMovesLink(model, joint, task.base))
            continue;
        if (!computed) {
            forwardKinematics(model, data, state.q);
            computed = true;
        }
        const Eigen::Isometry3d placement = relativeTransform(model, data, task.base, task.link);
        switch (task.kind) {
        case TaskKind::Position:
        case TaskKind::Orientation:
        case TaskKind::Pose:
            task.targetPosition = placement * task.pointInLink;
            task.targetOrientation = Eigen::Quaterniond(placement.linear());
            break;
        case TaskKind::AxisAlignment:
            task.targetDirection = placement.linear() * task.axisInLink;
            break;
        default:
            break;
        }
    }
}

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

void Document::moveTarget(const std::string& taskId, const Eigen::Vector3d& targetInBase)
{
    DocumentState next = state();
    Task* task = findTask(next, taskId);
    if (!task || !targetInBase.allFinite())
        return;
    task->targetPosition = targetInBase;
    const QString text = tr("Move %1").arg(QString::fromStdString(task->name.empty() ? task->id : task->name));
    next = solvedState(std::move(next));
    placeEdit(next);
    pushState(text, std::move(next));
}

void Document::rotateTarget(const std::string& taskId, const Eigen::Quaterniond& orientationInBase)
{
    DocumentState next = state();
    Task* task = findTask(next, taskId);
    if (!task || !orientationInBase.coeffs().allFinite() || orientationInBase.norm() < 1e-9)
        return;
    const QString name = QString::fromStdString(task->name.empty() ? task->id : task->name);
    const bool becamePose = task->kind == TaskKind::Position;
    if (becamePose) {
        task->kind = TaskKind::Pose;
        if (Task* authored = next.stack.stack.find(taskId))
            authored->kind = TaskKind::Pose;
    }
    task->targetOrientation = orientationInBase.normalized();
    next = solvedState(std::move(next));
    placeEdit(next);
    pushState(becamePose ? tr("Turn %1 (now a pose task)").arg(name) : tr("Turn %1").arg(name), std::move(next));
    if (becamePose)
        emit message(tr("%1 now holds its orientation as well as its position (a pose task); undo to make it a position task again").arg(name));
}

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
            if (task.base == oldAnchor && task.kind != TaskKind::LoopClosure && task.kind != TaskKind::JointValue &&
                task.kind != TaskKind::Posture) {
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

void Document::setJointValue(int dof, double value, bool resolve, int dragId)
{
    if (dof < 0 || dof >= m_model->dofCount() || !std::isfinite(value))
        return;
    DocumentState next = state();
    const int n = m_model->dofCount();
    value = std::clamp(value, lowerLimits()[dof], upperLimits()[dof]);
    next.q[dof] = value;
    const QString name = QString::fromStdString(m_model->joints[m_model->dofJoints[dof]].name);
    // the value is the user's: the rest-pose tasks hold it from now on, or a lock does
    bool asRestTarget = false;
    if (m_jointValueMode == JointValueMode::RestTarget)
        for (Task& task : next.shown.tasks)
            if (task.kind == TaskKind::Posture && task.enabled && task.restPose.size() == n) {
                task.restPose[dof] = value;
                asRestTarget = true;
            }
    const bool lock = !asRestTarget;
    const bool newlyLocked = lock && !(dof < int(next.stack.options.locked.size()) && next.stack.options.locked[dof]);
    if (lock) {
        next.stack.options.locked.resize(n, false);
        next.stack.options.locked[dof] = true;
    }
    const QString text = asRestTarget ? tr("Set %1 (rest target)").arg(name) : tr("Set %1 (locked)").arg(name);
    // the tasks the joint carries (on links beyond it, seen from a base it does not move) move
    // with it, other than the top level's pins and feet: their targets go where the new value
    // puts their links, so that they do not pull the joint back
    carryTargets(*m_model, m_model->dofJoints[dof], next);
    next.lastSolve.reset();
    if (resolve) {
        // hold the joint where the user put it while the rest of the body restores the tasks
        SolverOptions options = next.stack.options;
        options.locked.resize(n, false);
        options.locked[dof] = true;
        options.timeBudgetMs = std::min(options.timeBudgetMs, frameBudgetMs);
        auto result = m_solver.solve(next.shown, next.q, options);
        if (result) {
            next.q = result->q;
            next.lastSolve = std::move(result.value());
        }
    }
    placeEdit(next);
    pushState(text, std::move(next), JointValueKind, dragId);
    if (newlyLocked)
        emit message(m_jointValueMode == JointValueMode::Lock
                         ? tr("%1 is locked at the value you set; unlock it in the joint panel to let the solver move it").arg(name)
                         : tr("%1 is locked at the value you set: the stack has no rest-pose task to hold it as a rest target").arg(name));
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

void Document::setPose(const Eigen::VectorXd& q, const QString& text)
{
    if (q.size() != m_model->dofCount() || !q.allFinite())
        return;
    DocumentState next = state();
    next.q = q.cwiseMax(lowerLimits()).cwiseMin(upperLimits());
    // every target follows the new pose, so the next solve does not pull the body back
    KinematicsData data(*m_model);
    forwardKinematics(*m_model, data, next.q);
    next.lastSolve.reset();
    for (Task& task : next.shown.tasks) {
        if (task.link < 0 && task.kind != TaskKind::CenterOfMass && task.kind != TaskKind::JointValue)
            continue;
        switch (task.kind) {
        case TaskKind::Position:
        case TaskKind::Orientation:
        case TaskKind::Pose: {
            const Eigen::Isometry3d placement = relativeTransform(*m_model, data, task.base, task.link);
            task.targetPosition = placement * task.pointInLink;
            task.targetOrientation = Eigen::Quaterniond(placement.linear());
            break;
        }
        case TaskKind::AxisAlignment:
            task.targetDirection = relativeTransform(*m_model, data, task.base, task.link).linear() * task.axisInLink;
            break;
        case TaskKind::CenterOfMass:
            task.targetPosition = centerOfMass(*m_model, data, task.base);
            break;
        case TaskKind::JointValue:
            if (task.dof >= 0)
                task.targetValue = next.q[task.dof];
            break;
        default:
            break;
        }
    }
    placeEdit(next);
    pushState(text, std::move(next));
}

} // namespace marionette::editor
