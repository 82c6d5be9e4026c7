#include "marionette/editor/onionskin.hpp"

#include "marionette/editor/document.hpp"

#include <marionette/evaluate.hpp>
#include <marionette/kinematics.hpp>

#include <algorithm>
#include <cmath>

namespace marionette::editor {

namespace {

// The pose at a clip time: the bake's frame, else the evaluator's seed.
Eigen::VectorXd poseAt(const Document& document, const Clip& clip, const BakedClip* baked, double time, ClipEvaluation& workspace)
{
    time = std::clamp(time, 0.0, clip.duration);
    if (baked && baked->frameCount() > 0)
        return baked->positions.col(std::clamp(int(std::lround(time / baked->speed * baked->rate)), 0, baked->frameCount() - 1));
    // no solver here: a task-space frame answers with its joint-space seed (and says so)
    evaluateClip(document.project(), document.model(), clip, time, {}, workspace);
    return workspace.q.size() == document.model().dofCount() ? workspace.q : document.configuration();
}

} // namespace

std::vector<Ghost> onionSkinGhosts(const Document& document, const Clip& clip, const BakedClip* baked, OnionSkinMode mode, int frames)
{
    std::vector<Ghost> ghosts;
    if (clip.keyframes.empty() || mode == OnionSkinMode::Off)
        return ghosts;
    ClipEvaluation workspace;
    const double now = document.currentTime();
    const Eigen::Vector4f before(0.45f, 0.65f, 1.0f, 0.3f), after(0.5f, 1.0f, 0.55f, 0.3f);
    if (mode == OnionSkinMode::Keys) {
        const Keyframe* previous = nullptr;
        const Keyframe* next = nullptr;
        for (const Keyframe& key : clip.keyframes) {
            if (key.time < now - 1e-9)
                previous = &key;
            else if (key.time > now + 1e-9 && !next)
                next = &key;
        }
        if (previous)
            ghosts.push_back({poseAt(document, clip, baked, previous->time, workspace), before});
        if (next)
            ghosts.push_back({poseAt(document, clip, baked, next->time, workspace), after});
    } else {
        const double step = 1.0 / clip.frameRate;
        for (int k = 1; k <= frames; ++k) {
            const float fade = 0.35f * float(frames - k + 1) / float(frames);
            if (now - k * step >= -1e-9)
                ghosts.push_back({poseAt(document, clip, baked, now - k * step, workspace), Eigen::Vector4f(before.x(), before.y(), before.z(), fade)});
            if (now + k * step <= clip.duration + 1e-9)
                ghosts.push_back({poseAt(document, clip, baked, now + k * step, workspace), Eigen::Vector4f(after.x(), after.y(), after.z(), fade)});
        }
    }
    return ghosts;
}

Path effectorPath(const Document& document, const Clip& clip, const BakedClip* baked, int link)
{
    Path path;
    const Model& model = document.model();
    if (clip.keyframes.empty() || link < 0 || link >= model.linkCount())
        return path;
    // the effector's point: where its position task acts, else the link's origin
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    for (const Task& task : document.stack().tasks)
        if (task.link == link && (task.kind == TaskKind::Position || task.kind == TaskKind::Pose))
            point = task.pointInLink;
    KinematicsData data(model);
    ClipEvaluation workspace;
    const int samples = std::clamp(int(clip.duration * clip.frameRate), 2, 400);
    for (int i = 0; i <= samples; ++i) {
        const Eigen::VectorXd q = poseAt(document, clip, baked, clip.duration * i / samples, workspace);
        if (q.size() != model.dofCount())
            continue;
        forwardKinematics(model, data, q);
        placeInWorld(model, data, document.anchor());
        path.points.push_back(data.linkInWorld[link] * point);
    }
    return path;
}

} // namespace marionette::editor
