// The hot edits of the pose: the drag session, targets moved and turned, joint values, poses
// pasted, an unkeyed change discarded. Their undo commands keep the evaluation (configuration,
// shown stack, last solve) and only the authored parts the edit touched: the tasks whose rest
// targets changed, the one key it recorded, the solver's locks. None of them copies the project.
#include "marionette/editor/document.hpp"

#include "documentinternal.hpp"

#include <marionette/bake.hpp>
#include <marionette/task_kind.hpp>

#include <QUndoCommand>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace marionette::editor {

namespace {

// Whether two versions of one task ask the same of the robot: what an edit of the pose changes
// (its kind, whether it is on, its targets); everything else of a task is a structural edit's.
bool sameIntent(const Task& a, const Task& b)
{
    return a.kind == b.kind && a.enabled == b.enabled && a.targetPosition == b.targetPosition &&
           a.targetOrientation.coeffs() == b.targetOrientation.coeffs() && a.targetDirection == b.targetDirection &&
           a.targetValue == b.targetValue && a.restPose.size() == b.restPose.size() && (a.restPose.size() == 0 || a.restPose == b.restPose);
}

bool sameTaskIds(const TaskStack& a, const TaskStack& b)
{
    return std::equal(a.tasks.begin(), a.tasks.end(), b.tasks.begin(), b.tasks.end(),
                      [](const Task& x, const Task& y) { return x.id == y.id && x.kind == y.kind; });
}

QString taskName(const Task& task) { return QString::fromStdString(task.name.empty() ? task.id : task.name); }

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

// The targets of the tasks below level 1 whose link `joint` moves and whose base it does not,
// set to where q puts their links (base link frame).
void carryTargets(const Model& model, int joint, const Eigen::VectorXd& q, TaskStack& shown)
{
    KinematicsData data(model);
    bool computed = false;
    for (Task& task : shown.tasks) {
        const TaskKindBehaviour& behaviour = behaviourOf(task.kind);
        if (behaviour.subject != TaskSubject::Link || task.link < 0 || task.level <= 1)
            continue;
        if (!jointMovesLink(model, joint, task.link) || jointMovesLink(model, joint, task.base))
            continue;
        if (!computed) {
            forwardKinematics(model, data, q);
            computed = true;
        }
        behaviour.followConfiguration(model, data, q, task);
    }
}

} // namespace

// One hot edit of the pose; edits with one kind and non-zero drag id merge (a slider's drag).
class PoseEditCommand final : public QUndoCommand {
public:
    PoseEditCommand(Document& document, const QString& text, Document::PoseSide before, Document::PoseSide after, int kind, int dragId)
        : QUndoCommand(text), m_document(document), m_before(std::move(before)), m_after(std::move(after)), m_kind(kind), m_dragId(dragId)
    {
    }

    void undo() override { m_document.applyPoseSide(m_before); }
    void redo() override { m_document.applyPoseSide(m_after); }
    int id() const override { return m_dragId != 0 ? m_kind : -1; }
    bool mergeWith(const QUndoCommand* other) override
    {
        const auto* next = static_cast<const PoseEditCommand*>(other);
        if (next->m_dragId != m_dragId || next->m_kind != m_kind)
            return false;
        if (!m_before.clip.empty() && !next->m_before.clip.empty() &&
            (m_before.clip != next->m_before.clip || m_before.keyId != next->m_before.keyId))
            return false; // two keys: two entries
        // what only the later edit touched was, before this one, as the later edit found it
        addUntouched(m_before, next->m_before);
        Document::PoseSide after = next->m_after;
        addUntouched(after, m_after);
        m_after = std::move(after);
        return true;
    }

private:
    // Adds to `into` the authored parts `from` records and `into` does not.
    static void addUntouched(Document::PoseSide& into, const Document::PoseSide& from)
    {
        for (const Task& task : from.authored)
            if (std::none_of(into.authored.begin(), into.authored.end(), [&](const Task& t) { return t.id == task.id; }))
                into.authored.push_back(task);
        if (into.clip.empty() && !from.clip.empty()) {
            into.clip = from.clip;
            into.keyId = from.keyId;
            into.key = from.key;
        }
        if (!into.locked && from.locked)
            into.locked = from.locked;
    }

    Document& m_document;
    Document::PoseSide m_before;
    Document::PoseSide m_after;
    int m_kind;
    int m_dragId;
};

// ---- the pose sides -------------------------------------------------------------------------

Document::PoseSide Document::poseSide() const
{
    PoseSide side;
    side.q = m_q;
    side.shown = m_shown;
    side.unkeyed = m_unkeyed;
    side.lastSolve = m_lastSolve;
    return side;
}

void Document::solvePose(PoseSide& side, const SolverOptions& options)
{
    if (std::none_of(side.shown.tasks.begin(), side.shown.tasks.end(), [](const Task& task) { return task.enabled; }))
        return;
    SolverOptions budgeted = options;
    budgeted.timeBudgetMs = std::min(budgeted.timeBudgetMs, frameBudgetMs);
    auto result = solveStack(side.shown, side.q, budgeted);
    if (!result) {
        m_warnings.push_back(result.error());
        return;
    }
    side.q = result->q;
    side.lastSolve = std::move(result.value());
}

void Document::placePoseEdit(PoseSide& before, PoseSide& after) const
{
    switch (editScope()) {
    case EditScope::RestPose:
        // the rest targets become the shown ones (a clip without keys shows them unchanged)
        for (const Task& task : m_project.stack.stack.tasks) {
            const Task* shown = after.shown.find(task.id);
            if (!shown)
                continue;
            auto listed = std::find_if(after.authored.begin(), after.authored.end(), [&](const Task& t) { return t.id == task.id; });
            if (listed != after.authored.end()) {
                *listed = *shown;
            } else if (!sameIntent(task, *shown)) {
                before.authored.push_back(task);
                after.authored.push_back(*shown);
            }
        }
        after.unkeyed = false;
        break;
    case EditScope::Key: {
        // auto-key: the key at the current time, new or replaced; else the one selected key
        const Clip* clip = currentClip();
        std::optional<Keyframe> existing;
        Keyframe key;
        if (m_autoKey) {
            key = clip->keyframeFor(m_time, after.q);
            if (const Keyframe* found = clip->findKeyframe(key.id))
                existing = *found;
        } else if (const Keyframe* selected = m_selectedKeys.size() == 1 ? clip->findKeyframe(m_selectedKeys.front()) : nullptr) {
            existing = *selected;
            key = *selected;
        } else {
            after.unkeyed = true;
            break;
        }
        TaskStack keyed = after.shown;
        std::erase_if(keyed.tasks, [](const Task& task) { return isTemporary(task); });
        Keyframe recorded = keyOf(keyed, after.q);
        key.q = recorded.q;
        key.targets = std::move(recorded.targets);
        key.activeTasks = std::move(recorded.activeTasks);
        before.clip = after.clip = clip->id;
        before.keyId = after.keyId = key.id;
        before.key = std::move(existing);
        after.key = std::move(key);
        after.unkeyed = false;
        break;
    }
    case EditScope::Unkeyed:
        after.unkeyed = true;
        break;
    }
}

void Document::applyPoseSide(const PoseSide& side)
{
    bool structure = !sameTaskIds(m_shown, side.shown); // a temporary task came or went, a kind changed
    for (const Task& task : side.authored) {
        if (Task* authored = m_project.stack.stack.find(task.id)) {
            structure = structure || authored->kind != task.kind;
            *authored = task;
        }
    }
    if (!side.clip.empty()) {
        if (Clip* clip = m_project.findClip(side.clip)) {
            if (side.key)
                clip->putKeyframe(*side.key);
            else
                std::erase_if(clip->keyframes, [&](const Keyframe& key) { return key.id == side.keyId; });
            if (clip->id == m_currentClip)
                std::erase_if(m_selectedKeys, [&](const std::string& id) { return !clip->findKeyframe(id); });
        }
    }
    const bool limits = side.locked && *side.locked != m_project.stack.options.locked;
    if (side.locked)
        m_project.stack.options.locked = *side.locked;
    const bool authoredChanged = !side.authored.empty() || !side.clip.empty() || side.locked;
    if (authoredChanged)
        ++m_revision;
    if (structure)
        m_eval.stack = {};
    const bool unkeyedBefore = restoreEvaluation(side.q, side.shown, side.unkeyed, side.lastSolve);
    if (limits)
        emit limitsChanged();
    if (structure)
        emit stackChanged();
    emit targetsChanged();
    emit configurationChanged();
    if (!side.clip.empty())
        emit clipChanged(side.clip);
    if (authoredChanged)
        emit clipsChanged();
    if (unkeyedBefore != m_unkeyed)
        emit unkeyedChanged();
    emit solved();
}

void Document::pushPoseEdit(const QString& text, PoseSide before, PoseSide after, int kind, int dragId)
{
    m_undo.push(new PoseEditCommand(*this, text, std::move(before), std::move(after), kind, dragId));
}

// ---- the drag session -----------------------------------------------------------------------

std::string Document::dragTask() const
{
    return m_drag ? m_drag->task : std::string();
}

const Task* Document::taskOfLink(int link) const
{
    for (const Task& task : m_shown.tasks) {
        if (!task.enabled || task.id.rfind("pin_", 0) == 0 || task.link < 0 || (task.kind != TaskKind::Position && task.kind != TaskKind::Pose))
            continue;
        int carrier = task.link;
        while (carrier != link && carrier > 0 && m_model->joints[m_model->links[carrier].parentJoint].type == JointType::Fixed)
            carrier = m_model->links[carrier].parentLink;
        if (carrier == link)
            return &task;
    }
    return nullptr;
}

std::string Document::beginDrag(int link, const Eigen::Vector3d& pointInLink)
{
    if (m_drag)
        cancelDrag();
    if (link < 0 || link >= m_model->linkCount() || !pointInLink.allFinite())
        return {};
    auto drag = std::make_unique<Drag>();
    drag->before = poseSide();
    // a task already on this link, or on a frame fixed to it (a hand on its forearm), is the one
    // the user means to move; pins are moved only by re-pinning
    if (const Task* task = taskOfLink(link)) {
        drag->task = task->id;
        drag->name = taskName(*task);
    } else {
        // a temporary task carries the link for the length of the drag only
        Task carrier;
        carrier.kind = TaskKind::Position;
        carrier.id = freshTaskId("drag_" + m_model->links[link].name);
        carrier.name = m_model->links[link].name;
        carrier.level = 3; // feet pinned first (1), balance second (2), hands third
        carrier.base = m_anchor.link;
        carrier.link = link;
        carrier.pointInLink = pointInLink;
        carrier.targetPosition = relativeTransform(*m_model, m_kinematics, m_anchor.link, link) * pointInLink;
        // The tasks on links this one carries, at its level or below, follow it instead of
        // holding their links where they are: a hand held in place while its forearm is dragged
        // fights the drag at the same level, and neither gets where it is asked (iCub, whose
        // wrist joints put its hand task beyond the forearm: 2.7 cm off after a 10 cm drag).
        const int joint = m_model->links[link].parentJoint;
        for (Task& task : m_shown.tasks) {
            if (joint < 0 || !task.enabled || task.level < carrier.level || task.id.rfind("pin_", 0) == 0)
                continue;
            if (behaviourOf(task.kind).subject != TaskSubject::Link || task.link < 0)
                continue;
            if (!jointMovesLink(*m_model, joint, task.link) || jointMovesLink(*m_model, joint, task.base))
                continue;
            task.enabled = false;
            drag->carried.push_back(task.id);
        }
        m_shown.tasks.push_back(carrier);
        drag->task = carrier.id;
        drag->temporary = true;
        drag->name = QString::fromStdString(carrier.name);
    }
    m_drag = std::move(drag);
    return m_drag->task;
}

void Document::solveDragged()
{
    // one solve within the frame budget from the pose shown: no undo entry, no copy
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

void Document::dragTo(const Eigen::Vector3d& targetInBase)
{
    Task* task = m_drag ? m_shown.find(m_drag->task) : nullptr;
    if (!task || !targetInBase.allFinite())
        return;
    task->targetPosition = targetInBase;
    solveDragged();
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
    solveDragged();
}

void Document::commitDrag()
{
    if (!m_drag)
        return;
    std::unique_ptr<Drag> drag = std::move(m_drag);
    if (!drag->moved) {
        // a click: nothing changes
        applyPoseSide(drag->before);
        return;
    }
    // finish the frame of the last update without the clock, as a bake would
    if (m_lastSolve && m_lastSolve->status == SolveStatus::BudgetExhausted) {
        if (auto result = solveFrom(m_shown, m_q, std::numeric_limits<double>::infinity())) {
            m_q = result->q;
            m_lastSolve = std::move(result.value());
        }
    }
    if (!drag->carried.empty()) {
        // the carried tasks hold their links where the drag left them
        KinematicsData data(*m_model);
        forwardKinematics(*m_model, data, m_q);
        for (const std::string& id : drag->carried)
            if (Task* task = m_shown.find(id)) {
                task->enabled = true;
                behaviourOf(task->kind).followConfiguration(*m_model, data, m_q, *task);
            }
    }
    PoseSide after = poseSide();
    after.unkeyed = drag->before.unkeyed;
    if (drag->temporary) // the temporary task ends with the drag: nothing stiff is left behind
        std::erase_if(after.shown.tasks, [&](const Task& task) { return task.id == drag->task; });
    if (drag->becamePose) {
        if (const Task* authored = m_project.stack.stack.find(drag->task)) {
            drag->before.authored.push_back(*authored);
            after.authored.push_back(*authored);
            after.authored.back().kind = TaskKind::Pose;
        }
    }
    placePoseEdit(drag->before, after);
    QString text = drag->becamePose ? tr("Turn %1 (now a pose task)").arg(drag->name) : tr("Move %1").arg(drag->name);
    if (after.unkeyed)
        text += tr(" (unkeyed)");
    // the command's redo applies `after` over the live drag state
    pushPoseEdit(text, std::move(drag->before), std::move(after));
    if (m_unkeyed)
        emit message(tr("Unkeyed change: key it (K) to keep it; it goes when the time changes"));
}

void Document::cancelDrag()
{
    if (!m_drag)
        return;
    std::unique_ptr<Drag> drag = std::move(m_drag);
    applyPoseSide(drag->before);
}

// ---- targets, joints, poses -----------------------------------------------------------------

void Document::moveTarget(const std::string& taskId, const Eigen::Vector3d& targetInBase)
{
    PoseSide before = poseSide();
    PoseSide after = before;
    Task* task = after.shown.find(taskId);
    if (!task || !targetInBase.allFinite())
        return;
    task->targetPosition = targetInBase;
    const QString text = tr("Move %1").arg(taskName(*task));
    solvePose(after, solverOptions());
    placePoseEdit(before, after);
    pushPoseEdit(text, std::move(before), std::move(after));
}

void Document::rotateTarget(const std::string& taskId, const Eigen::Quaterniond& orientationInBase)
{
    PoseSide before = poseSide();
    PoseSide after = before;
    Task* task = after.shown.find(taskId);
    if (!task || !orientationInBase.coeffs().allFinite() || orientationInBase.norm() < 1e-9)
        return;
    const QString name = taskName(*task);
    const bool becamePose = task->kind == TaskKind::Position;
    if (becamePose) {
        task->kind = TaskKind::Pose;
        if (const Task* authored = m_project.stack.stack.find(taskId)) {
            before.authored.push_back(*authored);
            after.authored.push_back(*authored);
            after.authored.back().kind = TaskKind::Pose;
        }
    }
    task->targetOrientation = orientationInBase.normalized();
    solvePose(after, solverOptions());
    placePoseEdit(before, after);
    pushPoseEdit(becamePose ? tr("Turn %1 (now a pose task)").arg(name) : tr("Turn %1").arg(name), std::move(before), std::move(after));
    if (becamePose)
        emit message(tr("%1 now holds its orientation as well as its position (a pose task); undo to make it a position task again").arg(name));
}

void Document::beginGesture()
{
    m_gesture = ++m_gestureCount;
}

void Document::endGesture()
{
    m_gesture = 0;
}

void Document::setJointValue(int dof, double value, bool resolve)
{
    if (dof < 0 || dof >= m_model->dofCount() || !std::isfinite(value))
        return;
    PoseSide before = poseSide();
    PoseSide after = before;
    const int n = m_model->dofCount();
    value = std::clamp(value, lowerLimits()[dof], upperLimits()[dof]);
    after.q[dof] = value;
    const QString name = QString::fromStdString(m_model->joints[m_model->dofJoints[dof]].name);
    // the value is the user's: the rest-pose tasks hold it from now on, or a lock does
    bool asRestTarget = false;
    if (m_jointValueMode == JointValueMode::RestTarget)
        for (Task& task : after.shown.tasks)
            if (task.kind == TaskKind::Posture && task.enabled && task.restPose.size() == n) {
                task.restPose[dof] = value;
                asRestTarget = true;
            }
    const std::vector<bool>& locks = solverOptions().locked;
    const bool lock = !asRestTarget;
    const bool newlyLocked = lock && !(dof < int(locks.size()) && locks[dof]);
    if (newlyLocked) {
        before.locked = locks;
        after.locked = locks;
        after.locked->resize(n, false);
        (*after.locked)[dof] = true;
    }
    const QString text = asRestTarget ? tr("Set %1 (rest target)").arg(name) : tr("Set %1 (locked)").arg(name);
    // the tasks the joint carries (on links beyond it, seen from a base it does not move) move
    // with it, other than the top level's pins and feet: their targets go where the new value
    // puts their links, so that they do not pull the joint back
    carryTargets(*m_model, m_model->dofJoints[dof], after.q, after.shown);
    after.lastSolve.reset();
    if (resolve) {
        // hold the joint where the user put it while the rest of the body restores the tasks
        SolverOptions options = solverOptions();
        options.locked.resize(n, false);
        options.locked[dof] = true;
        options.timeBudgetMs = std::min(options.timeBudgetMs, frameBudgetMs);
        auto result = solveStack(after.shown, after.q, options);
        if (result) {
            after.q = result->q;
            after.lastSolve = std::move(result.value());
        }
    }
    placePoseEdit(before, after);
    pushPoseEdit(text, std::move(before), std::move(after), JointValueKind, m_gesture);
    if (newlyLocked)
        emit message(m_jointValueMode == JointValueMode::Lock
                         ? tr("%1 is locked at the value you set; unlock it in the joint panel to let the solver move it").arg(name)
                         : tr("%1 is locked at the value you set: the stack has no rest-pose task to hold it as a rest target").arg(name));
}

void Document::setPose(const Eigen::VectorXd& q, const QString& text)
{
    if (q.size() != m_model->dofCount() || !q.allFinite())
        return;
    PoseSide before = poseSide();
    PoseSide after = before;
    after.q = q.cwiseMax(lowerLimits()).cwiseMin(upperLimits());
    // every target follows the new pose, so the next solve does not pull the body back
    KinematicsData data(*m_model);
    forwardKinematics(*m_model, data, after.q);
    after.lastSolve.reset();
    for (Task& task : after.shown.tasks) {
        const TaskKindBehaviour& behaviour = behaviourOf(task.kind);
        if (behaviour.hasEffectorLink() && task.link < 0)
            continue;
        behaviour.followConfiguration(*m_model, data, after.q, task);
    }
    placePoseEdit(before, after);
    pushPoseEdit(text, std::move(before), std::move(after));
}

void Document::discardUnkeyedChange()
{
    if (!m_unkeyed)
        return;
    PoseSide before = poseSide();
    PoseSide after = before;
    after.unkeyed = false;
    if (const Clip* clip = currentClip()) {
        // back to the clip's own frame at this time
        after.shown = m_project.stack.stack;
        applyKeyframes(*clip, m_time, m_project.stack.stack, after.shown);
        ClipEvaluation evaluation;
        if (!evaluateClip(m_project, *m_model, *clip, m_time, solveFunction(), evaluation)) {
            after.q = evaluation.q;
            after.lastSolve = evaluation.solve;
        }
    }
    pushPoseEdit(tr("Discard unkeyed change"), std::move(before), std::move(after));
}

} // namespace marionette::editor
