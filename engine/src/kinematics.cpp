#include "marionette/kinematics.hpp"

#include <cassert>
#include <cmath>

namespace marionette {

KinematicsData::KinematicsData(const Model& model)
    : jointValues(model.joints.size(), 0.0)
    , linkInParent(model.links.size(), Eigen::Isometry3d::Identity())
    , linkInRoot(model.links.size(), Eigen::Isometry3d::Identity())
    , subtreeMoment(model.links.size(), Eigen::Vector3d::Zero())
    , subtreeMass(model.links.size(), 0.0)
    , linkInWorld(model.links.size(), Eigen::Isometry3d::Identity())
{
    // fixed joints' transforms do not depend on q
    for (int i = 1; i < model.linkCount(); ++i) {
        const Joint& joint = model.joints[model.links[i].parentJoint];
        if (joint.dof < 0)
            linkInParent[i] = joint.origin;
    }
    // subtree masses do not depend on q: accumulate children into parents, leaves first
    for (int i = model.linkCount() - 1; i >= 0; --i) {
        subtreeMass[i] += model.links[i].mass;
        if (model.links[i].parentLink >= 0)
            subtreeMass[model.links[i].parentLink] += subtreeMass[i];
    }
}

namespace {

// ^parent T_link = T_ext * T_int(value) of eq. 2.4 (T_int is the identity at value 0), written
// into `out`, whose bottom row stays (0 0 0 1) from construction.
inline void localTransform(const Joint& joint, double value, Eigen::Isometry3d& out)
{
    const Eigen::Matrix3d& origin = joint.origin.linear();
    const Eigen::Vector3d& a = joint.axis;
    if (joint.type == JointType::Prismatic) {
        out.linear() = origin;
        out.translation().noalias() = joint.origin.translation() + origin * (value * a);
        return;
    }
    double s, c;
    ::sincos(value, &s, &c); // glibc: one call for both
    out.translation() = joint.origin.translation();
    // axes along ±x, ±y, ±z (nearly every URDF): only two columns of the origin turn
    for (int k = 0; k < 3; ++k) {
        const int u = (k + 1) % 3;
        const int v = (k + 2) % 3;
        if (a[u] == 0.0 && a[v] == 0.0) {
            const double sk = a[k] > 0.0 ? s : -s;
            out.linear().col(k) = origin.col(k);
            out.linear().col(u) = c * origin.col(u) + sk * origin.col(v);
            out.linear().col(v) = c * origin.col(v) - sk * origin.col(u);
            return;
        }
    }
    // any other unit axis: Rodrigues' formula
    const double t = 1.0 - c;
    Eigen::Matrix3d r;
    r << t * a.x() * a.x() + c, t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
        t * a.x() * a.y() + s * a.z(), t * a.y() * a.y() + c, t * a.y() * a.z() - s * a.x(),
        t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), t * a.z() * a.z() + c;
    out.linear() = origin.lazyProduct(r);
}

inline Eigen::Isometry3d multiply(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b)
{
    Eigen::Isometry3d out;
    out.linear() = a.linear().lazyProduct(b.linear());
    out.translation() = a.linear().lazyProduct(b.translation()) + a.translation();
    out.makeAffine();
    return out;
}

// The joint's axis (unit) and origin in the root frame; the joint frame is the child link frame.
inline void jointInRoot(const Model& model, const KinematicsData& data, int joint, Eigen::Vector3d& axis, Eigen::Vector3d& origin)
{
    const Eigen::Isometry3d& child = data.linkInRoot[model.joints[joint].childLink];
    axis.noalias() = child.linear() * model.joints[joint].axis;
    origin = child.translation();
}

// Visits every movable joint on the path between base and link with the sign of its effect on
// `link` as seen from `base`: +1 below the common ancestor towards link (the thesis's
// FROM_CHILD case), −1 towards base (FROM_PARENT: the joint moves base instead). Joints above
// the turnaround (LINK) node move both ends alike and are left out.
template <typename Visit>
inline void forEachPathJoint(const Model& model, int base, int link, Visit&& visit)
{
    const int turnaround = model.commonAncestor(base, link);
    for (int l = link; l != turnaround; l = model.links[l].parentLink) {
        const int joint = model.links[l].parentJoint;
        if (model.joints[joint].dof >= 0)
            visit(joint, 1.0);
    }
    for (int l = base; l != turnaround; l = model.links[l].parentLink) {
        const int joint = model.links[l].parentJoint;
        if (model.joints[joint].dof >= 0)
            visit(joint, -1.0);
    }
}

} // namespace

void forwardKinematics(const Model& model, KinematicsData& data, const Eigen::VectorXd& q)
{
    assert(q.size() == model.dofCount());
    assert(data.linkInRoot.size() == model.links.size());
    // link placements from the root down: pre-order puts every parent before its children
    for (int i = 1; i < model.linkCount(); ++i) {
        const Link& link = model.links[i];
        const Joint& joint = model.joints[link.parentJoint];
        if (joint.dof >= 0) { // fixed joints keep the constant set in the constructor
            const double value = joint.multiplier * q[joint.dof] + joint.offset;
            data.jointValues[link.parentJoint] = value;
            localTransform(joint, value, data.linkInParent[i]);
        }
        const Eigen::Isometry3d& parent = data.linkInRoot[link.parentLink];
        const Eigen::Isometry3d& local = data.linkInParent[i];
        Eigen::Isometry3d& out = data.linkInRoot[i];
        // lazyProduct: Eigen inlines these 3 × 3 products instead of calling its generic kernel
        out.linear() = parent.linear().lazyProduct(local.linear());
        out.translation() = parent.linear().lazyProduct(local.translation());
        out.translation() += parent.translation();
    }
    // mass moments from the leaves up
    for (int i = 0; i < model.linkCount(); ++i) {
        const Link& link = model.links[i];
        const Eigen::Isometry3d& placement = data.linkInRoot[i];
        data.subtreeMoment[i] = placement.linear().lazyProduct(link.mass * link.centerOfMass);
        data.subtreeMoment[i] += link.mass * placement.translation();
    }
    for (int i = model.linkCount() - 1; i > 0; --i)
        data.subtreeMoment[model.links[i].parentLink] += data.subtreeMoment[i];
}

Eigen::Isometry3d relativeTransform(const Model& model, const KinematicsData& data, int base, int link)
{
    // eq. 2.5 along the path: up from base to the turnaround with inverse transforms, then down
    const int turnaround = model.commonAncestor(base, link);
    Eigen::Isometry3d down = Eigen::Isometry3d::Identity(); // ^turnaround T_link
    for (int l = link; l != turnaround; l = model.links[l].parentLink)
        down = multiply(data.linkInParent[l], down);
    Eigen::Isometry3d up = Eigen::Isometry3d::Identity(); // ^turnaround T_base
    for (int l = base; l != turnaround; l = model.links[l].parentLink)
        up = multiply(data.linkInParent[l], up);
    return multiply(up.inverse(Eigen::Isometry), down);
}

void placeInWorld(const Model& model, KinematicsData& data, const Anchor& anchor)
{
    const Eigen::Isometry3d rootInWorld = multiply(anchor.linkInWorld, data.linkInRoot[anchor.link].inverse(Eigen::Isometry));
    for (int i = 0; i < model.linkCount(); ++i)
        data.linkInWorld[i] = multiply(rootInWorld, data.linkInRoot[i]);
}

Anchor reanchor(const KinematicsData& data, int newAnchorLink)
{
    return Anchor{newAnchorLink, data.linkInWorld[newAnchorLink]};
}

void pointJacobian(const Model& model, const KinematicsData& data, int base, int link, const Eigen::Vector3d& pointInLink,
                   Eigen::Ref<Eigen::Matrix3Xd> jacobian)
{
    assert(jacobian.cols() == model.dofCount());
    jacobian.setZero();
    const Eigen::Vector3d point = data.linkInRoot[link] * pointInLink;
    const Eigen::Matrix3d rootToBase = data.linkInRoot[base].linear().transpose();
    forEachPathJoint(model, base, link, [&](int j, double sign) {
        const Joint& joint = model.joints[j];
        Eigen::Vector3d axis, origin;
        jointInRoot(model, data, j, axis, origin);
        // eq. 4.5: r × ψ for revolute joints, the direction itself for prismatic ones
        const Eigen::Vector3d column = joint.type == JointType::Prismatic ? axis : axis.cross(point - origin);
        jacobian.col(joint.dof).noalias() += (sign * joint.multiplier) * (rootToBase * column);
    });
}

void angularJacobian(const Model& model, const KinematicsData& data, int base, int link, Eigen::Ref<Eigen::Matrix3Xd> jacobian)
{
    assert(jacobian.cols() == model.dofCount());
    jacobian.setZero();
    const Eigen::Matrix3d rootToBase = data.linkInRoot[base].linear().transpose();
    forEachPathJoint(model, base, link, [&](int j, double sign) {
        const Joint& joint = model.joints[j];
        if (joint.type == JointType::Prismatic)
            return;
        Eigen::Vector3d axis, origin;
        jointInRoot(model, data, j, axis, origin);
        jacobian.col(joint.dof).noalias() += (sign * joint.multiplier) * (rootToBase * axis);
    });
}

void axisJacobian(const Model& model, const KinematicsData& data, int base, int link, const Eigen::Vector3d& axisInLink,
                  Eigen::Ref<Eigen::Matrix3Xd> jacobian)
{
    assert(jacobian.cols() == model.dofCount());
    jacobian.setZero();
    const Eigen::Vector3d direction = data.linkInRoot[link].linear() * axisInLink;
    const Eigen::Matrix3d rootToBase = data.linkInRoot[base].linear().transpose();
    forEachPathJoint(model, base, link, [&](int j, double sign) {
        const Joint& joint = model.joints[j];
        if (joint.type == JointType::Prismatic)
            return;
        Eigen::Vector3d axis, origin;
        jointInRoot(model, data, j, axis, origin);
        // a direction turns with ω × d and ignores translations (listing 4.1, dimension < dim φ − 1)
        jacobian.col(joint.dof).noalias() += (sign * joint.multiplier) * (rootToBase * axis.cross(direction));
    });
}

void frameJacobian(const Model& model, const KinematicsData& data, int base, int link, const Eigen::Vector3d& pointInLink,
                   Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> jacobian)
{
    assert(jacobian.cols() == model.dofCount());
    jacobian.setZero();
    const Eigen::Vector3d point = data.linkInRoot[link] * pointInLink;
    const Eigen::Matrix3d rootToBase = data.linkInRoot[base].linear().transpose();
    forEachPathJoint(model, base, link, [&](int j, double sign) {
        const Joint& joint = model.joints[j];
        Eigen::Vector3d axis, origin;
        jointInRoot(model, data, j, axis, origin);
        const double factor = sign * joint.multiplier;
        if (joint.type == JointType::Prismatic) {
            jacobian.col(joint.dof).head<3>().noalias() += factor * (rootToBase * axis);
        } else {
            jacobian.col(joint.dof).head<3>().noalias() += factor * (rootToBase * axis.cross(point - origin));
            jacobian.col(joint.dof).tail<3>().noalias() += factor * (rootToBase * axis);
        }
    });
}

Eigen::Vector3d centerOfMass(const Model& model, const KinematicsData& data, int base)
{
    assert(model.totalMass > 0.0);
    const Eigen::Vector3d comInRoot = data.subtreeMoment[0] / model.totalMass;
    return data.linkInRoot[base].inverse(Eigen::Isometry) * comInRoot;
}

void centerOfMassJacobian(const Model& model, const KinematicsData& data, int base, Eigen::Ref<Eigen::Matrix3Xd> jacobian)
{
    assert(jacobian.cols() == model.dofCount());
    jacobian.setZero();
    if (model.totalMass <= 0.0)
        return;
    const Eigen::Matrix3d rootToBase = data.linkInRoot[base].linear().transpose();
    const double inverseMass = 1.0 / model.totalMass;
    for (int i = 1; i < model.linkCount(); ++i) {
        const int j = model.links[i].parentJoint;
        const Joint& joint = model.joints[j];
        if (joint.dof < 0)
            continue;
        // listing 4.2: a joint moves the mass on its far side from the base: its child subtree,
        // or, when the base lies inside that subtree, everything else in the opposite sense
        double mass = data.subtreeMass[i];
        Eigen::Vector3d moment = data.subtreeMoment[i];
        double sign = 1.0;
        if (model.isAncestorOrSelf(i, base)) {
            mass = model.totalMass - mass;
            moment = data.subtreeMoment[0] - moment;
            sign = -1.0;
        }
        if (mass <= 0.0)
            continue;
        Eigen::Vector3d axis, origin;
        jointInRoot(model, data, j, axis, origin);
        const Eigen::Vector3d column = joint.type == JointType::Prismatic ? Eigen::Vector3d(mass * axis)
                                                                          : Eigen::Vector3d(axis.cross(moment - mass * origin));
        jacobian.col(joint.dof).noalias() += (sign * joint.multiplier * inverseMass) * (rootToBase * column);
    }
}

} // namespace marionette
