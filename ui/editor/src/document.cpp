#include "marionette/editor/document.hpp"

#include "documentinternal.hpp"

#include <marionette/bake.hpp>
#include <marionette/render/meshpoints.hpp>
#include <marionette/srdf.hpp>
#include <marionette/urdf.hpp>

#include <QFileInfo>
#include <QTimer>
#include <QUndoCommand>

#include <atomic>
#include <map>

#include <algorithm>
#include <cmath>
#include <utility>

namespace marionette::editor {

namespace {

std::atomic<long long> snapshots{0};

nlohmann::json mirrorJson(const Model& model, const MirrorMap& map)
{
    nlohmann::json pairs = nlohmann::json::array();
    for (const auto& [a, b] : mirrorPairs(model, map))
        pairs.push_back(nlohmann::json::array({a, b}));
    return pairs;
}

// A structural edit is a state transition: the command keeps the state before and after, so undo
// and redo restore the targets, the configuration and the stack exactly. Such edits differ only in
// their text, so one class serves them all. (The hot edits have their own commands, which keep
// only what they touch: documentpose.cpp, documentclips.cpp.)
class StateCommand final : public QUndoCommand {
public:
    StateCommand(Document& document, const QString& text, DocumentState before, DocumentState after)
        : QUndoCommand(text), m_document(document), m_before(std::move(before)), m_after(std::move(after))
    {
    }

    void undo() override { m_document.applyState(m_before); }
    void redo() override { m_document.applyState(m_after); }

private:
    Document& m_document;
    DocumentState m_before;
    DocumentState m_after;
};

// A robot setup also replaces the saved roles and the feet's contact surfaces, which no other
// edit touches: this command holds them beside the state, so that other snapshots stay without them.
class RobotSetupCommand final : public QUndoCommand {
public:
    struct Roles {
        nlohmann::json setup; // the project's "setup" member; null when it had none
        std::vector<ContactSurface> contacts;
    };

    RobotSetupCommand(Document& document, const QString& text, DocumentState before, DocumentState after, Roles rolesBefore, Roles rolesAfter)
        : QUndoCommand(text)
        , m_document(document)
        , m_before(std::move(before))
        , m_after(std::move(after))
        , m_rolesBefore(std::move(rolesBefore))
        , m_rolesAfter(std::move(rolesAfter))
    {
    }

    // the roles first: the state's signals redraw the support polygon from the contacts
    void undo() override
    {
        m_document.applySetupRoles(m_rolesBefore.setup, m_rolesBefore.contacts);
        m_document.applyState(m_before);
    }
    void redo() override
    {
        m_document.applySetupRoles(m_rolesAfter.setup, m_rolesAfter.contacts);
        m_document.applyState(m_after);
    }

private:
    Document& m_document;
    DocumentState m_before;
    DocumentState m_after;
    Roles m_rolesBefore;
    Roles m_rolesAfter;
};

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
        const RobotSetup setup = setupRobot(*loaded->model, srdf ? &*srdf : nullptr, setupOptions());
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
    // the pose the editor showed when the project was saved, else the first key, else the rest pose
    // (a robot fresh from its URDF starts in the setup's ready pose), else zero
    const Task* rest = m_project.stack.stack.restPoseTask(model.dofCount());
    m_q = rest ? rest->restPose : model.clamp(Eigen::VectorXd::Zero(model.dofCount()));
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
    m_mirror = detectMirrorMap(model);
    if (const auto mirror = m_project.editor.find("mirror"); mirror != m_project.editor.end() && mirror->is_array()) {
        std::vector<std::pair<std::string, std::string>> pairs;
        for (const auto& pair : *mirror)
            if (pair.is_array() && pair.size() == 2 && pair[0].is_string() && pair[1].is_string())
                pairs.emplace_back(pair[0].get<std::string>(), pair[1].get<std::string>());
        m_mirror = mirrorMapFromPairs(model, pairs);
    }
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
    m_shown = m_project.stack.stack;
    reevaluateTargets();
    m_undo.setClean();
}

Document::~Document() = default;

QString Document::displayName() const
{
    if (!m_path.isEmpty())
        return QFileInfo(m_path).fileName();
    if (!m_templateName.isEmpty())
        return tr("untitled copy of %1").arg(m_templateName);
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
    m_project.editor["mirror"] = mirrorJson(*m_model, m_mirror);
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
    copy.editor["mirror"] = mirrorJson(*m_model, m_mirror);
    for (const auto& [key, value] : editorExtra.items())
        copy.editor[key] = value;
    return saveProject(path.toStdString(), *m_model, copy);
}

void Document::becomeUntitledCopy()
{
    if (m_path.isEmpty())
        return;
    m_templateName = QFileInfo(m_path).fileName();
    m_path.clear();
    emit fileChanged();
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

long long Document::snapshotCount()
{
    return snapshots.load();
}

DocumentState Document::state() const
{
    ++snapshots;
    return DocumentState{m_project.stack, m_project.clips, m_project.anchorLink, m_project.anchorInWorld, m_mirror, m_project.collision,
                         m_q, m_shown, m_unkeyed, m_lastSolve};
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
    m_mirror = state.mirror;
    m_project.collision = state.collision;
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
    m_eval.stack = {}; // the tasks may have changed
    const bool unkeyedBefore = restoreEvaluation(state.q, state.shown, state.unkeyed, state.lastSolve);
    if (limits)
        emit limitsChanged();
    if (stackChanged)
        emit this->stackChanged();
    emit configurationChanged();
    emit clipsChanged();
    if (unkeyedBefore != m_unkeyed)
        emit unkeyedChanged();
    emit solved();
}

bool Document::restoreEvaluation(const Eigen::VectorXd& q, const TaskStack& shown, bool unkeyed, const std::optional<SolveResult>& solve)
{
    m_q = q;
    m_shown = shown;
    const bool unkeyedBefore = std::exchange(m_unkeyed, unkeyed);
    if (!m_unkeyed)
        reevaluateTargets(); // the clip's targets at the current time, from the restored keys
    updateKinematics();
    restoreSolve(solve);
    return unkeyedBefore;
}

void Document::restoreSolve(const std::optional<SolveResult>& solve)
{
    // the restored solve where it gave this pose, so that no panel shows the undone one; else
    // the residuals at the pose, from a solve without iterations. With avoidance, that solve
    // also gives the pose's closest pair
    const bool same = solve && solve->q == m_q;
    if (same && !avoidsCollisions()) {
        m_lastSolve = solve;
        return;
    }
    SolverOptions options = solverOptions();
    options.maxIterations = 0;
    auto residuals = solveStack(m_shown, m_q, options);
    if (same)
        m_lastSolve = solve;
    else if (residuals)
        m_lastSolve = std::move(residuals.value());
}

void Document::reevaluateTargets()
{
    // the authored tasks, with the targets and active tasks the current clip gives now
    const Clip* clip = currentClip();
    TaskStack shown = m_project.stack.stack;
    if (clip && !clip->keyframes.empty())
        applyKeyframes(*clip, std::clamp(m_time, 0.0, clip->duration), m_project.stack.stack, shown);
    m_shown = std::move(shown);
}

void Document::updateKinematics()
{
    forwardKinematics(*m_model, m_kinematics, m_q);
    placeInWorld(*m_model, m_kinematics, m_anchor);
}

Result<SolveResult> Document::solveFrom(const TaskStack& stack, const Eigen::VectorXd& seed, double budgetMs)
{
    SolverOptions options = solverOptions();
    options.timeBudgetMs = std::min(options.timeBudgetMs, budgetMs);
    return solveStack(stack, seed, options);
}

Result<SolveResult> Document::solveStack(const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options)
{
    if (AvoidingSolver* avoiding = avoidingSolver()) {
        auto result = avoiding->solve(stack, seed, options);
        m_closest = avoiding->closest();
        return result;
    }
    m_closest = ClosestPair{};
    return m_solver.solve(stack, seed, options);
}

SolveFunction Document::solveFunction()
{
    return [this](const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options) { return solveStack(stack, seed, options); };
}

AvoidingSolver* Document::avoidingSolver()
{
    if (!m_project.collision.avoid)
        return nullptr;
    const std::string path = m_path.toStdString();
    std::string key = collisionModelKey(m_project, path);
    key += "|" + std::to_string(m_project.collision.margin) + "|" + std::to_string(m_project.collision.influence);
    if (key != m_avoidingKey) {
        // as the bake and `check` build it: the project's pair choices and SRDF, meshes as hulls
        m_avoidingKey = key;
        m_avoiding.reset();
        CollisionBuildOptions options;
        options.readMesh = render::meshPointsReader();
        std::vector<Warning> warnings;
        auto built = projectCollisionModel(m_project, *m_model, path, options, warnings);
        if (!built) {
            m_warnings.push_back(built.error());
            emit message(tr("Self-collision avoidance is off: %1").arg(QString::fromStdString(built.error().message())));
        } else {
            m_avoiding = std::make_unique<AvoidingSolver>(m_model, std::make_shared<const CollisionModel>(std::move(built.value())),
                                                          avoidanceSettingsOf(m_project, *m_model));
        }
    }
    return m_avoiding.get();
}

QString Document::closestPairName() const
{
    if (m_closest.first < 0)
        return {};
    return QString::fromStdString(m_model->links[m_closest.first].name + " / " + m_model->links[m_closest.second].name);
}

void Document::setCollisionAvoidance(bool avoid, double margin)
{
    if (!std::isfinite(margin) || margin < 0.0 || (avoid == m_project.collision.avoid && margin == m_project.collision.margin))
        return;
    DocumentState next = state();
    next.collision.avoid = avoid;
    next.collision.margin = margin;
    next.collision.influence = std::max(next.collision.influence, 2.0 * margin);
    const CollisionSettings before = m_project.collision;
    m_project.collision = next.collision; // the solve below keeps the new margin
    next = solvedState(std::move(next));
    m_project.collision = before;
    const QString text = !avoid ? tr("Self-collision avoidance off")
                                : tr("Self-collision avoidance: pairs %1 mm apart").arg(margin * 1000.0, 0, 'g', 3);
    pushState(text, std::move(next));
}

void Document::applyRobotSetup(const RobotSetup& setup)
{
    Project withSetup = m_project;
    applySetup(*m_model, setup, withSetup);
    RobotSetupCommand::Roles before{m_project.extra.contains("setup") ? m_project.extra["setup"] : nlohmann::json(), m_project.contacts};
    RobotSetupCommand::Roles after{withSetup.extra["setup"], withSetup.contacts};
    DocumentState next = state();
    next.stack = withSetup.stack;
    next.anchorLink = withSetup.anchorLink;
    next.anchorInWorld = withSetup.anchorInWorld;
    next.q = setup.restPose;
    // the shown stack is the new one: the solve below holds its feet and balance
    next.shown = withSetup.stack.stack;
    m_undo.push(new RobotSetupCommand(*this, tr("Robot setup"), state(), solvedState(std::move(next)), std::move(before), std::move(after)));
}

SetupOptions Document::setupOptions()
{
    // each file read once per options object: the setup dialog asks again on every edit of a role
    auto cache = std::make_shared<std::map<std::string, Result<std::vector<Eigen::Vector3d>>>>();
    SetupOptions options;
    options.readMesh = [cache, read = render::meshPointsReader()](const std::string& path) {
        auto found = cache->find(path);
        if (found == cache->end())
            found = cache->emplace(path, read(path)).first;
        return found->second;
    };
    return options;
}

void Document::applySetupRoles(const nlohmann::json& setup, const std::vector<ContactSurface>& contacts)
{
    if (setup.is_null())
        m_project.extra.erase("setup");
    else
        m_project.extra["setup"] = setup;
    m_project.contacts = contacts;
}

DocumentState Document::solvedState(DocumentState state)
{
    bool anyTask = false;
    for (const Task& task : state.shown.tasks)
        anyTask = anyTask || task.enabled;
    if (!anyTask)
        return state;
    SolverOptions options = state.stack.options;
    options.timeBudgetMs = std::min(options.timeBudgetMs, frameBudgetMs);
    auto result = solveStack(state.shown, state.q, options);
    if (!result) {
        m_warnings.push_back(result.error());
        return state;
    }
    state.q = result->q;
    state.lastSolve = std::move(result.value());
    return state;
}

void Document::pushState(const QString& text, DocumentState after)
{
    m_undo.push(new StateCommand(*this, text, state(), std::move(after)));
}

std::string Document::freshTaskId(const std::string& stem) const
{
    if (!stack().find(stem) && !authoredStack().find(stem))
        return stem;
    for (int i = 2;; ++i) {
        const std::string id = stem + "_" + std::to_string(i);
        if (!stack().find(id) && !authoredStack().find(id))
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

// ---- where an edit goes ---------------------------------------------------------------------

EditScope Document::editScope() const
{
    const Clip* clip = currentClip();
    if (!clip || clip->keyframes.empty())
        return EditScope::RestPose;
    if (m_autoKey || m_selectedKeys.size() == 1)
        return EditScope::Key;
    return EditScope::Unkeyed;
}

std::vector<std::string> Document::unkeyedTasks() const
{
    std::vector<std::string> ids;
    const Clip* clip = currentClip();
    if (!m_unkeyed || !clip || clip->keyframes.empty())
        return ids;
    TaskStack keyed = m_project.stack.stack;
    applyKeyframes(*clip, m_time, m_project.stack.stack, keyed);
    for (const Task& task : m_shown.tasks) {
        const Task* key = keyed.find(task.id);
        if (!key || task.kind == TaskKind::LoopClosure)
            continue;
        const TaskTarget a = targetOf(task), b = targetOf(*key);
        const bool same = task.kind == key->kind && task.enabled == key->enabled && (a.position - b.position).norm() < 1e-12 &&
                          a.orientation.angularDistance(b.orientation) < 1e-12 && (a.direction - b.direction).norm() < 1e-12 &&
                          a.value == b.value;
        if (!same)
            ids.push_back(task.id);
    }
    return ids;
}

} // namespace marionette::editor
