#pragma once
// Tasks and the stack of tasks (thesis ch. 4–6). A task says what it wants (its error) and how
// the configuration moves it (its Jacobian); priorities, weights and the solve strategy belong
// to the stack and the solver.
//
// Frames and units: every target is expressed in the task's base link frame; positions in
// metres, orientations as unit quaternions, joint values in rad or m.

#include "marionette/kinematics.hpp"
#include "marionette/model.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace marionette {

// Each kind is one file under engine/src/task_kinds/, registered in registry.cpp.
enum class TaskKind {
    Position,      // a point on a link
    Orientation,   // a link's full orientation
    AxisAlignment, // one axis of a link aligned with a direction (the thesis's "dimension")
    Pose,          // position and orientation
    CenterOfMass,  // the whole robot's centre of mass (usually x/y over a support foot)
    JointValue,    // one joint toward a value
    Posture,       // every joint toward a rest pose (the thesis's default value task)
    LoopClosure,   // two links kept together (chapter 6); always at the highest priority
};

// The kind's name in the stack and project formats ("axis_alignment").
std::string_view toString(TaskKind kind);

// The controlled axes: the thesis's task-space matrix M (section 4.2) as the selected axes of a
// frame. `frame`'s columns are the frame's unit axes expressed in the base link's frame; M is
// made of the rows of frameᵀ whose `axes` flag is set.
struct AxisSelection {
    Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
    std::array<bool, 3> axes{true, true, true};

    static AxisSelection all(const Eigen::Matrix3d& frame = Eigen::Matrix3d::Identity());
    // only the component along one axis (the error along the others is ignored)
    static AxisSelection axis(int index, const Eigen::Matrix3d& frame = Eigen::Matrix3d::Identity());
    // stay on the line through the target along one axis: the two other axes are controlled
    static AxisSelection line(int along, const Eigen::Matrix3d& frame = Eigen::Matrix3d::Identity());
    // stay on the plane through the target with this normal: only the normal is controlled
    static AxisSelection plane(int normal, const Eigen::Matrix3d& frame = Eigen::Matrix3d::Identity());
    int count() const { return int(axes[0]) + int(axes[1]) + int(axes[2]); }
};

// One task of a stack. What each kind does with it (error, Jacobian, checks, format, keyframe
// target) is its behaviour in task_kind.hpp; the members below are the data of every kind, the
// common ones first, then the parameters, each group marked with the kinds that use it.
struct Task {
    // ---- common to every kind ----
    std::string id;   // stable and unique within a stack; what projects and keyframes refer to
    std::string name; // for people
    TaskKind kind = TaskKind::Position;
    bool enabled = true;
    int level = 1;     // priority level: smaller is more important; loop closures always come first
    double weight = 1.0; // weight among the tasks of one level (the thesis's C)
    int base = 0; // link the task is seen from; its target is expressed in this link's frame

    // ---- on a link: Position, Orientation, AxisAlignment, Pose; LoopClosure's first link ----
    int link = -1; // effector link
    Eigen::Vector3d pointInLink = Eigen::Vector3d::Zero(); // m, link frame (Position, Pose)
    Eigen::Vector3d axisInLink = Eigen::Vector3d::UnitZ();  // unit, link frame (AxisAlignment)

    // ---- controlled axes (the thesis's M) ----
    AxisSelection linearAxes;  // Position, Pose, CenterOfMass, LoopClosure
    AxisSelection angularAxes; // Orientation, AxisAlignment (frame only), Pose, LoopClosure

    // ---- targets, in the base link's frame ----
    Eigen::Vector3d targetPosition = Eigen::Vector3d::Zero();              // m: Position, Pose, CenterOfMass
    Eigen::Quaterniond targetOrientation = Eigen::Quaterniond::Identity(); // unit: Orientation, Pose
    Eigen::Vector3d targetDirection = Eigen::Vector3d::UnitZ();            // unit: AxisAlignment

    // ---- JointValue ----
    int dof = -1;             // the degree of freedom
    double targetValue = 0.0; // rad or m

    // ---- Posture ----
    Eigen::VectorXd restPose; // one value per degree of freedom (rad or m)
    // How firmly the rest pose holds each degree of freedom, relative (> 0, usually at most 1);
    // its rows are scaled by the square root, so the rest pose's objective is
    // Σ wᵢ (qᵢ − restᵢ)². Empty: all 1 (the thesis's default value task).
    Eigen::VectorXd restWeights;

    // ---- CenterOfMass ----
    // With two controlled axes: where the centre of mass may be, as offsets from targetPosition
    // along those two axes (m): a convex polygon, counter-clockwise, e.g. the support polygon
    // inset by a margin. Empty: exactly at the target (the thesis's task). Inside it the task
    // asks nothing and leaves the lower levels free; outside, its error is the way back to the
    // polygon's edge.
    std::vector<Eigen::Vector2d> region;

    // ---- Position with one controlled axis ----
    // One-sided, a halfspace. The task asks nothing while the
    // point is short of its target by at most `oneSidedSlack` (or beyond it), and its rows are
    // then zero, so the levels below are free; further short, its error is the whole way to the
    // target, so that a point pushed back lands `oneSidedSlack` on the free side and the
    // second-order drift of the levels below has room there before the task asks anything again.
    // No band holds the point near the edge as the balance region's does: a pair of links held
    // there would freeze the joints between them for every level below (measured on the bundled
    // humanoid's hips, which rest at the self-collision margin). The self-collision constraints of
    // avoidance.hpp: a witness point kept the margin beyond the plane through the other link's.
    bool oneSided = false;
    double oneSidedSlack = 0.0; // m

    // ---- LoopClosure: `otherLink` as seen from `link` when the loop is closed ----
    int otherLink = -1;
    Eigen::Isometry3d closureOffset = Eigen::Isometry3d::Identity();
    bool closePosition = true;
    bool closeOrientation = true;

    // Rows this task adds to its level's stacked Jacobian (AxisAlignment: 2, the misalignment's
    // rotation vector in the plane perpendicular to the target direction).
    int dimension(const Model& model) const;
};

// Error e (dimension rows, "target minus current", already multiplied by M) and Jacobian J
// (dimension × dofCount, multiplied by M) of a task for the kinematics in `data`.
// Call forwardKinematics first.
// A centre-of-mass task with a region: `regionDepth`, when given, receives how far inside the
// region the centre of mass is (m; 0 on the edge or outside, +∞ for a task without a region);
// a one-sided position task: how far inside its free side the point is, from the edge where
// the task starts to push (m; 0 on the edge or short of it).
void taskError(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::VectorXd> error,
               double* regionDepth = nullptr);
// Whether a task's region is usable: at least three corners, finite, convex, counter-clockwise,
// around the target (the origin), on a centre-of-mass task with two controlled axes.
bool validRegion(const Task& task);
void taskJacobian(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::MatrixXd> jacobian);

struct TaskStack {
    std::vector<Task> tasks;

    Task* find(const std::string& id);
    const Task* find(const std::string& id) const;
    // The rest pose: the first enabled posture task with one value per degree of freedom
    // (`dofCount`), or null.
    const Task* restPoseTask(int dofCount) const;
};

// Loop-closure tasks for every closing_<name>_1 / closing_<name>_2 pair of the model, with the
// offset they have at configuration q (usually the frames coincide: identity).
std::vector<Task> loopClosureTasks(const Model& model, const Eigen::VectorXd& q);

} // namespace marionette
