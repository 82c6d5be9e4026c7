#pragma once
// The editor's document: one motion project bound to its robot, the current configuration, the
// selection and the undo stack that owns every change (STYLE.md point 7). Widgets render it and
// never keep a second copy of its state; they change it only through the edit functions below,
// each of which pushes one QUndoCommand.
//
// Frames: the anchor link is fixed in the world at anchorInWorld; tasks created here are seen
// from the anchor link, so their targets (in the base link frame) are fixed in the world.

#include <marionette/kinematics.hpp>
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
#include <vector>

namespace marionette::editor {

// Everything an undoable edit may change, as one value: restoring it restores the targets, the
// configuration and the stack exactly.
struct DocumentState {
    StackDocument stack;
    std::vector<Clip> clips;
    Eigen::VectorXd q; // rad or m per degree of freedom
    std::string anchorLink;
    Eigen::Isometry3d anchorInWorld = Eigen::Isometry3d::Identity();
};

enum class PinMode { Position, Orientation, Pose };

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
    const TaskStack& stack() const { return m_project.stack.stack; }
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
    // After opening a recovery file: the document belongs to `originalPath` (empty: untitled)
    // and holds changes that are not saved there.
    void adoptRecovered(const QString& originalPath);

    // Selection: one link or −1, and one task id or empty.
    int selectedLink() const { return m_selectedLink; }
    const std::string& selectedTask() const { return m_selectedTask; }
    void selectLink(int link);
    void selectTask(const std::string& id);

    // ---- edits: each pushes one undo command ----

    // Moves a task's position target (the base link's frame, m) and re-solves. Calls with the
    // same non-zero `dragId` merge into one undo entry (one drag = one entry).
    void moveTarget(const std::string& taskId, const Eigen::Vector3d& targetInBase, int dragId = 0);
    // Turns a task's orientation target (base link frame); a position task becomes a pose task
    // so that it keeps the orientation from now on. Merges like moveTarget.
    void rotateTarget(const std::string& taskId, const Eigen::Quaterniond& orientationInBase, int dragId = 0);
    // The position task dragging `link` by the point `pointInLink` uses: an existing one on that
    // link and point, or a new one added (level 3, seen from the anchor) inside drag `dragId`.
    std::string grabLink(int link, const Eigen::Vector3d& pointInLink, int dragId);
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

    // Sets one joint value (forward kinematics); with `resolve` the stack is solved again so
    // that pinned tasks hold, with the joint kept as set where the stack allows.
    void setJointValue(int dof, double value, bool resolve = false, int dragId = 0);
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
    // Moves the current time and shows the clip there: the interpolated targets, and the pose
    // interpolated (joint-space segments) or solved for them (task-space segments). Not an edit:
    // no undo entry, and the project's clips do not change.
    void setCurrentTime(double time);
    // With auto-key on, an edit of the pose keys it at the current time; otherwise it changes
    // the selected key, if one is selected.
    bool autoKey() const { return m_autoKey; }
    void setAutoKey(bool on);
    const std::vector<std::string>& selectedKeys() const { return m_selectedKeys; }
    void selectKeys(std::vector<std::string> ids);
    // Counts changes of the project's clips and stack: background work tagged with an older
    // revision is stale.
    int revision() const { return m_revision; }

    // The pose and the targets a clip gives at clip time `time`.
    struct Evaluation {
        Eigen::VectorXd q;    // rad or m per degree of freedom
        TaskStack stack;      // the interpolated targets and the tasks active there
        bool solved = false;  // a task-space segment: q was solved for the targets
    };
    Evaluation evaluate(const Clip& clip, double time);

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
    // Moves keys by `delta` seconds, inside the clip and never onto another key; calls with the
    // same non-zero `dragId` merge (one drag of the markers = one entry).
    void moveKeys(const std::vector<std::string>& ids, double delta, int dragId = 0);
    void setKeyTime(const std::string& id, double time);
    void setKeyInterpolation(const std::vector<std::string>& ids, Interpolation interpolation);
    void setKeySpace(const std::vector<std::string>& ids, InterpolationSpace space);
    // Inserts copies of `keys` (fresh ids) with the first at `time` and the others at their
    // offsets from it, replacing keys at the same times. Returns the new ids.
    std::vector<std::string> pasteKeys(const std::vector<Keyframe>& keys, double time, const QString& text = QString());
    // The current clip's time-scaling fix for velocity and acceleration limits: the speed
    // factor becomes `speed`.
    void setClipSpeed(const std::string& id, double speed, const QString& text);

    // Solves the stack from the current configuration with the editor's frame budget.
    Result<SolveResult> solveFrom(const StackDocument& stack, const Eigen::VectorXd& seed, double budgetMs = 30.0);

    // The document's state now / applies one (used by the undo commands).
    DocumentState state() const;
    void applyState(const DocumentState& state);

    // The world position of a point on a link now, and the inverse for a base link.
    Eigen::Vector3d worldPoint(int link, const Eigen::Vector3d& pointInLink) const;
    Eigen::Isometry3d linkInWorld(int link) const { return m_kinematics.linkInWorld[link]; }

signals:
    void configurationChanged(); // joint values, hence link placements
    void stackChanged();         // tasks added, removed, reordered, retargeted or edited
    void targetsChanged();       // the current time moved the targets and active tasks (no edit)
    void limitsChanged();        // soft limits, locks, weights
    void selectionChanged();
    void solved();               // lastSolve() has a new result
    void fileChanged();          // the file path changed (save as)
    void clipsChanged();         // clips or keys added, removed, moved or edited
    void timeChanged();          // the current time or clip
    void keySelectionChanged();

private:
    Document(LoadedProject loaded, QString path);
    void updateKinematics();
    // Builds the state an edit leads to: `edit` changes a copy, then the stack is re-solved.
    DocumentState solvedState(DocumentState state);
    void pushState(const QString& text, DocumentState after, int mergeKind = 0, int dragId = 0);
    std::string freshTaskId(const std::string& stem) const;
    Task* findTask(DocumentState& state, const std::string& id);
    Clip* currentClip(DocumentState& state) const;
    // With a current clip: keys the state's pose (auto-key) or updates the selected key.
    void recordKey(DocumentState& state) const;
    // One undo entry changing the keys `ids` of the current clip; `edit` says whether it changed one.
    void editKeys(const std::vector<std::string>& ids, const QString& text, const std::function<bool(Keyframe&)>& edit);

    std::shared_ptr<const Model> m_model;
    Project m_project;
    Eigen::VectorXd m_q;
    Anchor m_anchor;
    KinematicsData m_kinematics;
    Solver m_solver;
    std::optional<SolveResult> m_lastSolve;
    std::vector<Warning> m_warnings;
    RobotChanges m_robotChanges;
    QString m_path;
    QUndoStack m_undo;
    int m_selectedLink = -1;
    std::string m_selectedTask;
    std::string m_currentClip; // id
    double m_time = 0.0;
    bool m_autoKey = false;
    std::vector<std::string> m_selectedKeys;
    int m_revision = 0;
};

// A key holding the stack's targets and active tasks as they are in `stack`, with `q`.
Keyframe keyOf(const TaskStack& stack, const Eigen::VectorXd& q);

} // namespace marionette::editor
