#pragma once
// The 3-D viewport: draws the document's robot with the renderer and turns mouse input into
// camera moves and document edits. Hardware OpenGL through a QOpenGLWidget when Qt offers a
// context; OSMesa images otherwise (QT_QPA_PLATFORM=offscreen, no GL driver).
//
// The interaction is the pose tool's (posetool.hpp), a state machine the widget feeds one event at
// a time; picking is CPU ray casting, so tests drive it with synthetic events. The selected link
// carries the tool's gizmo (arrows, plane squares or rings), picked in widget pixels. The scene
// is built apart (viewportscene.cpp), and so is the gizmo's geometry (gizmo.cpp).

#include <marionette/editor/posetool.hpp>
#include <marionette/kinematics.hpp>
#include <marionette/render/camera.hpp>
#include <marionette/render/meshcache.hpp>
#include <marionette/render/picking.hpp>
#include <marionette/render/robotvisuals.hpp>
#include <marionette/render/scene.hpp>
#include <marionette/tasks.hpp>

#include <QElapsedTimer>
#include <QImage>
#include <QTimer>
#include <QWidget>

#include <array>
#include <memory>
#include <optional>
#include <vector>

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
    bool showGizmo = true;
};

// The document's robot at another configuration, drawn translucent and not pickable (onion
// skinning), placed in the world by the document's anchor as the robot itself is.
struct Ghost {
    Eigen::VectorXd q;  // rad or m per degree of freedom of the document's model
    Eigen::Vector4f tint = Eigen::Vector4f(0.55f, 0.7f, 1.0f, 0.35f); // multiplies the colours; alpha < 1
};

// A polyline through world points with a small dot at each (an effector's path over time).
struct Path {
    std::vector<Eigen::Vector3d> points; // world (m)
    Eigen::Vector4f color = Eigen::Vector4f(1.0f, 0.8f, 0.3f, 1.0f);
};

class Viewport : public QWidget {
    Q_OBJECT

public:
    enum class Backend { Hardware, Software };
    using ToolState = PoseTool::State;
    using Constraint = DragConstraint;
    using GizmoMode = editor::GizmoMode;
    using GizmoHandle = editor::GizmoHandle;

    explicit Viewport(QWidget* parent = nullptr);
    ~Viewport() override;

    void setDocument(Document* document); // null clears; the viewport does not own it
    Document* document() const { return m_document; }

    Backend backend() const { return m_backend; }
    // Whether frames are drawn on the CPU: the software path, or OpenGL through Mesa's llvmpipe,
    // softpipe or swrast (known once the first frame is drawn).
    bool cpuRasterised() const;
    const render::Camera& camera() const { return m_tool.camera(); }
    void setCamera(const render::Camera& camera);
    void setViewPreset(const QString& name); // front, back, side, top, iso
    void frameRobot();                       // the whole robot fills the view
    void frameSelection();                   // the selected link fills the view

    const ViewportOptions& options() const { return m_options; }
    void setOptions(const ViewportOptions& options);
    void setConstraint(Constraint constraint) { m_tool.setConstraint(constraint); }
    Constraint constraint() const { return m_tool.constraint(); }
    const PoseTool& tool() const { return m_tool; }
    ToolState toolState() const { return m_tool.state(); }
    // Frames drawn as during a drag (single-sampled; on a CPU rasteriser at a lower resolution
    // when slow) while something else moves the robot, such as playback.
    void setInteractive(bool on);
    // Whether frames are previews now: while interactive, or while the mouse moves in a drag,
    // orbit or pan. A mouse resting settleMs (button held or not) gets a full-quality frame.
    bool interactive() const { return m_interactive || (m_tool.busy() && m_moving); }
    static constexpr int settleMs = 150;
    // Previews slower than `ms` to draw (with OpenGL: from paintGL to the swap, the window's
    // composition included) are drawn at a lower resolution next, in steps down to half the
    // width and height, as long as the lower resolution is measured to be quicker; quick ones
    // go back up. Applies on CPU rasterisers (OSMesa, llvmpipe).
    void setPreviewBudget(double ms) { m_previewBudgetMs = ms; }
    double previewBudget() const { return m_previewBudgetMs; }
    // The fraction of the width and height the last frame was drawn at (1: full resolution).
    double lastFrameScale() const { return m_lastFrameScale; }
    int hoveredLink() const { return m_tool.hoveredLink(); }

    GizmoMode gizmoMode() const { return m_tool.gizmoMode(); }
    void setGizmoMode(GizmoMode mode);
    // The handle under the mouse, or the one being dragged; None otherwise.
    GizmoHandle hoveredHandle() const { return m_tool.hoveredHandle(); }
    // Where the gizmo sits (world, m): on the selected link, at the point its drag task acts on,
    // else at the link origin; nullopt when no link is selected or the gizmo is hidden.
    std::optional<Eigen::Vector3d> gizmoCenter() const;
    // The handle a press at a widget pixel (logical, top-left origin) grabs; None when none.
    GizmoHandle handleAt(const QPointF& position) const;
    // A widget pixel where a press grabs `handle`; nullopt when it is not shown in this mode or
    // seen edge-on.
    std::optional<QPointF> handlePosition(GizmoHandle handle) const;

    // Onion skinning: replaces the ghosts and the paths drawn with the robot (none by default;
    // a new document clears them). A ghost whose q does not fit the model is left out.
    void setGhosts(std::vector<Ghost> ghosts);
    const std::vector<Ghost>& ghosts() const { return m_ghosts; }
    void setPaths(std::vector<Path> paths);
    const std::vector<Path>& paths() const { return m_paths; }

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
    void gizmoModeChanged(GizmoMode mode);
    void loadProgressChanged(double progress); // [0, 1]
    void meshesReady();
    void message(const QString& text);
    // The mouse began moving in a drag, orbit or pan (true), or rested settleMs or let go
    // (false): what changes with each move can wait for false to be shown.
    void mouseMotionChanged(bool moving);
    // A right click without a drag at `globalPosition`, over `link` (−1: the background).
    void contextMenuRequested(const QPoint& globalPosition, int link);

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
    void setMoving(bool moving);
    void stopPreview(); // the mouse let go or stopped: the next frame at full quality
    void frameDrawn(double frameMs, double scale); // its drawing time, the resolution drawn at
    // after a preview on a CPU rasteriser: its time until on screen sets the next one's resolution
    void adaptPreviewScale(double frameMs);
    void drawOverlayText(QPainter& painter) const;
    std::optional<render::PickResult> pickAt(const QPointF& position) const;
    void placeGhosts();

    Document* m_document = nullptr;
    Backend m_backend = Backend::Software;
    GlView* m_glView = nullptr;
    std::unique_ptr<render::OffscreenRenderer> m_software;
    std::shared_ptr<render::MeshCache> m_cache;
    std::unique_ptr<render::MeshLoadJob> m_loadJob;
    QTimer m_loadPoll;
    std::shared_ptr<const render::RobotVisuals> m_visuals;
    // deg about world +z: where the robot faces, added to the view presets' azimuths (0 when it
    // faces +x, as most URDFs do, or has no two feet)
    double m_facing = 0.0;
    ViewportOptions m_options;
    QImage m_frame;
    bool m_frameDirty = true;
    double m_lastFrameMs = 0.0;
    double m_lastFrameScale = 1.0;
    // CPU rasterisers: the previews' resolution, below 1 while they take longer than the budget
    double m_resolutionScale = 1.0;
    std::array<double, 3> m_previewLevelMs{}; // previews' time at each resolution level; 0 untried
    double m_previewBudgetMs = 35.0; // a step within 50 ms leaves the solve and the panels 15
    bool m_interactive = false;
    bool m_moving = false; // the mouse moved in a drag, orbit or pan within settleMs
    QTimer m_settle;

    PoseTool m_tool; // the interaction and the camera it moves

    // onion skinning
    std::vector<Ghost> m_ghosts;
    std::vector<std::vector<Eigen::Isometry3d>> m_ghostPlacements; // linkInWorld per ghost; empty: left out
    Anchor m_ghostAnchor;            // the anchor the placements were made with
    std::vector<Path> m_paths;
};

} // namespace marionette::editor
