#include "marionette/tasks.hpp"

#include <algorithm>
#include <cassert>
#include <limits>
#include <cmath>

namespace marionette {

std::string_view toString(TaskKind kind)
{
    switch (kind) {
    case TaskKind::Position: return "position";
    case TaskKind::Orientation: return "orientation";
    case TaskKind::AxisAlignment: return "axis_alignment";
    case TaskKind::Pose: return "pose";
    case TaskKind::CenterOfMass: return "center_of_mass";
    case TaskKind::JointValue: return "joint_value";
    case TaskKind::Posture: return "posture";
    case TaskKind::LoopClosure: return "loop_closure";
    }
    return "unknown";
}

AxisSelection AxisSelection::all(const Eigen::Matrix3d& frame)
{
    return AxisSelection{frame, {true, true, true}};
}

AxisSelection AxisSelection::axis(int index, const Eigen::Matrix3d& frame)
{
    assert(index >= 0 && index < 3);
    AxisSelection selection{frame, {false, false, false}};
    selection.axes[index] = true;
    return selection;
}

AxisSelection AxisSelection::line(int along, const Eigen::Matrix3d& frame)
{
    assert(along >= 0 && along < 3);
    AxisSelection selection{frame, {true, true, true}};
    selection.axes[along] = false;
    return selection;
}

AxisSelection AxisSelection::plane(int normal, const Eigen::Matrix3d& frame)
{
    return axis(normal, frame);
}

int Task::dimension(const Model& model) const
{
    switch (kind) {
    case TaskKind::Position:
    case TaskKind::CenterOfMass: return linearAxes.count();
    case TaskKind::Orientation: return angularAxes.count();
    case TaskKind::AxisAlignment: return 2; // the rotation vector of the misalignment lies in the plane ⊥ target
    case TaskKind::Pose: return linearAxes.count() + angularAxes.count();
    case TaskKind::JointValue: return 1;
    case TaskKind::Posture: return model.dofCount();
    case TaskKind::LoopClosure: return (closePosition ? linearAxes.count() : 0) + (closeOrientation ? angularAxes.count() : 0);
    }
    return 0;
}

namespace {

// rows of M = selected rows of frameᵀ applied to a 3-vector, written from `row` on; returns rows written
int selectVector(const AxisSelection& selection, const Eigen::Vector3d& v, Eigen::Ref<Eigen::VectorXd> out, int row)
{
    for (int i = 0; i < 3; ++i)
        if (selection.axes[i])
            out[row++] = selection.frame.col(i).dot(v);
    return row;
}

// M · J for a 3 × n Jacobian, written from `row` on
int selectJacobian(const AxisSelection& selection, const Eigen::Ref<const Eigen::Matrix3Xd>& jacobian,
                   Eigen::Ref<Eigen::MatrixXd> out, int row)
{
    for (int i = 0; i < 3; ++i)
        if (selection.axes[i])
            out.row(row++).noalias() = selection.frame.col(i).transpose() * jacobian;
    return row;
}

// rotation vector (log map) of a rotation matrix, angle in [0, π]
Eigen::Vector3d rotationVector(const Eigen::Matrix3d& rotation)
{
    Eigen::Quaterniond q(rotation);
    if (q.w() < 0.0)
        q.coeffs() = -q.coeffs();
    const double sine = q.vec().norm();
    if (sine < 1e-12)
        return 2.0 * q.vec(); // first order: exact to 1e-24
    return q.vec() * (2.0 * std::atan2(sine, q.w()) / sine);
}

// ^base T_link from the root placements of forwardKinematics
Eigen::Isometry3d inBase(const KinematicsData& data, int base, int link)
{
    const Eigen::Isometry3d& b = data.linkInRoot[base];
    Eigen::Isometry3d out;
    out.linear().noalias() = b.linear().transpose() * data.linkInRoot[link].linear();
    out.translation().noalias() = b.linear().transpose() * (data.linkInRoot[link].translation() - b.translation());
    out.makeAffine();
    return out;
}

// the target direction's two orthonormal complements (the rows of the AxisAlignment task)
Eigen::Matrix<double, 3, 2> complementBasis(const Eigen::Vector3d& direction)
{
    Eigen::Matrix<double, 3, 2> basis;
    basis.col(0) = direction.unitOrthogonal();
    basis.col(1) = direction.cross(basis.col(0));
    return basis;
}

// misalignment of `current` to `target` (units), as the rotation vector taking one onto the other
Eigen::Vector3d alignmentRotation(const Eigen::Vector3d& current, const Eigen::Vector3d& target)
{
    const Eigen::Vector3d cross = current.cross(target);
    const double sine = cross.norm();
    const double cosine = current.dot(target);
    const double angle = std::atan2(sine, cosine);
    if (sine > 1e-12)
        return cross * (angle / sine);
    if (cosine > 0.0)
        return cross; // aligned: first order
    return angle * target.unitOrthogonal(); // antipodal: any axis ⊥ target turns it back
}

// scratch for the 3 × n (6 × n) Jacobians before selection; grows once per thread and model size
Eigen::Matrix<double, 6, Eigen::Dynamic>& scratch(int columns)
{
    thread_local Eigen::Matrix<double, 6, Eigen::Dynamic> buffer;
    if (buffer.cols() != columns)
        buffer.resize(6, columns);
    return buffer;
}

} // namespace

namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// the point of a convex counter-clockwise polygon nearest to `u`, and how deep inside `u` is
// (0 outside or on the edge)
Eigen::Vector2d nearestInPolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& u, double& depth)
{
    bool inside = true;
    double nearest = std::numeric_limits<double>::infinity();
    Eigen::Vector2d best = u;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const Eigen::Vector2d& a = polygon[i];
        const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
        const Eigen::Vector2d edge = b - a;
        if (cross(edge, u - a) < 0.0)
            inside = false;
        const double t = std::clamp((u - a).dot(edge) / std::max(edge.squaredNorm(), 1e-300), 0.0, 1.0);
        const Eigen::Vector2d onEdge = a + t * edge;
        const double distance = (u - onEdge).norm();
        if (distance < nearest) {
            nearest = distance;
            best = onEdge;
        }
    }
    depth = inside ? nearest : 0.0;
    return inside ? u : best;
}

} // namespace

bool validRegion(const Task& task)
{
    if (task.region.empty())
        return true;
    if (task.kind != TaskKind::CenterOfMass || task.linearAxes.count() != 2 || task.region.size() < 3)
        return false;
    const std::size_t n = task.region.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d& a = task.region[i];
        const Eigen::Vector2d& b = task.region[(i + 1) % n];
        const Eigen::Vector2d& c = task.region[(i + 2) % n];
        // convex, counter-clockwise, and the target inside
        if (!a.allFinite() || cross(b - a, c - b) < 0.0 || cross(b - a, -a) < 0.0 || (b - a).norm() < 1e-9)
            return false;
    }
    return true;
}

void taskError(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::VectorXd> error, double* regionDepth)
{
    assert(error.size() == task.dimension(model));
    if (regionDepth)
        *regionDepth = std::numeric_limits<double>::infinity();
    switch (task.kind) {
    case TaskKind::Position: {
        const Eigen::Vector3d current = inBase(data, task.base, task.link) * task.pointInLink;
        selectVector(task.linearAxes, task.targetPosition - current, error, 0);
        if (task.oneSided && error.size() == 1) {
            // short by at most the slack, or beyond the target: nothing asked
            if (regionDepth)
                *regionDepth = std::max(0.0, task.oneSidedSlack - error[0]);
            error[0] = error[0] > task.oneSidedSlack ? error[0] : 0.0;
        }
        break;
    }
    case TaskKind::Orientation: {
        const Eigen::Matrix3d current = inBase(data, task.base, task.link).linear();
        // eq. 4.x: rotation vector of R_target R_currentᵀ, in the base frame, matched by the angular Jacobian
        selectVector(task.angularAxes, rotationVector(task.targetOrientation.normalized().toRotationMatrix() * current.transpose()), error, 0);
        break;
    }
    case TaskKind::AxisAlignment: {
        const Eigen::Vector3d current = inBase(data, task.base, task.link).linear() * task.axisInLink.normalized();
        const Eigen::Vector3d target = task.targetDirection.normalized();
        error.noalias() = complementBasis(target).transpose() * alignmentRotation(current, target);
        break;
    }
    case TaskKind::Pose: {
        const Eigen::Isometry3d current = inBase(data, task.base, task.link);
        const int row = selectVector(task.linearAxes, task.targetPosition - current * task.pointInLink, error, 0);
        selectVector(task.angularAxes, rotationVector(task.targetOrientation.normalized().toRotationMatrix() * current.linear().transpose()), error, row);
        break;
    }
    case TaskKind::CenterOfMass:
        selectVector(task.linearAxes, task.targetPosition - centerOfMass(model, data, task.base), error, 0);
        if (!task.region.empty() && error.size() == 2) {
            // the offset from the target, and the way back into the region
            const Eigen::Vector2d offset = -error.head<2>();
            double depth = 0.0;
            const Eigen::Vector2d allowed = nearestInPolygon(task.region, offset, depth);
            error.head<2>() = allowed - offset;
            if (regionDepth)
                *regionDepth = depth;
        }
        break;
    case TaskKind::JointValue:
        error[0] = task.targetValue - data.jointValues[model.dofJoints[task.dof]];
        break;
    case TaskKind::Posture:
        for (int d = 0; d < model.dofCount(); ++d)
            error[d] = task.restPose[d] - data.jointValues[model.dofJoints[d]];
        break;
    case TaskKind::LoopClosure: {
        // the other link as seen from the first, against the closed loop's offset
        const Eigen::Isometry3d current = inBase(data, task.link, task.otherLink);
        int row = 0;
        if (task.closePosition)
            row = selectVector(task.linearAxes, task.closureOffset.translation() - current.translation(), error, row);
        if (task.closeOrientation)
            selectVector(task.angularAxes, rotationVector(task.closureOffset.linear() * current.linear().transpose()), error, row);
        break;
    }
    }
}

void taskJacobian(const Model& model, const KinematicsData& data, const Task& task, Eigen::Ref<Eigen::MatrixXd> jacobian)
{
    const int n = model.dofCount();
    assert(jacobian.rows() == task.dimension(model) && jacobian.cols() == n);
    auto& full = scratch(n);
    auto top = full.topRows<3>();
    auto bottom = full.bottomRows<3>();
    switch (task.kind) {
    case TaskKind::Position:
        pointJacobian(model, data, task.base, task.link, task.pointInLink, top);
        selectJacobian(task.linearAxes, top, jacobian, 0);
        break;
    case TaskKind::Orientation:
        angularJacobian(model, data, task.base, task.link, top);
        selectJacobian(task.angularAxes, top, jacobian, 0);
        break;
    case TaskKind::AxisAlignment: {
        // the axis moves with ω × d; the misalignment's rotation vector with (I − d dᵀ) ω = d × (ω × d)
        const Eigen::Vector3d axis = task.axisInLink.normalized();
        const Eigen::Vector3d current = inBase(data, task.base, task.link).linear() * axis;
        axisJacobian(model, data, task.base, task.link, axis, top);
        Eigen::Matrix3d cross;
        cross << 0, -current.z(), current.y(), current.z(), 0, -current.x(), -current.y(), current.x(), 0;
        const Eigen::Matrix<double, 2, 3> rows = complementBasis(task.targetDirection.normalized()).transpose() * cross;
        jacobian.noalias() = rows * top;
        break;
    }
    case TaskKind::Pose: {
        frameJacobian(model, data, task.base, task.link, task.pointInLink, full);
        const int row = selectJacobian(task.linearAxes, top, jacobian, 0);
        selectJacobian(task.angularAxes, bottom, jacobian, row);
        break;
    }
    case TaskKind::CenterOfMass:
        centerOfMassJacobian(model, data, task.base, top);
        selectJacobian(task.linearAxes, top, jacobian, 0);
        break;
    case TaskKind::JointValue:
        jacobian.setZero();
        jacobian(0, task.dof) = 1.0;
        break;
    case TaskKind::Posture:
        jacobian.setIdentity();
        break;
    case TaskKind::LoopClosure: {
        int row = 0;
        if (task.closePosition) {
            pointJacobian(model, data, task.link, task.otherLink, Eigen::Vector3d::Zero(), top);
            row = selectJacobian(task.linearAxes, top, jacobian, row);
        }
        if (task.closeOrientation) {
            angularJacobian(model, data, task.link, task.otherLink, bottom);
            selectJacobian(task.angularAxes, bottom, jacobian, row);
        }
        break;
    }
    }
}

Task* TaskStack::find(const std::string& id)
{
    for (Task& task : tasks)
        if (task.id == id)
            return &task;
    return nullptr;
}

const Task* TaskStack::restPoseTask(int dofCount) const
{
    for (const Task& task : tasks)
        if (task.enabled && task.kind == TaskKind::Posture && task.restPose.size() == dofCount)
            return &task;
    return nullptr;
}

const Task* TaskStack::find(const std::string& id) const
{
    for (const Task& task : tasks)
        if (task.id == id)
            return &task;
    return nullptr;
}

std::vector<Task> loopClosureTasks(const Model& model, const Eigen::VectorXd& q)
{
    std::vector<Task> tasks;
    if (model.loopFrames.empty())
        return tasks;
    KinematicsData data(model);
    forwardKinematics(model, data, q);
    for (const Model::LoopFrames& loop : model.loopFrames) {
        Task task;
        task.id = "loop:" + loop.name;
        task.name = "loop " + loop.name;
        task.kind = TaskKind::LoopClosure;
        task.level = 0;
        task.base = loop.first;
        task.link = loop.first;
        task.otherLink = loop.second;
        task.closureOffset = inBase(data, loop.first, loop.second);
        // closing frames are meant to coincide: snap rounding noise to the identity
        if (task.closureOffset.translation().norm() < 1e-9 && rotationVector(task.closureOffset.linear()).norm() < 1e-9)
            task.closureOffset = Eigen::Isometry3d::Identity();
        tasks.push_back(std::move(task));
    }
    return tasks;
}

} // namespace marionette
