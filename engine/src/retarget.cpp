// Retargeting a project to another robot: links by role, targets as scaled displacements, keys re-solved.

#include "marionette/retarget.hpp"

#include "marionette/kinematics.hpp"
#include "marionette/motion.hpp"
#include "marionette/roles.hpp"
#include "marionette/setup.hpp"
#include "marionette/solver.hpp"
#include "marionette/task_kind.hpp"
#include "marionette/trajectory_io.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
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
                                const ReuseProgress& progress, const RobotRoles* targetRoles)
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
            int copied = 0;
            for (int d = 0; d < sourceModel.dofCount(); ++d)
                if (const int dof = target.findDof(sourceModel.joints[sourceModel.dofJoints[d]].name); dof >= 0) {
                    mapped.restPose[dof] = task.restPose[d];
                    ++copied;
                }
            mapped.restPose = target.clamp(mapped.restPose);
            report.tasks.emplace_back(task.id, "posture: the target's zero pose" +
                                                   (copied ? " with " + std::to_string(copied) + " joint(s) of the same name" : std::string()));
            break;
        }
        case TaskSubject::Joint: {
            const std::string joint = sourceModel.joints[sourceModel.dofJoints[task.dof]].name;
            mapped.dof = target.findDof(joint);
            if (mapped.dof < 0) {
                report.dropped.push_back("task '" + task.id + "': the target robot has no joint '" + joint + "'");
                continue;
            }
            report.tasks.emplace_back(task.id, "joint " + joint);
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
        if (parts & TargetValue)
            to.value = from.value;
        return to;
    };
    for (std::size_t t = 0; t < stack.tasks.size(); ++t)
        if (sourceOf[t])
            applyTarget(carry(*sourceOf[t], stack.tasks[t], targetOf(*sourceOf[t])), stack.tasks[t]);

    // every key re-solved on the target, from the key before
    Solver solver(targetPointer);
    std::set<std::string> loops;
    for (const Task& task : stack.tasks)
        if (task.kind == TaskKind::LoopClosure)
            loops.insert(task.id);
    int totalKeys = 0;
    for (const Clip& clip : source.clips)
        totalKeys += int(clip.keyframes.size());
    for (const Clip& clip : source.clips) {
        Clip mapped = clip;
        mapped.keyframes.clear();
        TaskStack sourceStack = source.stack.stack;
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
            auto solved = solver.solve(keyed, seed, project.stack.options);
            if (!solved)
                return Error{"", "clip '" + clip.id + "', key '" + key.id + "'", solved.error().message()};
            out.q = solved->q;
            seed = solved->q;
            // targets out of reach: listed, and moved to where the robot gets
            const auto reached = targetsAt(target, keyed, solved->q);
            for (const TaskReport& task : solved->tasks) {
                const Task* kept = keyed.find(task.id);
                if (!kept || kept->kind == TaskKind::Posture || kept->kind == TaskKind::LoopClosure || task.residual <= tolerance)
                    continue;
                report.unmet.push_back({clip.id, key.id, key.time, task.id, task.residual});
                if (const auto found = reached.find(task.id); found != reached.end())
                    out.targets[task.id] = found->second;
            }
            mapped.keyframes.push_back(std::move(out));
            ++report.keys;
            if (progress && !progress(report.keys, totalKeys))
                return Error{"", "", "retargeting cancelled"};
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
    text << "keys re-solved: " << report.keys << ", targets out of reach: " << report.unmet.size() << "\n";
    for (const UnmetTarget& unmet : report.unmet)
        text << "  clip " << unmet.clip << " key " << unmet.key << " at " << formatFixed(unmet.time) << " s: " << unmet.task << " misses by "
             << formatFixed(unmet.residual) << " (m or rad), kept at the closest reachable pose\n";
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
    return {{"links", links},
            {"tasks", tasks},
            {"dropped", report.dropped},
            {"scale", {{"legs", report.legScale}, {"arms", report.armScale}}},
            {"source_leg_m", report.sourceLeg},
            {"target_leg_m", report.targetLeg},
            {"source_arm_m", report.sourceArm},
            {"target_arm_m", report.targetArm},
            {"keys", report.keys},
            {"unmet", unmet}};
}

} // namespace marionette
