#pragma once
// Forward kinematics and Jacobians along tree paths, with any link as the base (thesis ch. 2, 4).
//
// Stage: call forwardKinematics(model, data, q) first; every other function reads `data`.
// Frames: "root" is the URDF root link's frame; a Jacobian "seen from base" maps q̇ (per degree
// of freedom, rad/s or m/s) to the velocity of a quantity relative to the base link, expressed
// in the base link's frame. Jacobians are 3 × dofCount (or 6 × dofCount: linear rows first).

#include "marionette/model.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace marionette {

// Workspace for one model: every buffer the kinematics needs, allocated once.
struct KinematicsData {
    explicit KinematicsData(const Model& model);

    std::vector<double> jointValues;             // per joint (rad or m), mimics resolved
    std::vector<Eigen::Isometry3d> linkInParent; // ^parent T_link = T_ext * T_int(q), per link
    std::vector<Eigen::Isometry3d> linkInRoot;   // ^root T_link, per link
    std::vector<Eigen::Vector3d> subtreeMoment;  // Σ m·c over the link's subtree, root frame (kg·m)
    std::vector<double> subtreeMass;             // Σ m over the link's subtree (kg), constant
    std::vector<Eigen::Isometry3d> linkInWorld;  // filled by placeInWorld
};

// The link fixed in the world, and where. The robot has no world joint: it floats, and the
// anchor pins it (a standing foot, the base of an arm).
struct Anchor {
    int link = 0;
    Eigen::Isometry3d linkInWorld = Eigen::Isometry3d::Identity();
};

// Joint values, link placements relative to the root and subtree mass moments for q.
void forwardKinematics(const Model& model, KinematicsData& data, const Eigen::VectorXd& q);

// ^base T_link, multiplied along the unique tree path base → common ancestor → link (eq. 2.5).
Eigen::Isometry3d relativeTransform(const Model& model, const KinematicsData& data, int base,
                                    int link);

// World placement of every link into data.linkInWorld, holding the anchor where it is.
void placeInWorld(const Model& model, KinematicsData& data, const Anchor& anchor);

// The anchor moved to another link, keeping that link where it is in the world now.
// Call placeInWorld with the current anchor first.
Anchor reanchor(const KinematicsData& data, int newAnchorLink);

// Position Jacobian of a point fixed on `link` (given in the link's frame), seen from `base`.
void pointJacobian(const Model& model, const KinematicsData& data, int base, int link,
                   const Eigen::Vector3d& pointInLink, Eigen::Ref<Eigen::Matrix3Xd> jacobian);

// Angular-velocity Jacobian of `link` relative to `base`, expressed in `base`.
void angularJacobian(const Model& model, const KinematicsData& data, int base, int link,
                     Eigen::Ref<Eigen::Matrix3Xd> jacobian);

// Jacobian of the direction of one axis of `link` (unit vector in the link's frame), seen from
// `base`: the thesis's "dimension" parameter of listing 4.1.
void axisJacobian(const Model& model, const KinematicsData& data, int base, int link,
                  const Eigen::Vector3d& axisInLink, Eigen::Ref<Eigen::Matrix3Xd> jacobian);

// 6 × dofCount: rows 0–2 the point's linear velocity, rows 3–5 the link's angular velocity.
void frameJacobian(const Model& model, const KinematicsData& data, int base, int link,
                   const Eigen::Vector3d& pointInLink, Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> jacobian);

// Centre of mass of the whole robot, in the base link's frame (m).
Eigen::Vector3d centerOfMass(const Model& model, const KinematicsData& data, int base);

// Jacobian of the whole robot's centre of mass seen from `base` (thesis listing 4.2).
void centerOfMassJacobian(const Model& model, const KinematicsData& data, int base,
                          Eigen::Ref<Eigen::Matrix3Xd> jacobian);

} // namespace marionette
