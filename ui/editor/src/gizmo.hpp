#pragma once
// The gizmo on the selected link, as geometry of a camera and a view's size: its handles in
// widget pixels (what a press grabs, hidden when seen edge-on), their drawing, and the motion a
// drag of a handle gives. No widget and no document: the pose tool holds the rest.

#include "marionette/editor/posetool.hpp"

#include <marionette/render/camera.hpp>
#include <marionette/render/scene.hpp>

#include <QPointF>

#include <optional>
#include <vector>

namespace marionette::editor {

// A camera looking into a view (logical pixels, top-left origin).
struct ViewGeometry {
    render::Camera camera;
    int width = 1;
    int height = 1;

    std::optional<QPointF> project(const Eigen::Vector3d& pointInWorld) const;
    double metresPerPixel(const Eigen::Vector3d& pointInWorld) const; // in the plane facing the camera
    render::Ray ray(const QPointF& position) const;
};

// s such that point + s·axis (axis unit) is the point of that line nearest the ray; nullopt when
// the line runs along the ray.
std::optional<double> closestOnAxis(const render::Ray& ray, const Eigen::Vector3d& point, const Eigen::Vector3d& axis);
// Where the ray meets the plane through `point` with unit `normal`; nullopt behind or along it.
std::optional<Eigen::Vector3d> onPlane(const render::Ray& ray, const Eigen::Vector3d& point, const Eigen::Vector3d& normal);

bool isRing(GizmoHandle handle);
// The world axis of an arrow or a ring, the normal of a plane: 0, 1, 2 for x, y, z.
int handleAxis(GizmoHandle handle);

class Gizmo {
public:
    Gizmo(const ViewGeometry& view, const Eigen::Vector3d& centerInWorld, GizmoMode mode);

    const Eigen::Vector3d& center() const { return m_center; }
    // A handle in pixels: an arrow's two ends, a square's four corners or a closed ring; empty
    // when it is not offered in this mode or is seen too nearly edge-on to be grabbed.
    std::vector<QPointF> outline(GizmoHandle handle) const;
    // Pixels from an arrow or a ring; 0 inside a square; infinite outside it or when not shown.
    double distance(GizmoHandle handle, const QPointF& position) const;
    // The nearest handle within reach of a press; squares first, so a press inside one takes it.
    GizmoHandle handleAt(const QPointF& position) const;
    // A pixel where a press grabs `handle` unambiguously, farthest from the other handles.
    std::optional<QPointF> handlePosition(GizmoHandle handle) const;
    // Adds the handles to the scene's on-top overlays, `lit` highlighted.
    void draw(render::Scene& scene, GizmoHandle lit) const;

private:
    ViewGeometry m_view;
    Eigen::Vector3d m_center;
    GizmoMode m_mode;
    double m_scale; // m per pixel at the centre
};

// A handle grabbed at a press, and the motion of the mouse since.
struct GizmoGrab {
    GizmoHandle handle = GizmoHandle::None;
    Eigen::Vector3d center = Eigen::Vector3d::Zero(); // world, the gizmo's centre at the press
    Eigen::Vector3d grab = Eigen::Vector3d::Zero();   // world, the grabbed point on the handle's line, plane or ring
    QPointF press;
    bool edgeOn = false;    // a ring seen edge-on turns by the mouse's travel along it on screen
    QPointF tangent;        // that ring's direction on screen at the grab (unit, pixels)
    double radiusPixels = 1.0;

    static GizmoGrab start(const Gizmo& gizmo, const ViewGeometry& view, GizmoHandle handle, const QPointF& position);
    // An arrow or a plane: the world translation (m) from the press to `position`; nullopt when
    // the ray misses the handle's line or plane.
    std::optional<Eigen::Vector3d> translation(const ViewGeometry& view, const QPointF& position) const;
    // A ring: the turn (rad) about its world axis from the press to `position`.
    std::optional<double> angle(const ViewGeometry& view, const QPointF& position) const;
};

} // namespace marionette::editor
