// BVH motion capture to a task-space clip: performer paths, stance phases, scaling, keys.

#include "marionette/mocap.hpp"

#include "marionette/import.hpp"
#include "marionette/kinematics.hpp"
#include "marionette/roles.hpp"
#include "marionette/solver.hpp"
#include "marionette/trajectory_io.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <sstream>

namespace marionette {

using nlohmann::json;

namespace {

// joints from the common ancestor's child down to `joint`
std::vector<int> bvhChainBelow(const BvhMotion& motion, int common, int joint)
{
    std::vector<int> chain;
    for (int j = joint; j >= 0 && j != common; j = motion.joints[j].parent)
        chain.push_back(j);
    std::reverse(chain.begin(), chain.end());
    return chain;
}

int bvhCommonAncestor(const BvhMotion& motion, int a, int b)
{
    std::set<int> above;
    for (int j = a; j >= 0; j = motion.joints[j].parent)
        above.insert(j);
    for (int j = b; j >= 0; j = motion.joints[j].parent)
        if (above.count(j))
            return j;
    return -1;
}

// an arm's reach: the segments below the shoulder (the common ancestor's child is the clavicle or shoulder)
double bvhArmLength(const BvhMotion& motion, int common, int hand)
{
    const std::vector<int> chain = bvhChainBelow(motion, common, hand);
    double length = 0.0;
    for (std::size_t k = 1; k < chain.size(); ++k)
        length += motion.joints[chain[k]].offset.norm();
    return length;
}

std::string sideName(bool left) { return left ? "left" : "right"; }

// runs of true in a per-frame mask as phases
std::vector<MocapPhase> phasesOf(const std::vector<bool>& mask, double frameTime, const std::string& what)
{
    std::vector<MocapPhase> phases;
    for (std::size_t f = 0; f < mask.size();) {
        if (!mask[f]) {
            ++f;
            continue;
        }
        std::size_t end = f;
        while (end + 1 < mask.size() && mask[end + 1])
            ++end;
        phases.push_back({double(f) * frameTime, double(end) * frameTime, what});
        f = end + 1;
    }
    return phases;
}

Task makeTask(const std::string& id, TaskKind kind, int base, int link, int level)
{
    Task task;
    task.id = id;
    task.name = id;
    task.kind = kind;
    task.base = base;
    task.link = link;
    task.level = level;
    return task;
}

} // namespace

Result<Project> importBvhProject(const BvhMotion& motion, const std::shared_ptr<const Model>& modelPointer, const std::string& urdfPath,
                                 const std::string& projectPath, const MocapOptions& options, MocapReport* reportOut)
{
    const Model& model = *modelPointer;
    MocapReport report;
    const int frames = motion.frameCount();
    if (frames < 2)
        return Error{"", "", "a motion needs at least two frames"};

    // the performer's parts
    std::map<HumanPart, int> mapping = defaultBvhMapping(motion);
    for (const auto& [part, name] : options.mapping) {
        const int joint = motion.findJoint(name);
        if (joint < 0)
            return Error{"", std::string(toString(part)), "the skeleton has no joint '" + name + "'"};
        mapping[part] = joint;
    }
    for (const HumanPart part : {HumanPart::Hips, HumanPart::LeftHand, HumanPart::RightHand, HumanPart::LeftFoot, HumanPart::RightFoot})
        if (!mapping.count(part))
            return Error{"", "", "no joint of the skeleton is the performer's " + std::string(toString(part)) + ": name it (--map " +
                                     std::string(toString(part)) + "=JOINT)"};
    for (const auto& [part, joint] : mapping)
        report.mapping[part] = motion.joints[joint].name;

    // the robot's parts
    const BodyRoles roles = bodyRoles(model);
    if (!roles.isHumanoid())
        return Error{model.sourcePath, "", "the robot has no pair of feet and hands to follow a performer with (found: " +
                                               std::string(roles.hasFeet() ? "feet" : "no feet") + ", " + (roles.hasHands() ? "hands" : "no hands") + ")"};
    report.robotLinks = {{"left_foot", model.links[roles.leftFoot].name},   {"right_foot", model.links[roles.rightFoot].name},
                         {"left_hand", model.links[roles.leftHand].name},   {"right_hand", model.links[roles.rightHand].name},
                         {"trunk", model.links[roles.trunk].name}};

    // the performer's paths, file units and frame
    std::map<HumanPart, std::vector<Eigen::Vector3d>> path;
    for (int f = 0; f < frames; ++f) {
        const std::vector<Eigen::Isometry3d> pose = bvhForwardKinematics(motion, f);
        for (const auto& [part, joint] : mapping)
            path[part].push_back(pose[joint].translation());
    }
    const Eigen::Vector3d hips0 = path[HumanPart::Hips][0];

    // the performer's axes: up along the spine, left from the right side to the left
    Eigen::Vector3d up = Eigen::Vector3d::UnitY();
    if (mapping.count(HumanPart::Head)) {
        const Eigen::Vector3d spine = path[HumanPart::Head][0] - hips0;
        Eigen::Index axis = 0;
        spine.cwiseAbs().maxCoeff(&axis);
        up = Eigen::Vector3d::Unit(axis) * (spine[axis] < 0 ? -1.0 : 1.0);
    }
    Eigen::Vector3d left = (path[HumanPart::LeftFoot][0] - path[HumanPart::RightFoot][0]) + (path[HumanPart::LeftHand][0] - path[HumanPart::RightHand][0]);
    left -= left.dot(up) * up;
    if (left.norm() < 1e-9)
        return Error{"", "", "the performer's left and right sides coincide in the first frame"};
    left.normalize();
    const Eigen::Vector3d forward = left.cross(up);
    Eigen::Matrix3d toRobot; // performer axes → robot axes (x forward, y left, z up)
    toRobot.row(0) = forward;
    toRobot.row(1) = left;
    toRobot.row(2) = up;

    // sizes: legs from hip to ankle height, arms below the shoulder
    const Eigen::VectorXd rest = model.clamp(Eigen::VectorXd::Zero(model.dofCount()));
    report.performerLeg = 0.5 * ((hips0 - path[HumanPart::LeftFoot][0]).dot(up) + (hips0 - path[HumanPart::RightFoot][0]).dot(up));
    const int handsCommon = bvhCommonAncestor(motion, mapping[HumanPart::LeftHand], mapping[HumanPart::RightHand]);
    report.performerArm = 0.5 * (bvhArmLength(motion, handsCommon, mapping[HumanPart::LeftHand]) +
                                 bvhArmLength(motion, handsCommon, mapping[HumanPart::RightHand]));
    report.robotLeg = legLength(model, roles);
    report.robotArm = armReach(model, roles);
    if (!(report.performerLeg > 0.0) || !(report.performerArm > 0.0))
        return Error{"", "", "the performer's legs or arms have no length in the first frame"};
    if (!(report.robotLeg > 0.0) || !(report.robotArm > 0.0))
        return Error{model.sourcePath, "", "the robot's legs or arms have no length at its zero pose"};
    report.legScale = report.robotLeg / report.performerLeg;
    report.armScale = report.robotArm / report.performerArm;

    // stance: a foot stands while it moves slower than stanceSpeed leg lengths per second
    double rate = 1.0 / motion.frameTime; // 0.0333333 s is 30 Hz written with few digits
    if (std::abs(rate - std::round(rate)) < 1e-6 * rate)
        rate = std::round(rate);
    const double dt = 1.0 / rate;
    std::array<std::vector<bool>, 2> standing; // left, right
    for (int side = 0; side < 2; ++side) {
        const std::vector<Eigen::Vector3d>& foot = path[side == 0 ? HumanPart::LeftFoot : HumanPart::RightFoot];
        standing[side].resize(frames);
        for (int f = 0; f < frames; ++f) {
            const int a = std::max(f - 1, 0), b = std::min(f + 1, frames - 1);
            const double speed = (foot[b] - foot[a]).norm() / ((b - a) * dt) / report.performerLeg;
            standing[side][f] = speed < options.stanceSpeed;
        }
        for (const MocapPhase& phase : phasesOf(standing[side], dt, sideName(side == 0) + " foot stands"))
            report.stance.push_back(phase);
    }
    const bool anchorLeft = std::count(standing[0].begin(), standing[0].end(), true) >= std::count(standing[1].begin(), standing[1].end(), true);
    const int anchorSide = anchorLeft ? 0 : 1, otherSide = 1 - anchorSide;
    const int anchorSole = anchorLeft ? roles.leftFoot : roles.rightFoot;
    const int otherSole = anchorLeft ? roles.rightFoot : roles.leftFoot;
    const HumanPart anchorFoot = anchorLeft ? HumanPart::LeftFoot : HumanPart::RightFoot;
    const HumanPart otherFoot = anchorLeft ? HumanPart::RightFoot : HumanPart::LeftFoot;
    report.anchor = model.links[anchorSole].name;
    std::vector<bool> anchorLifts(frames);
    for (int f = 0; f < frames; ++f)
        anchorLifts[f] = !standing[anchorSide][f];
    for (const MocapPhase& phase : phasesOf(anchorLifts, dt, "the " + sideName(anchorLeft) + " foot (the anchor) leaves the ground: it is kept down"))
        report.infeasible.push_back(phase);

    // the project and its stack
    auto project = newProject(model, urdfPath, projectPath);
    if (!project)
        return project.error();
    project->anchorLink = model.links[anchorSole].name;
    project->exports.rate = 1.0 / dt;
    TaskStack& stack = project->stack.stack;
    const std::string pinId = "pin_" + model.links[otherSole].name;
    stack.tasks.push_back(makeTask(pinId, TaskKind::Pose, anchorSole, otherSole, 1));
    Task com = makeTask("com", TaskKind::CenterOfMass, anchorSole, -1, 2);
    com.linearAxes = AxisSelection::line(2); // x and y over the support, height free
    stack.tasks.push_back(com);
    stack.tasks.push_back(makeTask("left_hand", TaskKind::Position, roles.trunk, roles.leftHand, 3));
    stack.tasks.push_back(makeTask("right_hand", TaskKind::Position, roles.trunk, roles.rightHand, 3));
    Task trunk = makeTask("trunk_height", TaskKind::Position, anchorSole, roles.trunk, 3);
    trunk.linearAxes = AxisSelection::axis(2);
    stack.tasks.push_back(trunk);
    Task posture = makeTask("posture", TaskKind::Posture, 0, -1, 4);
    posture.restPose = rest;
    stack.tasks.push_back(posture);
    const auto restTargets = targetsAt(model, stack, rest);
    for (Task& task : stack.tasks)
        if (const auto found = restTargets.find(task.id); found != restTargets.end())
            applyTarget(found->second, task);

    // targets per frame: displacements from the first frame, turned and scaled
    const TaskTarget pinRest = restTargets.at(pinId);
    const Eigen::Vector3d leftHandRest = restTargets.at("left_hand").position, rightHandRest = restTargets.at("right_hand").position;
    const double trunkRest = restTargets.at("trunk_height").position.z();
    Eigen::MatrixXd curves(12, frames); // left hand, right hand, other foot (3 each), com x/y, trunk height
    std::vector<double> times(frames);
    const auto& H = path[HumanPart::Hips];
    for (int f = 0; f < frames; ++f) {
        times[f] = f * dt;
        auto hand = [&](HumanPart part, const Eigen::Vector3d& restPosition) {
            return Eigen::Vector3d(restPosition + report.armScale * toRobot * ((path[part][f] - H[f]) - (path[part][0] - H[0])));
        };
        curves.col(f).segment<3>(0) = hand(HumanPart::LeftHand, leftHandRest);
        curves.col(f).segment<3>(3) = hand(HumanPart::RightHand, rightHandRest);
        Eigen::Vector3d foot = pinRest.position + report.legScale * toRobot *
                                                      ((path[otherFoot][f] - path[anchorFoot][f]) - (path[otherFoot][0] - path[anchorFoot][0]));
        if (f > 0 && standing[otherSide][f] && standing[otherSide][f - 1])
            foot = curves.col(f - 1).segment<3>(6); // pinned where it landed
        curves.col(f).segment<3>(6) = foot;
        // over both feet when both stand, else over the anchor
        curves.col(f).segment<2>(9) = standing[otherSide][f] ? Eigen::Vector2d(0.5 * foot.head<2>()) : Eigen::Vector2d::Zero();
        curves(11, f) = trunkRest + report.legScale * ((H[f] - path[anchorFoot][f]).dot(up) - (H[0] - path[anchorFoot][0]).dot(up));
    }

    // keys where the target paths bend, and where the other foot lands or lifts
    std::vector<int> kept = simplifyCurve(times, curves, Eigen::VectorXd::Constant(curves.rows(), options.keyTolerance));
    for (int f = 1; f < frames; ++f)
        if (standing[otherSide][f] != standing[otherSide][f - 1])
            kept.push_back(f);
    std::sort(kept.begin(), kept.end());
    kept.erase(std::unique(kept.begin(), kept.end()), kept.end());

    // every key solved on the robot, warm-started from the one before
    Solver solver(modelPointer);
    Clip clip;
    clip.id = options.clipId;
    clip.name = options.clipId;
    clip.duration = times.back();
    clip.frameRate = 1.0 / dt;
    std::vector<std::string> active;
    for (const Task& task : stack.tasks)
        active.push_back(task.id);
    std::sort(active.begin(), active.end());
    std::map<std::string, std::vector<bool>> missed; // per task, per key
    std::map<std::string, double> worstMiss;
    Eigen::VectorXd seed = rest;
    for (const int f : kept) {
        Keyframe key;
        key.id = "k" + std::to_string(clip.keyframes.size() + 1);
        key.time = times[f];
        key.interpolation = Interpolation::Smooth;
        key.space = InterpolationSpace::Task;
        key.activeTasks = active;
        auto target = [&](const Eigen::Vector3d& position) {
            TaskTarget t;
            t.position = position;
            return t;
        };
        key.targets["left_hand"] = target(curves.col(f).segment<3>(0));
        key.targets["right_hand"] = target(curves.col(f).segment<3>(3));
        TaskTarget pin = pinRest;
        pin.position = curves.col(f).segment<3>(6);
        key.targets[pinId] = pin;
        key.targets["com"] = target(Eigen::Vector3d(curves(9, f), curves(10, f), restTargets.at("com").position.z()));
        key.targets["trunk_height"] = target(Eigen::Vector3d(0.0, 0.0, curves(11, f)));
        TaskStack keyed = stack;
        for (Task& task : keyed.tasks)
            if (const auto found = key.targets.find(task.id); found != key.targets.end())
                applyTarget(found->second, task);
        auto solved = solver.solve(keyed, seed, project->stack.options);
        if (!solved)
            return solved.error();
        key.q = solved->q;
        seed = solved->q;
        for (const TaskReport& task : solved->tasks) {
            if (task.id != "left_hand" && task.id != "right_hand" && task.id != pinId)
                continue;
            std::vector<bool>& mask = missed[task.id];
            mask.resize(kept.size());
            mask[clip.keyframes.size()] = task.residual > options.reachTolerance;
            if (mask[clip.keyframes.size()])
                worstMiss[task.id] = std::max(worstMiss[task.id], task.residual);
        }
        clip.keyframes.push_back(std::move(key));
        if (options.progress && !options.progress(int(clip.keyframes.size()), int(kept.size())))
            return Error{"", "", "import cancelled"};
    }
    // keys that miss their targets, as phases between the keys' times
    for (const auto& [taskId, mask] : missed) {
        for (std::size_t k = 0; k < mask.size();) {
            if (!mask[k]) {
                ++k;
                continue;
            }
            std::size_t end = k;
            while (end + 1 < mask.size() && mask[end + 1])
                ++end;
            std::ostringstream what;
            what << taskId << " out of reach (misses by up to " << formatFixed(worstMiss[taskId]) << " m)";
            report.infeasible.push_back({clip.keyframes[k].time, clip.keyframes[end].time, what.str()});
            k = end + 1;
        }
    }
    std::sort(report.infeasible.begin(), report.infeasible.end(), [](const MocapPhase& a, const MocapPhase& b) { return a.start < b.start; });
    report.frames = frames;
    report.keys = int(clip.keyframes.size());
    project->clips.push_back(std::move(clip));
    if (reportOut)
        *reportOut = report;
    return std::move(project.value());
}

std::string mocapReportText(const MocapReport& report)
{
    std::ostringstream text;
    text << "performer:";
    for (const auto& [part, joint] : report.mapping)
        text << " " << toString(part) << "=" << joint;
    text << "\nrobot:";
    for (const auto& [role, link] : report.robotLinks)
        text << " " << role << "=" << link;
    text << "\nscale: legs " << formatFixed(report.legScale) << " m per unit (" << formatFixed(report.performerLeg) << " -> "
         << formatFixed(report.robotLeg) << " m), arms " << formatFixed(report.armScale) << " m per unit (" << formatFixed(report.performerArm)
         << " -> " << formatFixed(report.robotArm) << " m)\n"
         << "anchor: " << report.anchor << "\n"
         << "frames: " << report.frames << ", keys: " << report.keys << "\n";
    for (const MocapPhase& phase : report.stance)
        text << "stance: " << phase.what << " " << formatFixed(phase.start) << "-" << formatFixed(phase.end) << " s\n";
    if (report.infeasible.empty())
        text << "infeasible: none\n";
    for (const MocapPhase& phase : report.infeasible)
        text << "infeasible: " << formatFixed(phase.start) << "-" << formatFixed(phase.end) << " s: " << phase.what << "\n";
    return text.str();
}

json mocapReportJson(const MocapReport& report)
{
    json mapping = json::object(), links = json::object(), stance = json::array(), infeasible = json::array();
    for (const auto& [part, joint] : report.mapping)
        mapping[std::string(toString(part))] = joint;
    for (const auto& [role, link] : report.robotLinks)
        links[role] = link;
    for (const MocapPhase& phase : report.stance)
        stance.push_back({{"start_s", phase.start}, {"end_s", phase.end}, {"what", phase.what}});
    for (const MocapPhase& phase : report.infeasible)
        infeasible.push_back({{"start_s", phase.start}, {"end_s", phase.end}, {"what", phase.what}});
    return {{"mapping", mapping},
            {"robot_links", links},
            {"performer_leg", report.performerLeg},
            {"robot_leg_m", report.robotLeg},
            {"performer_arm", report.performerArm},
            {"robot_arm_m", report.robotArm},
            {"leg_scale_m_per_unit", report.legScale},
            {"arm_scale_m_per_unit", report.armScale},
            {"anchor", report.anchor},
            {"frames", report.frames},
            {"keys", report.keys},
            {"stance", stance},
            {"infeasible", infeasible}};
}

} // namespace marionette
