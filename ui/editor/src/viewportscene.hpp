#pragma once
// What the viewport draws, built apart from the widget: the document's robot with its targets,
// centre of mass and support polygon, the onion skin's ghosts and paths, and the pose tool's
// gizmo; and where the view starts from.

#include "marionette/editor/viewport.hpp"

#include <marionette/render/robotvisuals.hpp>
#include <marionette/render/scene.hpp>

#include <memory>
#include <vector>

namespace marionette::editor {

class Document;
class PoseTool;

struct SceneParts {
    const Document* document = nullptr;
    std::shared_ptr<const render::RobotVisuals> visuals; // null while the meshes load: an empty scene
    ViewportOptions options;
    const std::vector<Ghost>* ghosts = nullptr;
    const std::vector<std::vector<Eigen::Isometry3d>>* ghostPlacements = nullptr; // linkInWorld per ghost; empty: left out
    const std::vector<Path>* paths = nullptr;
};

// The scene seen through the tool's camera, with its hovered link and its gizmo.
render::Scene buildViewportScene(const SceneParts& parts, const PoseTool& tool);

// Each ghost's link placements in the world, placed by `anchor` as the document places its robot;
// empty for a ghost whose q does not fit the model (counted in `leftOut`).
std::vector<std::vector<Eigen::Isometry3d>> placeGhosts(const Model& model, const Anchor& anchor, const std::vector<Ghost>& ghosts, int& leftOut);

// Where a robot with two feet faces (deg about world +z, to the nearest quarter turn): forward is
// the horizontal direction of (left sole − right sole) × up, which holds whatever axes its URDF
// gives the root or the soles (iCub's root x points backward). 0 without two feet.
double facingAzimuth(const Document& document);

} // namespace marionette::editor
