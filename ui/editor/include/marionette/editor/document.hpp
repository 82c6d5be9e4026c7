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
#include <marionette/solver.hpp>

#include <QObject>
#include <QString>
#include <QUndoStack>

#include <memory>
#include <optional>

namespace marionette::editor {

// Everything an undoable edit may change, as one value: restoring it restores the targets, the
// configuration and the stack exactly.
struct DocumentState {
    StackDocument stack;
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
    void limitsChanged();        // soft limits, locks, weights
    void selectionChanged();
    void solved();               // lastSolve() has a new result
    void fileChanged();          // the file path changed (save as)

private:
    Document(LoadedProject loaded, QString path);
    void updateKinematics();
    // Builds the state an edit leads to: `edit` changes a copy, then the stack is re-solved.
    DocumentState solvedState(DocumentState state);
    void pushState(const QString& text, DocumentState after, int mergeKind = 0, int dragId = 0);
    std::string freshTaskId(const std::string& stem) const;
    Task* findTask(DocumentState& state, const std::string& id);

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
};

} // namespace marionette::editor
