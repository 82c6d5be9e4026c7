#include "marionette/editor/viewport.hpp"

#include "marionette/editor/document.hpp"
#include "viewportscene.hpp"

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

Viewport::Viewport(QWidget* parent)
    : QWidget(parent)
    , m_cache(std::make_shared<render::MeshCache>())
    , m_tool(PoseTool::View{[this] { return size(); }, [this](const QPointF& position) { return pickAt(position); },
                            [this] { return m_visuals != nullptr && m_options.showGizmo; }})
{
    connect(&m_tool, &PoseTool::changed, this, &Viewport::requestRender);
    connect(&m_tool, &PoseTool::hoveredLinkChanged, this, &Viewport::hoveredLinkChanged);
    connect(&m_tool, &PoseTool::gizmoModeChanged, this, &Viewport::gizmoModeChanged);
    connect(&m_tool, &PoseTool::contextMenuRequested, this,
            [this](const QPointF& position, int link) { emit contextMenuRequested(mapToGlobal(position.toPoint()), link); });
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
    stopPreview();
    m_tool.setDocument(document); // a drag of the previous document is cancelled
    m_document = document;
    m_visuals.reset();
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
        m_tool.camera().azimuth += facing - m_facing;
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
    m_tool.camera() = camera;
    requestRender();
}

void Viewport::setViewPreset(const QString& name)
{
    if (const auto preset = render::cameraPreset(name.toStdString())) {
        const render::Camera previous = m_tool.camera();
        m_tool.camera() = *preset;
        m_tool.camera().azimuth += m_facing; // "front" looks at the robot's front
        m_tool.camera().target = previous.target;
        m_tool.camera().distance = previous.distance;
        requestRender();
    }
}

void Viewport::frameRobot()
{
    if (!m_document || !m_visuals)
        return;
    const Eigen::AlignedBox3d bounds = render::robotBounds(*m_visuals, m_document->kinematics().linkInWorld);
    if (!bounds.isEmpty())
        render::frameBounds(m_tool.camera(), bounds, double(std::max(1, width())) / std::max(1, height()));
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
    render::frameBounds(m_tool.camera(), bounds, double(std::max(1, width())) / std::max(1, height()), 2.0);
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
    m_ghostPlacements.clear();
    if (!m_document)
        return;
    const Model& model = m_document->model();
    m_ghostAnchor = m_document->anchor();
    int leftOut = 0;
    m_ghostPlacements = editor::placeGhosts(model, m_ghostAnchor, m_ghosts, leftOut);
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
    return buildViewportScene(SceneParts{m_document, m_visuals, m_options, &m_ghosts, &m_ghostPlacements, &m_paths}, m_tool);
}

// ---- the tool's gizmo ----

void Viewport::setGizmoMode(GizmoMode mode)
{
    m_tool.setGizmoMode(mode);
}

std::optional<Eigen::Vector3d> Viewport::gizmoCenter() const
{
    return m_tool.gizmoCenter();
}

Viewport::GizmoHandle Viewport::handleAt(const QPointF& position) const
{
    return m_tool.handleAt(position);
}

std::optional<QPointF> Viewport::handlePosition(GizmoHandle handle) const
{
    return m_tool.handlePosition(handle);
}

std::optional<QPointF> Viewport::project(const Eigen::Vector3d& pointInWorld) const
{
    return m_tool.project(pointInWorld);
}

double Viewport::metresPerPixel(const Eigen::Vector3d& pointInWorld) const
{
    return m_tool.metresPerPixel(pointInWorld);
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

// ---- input: one event at a time to the pose tool ----

std::optional<render::PickResult> Viewport::pickAt(const QPointF& position) const
{
    if (!m_document || !m_visuals)
        return std::nullopt;
    return render::pickPixel(scene(), width(), height(), Eigen::Vector2d(position.x(), position.y()));
}

void Viewport::mousePressEvent(QMouseEvent* event)
{
    setFocus(Qt::MouseFocusReason);
    m_tool.handle(m_tool.pointer(PointerEvent::Type::Press, event->position(), event->button(), event->modifiers()));
}

void Viewport::mouseMoveEvent(QMouseEvent* event)
{
    if (m_tool.busy()) {
        // previews while the mouse moves; the full-quality frame when it rests
        m_settle.start();
        setMoving(true);
    }
    m_tool.handle(m_tool.pointer(PointerEvent::Type::Move, event->position(), Qt::NoButton, event->modifiers()));
}

void Viewport::mouseReleaseEvent(QMouseEvent* event)
{
    stopPreview();
    m_tool.handle(m_tool.pointer(PointerEvent::Type::Release, event->position(), event->button(), event->modifiers()));
}

void Viewport::wheelEvent(QWheelEvent* event)
{
    m_tool.wheel(event->angleDelta().y() / 120.0);
}

void Viewport::keyPressEvent(QKeyEvent* event)
{
    if (event->key() == Qt::Key_Escape)
        stopPreview();
    if (!m_tool.keyPress(event->key()))
        QWidget::keyPressEvent(event);
}

void Viewport::keyReleaseEvent(QKeyEvent* event)
{
    if (!event->isAutoRepeat())
        m_tool.keyRelease(event->key());
    QWidget::keyReleaseEvent(event);
}

void Viewport::leaveEvent(QEvent* event)
{
    m_tool.leave();
    QWidget::leaveEvent(event);
}

} // namespace marionette::editor
