#include "marionette/editor/viewport.hpp"

#include "marionette/editor/document.hpp"
#include "marionette/editor/support.hpp"

#include <marionette/render/offscreen.hpp>
#include <marionette/render/picking.hpp>
#include <marionette/render/qtcontext.hpp>
#include <marionette/render/renderer.hpp>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLWidget>
#include <QPainter>
#include <QUndoStack>
#include <QVBoxLayout>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace marionette::editor {

// The hardware path: a QOpenGLWidget filling the viewport, drawing the viewport's scene with a
// renderer made in its own context. Mouse and keys go to the viewport underneath.
class GlView final : public QOpenGLWidget {
public:
    explicit GlView(Viewport& viewport) : QOpenGLWidget(&viewport), m_viewport(viewport)
    {
        setFormat(render::viewportSurfaceFormat(4));
        setAttribute(Qt::WA_TransparentForMouseEvents);
        setFocusPolicy(Qt::NoFocus);
    }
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
    }
    void paintGL() override
    {
        if (!m_renderer || !m_renderer->ok())
            return;
        QElapsedTimer timer;
        timer.start();
        const qreal ratio = devicePixelRatioF();
        m_renderer->render(m_viewport.scene(), defaultFramebufferObject(), int(width() * ratio), int(height() * ratio));
        m_viewport.m_lastFrameMs = timer.nsecsElapsed() * 1e-6;
        if (m_viewport.m_options.showLinkNames) {
            QPainter painter(this);
            m_viewport.drawOverlayText(painter);
        }
    }

private:
    Viewport& m_viewport;
    std::unique_ptr<render::Renderer> m_renderer;
};

namespace {

Eigen::Vector3d worldAxis(Viewport::Constraint constraint)
{
    switch (constraint) {
    case Viewport::Constraint::X: return Eigen::Vector3d::UnitX();
    case Viewport::Constraint::Y: return Eigen::Vector3d::UnitY();
    case Viewport::Constraint::Z: return Eigen::Vector3d::UnitZ();
    default: return Eigen::Vector3d::Zero();
    }
}

} // namespace

Viewport::Viewport(QWidget* parent) : QWidget(parent), m_cache(std::make_shared<render::MeshCache>())
{
    setFocusPolicy(Qt::StrongFocus);
    setMouseTracking(true);
    setMinimumSize(320, 240);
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

void Viewport::setDocument(Document* document)
{
    if (m_document)
        disconnect(m_document, nullptr, this, nullptr);
    abortDrag();
    m_document = document;
    m_visuals.reset();
    m_hoverLink = -1;
    if (m_document) {
        connect(m_document, &Document::configurationChanged, this, &Viewport::requestRender);
        connect(m_document, &Document::stackChanged, this, &Viewport::requestRender);
        connect(m_document, &Document::selectionChanged, this, &Viewport::requestRender);
        connect(m_document, &QObject::destroyed, this, [this] { m_document = nullptr; m_visuals.reset(); requestRender(); });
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
    return scene;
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
        const double scale = m_state == ToolState::Idle ? 1.0 : m_resolutionScale;
        const int w = std::max(1, int(width() * scale));
        const int h = std::max(1, int(height() * scale));
        QElapsedTimer timer;
        timer.start();
        render::Scene frame = scene();
        // llvmpipe's multisampling costs about three frames' time: full quality when still only
        if (m_state != ToolState::Idle)
            frame.options.samples = 1;
        m_frame = m_software->render(frame, w, h);
        m_lastFrameMs = timer.nsecsElapsed() * 1e-6;
        if (m_state != ToolState::Idle && m_lastFrameMs > 25.0)
            m_resolutionScale = std::max(0.5, m_resolutionScale * 0.8);
        else if (m_state == ToolState::Idle)
            m_resolutionScale = 1.0;
        m_frameDirty = false;
    }
    painter.setRenderHint(QPainter::SmoothPixmapTransform);
    painter.drawImage(rect(), m_frame);
    drawOverlayText(painter);
}

void Viewport::resizeEvent(QResizeEvent* event)
{
    QWidget::resizeEvent(event);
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
        if (const auto hit = pickAt(event->position())) {
            Document& document = *m_document;
            document.selectLink(hit->link);
            const Eigen::Vector3d pointInLink = document.linkInWorld(hit->link).inverse(Eigen::Isometry) * hit->pointInWorld;
            m_dragId = ++m_dragCounter + 1000 * int(reinterpret_cast<std::uintptr_t>(this) & 0xff);
            m_dragUndoIndex = document.undoStack()->index();
            m_dragTask = document.grabLink(hit->link, pointInLink, m_dragId);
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
    switch (m_state) {
    case ToolState::Idle: {
        const auto hit = pickAt(position);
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
        Eigen::Vector3d delta = pointOnDragPlane(position) - m_dragPlanePoint;
        const Eigen::Vector3d axis = worldAxis(m_constraint);
        if (!axis.isZero()) {
            // along one world axis: the closest point of the axis line to the mouse ray
            const render::Ray ray = render::pixelRay(m_camera, width(), height(), Eigen::Vector2d(position.x(), position.y()));
            const Eigen::Vector3d w0 = m_dragPlanePoint - ray.origin;
            const double b = axis.dot(ray.direction);
            const double denominator = 1.0 - b * b;
            const double s = denominator > 1e-9 ? (b * ray.direction.dot(w0) - axis.dot(w0)) / denominator : 0.0;
            delta = s * axis;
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
            m_document->rotateTarget(m_dragTask, Eigen::Quaterniond(base.linear().transpose() * turned.toRotationMatrix()), m_dragId);
            break;
        }
        const Eigen::Vector3d targetInWorld = m_dragStartTarget + delta;
        const Eigen::Vector3d targetInBase = m_document->linkInWorld(task->base).inverse(Eigen::Isometry) * targetInWorld;
        m_document->moveTarget(m_dragTask, targetInBase, m_dragId);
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

void Viewport::mouseReleaseEvent(QMouseEvent*)
{
    m_state = ToolState::Idle;
    m_rotating = false;
    m_dragTask.clear();
    requestRender();
}

void Viewport::abortDrag()
{
    if (m_state == ToolState::Dragging && m_document) {
        // the drag is one merged undo entry: drop it, leaving no redo behind
        QUndoStack* stack = m_document->undoStack();
        while (stack->index() > m_dragUndoIndex && stack->index() > 0) {
            const_cast<QUndoCommand*>(stack->command(stack->index() - 1))->setObsolete(true);
            stack->undo();
        }
    }
    m_state = ToolState::Idle;
    m_dragTask.clear();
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
    if (m_hoverLink >= 0 && m_state == ToolState::Idle) {
        m_hoverLink = -1;
        emit hoveredLinkChanged(-1);
        requestRender();
    }
    QWidget::leaveEvent(event);
}

} // namespace marionette::editor
