#pragma once
// The editor's document: one motion project bound to its robot, the selection and the undo stack
// that owns every change (STYLE.md point 7). Widgets render it and never keep a second copy of its
// state; they change it only through the edit functions below, each of which pushes one
// QUndoCommand.
//
// Authored and evaluated stay apart. The authored project (robot, tasks with their rest targets,
// clips, keys, settings) is what is saved. The evaluation (the configuration, the stack in force
// now, the last solve, the time) is derived from it by evaluateClip and is never written back.
// Where an edit of the pose goes (editScope()):
//   - no clip, or a clip without keys: the rest pose (the authored tasks' targets);
//   - auto-key on, or one key selected: that key;
//   - otherwise an *unkeyed change*: it lives in the evaluation only, is shown as such, and stays
//     until the time changes, the user keys it (addKey, K) or discards it.
// So saving never changes what a clip bakes to unless a key or the rest pose was edited.
//
// Frames: the anchor link is fixed in the world at anchorInWorld; tasks created here are seen
// from the anchor link, so their targets (in the base link frame) are fixed in the world.

#include <marionette/avoidance.hpp>
#include <marionette/evaluate.hpp>
#include <marionette/kinematics.hpp>
#include <marionette/posing.hpp>
#include <marionette/project.hpp>
#include <marionette/setup.hpp>
#include <marionette/solver.hpp>

#include <QObject>
#include <QString>
#include <QUndoStack>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace marionette::editor {

// Everything an undoable edit may change, as one value: restoring it restores the targets, the
// configuration and the stack exactly. Structural edits (tasks added, removed or reordered, clips,
// limits, the anchor, the robot setup) keep such snapshots. The hot edits (a drag, a target moved
// or turned, a joint set, a pose pasted, keys moved) take none: their commands keep the
// evaluation and only the authored tasks, the one key or the key times they touched
// (Document::snapshotCount counts the snapshots).
struct DocumentState {
    StackDocument stack;     // authored: the tasks with their rest targets, the solver options
    std::vector<Clip> clips; // authored
    std::string anchorLink;  // authored
    Eigen::Isometry3d anchorInWorld = Eigen::Isometry3d::Identity();
    MirrorMap mirror;        // authored: joint ↔ joint for mirroring poses
    CollisionSettings collision; // authored: self-collision avoidance and the checked pairs
    Eigen::VectorXd q;       // evaluated: the configuration shown (rad or m per degree of freedom)
    TaskStack shown;         // evaluated: the tasks with the targets in force now
    bool unkeyed = false;    // q and shown hold an edit that is on no key
    std::optional<SolveResult> lastSolve; // evaluated: the solve that gave q, when one did
};

// Where an edit of the pose or of a target goes (see the top of this file).
enum class EditScope { RestPose, Key, Unkeyed };

enum class PinMode { Position, Orientation, Pose };

// What a joint value set in the joint panel (typed or slid) becomes, so that the next drag does
// not pull it back: the rest target of that joint in the rest-pose (posture) tasks, which the
// lowest level then holds wherever the tasks above leave it free; or a lock, which holds the
// joint exactly. Without a rest-pose task in the stack a value can only be locked.
enum class JointValueMode { RestTarget, Lock };

class PoseEditCommand;
class KeyTimesCommand;

class Document : public QObject {
    Q_OBJECT

public:
    // Opens a project (.marionette) or starts a new project on a URDF (.urdf). Errors name the
    // file, the place and the reason. `packagePaths` are extra package roots.
    static Result<std::unique_ptr<Document>> open(const QString& path, const QStringList& packagePaths = {});
    ~Document() override;

    const Model& model() const { return *m_model; }
    std::shared_ptr<const Model> modelPointer() const { return m_model; }
    const Project& project() const { return m_project; }
    // The stack in force now: the authored tasks with the targets the clip gives at the current
    // time, plus an unkeyed change or the temporary task of a drag.
    const TaskStack& stack() const { return m_shown; }
    // The tasks with their authored rest targets.
    const TaskStack& authoredStack() const { return m_project.stack.stack; }
    const SolverOptions& solverOptions() const { return m_project.stack.options; }
    const Eigen::VectorXd& configuration() const { return m_q; }
    int anchorLink() const { return m_anchor.link; }
    const Anchor& anchor() const { return m_anchor; }
    // Kinematics of the current configuration, with world placements (linkInWorld) filled.
    const KinematicsData& kinematics() const { return m_kinematics; }
    // The most recent solve, if any.
    const std::optional<SolveResult>& lastSolve() const { return m_lastSolve; }
    // Where the robot's warnings went (unresolved meshes, URDF changes).
    const std::vector<Warning>& warnings() const { return m_warnings; }
    const RobotChanges& robotChanges() const { return m_robotChanges; }

    QString filePath() const { return m_path; }    // the project file; empty until saved
    QString displayName() const;                   // file name, or "untitled" with the robot's name
    bool isModified() const { return !m_undo.isClean(); }
    QUndoStack* undoStack() { return &m_undo; }

    // Saves atomically to `path` (or the current file); the error names the file and the reason.
    std::optional<Error> save(const QString& path = QString());
    // Writes the document to `path` as a project, atomically, without making it the document's
    // file or marking it saved (recovery files); `editorExtra` joins the project's editor state.
    std::optional<Error> saveCopy(const QString& path, const nlohmann::json& editorExtra = nlohmann::json::object()) const;
    // A template (a sample): the document forgets its file and becomes an untitled copy named
    // after it, so that saving asks where.
    void becomeUntitledCopy();
    QString templateName() const { return m_templateName; } // the sample's file name, or empty
    // After opening a recovery file: the document belongs to `originalPath` (empty: untitled)
    // and holds changes that are not saved there.
    void adoptRecovered(const QString& originalPath);

    // Selection: one link or −1, and one task id or empty.
    int selectedLink() const { return m_selectedLink; }
    const std::string& selectedTask() const { return m_selectedTask; }
    void selectLink(int link);
    void selectTask(const std::string& id);

    // ---- edits: each pushes one undo command ----

    // Moves a task's position target (the base link's frame, m) and re-solves: one undo entry.
    void moveTarget(const std::string& taskId, const Eigen::Vector3d& targetInBase);
    // Turns a task's orientation target (base link frame); a position task becomes a pose task
    // (said in the undo text and by message()).
    void rotateTarget(const std::string& taskId, const Eigen::Quaterniond& orientationInBase);

    // ---- the drag session: one drag of the mouse = one undo entry ----
    // begin: the task that moves `link` by `pointInLink` (link frame, m): one on the link or on a
    // frame fixed to it, else a temporary position task that ends with the drag. Returns its id,
    // empty when the link cannot be dragged. Nothing is pushed yet.
    std::string beginDrag(int link, const Eigen::Vector3d& pointInLink);
    // update: the dragged task's target moves (base frame, m) or turns (base frame) and the body
    // follows. No undo entry and no copy of the project per update.
    void dragTo(const Eigen::Vector3d& targetInBase);
    void dragOrientation(const Eigen::Quaterniond& orientationInBase);
    // commit: one undo entry for the whole drag, where editScope() says; nothing when nothing
    // moved (a click). The temporary task is gone afterwards, the pose stays.
    void commitDrag();
    // cancel (Esc): everything as before the drag, no undo entry.
    void cancelDrag();
    bool isDragging() const { return m_drag != nullptr; }
    // The task a drag of `link` moves: an enabled position or pose task on it or on a frame fixed
    // to it, pins excepted; null when a drag would carry the link by a temporary task.
    const Task* taskOfLink(int link) const;

    // ---- gestures: a slider's or the key markers' drag, one undo entry ----
    // Between beginGesture and endGesture, the joint values set (setJointValue) merge into one
    // undo entry, and so do the key moves (moveKeys). The document mints the entry's identity;
    // widgets only say when the gesture starts and ends.
    void beginGesture();
    void endGesture();
    bool inGesture() const { return m_gesture != 0; }
    std::string dragTask() const;
    // How many full snapshots of the document state were taken so far (for tests and benchmarks:
    // a drag update takes none).
    static long long snapshotCount();

    EditScope editScope() const;
    // An unkeyed change is shown (see the top of this file); discarding it re-evaluates the clip.
    bool hasUnkeyedChange() const { return m_unkeyed; }
    void discardUnkeyedChange();
    // The tasks whose shown target differs from what the clip's keys give now (the unkeyed ones).
    std::vector<std::string> unkeyedTasks() const;

    // Self-collision avoidance (the project's collision settings): when on, every solve of the
    // document (drags, edits, scrubbing, as the bake and `check`) keeps each checked link pair at
    // least the margin (m) apart, above every task.
    bool avoidsCollisions() const { return m_project.collision.avoid; }
    double collisionMargin() const { return m_project.collision.margin; }
    void setCollisionAvoidance(bool avoid, double margin); // one undo entry; the pose is solved again
    // The closest checked pair of the last solve with avoidance (distance infinite without, or
    // when no pair came within the influence distance), and its links' names.
    const ClosestPair& closestPair() const { return m_closest; }
    QString closestPairName() const;

    // The mirror map (authored, saved with the project's editor state, undoable).
    const MirrorMap& mirrorMap() const { return m_mirror; }
    void setMirrorMap(const MirrorMap& map);
    void addTask(Task task);
    void removeTask(const std::string& taskId);
    // Moves a task to another level and position among the tasks (priority order).
    void moveTask(const std::string& taskId, int level, int indexInStack);
    void editTask(const Task& task, const QString& text); // replaces the task with the same id
    void setTaskEnabled(const std::string& taskId, bool enabled);
    void pinLink(int link, PinMode mode);
    void unpinLink(int link);
    std::string pinOf(int link) const; // the pin task's id, empty when the link is not pinned
    void setAnchor(int link);
    // Replaces the anchor, its placement, the stack (loop closures kept) and the pose by a robot
    // setup (engine/setup.hpp), as one undo entry; the roles are saved with the project.
    void applyRobotSetup(const RobotSetup& setup);
    // How the automatic setup reads the robot's meshes (every format the renderer reads), so that
    // feet made of COLLADA or OBJ meshes get their soles' polygons; each file is read once per
    // options object.
    static SetupOptions setupOptions();

    // Sets one joint value (rad or m) as the user's: it becomes the joint's rest target or its
    // locked value (jointValueMode()), where editScope() says, in one undo entry. With `resolve`
    // the stack is solved again so that pinned tasks hold, with the joint kept as set.
    // During a gesture (beginGesture … endGesture: a slider's drag) the values set merge into one
    // undo entry.
    void setJointValue(int dof, double value, bool resolve = false);
    JointValueMode jointValueMode() const { return m_jointValueMode; }
    void setJointValueMode(JointValueMode mode) { m_jointValueMode = mode; }
    // The rest target of a degree of freedom in force now (rad or m): the first enabled
    // rest-pose task's; NaN when the stack has none.
    double restTarget(int dof) const;
    // Soft limits inside the URDF's (rad or m); clamps the configuration into them.
    void setSoftLimits(int dof, double lower, double upper);
    void setJointLocked(int dof, bool locked);
    void setJointWeight(int dof, double weight);
    // Replaces the whole configuration (paste, mirror, reset), with the targets of the
    // position, orientation and pose tasks moved to where the new pose puts their links.
    void setPose(const Eigen::VectorXd& q, const QString& text);

    // Soft limits in force (the URDF's when none are set).
    Eigen::VectorXd lowerLimits() const;
    Eigen::VectorXd upperLimits() const;

    // ---- clips and time: the timeline's view of the document ----

    const std::vector<Clip>& clips() const { return m_project.clips; }
    const Clip* currentClip() const; // null when the project has no clip
    const Clip* findClip(const std::string& id) const { return m_project.findClip(id); }
    void setCurrentClip(const std::string& id);
    double currentTime() const { return m_time; } // s, clip time of the current clip
    // Moves the current time and shows the clip there (evaluateClip): the interpolated targets,
    // and the pose interpolated (joint-space segments) or solved for them (task-space segments).
    // Not an edit: no undo entry, and the authored project does not change; an unkeyed change is
    // dropped. The solve has the GUI's frame budget: a frame it cuts short is unfinished
    // (evaluationFinished() false) until finishEvaluation() runs, which the event loop does when
    // idle. A finished frame equals the baked one.
    void setCurrentTime(double time);
    bool evaluationFinished() const { return m_eval.finished; }
    void finishEvaluation();
    // With auto-key on, an edit of the pose keys it at the current time; otherwise it changes
    // the selected key, if one is selected.
    bool autoKey() const { return m_autoKey; }
    void setAutoKey(bool on);
    const std::vector<std::string>& selectedKeys() const { return m_selectedKeys; }
    void selectKeys(std::vector<std::string> ids);
    // Counts changes of the project's clips and stack: background work tagged with an older
    // revision is stale.
    int revision() const { return m_revision; }

    // ---- clip and key edits: each pushes one undo command ----

    std::string addClip(const std::string& name); // with one key of the current pose at 0 s
    void renameClip(const std::string& id, const std::string& name);
    std::string duplicateClip(const std::string& id);
    void removeClip(const std::string& id);
    // Duration (s), timeline frame rate (Hz), playback speed factor and looping.
    void setClipTiming(const std::string& id, double duration, double frameRate, double speed, bool loop, const QString& text = QString());
    // Keys the current pose and targets at `time` on the current clip (replacing a key at that
    // time, keeping its interpolation). Returns the key's id.
    std::string addKey(double time);
    void removeKeys(const std::vector<std::string>& ids);
    // Moves keys by `delta` seconds, inside the clip and never onto another key; the moves of one
    // gesture (a drag of the markers) merge into one undo entry.
    void moveKeys(const std::vector<std::string>& ids, double delta);
    void setKeyTime(const std::string& id, double time);
    void setKeyInterpolation(const std::vector<std::string>& ids, Interpolation interpolation);
    void setKeySpace(const std::vector<std::string>& ids, InterpolationSpace space);
    // Inserts copies of `keys` (fresh ids) with the first at `time` and the others at their
    // offsets from it, replacing keys at the same times. Returns the new ids.
    std::vector<std::string> pasteKeys(const std::vector<Keyframe>& keys, double time, const QString& text = QString());
    // The current clip's time-scaling fix for velocity and acceleration limits: the speed
    // factor becomes `speed`.
    void setClipSpeed(const std::string& id, double speed, const QString& text);

    // The solve every edit and evaluation of the document makes: with self-collision avoidance
    // when the project asks for it.
    Result<SolveResult> solveStack(const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options);
    SolveFunction solveFunction();
    // Solves `stack` with the document's solver options from `seed`, with the editor's frame budget.
    Result<SolveResult> solveFrom(const TaskStack& stack, const Eigen::VectorXd& seed, double budgetMs = 30.0);

    // The document's state now / applies one (used by the undo commands).
    DocumentState state() const;
    void applyState(const DocumentState& state);
    // The saved roles (the project's "setup" member, erased when null) and the feet's contact
    // surfaces; the robot setup's undo command calls it before applyState.
    void applySetupRoles(const nlohmann::json& setup, const std::vector<ContactSurface>& contacts);

    // The world position of a point on a link now, and the inverse for a base link.
    Eigen::Vector3d worldPoint(int link, const Eigen::Vector3d& pointInLink) const;
    Eigen::Isometry3d linkInWorld(int link) const { return m_kinematics.linkInWorld[link]; }

signals:
    void configurationChanged(); // joint values, hence link placements
    void stackChanged();         // tasks added, removed, reordered or edited (structure)
    void targetsChanged();       // targets or active tasks changed (time, drag, undo), not the tasks
    void taskChanged(const std::string& taskId); // one task's target changed (a drag update)
    void unkeyedChanged();       // an unkeyed change appeared or went
    void evaluationFinishedChanged();
    void message(const QString& text); // for the status bar: what an edit did beyond the obvious
    void limitsChanged();        // soft limits, locks, weights
    void selectionChanged();
    void solved();               // lastSolve() has a new result
    void fileChanged();          // the file path changed (save as)
    void clipsChanged();         // clips or keys added, removed, moved or edited
    void clipChanged(const std::string& clipId); // keys of one clip edited
    void timeChanged();          // the current time or clip
    void keySelectionChanged();

private:
    Document(LoadedProject loaded, QString path);
    void updateKinematics();
    // Builds the state an edit leads to: `edit` changes a copy, then the shown stack is re-solved.
    DocumentState solvedState(DocumentState state);
    // ---- the hot edits of the pose (documentpose.cpp) ----
    struct PoseSide;
    friend class PoseEditCommand;
    friend class KeyTimesCommand;
    PoseSide poseSide() const; // the evaluation now; nothing authored
    void solvePose(PoseSide& side, const SolverOptions& options);
    // After an edit of after.q or after.shown's targets: the edit goes where editScope() says,
    // and both sides record the authored parts it touches.
    void placePoseEdit(PoseSide& before, PoseSide& after) const;
    void applyPoseSide(const PoseSide& side);
    void pushPoseEdit(const QString& text, PoseSide before, PoseSide after, int kind = 0, int dragId = 0);
    // Sets the times of keys of a clip (id → s) and sorts its keys.
    void applyKeyTimes(const std::string& clipId, const std::vector<std::pair<std::string, double>>& times);
    // The shown stack from the authored one and the clip at the current time (targets only).
    void reevaluateTargets();
    struct Drag;
    void pushState(const QString& text, DocumentState after);
    // m_lastSolve for the restored m_q: `solve` when it gave m_q, else the residuals at m_q
    void restoreSolve(const std::optional<SolveResult>& solve);
    // Restores the evaluation an undo command kept; returns whether an unkeyed change was shown.
    bool restoreEvaluation(const Eigen::VectorXd& q, const TaskStack& shown, bool unkeyed, const std::optional<SolveResult>& solve);
    void solveDragged(); // a drag update's solve of the moved target
    std::string freshTaskId(const std::string& stem) const;
    Clip* currentClip(DocumentState& state) const;
    // One undo entry changing the keys `ids` of the current clip; `edit` says whether it changed one.
    void editKeys(const std::vector<std::string>& ids, const QString& text, const std::function<bool(Keyframe&)>& edit);

    std::shared_ptr<const Model> m_model;
    Project m_project; // authored
    MirrorMap m_mirror; // authored
    // evaluated
    Eigen::VectorXd m_q;
    TaskStack m_shown;
    bool m_unkeyed = false;
    ClipEvaluation m_eval;
    std::unique_ptr<Drag> m_drag;
    Anchor m_anchor;
    KinematicsData m_kinematics;
    Solver m_solver;
    // avoidance: the solver around m_solver's, built when the project first asks for it and again
    // when its collision settings change (m_avoidingKey)
    std::unique_ptr<AvoidingSolver> m_avoiding;
    std::string m_avoidingKey;
    ClosestPair m_closest;
    AvoidingSolver* avoidingSolver();
    std::optional<SolveResult> m_lastSolve;
    std::vector<Warning> m_warnings;
    RobotChanges m_robotChanges;
    QString m_path;
    QString m_templateName;
    QUndoStack m_undo;
    int m_selectedLink = -1;
    std::string m_selectedTask;
    std::string m_currentClip; // id
    double m_time = 0.0;
    bool m_autoKey = false;
    JointValueMode m_jointValueMode = JointValueMode::RestTarget;
    std::vector<std::string> m_selectedKeys;
    int m_revision = 0;
    int m_gesture = 0;       // the gesture now; 0: none
    int m_gestureCount = 0;  // gestures so far
};

// A key holding the stack's targets and active tasks as they are in `stack`, with `q`.
Keyframe keyOf(const TaskStack& stack, const Eigen::VectorXd& q);

} // namespace marionette::editor
