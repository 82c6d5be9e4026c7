// Retargeting a project to another robot: links by role, targets as scaled displacements, keys re-solved.

#include "marionette/retarget.hpp"

#include "marionette/bake.hpp"
#include "marionette/collision.hpp"
#include "marionette/evaluate.hpp"
#include "marionette/feasibility.hpp"
#include "marionette/kinematics.hpp"
#include "marionette/motion.hpp"
#include "marionette/roles.hpp"
#include "marionette/setup.hpp"
#include "marionette/solver.hpp"
#include "marionette/task_kind.hpp"
#include "marionette/trajectory_io.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>

namespace marionette {

using nlohmann::json;

namespace {

enum class Scale { Leg, Arm };

struct LinkMap {
    const Model& source;
    const Model& target;
    std::vector<std::pair<int, int>> byRole; // source link → target link
    std::vector<int> hands;                  // source links that are hands

    int operator()(int link) const
    {
        if (link < 0)
            return -1;
        for (const auto& [from, to] : byRole)
            if (from == link)
                return to;
        return target.findLink(source.links[link].name);
    }
};

} // namespace

Result<Project> retargetProject(const Project& source, const Model& sourceModel, const std::shared_ptr<const Model>& targetPointer,
                                const std::string& urdfPath, const std::string& projectPath, RetargetReport* reportOut, double tolerance,
                                const ReuseProgress& progress, const RobotRoles* targetRoles, const MeshPointsReader& readMesh)
{
    const Model& target = *targetPointer;
    RetargetReport report;
    const BodyRoles sr = bodyRoles(sourceModel, source), tr = targetRoles ? bodyRoles(target, *targetRoles) : bodyRoles(target);
    if (!sr.isHumanoid())
        return Error{sourceModel.sourcePath, "", "the source robot has no pair of feet and hands: only humanoids are retargeted"};
    if (!tr.isHumanoid())
        return Error{target.sourcePath, "", "the target robot has no pair of feet and hands: only humanoids are retargeted"};

    // links by role, the roots together
    LinkMap mapLink{sourceModel, target, {}, {sr.leftHand, sr.rightHand}};
    const std::vector<std::pair<int, int>> roles = {{sr.leftFoot, tr.leftFoot}, {sr.rightFoot, tr.rightFoot}, {sr.leftHand, tr.leftHand},
                                                    {sr.rightHand, tr.rightHand}, {sr.head, tr.head},           {sr.trunk, tr.trunk}};
    for (const auto& [from, to] : roles)
        if (from >= 0 && to >= 0)
            mapLink.byRole.emplace_back(from, to);
    if (std::none_of(roles.begin(), roles.end(), [](const auto& r) { return r.first == 0; }))
        mapLink.byRole.emplace_back(0, 0);
    for (const auto& [from, to] : mapLink.byRole)
        report.links.emplace_back(sourceModel.links[from].name, target.links[to].name);

    // proportions at the zero poses
    report.sourceLeg = legLength(sourceModel, sr);
    report.targetLeg = legLength(target, tr);
    report.sourceArm = armReach(sourceModel, sr);
    report.targetArm = armReach(target, tr);
    if (!(report.sourceLeg > 0.0) || !(report.targetLeg > 0.0) || !(report.sourceArm > 0.0) || !(report.targetArm > 0.0))
        return Error{"", "", "a robot's legs or arms have no length at its zero pose"};
    report.legScale = report.targetLeg / report.sourceLeg;
    report.armScale = report.targetArm / report.sourceArm;
    auto scaleOf = [&](const Task& task) {
        const bool hand = std::find(mapLink.hands.begin(), mapLink.hands.end(), task.link) != mapLink.hands.end();
        return hand ? report.armScale : report.legScale;
    };

    // the new project: robot, anchor, contacts, settings
    auto made = newProject(target, urdfPath, projectPath);
    if (!made)
        return made.error();
    Project project = std::move(made.value());
    const int sourceAnchor = sourceModel.findLink(source.anchorLink);
    const int anchor = mapLink(sourceAnchor);
    if (anchor < 0)
        return Error{"", "anchor", "the anchor link '" + source.anchorLink + "' has no counterpart on the target robot"};
    project.anchorLink = target.links[anchor].name;
    project.anchorInWorld = source.anchorInWorld;
    for (const ContactSurface& contact : source.contacts) {
        const int link = mapLink(sourceModel.findLink(contact.link));
        if (link < 0) {
            report.dropped.push_back("contact '" + contact.link + "': no counterpart on the target robot");
            continue;
        }
        ContactSurface mapped{target.links[link].name, {}};
        for (const Eigen::Vector2d& corner : contact.polygon)
            mapped.polygon.push_back(report.legScale * corner); // the sole grows with the leg
        project.contacts.push_back(mapped);
    }
    project.feasibility = source.feasibility;
    project.feasibility.accelerationLimits.clear();
    for (const auto& [joint, limit] : source.feasibility.accelerationLimits) {
        if (target.findDof(joint) >= 0)
            project.feasibility.accelerationLimits[joint] = limit;
        else
            report.dropped.push_back("acceleration limit of joint '" + joint + "': the target robot has no such joint");
    }
    project.exports = source.exports;
    project.editor = source.editor;
    project.editor.erase("selection");
    project.stack.options.maxIterations = source.stack.options.maxIterations;
    project.stack.options.tolerance = source.stack.options.tolerance;
    project.stack.options.timeBudgetMs = source.stack.options.timeBudgetMs;
    if (!source.stack.options.locked.empty() || source.stack.options.jointWeights.size() || source.stack.options.lowerLimits.size())
        report.dropped.push_back("solver locks, joint weights and soft limits: they belong to the source robot's joints");

    // tasks mapped by their links
    const Eigen::VectorXd sourceZero = sourceModel.clamp(Eigen::VectorXd::Zero(sourceModel.dofCount()));
    const Eigen::VectorXd targetZero = target.clamp(Eigen::VectorXd::Zero(target.dofCount()));
    TaskStack& stack = project.stack.stack; // starts with the target's loop closures
    std::vector<const Task*> sourceOf(stack.tasks.size(), nullptr);
    // joints that move the body the same way, and the sign their values carry over with
    const std::vector<JointMatch> joints = matchJoints(sourceModel, sr, target, tr);
    std::map<std::string, double> jointSign; // per mapped joint task, by id
    for (const Task& task : source.stack.stack.tasks) {
        Task mapped = task;
        mapped.base = 0; // joint tasks: no link of the source robot
        mapped.link = -1;
        const TaskKindBehaviour& behaviour = behaviourOf(task.kind);
        switch (behaviour.subject) {
        case TaskSubject::LinkPair:
            report.dropped.push_back("task '" + task.id + "': a loop of the source robot (the target closes its own)");
            continue;
        case TaskSubject::AllJoints: {
            mapped.restPose = targetZero;
            mapped.restWeights.resize(0);
            const bool weighted = task.restWeights.size() == task.restPose.size();
            if (weighted)
                mapped.restWeights = Eigen::VectorXd::Ones(target.dofCount());
            int byName = 0, byPlace = 0, turned = 0;
            for (int d = 0; d < sourceModel.dofCount() && d < task.restPose.size(); ++d)
                if (const JointMatch& match = joints[d]; match.dof >= 0) {
                    mapped.restPose[match.dof] = match.sign * task.restPose[d];
                    if (weighted)
                        mapped.restWeights[match.dof] = task.restWeights[d];
                    ++(match.byName ? byName : byPlace);
                    turned += match.sign < 0.0 ? 1 : 0;
                }
            mapped.restPose = target.clamp(mapped.restPose);
            std::string what = "posture: the target's zero pose";
            if (byName + byPlace > 0) {
                what += " with the source's rest values of " + std::to_string(byName + byPlace) + " joint(s) that move the body the same way (" +
                        std::to_string(byName) + " by name, " + std::to_string(byPlace) + " by limb, axis and place";
                if (turned)
                    what += ", " + std::to_string(turned) + " turning the other way";
                what += ")";
            }
            report.tasks.emplace_back(task.id, what);
            break;
        }
        case TaskSubject::Joint: {
            const std::string joint = sourceModel.joints[sourceModel.dofJoints[task.dof]].name;
            const JointMatch& match = joints[task.dof];
            mapped.dof = match.dof;
            if (mapped.dof < 0) {
                report.dropped.push_back("task '" + task.id + "': no joint of the target robot moves the body as '" + joint + "' does");
                continue;
            }
            jointSign[mapped.id] = match.sign;
            const std::string name = target.joints[target.dofJoints[mapped.dof]].name;
            report.tasks.emplace_back(task.id, "joint " + name + (name != joint ? " (for " + joint + ")" : "") + (match.sign < 0.0 ? ", turning the other way" : ""));
            break;
        }
        case TaskSubject::Link:
        case TaskSubject::CenterOfMass: {
            const bool onLink = behaviour.subject == TaskSubject::Link;
            mapped.base = mapLink(task.base);
            mapped.link = onLink ? mapLink(task.link) : -1;
            if (mapped.base < 0 || (onLink && mapped.link < 0)) {
                const int missing = mapped.base < 0 ? task.base : task.link;
                report.dropped.push_back("task '" + task.id + "': link '" + sourceModel.links[missing].name + "' has no counterpart on the target robot");
                continue;
            }
            mapped.pointInLink = scaleOf(task) * task.pointInLink;
            std::string what = std::string(behaviour.name) + " ";
            if (onLink)
                what += target.links[mapped.link].name + " ";
            const bool hand = std::find(mapLink.hands.begin(), mapLink.hands.end(), task.link) != mapLink.hands.end();
            what += "from " + target.links[mapped.base].name + ", scaled by " + (hand ? "arm reach" : "leg length");
            report.tasks.emplace_back(task.id, what);
            break;
        }
        }
        stack.tasks.push_back(mapped);
        sourceOf.push_back(&task);
    }

    // zero-pose targets of both robots, and the feet's sideways spacing seen from each foot
    const auto sourceRest = targetsAt(sourceModel, source.stack.stack, sourceZero);
    const auto targetRest = targetsAt(target, stack, targetZero);
    KinematicsData sourceData(sourceModel), targetData(target);
    forwardKinematics(sourceModel, sourceData, sourceZero);
    forwardKinematics(target, targetData, targetZero);
    auto spacing = [&](const Task& sourceTask) -> std::pair<double, double> {
        for (const auto& [foot, other] : {std::pair{sr.leftFoot, sr.rightFoot}, std::pair{sr.rightFoot, sr.leftFoot}})
            if (sourceTask.base == foot)
                return {relativeTransform(sourceModel, sourceData, foot, other).translation().y(),
                        relativeTransform(target, targetData, mapLink(foot), mapLink(other)).translation().y()};
        return {0.0, 0.0};
    };

    // A hand's target is carried over from its shoulder (the first link of its arm below what
    // both arms hang from), not from where the hand is at the zero pose: zero poses differ
    // (Wolfgang's forearms point forward, the kid's hang), and a wave overhead must stay overhead.
    // The vector from the shoulder is scaled by arm reach and turned through the left soles'
    // frames, which face forward with z up on every humanoid, whatever the axes of the trunks.
    auto fromShoulder = [&](const Task& sourceTask, const Task& mappedTask, const Eigen::Vector3d& position) -> std::optional<Eigen::Vector3d> {
        const bool hand = sourceTask.link == sr.leftHand || sourceTask.link == sr.rightHand;
        const int sourceShoulder = hand ? shoulderOf(sourceModel, sr, sourceTask.link) : -1;
        const int targetShoulder = hand ? shoulderOf(target, tr, mappedTask.link) : -1;
        if (sourceShoulder < 0 || targetShoulder < 0)
            return std::nullopt;
        const Eigen::Isometry3d sourceBase = relativeTransform(sourceModel, sourceData, sr.leftFoot, sourceTask.base);
        const Eigen::Isometry3d targetBase = relativeTransform(target, targetData, tr.leftFoot, mappedTask.base);
        const Eigen::Vector3d s0 = relativeTransform(sourceModel, sourceData, sourceTask.base, sourceShoulder).translation();
        const Eigen::Vector3d t0 = relativeTransform(target, targetData, mappedTask.base, targetShoulder).translation();
        return t0 + targetBase.linear().transpose() * (report.armScale * (sourceBase.linear() * (position - s0)));
    };

    // a source target carried over to the target robot
    auto carry = [&](const Task& sourceTask, const Task& mappedTask, const TaskTarget& from) {
        const auto s0 = sourceRest.find(sourceTask.id);
        const auto t0 = targetRest.find(mappedTask.id);
        TaskTarget to = t0 != targetRest.end() ? t0->second : targetOf(mappedTask);
        if (s0 == sourceRest.end() || t0 == targetRest.end())
            return to;
        const double scale = scaleOf(sourceTask);
        // each member the kind's target holds, carried as what it is: a turn, a point on a link or
        // the centre of mass, a direction, a joint value
        const TaskKindBehaviour& behaviour = behaviourOf(sourceTask.kind);
        const unsigned parts = behaviour.targetParts;
        if (parts & TargetOrientation) {
            const Eigen::Quaterniond turn = from.orientation * s0->second.orientation.conjugate();
            to.orientation = (turn * t0->second.orientation).normalized();
        }
        if ((parts & TargetPosition) && behaviour.subject == TaskSubject::CenterOfMass) {
            to.position = t0->second.position + scale * (from.position - s0->second.position);
            const auto [sourceSpacing, targetSpacing] = spacing(sourceTask);
            if (std::abs(sourceSpacing) > 1e-3 && std::abs(targetSpacing) > 1e-3) // the same fraction of the way to the other foot
                to.position.y() = t0->second.position.y() + (from.position.y() - s0->second.position.y()) * targetSpacing / sourceSpacing;
        } else if (parts & TargetPosition) {
            if (const auto carried = fromShoulder(sourceTask, mappedTask, from.position))
                to.position = *carried;
            else
                to.position = t0->second.position + scale * (from.position - s0->second.position);
        }
        if (parts & TargetDirection)
            to.direction = Eigen::Quaterniond::FromTwoVectors(s0->second.direction, from.direction) * t0->second.direction;
        if (parts & TargetValue) {
            const auto sign = jointSign.find(mappedTask.id);
            to.value = (sign != jointSign.end() ? sign->second : 1.0) * from.value;
        }
        return to;
    };
    for (std::size_t t = 0; t < stack.tasks.size(); ++t)
        if (sourceOf[t])
            applyTarget(carry(*sourceOf[t], stack.tasks[t], targetOf(*sourceOf[t])), stack.tasks[t]);

    // Link pairs in contact at the rest pose carried over are not checked, as MoveIt's setup leaves
    // out the pairs in contact at a robot's default pose: convex hulls of links that sit against
    // each other overlap there (iCub's thighs and pelvis once its hips bend as the kid's rest pose
    // has them, by 0.5 mm), and every frame of every clip would report them.
    {
        Eigen::VectorXd rest = targetZero;
        for (const Task& task : stack.tasks)
            if (task.kind == TaskKind::Posture && task.restPose.size() == rest.size())
                rest = task.restPose;
        CollisionBuildOptions options;
        options.readMesh = readMesh;
        options.samples = 0;
        std::vector<Warning> warnings;
        if (auto collision = projectCollisionModel(project, target, projectPath, options, warnings)) {
            KinematicsData data(target);
            CollisionData workspace(*collision);
            forwardKinematics(target, data, rest);
            placeShapes(*collision, data, workspace);
            for (const CollisionPair& pair : collision->pairs)
                if (checked(pair.state) && linksInContact(*collision, workspace, pair.first, pair.second)) {
                    const std::string& a = target.links[pair.first].name;
                    const std::string& b = target.links[pair.second].name;
                    project.collision.pairs.push_back({a, b, false});
                    report.restContacts.push_back(a + " / " + b);
                }
        }
    }

    // every key re-solved on the target, from the key before
    Solver solver(targetPointer);
    std::set<std::string> loops;
    for (const Task& task : stack.tasks)
        if (task.kind == TaskKind::LoopClosure)
            loops.insert(task.id);
    // progress counts the keys re-solved, then the segments between them decided (played in task
    // space, or in joint space along the branch followed)
    int totalSteps = 0, done = 0;
    for (const Clip& clip : source.clips)
        totalSteps += std::max(0, 2 * int(clip.keyframes.size()) - 1);
    auto advance = [&] { return !progress || progress(++done, totalSteps); };
    // A key is solved from the key before. Where a target stays out of reach, the solve may have
    // stopped at a local optimum the arm cannot leave (iCub's straight arm on its elbow limit, the
    // bent arm that reaches lying past a turn of the shoulder), so the key is solved again from
    // other seeds, which change only the joints that move the tasks out of reach: the next key's
    // pose (a second pass, backwards), the source's own pose at that key, carried joint by joint,
    // and a few random poses near the rest pose (a fixed random sequence, so that a retarget is
    // reproducible). The pose that is best by the priorities (level by level, the first that
    // differs deciding) is kept. A key within reach keeps the pose solved from the key before,
    // whatever the rest pose would prefer: the limbs stay on one branch.
    std::mt19937 random(20261224);
    auto better = [](const SolveResult& a, const SolveResult& b) {
        std::map<int, double> levelsA, levelsB;
        for (const TaskReport& task : a.tasks)
            levelsA[task.level] += task.residual * task.residual;
        for (const TaskReport& task : b.tasks)
            levelsB[task.level] += task.residual * task.residual;
        for (const auto& [level, value] : levelsA) {
            const double other = levelsB[level];
            if (std::abs(value - other) > 1e-12 + 1e-6 * std::max(value, other))
                return value < other;
        }
        return false;
    };
    // a task whose target a key can miss: not the rest pose, not a loop closure
    auto aimed = [](const Task* task) { return task && task->kind != TaskKind::Posture && task->kind != TaskKind::LoopClosure; };
    auto unmetIn = [&](const TaskStack& keyed, const SolveResult& solved) {
        return std::any_of(solved.tasks.begin(), solved.tasks.end(),
                           [&](const TaskReport& task) { return aimed(keyed.find(task.id)) && task.residual > tolerance; });
    };
    // the joints that move the tasks a solve leaves out of reach: those between each task's base and
    // its link (all of them for the centre of mass); the others keep the pose they were solved to
    auto unmetLimbs = [&](const TaskStack& keyed, const SolveResult& solved) {
        std::vector<bool> limb(target.dofCount(), false);
        for (const TaskReport& report : solved.tasks) {
            const Task* task = keyed.find(report.id);
            if (!aimed(task) || report.residual <= tolerance)
                continue;
            for (int d = 0; d < target.dofCount(); ++d) {
                const int child = target.joints[target.dofJoints[d]].childLink;
                const bool moves = task->link < 0 || target.isAncestorOrSelf(child, task->link) != target.isAncestorOrSelf(child, task->base);
                limb[d] = limb[d] || moves;
            }
        }
        return limb;
    };
    constexpr int kRestarts = 8;
    constexpr int kSegmentProbes = 8; // a task-space segment is tried at 7 times between its keys
    constexpr int kVerifyRounds = 3;
    constexpr double kJumpFactor = 4.0;
    constexpr int kContinuationSteps = 8; // solves from one key to the next, the last at the key
    constexpr double kRestartSpread = 0.6; // rad (or m) about the rest pose, inside the limits
    // how closely a segment played in joint space follows the branch task space would: per joint,
    // as the import keeps a trajectory (rad, m), and the frames per second it is walked at (at least)
    constexpr double kFollowToleranceRad = 0.5 * 3.14159265358979323846 / 180.0;
    constexpr double kFollowToleranceM = 0.0005;
    constexpr double kFollowRate = 60.0;
    constexpr double kFollowSlower = 2.0; // the most a followed branch may slow the clip (check --fix-timing)
    constexpr double kFollowMargin = 0.1; // s about the segment where the keys' limits are checked
    for (const Clip& clip : source.clips) {
        Clip mapped = clip;
        mapped.keyframes.clear();
        TaskStack sourceStack = source.stack.stack;
        std::vector<TaskStack> keyedStacks;
        std::vector<SolveResult> solves;
        TaskStack walk = stack;
        Eigen::VectorXd seed = targetZero;
        for (const Keyframe& key : clip.keyframes) {
            applyKeyframes(clip, key.time, source.stack.stack, sourceStack);
            Keyframe out;
            out.id = key.id;
            out.time = key.time;
            out.interpolation = key.interpolation;
            out.space = key.space;
            out.extra = key.extra;
            std::set<std::string> active(loops.begin(), loops.end());
            TaskStack keyed = stack;
            for (std::size_t t = 0; t < keyed.tasks.size(); ++t) {
                Task& task = keyed.tasks[t];
                if (!sourceOf[t])
                    continue;
                if (key.isActive(task.id))
                    active.insert(task.id);
                if (task.kind == TaskKind::Posture)
                    continue;
                const Task* current = sourceStack.find(task.id);
                out.targets[task.id] = carry(*sourceOf[t], task, targetOf(*current));
                applyTarget(out.targets[task.id], task);
            }
            out.activeTasks.assign(active.begin(), active.end());
            for (Task& task : keyed.tasks)
                task.enabled = active.count(task.id) > 0;
            // continuation: the targets walked from the key before to this one in small steps, each
            // solved from the last, so that the key's pose lies on the branch the frames between
            // the keys follow (one solve from the key before may end on another: the arm raised
            // sideways instead of forwards, and the frames between would switch from one to the other)
            if (!mapped.keyframes.empty()) {
                mapped.keyframes.push_back(out);
                const double before = mapped.keyframes[mapped.keyframes.size() - 2].time;
                for (int step = 1; step < kContinuationSteps; ++step) {
                    applyKeyframes(mapped, before + (key.time - before) * step / kContinuationSteps, stack, walk);
                    if (auto walked = solver.solve(walk, seed, project.stack.options))
                        seed = walked->q;
                }
                mapped.keyframes.pop_back();
            }
            auto solved = solver.solve(keyed, seed, project.stack.options);
            if (!solved)
                return Error{"", "clip '" + clip.id + "', key '" + key.id + "'", solved.error().message()};
            SolveResult best = std::move(solved.value());
            const std::vector<bool> limb = unmetLimbs(keyed, best);
            if (std::find(limb.begin(), limb.end(), true) != limb.end()) {
                // the source's own pose at the key, joint by joint where the joints correspond:
                // the same branch of each limb as the source took (the elbow bent the same way)
                Eigen::VectorXd start = best.q;
                for (int d = 0; d < int(joints.size()) && d < key.q.size(); ++d)
                    if (joints[d].dof >= 0 && limb[joints[d].dof])
                        start[joints[d].dof] = joints[d].sign * key.q[d];
                auto again = solver.solve(keyed, target.clamp(start), project.stack.options);
                if (again && better(*again, best))
                    best = std::move(again.value());
                std::uniform_real_distribution<double> spread(-kRestartSpread, kRestartSpread);
                for (int restart = 0; restart < kRestarts && unmetIn(keyed, best); ++restart) {
                    start = best.q;
                    for (int d = 0; d < start.size(); ++d)
                        if (limb[d])
                            start[d] = targetZero[d] + spread(random);
                    again = solver.solve(keyed, target.clamp(start), project.stack.options);
                    if (again && better(*again, best))
                        best = std::move(again.value());
                }
            }
            seed = best.q;
            keyedStacks.push_back(std::move(keyed));
            solves.push_back(std::move(best));
            mapped.keyframes.push_back(std::move(out));
            ++report.keys;
            if (!advance())
                return Error{"", "", "retargeting cancelled"};
        }
        // backwards: a key still out of reach tries the next key's pose
        for (int k = int(solves.size()) - 2; k >= 0; --k) {
            if (!unmetIn(keyedStacks[k], solves[k]))
                continue;
            const std::vector<bool> limb = unmetLimbs(keyedStacks[k], solves[k]);
            Eigen::VectorXd start = solves[k].q;
            for (int d = 0; d < start.size(); ++d)
                if (limb[d])
                    start[d] = solves[k + 1].q[d];
            auto again = solver.solve(keyedStacks[k], start, project.stack.options);
            if (again && better(*again, solves[k]))
                solves[k] = std::move(again.value());
        }
        for (std::size_t k = 0; k < solves.size(); ++k) {
            Keyframe& out = mapped.keyframes[k];
            const TaskStack& keyed = keyedStacks[k];
            out.q = solves[k].q;
            // the rest pose keyed to the key's pose: between two keys the rest pose is their
            // joint-space blend, so the frames there resolve the redundancy as the keys do (an arm
            // raised overhead stays raised the way both keys raise it, where the one rest pose of
            // the source would have it switch, between two frames, to the other way up)
            for (const Task& task : keyed.tasks)
                if (task.kind == TaskKind::Posture)
                    out.targets[task.id].restPose = out.q;
            // targets out of reach: listed, and moved to where the robot gets
            const auto reached = targetsAt(target, keyed, out.q);
            for (const TaskReport& task : solves[k].tasks) {
                if (!aimed(keyed.find(task.id)) || task.residual <= tolerance)
                    continue;
                report.unmet.push_back({clip.id, out.id, out.time, task.id, task.residual});
                if (const auto found = reached.find(task.id); found != reached.end())
                    out.targets[task.id] = found->second;
            }
        }
        // A segment that cannot play in task space plays in joint space along the path task space
        // would follow if it kept to one branch: the segment's targets walked frame by frame, each
        // solved from the frame before (continuation: forwards from the first key and backwards
        // from the last, joined where the two come closest), and that joint path kept as keys
        // spaced evenly, as few as keep the smooth curve through them within kFollowTolerance of
        // it. Where the path moves faster than the joints can (a limb at the edge of its reach
        // turning about itself, a joint riding its limit), half as many keys, then a quarter, and
        // so on, until the segment plays within the joints' velocity and acceleration limits at
        // most kFollowSlower times slower (what `check --fix-timing` then applies); when none
        // does, the blend of the two keys' poses. The keys added are listed with the segment.
        project.stack.stack = stack;
        ClipEvaluation evaluation;
        const SolveFunction solve = solverFunction(solver);
        Eigen::VectorXd follow = Eigen::VectorXd::Constant(target.dofCount(), kFollowToleranceRad);
        for (int d = 0; d < target.dofCount(); ++d)
            if (target.joints[target.dofJoints[d]].type == JointType::Prismatic)
                follow[d] = kFollowToleranceM;
        std::set<std::string> followed; // the keys that start a segment of a followed branch
        // how much slower a clip's baked frames between two clip times must play to keep within the
        // joints' limits: the worst velocity over its limit, or the square root of the worst
        // acceleration over its limit (0 when within them; infinite for a position limit, a
        // collision or a task, which no timing mends)
        auto severity = [&](const Clip& candidate, double t0, double t1) -> Result<double> {
            auto baked = bakeClip(project, target, candidate, solve, BakeOptions{});
            if (!baked)
                return Error{"", "clip '" + clip.id + "'", baked.error().message()};
            const FeasibilityReport check = checkFeasibility(project, target, baked.value());
            const int last = baked->frameCount() - 1;
            double worst = 0.0;
            for (const Violation& violation : check.violations) {
                if (baked->clipTimes[std::clamp(violation.lastFrame, 0, last)] < t0 || baked->clipTimes[std::clamp(violation.firstFrame, 0, last)] > t1)
                    continue;
                const bool rate = violation.kind == ViolationKind::VelocityLimit || violation.kind == ViolationKind::AccelerationLimit;
                const double ratio = std::abs(violation.worstValue) / violation.limit;
                const double slower = violation.kind == ViolationKind::AccelerationLimit ? std::sqrt(ratio) : ratio;
                worst = std::max(worst, rate && violation.limit > 0.0 ? slower : std::numeric_limits<double>::infinity());
            }
            return worst;
        };
        // whether the curve from key i of `c` to the next swings a joint past its limits (probed
        // `probes` - 1 times)
        auto swingsPastLimits = [&](const Clip& c, std::size_t i, int probes) {
            const double length = c.keyframes[i + 1].time - c.keyframes[i].time;
            for (int j = 1; j < probes; ++j) {
                sampleJointSpace(c, c.keyframes[i].time + length * j / probes, evaluation.q);
                if ((evaluation.q - target.clamp(evaluation.q)).lpNorm<Eigen::Infinity>() > 0.0)
                    return true;
            }
            return false;
        };
        auto followBranch = [&](std::size_t k, JointSpaceSegment& segment) -> std::optional<Error> {
            const Keyframe from = mapped.keyframes[k];
            const Keyframe to = mapped.keyframes[k + 1];
            if (from.interpolation == Interpolation::Step) { // holds the key: no path to follow
                mapped.keyframes[k].space = InterpolationSpace::Joint;
                return std::nullopt;
            }
            const double length = to.time - from.time;
            const int steps = std::max(kSegmentProbes, int(std::ceil(length * std::max(clip.frameRate, kFollowRate))));
            std::vector<double> times(steps + 1);
            Eigen::MatrixXd path(target.dofCount(), steps + 1);
            std::vector<std::map<std::string, TaskTarget>> aimedAt(steps + 1);
            // walked forwards from the first key and backwards from the last, the two joined where
            // they come closest (the same branch, when both keep to it)
            for (int j = 0; j <= steps; ++j) {
                times[j] = j == steps ? to.time : from.time + length * j / steps;
                applyKeyframes(mapped, times[j], stack, walk);
                for (const Task& task : walk.tasks)
                    if (task.kind != TaskKind::Posture && task.kind != TaskKind::LoopClosure)
                        aimedAt[j][task.id] = targetOf(task);
            }
            Eigen::MatrixXd forwards(target.dofCount(), steps + 1), backwards(target.dofCount(), steps + 1);
            forwards.col(0) = from.q;
            backwards.col(steps) = to.q;
            for (int pass = 0; pass < 2; ++pass) {
                Eigen::MatrixXd& walked = pass == 0 ? forwards : backwards;
                for (int i = 1; i <= steps; ++i) {
                    const int j = pass == 0 ? i : steps - i;
                    applyKeyframes(mapped, times[j], stack, walk);
                    auto solved = solver.solve(walk, walked.col(pass == 0 ? j - 1 : j + 1), project.stack.options);
                    if (!solved)
                        return Error{"", "clip '" + clip.id + "' at " + formatFixed(times[j]) + " s", solved.error().message()};
                    walked.col(j) = solved->q;
                }
            }
            int join = steps;
            double gap = std::numeric_limits<double>::infinity();
            for (int j = 1; j <= steps; ++j)
                if (const double g = (forwards.col(j) - backwards.col(j)).lpNorm<Eigen::Infinity>(); g < gap) {
                    gap = g;
                    join = j;
                }
            path.leftCols(join) = forwards.leftCols(join);
            path.rightCols(steps + 1 - join) = backwards.rightCols(steps + 1 - join);
            std::vector<int> kept;
            // the clip with n - 1 keys spaced evenly over the segment
            Clip trial;
            auto place = [&](int n) {
                kept.clear();
                for (int i = 0; i <= n; ++i)
                    kept.push_back(int(std::lround(double(i) * steps / n)));
                trial = mapped;
                Keyframe& first = trial.keyframes[k];
                first.space = InterpolationSpace::Joint;
                first.interpolation = Interpolation::Smooth;
                const std::vector<std::string> active = first.activeTasks;
                for (std::size_t i = 1; i + 1 < kept.size(); ++i) {
                    const int j = kept[i];
                    Keyframe key;
                    key.id = trial.freshKeyframeId();
                    key.time = times[j];
                    key.q = path.col(j);
                    key.targets = aimedAt[j];
                    for (const Task& task : stack.tasks)
                        if (task.kind == TaskKind::Posture)
                            key.targets[task.id].restPose = key.q;
                    key.activeTasks = active;
                    key.interpolation = Interpolation::Smooth;
                    key.space = InterpolationSpace::Joint;
                    trial.putKeyframe(std::move(key));
                }
            };
            auto strays = [&] {
                for (int j = 1; j < steps; ++j) {
                    sampleJointSpace(trial, times[j], evaluation.q);
                    if (((evaluation.q - path.col(j)).array().abs() > follow.array()).any())
                        return true;
                }
                return false;
            };
            int faithful = 1;
            for (; faithful < steps; ++faithful) {
                place(faithful);
                if (!strays())
                    break;
            }
            // a segment between two keys that swings a joint past its limit goes straight instead
            auto straighten = [&] {
                for (std::size_t i = k; i + 1 < kept.size() + k; ++i)
                    if (swingsPastLimits(trial, i, kSegmentProbes))
                        trial.keyframes[i].interpolation = Interpolation::Linear;
            };
            // the most faithful of the curves that play within the joints' limits: keys as many as
            // the tolerance asks for, then half as many, and so on; none when even one breaks them
            // (the blend of the two keys' poses, not the path)
            int chosen = 0;
            for (int n = faithful; n >= 2; n /= 2) {
                if (progress && !progress(done, totalSteps)) // each try bakes the clip: a chance to cancel
                    return Error{"", "", "retargeting cancelled"};
                place(n);
                straighten();
                auto worst = severity(trial, from.time - kFollowMargin, to.time + kFollowMargin);
                if (!worst)
                    return worst.error();
                if (*worst <= kFollowSlower) {
                    chosen = n;
                    break;
                }
            }
            if (chosen == 0) {
                mapped.keyframes[k].space = InterpolationSpace::Joint;
                return std::nullopt;
            }
            for (std::size_t i = 1; i + 1 < kept.size(); ++i)
                segment.viaKeys.push_back(trial.keyframes[k + i].id);
            followed.insert(from.id);
            followed.insert(segment.viaKeys.begin(), segment.viaKeys.end());
            mapped = std::move(trial);
            return std::nullopt;
        };
        // segments whose targets leave the reach between the keys play in joint space
        const double reach = std::max(project.stack.options.tolerance, 1e-9);
        std::vector<std::pair<std::size_t, JointSpaceSegment>> unreached;
        for (std::size_t k = 0; k + 1 < mapped.keyframes.size(); ++k) {
            Keyframe& from = mapped.keyframes[k];
            const Keyframe& to = mapped.keyframes[k + 1];
            if (from.space != InterpolationSpace::Task)
                continue;
            JointSpaceSegment worst{clip.id, from.id, to.id, from.time, to.time, "", 0.0, 0.0, "out of reach", {}};
            for (int j = 1; j < kSegmentProbes; ++j) {
                const double time = from.time + (to.time - from.time) * j / kSegmentProbes;
                if (auto error = evaluateClip(project, target, mapped, time, solve, evaluation))
                    return Error{"", "clip '" + clip.id + "' at " + formatFixed(time) + " s", error->reason};
                if (!evaluation.solve)
                    continue;
                for (const TaskReport& task : evaluation.solve->tasks) {
                    if (aimed(evaluation.stack.find(task.id)) && task.residual > reach && task.residual > worst.value)
                        worst = {clip.id, from.id, to.id, from.time, to.time, task.id, task.residual, time, "out of reach", {}};
                }
            }
            if (!worst.subject.empty())
                unreached.emplace_back(k, worst);
        }
        for (std::size_t k = 0; k + unreached.size() + 1 < mapped.keyframes.size(); ++k)
            if (!advance())
                return Error{"", "", "retargeting cancelled"};
        // last first, so that the keys added leave the indices before them as they are
        for (auto it = unreached.rbegin(); it != unreached.rend(); ++it) {
            if (auto error = followBranch(it->first, it->second))
                return *error;
            if (!advance())
                return Error{"", "", "retargeting cancelled"};
        }
        for (auto& [k, segment] : unreached)
            report.jointSegments.push_back(std::move(segment));
        // a joint-space segment eases through its keys (minimum jerk) where the smooth curve through
        // them would swing a joint past its limits
        auto easeJointSegments = [&] {
            for (std::size_t k = 0; k + 1 < mapped.keyframes.size(); ++k) {
                Keyframe& from = mapped.keyframes[k];
                if (from.space != InterpolationSpace::Joint || from.interpolation != Interpolation::Smooth)
                    continue;
                // on a followed branch, which a joint rides along its limit: straight to the next key
                if (swingsPastLimits(mapped, k, 4 * kSegmentProbes))
                    from.interpolation = followed.count(from.id) ? Interpolation::Linear : Interpolation::MinimumJerk;
            }
        };
        // A task-space segment whose baked frames jump (the closest pose switching between two
        // branches of a limb from one frame to the next: a joint's velocity or acceleration
        // kJumpFactor times its limit, which no slower timing would bring within it) also plays in
        // joint space; the clip is baked again after each round
        for (int round = 0; round < kVerifyRounds; ++round) {
            easeJointSegments();
            auto baked = bakeClip(project, target, mapped, solve, BakeOptions{});
            if (!baked)
                return Error{"", "clip '" + clip.id + "'", baked.error().message()};
            const FeasibilityReport check = checkFeasibility(project, target, baked.value());
            bool switched = false;
            for (const Violation& violation : check.violations) {
                const bool jump = (violation.kind == ViolationKind::VelocityLimit || violation.kind == ViolationKind::AccelerationLimit) &&
                                  std::abs(violation.worstValue) > kJumpFactor * violation.limit;
                if (!jump)
                    continue;
                const double at = baked->clipTimes[std::clamp(violation.worstFrame, 0, baked->frameCount() - 1)];
                for (std::size_t k = 0; k + 1 < mapped.keyframes.size(); ++k) {
                    const Keyframe& from = mapped.keyframes[k];
                    const Keyframe& to = mapped.keyframes[k + 1];
                    if (from.space != InterpolationSpace::Task || at < from.time || at > to.time)
                        continue;
                    JointSpaceSegment segment{clip.id,           from.id, to.id, from.time, to.time, violation.subject, violation.worstValue,
                                              at,                std::string(toString(violation.kind)), {}};
                    if (auto error = followBranch(k, segment))
                        return *error;
                    report.jointSegments.push_back(std::move(segment));
                    switched = true;
                    break;
                }
            }
            if (!switched)
                break;
        }
        easeJointSegments();
        // how much slower the clip must play to keep within the joints' limits (check --fix-timing)
        {
            auto baked = bakeClip(project, target, mapped, solve, BakeOptions{});
            if (!baked)
                return Error{"", "clip '" + clip.id + "'", baked.error().message()};
            const double factor = checkFeasibility(project, target, baked.value()).timingFactor;
            if (factor > 1.0)
                report.slower.emplace_back(clip.id, factor);
        }
        project.clips.push_back(std::move(mapped));
    }
    if (reportOut)
        *reportOut = report;
    return project;
}

std::string retargetReportText(const RetargetReport& report)
{
    std::ostringstream text;
    text << "links:";
    for (const auto& [from, to] : report.links)
        text << " " << from << "->" << to;
    text << "\nscale: legs " << formatFixed(report.legScale) << " (" << formatFixed(report.sourceLeg) << " -> " << formatFixed(report.targetLeg)
         << " m), arms " << formatFixed(report.armScale) << " (" << formatFixed(report.sourceArm) << " -> " << formatFixed(report.targetArm) << " m)\n";
    for (const auto& [id, what] : report.tasks)
        text << "task " << id << ": " << what << "\n";
    for (const std::string& note : report.dropped)
        text << "dropped: " << note << "\n";
    for (const std::string& pair : report.restContacts)
        text << "collision pair " << pair << ": in contact at the rest pose, not checked\n";
    text << "keys re-solved: " << report.keys << ", targets out of reach: " << report.unmet.size()
         << ", segments played in joint space: " << report.jointSegments.size() << "\n";
    for (const UnmetTarget& unmet : report.unmet)
        text << "  clip " << unmet.clip << " key " << unmet.key << " at " << formatFixed(unmet.time) << " s: " << unmet.task << " misses by "
             << formatFixed(unmet.residual) << " (m or rad), kept at the closest reachable pose\n";
    for (const auto& [clip, factor] : report.slower)
        text << "clip " << clip << ": plays within its joints' velocity and acceleration limits " << formatFixed(factor)
             << " times slower (check --fix-timing)\n";
    for (const JointSpaceSegment& segment : report.jointSegments) {
        text << "  clip " << segment.clip << " from key " << segment.fromKey << " to " << segment.toKey << " (" << formatFixed(segment.from) << " s to "
             << formatFixed(segment.to) << " s): ";
        if (segment.why == "out of reach")
            text << segment.subject << " leaves the reach by up to " << formatFixed(segment.value) << " (m or rad) at " << formatFixed(segment.at) << " s";
        else
            text << segment.subject << " jumps between two frames in task space (" << segment.why << ", " << formatFixed(segment.value) << " at "
                 << formatFixed(segment.at) << " s)";
        if (segment.viaKeys.empty())
            text << ", played in joint space between the keys' poses\n";
        else
            text << ", played in joint space along the branch task space follows, through " << segment.viaKeys.size() << " keys added ("
                 << segment.viaKeys.front() << " to " << segment.viaKeys.back() << ")\n";
    }
    return text.str();
}

json retargetReportJson(const RetargetReport& report)
{
    json links = json::object(), tasks = json::object(), unmet = json::array();
    for (const auto& [from, to] : report.links)
        links[from] = to;
    for (const auto& [id, what] : report.tasks)
        tasks[id] = what;
    for (const UnmetTarget& u : report.unmet)
        unmet.push_back({{"clip", u.clip}, {"key", u.key}, {"time_s", u.time}, {"task", u.task}, {"residual", u.residual}});
    json slower = json::object();
    for (const auto& [clip, factor] : report.slower)
        slower[clip] = factor;
    json segments = json::array();
    for (const JointSpaceSegment& g : report.jointSegments)
        segments.push_back({{"clip", g.clip},
                            {"from_key", g.fromKey},
                            {"to_key", g.toKey},
                            {"from_s", g.from},
                            {"to_s", g.to},
                            {"why", g.why},
                            {"subject", g.subject},
                            {"value", g.value},
                            {"at_s", g.at},
                            {"keys_added", g.viaKeys}});
    return {{"links", links},
            {"tasks", tasks},
            {"dropped", report.dropped},
            {"scale", {{"legs", report.legScale}, {"arms", report.armScale}}},
            {"source_leg_m", report.sourceLeg},
            {"target_leg_m", report.targetLeg},
            {"source_arm_m", report.sourceArm},
            {"target_arm_m", report.targetArm},
            {"keys", report.keys},
            {"unmet", unmet},
            {"joint_space_segments", segments},
            {"rest_contacts", report.restContacts},
            {"slower", slower}};
}

} // namespace marionette
