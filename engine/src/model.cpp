#include "marionette/model.hpp"

#include <algorithm>
#include <cmath>

namespace marionette {

std::string_view toString(JointType type)
{
    switch (type) {
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
    case JointType::Fixed: return "fixed";
    }
    return "unknown";
}

int Model::findLink(std::string_view linkName) const
{
    for (int i = 0; i < linkCount(); ++i)
        if (links[i].name == linkName)
            return i;
    return -1;
}

int Model::findJoint(std::string_view jointName) const
{
    for (int i = 0; i < jointCount(); ++i)
        if (joints[i].name == jointName)
            return i;
    return -1;
}

int Model::findDof(std::string_view jointName) const
{
    const int joint = findJoint(jointName);
    if (joint < 0 || joints[joint].isMimic())
        return -1;
    return joints[joint].dof;
}

int Model::commonAncestor(int a, int b) const
{
    // walk up from the deeper-indexed link until it covers the other: pre-order makes an
    // ancestor's index smaller than its descendants'
    while (!isAncestorOrSelf(a, b))
        a = links[a].parentLink;
    return a;
}

Eigen::VectorXd Model::lowerLimits() const
{
    Eigen::VectorXd lower(dofCount());
    for (int d = 0; d < dofCount(); ++d)
        lower[d] = joints[dofJoints[d]].limits.lower;
    return lower;
}

Eigen::VectorXd Model::upperLimits() const
{
    Eigen::VectorXd upper(dofCount());
    for (int d = 0; d < dofCount(); ++d)
        upper[d] = joints[dofJoints[d]].limits.upper;
    return upper;
}

Eigen::VectorXd Model::midConfiguration() const
{
    Eigen::VectorXd mid(dofCount());
    for (int d = 0; d < dofCount(); ++d) {
        const JointLimits& limits = joints[dofJoints[d]].limits;
        mid[d] = std::isfinite(limits.lower) && std::isfinite(limits.upper) ? 0.5 * (limits.lower + limits.upper) : 0.0;
    }
    return mid;
}

Eigen::VectorXd Model::clamp(const Eigen::VectorXd& q) const
{
    Eigen::VectorXd clamped = q;
    for (int d = 0; d < dofCount(); ++d) {
        const JointLimits& limits = joints[dofJoints[d]].limits;
        clamped[d] = std::clamp(q[d], limits.lower, limits.upper);
    }
    return clamped;
}

} // namespace marionette
