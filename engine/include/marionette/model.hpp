#pragma once
// The robot model: links, joints, inertias and geometry, built once from a URDF and then only read.
//
// Conventions (written once here and used everywhere):
//  - lengths in metres, angles in radians, masses in kilograms;
//  - links are stored in depth-first pre-order from the root, so a link's parent has a smaller
//    index and the subtree of link i is the index range [i, subtreeEnd[i]);
//  - link 0 is the URDF's root; it has no parent joint;
//  - a joint's origin is the URDF <origin>: the joint frame (= the child link frame at zero
//    value) as seen from the parent link frame, the thesis's extrinsic transform T_ext (eq. 2.4);
//  - q holds one value per degree of freedom: every revolute, continuous and prismatic joint
//    that is not a mimic. A mimic joint's value is multiplier * q[leader dof] + offset.

#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace marionette {

enum class JointType { Revolute, Continuous, Prismatic, Fixed };

std::string_view toString(JointType type);

struct JointLimits {
    double lower = -std::numeric_limits<double>::infinity(); // rad or m
    double upper = std::numeric_limits<double>::infinity();  // rad or m
    double velocity = std::numeric_limits<double>::infinity(); // rad/s or m/s, +inf when unknown
    double effort = std::numeric_limits<double>::infinity();   // N·m or N, +inf when unknown
    bool bounded() const { return lower > -std::numeric_limits<double>::infinity() || upper < std::numeric_limits<double>::infinity(); }
};

struct Joint {
    std::string name;
    JointType type = JointType::Fixed;
    int parentLink = -1;
    int childLink = -1;
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity(); // joint frame in parent link frame
    Eigen::Vector3d axis = Eigen::Vector3d::UnitX();           // unit vector in joint frame
    JointLimits limits;

    // value = multiplier * q[dof] + offset; dof = -1 for fixed joints.
    int dof = -1;
    double multiplier = 1.0;
    double offset = 0.0;
    int mimicOf = -1; // joint index of the mimicked joint as written in the URDF, -1 if none

    bool movable() const { return type != JointType::Fixed; }
    bool isMimic() const { return mimicOf >= 0; }
};

enum class GeometryType { Box, Cylinder, Sphere, Mesh };

struct Geometry {
    GeometryType type = GeometryType::Box;
    // box: full extents x, y, z; cylinder: radius, length (along z), 0; sphere: radius, 0, 0
    Eigen::Vector3d size = Eigen::Vector3d::Zero();
    std::string meshUri;   // as written in the URDF
    std::string meshPath;  // resolved file, empty when it did not resolve
    Eigen::Vector3d meshScale = Eigen::Vector3d::Ones(); // may be negative (mirrored)
};

struct Visual {
    std::string name;
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity(); // in link frame
    Geometry geometry;
    bool hasColor = false;
    Eigen::Vector4d color = Eigen::Vector4d(0.7, 0.7, 0.7, 1.0); // RGBA in [0, 1]
    std::string materialName;
    std::string texturePath; // resolved texture file, empty when none
};

struct Collision {
    std::string name;
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity(); // in link frame
    Geometry geometry;
};

struct Link {
    std::string name;
    int parentJoint = -1; // -1 for the root
    int parentLink = -1;  // -1 for the root
    std::vector<int> childJoints;
    int subtreeEnd = 0;   // one past the last link of this link's subtree (pre-order)
    double mass = 0.0;                                   // kg
    Eigen::Vector3d centerOfMass = Eigen::Vector3d::Zero(); // m, in link frame
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();      // kg·m², about the COM, in link frame
    std::vector<Visual> visuals;
    std::vector<Collision> collisions;
};

struct Model {
    std::string name;
    std::string sourcePath; // URDF file the model was loaded from, empty for a string
    std::vector<Link> links;
    std::vector<Joint> joints;
    std::vector<int> dofJoints; // dofJoints[d] = index of the joint driven by q[d] (non-mimic)
    double totalMass = 0.0;     // kg

    int dofCount() const { return static_cast<int>(dofJoints.size()); }
    int linkCount() const { return static_cast<int>(links.size()); }
    int jointCount() const { return static_cast<int>(joints.size()); }

    // -1 when there is no such link / joint.
    int findLink(std::string_view name) const;
    int findJoint(std::string_view name) const;
    // The degree of freedom driven by a joint's name, -1 for fixed, mimic or unknown joints.
    int findDof(std::string_view jointName) const;

    bool isAncestorOrSelf(int ancestor, int link) const
    {
        return ancestor <= link && link < links[ancestor].subtreeEnd;
    }
    // Deepest link that is an ancestor-or-self of both.
    int commonAncestor(int a, int b) const;

    // Lower and upper bounds per degree of freedom (rad or m), ±inf for continuous joints.
    Eigen::VectorXd lowerLimits() const;
    Eigen::VectorXd upperLimits() const;
    // The middle of each joint's range, 0 where a side is unbounded.
    Eigen::VectorXd midConfiguration() const;
    // Clamps into the URDF limits.
    Eigen::VectorXd clamp(const Eigen::VectorXd& q) const;
    // Value of every joint (mimics included, 0 for fixed ones) from the degrees of freedom.
    double jointValue(int joint, const Eigen::VectorXd& q) const
    {
        const Joint& j = joints[joint];
        return j.dof < 0 ? 0.0 : j.multiplier * q[j.dof] + j.offset;
    }

    // Names of the pairs of frames closing_<name>_1 / closing_<name>_2 found in the model.
    struct LoopFrames {
        std::string name;
        int first = -1;
        int second = -1;
    };
    std::vector<LoopFrames> loopFrames;
};

} // namespace marionette
