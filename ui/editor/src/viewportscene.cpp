#include "viewportscene.hpp"

#include "marionette/editor/document.hpp"
#include "marionette/editor/posetool.hpp"
#include "marionette/editor/support.hpp"

#include <marionette/roles.hpp>

#include <cmath>

namespace marionette::editor {

render::Scene buildViewportScene(const SceneParts& parts, const PoseTool& tool)
{
    render::Scene scene;
    scene.camera = tool.camera();
    if (!parts.document || !parts.visuals)
        return scene;
    const Document& document = *parts.document;
    const Model& model = document.model();
    const KinematicsData& kinematics = document.kinematics();

    render::RobotInstance robot;
    robot.visuals = parts.visuals;
    robot.linkInWorld = kinematics.linkInWorld;
    robot.highlightLink = document.selectedLink();
    robot.hoverLink = tool.hoveredLink();
    robot.showJointAxes = parts.options.showJointAxes;
    robot.showLinkFrames = parts.options.showLinkFrames;
    scene.robots.push_back(std::move(robot));
    const std::vector<Ghost>& ghosts = *parts.ghosts;
    const auto& placements = *parts.ghostPlacements;
    for (std::size_t i = 0; i < ghosts.size() && i < placements.size(); ++i) {
        if (placements[i].empty())
            continue;
        render::RobotInstance ghost;
        ghost.visuals = parts.visuals;
        ghost.linkInWorld = placements[i];
        ghost.tint = ghosts[i].tint;
        ghost.pickable = false;
        scene.robots.push_back(std::move(ghost));
    }
    for (const Path& path : *parts.paths) {
        // dots a few pixels across wherever they are
        for (std::size_t k = 0; k < path.points.size(); ++k) {
            if (k > 0)
                scene.overlays.lines.push_back({path.points[k - 1], path.points[k], path.color});
            scene.overlays.points.push_back({path.points[k], 2.5 * std::abs(tool.metresPerPixel(path.points[k])), path.color});
        }
    }

    if (parts.options.showTargets) {
        for (const Task& task : document.stack().tasks) {
            if (!task.enabled || task.link < 0 || task.kind == TaskKind::LoopClosure)
                continue;
            if (task.kind != TaskKind::Position && task.kind != TaskKind::Pose && task.kind != TaskKind::Orientation)
                continue;
            const Eigen::Isometry3d& base = kinematics.linkInWorld[task.base];
            render::EffectorMarker marker;
            marker.position = kinematics.linkInWorld[task.link] * task.pointInLink;
            marker.hasTarget = true;
            marker.target = Eigen::Isometry3d::Identity();
            marker.target.translation() = base * task.targetPosition;
            marker.target.linear() = base.linear() * task.targetOrientation.toRotationMatrix();
            marker.targetReached = (marker.position - marker.target.translation()).norm() < 1e-3 || task.kind == TaskKind::Orientation;
            if (task.id.rfind("pin_", 0) == 0)
                marker.color = Eigen::Vector4f(0.35f, 0.65f, 1.0f, 1.0f); // pins
            if (document.selectedTask() == task.id)
                marker.color = Eigen::Vector4f(1.0f, 0.85f, 0.2f, 1.0f);
            scene.overlays.effectors.push_back(marker);
        }
    }
    if (parts.options.showCenterOfMass && model.totalMass > 0.0) {
        const Eigen::Vector3d com = kinematics.linkInWorld[0] * (kinematics.subtreeMoment[0] / model.totalMass);
        scene.overlays.centerOfMass.show = true;
        scene.overlays.centerOfMass.position = com;
        scene.overlays.supportPolygon = supportPolygon(document);
        scene.overlays.centerOfMass.insideSupport = scene.overlays.supportPolygon.size() < 3 || insideSupport(scene.overlays.supportPolygon, com);
    }
    if (document.avoidsCollisions()) {
        // the closest pair while avoidance holds it, or it comes within the influence distance:
        // a line between its witness points, red once it is at the margin
        const ClosestPair& pair = document.closestPair();
        if (pair.first >= 0 && (pair.constraints > 0 || pair.distance < document.project().collision.influence)) {
            const Eigen::Isometry3d& root = kinematics.linkInWorld[0];
            const Eigen::Vector3d a = root * pair.pointOnFirst, b = root * pair.pointOnSecond;
            const bool atMargin = pair.distance <= document.collisionMargin() + 1e-3;
            const Eigen::Vector4f color = atMargin ? Eigen::Vector4f(0.95f, 0.2f, 0.2f, 1.0f) : Eigen::Vector4f(1.0f, 0.6f, 0.15f, 1.0f);
            scene.overlays.lines.push_back({a, b, color});
            for (const Eigen::Vector3d& point : {a, b})
                scene.overlays.points.push_back({point, 3.5 * std::abs(tool.metresPerPixel(point)), color});
        }
    }
    tool.drawGizmo(scene);
    return scene;
}

std::vector<std::vector<Eigen::Isometry3d>> placeGhosts(const Model& model, const Anchor& anchor, const std::vector<Ghost>& ghosts, int& leftOut)
{
    // forward kinematics then the anchor's placement, as the document places its robot
    std::vector<std::vector<Eigen::Isometry3d>> placements(ghosts.size());
    KinematicsData data(model);
    leftOut = 0;
    for (std::size_t i = 0; i < ghosts.size(); ++i) {
        if (ghosts[i].q.size() != model.dofCount()) {
            ++leftOut;
            continue;
        }
        forwardKinematics(model, data, ghosts[i].q);
        placeInWorld(model, data, anchor);
        placements[i] = data.linkInWorld;
    }
    return placements;
}

double facingAzimuth(const Document& document)
{
    const BodyRoles roles = bodyRoles(document.model(), document.project());
    if (!roles.hasFeet())
        return 0.0;
    const auto& links = document.kinematics().linkInWorld;
    const Eigen::Vector3d across = links[roles.leftFoot].translation() - links[roles.rightFoot].translation();
    const Eigen::Vector3d forward = across.cross(Eigen::Vector3d::UnitZ());
    if (std::hypot(forward.x(), forward.y()) < 1e-6)
        return 0.0;
    const double quarter = 90.0 * std::round(std::atan2(forward.y(), forward.x()) * 180.0 / M_PI / 90.0);
    return quarter <= -180.0 ? quarter + 360.0 : quarter; // in (−180, 180]
}

} // namespace marionette::editor
