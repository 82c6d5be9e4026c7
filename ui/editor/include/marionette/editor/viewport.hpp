#pragma once
// The 3-D viewport: draws the document's robot with the renderer and turns mouse input into
// camera moves and document edits. Hardware OpenGL through a QOpenGLWidget when Qt offers a
// context; OSMesa images otherwise (QT_QPA_PLATFORM=offscreen, no GL driver).
//
// The tool is a state machine (idle/hovering → dragging | orbiting | panning, Esc aborts);
// picking is CPU ray casting, so tests drive it with synthetic events.

#include <marionette/render/camera.hpp>
#include <marionette/render/meshcache.hpp>
#include <marionette/render/picking.hpp>
#include <marionette/render/robotvisuals.hpp>
#include <marionette/render/scene.hpp>

#include <QElapsedTimer>
#include <QImage>
#include <QTimer>
#include <QWidget>

#include <memory>
#include <optional>

namespace marionette::render {
class OffscreenRenderer;
}

namespace marionette::editor {

class Document;
class GlView;

struct ViewportOptions {
    bool showCenterOfMass = true;
    bool showTargets = true;
    bool showJointAxes = false;
    bool showLinkFrames = false;
    bool showLinkNames = false;
};

class Viewport : public QWidget {
    Q_OBJECT

public:
    enum class Backend { Hardware, Software };
    enum class ToolState { Idle, Dragging, Orbiting, Panning };
    // axis a drag is held to (world frame); None moves in the plane facing the camera
    enum class Constraint { None, X, Y, Z, Horizontal };

    explicit Viewport(QWidget* parent = nullptr);
    ~Viewport() override;

    void setDocument(Document* document); // null clears; the viewport does not own it
    Document* document() const { return m_document; }

    Backend backend() const { return m_backend; }
    const render::Camera& camera() const { return m_camera; }
    void setCamera(const render::Camera& camera);
    void setViewPreset(const QString& name); // front, back, side, top, iso
    void frameRobot();                       // the whole robot fills the view
    void frameSelection();                   // the selected link fills the view

    const ViewportOptions& options() const { return m_options; }
    void setOptions(const ViewportOptions& options);
    void setConstraint(Constraint constraint) { m_constraint = constraint; }
    Constraint constraint() const { return m_constraint; }
    ToolState toolState() const { return m_state; }
    int hoveredLink() const { return m_hoverLink; }

    // The scene the viewport draws now.
    render::Scene scene() const;
    // The widget pixel (top-left origin, logical pixels) where a world point (m) projects.
    std::optional<QPointF> project(const Eigen::Vector3d& pointInWorld) const;
    // World metres per logical pixel at a world point, in the plane facing the camera.
    double metresPerPixel(const Eigen::Vector3d& pointInWorld) const;
    // The current frame rendered at the widget's size (software renderer in both backends);
    // `interactive` draws it as during a drag (no multisampling).
    QImage grabFrame(bool interactive = false);
    // Milliseconds the last frame took to render.
    double lastFrameMs() const { return m_lastFrameMs; }
    // Meshes still loading: progress in [0, 1]; 1 when done.
    double loadProgress() const;
    bool meshesLoaded() const { return m_visuals != nullptr; }
    void waitForMeshes(); // blocks until the visuals are built (tests, CLI-like use)

signals:
    void hoveredLinkChanged(int link);
    void loadProgressChanged(double progress); // [0, 1]
    void meshesReady();
    void message(const QString& text);

protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void keyReleaseEvent(QKeyEvent* event) override;
    void leaveEvent(QEvent* event) override;

private:
    friend class GlView;
    void startLoadingMeshes();
    void finishLoadingMeshes();
    void requestRender();
    void drawOverlayText(QPainter& painter) const;
    std::optional<render::PickResult> pickAt(const QPointF& position) const;
    Eigen::Vector3d pointOnDragPlane(const QPointF& position) const;
    void abortDrag();

    Document* m_document = nullptr;
    Backend m_backend = Backend::Software;
    GlView* m_glView = nullptr;
    std::unique_ptr<render::OffscreenRenderer> m_software;
    std::shared_ptr<render::MeshCache> m_cache;
    std::unique_ptr<render::MeshLoadJob> m_loadJob;
    QTimer m_loadPoll;
    std::shared_ptr<const render::RobotVisuals> m_visuals;
    render::Camera m_camera;
    ViewportOptions m_options;
    QImage m_frame;
    bool m_frameDirty = true;
    double m_lastFrameMs = 0.0;
    double m_resolutionScale = 1.0; // software path: below 1 while dragging if frames are slow

    // tool state
    ToolState m_state = ToolState::Idle;
    Constraint m_constraint = Constraint::None;
    int m_hoverLink = -1;
    QPointF m_pressPosition;
    QPointF m_lastPosition;
    render::Camera m_pressCamera;
    int m_dragId = 0;
    int m_dragCounter = 0;
    std::string m_dragTask;
    int m_dragUndoIndex = -1;            // undo index before the drag started
    Eigen::Vector3d m_dragPlanePoint;    // world, the grabbed point when the drag started
    Eigen::Vector3d m_dragStartTarget;   // world, the task's target when the drag started
    bool m_rotateKey = false;            // R held: a drag turns the grabbed link instead
    bool m_rotating = false;
    QPointF m_rotateCenter;              // pixel of the effector the rotation turns about
    Eigen::Quaterniond m_dragStartOrientation = Eigen::Quaterniond::Identity(); // world
};

} // namespace marionette::editor
