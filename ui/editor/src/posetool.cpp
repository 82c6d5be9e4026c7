#include "marionette/editor/posetool.hpp"

#include "marionette/editor/document.hpp"

#include "gizmo.hpp"

#include <algorithm>
#include <cmath>

namespace marionette::editor {

namespace {

Eigen::Vector3d worldAxis(DragConstraint constraint)
{
    switch (constraint) {
    case DragConstraint::X: return Eigen::Vector3d::UnitX();
    case DragConstraint::Y: return Eigen::Vector3d::UnitY();
    case DragConstraint::Z: return Eigen::Vector3d::UnitZ();
    default: return Eigen::Vector3d::Zero();
    }
}

// A task's target orientation in the world: its own for a pose task, else its link's now.
Eigen::Quaterniond targetOrientationInWorld(const Document& document, const Task& task)
{
    const Eigen::Isometry3d& base = document.linkInWorld(task.base);
    return task.kind == TaskKind::Pose ? Eigen::Quaterniond(base.linear() * task.targetOrientation.toRotationMatrix())
                                       : Eigen::Quaterniond(document.linkInWorld(task.link).linear());
}

} // namespace

// What a drag of a point, a rotation or a gizmo handle holds from its press.
struct PoseTool::Drag {
    std::string task; // the task the document's drag session moves
    Eigen::Vector3d planePoint = Eigen::Vector3d::Zero();  // world, the grabbed point at the press
    Eigen::Vector3d startTarget = Eigen::Vector3d::Zero(); // world, the task's target at the press
    Eigen::Quaterniond startOrientation = Eigen::Quaterniond::Identity(); // world
    QPointF rotateCenter; // pixel of the effector a rotation turns about
    GizmoGrab gizmo;      // handle None: not a gizmo drag
};

PoseTool::PoseTool(View view, QObject* parent) : QObject(parent), m_view(std::move(view)) {}

PoseTool::~PoseTool() = default;

void PoseTool::setDocument(Document* document)
{
    if (m_document) {
        disconnect(m_document, nullptr, this, nullptr);
        if (dragging())
            m_document->cancelDrag();
    }
    m_document = document;
    m_drag.reset();
    m_state = State::Idle;
    m_hoverLink = -1;
    m_hoverHandle = GizmoHandle::None;
    if (m_document)
        connect(m_document, &QObject::destroyed, this, [this] {
            m_document = nullptr;
            m_drag.reset();
            m_state = State::Idle;
        });
}

void PoseTool::setGizmoMode(GizmoMode mode)
{
    if (mode == m_gizmoMode)
        return;
    m_gizmoMode = mode;
    m_hoverHandle = GizmoHandle::None;
    emit gizmoModeChanged(mode);
    emit changed();
}

// ---- the view's geometry ----

namespace {
ViewGeometry geometryOf(const render::Camera& camera, const PoseTool::View& view)
{
    const QSize size = view.size ? view.size() : QSize(1, 1);
    return ViewGeometry{camera, size.width(), size.height()};
}
} // namespace

std::optional<QPointF> PoseTool::project(const Eigen::Vector3d& pointInWorld) const
{
    return geometryOf(m_camera, m_view).project(pointInWorld);
}

double PoseTool::metresPerPixel(const Eigen::Vector3d& pointInWorld) const
{
    return geometryOf(m_camera, m_view).metresPerPixel(pointInWorld);
}

render::Ray PoseTool::ray(const QPointF& position) const
{
    return geometryOf(m_camera, m_view).ray(position);
}

PointerEvent PoseTool::pointer(PointerEvent::Type type, const QPointF& position, Qt::MouseButton button, Qt::KeyboardModifiers modifiers) const
{
    PointerEvent event;
    event.type = type;
    event.button = button;
    event.modifiers = modifiers;
    event.press = type == PointerEvent::Type::Press ? position : m_press;
    event.last = type == PointerEvent::Type::Press ? position : m_last;
    event.position = position;
    event.ray = ray(position);
    return event;
}

// ---- the gizmo ----

std::optional<Eigen::Vector3d> PoseTool::gizmoCenter() const
{
    if (!m_document || !m_view.gizmoShown || !m_view.gizmoShown())
        return std::nullopt;
    const int link = m_document->selectedLink();
    if (link < 0)
        return std::nullopt;
    if (const Task* task = m_document->taskOfLink(link))
        return m_document->linkInWorld(task->link) * task->pointInLink;
    return m_document->linkInWorld(link).translation();
}

GizmoHandle PoseTool::handleAt(const QPointF& position) const
{
    const auto center = gizmoCenter();
    return center ? Gizmo(geometryOf(m_camera, m_view), *center, m_gizmoMode).handleAt(position) : GizmoHandle::None;
}

std::optional<QPointF> PoseTool::handlePosition(GizmoHandle handle) const
{
    const auto center = gizmoCenter();
    return center ? Gizmo(geometryOf(m_camera, m_view), *center, m_gizmoMode).handlePosition(handle) : std::nullopt;
}

void PoseTool::drawGizmo(render::Scene& scene) const
{
    if (const auto center = gizmoCenter())
        Gizmo(geometryOf(m_camera, m_view), *center, m_gizmoMode).draw(scene, m_hoverHandle);
}

// ---- events ----

void PoseTool::handle(const PointerEvent& event)
{
    switch (event.type) {
    case PointerEvent::Type::Press: press(event); break;
    case PointerEvent::Type::Move: move(event); break;
    case PointerEvent::Type::Release: release(event); break;
    }
    m_last = event.position;
}

void PoseTool::press(const PointerEvent& event)
{
    m_press = event.position;
    m_pressCamera = m_camera;
    if (busy())
        return;
    const bool orbitModifier = event.modifiers & Qt::AltModifier;
    if (event.button == Qt::LeftButton && !orbitModifier && m_document) {
        if (const GizmoHandle handle = handleAt(event.position); handle != GizmoHandle::None) {
            startGizmoDrag(handle, event);
            if (dragging())
                return;
        }
        if (const auto hit = m_view.pick ? m_view.pick(event.position) : std::nullopt) {
            Document& document = *m_document;
            document.selectLink(hit->link);
            const Eigen::Vector3d pointInLink = document.linkInWorld(hit->link).inverse(Eigen::Isometry) * hit->pointInWorld;
            // a drag session: one undo entry when it ends, none for a click
            auto drag = std::make_unique<Drag>();
            drag->task = document.beginDrag(hit->link, pointInLink);
            const Task* task = document.stack().find(drag->task);
            drag->planePoint = hit->pointInWorld;
            drag->startTarget = task ? document.linkInWorld(task->base) * task->targetPosition : hit->pointInWorld;
            const bool rotating = m_rotateKey && task;
            if (rotating) {
                drag->startOrientation = targetOrientationInWorld(document, *task);
                const auto center = project(document.linkInWorld(task->link) * task->pointInLink);
                drag->rotateCenter = center ? *center : event.position;
            }
            document.selectTask(drag->task);
            m_drag = std::move(drag);
            m_state = rotating ? State::Rotating : State::DraggingPoint;
            return;
        }
    }
    if (event.button == Qt::MiddleButton || event.button == Qt::RightButton || (event.modifiers & Qt::ShiftModifier))
        m_state = State::Panning;
    else
        m_state = State::Orbiting;
}

void PoseTool::startGizmoDrag(GizmoHandle handle, const PointerEvent& event)
{
    Document& document = *m_document;
    const auto center = gizmoCenter();
    if (!center)
        return;
    const ViewGeometry view = geometryOf(m_camera, m_view);
    const Gizmo gizmo(view, *center, m_gizmoMode);
    // the link's task, or a temporary one at the link origin (where the gizmo then sits)
    auto drag = std::make_unique<Drag>();
    drag->task = document.beginDrag(document.selectedLink(), Eigen::Vector3d::Zero());
    const Task* task = document.stack().find(drag->task);
    if (!task)
        return;
    drag->startTarget = document.linkInWorld(task->base) * task->targetPosition;
    drag->startOrientation = targetOrientationInWorld(document, *task);
    drag->gizmo = GizmoGrab::start(gizmo, view, handle, event.position);
    m_drag = std::move(drag);
    m_hoverHandle = handle;
    document.selectTask(m_drag->task);
    m_state = State::DraggingGizmo;
    emit changed();
}

void PoseTool::move(const PointerEvent& event)
{
    switch (m_state) {
    case State::Idle:
    case State::Hovering: hover(event.position); break;
    case State::DraggingPoint:
    case State::Rotating: dragPoint(event); break;
    case State::DraggingGizmo: dragGizmo(event); break;
    case State::Orbiting: {
        const QPointF delta = event.position - event.press;
        m_camera.azimuth = m_pressCamera.azimuth - 0.4 * delta.x();
        m_camera.elevation = std::clamp(m_pressCamera.elevation + 0.4 * delta.y(), -89.0, 89.0);
        emit changed();
        break;
    }
    case State::Panning: {
        const QPointF delta = event.position - event.last;
        const double scale = metresPerPixel(m_camera.target);
        const Eigen::Vector3d forward = (m_camera.target - m_camera.eye()).normalized();
        const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
        const Eigen::Vector3d up = right.cross(forward);
        m_camera.target += scale * (-delta.x() * right + delta.y() * up);
        emit changed();
        break;
    }
    }
}

void PoseTool::hover(const QPointF& position)
{
    const GizmoHandle handle = handleAt(position);
    if (handle != m_hoverHandle) {
        m_hoverHandle = handle;
        emit changed();
    }
    // over a handle the handle is what a press takes, not the link behind it
    const auto hit = handle == GizmoHandle::None && m_view.pick ? m_view.pick(position) : std::nullopt;
    const int link = hit ? hit->link : -1;
    if (link != m_hoverLink) {
        m_hoverLink = link;
        emit hoveredLinkChanged(link);
        emit changed();
    }
    m_state = handle != GizmoHandle::None || link >= 0 ? State::Hovering : State::Idle;
}

void PoseTool::dragPoint(const PointerEvent& event)
{
    if (!m_document || !m_drag)
        return;
    const Task* task = m_document->stack().find(m_drag->task);
    if (!task)
        return;
    const Eigen::Isometry3d& base = m_document->linkInWorld(task->base);
    if (m_state == State::Rotating) {
        // the angle swept around the effector on screen turns the link about the view axis (or
        // the held world axis); counter-clockwise on screen is positive
        const QPointF from = event.press - m_drag->rotateCenter;
        const QPointF to = event.position - m_drag->rotateCenter;
        // grabbed on the effector itself there is no sweep to read: half a degree per pixel to
        // the right turns clockwise
        const bool sweep = std::hypot(from.x(), from.y()) > 20.0;
        const double angle = sweep ? std::atan2(-to.y(), to.x()) - std::atan2(-from.y(), from.x())
                                   : -(event.position.x() - event.press.x()) * M_PI / 360.0;
        Eigen::Vector3d turnAxis = worldAxis(m_constraint);
        if (turnAxis.isZero())
            turnAxis = (m_camera.eye() - m_camera.target).normalized();
        const Eigen::Quaterniond turned = Eigen::AngleAxisd(angle, turnAxis) * m_drag->startOrientation;
        m_document->dragOrientation(Eigen::Quaterniond(base.linear().transpose() * turned.toRotationMatrix()));
        return;
    }
    // in the plane through the grabbed point facing the camera (horizontal when held so)
    Eigen::Vector3d normal = (m_camera.eye() - m_camera.target).normalized();
    if (m_constraint == DragConstraint::Horizontal)
        normal = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d delta = Eigen::Vector3d::Zero();
    const double facing = event.ray.direction.dot(normal);
    if (std::abs(facing) >= 1e-9) {
        const double t = (m_drag->planePoint - event.ray.origin).dot(normal) / facing;
        delta = event.ray.origin + t * event.ray.direction - m_drag->planePoint;
    }
    if (const Eigen::Vector3d axis = worldAxis(m_constraint); !axis.isZero()) {
        // along one world axis: the closest point of the axis line to the mouse ray
        delta = closestOnAxis(event.ray, m_drag->planePoint, axis).value_or(0.0) * axis;
    }
    m_document->dragTo(base.inverse(Eigen::Isometry) * (m_drag->startTarget + delta));
}

void PoseTool::dragGizmo(const PointerEvent& event)
{
    if (!m_document || !m_drag)
        return;
    const Task* task = m_document->stack().find(m_drag->task);
    if (!task)
        return;
    const ViewGeometry view = geometryOf(m_camera, m_view);
    const GizmoGrab& grab = m_drag->gizmo;
    const Eigen::Isometry3d& base = m_document->linkInWorld(task->base);
    if (isRing(grab.handle)) {
        const auto angle = grab.angle(view, event.position);
        if (!angle)
            return;
        const Eigen::Quaterniond turned = Eigen::AngleAxisd(*angle, Eigen::Vector3d::Unit(handleAxis(grab.handle))) * m_drag->startOrientation;
        m_document->dragOrientation(Eigen::Quaterniond(base.linear().transpose() * turned.toRotationMatrix()));
        return;
    }
    if (const auto delta = grab.translation(view, event.position))
        m_document->dragTo(base.inverse(Eigen::Isometry) * (m_drag->startTarget + *delta));
}

void PoseTool::release(const PointerEvent& event)
{
    const bool click = (event.position - event.press).manhattanLength() < 4;
    if (m_state == State::Panning && event.button == Qt::RightButton && click) {
        // a right click that did not pan: the menu, over what is under it
        m_camera = m_pressCamera;
        const auto hit = m_view.pick ? m_view.pick(event.position) : std::nullopt;
        m_state = State::Idle;
        emit contextMenuRequested(event.position, hit ? hit->link : -1);
        return;
    }
    if (dragging() && m_document)
        m_document->commitDrag();
    endDrag();
    hover(event.position);
    emit changed();
}

void PoseTool::endDrag()
{
    m_drag.reset();
    m_state = State::Idle;
    m_hoverHandle = GizmoHandle::None;
}

void PoseTool::abort()
{
    if (dragging()) {
        if (m_document)
            m_document->cancelDrag(); // the session restores everything; it pushed nothing
        endDrag();
    } else if (busy()) {
        m_camera = m_pressCamera;
        m_state = State::Idle;
    }
    emit changed();
}

// ---- keys, wheel, leaving ----

bool PoseTool::keyPress(int key)
{
    switch (key) {
    case Qt::Key_Escape: abort(); return true;
    case Qt::Key_X: m_constraint = DragConstraint::X; return true;
    case Qt::Key_Y: m_constraint = DragConstraint::Y; return true;
    case Qt::Key_Z: m_constraint = DragConstraint::Z; return true;
    case Qt::Key_H: m_constraint = DragConstraint::Horizontal; return true;
    case Qt::Key_R: m_rotateKey = true; return true;
    case Qt::Key_W: setGizmoMode(GizmoMode::Translate); return true;
    case Qt::Key_E: setGizmoMode(GizmoMode::Rotate); return true;
    case Qt::Key_Left: m_camera.azimuth += 10.0; break;
    case Qt::Key_Right: m_camera.azimuth -= 10.0; break;
    case Qt::Key_Up: m_camera.elevation = std::min(89.0, m_camera.elevation + 10.0); break;
    case Qt::Key_Down: m_camera.elevation = std::max(-89.0, m_camera.elevation - 10.0); break;
    case Qt::Key_Plus:
    case Qt::Key_Equal: m_camera.distance = std::max(0.05, m_camera.distance * 0.85); break;
    case Qt::Key_Minus: m_camera.distance = std::min(200.0, m_camera.distance / 0.85); break;
    default: return false;
    }
    emit changed();
    return true;
}

void PoseTool::keyRelease(int key)
{
    if (key == Qt::Key_R)
        m_rotateKey = false;
    if (key == Qt::Key_X || key == Qt::Key_Y || key == Qt::Key_Z || key == Qt::Key_H)
        m_constraint = DragConstraint::None;
}

void PoseTool::wheel(double steps)
{
    m_camera.distance = std::clamp(m_camera.distance * std::pow(0.85, steps), 0.05, 200.0);
    emit changed();
}

void PoseTool::leave()
{
    if (busy())
        return;
    if (m_hoverHandle != GizmoHandle::None) {
        m_hoverHandle = GizmoHandle::None;
        emit changed();
    }
    if (m_hoverLink >= 0) {
        m_hoverLink = -1;
        emit hoveredLinkChanged(-1);
        emit changed();
    }
    m_state = State::Idle;
}

} // namespace marionette::editor
