#pragma once
// BVH motion capture (Biovision hierarchy, as CMU's library and Mixamo export it): the skeleton
// (HIERARCHY) and the frames (MOTION), any channel order, and forward kinematics of the skeleton.
//
// Lengths are in the file's units (centimetres for CMU and Mixamo), angles in the file are degrees.
// A joint's transform in its parent is T(offset) · T(position channels) · R(c1) · R(c2) · R(c3), the
// rotations in the order the CHANNELS line lists them. Positions are in the file's world frame
// (usually y up, the performer facing +z).

#include "marionette/result.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace marionette {

enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

struct BvhJoint {
    std::string name;            // "End Site" ends are named after their parent: "<parent>_end"
    int parent = -1;             // index of the parent joint, -1 for a root
    Eigen::Vector3d offset = Eigen::Vector3d::Zero(); // in the parent's frame, file units
    std::vector<BvhChannel> channels;
    int firstChannel = 0;        // column of the first channel in a frame
    bool endSite = false;
};

struct BvhMotion {
    std::vector<BvhJoint> joints; // parents before children
    double frameTime = 1.0 / 30.0; // s
    Eigen::MatrixXd frames;        // channels × frames, as written (degrees and file units)

    int frameCount() const { return static_cast<int>(frames.cols()); }
    int channelCount() const { return static_cast<int>(frames.rows()); }
    // -1 when absent
    int findJoint(std::string_view name) const;
};

// Parses BVH text; errors name the file, the line and the reason.
Result<BvhMotion> parseBvh(std::string_view text, const std::string& file);
Result<BvhMotion> readBvhFile(const std::string& path);

// Every joint's placement in the file's world frame at a frame (file units).
std::vector<Eigen::Isometry3d> bvhForwardKinematics(const BvhMotion& motion, int frame);

// The parts of a performer Marionette follows.
enum class HumanPart { Hips, Head, LeftHand, RightHand, LeftFoot, RightFoot };
std::string_view toString(HumanPart part);
const std::vector<HumanPart>& humanParts();

// Joint of the skeleton for each part, by common names: Hips/Pelvis/root, Head,
// LeftHand/LeftWrist/lhand/lwrist, LeftFoot/LeftAnkle/lfoot, ... with any namespace prefix
// ("mixamorig:LeftHand") and in any case. Parts without a match are absent.
std::map<HumanPart, int> defaultBvhMapping(const BvhMotion& motion);

} // namespace marionette
