#include "marionette/editor/document.hpp"

#include <marionette/bake.hpp>
#include <marionette/srdf.hpp>
#include <marionette/urdf.hpp>

#include <QFileInfo>
#include <QUndoCommand>

#include <algorithm>
#include <cmath>
#include <utility>

namespace marionette::editor {

namespace {

// Undo command kinds; drags of one kind with one drag id merge into a single entry.
enum CommandKind { MoveTargetKind = 1, JointValueKind = 2, MoveKeysKind = 3 };

// Every edit of the document is a state transition: the command keeps the state before and
// after, so undo and redo restore the targets, the configuration and the stack exactly. Edits
// differ only in their text and in whether they merge, so one class serves them all.
class StateCommand final : public QUndoCommand {
public:
    StateCommand(Document& document, const QString& text, DocumentState before, DocumentState after, int kind, int dragId)
        : QUndoCommand(text), m_document(document), m_before(std::move(before)), m_after(std::move(after)), m_kind(kind), m_dragId(dragId)
    {
    }

    void undo() override { m_document.applyState(m_before); }
    void redo() override { m_document.applyState(m_after); }
    int id() const override { return m_dragId != 0 ? m_kind : -1; }
    bool mergeWith(const QUndoCommand* other) override
    {
        const auto* next = static_cast<const StateCommand*>(other);
        if (next->m_dragId != m_dragId || next->m_kind != m_kind)
            return false;
        m_after = next->m_after;
        return true;
    }

private:
    Document& m_document;
    DocumentState m_before;
    DocumentState m_after;
    int m_kind;
    int m_dragId;
};

// Targets are re-expressed when the anchor changes: T maps the old base frame into the new one.
void reexpressTarget(Task& task, const Eigen::Isometry3d& oldBaseInNewBase)
{
    task.targetPosition = oldBaseInNewBase * task.targetPosition;
    task.targetOrientation = Eigen::Quaterniond(oldBaseInNewBase.linear() * task.targetOrientation.toRotationMatrix());
    task.targetDirection = oldBaseInNewBase.linear() * task.targetDirection;
}

} // namespace

// ---------------------------------------------------------------------------------------------

Result<std::unique_ptr<Document>> Document::open(const QString& path, const QStringList& packagePaths)
{
    std::vector<std::string> roots;
    for (const QString& root : packagePaths)
        roots.push_back(root.toStdString());
    const std::string file = path.toStdString();
    if (path.endsWith(QLatin1String(".urdf"), Qt::CaseInsensitive) || path.endsWith(QLatin1String(".xml"), Qt::CaseInsensitive) ||
        path.endsWith(QLatin1String(".xacro"), Qt::CaseInsensitive)) {
        UrdfOptions options;
        options.packagePaths = roots;
        auto loaded = loadUrdfFile(file, options);
        if (!loaded)
            return loaded.error();
        auto project = newProject(*loaded->model, file, file);
        if (!project)
            return project.error();
        LoadedProject bound;
        bound.project = std::move(project.value());
        bound.model = loaded->model;
        bound.warnings = loaded->warnings;
        bound.project.packagePaths = roots;
        // a bare robot gets the automatic setup: feet pinned, balance, hands ready (setup.hpp)
        std::optional<Srdf> srdf;
        if (const std::string srdfPath = findSrdfBeside(file); !srdfPath.empty()) {
            if (auto read = readSrdfFile(srdfPath)) {
                srdf = std::move(read.value());
                const auto checked = checkSrdf(*loaded->model, *srdf, srdfPath);
                bound.warnings.insert(bound.warnings.end(), checked.begin(), checked.end());
            } else {
                bound.warnings.push_back(read.error());
            }
        }
        const RobotSetup setup = setupRobot(*loaded->model, srdf ? &*srdf : nullptr);
        applySetup(*loaded->model, setup, bound.project);
        bound.warnings.insert(bound.warnings.end(), setup.warnings.begin(), setup.warnings.end());
        return std::unique_ptr<Document>(new Document(std::move(bound), QString()));
    }
    ProjectLoadOptions options;
    options.extraPackagePaths = roots;
    auto loaded = loadProject(file, options);
    if (!loaded)
        return loaded.error();
    return std::unique_ptr<Document>(new Document(std::move(loaded.value()), QFileInfo(path).absoluteFilePath()));
}

Document::Document(LoadedProject loaded, QString path)
    : m_model(loaded.model)
    , m_project(std::move(loaded.project))
    , m_kinematics(*m_model)
    , m_solver(m_model)
    , m_warnings(std::move(loaded.warnings))
    , m_robotChanges(std::move(loaded.robotChanges))
    , m_path(std::move(path))
{
    const Model& model = *m_model;
    // the pose the editor showed when the project was saved, else the first key, else zero
    m_q = model.clamp(Eigen::VectorXd::Zero(model.dofCount()));
    if (!m_project.clips.empty() && !m_project.clips.front().keyframes.empty() &&
        m_project.clips.front().keyframes.front().q.size() == model.dofCount())
        m_q = m_project.clips.front().keyframes.front().q;
    if (const auto pose = m_project.editor.find("configuration"); pose != m_project.editor.end() && pose->is_object()) {
        for (const auto& [name, value] : pose->items()) {
            const int dof = model.findDof(name);
            if (dof >= 0 && value.is_number() && std::isfinite(value.get<double>()))
                m_q[dof] = value.get<double>();
        }
    }
    m_q = model.clamp(m_q);
    m_anchor.link = std::max(0, model.findLink(m_project.anchorLink));
    m_anchor.linkInWorld = m_project.anchorInWorld;
    updateKinematics();
    if (m_path.isEmpty() && m_project.anchorInWorld.isApprox(Eigen::Isometry3d::Identity())) {
        // a robot fresh from its URDF stands on the ground: its lowest frame at z = 0
        double lowest = 0.0;
        for (const Eigen::Isometry3d& placement : m_kinematics.linkInWorld)
            lowest = std::min(lowest, placement.translation().z());
        m_anchor.linkInWorld.translation().z() -= lowest;
        m_project.anchorInWorld = m_anchor.linkInWorld;
        updateKinematics();
    }
    // the clip and time the timeline showed when the project was saved
    if (!m_project.clips.empty())
        m_currentClip = m_project.clips.front().id;
    if (const auto clip = m_project.editor.find("clip"); clip != m_project.editor.end() && clip->is_string() && m_project.findClip(clip->get<std::string>()))
        m_currentClip = clip->get<std::string>();
    if (const auto time = m_project.editor.find("time_s"); time != m_project.editor.end() && time->is_number() && currentClip())
        m_time = std::clamp(time->get<double>(), 0.0, currentClip()->duration);
    m_undo.setClean();
}

Document::~Document() = default;

QString Document::displayName() const
{
    if (!m_path.isEmpty())
        return QFileInfo(m_path).fileName();
    return QStringLiteral("untitled (%1)").arg(QString::fromStdString(m_model->name));
}

std::optional<Error> Document::save(const QString& path)
{
    const QString target = path.isEmpty() ? m_path : path;
    if (target.isEmpty())
        return Error{"", "", "the project has no file name yet"};
    nlohmann::json pose = nlohmann::json::object();
    for (int d = 0; d < m_model->dofCount(); ++d)
        pose[m_model->joints[m_model->dofJoints[d]].name] = m_q[d];
    m_project.editor["configuration"] = pose;
    m_project.editor["clip"] = m_currentClip;
    m_project.editor["time_s"] = m_time;
    if (auto error = saveProject(target.toStdString(), *m_model, m_project))
        return error;
    const QString absolute = QFileInfo(target).absoluteFilePath();
    if (absolute != m_path) {
        m_path = absolute;
        emit fileChanged();
    }
    m_undo.setClean();
    return std::nullopt;
}

std::optional<Error> Document::saveCopy(const QString& path, const nlohmann::json& editorExtra) const
{
    Project copy = m_project;
    nlohmann::json pose = nlohmann::json::object();
    for (int d = 0; d < m_model->dofCount(); ++d)
        pose[m_model->joints[m_model->dofJoints[d]].name] = m_q[d];
    copy.editor["configuration"] = pose;
    copy.editor["clip"] = m_currentClip;
    copy.editor["time_s"] = m_time;
    for (const auto& [key, value] : editorExtra.items())
        copy.editor[key] = value;
    return saveProject(path.toStdString(), *m_model, copy);
}

void Document::adoptRecovered(const QString& originalPath)
{
    m_path = originalPath.isEmpty() ? QString() : QFileInfo(originalPath).absoluteFilePath();
    m_project.editor.erase("recovery");
    m_undo.resetClean();
    emit fileChanged();
}

void Document::selectLink(int link)
{
    if (link == m_selectedLink)
        return;
    m_selectedLink = link;
    emit selectionChanged();
}

void Document::selectTask(const std::string& id)
{
    if (id == m_selectedTask)
        return;
    m_selectedTask = id;
    emit selectionChanged();
}

// ---- state --------------------------------------------------------------------------------

DocumentState Document::state() const
{
    return DocumentState{m_project.stack, m_project.clips, m_q, m_project.anchorLink, m_project.anchorInWorld};
}

void Document::applyState(const DocumentState& state)
{
    const bool stackChanged = true; // targets move with nearly every edit
    const bool limits = state.stack.options.lowerLimits != m_project.stack.options.lowerLimits ||
                        state.stack.options.upperLimits != m_project.stack.options.upperLimits ||
                        state.stack.options.locked != m_project.stack.options.locked ||
                        state.stack.options.jointWeights != m_project.stack.options.jointWeights;
    m_project.stack = state.stack;
    m_project.clips = state.clips;
    ++m_revision;
    if (!m_project.findClip(m_currentClip))
        m_currentClip = m_project.clips.empty() ? std::string() : m_project.clips.front().id;
    if (const Clip* clip = currentClip()) {
        m_time = std::clamp(m_time, 0.0, clip->duration);
        std::erase_if(m_selectedKeys, [&](const std::string& id) { return !clip->findKeyframe(id); });
    } else {
        m_selectedKeys.clear();
    }
    m_project.anchorLink = state.anchorLink;
    m_project.anchorInWorld = state.anchorInWorld;
    m_anchor.link = std::max(0, m_model->findLink(state.anchorLink));
    m_anchor.linkInWorld = state.anchorInWorld;
    m_q = state.q;
    updateKinematics();
    if (limits)
        emit limitsChanged();
    if (stackChanged)
        emit this->stackChanged();
    emit configurationChanged();
    emit clipsChanged();
}

void Document::updateKinematics()
{
    forwardKinematics(*m_model, m_kinematics, m_q);
    placeInWorld(*m_model, m_kinematics, m_anchor);
}

Result<SolveResult> Document::solveFrom(const StackDocument& stack, const Eigen::VectorXd& seed, double budgetMs)
{
    SolverOptions options = stack.options;
    options.timeBudgetMs = std::min(options.timeBudgetMs, budgetMs);
    return m_solver.solve(stack.stack, seed, options);
}

void Document::applyRobotSetup(const RobotSetup& setup)
{
    Project withSetup = m_project;
    applySetup(*m_model, setup, withSetup);
    m_project.extra["setup"] = withSetup.extra["setup"];
    m_project.contacts = withSetup.contacts;
    DocumentState next = state();
    next.stack = withSetup.stack;
    next.anchorLink = withSetup.anchorLink;
    next.anchorInWorld = withSetup.anchorInWorld;
    next.q = setup.restPose;
    pushState(tr("Robot setup"), solvedState(std::move(next)));
}

DocumentState Document::solvedState(DocumentState state)
{
    bool anyTask = false;
    for (const Task& task : state.stack.stack.tasks)
        anyTask = anyTask || task.enabled;
    if (!anyTask)
        return state;
    auto result = solveFrom(state.stack, state.q);
    if (!result) {
        m_warnings.push_back(result.error());
        return state;
    }
    state.q = result->q;
    m_lastSolve = std::move(result.value());
    emit solved();
    return state;
}

void Document::pushState(const QString& text, DocumentState after, int kind, int dragId)
{
    m_undo.push(new StateCommand(*this, text, state(), std::move(after), kind, dragId));
}

Task* Document::findTask(DocumentState& state, const std::string& id)
{
    return state.stack.stack.find(id);
}

std::string Document::freshTaskId(const std::string& stem) const
{
    if (!stack().find(stem))
        return stem;
    for (int i = 2;; ++i) {
        const std::string id = stem + "_" + std::to_string(i);
        if (!stack().find(id))
            return id;
    }
}

Eigen::Vector3d Document::worldPoint(int link, const Eigen::Vector3d& pointInLink) const
{
    return m_kinematics.linkInWorld[link] * pointInLink;
}

Eigen::VectorXd Document::lowerLimits() const
{
    const auto& lower = solverOptions().lowerLimits;
    return lower.size() == m_model->dofCount() ? lower : m_model->lowerLimits();
}

Eigen::VectorXd Document::upperLimits() const
{
    const auto& upper = solverOptions().upperLimits;
    return upper.size() == m_model->dofCount() ? upper : m_model->upperLimits();
}

// ---- edits ----------------------------------------------------------------------------------

void Document::moveTarget(const std::string& taskId, const Eigen::Vector3d& targetInBase, int dragId)
{
    DocumentState next = state();
    Task* task = findTask(next, taskId);
    if (!task || !targetInBase.allFinite())
        return;
    task->targetPosition = targetInBase;
    const QString text = tr("Move %1").arg(QString::fromStdString(task->name.empty() ? task->id : task->name));
    next = solvedState(std::move(next));
    recordKey(next);
    pushState(text, std::move(next), MoveTargetKind, dragId);
}

void Document::rotateTarget(const std::string& taskId, const Eigen::Quaterniond& orientationInBase, int dragId)
{
    DocumentState next = state();
    Task* task = findTask(next, taskId);
    if (!task || !orientationInBase.coeffs().allFinite() || orientationInBase.norm() < 1e-9)
        return;
    if (task->kind == TaskKind::Position)
        task->kind = TaskKind::Pose;
    task->targetOrientation = orientationInBase.normalized();
    const QString text = tr("Move %1").arg(QString::fromStdString(task->name.empty() ? task->id : task->name));
    next = solvedState(std::move(next));
    recordKey(next);
    pushState(text, std::move(next), MoveTargetKind, dragId);
}

std::string Document::grabLink(int link, const Eigen::Vector3d& pointInLink, int dragId)
{
    // a task already on this link, or on a frame fixed to it (a hand on its forearm), is the
    // one the user means to move; pins are moved only by re-pinning
    for (const Task& task : stack().tasks) {
        if (!task.enabled || task.id.rfind("pin_", 0) == 0 || task.link < 0 || (task.kind != TaskKind::Position && task.kind != TaskKind::Pose))
            continue;
        int carrier = task.link;
        while (carrier != link && carrier > 0 && m_model->joints[m_model->links[carrier].parentJoint].type == JointType::Fixed)
            carrier = m_model->links[carrier].parentLink;
        if (carrier == link)
            return task.id;
    }
    DocumentState next = state();
    Task task;
    task.kind = TaskKind::Position;
    task.id = freshTaskId("drag_" + m_model->links[link].name);
    task.name = m_model->links[link].name;
    task.level = 3; // feet pinned first (1), balance second (2), hands third
    task.base = m_anchor.link;
    task.link = link;
    task.pointInLink = pointInLink;
    task.targetPosition = relativeTransform(*m_model, m_kinematics, m_anchor.link, link) * pointInLink;
    next.stack.stack.tasks.push_back(task);
    pushState(tr("Move %1").arg(QString::fromStdString(task.name)), std::move(next), MoveTargetKind, dragId);
    return task.id;
}

void Document::addTask(Task task)
{
    if (task.id.empty() || stack().find(task.id))
        task.id = freshTaskId(task.id.empty() ? std::string(toString(task.kind)) : task.id);
    DocumentState next = state();
    const QString text = tr("Add task %1").arg(QString::fromStdString(task.name.empty() ? task.id : task.name));
    next.stack.stack.tasks.push_back(std::move(task));
    pushState(text, solvedState(std::move(next)));
}

void Document::removeTask(const std::string& taskId)
{
    DocumentState next = state();
    auto& tasks = next.stack.stack.tasks;
    const auto it = std::find_if(tasks.begin(), tasks.end(), [&](const Task& t) { return t.id == taskId; });
    if (it == tasks.end())
        return;
    const QString text = tr("Remove task %1").arg(QString::fromStdString(it->name.empty() ? it->id : it->name));
    tasks.erase(it);
    if (m_selectedTask == taskId)
        selectTask({});
    pushState(text, solvedState(std::move(next)));
}

void Document::moveTask(const std::string& taskId, int level, int indexInStack)
{
    DocumentState next = state();
    auto& tasks = next.stack.stack.tasks;
    const auto it = std::find_if(tasks.begin(), tasks.end(), [&](const Task& t) { return t.id == taskId; });
    if (it == tasks.end() || it->kind == TaskKind::LoopClosure)
        return;
    level = std::max(1, level); // level 1 is the most important a user task can have
    Task moved = *it;
    if (moved.level == level && indexInStack == int(it - tasks.begin()))
        return;
    moved.level = level;
    tasks.erase(it);
    indexInStack = std::clamp(indexInStack, 0, int(tasks.size()));
    tasks.insert(tasks.begin() + indexInStack, moved);
    pushState(tr("Move %1 to level %2").arg(QString::fromStdString(moved.name.empty() ? moved.id : moved.name)).arg(level),
              solvedState(std::move(next)));
}

void Document::editTask(const Task& task, const QString& text)
{
    DocumentState next = state();
    Task* existing = findTask(next, task.id);
    if (!existing)
        return;
    *existing = task;
    pushState(text, solvedState(std::move(next)));
}

void Document::setTaskEnabled(const std::string& taskId, bool enabled)
{
    DocumentState next = state();
    Task* task = findTask(next, taskId);
    if (!task || task->enabled == enabled)
        return;
    task->enabled = enabled;
    const QString name = QString::fromStdString(task->name.empty() ? task->id : task->name);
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
    auto& tasks = next.stack.stack.tasks;
    tasks.erase(std::remove_if(tasks.begin(), tasks.end(), [&](const Task& t) { return t.id == task.id; }), tasks.end());
    tasks.insert(tasks.begin(), task);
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
    for (Task& task : next.stack.stack.tasks) {
        if (task.base == oldAnchor && task.kind != TaskKind::LoopClosure && task.kind != TaskKind::JointValue &&
            task.kind != TaskKind::Posture) {
            task.base = link;
            reexpressTarget(task, oldInNew);
        }
    }
    // a pin on the new anchor is now meaningless: the anchor is fixed anyway
    auto& tasks = next.stack.stack.tasks;
    tasks.erase(std::remove_if(tasks.begin(), tasks.end(), [&](const Task& t) { return t.link == link && t.id.rfind("pin_", 0) == 0; }),
                tasks.end());
    next.anchorLink = m_model->links[link].name;
    next.anchorInWorld = m_kinematics.linkInWorld[link];
    pushState(tr("Anchor %1").arg(QString::fromStdString(m_model->links[link].name)), std::move(next));
}

void Document::setJointValue(int dof, double value, bool resolve, int dragId)
{
    if (dof < 0 || dof >= m_model->dofCount() || !std::isfinite(value))
        return;
    DocumentState next = state();
    next.q[dof] = std::clamp(value, lowerLimits()[dof], upperLimits()[dof]);
    const QString text = tr("Set %1").arg(QString::fromStdString(m_model->joints[m_model->dofJoints[dof]].name));
    if (resolve) {
        // hold the joint where the user put it while the rest of the body restores the tasks
        std::vector<bool> locked = next.stack.options.locked;
        locked.resize(m_model->dofCount(), false);
        StackDocument solving = next.stack;
        solving.options.locked = locked;
        solving.options.locked[dof] = true;
        auto result = solveFrom(solving, next.q);
        if (result) {
            next.q = result->q;
            m_lastSolve = std::move(result.value());
            emit solved();
        }
    }
    recordKey(next);
    pushState(text, std::move(next), JointValueKind, dragId);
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
    for (Task& task : next.stack.stack.tasks) {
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
    recordKey(next);
    pushState(text, std::move(next));
}

// ---- clips and time -------------------------------------------------------------------------

Keyframe keyOf(const TaskStack& stack, const Eigen::VectorXd& q)
{
    Keyframe key;
    key.q = q;
    for (const Task& task : stack.tasks) {
        if (task.kind == TaskKind::LoopClosure)
            continue;
        key.targets[task.id] = targetOf(task);
        if (task.enabled)
            key.activeTasks.push_back(task.id);
    }
    std::sort(key.activeTasks.begin(), key.activeTasks.end());
    return key;
}

const Clip* Document::currentClip() const
{
    return m_project.findClip(m_currentClip);
}

Clip* Document::currentClip(DocumentState& state) const
{
    for (Clip& clip : state.clips)
        if (clip.id == m_currentClip)
            return &clip;
    return nullptr;
}

void Document::setCurrentClip(const std::string& id)
{
    if (id == m_currentClip || !m_project.findClip(id))
        return;
    m_currentClip = id;
    m_selectedKeys.clear();
    emit keySelectionChanged();
    setCurrentTime(0.0);
}

void Document::setAutoKey(bool on)
{
    m_autoKey = on;
}

void Document::selectKeys(std::vector<std::string> ids)
{
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    if (ids == m_selectedKeys)
        return;
    m_selectedKeys = std::move(ids);
    emit keySelectionChanged();
}

Document::Evaluation Document::evaluate(const Clip& clip, double time)
{
    Evaluation evaluation;
    evaluation.stack = stack();
    evaluation.q = m_q;
    if (clip.keyframes.empty())
        return evaluation;
    time = std::clamp(time, 0.0, clip.duration);
    applyKeyframes(clip, time, stack(), evaluation.stack);
    sampleJointSpace(clip, time, evaluation.q);
    if (evaluation.q.size() != m_model->dofCount()) {
        evaluation.q = m_q;
        return evaluation;
    }
    if (solvedAt(clip, time)) {
        // the same stack the bake solves, seeded with the joint-space interpolation
        SolverOptions options = solverOptions();
        options.timeBudgetMs = std::min(options.timeBudgetMs, 30.0);
        if (auto result = m_solver.solve(evaluation.stack, evaluation.q, options)) {
            evaluation.q = result->q;
            evaluation.solved = true;
            m_lastSolve = std::move(result.value());
            emit solved();
        }
    }
    return evaluation;
}

void Document::setCurrentTime(double time)
{
    const Clip* clip = currentClip();
    if (!clip || !std::isfinite(time))
        return;
    m_time = std::clamp(time, 0.0, clip->duration);
    if (!clip->keyframes.empty()) {
        Evaluation evaluation = evaluate(*clip, m_time);
        m_project.stack.stack = std::move(evaluation.stack);
        m_q = std::move(evaluation.q);
        updateKinematics();
        emit targetsChanged();
        emit configurationChanged();
    }
    emit timeChanged();
}

void Document::recordKey(DocumentState& state) const
{
    Clip* clip = currentClip(state);
    if (!clip)
        return;
    Keyframe* key = nullptr;
    if (m_autoKey) {
        key = &clip->setKeyframe(m_time, state.q); // a new key takes the interpolation of the one before
    } else if (m_selectedKeys.size() == 1) {
        key = clip->findKeyframe(m_selectedKeys.front());
    }
    if (!key)
        return;
    Keyframe recorded = keyOf(state.stack.stack, state.q);
    key->q = recorded.q;
    key->targets = std::move(recorded.targets);
    key->activeTasks = std::move(recorded.activeTasks);
}

std::string Document::addClip(const std::string& name)
{
    DocumentState next = state();
    Clip clip;
    clip.id = m_project.freshClipId();
    clip.name = name.empty() ? clip.id : name;
    Keyframe key = keyOf(stack(), m_q);
    key.id = clip.freshKeyframeId();
    clip.keyframes.push_back(std::move(key));
    next.clips.push_back(clip);
    pushState(tr("Add clip %1").arg(QString::fromStdString(clip.name)), std::move(next));
    setCurrentClip(clip.id);
    return clip.id;
}

void Document::renameClip(const std::string& id, const std::string& name)
{
    DocumentState next = state();
    for (Clip& clip : next.clips) {
        if (clip.id == id && !name.empty() && clip.name != name) {
            clip.name = name;
            pushState(tr("Rename clip %1").arg(QString::fromStdString(name)), std::move(next));
            return;
        }
    }
}

std::string Document::duplicateClip(const std::string& id)
{
    const Clip* original = m_project.findClip(id);
    if (!original)
        return {};
    DocumentState next = state();
    Clip copy = *original;
    copy.id = m_project.freshClipId();
    copy.name = original->name + " copy";
    next.clips.push_back(copy);
    pushState(tr("Duplicate clip %1").arg(QString::fromStdString(original->name)), std::move(next));
    setCurrentClip(copy.id);
    return copy.id;
}

void Document::removeClip(const std::string& id)
{
    DocumentState next = state();
    const auto it = std::find_if(next.clips.begin(), next.clips.end(), [&](const Clip& c) { return c.id == id; });
    if (it == next.clips.end())
        return;
    const QString text = tr("Delete clip %1").arg(QString::fromStdString(it->name));
    next.clips.erase(it);
    pushState(text, std::move(next));
    emit timeChanged();
}

void Document::setClipTiming(const std::string& id, double duration, double frameRate, double speed, bool loop, const QString& text)
{
    if (!(duration > 0.0) || !(frameRate > 0.0) || !(speed > 0.0) || !std::isfinite(duration) || !std::isfinite(frameRate) || !std::isfinite(speed))
        return;
    DocumentState next = state();
    for (Clip& clip : next.clips) {
        if (clip.id != id)
            continue;
        if (clip.duration == duration && clip.frameRate == frameRate && clip.speed == speed && clip.loop == loop)
            return;
        // keys past a shortened end move onto it (the last one wins)
        const double latest = clip.keyframes.empty() ? 0.0 : clip.keyframes.back().time;
        if (duration < latest)
            duration = latest;
        clip.duration = duration;
        clip.frameRate = frameRate;
        clip.speed = speed;
        clip.loop = loop;
        pushState(text.isEmpty() ? tr("Clip timing") : text, std::move(next));
        return;
    }
}

void Document::setClipSpeed(const std::string& id, double speed, const QString& text)
{
    if (const Clip* clip = m_project.findClip(id))
        setClipTiming(id, clip->duration, clip->frameRate, speed, clip->loop, text);
}

std::string Document::addKey(double time)
{
    DocumentState next = state();
    Clip* clip = currentClip(next);
    if (!clip || !std::isfinite(time))
        return {};
    time = std::clamp(time, 0.0, clip->duration);
    Keyframe recorded = keyOf(next.stack.stack, next.q);
    Keyframe* key = clip->keyframeAt(time);
    if (!key) {
        // a new key takes the interpolation of the segment it splits (setKeyframe: of the key
        // before it; the first key: of the one after it)
        key = &clip->setKeyframe(time, next.q);
        if (key == &clip->keyframes.front() && clip->keyframes.size() > 1) {
            key->interpolation = clip->keyframes[1].interpolation;
            key->space = clip->keyframes[1].space;
        }
    }
    key->q = recorded.q;
    key->targets = std::move(recorded.targets);
    key->activeTasks = std::move(recorded.activeTasks);
    const std::string id = key->id;
    pushState(tr("Key at %1 s").arg(time, 0, 'f', 3), std::move(next));
    selectKeys({id});
    return id;
}

void Document::removeKeys(const std::vector<std::string>& ids)
{
    DocumentState next = state();
    Clip* clip = currentClip(next);
    if (!clip || ids.empty())
        return;
    const auto before = clip->keyframes.size();
    std::erase_if(clip->keyframes, [&](const Keyframe& key) { return std::find(ids.begin(), ids.end(), key.id) != ids.end(); });
    if (clip->keyframes.size() == before)
        return;
    const int removed = int(before - clip->keyframes.size());
    pushState(removed == 1 ? tr("Delete key") : tr("Delete %1 keys").arg(removed), std::move(next));
    selectKeys({});
}

void Document::moveKeys(const std::vector<std::string>& ids, double delta, int dragId)
{
    DocumentState next = state();
    Clip* clip = currentClip(next);
    if (!clip || ids.empty() || !std::isfinite(delta))
        return;
    const auto moving = [&](const Keyframe& key) { return std::find(ids.begin(), ids.end(), key.id) != ids.end(); };
    // the whole selection moves together and stops at the clip's ends
    double earliest = clip->duration, latest = 0.0;
    for (const Keyframe& key : clip->keyframes) {
        if (moving(key)) {
            earliest = std::min(earliest, key.time);
            latest = std::max(latest, key.time);
        }
    }
    if (earliest > latest)
        return;
    delta = std::clamp(delta, -earliest, clip->duration - latest);
    for (Keyframe& key : clip->keyframes)
        if (moving(key))
            key.time += delta;
    std::stable_sort(clip->keyframes.begin(), clip->keyframes.end(), [](const Keyframe& a, const Keyframe& b) { return a.time < b.time; });
    for (std::size_t i = 1; i < clip->keyframes.size(); ++i)
        if (clip->keyframes[i].time - clip->keyframes[i - 1].time < 1e-9)
            return; // two keys would share a time: the move stops short of it
    pushState(ids.size() == 1 ? tr("Move key") : tr("Move %1 keys").arg(ids.size()), std::move(next), MoveKeysKind, dragId);
}

void Document::setKeyTime(const std::string& id, double time)
{
    const Clip* clip = currentClip();
    const Keyframe* key = clip ? clip->findKeyframe(id) : nullptr;
    if (key)
        moveKeys({id}, time - key->time);
}

void Document::editKeys(const std::vector<std::string>& ids, const QString& text, const std::function<bool(Keyframe&)>& edit)
{
    DocumentState next = state();
    Clip* clip = currentClip(next);
    if (!clip)
        return;
    bool changed = false;
    for (Keyframe& key : clip->keyframes)
        if (std::find(ids.begin(), ids.end(), key.id) != ids.end())
            changed = edit(key) || changed;
    if (changed)
        pushState(text, std::move(next));
}

void Document::setKeyInterpolation(const std::vector<std::string>& ids, Interpolation interpolation)
{
    const std::string_view name = toString(interpolation);
    editKeys(ids, tr("Interpolation %1").arg(QString::fromUtf8(name.data(), int(name.size()))), [interpolation](Keyframe& key) {
        return std::exchange(key.interpolation, interpolation) != interpolation;
    });
}

void Document::setKeySpace(const std::vector<std::string>& ids, InterpolationSpace space)
{
    editKeys(ids, space == InterpolationSpace::Task ? tr("Interpolate in task space") : tr("Interpolate in joint space"),
             [space](Keyframe& key) { return std::exchange(key.space, space) != space; });
}

std::vector<std::string> Document::pasteKeys(const std::vector<Keyframe>& keys, double time, const QString& text)
{
    DocumentState next = state();
    Clip* clip = currentClip(next);
    std::vector<std::string> ids;
    if (!clip || keys.empty() || !std::isfinite(time))
        return ids;
    const double first = keys.front().time;
    for (const Keyframe& source : keys) {
        if (source.q.size() != m_model->dofCount())
            continue;
        const double at = time + (source.time - first);
        if (at < -1e-9 || at > clip->duration + 1e-9)
            continue;
        Keyframe copy = source;
        copy.time = std::clamp(at, 0.0, clip->duration);
        std::erase_if(clip->keyframes, [&](const Keyframe& key) { return std::abs(key.time - copy.time) < 1e-9; });
        copy.id = clip->freshKeyframeId();
        const auto position = std::upper_bound(clip->keyframes.begin(), clip->keyframes.end(), copy.time,
                                               [](double t, const Keyframe& key) { return t < key.time; });
        ids.push_back(copy.id);
        clip->keyframes.insert(position, std::move(copy));
    }
    if (ids.empty())
        return ids;
    pushState(text.isEmpty() ? tr("Paste %1 key(s)").arg(ids.size()) : text, std::move(next));
    selectKeys(ids);
    return ids;
}

} // namespace marionette::editor
