#pragma once
// The scene description the renderer draws: robots placed in the world, overlays, a camera and
// options. The editor fills one each frame from its document; the CLI and tests fill it by hand.
// It is plain data: building one allocates, drawing one does not change it.
//
// World frame: z up, the ground is z = 0, lengths in metres. Colours are RGBA in [0, 1].

#include "marionette/render/camera.hpp"
#include "marionette/render/robotvisuals.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

namespace marionette::render {

// One robot drawn at one pose: the robot being edited, or a translucent ghost of it.
struct RobotInstance {
    std::shared_ptr<const RobotVisuals> visuals;
    std::vector<Eigen::Isometry3d> linkInWorld; // per link (KinematicsData::linkInWorld)
    Eigen::Vector4f tint = Eigen::Vector4f(1, 1, 1, 1); // multiplies every colour; alpha < 1 = ghost
    int highlightLink = -1;  // selected link, drawn in the selection colour; −1 none
    int hoverLink = -1;      // link under the mouse, drawn lighter; −1 none
    bool showLinkFrames = false; // an RGB triad at every link frame
    bool showJointAxes = false;  // an arrow along every movable joint's axis
    bool pickable = true;        // ghosts usually are not
};

// An end effector's point and, when it has one, its target.
struct EffectorMarker {
    Eigen::Vector3d position = Eigen::Vector3d::Zero(); // effector point, world (m)
    Eigen::Vector4f color = Eigen::Vector4f(1.0f, 0.6f, 0.1f, 1.0f);
    bool hasTarget = false;
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity(); // target pose, world
    bool targetReached = false; // when false a line joins the effector to its target
};

struct Line {
    Eigen::Vector3d from = Eigen::Vector3d::Zero(); // world (m)
    Eigen::Vector3d to = Eigen::Vector3d::Zero();   // world (m)
    Eigen::Vector4f color = Eigen::Vector4f(1, 1, 1, 1);
};

struct Point {
    Eigen::Vector3d position = Eigen::Vector3d::Zero(); // world (m)
    double radius = 0.01;                               // m, drawn as a sphere
    Eigen::Vector4f color = Eigen::Vector4f(1, 1, 1, 1);
};

struct Polygon {
    std::vector<Eigen::Vector3d> vertices;  // world (m), in order around a convex outline
    Eigen::Vector4f fill = Eigen::Vector4f(0.2f, 0.8f, 0.3f, 0.35f);
    Eigen::Vector4f outline = Eigen::Vector4f(0.2f, 0.8f, 0.3f, 1.0f); // alpha 0: no outline
};

// Handles that must stay visible and grabbable wherever the robot is (the viewport's gizmo):
// drawn last, blended, without depth test, in the order given (fills, then lines).
struct OnTopOverlay {
    std::vector<Polygon> polygons;
    std::vector<Line> lines;
};

struct CenterOfMass {
    bool show = false;
    Eigen::Vector3d position = Eigen::Vector3d::Zero(); // world (m); drawn with its ground projection
    bool insideSupport = true;                          // green inside the support polygon, red outside
};

struct Overlays {
    std::vector<EffectorMarker> effectors;
    std::vector<Line> lines;
    std::vector<Point> points;
    std::vector<Polygon> polygons;
    CenterOfMass centerOfMass;
    std::vector<Eigen::Vector3d> supportPolygon; // ground outline (world, m, z ≈ 0), convex order; empty: none
    OnTopOverlay onTop;
};

struct RenderOptions {
    Eigen::Vector4f background = Eigen::Vector4f(0.17f, 0.18f, 0.20f, 1.0f);
    bool showGrid = true;
    double gridSpacing = 0.1;  // m between minor lines
    int gridMajorEvery = 10;   // a major line every N minor ones
    double gridExtent = 5.0;   // m from the origin in x and y
    bool showWorldAxes = true;
    double axisLength = 0.25;  // m, world axes; link frames use a third of it
    Eigen::Vector4f selectionColor = Eigen::Vector4f(1.0f, 0.75f, 0.1f, 1.0f);
    int samples = 4;           // multisampling; clamped to what the context offers, ≤ 1 off
    // fraction of the width and height drawn, in (0, 1]: below 1 the picture is drawn smaller,
    // single-sampled, and stretched to the full size (GL_LINEAR), a cheap preview on a CPU rasteriser
    double resolutionScale = 1.0;
};

struct Scene {
    // opaque ones first or not: ghosts (tint alpha < 1) are drawn after everything opaque, far to
    // near, blended, each showing only its nearest surface, and they leave no depth behind
    std::vector<RobotInstance> robots;
    Overlays overlays;
    Camera camera;
    RenderOptions options;
};

} // namespace marionette::render
