#include "marionette/editor/viewport.hpp"

#include "marionette/editor/document.hpp"
#include "marionette/editor/support.hpp"

#include <marionette/roles.hpp>
#include <marionette/render/offscreen.hpp>
#include <marionette/render/picking.hpp>
#include <marionette/render/qtcontext.hpp>
#include <marionette/render/renderer.hpp>

#include <QKeyEvent>
#include <QLineF>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QOpenGLWidget>
#include <QPainter>
#include <QUndoStack>
#include <QVBoxLayout>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace marionette::editor {

// The hardware path: a QOpenGLWidget filling the viewport, drawing the viewport's scene with a
// renderer made in its own context. Mouse and keys go to the viewport underneath.
// On a CPU rasteriser (Mesa's llvmpipe under Xvfb or without a GPU) previews are drawn at a
// reduced resolution, as the software path's are.
class GlView final : public QOpenGLWidget {
public:
    explicit GlView(Viewport& viewport) : QOpenGLWidget(&viewport), m_viewport(viewport)
    {
        // the renderer multisamples in its own buffer when still; a multisampled widget on top
        // would pay twice, and during a drag the renderer draws single-sampled for speed
        setFormat(render::viewportSurfaceFormat(0));
        setAttribute(Qt::WA_TransparentForMouseEvents);
        setFocusPolicy(Qt::NoFocus);
        // a CPU rasteriser draws when the frame is composed into the window: a preview's cost
        // is known once it is on screen (forcing it earlier with glFinish made the step slower)
        connect(this, &QOpenGLWidget::frameSwapped, this, [this] {
            if (m_adaptive)
                m_viewport.adaptPreviewScale(m_painting.nsecsElapsed() * 1e-6);
        });
    }
    bool cpuRasteriser() const { return m_cpuRasteriser; }
    ~GlView() override
    {
        makeCurrent();
        m_renderer.reset();
        doneCurrent();
    }

protected:
    void initializeGL() override
    {
        m_renderer = std::make_unique<render::Renderer>(render::qtGlLoader(), context());
        if (!m_renderer->ok())
            emit m_viewport.message(QStringLiteral("OpenGL renderer failed: %1").arg(QString::fromStdString(m_renderer->error())));
        const auto* name = reinterpret_cast<const char*>(context()->functions()->glGetString(GL_RENDERER));
        const QByteArray renderer = QByteArray(name ? name : "").toLower();
        m_cpuRasteriser = renderer.contains("llvmpipe") || renderer.contains("softpipe") || renderer.contains("swrast");
    }
    void paintGL() override
    {
        if (!m_renderer || !m_renderer->ok())
            return;
        m_painting.start();
        const qreal ratio = devicePixelRatioF();
        render::Scene frame = m_viewport.scene();
        const bool preview = m_viewport.interactive();
        m_adaptive = preview && m_cpuRasteriser;
        if (preview)
            frame.options.samples = 1;
        frame.options.resolutionScale = m_adaptive ? m_viewport.m_resolutionScale : 1.0;
        m_renderer->render(frame, defaultFramebufferObject(), int(width() * ratio), int(height() * ratio));
        m_viewport.frameDrawn(m_painting.nsecsElapsed() * 1e-6, frame.options.resolutionScale);
        if (m_viewport.m_options.showLinkNames) {
            QPainter painter(this);
            m_viewport.drawOverlayText(painter);
        }
    }

private:
    Viewport& m_viewport;
    std::unique_ptr<render::Renderer> m_renderer;
    bool m_cpuRasteriser = false;
    bool m_adaptive = false;    // the frame being drawn is a preview whose resolution adapts
    QElapsedTimer m_painting;   // since paintGL began
};

namespace {

// Where a robot with two feet faces (deg about world +z, to the nearest quarter turn): forward is
// the horizontal direction of (left sole − right sole) × up, which holds whatever axes its URDF
// gives the root or the soles (iCub's root x points backward). 0 without two feet.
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

} // namespace

namespace {

using GizmoHandle = Viewport::GizmoHandle;

Eigen::Vector3d worldAxis(Viewport::Constraint constraint)
{
    switch (constraint) {
    case Viewport::Constraint::X: return Eigen::Vector3d::UnitX();
    case Viewport::Constraint::Y: return Eigen::Vector3d::UnitY();
    case Viewport::Constraint::Z: return Eigen::Vector3d::UnitZ();
    default: return Eigen::Vector3d::Zero();
    }
}

// s such that point + s·axis (axis unit) is the point of that line nearest the ray; nullopt
// when the line runs along the ray
std::optional<double> closestOnAxis(const render::Ray& ray, const Eigen::Vector3d& point, const Eigen::Vector3d& axis)
{
    const Eigen::Vector3d w0 = point - ray.origin;
    const double b = axis.dot(ray.direction);
    const double denominator = 1.0 - b * b;
    if (denominator < 1e-9)
        return std::nullopt;
    return (b * ray.direction.dot(w0) - axis.dot(w0)) / denominator;
}

// where the ray meets the plane through `point` with unit `normal`; nullopt behind or along it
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

std::span<const GizmoHandle> handlesOf(Viewport::GizmoMode mode)
{
    if (mode == Viewport::GizmoMode::Translate)
        return translateHandles;
    return rotateHandles;
}

bool isAxis(GizmoHandle h) { return h == GizmoHandle::AxisX || h == GizmoHandle::AxisY || h == GizmoHandle::AxisZ; }
bool isPlane(GizmoHandle h) { return h == GizmoHandle::PlaneYZ || h == GizmoHandle::PlaneZX || h == GizmoHandle::PlaneXY; }
bool isRing(GizmoHandle h) { return h == GizmoHandle::RingX || h == GizmoHandle::RingY || h == GizmoHandle::RingZ; }

// 0, 1, 2 for x, y, z: an arrow's or a ring's axis, a plane's normal
int axisIndex(GizmoHandle h)
{
    switch (h) {
    case GizmoHandle::AxisX: case GizmoHandle::PlaneYZ: case GizmoHandle::RingX: return 0;
    case GizmoHandle::AxisY: case GizmoHandle::PlaneZX: case GizmoHandle::RingY: return 1;
    default: return 2;
    }
}

Eigen::Vector3d unitAxis(int axis) { return Eigen::Vector3d::Unit(axis); }

// a plane's two spanning axes and a ring's in-plane basis, right-handed about the normal
Eigen::Vector3d firstInPlane(int normal) { return unitAxis((normal + 1) % 3); }
Eigen::Vector3d secondInPlane(int normal) { return unitAxis((normal + 2) % 3); }

// a handle in the world (m) around the gizmo centre, `scale` metres per pixel: an arrow's two
// ends, a square's four corners in order, or a ring's points round, the first repeated last
std::vector<Eigen::Vector3d> handlePoints(GizmoHandle handle, const Eigen::Vector3d& center, double scale)
{
    const int axis = axisIndex(handle);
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

Viewport::Viewport(QWidget* parent) : QWidget(parent), m_cache(std::make_shared<render::MeshCache>())
{
    setFocusPolicy(Qt::StrongFocus);
    setMouseTracking(true);
    setMinimumSize(320, 240);
    // the right button pans; a right click that does not move opens the menu (mouseReleaseEvent)
    setContextMenuPolicy(Qt::PreventContextMenu);
    if (render::qtCanCreateGlContext()) {
        m_backend = Backend::Hardware;
        m_glView = new GlView(*this);
        auto* layout = new QVBoxLayout(this);
        layout->setContentsMargins(0, 0, 0, 0);
        layout->addWidget(m_glView);
    } else {
        m_backend = Backend::Software;
        setAttribute(Qt::WA_OpaquePaintEvent);
    }
    // a drag whose mouse rests is drawn at full quality, the button still held
    m_settle.setSingleShot(true);
    m_settle.setInterval(settleMs);
    connect(&m_settle, &QTimer::timeout, this, [this] {
        setMoving(false);
        requestRender();
    });
    m_loadPoll.setInterval(30);
    connect(&m_loadPoll, &QTimer::timeout, this, [this] {
        if (!m_loadJob)
            return;
        emit loadProgressChanged(m_loadJob->progress());
        if (m_loadJob->done())
            finishLoadingMeshes();
    });
}

Viewport::~Viewport()
{
    if (m_loadJob)
        m_loadJob->cancel();
}

bool Viewport::cpuRasterised() const
{
    return m_backend == Backend::Software || (m_glView && m_glView->cpuRasteriser());
}

void Viewport::setDocument(Document* document)
{
    if (m_document)
        disconnect(m_document, nullptr, this, nullptr);
    abortDrag();
    m_document = document;
    m_visuals.reset();
    m_hoverLink = -1;
    m_hoverHandle = GizmoHandle::None;
    // ghosts and paths are poses of one robot: another document's do not apply
    m_ghosts.clear();
    m_ghostPlacements.clear();
    m_paths.clear();
    if (m_document) {
        connect(m_document, &Document::configurationChanged, this, &Viewport::requestRender);
        connect(m_document, &Document::configurationChanged, this, [this] {
            // ghosts stand where the anchor does: place them again when it changed
            const Anchor& anchor = m_document->anchor();
            if (!m_ghosts.empty() && (anchor.link != m_ghostAnchor.link || anchor.linkInWorld.matrix() != m_ghostAnchor.linkInWorld.matrix()))
                placeGhosts();
        });
        connect(m_document, &Document::stackChanged, this, &Viewport::requestRender);
        connect(m_document, &Document::selectionChanged, this, &Viewport::requestRender);
        connect(m_document, &QObject::destroyed, this, [this] { m_document = nullptr; m_visuals.reset(); requestRender(); });
        // the view keeps its angle to where the robot faces, whatever way its URDF turns it: a
        // fresh window shows a robot from its front-left
        const double facing = facingAzimuth(*m_document);
        m_camera.azimuth += facing - m_facing;
        m_facing = facing;
        startLoadingMeshes();
    }
    requestRender();
}

// ---- meshes: loaded on worker threads, the visuals built when all are in ----

void Viewport::startLoadingMeshes()
{
    if (m_loadJob)
        m_loadJob->cancel();
    m_loadJob = std::make_unique<render::MeshLoadJob>(m_cache, render::meshFilesOf(m_document->model()));
    emit loadProgressChanged(m_loadJob->progress());
    if (m_loadJob->done())
        finishLoadingMeshes();
    else
        m_loadPoll.start();
}

void Viewport::finishLoadingMeshes()
{
    m_loadPoll.stop();
    m_loadJob.reset();
    if (!m_document)
        return;
    m_visuals = render::buildRobotVisuals(m_document->modelPointer(), *m_cache);
    for (const Warning& warning : m_visuals->warnings)
        emit message(QString::fromStdString(warning.message()));
    frameRobot();
    emit loadProgressChanged(1.0);
    emit meshesReady();
    requestRender();
}

void Viewport::waitForMeshes()
{
    if (m_loadJob) {
        m_loadJob->wait();
        finishLoadingMeshes();
    }
}

double Viewport::loadProgress() const
{
    return m_loadJob ? m_loadJob->progress() : 1.0;
}

// ---- camera ----

void Viewport::setCamera(const render::Camera& camera)
{
    m_camera = camera;
    requestRender();
}

void Viewport::setViewPreset(const QString& name)
{
    if (const auto preset = render::cameraPreset(name.toStdString())) {
        const render::Camera previous = m_camera;
        m_camera = *preset;
        m_camera.azimuth += m_facing; // "front" looks at the robot's front
        m_camera.target = previous.target;
        m_camera.distance = previous.distance;
        requestRender();
    }
}

void Viewport::frameRobot()
{
    if (!m_document || !m_visuals)
        return;
    const Eigen::AlignedBox3d bounds = render::robotBounds(*m_visuals, m_document->kinematics().linkInWorld);
    if (!bounds.isEmpty())
        render::frameBounds(m_camera, bounds, double(std::max(1, width())) / std::max(1, height()));
    requestRender();
}

void Viewport::frameSelection()
{
    if (!m_document || !m_visuals || m_document->selectedLink() < 0) {
        frameRobot();
        return;
    }
    const int link = m_document->selectedLink();
    Eigen::AlignedBox3d bounds;
    const Eigen::AlignedBox3d& local = m_visuals->links[link].bounds;
    const Eigen::Isometry3d& placement = m_document->kinematics().linkInWorld[link];
    if (local.isEmpty()) {
        bounds.extend(placement.translation() - Eigen::Vector3d::Constant(0.05));
        bounds.extend(placement.translation() + Eigen::Vector3d::Constant(0.05));
    } else {
        for (int corner = 0; corner < 8; ++corner)
            bounds.extend(placement * local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)));
    }
    render::frameBounds(m_camera, bounds, double(std::max(1, width())) / std::max(1, height()), 2.0);
    requestRender();
}

void Viewport::setOptions(const ViewportOptions& options)
{
    m_options = options;
    requestRender();
}

// ---- onion skinning ----

void Viewport::setGhosts(std::vector<Ghost> ghosts)
{
    m_ghosts = std::move(ghosts);
    placeGhosts();
    requestRender();
}

void Viewport::placeGhosts()
{
    // forward kinematics then the anchor's placement, as the document places its robot
    m_ghostPlacements.assign(m_ghosts.size(), {});
    if (!m_document)
        return;
    const Model& model = m_document->model();
    m_ghostAnchor = m_document->anchor();
    KinematicsData data(model);
    int leftOut = 0;
    for (std::size_t i = 0; i < m_ghosts.size(); ++i) {
        if (m_ghosts[i].q.size() != model.dofCount()) {
            ++leftOut;
            continue;
        }
        forwardKinematics(model, data, m_ghosts[i].q);
        placeInWorld(model, data, m_ghostAnchor);
        m_ghostPlacements[i] = data.linkInWorld;
    }
    if (leftOut > 0)
        emit message(tr("%n ghost(s) left out: their joint values do not fit %1 (%2 degrees of freedom)", nullptr, leftOut)
                         .arg(QString::fromStdString(model.name)).arg(model.dofCount()));
}

void Viewport::setPaths(std::vector<Path> paths)
{
    m_paths = std::move(paths);
    requestRender();
}

// ---- the scene ----

render::Scene Viewport::scene() const
{
    render::Scene scene;
    scene.camera = m_camera;
    if (!m_document || !m_visuals)
        return scene;
    const Document& document = *m_document;
    const Model& model = document.model();
    const KinematicsData& kinematics = document.kinematics();

    render::RobotInstance robot;
    robot.visuals = m_visuals;
    robot.linkInWorld = kinematics.linkInWorld;
    robot.highlightLink = document.selectedLink();
    robot.hoverLink = m_hoverLink;
    robot.showJointAxes = m_options.showJointAxes;
    robot.showLinkFrames = m_options.showLinkFrames;
    scene.robots.push_back(std::move(robot));
    for (std::size_t i = 0; i < m_ghosts.size() && i < m_ghostPlacements.size(); ++i) {
        if (m_ghostPlacements[i].empty())
            continue;
        render::RobotInstance ghost;
        ghost.visuals = m_visuals;
        ghost.linkInWorld = m_ghostPlacements[i];
        ghost.tint = m_ghosts[i].tint;
        ghost.pickable = false;
        scene.robots.push_back(std::move(ghost));
    }
    for (const Path& path : m_paths) {
        // dots a few pixels across wherever they are
        for (std::size_t k = 0; k < path.points.size(); ++k) {
            if (k > 0)
                scene.overlays.lines.push_back({path.points[k - 1], path.points[k], path.color});
            scene.overlays.points.push_back({path.points[k], 2.5 * std::abs(metresPerPixel(path.points[k])), path.color});
        }
    }

    if (m_options.showTargets) {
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
    if (m_options.showCenterOfMass && model.totalMass > 0.0) {
        const Eigen::Vector3d com = kinematics.linkInWorld[0] * (kinematics.subtreeMoment[0] / model.totalMass);
        scene.overlays.centerOfMass.show = true;
        scene.overlays.centerOfMass.position = com;
        scene.overlays.supportPolygon = supportPolygon(document);
        scene.overlays.centerOfMass.insideSupport = scene.overlays.supportPolygon.size() < 3 || insideSupport(scene.overlays.supportPolygon, com);
    }
    addGizmo(scene);
    return scene;
}

// ---- the gizmo ----

void Viewport::setGizmoMode(GizmoMode mode)
{
    if (mode == m_gizmoMode)
        return;
    m_gizmoMode = mode;
    m_hoverHandle = GizmoHandle::None;
    emit gizmoModeChanged(mode);
    requestRender();
}

const Task* Viewport::gizmoTask() const
{
    // the task Document::grabLink hands a drag of the selected link: a position or pose task
    // on it or on a frame fixed to it, pins excepted
    const Model& model = m_document->model();
    const int link = m_document->selectedLink();
    for (const Task& task : m_document->stack().tasks) {
        if (!task.enabled || task.id.rfind("pin_", 0) == 0 || task.link < 0 || (task.kind != TaskKind::Position && task.kind != TaskKind::Pose))
            continue;
        int carrier = task.link;
        while (carrier != link && carrier > 0 && model.joints[model.links[carrier].parentJoint].type == JointType::Fixed)
            carrier = model.links[carrier].parentLink;
        if (carrier == link)
            return &task;
    }
    return nullptr;
}

std::optional<Eigen::Vector3d> Viewport::gizmoCenter() const
{
    if (!m_document || !m_visuals || !m_options.showGizmo)
        return std::nullopt;
    const int link = m_document->selectedLink();
    if (link < 0)
        return std::nullopt;
    if (const Task* task = gizmoTask())
        return m_document->linkInWorld(task->link) * task->pointInLink;
    return m_document->linkInWorld(link).translation();
}

std::vector<QPointF> Viewport::handleOutline(GizmoHandle handle) const
{
    // the handle projected into widget pixels: an arrow's two ends, a square's four corners or a
    // closed ring; empty when it is not offered in this mode or is seen too nearly edge-on
    const auto center = gizmoCenter();
    if (!center || handle == GizmoHandle::None || isRing(handle) != (m_gizmoMode == GizmoMode::Rotate))
        return {};
    std::vector<QPointF> outline;
    for (const Eigen::Vector3d& point : handlePoints(handle, *center, metresPerPixel(*center))) {
        const auto pixel = project(point);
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

double Viewport::handleDistance(GizmoHandle handle, const QPointF& position) const
{
    // pixels from a line or ring; 0 inside a square, infinite outside it or when not shown
    const std::vector<QPointF> outline = handleOutline(handle);
    double distance = std::numeric_limits<double>::infinity();
    if (outline.empty())
        return distance;
    if (isPlane(handle))
        return insideConvex(position, outline) ? 0.0 : distance;
    for (std::size_t k = 0; k + 1 < outline.size(); ++k)
        distance = std::min(distance, distanceToSegment(position, outline[k], outline[k + 1]));
    return distance;
}

Viewport::GizmoHandle Viewport::handleAt(const QPointF& position) const
{
    // the nearest handle within reach; squares come first, so a press inside one takes it
    GizmoHandle best = GizmoHandle::None;
    double bestDistance = grabPixels;
    for (GizmoHandle handle : handlesOf(m_gizmoMode)) {
        const double distance = handleDistance(handle, position);
        if (distance < bestDistance || (distance == 0.0 && best == GizmoHandle::None)) {
            best = handle;
            bestDistance = distance;
        }
    }
    return best;
}

std::optional<QPointF> Viewport::handlePosition(GizmoHandle handle) const
{
    const std::vector<QPointF> outline = handleOutline(handle);
    if (outline.empty())
        return std::nullopt;
    std::vector<QPointF> candidates;
    if (isAxis(handle)) {
        for (double t : {0.6, 0.5, 0.7, 0.4, 0.8, 0.3, 0.9})
            candidates.push_back(outline[0] + t * (outline[1] - outline[0]));
    } else if (isPlane(handle)) {
        candidates.push_back((outline[0] + outline[1] + outline[2] + outline[3]) / 4.0);
    } else {
        candidates.assign(outline.begin(), outline.end() - 1);
    }
    // the candidate farthest from every other handle, so that a press there is unambiguous
    std::optional<QPointF> best;
    double bestMargin = -1.0;
    for (const QPointF& candidate : candidates) {
        if (handleAt(candidate) != handle)
            continue;
        double margin = std::numeric_limits<double>::infinity();
        for (GizmoHandle other : handlesOf(m_gizmoMode)) {
            if (other != handle)
                margin = std::min(margin, handleDistance(other, candidate));
        }
        if (margin > bestMargin + 1e-9) {
            best = candidate;
            bestMargin = margin;
        }
    }
    return best;
}

void Viewport::addGizmo(render::Scene& scene) const
{
    const auto center = gizmoCenter();
    if (!center)
        return;
    const double scale = metresPerPixel(*center);
    const Eigen::Vector3d view = (*center - m_camera.eye()).normalized();
    const GizmoHandle lit = m_dragHandle != GizmoHandle::None ? m_dragHandle : m_hoverHandle;
    std::vector<render::Polygon>& faces = scene.overlays.onTop.polygons;
    // a band of constant width on screen from a to b
    const auto band = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double halfPixels, const Eigen::Vector4f& color) {
        const Eigen::Vector3d side = (b - a).cross(view);
        if (side.norm() < 1e-12)
            return;
        const Eigen::Vector3d offset = side.normalized() * halfPixels * scale;
        faces.push_back(gizmoFace({a - offset, b - offset, b + offset, a + offset}, color));
    };
    for (GizmoHandle handle : handlesOf(m_gizmoMode)) {
        // the same visibility as for picking: what is drawn can be grabbed
        if (handleOutline(handle).empty())
            continue;
        const std::vector<Eigen::Vector3d> points = handlePoints(handle, *center, scale);
        const bool highlighted = handle == lit;
        const Eigen::Vector4f color = highlighted ? hoverColor : axisColor(axisIndex(handle));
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
            const Eigen::Vector3d headBase = points[1] - headPixels * scale * direction;
            band(points[0], headBase, widen * shaftHalfPixels, color);
            const Eigen::Vector3d side = direction.cross(view).normalized() * headHalfPixels * scale;
            faces.push_back(gizmoFace({headBase - side, points[1], headBase + side}, color));
        }
    }
}

void Viewport::startGizmoDrag(GizmoHandle handle, const QPointF& position)
{
    Document& document = *m_document;
    const Eigen::Vector3d center = *gizmoCenter();
    // the link's task, or a temporary one at the link origin (where the gizmo then sits)
    m_dragTask = document.beginDrag(document.selectedLink(), Eigen::Vector3d::Zero());
    const Task* task = document.stack().find(m_dragTask);
    if (!task) {
        m_dragTask.clear();
        return;
    }
    const Eigen::Isometry3d& base = document.linkInWorld(task->base);
    m_dragStartTarget = base * task->targetPosition;
    m_dragStartOrientation = task->kind == TaskKind::Pose ? Eigen::Quaterniond(base.linear() * task->targetOrientation.toRotationMatrix())
                                                          : Eigen::Quaterniond(document.linkInWorld(task->link).linear());
    m_gizmoStartCenter = center;
    m_gizmoGrab = center;
    m_gizmoEdgeOn = false;
    const render::Ray ray = render::pixelRay(m_camera, width(), height(), Eigen::Vector2d(position.x(), position.y()));
    const Eigen::Vector3d axis = unitAxis(axisIndex(handle));
    if (isAxis(handle)) {
        if (const auto s = closestOnAxis(ray, center, axis))
            m_gizmoGrab = center + *s * axis;
    } else if (isPlane(handle)) {
        if (const auto hit = onPlane(ray, center, axis))
            m_gizmoGrab = *hit;
    } else {
        const auto hit = onPlane(ray, center, axis);
        // a ring seen nearly edge-on turns by the mouse's travel along it on screen
        m_gizmoEdgeOn = !hit || std::abs(ray.direction.dot(axis)) < 0.2;
        if (hit)
            m_gizmoGrab = *hit;
        if (m_gizmoEdgeOn) {
            const std::vector<QPointF> outline = handleOutline(handle);
            std::size_t nearest = 0;
            for (std::size_t k = 0; k + 1 < outline.size(); ++k) {
                if (QLineF(position, outline[k]).length() < QLineF(position, outline[nearest]).length())
                    nearest = k;
            }
            const std::size_t next = (nearest + 1) % (outline.size() - 1);
            QPointF tangent = outline[next] - outline[nearest];
            const double length = std::hypot(tangent.x(), tangent.y());
            m_gizmoTangent = length > 1e-9 ? tangent / length : QPointF(1, 0);
            m_gizmoRadiusPixels = ringPixels;
        }
    }
    m_dragHandle = handle;
    m_hoverHandle = handle;
    document.selectTask(m_dragTask);
    m_state = ToolState::Dragging;
    requestRender();
}

void Viewport::dragGizmo(const QPointF& position)
{
    const Task* task = m_document->stack().find(m_dragTask);
    if (!task)
        return;
    const render::Ray ray = render::pixelRay(m_camera, width(), height(), Eigen::Vector2d(position.x(), position.y()));
    const int index = axisIndex(m_dragHandle);
    const Eigen::Vector3d axis = unitAxis(index);
    const Eigen::Isometry3d& base = m_document->linkInWorld(task->base);
    if (isRing(m_dragHandle)) {
        double angle = 0.0;
        if (m_gizmoEdgeOn) {
            angle = QPointF::dotProduct(position - m_pressPosition, m_gizmoTangent) / m_gizmoRadiusPixels;
        } else {
            // the angle swept about the axis from the grabbed point of the ring's plane
            const auto hit = onPlane(ray, m_gizmoStartCenter, axis);
            if (!hit)
                return;
            const Eigen::Vector3d from = m_gizmoGrab - m_gizmoStartCenter;
            const Eigen::Vector3d to = *hit - m_gizmoStartCenter;
            angle = std::atan2(axis.dot(from.cross(to)), from.dot(to));
        }
        const Eigen::Quaterniond turned = Eigen::AngleAxisd(angle, axis) * m_dragStartOrientation;
        m_document->dragOrientation(Eigen::Quaterniond(base.linear().transpose() * turned.toRotationMatrix()));
        return;
    }
    Eigen::Vector3d delta = Eigen::Vector3d::Zero();
    if (isAxis(m_dragHandle)) {
        const auto s = closestOnAxis(ray, m_gizmoStartCenter, axis);
        if (!s)
            return;
        delta[index] = *s - (m_gizmoGrab - m_gizmoStartCenter).dot(axis);
    } else {
        const auto hit = onPlane(ray, m_gizmoStartCenter, axis);
        if (!hit)
            return;
        delta = *hit - m_gizmoGrab;
        delta[index] = 0.0; // exactly in the plane
    }
    const Eigen::Vector3d targetInBase = base.inverse(Eigen::Isometry) * (m_dragStartTarget + delta);
    m_document->dragTo(targetInBase);
}

std::optional<QPointF> Viewport::project(const Eigen::Vector3d& pointInWorld) const
{
    const auto pixel = render::projectToPixel(m_camera, width(), height(), pointInWorld);
    if (!pixel)
        return std::nullopt;
    return QPointF(pixel->x(), pixel->y());
}

double Viewport::metresPerPixel(const Eigen::Vector3d& pointInWorld) const
{
    const Eigen::Vector3d eye = m_camera.eye();
    const Eigen::Vector3d forward = (m_camera.target - eye).normalized();
    const double depth = (pointInWorld - eye).dot(forward);
    return 2.0 * depth * std::tan(m_camera.fovY * M_PI / 360.0) / std::max(1, height());
}

QImage Viewport::grabFrame(bool interactive)
{
    if (!m_software)
        m_software = std::make_unique<render::OffscreenRenderer>();
    if (!m_software->ok())
        return {};
    render::Scene frame = scene();
    if (interactive)
        frame.options.samples = 1;
    QImage image = m_software->render(frame, std::max(1, width()), std::max(1, height()));
    if (m_options.showLinkNames) {
        QPainter painter(&image);
        drawOverlayText(painter);
    }
    return image;
}

void Viewport::requestRender()
{
    m_frameDirty = true;
    if (m_glView)
        m_glView->update();
    else
        update();
}

void Viewport::drawOverlayText(QPainter& painter) const
{
    if (!m_document || !m_options.showLinkNames)
        return;
    painter.setRenderHint(QPainter::TextAntialiasing);
    painter.setPen(QColor(235, 235, 235));
    const Model& model = m_document->model();
    for (int link = 0; link < model.linkCount(); ++link) {
        if (const auto pixel = project(m_document->kinematics().linkInWorld[link].translation()))
            painter.drawText(*pixel + QPointF(4, -4), QString::fromStdString(model.links[link].name));
    }
}

void Viewport::paintEvent(QPaintEvent*)
{
    if (m_glView)
        return;
    QPainter painter(this);
    if (!m_software)
        m_software = std::make_unique<render::OffscreenRenderer>();
    if (!m_software->ok()) {
        painter.fillRect(rect(), QColor(43, 46, 51));
        painter.setPen(Qt::white);
        painter.drawText(rect(), Qt::AlignCenter, tr("No renderer: %1").arg(QString::fromStdString(m_software->error())));
        return;
    }
    if (m_frameDirty || m_frame.isNull()) {
        // while dragging, trade resolution for fluid frames when the software path is slow
        const bool preview = interactive();
        const double scale = preview ? m_resolutionScale : 1.0;
        const int w = std::max(1, int(width() * scale));
        const int h = std::max(1, int(height() * scale));
        QElapsedTimer timer;
        timer.start();
        render::Scene frame = scene();
        // llvmpipe's multisampling costs about three frames' time: full quality when still only
        if (preview)
            frame.options.samples = 1;
        m_frame = m_software->render(frame, w, h);
        frameDrawn(timer.nsecsElapsed() * 1e-6, scale);
        if (preview)
            adaptPreviewScale(m_lastFrameMs);
        m_frameDirty = false;
    }
    painter.setRenderHint(QPainter::SmoothPixmapTransform);
    painter.drawImage(rect(), m_frame);
    drawOverlayText(painter);
}

void Viewport::frameDrawn(double frameMs, double scale)
{
    m_lastFrameMs = frameMs;
    m_lastFrameScale = scale;
}

void Viewport::adaptPreviewScale(double frameMs)
{
    // three levels (each change of size reallocates the renderer's buffers), each with its
    // frames' time as measured there; a frame's fixed costs (with OpenGL the window's
    // composition and the swap) do not shrink with the resolution, so a lower one is kept only
    // while it is measured to pay
    constexpr double levels[] = {1.0, 0.75, 0.5};
    constexpr std::size_t lowest = std::size(levels) - 1;
    std::size_t level = 0;
    while (level < lowest && levels[level] > m_resolutionScale + 1e-9)
        ++level;
    double& measured = m_previewLevelMs[level];
    measured = measured > 0.0 ? 0.7 * measured + 0.3 * frameMs : frameMs;
    const double below = level < lowest ? m_previewLevelMs[level + 1] : 0.0;
    const double above = level > 0 ? m_previewLevelMs[level - 1] : 0.0;
    if (measured > m_previewBudgetMs && level < lowest && (below == 0.0 || below < 0.85 * measured))
        ++level; // over budget, and the next level down is untried or measured cheaper
    else if (level > 0 && (measured < 0.6 * m_previewBudgetMs || above < 1.15 * measured))
        --level; // comfortably within budget, or the resolution given up bought little
    m_resolutionScale = levels[level];
}

void Viewport::setMoving(bool moving)
{
    if (moving == m_moving)
        return;
    m_moving = moving;
    emit mouseMotionChanged(moving);
}

void Viewport::stopPreview()
{
    m_settle.stop();
    setMoving(false);
}

void Viewport::setInteractive(bool on)
{
    if (on == m_interactive)
        return;
    m_interactive = on;
    requestRender(); // back to full quality when it ends
}

void Viewport::resizeEvent(QResizeEvent* event)
{
    QWidget::resizeEvent(event);
    m_previewLevelMs.fill(0.0); // another size, other costs
    requestRender();
}

// ---- the tool ----

std::optional<render::PickResult> Viewport::pickAt(const QPointF& position) const
{
    if (!m_document || !m_visuals)
        return std::nullopt;
    return render::pickPixel(scene(), width(), height(), Eigen::Vector2d(position.x(), position.y()));
}

Eigen::Vector3d Viewport::pointOnDragPlane(const QPointF& position) const
{
    // the plane through the grabbed point facing the camera (horizontal when constrained so)
    const render::Ray ray = render::pixelRay(m_camera, width(), height(), Eigen::Vector2d(position.x(), position.y()));
    Eigen::Vector3d normal = (m_camera.eye() - m_camera.target).normalized();
    if (m_constraint == Constraint::Horizontal)
        normal = Eigen::Vector3d::UnitZ();
    const double facing = ray.direction.dot(normal);
    if (std::abs(facing) < 1e-9)
        return m_dragPlanePoint;
    const double t = (m_dragPlanePoint - ray.origin).dot(normal) / facing;
    return ray.origin + t * ray.direction;
}

void Viewport::mousePressEvent(QMouseEvent* event)
{
    setFocus(Qt::MouseFocusReason);
    m_pressPosition = m_lastPosition = event->position();
    m_pressCamera = m_camera;
    if (m_state != ToolState::Idle)
        return;
    const bool orbitModifier = event->modifiers() & Qt::AltModifier;
    if (event->button() == Qt::LeftButton && !orbitModifier && m_document) {
        if (const GizmoHandle handle = handleAt(event->position()); handle != GizmoHandle::None) {
            startGizmoDrag(handle, event->position());
            if (m_state == ToolState::Dragging)
                return;
        }
        if (const auto hit = pickAt(event->position())) {
            Document& document = *m_document;
            document.selectLink(hit->link);
            const Eigen::Vector3d pointInLink = document.linkInWorld(hit->link).inverse(Eigen::Isometry) * hit->pointInWorld;
            // a drag session: one undo entry when it ends, none for a click
            m_dragTask = document.beginDrag(hit->link, pointInLink);
            const Task* task = document.stack().find(m_dragTask);
            m_dragPlanePoint = hit->pointInWorld;
            m_dragStartTarget = task ? document.linkInWorld(task->base) * task->targetPosition : hit->pointInWorld;
            m_rotating = m_rotateKey && task;
            if (m_rotating) {
                const Eigen::Isometry3d& base = document.linkInWorld(task->base);
                m_dragStartOrientation = task->kind == TaskKind::Pose ? Eigen::Quaterniond(base.linear() * task->targetOrientation.toRotationMatrix())
                                                                      : Eigen::Quaterniond(document.linkInWorld(task->link).linear());
                const auto center = project(document.linkInWorld(task->link) * task->pointInLink);
                m_rotateCenter = center ? *center : event->position();
            }
            document.selectTask(m_dragTask);
            m_state = ToolState::Dragging;
            return;
        }
    }
    if (event->button() == Qt::MiddleButton || event->button() == Qt::RightButton || (event->modifiers() & Qt::ShiftModifier))
        m_state = ToolState::Panning;
    else
        m_state = ToolState::Orbiting;
}

void Viewport::mouseMoveEvent(QMouseEvent* event)
{
    const QPointF position = event->position();
    if (m_state != ToolState::Idle) {
        // previews while the mouse moves; the full-quality frame when it rests
        m_settle.start();
        setMoving(true);
    }
    switch (m_state) {
    case ToolState::Idle: {
        const GizmoHandle handle = handleAt(position);
        if (handle != m_hoverHandle) {
            m_hoverHandle = handle;
            requestRender();
        }
        // over a handle the handle is what a press takes, not the link behind it
        const auto hit = handle == GizmoHandle::None ? pickAt(position) : std::nullopt;
        const int link = hit ? hit->link : -1;
        if (link != m_hoverLink) {
            m_hoverLink = link;
            emit hoveredLinkChanged(link);
            requestRender();
        }
        break;
    }
    case ToolState::Dragging: {
        if (!m_document)
            break;
        if (m_dragHandle != GizmoHandle::None) {
            dragGizmo(position);
            break;
        }
        Eigen::Vector3d delta = pointOnDragPlane(position) - m_dragPlanePoint;
        const Eigen::Vector3d axis = worldAxis(m_constraint);
        if (!axis.isZero()) {
            // along one world axis: the closest point of the axis line to the mouse ray
            const render::Ray ray = render::pixelRay(m_camera, width(), height(), Eigen::Vector2d(position.x(), position.y()));
            delta = closestOnAxis(ray, m_dragPlanePoint, axis).value_or(0.0) * axis;
        }
        const Task* task = m_document->stack().find(m_dragTask);
        if (!task)
            break;
        if (m_rotating) {
            // the angle swept around the effector on screen turns the link about the view axis
            // (or the held world axis); counter-clockwise on screen is positive
            const QPointF from = m_pressPosition - m_rotateCenter;
            const QPointF to = position - m_rotateCenter;
            // grabbed on the effector itself there is no sweep to read: half a degree per pixel
            // to the right turns clockwise
            const bool sweep = std::hypot(from.x(), from.y()) > 20.0;
            const double angle = sweep ? std::atan2(-to.y(), to.x()) - std::atan2(-from.y(), from.x())
                                       : -(position.x() - m_pressPosition.x()) * M_PI / 360.0;
            Eigen::Vector3d turnAxis = worldAxis(m_constraint);
            if (turnAxis.isZero())
                turnAxis = (m_camera.eye() - m_camera.target).normalized();
            const Eigen::Quaterniond turned = Eigen::AngleAxisd(angle, turnAxis) * m_dragStartOrientation;
            const Eigen::Isometry3d& base = m_document->linkInWorld(task->base);
            m_document->dragOrientation(Eigen::Quaterniond(base.linear().transpose() * turned.toRotationMatrix()));
            break;
        }
        const Eigen::Vector3d targetInWorld = m_dragStartTarget + delta;
        const Eigen::Vector3d targetInBase = m_document->linkInWorld(task->base).inverse(Eigen::Isometry) * targetInWorld;
        m_document->dragTo(targetInBase);
        break;
    }
    case ToolState::Orbiting: {
        const QPointF delta = position - m_pressPosition;
        m_camera.azimuth = m_pressCamera.azimuth - 0.4 * delta.x();
        m_camera.elevation = std::clamp(m_pressCamera.elevation + 0.4 * delta.y(), -89.0, 89.0);
        requestRender();
        break;
    }
    case ToolState::Panning: {
        const QPointF delta = position - m_lastPosition;
        const double scale = metresPerPixel(m_camera.target);
        const Eigen::Vector3d forward = (m_camera.target - m_camera.eye()).normalized();
        const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
        const Eigen::Vector3d up = right.cross(forward);
        m_camera.target += scale * (-delta.x() * right + delta.y() * up);
        requestRender();
        break;
    }
    }
    m_lastPosition = position;
}

void Viewport::mouseReleaseEvent(QMouseEvent* event)
{
    const bool click = (event->position() - m_pressPosition).manhattanLength() < 4;
    stopPreview();
    if (m_state == ToolState::Panning && event->button() == Qt::RightButton && click) {
        m_camera = m_pressCamera;
        const auto hit = pickAt(event->position());
        m_state = ToolState::Idle;
        emit contextMenuRequested(mapToGlobal(event->position().toPoint()), hit ? hit->link : -1);
        return;
    }
    if (m_state == ToolState::Dragging && m_document)
        m_document->commitDrag();
    m_state = ToolState::Idle;
    m_rotating = false;
    m_dragTask.clear();
    m_dragHandle = GizmoHandle::None;
    m_hoverHandle = handleAt(event->position());
    requestRender();
}

void Viewport::abortDrag()
{
    if (m_state == ToolState::Dragging && m_document)
        m_document->cancelDrag(); // the session restores everything; it pushed nothing
    stopPreview();
    m_state = ToolState::Idle;
    m_dragTask.clear();
    m_dragHandle = GizmoHandle::None;
    m_hoverHandle = GizmoHandle::None;
}

void Viewport::wheelEvent(QWheelEvent* event)
{
    const double steps = event->angleDelta().y() / 120.0;
    m_camera.distance = std::clamp(m_camera.distance * std::pow(0.85, steps), 0.05, 200.0);
    requestRender();
}

void Viewport::keyPressEvent(QKeyEvent* event)
{
    switch (event->key()) {
    case Qt::Key_Escape:
        if (m_state == ToolState::Dragging)
            abortDrag();
        else if (m_state != ToolState::Idle)
            m_camera = m_pressCamera, m_state = ToolState::Idle;
        requestRender();
        return;
    case Qt::Key_X: m_constraint = Constraint::X; return;
    case Qt::Key_Y: m_constraint = Constraint::Y; return;
    case Qt::Key_Z: m_constraint = Constraint::Z; return;
    case Qt::Key_H: m_constraint = Constraint::Horizontal; return;
    case Qt::Key_R: m_rotateKey = true; return;
    case Qt::Key_W: setGizmoMode(GizmoMode::Translate); return;
    case Qt::Key_E: setGizmoMode(GizmoMode::Rotate); return;
    case Qt::Key_Left: m_camera.azimuth += 10.0; break;
    case Qt::Key_Right: m_camera.azimuth -= 10.0; break;
    case Qt::Key_Up: m_camera.elevation = std::min(89.0, m_camera.elevation + 10.0); break;
    case Qt::Key_Down: m_camera.elevation = std::max(-89.0, m_camera.elevation - 10.0); break;
    case Qt::Key_Plus:
    case Qt::Key_Equal: m_camera.distance = std::max(0.05, m_camera.distance * 0.85); break;
    case Qt::Key_Minus: m_camera.distance = std::min(200.0, m_camera.distance / 0.85); break;
    default: QWidget::keyPressEvent(event); return;
    }
    requestRender();
}

void Viewport::keyReleaseEvent(QKeyEvent* event)
{
    if (!event->isAutoRepeat() && event->key() == Qt::Key_R)
        m_rotateKey = false;
    if (!event->isAutoRepeat() && (event->key() == Qt::Key_X || event->key() == Qt::Key_Y || event->key() == Qt::Key_Z || event->key() == Qt::Key_H))
        m_constraint = Constraint::None;
    QWidget::keyReleaseEvent(event);
}

void Viewport::leaveEvent(QEvent* event)
{
    if (m_state == ToolState::Idle && m_hoverHandle != GizmoHandle::None) {
        m_hoverHandle = GizmoHandle::None;
        requestRender();
    }
    if (m_hoverLink >= 0 && m_state == ToolState::Idle) {
        m_hoverLink = -1;
        emit hoveredLinkChanged(-1);
        requestRender();
    }
    QWidget::leaveEvent(event);
}

} // namespace marionette::editor
