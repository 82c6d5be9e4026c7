#pragma once
// Motion capture made into a task-space clip: the robot follows the performer's hand and foot
// paths (BVH, bvh.hpp), scaled to its size, with its feet pinned while the performer's stand
// still and its centre of mass kept over the support.
//
// The stack built for the robot (robot roles from roles.hpp), anchored on the foot that stands
// the longest:
//   level 1  pin_<other sole>   Pose of the other sole, seen from the anchor sole
//   level 2  com                centre of mass x/y over the support, anchor sole frame
//   level 3  l_hand, r_hand     hand positions seen from the trunk; trunk height seen from the anchor
//   level 4  posture            the robot's rest pose
// Targets are displacements from the performer's first frame, turned into the robot's axes
// (x forward, y left, z up) and scaled: hands by arm reach, feet and trunk by leg length.

#include "marionette/bvh.hpp"
#include "marionette/model.hpp"
#include "marionette/project.hpp"
#include "marionette/result.hpp"

#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace marionette {

struct MocapOptions {
    std::map<HumanPart, std::string> mapping; // skeleton joint per part, overriding defaultBvhMapping
    double stanceSpeed = 0.15;  // leg lengths per second: a slower foot stands
    double keyTolerance = 0.005; // m on the robot: keys keep every target path within this
    double reachTolerance = 0.01; // m: a key whose hand or foot misses its target by more is reported
    std::string clipId = "mocap";
    // called after each key solved with (keys done, keys in all); answering false cancels
    std::function<bool(int, int)> progress;
};

// A stretch of the clip, s.
struct MocapPhase {
    double start = 0.0;
    double end = 0.0;
    std::string what;
};

struct MocapReport {
    std::map<HumanPart, std::string> mapping; // the skeleton joint followed per part
    std::map<std::string, std::string> robotLinks; // role → robot link
    double performerLeg = 0.0, robotLeg = 0.0;   // file units, m
    double performerArm = 0.0, robotArm = 0.0;   // file units, m
    double legScale = 0.0, armScale = 0.0;       // m per file unit
    std::string anchor;                          // the anchor sole
    std::vector<MocapPhase> stance;              // where each foot stands, "left foot" / "right foot"
    std::vector<MocapPhase> infeasible;          // what the robot could not do, and when
    int frames = 0;
    int keys = 0;
};

// The motion as a project for the robot at `urdfPath` (saved later at `projectPath`). Fails when
// the skeleton lacks hips, hands or feet, or the robot lacks feet or hands.
Result<Project> importBvhProject(const BvhMotion& motion, const std::shared_ptr<const Model>& model, const std::string& urdfPath,
                                 const std::string& projectPath, const MocapOptions& options = {}, MocapReport* report = nullptr);

std::string mocapReportText(const MocapReport& report);
nlohmann::json mocapReportJson(const MocapReport& report);

} // namespace marionette
