#pragma once
// What makes a kind of task itself, in one place: its names, its error and Jacobian (thesis
// ch. 4), the checks a task of the kind must pass, its members in the stack format, and its
// keyframe target (read off a configuration, moved between two keys). Each kind implements this
// in its own file under engine/src/task_kinds/; registry.cpp lists them. What every kind shares
// (id, level, weight, base, the solve) stays with the stack and the solver.

#include "marionette/kinematics.hpp"
#include "marionette/model.hpp"
#include "marionette/result.hpp"
#include "marionette/tasks.hpp"

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace marionette {

struct TaskTarget;  // motion.hpp
class StackReader;  // the stack format's reader (engine/src/stack_format.hpp)

// What a task moves: how it is mapped onto another robot, named for people and created in the
// editor.
enum class TaskSubject {
    Link,         // a point, the frame or an axis of one effector link (`link`), seen from `base`
    CenterOfMass, // the whole robot's centre of mass, seen from `base`
    Joint,        // one degree of freedom (`dof`)
    AllJoints,    // every degree of freedom (`restPose`)
    LinkPair,     // two links kept together (`link`, `otherLink`); `base` is `link`
};

// The unit of a task's error, and so of its residual.
enum class ErrorUnit {
    Length,    // m
    Angle,     // rad
    JointUnit, // rad or m, as the task's joint is revolute or prismatic
    Mixed,     // m and rad in one vector
};

// The members of TaskTarget (motion.hpp) a kind's keyframe target holds, as bits.
enum TargetPart : unsigned {
    TargetPosition = 1u << 0,    // position, m
    TargetOrientation = 1u << 1, // orientation, unit quaternion
    TargetDirection = 1u << 2,   // direction, unit
    TargetValue = 1u << 3,       // value, rad or m
    TargetRestPose = 1u << 4,    // restPose, one value per degree of freedom
};

// A key target between two keys, as the task-space interpolation of motion.cpp hands it to a kind.
class TargetBlend {
public:
    virtual ~TargetBlend() = default;
    virtual bool holding() const = 0;           // on a key: `from()` as it is
    virtual const TaskTarget& from() const = 0; // the segment's first key's target
    virtual const TaskTarget& to() const = 0;   // its second key's
    virtual double s() const = 0;               // the segment's profile s(τ), for slerps
    // A vector member interpolated through the keys as joint values are (`member` picks it).
    virtual Eigen::VectorXd vector(Eigen::VectorXd (*member)(const TaskTarget&)) const = 0;
};

class TaskKindBehaviour {
public:
    virtual ~TaskKindBehaviour() = default;

    const TaskKind kind;
    const std::string_view name;      // in the stack and project formats: "axis_alignment"
    const std::string_view humanName; // for people, lower case: "axis alignment"
    const TaskSubject subject;
    const ErrorUnit errorUnit;
    const unsigned targetParts; // TargetPart bits; 0: no keyframe target (not keyable)
    const bool solvedFirst;     // before every level, whatever its `level` (loop closures)

    bool hasEffectorLink() const { return subject == TaskSubject::Link || subject == TaskSubject::LinkPair; }
    bool seenFromBase() const { return subject == TaskSubject::Link || subject == TaskSubject::CenterOfMass; }
    bool keyable() const { return targetParts != 0; }

    // Rows the task adds to its level's stacked Jacobian.
    virtual int dimension(const Model& model, const Task& task) const = 0;
    // Error e (dimension rows, "target minus current", multiplied by M) for the kinematics in
    // `data`; `regionDepth`, when not null, is already +∞ and a kind with a region lowers it.
    virtual void error(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::VectorXd> error,
                       double* regionDepth) const = 0;
    // Jacobian J (dimension × dofCount, multiplied by M), matching `error`: ∂e/∂q = −J.
    virtual void jacobian(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::MatrixXd> jacobian) const = 0;
    // What stops the solver from taking the task (unknown links or joints, NaN, bad sizes), as
    // the reason alone; the common members (weight, level, base, axis frames) are checked before.
    virtual std::optional<std::string> validate(const Model& model, const Task& task) const = 0;

    // The kind's members of a stack-format task object `value` (at JSON path `path`) and of its
    // `target` object (an empty object when absent), after the common ones are read.
    virtual std::optional<Error> readJson(const StackReader& reader, const nlohmann::json& value, const nlohmann::json& target,
                                          const std::string& path, Task& out) const = 0;
    // The kind's members written into the task object and its target object.
    virtual void writeJson(const Model& model, const Task& task, nlohmann::json& out, nlohmann::json& target) const = 0;

    // The target the task has reached at the configuration in `data` (q its joint values): what
    // a keyframe records. Members the kind does not hold keep `target`'s values.
    virtual void currentTarget(const Model& model, const KinematicsData& data, const Eigen::VectorXd& q, const Task& task,
                               TaskTarget& target) const = 0;
    // The task's own target moved to where the configuration puts it, so that the next solve does
    // not pull the body back (the editor setting a pose).
    virtual void followConfiguration(const Model& model, const KinematicsData& data, const Eigen::VectorXd& q, Task& task) const = 0;
    // The target members of `task` between two keys; `reference` is the task as the stack has it.
    virtual void blendTarget(const TargetBlend& blend, const Task& reference, Task& task) const = 0;

protected:
    TaskKindBehaviour(TaskKind kind, std::string_view name, std::string_view humanName, TaskSubject subject, ErrorUnit errorUnit,
                      unsigned targetParts, bool solvedFirst = false)
        : kind(kind), name(name), humanName(humanName), subject(subject), errorUnit(errorUnit), targetParts(targetParts),
          solvedFirst(solvedFirst)
    {
    }
};

// The registry (engine/src/task_kinds/registry.cpp).
const TaskKindBehaviour& behaviourOf(TaskKind kind);
// Every registered kind, in the order of the TaskKind enum.
const std::vector<const TaskKindBehaviour*>& taskKinds();
// The kind whose format name is `name`.
std::optional<TaskKind> taskKindNamed(std::string_view name);

} // namespace marionette
