#pragma once
// The viewport's pose tool: the state machine that turns the mouse and the keys into camera moves
// and the document's drag sessions. The viewport widget feeds it one PointerEvent per press, move
// and release and draws what it says; the interaction's state lives here, not in the widget, so
// tests can drive the tool through its events with no widget at all.
//
//   Idle ⇄ Hovering            the mouse over nothing / over a link or a gizmo handle
//   → DraggingPoint            left press on a link: Document::beginDrag, dragTo per move
//   → Rotating                 the same with R held: dragOrientation about the view axis
//   → DraggingGizmo            left press on a handle: along an arrow, in a plane, about a ring
//   → Orbiting / Panning       left press on the background (Alt anywhere) / middle, right or Shift
//   release: commitDrag (one undo entry; a click changes nothing); Esc (abort): cancelDrag.
// The drag session itself (the temporary task of a link without one, the undo entry, the abort)
// is the document's.

#include <marionette/render/camera.hpp>
#include <marionette/render/picking.hpp>

#include <Eigen/Geometry>

#include <QObject>
#include <QPointF>
#include <QSize>

#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace marionette::editor {

class Document;

// What the gizmo on the selected link offers: arrows and plane squares, or rings (W / E).
enum class GizmoMode { Translate, Rotate };
// A gizmo handle; axes and rings are world axes, a plane is named by the two axes it spans.
enum class GizmoHandle { None, AxisX, AxisY, AxisZ, PlaneYZ, PlaneZX, PlaneXY, RingX, RingY, RingZ };
// The axis a drag is held to (world frame; X, Y, Z or H held); None moves in the plane facing the
// camera, Horizontal in the horizontal plane through the grabbed point.
enum class DragConstraint { None, X, Y, Z, Horizontal };

// One mouse event as the tool reads it. Positions are widget pixels (logical, top-left origin).
struct PointerEvent {
    enum class Type { Press, Move, Release };
    Type type = Type::Move;
    Qt::MouseButton button = Qt::NoButton; // the button pressed or released
    Qt::KeyboardModifiers modifiers;
    QPointF press;    // where the button went down (this press, for a Press)
    QPointF last;     // the previous event's position
    QPointF position; // now
    render::Ray ray;  // world ray through `position`
};

class PoseTool : public QObject {
    Q_OBJECT

public:
    enum class State { Idle, Hovering, DraggingPoint, Rotating, DraggingGizmo, Orbiting, Panning };
    // What the tool asks of the view it works in.
    struct View {
        std::function<QSize()> size; // logical pixels
        // the link and the world point under a pixel; nullopt over the background
        std::function<std::optional<render::PickResult>(const QPointF&)> pick;
        std::function<bool()> gizmoShown; // the robot is drawn and the gizmo option is on
    };

    explicit PoseTool(View view, QObject* parent = nullptr);
    ~PoseTool() override;

    void setDocument(Document* document); // aborts a drag; null clears
    State state() const { return m_state; }
    bool dragging() const { return m_state == State::DraggingPoint || m_state == State::Rotating || m_state == State::DraggingGizmo; }
    // a button is held in the view: dragging, orbiting or panning
    bool busy() const { return dragging() || m_state == State::Orbiting || m_state == State::Panning; }

    render::Camera& camera() { return m_camera; }
    const render::Camera& camera() const { return m_camera; }
    DragConstraint constraint() const { return m_constraint; }
    void setConstraint(DragConstraint constraint) { m_constraint = constraint; }
    GizmoMode gizmoMode() const { return m_gizmoMode; }
    void setGizmoMode(GizmoMode mode);
    int hoveredLink() const { return m_hoverLink; }
    // The handle under the mouse, or the one being dragged; None otherwise.
    GizmoHandle hoveredHandle() const { return m_hoverHandle; }
    // Where the gizmo sits (world, m): on the selected link, at the point its drag task acts on,
    // else at the link origin; nullopt when no link is selected or the gizmo is hidden.
    std::optional<Eigen::Vector3d> gizmoCenter() const;
    GizmoHandle handleAt(const QPointF& position) const;
    // A pixel where a press grabs `handle`; nullopt when it is not shown in this mode or seen edge-on.
    std::optional<QPointF> handlePosition(GizmoHandle handle) const;
    // Adds the gizmo's handles to a scene (on top of everything), the lit one highlighted.
    void drawGizmo(render::Scene& scene) const;

    // The view's geometry: where a world point (m) projects, world metres per pixel at a point
    // in the plane facing the camera, the world ray through a pixel.
    std::optional<QPointF> project(const Eigen::Vector3d& pointInWorld) const;
    double metresPerPixel(const Eigen::Vector3d& pointInWorld) const;
    render::Ray ray(const QPointF& position) const;

    // An event at `position` with the press and the last position the tool remembers and its ray.
    PointerEvent pointer(PointerEvent::Type type, const QPointF& position, Qt::MouseButton button = Qt::NoButton,
                         Qt::KeyboardModifiers modifiers = Qt::NoModifier) const;
    void handle(const PointerEvent& event);
    // Keys: X, Y, Z, H hold a constraint while down, R turns instead of moving, W / E the gizmo's
    // mode, Esc aborts, arrows orbit, + and − zoom. Returns whether the key was the tool's.
    bool keyPress(int key);
    void keyRelease(int key);
    void wheel(double steps); // 120ths of a notch: zoom toward the target
    void leave();             // the mouse left the view
    void abort();             // Esc: a drag is cancelled (no undo entry), an orbit or pan undone

signals:
    void changed(); // draw again
    void hoveredLinkChanged(int link);
    void gizmoModeChanged(GizmoMode mode);
    // A right click without a drag at `position` (widget pixels), over `link` (−1: the background).
    void contextMenuRequested(const QPointF& position, int link);

private:
    struct Drag;
    void press(const PointerEvent& event);
    void move(const PointerEvent& event);
    void release(const PointerEvent& event);
    void hover(const QPointF& position);
    void startGizmoDrag(GizmoHandle handle, const PointerEvent& event);
    void dragPoint(const PointerEvent& event);
    void dragGizmo(const PointerEvent& event);
    void endDrag();

    View m_view;
    Document* m_document = nullptr;
    render::Camera m_camera;
    State m_state = State::Idle;
    DragConstraint m_constraint = DragConstraint::None;
    GizmoMode m_gizmoMode = GizmoMode::Translate;
    GizmoHandle m_hoverHandle = GizmoHandle::None;
    int m_hoverLink = -1;
    bool m_rotateKey = false; // R held: a drag turns the grabbed link instead
    QPointF m_press;
    QPointF m_last;
    render::Camera m_pressCamera;
    std::unique_ptr<Drag> m_drag; // while dragging a point, rotating or dragging the gizmo
};

} // namespace marionette::editor
