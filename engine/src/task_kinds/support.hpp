#pragma once
// What the task kinds share: the axis selection's rows (the thesis's M), rotation vectors,
// placements seen from a base link, the checks and targets of tasks on a link, and the blends of
// key target members. Internal to the engine.

#include "marionette/motion.hpp"
#include "marionette/task_kind.hpp"

#include "../stack_format.hpp"

#include <Eigen/Geometry>
#include <optional>
#include <string>

namespace marionette::kinds {

// rows of M = selected rows of frameᵀ applied to a 3-vector, written from `row` on; returns the
// next row
int selectVector(const AxisSelection& selection, const Eigen::Vector3d& v, Eigen::Ref<Eigen::VectorXd> out, int row);
// M · J for a 3 × n Jacobian, written from `row` on; returns the next row
int selectJacobian(const AxisSelection& selection, const Eigen::Ref<const Eigen::Matrix3Xd>& jacobian, Eigen::Ref<Eigen::MatrixXd> out,
                   int row);
// rotation vector (log map) of a rotation matrix, angle in [0, π]
Eigen::Vector3d rotationVector(const Eigen::Matrix3d& rotation);
// ^base T_link from the root placements of forwardKinematics
Eigen::Isometry3d inBase(const KinematicsData& data, int base, int link);
// scratch for the 3 × n (6 × n) Jacobians before selection; grows once per thread and model size
Eigen::Matrix<double, 6, Eigen::Dynamic>& scratch(int columns);

// "unknown <what> link index i" when `link` is not a link of the model
std::optional<std::string> unknownLink(const Model& model, int link, const char* what);
// the checks every task on an effector link passes (Position, Orientation, AxisAlignment, Pose)
std::optional<std::string> validateOnLink(const Model& model, const Task& task);
// the target of a task on a link at the configuration in `data`: where its point is, how the link
// is turned, where its axis points (base link frame)
void linkTarget(const Model& model, const KinematicsData& data, const Task& task, TaskTarget& target);
// targetPosition and targetOrientation of a task on a link set to where its point and its link are
void followLink(const Model& model, const KinematicsData& data, Task& task);

// The kinds of a task on an effector link (Position, Orientation, AxisAlignment, Pose): a key
// records where the link is (linkTarget); a pose the user sets moves the target to the link
// (followLink), which AxisAlignment does its own way.
class LinkKindBehaviour : public TaskKindBehaviour {
public:
    using TaskKindBehaviour::TaskKindBehaviour;
    void currentTarget(const Model& model, const KinematicsData& data, const Eigen::VectorXd&, const Task& task, TaskTarget& target) const override
    {
        linkTarget(model, data, task, target);
    }
    void followConfiguration(const Model& model, const KinematicsData& data, const Eigen::VectorXd&, Task& task) const override
    {
        followLink(model, data, task);
    }
};

// target.position of a stack file's task at `path` (the kinds with a target point: position,
// pose, centre of mass), its errors naming path.target.position
std::optional<Error> readTargetPosition(const StackReader& reader, const nlohmann::json& target, const std::string& path, Task& out);
// the members of a task on a point of a link: link, point and linear axes
void writeLinkPoint(const Model& model, const Task& task, nlohmann::json& out);

// key target members between two keys: positions and values as the joint values are, orientations
// by slerp, directions by the slerp of the turn from one to the other
Eigen::Vector3d blendPosition(const TargetBlend& blend);
Eigen::Quaterniond blendOrientation(const TargetBlend& blend);
Eigen::Vector3d blendDirection(const TargetBlend& blend);
double blendValue(const TargetBlend& blend);

// the kinds, one per file
const TaskKindBehaviour& positionKind();
const TaskKindBehaviour& orientationKind();
const TaskKindBehaviour& axisAlignmentKind();
const TaskKindBehaviour& poseKind();
const TaskKindBehaviour& centerOfMassKind();
const TaskKindBehaviour& jointValueKind();
const TaskKindBehaviour& postureKind();
const TaskKindBehaviour& loopClosureKind();

} // namespace marionette::kinds
