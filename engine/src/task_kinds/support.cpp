#include "support.hpp"

#include <cmath>

namespace marionette::kinds {

int selectVector(const AxisSelection& selection, const Eigen::Vector3d& v, Eigen::Ref<Eigen::VectorXd> out, int row)
{
    for (int i = 0; i < 3; ++i)
        if (selection.axes[i])
            out[row++] = selection.frame.col(i).dot(v);
    return row;
}

int selectJacobian(const AxisSelection& selection, const Eigen::Ref<const Eigen::Matrix3Xd>& jacobian, Eigen::Ref<Eigen::MatrixXd> out,
                   int row)
{
    for (int i = 0; i < 3; ++i)
        if (selection.axes[i])
            out.row(row++).noalias() = selection.frame.col(i).transpose() * jacobian;
    return row;
}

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

Eigen::Isometry3d inBase(const KinematicsData& data, int base, int link)
{
    const Eigen::Isometry3d& b = data.linkInRoot[base];
    Eigen::Isometry3d out;
    out.linear().noalias() = b.linear().transpose() * data.linkInRoot[link].linear();
    out.translation().noalias() = b.linear().transpose() * (data.linkInRoot[link].translation() - b.translation());
    out.makeAffine();
    return out;
}

Eigen::Matrix<double, 6, Eigen::Dynamic>& scratch(int columns)
{
    thread_local Eigen::Matrix<double, 6, Eigen::Dynamic> buffer;
    if (buffer.cols() != columns)
        buffer.resize(6, columns);
    return buffer;
}

std::optional<std::string> unknownLink(const Model& model, int link, const char* what)
{
    if (link >= 0 && link < model.linkCount())
        return std::nullopt;
    return std::string("unknown ") + what + " link index " + std::to_string(link);
}

std::optional<std::string> validateOnLink(const Model& model, const Task& task)
{
    if (auto error = unknownLink(model, task.link, "effector"))
        return error;
    if (!task.pointInLink.allFinite())
        return "point on the link is not finite";
    if (!task.targetPosition.allFinite())
        return "target position is not finite";
    if (!task.targetOrientation.coeffs().allFinite() || task.targetOrientation.norm() < 1e-9)
        return "target orientation is not a finite non-zero quaternion";
    return std::nullopt;
}

void linkTarget(const Model& model, const KinematicsData& data, const Task& task, TaskTarget& target)
{
    const Eigen::Isometry3d linkInBase = relativeTransform(model, data, task.base, task.link);
    target.position = linkInBase * task.pointInLink;
    target.orientation = Eigen::Quaterniond(linkInBase.rotation());
    target.direction = linkInBase.rotation() * task.axisInLink;
}

void followLink(const Model& model, const KinematicsData& data, Task& task)
{
    const Eigen::Isometry3d placement = relativeTransform(model, data, task.base, task.link);
    task.targetPosition = placement * task.pointInLink;
    task.targetOrientation = Eigen::Quaterniond(placement.linear());
}

Eigen::Vector3d blendPosition(const TargetBlend& blend)
{
    if (blend.holding())
        return blend.from().position;
    return Eigen::Vector3d(blend.vector([](const TaskTarget& t) -> Eigen::VectorXd { return t.position; }));
}

Eigen::Quaterniond blendOrientation(const TargetBlend& blend)
{
    if (blend.holding())
        return blend.from().orientation;
    return blend.from().orientation.slerp(blend.s(), blend.to().orientation);
}

Eigen::Vector3d blendDirection(const TargetBlend& blend)
{
    if (blend.holding())
        return blend.from().direction;
    const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(blend.from().direction, blend.to().direction);
    return Eigen::Quaterniond::Identity().slerp(blend.s(), turn) * blend.from().direction;
}

double blendValue(const TargetBlend& blend)
{
    if (blend.holding())
        return blend.from().value;
    return blend.vector([](const TaskTarget& t) -> Eigen::VectorXd { return Eigen::VectorXd::Constant(1, t.value); })[0];
}

std::optional<Error> readTargetPosition(const StackReader& reader, const nlohmann::json& target, const std::string& path, Task& out)
{
    const std::string targetPath = path + ".target";
    if (auto e = reader.need(target, targetPath, "position"))
        return e;
    return reader.vector(target["position"], targetPath + ".position", out.targetPosition);
}

void writeLinkPoint(const Model& model, const Task& task, nlohmann::json& out)
{
    out["link"] = model.links[task.link].name;
    out["point"] = stack_format::vector3(task.pointInLink);
    out["axes"] = stack_format::selectionToJson(task.linearAxes);
}

} // namespace marionette::kinds
