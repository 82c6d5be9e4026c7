// The gizmo's geometry: handles in the world sized in pixels, projected for picking and drawn.
#include "gizmo.hpp"

#include <QLineF>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace marionette::editor {

bool isRing(GizmoHandle h) { return h == GizmoHandle::RingX || h == GizmoHandle::RingY || h == GizmoHandle::RingZ; }

int handleAxis(GizmoHandle h)
{
    switch (h) {
    case GizmoHandle::AxisX: case GizmoHandle::PlaneYZ: case GizmoHandle::RingX: return 0;
    case GizmoHandle::AxisY: case GizmoHandle::PlaneZX: case GizmoHandle::RingY: return 1;
    default: return 2;
    }
}

std::optional<QPointF> ViewGeometry::project(const Eigen::Vector3d& pointInWorld) const
{
    const auto pixel = render::projectToPixel(camera, width, height, pointInWorld);
    if (!pixel)
        return std::nullopt;
    return QPointF(pixel->x(), pixel->y());
}

double ViewGeometry::metresPerPixel(const Eigen::Vector3d& pointInWorld) const
{
    const Eigen::Vector3d eye = camera.eye();
    const Eigen::Vector3d forward = (camera.target - eye).normalized();
    const double depth = (pointInWorld - eye).dot(forward);
    return 2.0 * depth * std::tan(camera.fovY * M_PI / 360.0) / std::max(1, height);
}

render::Ray ViewGeometry::ray(const QPointF& position) const
{
    return render::pixelRay(camera, width, height, Eigen::Vector2d(position.x(), position.y()));
}

std::optional<double> closestOnAxis(const render::Ray& ray, const Eigen::Vector3d& point, const Eigen::Vector3d& axis)
{
    const Eigen::Vector3d w0 = point - ray.origin;
    const double b = axis.dot(ray.direction);
    const double denominator = 1.0 - b * b;
    if (denominator < 1e-9)
        return std::nullopt;
    return (b * ray.direction.dot(w0) - axis.dot(w0)) / denominator;
}

std::optional<Eigen::Vector3d> onPlane(const render::Ray& ray, const Eigen::Vector3d& point, const Eigen::Vector3d& normal)
{
    const double facing = ray.direction.dot(normal);
    if (std::abs(facing) < 1e-9)
        return std::nullopt;
    const double t = (point - ray.origin).dot(normal) / facing;
    if (t < 0.0)
        return std::nullopt;
    return ray.origin + t * ray.direction;
}

namespace {

// the gizmo's sizes in logical pixels, the same on screen at any distance
constexpr double axisFromPixels = 20.0; // arrows start clear of the centre, where the link is grabbed
constexpr double axisToPixels = 95.0;
constexpr double headPixels = 16.0;
constexpr double shaftHalfPixels = 1.6;
constexpr double headHalfPixels = 5.5;
constexpr double planeFromPixels = 28.0;
constexpr double planeToPixels = 44.0;
constexpr double ringPixels = 80.0;
constexpr double ringHalfPixels = 1.6;
constexpr int ringSegments = 64;
constexpr double grabPixels = 7.0;          // how near a handle a press must be
constexpr double shortestAxisPixels = 12.0; // an arrow seen nearly end-on is hidden
constexpr double smallestPlanePixels = 40.0; // a square seen nearly edge-on is hidden (pixels²)

const GizmoHandle translateHandles[] = {GizmoHandle::PlaneYZ, GizmoHandle::PlaneZX, GizmoHandle::PlaneXY,
                                        GizmoHandle::AxisX, GizmoHandle::AxisY, GizmoHandle::AxisZ};
const GizmoHandle rotateHandles[] = {GizmoHandle::RingX, GizmoHandle::RingY, GizmoHandle::RingZ};

std::span<const GizmoHandle> handlesOf(GizmoMode mode)
{
    if (mode == GizmoMode::Translate)
        return translateHandles;
    return rotateHandles;
}

bool isAxis(GizmoHandle h) { return h == GizmoHandle::AxisX || h == GizmoHandle::AxisY || h == GizmoHandle::AxisZ; }
bool isPlane(GizmoHandle h) { return h == GizmoHandle::PlaneYZ || h == GizmoHandle::PlaneZX || h == GizmoHandle::PlaneXY; }


Eigen::Vector3d unitAxis(int axis) { return Eigen::Vector3d::Unit(axis); }

// a plane's two spanning axes and a ring's in-plane basis, right-handed about the normal
Eigen::Vector3d firstInPlane(int normal) { return unitAxis((normal + 1) % 3); }
Eigen::Vector3d secondInPlane(int normal) { return unitAxis((normal + 2) % 3); }

// a handle in the world (m) around the gizmo centre, `scale` metres per pixel: an arrow's two
// ends, a square's four corners in order, or a ring's points round, the first repeated last
std::vector<Eigen::Vector3d> handlePoints(GizmoHandle handle, const Eigen::Vector3d& center, double scale)
{
    const int axis = handleAxis(handle);
    if (isAxis(handle))
        return {center + axisFromPixels * scale * unitAxis(axis), center + axisToPixels * scale * unitAxis(axis)};
    const Eigen::Vector3d u = firstInPlane(axis) * scale, v = secondInPlane(axis) * scale;
    if (isPlane(handle))
        return {center + planeFromPixels * (u + v), center + planeToPixels * u + planeFromPixels * v,
                center + planeToPixels * (u + v), center + planeFromPixels * u + planeToPixels * v};
    std::vector<Eigen::Vector3d> ring;
    for (int k = 0; k <= ringSegments; ++k) {
        const double angle = 2.0 * M_PI * k / ringSegments;
        ring.push_back(center + ringPixels * (std::cos(angle) * u + std::sin(angle) * v));
    }
    return ring;
}

Eigen::Vector4f axisColor(int axis)
{
    const Eigen::Vector4f colors[3] = {{0.93f, 0.24f, 0.27f, 1.0f}, {0.45f, 0.80f, 0.16f, 1.0f}, {0.24f, 0.52f, 0.98f, 1.0f}};
    return colors[axis];
}
const Eigen::Vector4f hoverColor(1.0f, 0.86f, 0.25f, 1.0f);

double distanceToSegment(const QPointF& p, const QPointF& a, const QPointF& b)
{
    const QPointF ab = b - a;
    const double length2 = QPointF::dotProduct(ab, ab);
    const double t = length2 > 0.0 ? std::clamp(QPointF::dotProduct(p - a, ab) / length2, 0.0, 1.0) : 0.0;
    const QPointF nearest = a + t * ab;
    return std::hypot(p.x() - nearest.x(), p.y() - nearest.y());
}

double signedArea(const std::vector<QPointF>& polygon)
{
    double area = 0.0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const QPointF& a = polygon[i];
        const QPointF& b = polygon[(i + 1) % polygon.size()];
        area += a.x() * b.y() - b.x() * a.y();
    }
    return 0.5 * area;
}

bool insideConvex(const QPointF& p, const std::vector<QPointF>& polygon)
{
    const double orientation = signedArea(polygon) > 0.0 ? 1.0 : -1.0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const QPointF& a = polygon[i];
        const QPointF& b = polygon[(i + 1) % polygon.size()];
        const double cross = (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
        if (cross * orientation < 0.0)
            return false;
    }
    return true;
}

// a flat quad or triangle of the gizmo, without outline
render::Polygon gizmoFace(std::vector<Eigen::Vector3d> vertices, const Eigen::Vector4f& color)
{
    render::Polygon face;
    face.vertices = std::move(vertices);
    face.fill = color;
    face.outline = Eigen::Vector4f::Zero();
    return face;
}

} // namespace

// ---- the gizmo ----

Gizmo::Gizmo(const ViewGeometry& view, const Eigen::Vector3d& centerInWorld, GizmoMode mode)
    : m_view(view), m_center(centerInWorld), m_mode(mode), m_scale(view.metresPerPixel(centerInWorld))
{
}

std::vector<QPointF> Gizmo::outline(GizmoHandle handle) const
{
    if (handle == GizmoHandle::None || isRing(handle) != (m_mode == GizmoMode::Rotate))
        return {};
    std::vector<QPointF> outline;
    for (const Eigen::Vector3d& point : handlePoints(handle, m_center, m_scale)) {
        const auto pixel = m_view.project(point);
        if (!pixel)
            return {};
        outline.push_back(*pixel);
    }
    if (isAxis(handle) && std::hypot(outline[1].x() - outline[0].x(), outline[1].y() - outline[0].y()) < shortestAxisPixels)
        return {};
    if (isPlane(handle) && std::abs(signedArea(outline)) < smallestPlanePixels)
        return {};
    return outline;
}

double Gizmo::distance(GizmoHandle handle, const QPointF& position) const
{
    const std::vector<QPointF> points = outline(handle);
    double distance = std::numeric_limits<double>::infinity();
    if (points.empty())
        return distance;
    if (isPlane(handle))
        return insideConvex(position, points) ? 0.0 : distance;
    for (std::size_t k = 0; k + 1 < points.size(); ++k)
        distance = std::min(distance, distanceToSegment(position, points[k], points[k + 1]));
    return distance;
}

GizmoHandle Gizmo::handleAt(const QPointF& position) const
{
    GizmoHandle best = GizmoHandle::None;
    double bestDistance = grabPixels;
    for (GizmoHandle handle : handlesOf(m_mode)) {
        const double d = distance(handle, position);
        if (d < bestDistance || (d == 0.0 && best == GizmoHandle::None)) {
            best = handle;
            bestDistance = d;
        }
    }
    return best;
}

std::optional<QPointF> Gizmo::handlePosition(GizmoHandle handle) const
{
    const std::vector<QPointF> points = outline(handle);
    if (points.empty())
        return std::nullopt;
    std::vector<QPointF> candidates;
    if (isAxis(handle)) {
        for (double t : {0.6, 0.5, 0.7, 0.4, 0.8, 0.3, 0.9})
            candidates.push_back(points[0] + t * (points[1] - points[0]));
    } else if (isPlane(handle)) {
        candidates.push_back((points[0] + points[1] + points[2] + points[3]) / 4.0);
    } else {
        candidates.assign(points.begin(), points.end() - 1);
    }
    // the candidate farthest from every other handle, so that a press there is unambiguous
    std::optional<QPointF> best;
    double bestMargin = -1.0;
    for (const QPointF& candidate : candidates) {
        if (handleAt(candidate) != handle)
            continue;
        double margin = std::numeric_limits<double>::infinity();
        for (GizmoHandle other : handlesOf(m_mode))
            if (other != handle)
                margin = std::min(margin, distance(other, candidate));
        if (margin > bestMargin + 1e-9) {
            best = candidate;
            bestMargin = margin;
        }
    }
    return best;
}

void Gizmo::draw(render::Scene& scene, GizmoHandle lit) const
{
    const Eigen::Vector3d view = (m_center - m_view.camera.eye()).normalized();
    std::vector<render::Polygon>& faces = scene.overlays.onTop.polygons;
    // a band of constant width on screen from a to b
    const auto band = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double halfPixels, const Eigen::Vector4f& color) {
        const Eigen::Vector3d side = (b - a).cross(view);
        if (side.norm() < 1e-12)
            return;
        const Eigen::Vector3d offset = side.normalized() * halfPixels * m_scale;
        faces.push_back(gizmoFace({a - offset, b - offset, b + offset, a + offset}, color));
    };
    for (GizmoHandle handle : handlesOf(m_mode)) {
        // the same visibility as for picking: what is drawn can be grabbed
        if (outline(handle).empty())
            continue;
        const std::vector<Eigen::Vector3d> points = handlePoints(handle, m_center, m_scale);
        const bool highlighted = handle == lit;
        const Eigen::Vector4f color = highlighted ? hoverColor : axisColor(handleAxis(handle));
        const double widen = highlighted ? 1.5 : 1.0;
        if (isPlane(handle)) {
            render::Polygon square;
            square.vertices = points;
            square.outline = color;
            square.fill = color;
            square.fill.w() = highlighted ? 0.75f : 0.4f;
            faces.push_back(std::move(square));
        } else if (isRing(handle)) {
            for (std::size_t k = 0; k + 1 < points.size(); ++k)
                band(points[k], points[k + 1], widen * ringHalfPixels, color);
        } else {
            // shaft, then a head pointing out
            const Eigen::Vector3d direction = (points[1] - points[0]).normalized();
            const Eigen::Vector3d headBase = points[1] - headPixels * m_scale * direction;
            band(points[0], headBase, widen * shaftHalfPixels, color);
            const Eigen::Vector3d side = direction.cross(view).normalized() * headHalfPixels * m_scale;
            faces.push_back(gizmoFace({headBase - side, points[1], headBase + side}, color));
        }
    }
}

// ---- a drag of a handle ----

GizmoGrab GizmoGrab::start(const Gizmo& gizmo, const ViewGeometry& view, GizmoHandle handle, const QPointF& position)
{
    GizmoGrab grab;
    grab.handle = handle;
    grab.center = grab.grab = gizmo.center();
    grab.press = position;
    const render::Ray ray = view.ray(position);
    const Eigen::Vector3d axis = unitAxis(handleAxis(handle));
    if (isAxis(handle)) {
        if (const auto s = closestOnAxis(ray, grab.center, axis))
            grab.grab = grab.center + *s * axis;
    } else if (isPlane(handle)) {
        if (const auto hit = onPlane(ray, grab.center, axis))
            grab.grab = *hit;
    } else {
        const auto hit = onPlane(ray, grab.center, axis);
        // a ring seen nearly edge-on turns by the mouse's travel along it on screen
        grab.edgeOn = !hit || std::abs(ray.direction.dot(axis)) < 0.2;
        if (hit)
            grab.grab = *hit;
        if (grab.edgeOn) {
            const std::vector<QPointF> outline = gizmo.outline(handle);
            std::size_t nearest = 0;
            for (std::size_t k = 0; k + 1 < outline.size(); ++k)
                if (QLineF(position, outline[k]).length() < QLineF(position, outline[nearest]).length())
                    nearest = k;
            const std::size_t next = (nearest + 1) % (outline.size() - 1);
            const QPointF tangent = outline[next] - outline[nearest];
            const double length = std::hypot(tangent.x(), tangent.y());
            grab.tangent = length > 1e-9 ? tangent / length : QPointF(1, 0);
            grab.radiusPixels = ringPixels;
        }
    }
    return grab;
}

std::optional<Eigen::Vector3d> GizmoGrab::translation(const ViewGeometry& view, const QPointF& position) const
{
    const render::Ray ray = view.ray(position);
    const int index = handleAxis(handle);
    const Eigen::Vector3d axis = unitAxis(index);
    Eigen::Vector3d delta = Eigen::Vector3d::Zero();
    if (isAxis(handle)) {
        const auto s = closestOnAxis(ray, center, axis);
        if (!s)
            return std::nullopt;
        delta[index] = *s - (grab - center).dot(axis);
    } else {
        const auto hit = onPlane(ray, center, axis);
        if (!hit)
            return std::nullopt;
        delta = *hit - grab;
        delta[index] = 0.0; // exactly in the plane
    }
    return delta;
}

std::optional<double> GizmoGrab::angle(const ViewGeometry& view, const QPointF& position) const
{
    if (edgeOn)
        return QPointF::dotProduct(position - press, tangent) / radiusPixels;
    // the angle swept about the axis from the grabbed point of the ring's plane
    const Eigen::Vector3d axis = unitAxis(handleAxis(handle));
    const auto hit = onPlane(view.ray(position), center, axis);
    if (!hit)
        return std::nullopt;
    const Eigen::Vector3d from = grab - center;
    const Eigen::Vector3d to = *hit - center;
    return std::atan2(axis.dot(from.cross(to)), from.dot(to));
}

} // namespace marionette::editor
