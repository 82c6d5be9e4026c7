// One drag update in the editor on the sample humanoid: the whole-body solve of the moved
// target plus a redraw at 960×540. Target: ≤ 50 ms. The counter snapshots_per_update counts full
// copies of the document state per update (the drag session takes one at its start, none after).
//
// The software path (OSMesa) always runs. The hardware path (the viewport's QOpenGLWidget) needs
// a display with OpenGL, e.g.
//   xvfb-run -a -s "-screen 0 1400x900x24" env QT_QPA_PLATFORM=xcb tests/bench/bench_drag
// and says why it skipped otherwise. Without a GPU, Xvfb's GLX is Mesa's llvmpipe: a CPU
// rasteriser too, so those figures are not a GPU's.
//
// dragStepInTheWindow is the whole path a user waits for: the editor's window at its default
// size with the sample open, the mouse pressed on the robot's right hand, then each step a mouse
// move posted to the viewport and the time until its frame is on screen (frameSwapped, then
// glFinish), at the default size and in a 2400×1350 window (on a screen that holds it). Its
// counters split a step: handled_ms, the move's handling (the solve, solve_ms, and the
// document's listeners); paintGL_ms; rest_ms, the remainder: the other widgets repainting,
// compose_ms (the window's composition and the swap) and finish_ms (the glFinish after);
// resolution_scale, the previews' mean fraction of the full width and height.

#include <marionette/editor/document.hpp>
#include <marionette/editor/mainwindow.hpp>
#include <marionette/editor/viewport.hpp>

#include <marionette/render/picking.hpp>

#include <QApplication>
#include <QElapsedTimer>
#include <QImage>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QOpenGLWidget>
#include <QSettings>
#include <QStandardPaths>
#include <QTimer>
#include <QWindow>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <optional>
#include <vector>

using namespace marionette;
using namespace marionette::editor;

namespace {

// The sample project with its right hand grabbed, as at the press of a drag (a drag session).
struct Grabbed {
    std::unique_ptr<Document> document;
    std::string task;
    Eigen::Vector3d start = Eigen::Vector3d::Zero();
    int step = 0;

    bool open(benchmark::State& state)
    {
        auto opened = Document::open(MainWindow::sampleProject());
        if (!opened) {
            state.SkipWithError(opened.error().message().c_str());
            return false;
        }
        document = std::move(opened.value());
        task = document->beginDrag(document->model().findLink("r_hand"), Eigen::Vector3d::Zero());
        start = document->stack().find(task)->targetPosition;
        return true;
    }
    // a hand moving to and fro in 2 mm steps, as under a dragging mouse
    void move()
    {
        const double phase = 0.002 * (step % 20 < 10 ? step % 10 : 10 - step % 10);
        ++step;
        document->dragTo(start + Eigen::Vector3d(0.0, phase, phase));
    }
};

void dragUpdate(benchmark::State& state, bool redraw, bool avoid = false)
{
    Grabbed grabbed;
    if (!grabbed.open(state))
        return;
    if (avoid) {
        // self-collision avoidance on (1 cm): the collision model is built by the first solve
        grabbed.document->cancelDrag();
        grabbed.document->setCollisionAvoidance(true, 0.01);
        grabbed.task = grabbed.document->beginDrag(grabbed.document->model().findLink("r_hand"), Eigen::Vector3d::Zero());
        grabbed.start = grabbed.document->stack().find(grabbed.task)->targetPosition;
        grabbed.move();
    }
    Viewport viewport;
    viewport.resize(960, 540);
    viewport.setDocument(grabbed.document.get());
    viewport.waitForMeshes();
    const long long snapshots = Document::snapshotCount();
    for (auto _ : state) {
        grabbed.move();
        if (redraw) {
            const QImage frame = viewport.grabFrame(true);
            benchmark::DoNotOptimize(frame.constBits());
        }
    }
    const auto& solve = grabbed.document->lastSolve();
    state.counters["solve_ms"] = solve ? solve->timeMs : 0.0;
    state.counters["snapshots_per_update"] = double(Document::snapshotCount() - snapshots) / double(std::max<std::int64_t>(1, state.iterations()));
}

void committedDrag(benchmark::State& state)
{
    auto opened = Document::open(MainWindow::sampleProject());
    if (!opened) {
        state.SkipWithError(opened.error().message().c_str());
        return;
    }
    Document& document = *opened.value();
    const int hand = document.model().findLink("r_hand");
    const long long snapshots = Document::snapshotCount();
    for (auto _ : state) {
        const std::string task = document.beginDrag(hand, Eigen::Vector3d::Zero());
        const Eigen::Vector3d start = document.stack().find(task)->targetPosition;
        for (int i = 1; i <= 5; ++i)
            document.dragTo(start + Eigen::Vector3d(0.0, 0.002 * i, 0.002 * i));
        document.commitDrag();
        document.undoStack()->undo();
    }
    state.counters["snapshots_per_drag"] = double(Document::snapshotCount() - snapshots) / double(std::max<std::int64_t>(1, state.iterations()));
}

// The viewport shown on screen with its QOpenGLWidget ready, or null with the reason given.
QOpenGLWidget* shownGlView(Viewport& viewport, benchmark::State& state)
{
    if (QGuiApplication::platformName() == QLatin1String("offscreen")) {
        state.SkipWithError("no OpenGL on the offscreen platform: run under xvfb-run -a -s \"-screen 0 1400x900x24\" "
                            "with QT_QPA_PLATFORM=xcb for the hardware path");
        return nullptr;
    }
    if (viewport.backend() != Viewport::Backend::Hardware) {
        state.SkipWithError(qPrintable(QStringLiteral("Qt cannot create an OpenGL 3.3 core context on the %1 platform")
                                           .arg(QGuiApplication::platformName())));
        return nullptr;
    }
    auto* view = viewport.findChild<QOpenGLWidget*>();
    viewport.show();
    // the first frame: a context, a renderer and the meshes' GPU copies
    QElapsedTimer waited;
    waited.start();
    while (view && (!view->isValid() || viewport.lastFrameMs() <= 0.0) && waited.elapsed() < 10000)
        QApplication::processEvents(QEventLoop::AllEvents, 50);
    if (!view || !view->isValid() || viewport.lastFrameMs() <= 0.0) {
        state.SkipWithError("the viewport's QOpenGLWidget drew no frame within 10 s");
        return nullptr;
    }
    return view;
}

void hardwareDragUpdate(benchmark::State& state, bool solve)
{
    Grabbed grabbed;
    if (!grabbed.open(state))
        return;
    Viewport viewport;
    viewport.resize(960, 540);
    viewport.setDocument(grabbed.document.get());
    viewport.waitForMeshes();
    QOpenGLWidget* view = shownGlView(viewport, state);
    if (!view)
        return;
    view->makeCurrent();
    QOpenGLFunctions* gl = view->context()->functions();
    state.SetLabel(reinterpret_cast<const char*>(gl->glGetString(GL_RENDERER)));
    view->doneCurrent();
    int swaps = 0;
    QObject::connect(view, &QOpenGLWidget::frameSwapped, [&swaps] { ++swaps; });
    viewport.setInteractive(true); // frames as during a drag with the mouse
    double paintMs = 0.0;
    for (auto _ : state) {
        // as in the editor: the edit asks for a frame (the viewport's update()), the event loop
        // paints it (paintGL, composition into the window, swap); then the GL is let finish
        const int before = swaps;
        if (solve)
            grabbed.move();
        else
            view->update();
        QElapsedTimer waiting;
        waiting.start();
        while (swaps == before && waiting.elapsed() < 5000)
            QApplication::processEvents(QEventLoop::AllEvents);
        if (swaps == before) {
            state.SkipWithError("the viewport asked for no frame, or none came within 5 s");
            break;
        }
        view->makeCurrent();
        gl->glFinish();
        view->doneCurrent();
        paintMs += viewport.lastFrameMs();
    }
    state.counters["paintGL_ms"] = state.iterations() ? paintMs / double(state.iterations()) : 0.0;
    const auto& last = grabbed.document->lastSolve();
    state.counters["solve_ms"] = solve && last ? last->timeMs : 0.0;
    viewport.hide();
}

// Runs the event loop (sleeping while there is nothing to do, as the editor's does) for `ms`.
void runEventLoop(int ms)
{
    QEventLoop loop;
    QTimer::singleShot(ms, &loop, &QEventLoop::quit);
    loop.exec();
}

// Runs the event loop until `done()` or `ms` pass; returns done().
template <typename Done> bool processUntil(Done done, int ms)
{
    QElapsedTimer waited;
    waited.start();
    while (!done() && waited.elapsed() < ms)
        runEventLoop(10);
    return done();
}

// Runs the event loop until `view` swaps a frame or `ms` pass; returns whether it did.
bool waitForFrame(QOpenGLWidget& view, int ms)
{
    QEventLoop loop;
    bool swapped = false;
    QObject::connect(&view, &QOpenGLWidget::frameSwapped, &loop, [&] {
        swapped = true;
        loop.quit();
    });
    QTimer::singleShot(ms, &loop, &QEventLoop::quit);
    loop.exec();
    return swapped;
}

// Runs the event loop until no frame has been swapped for `quietMs` (or 10 s pass).
void settle(const int& swaps, int quietMs)
{
    QElapsedTimer waited;
    waited.start();
    int seen = -1;
    while (swaps != seen && waited.elapsed() < 10000) {
        seen = swaps;
        runEventLoop(quietMs);
    }
}

// The widget pixel where `link`'s origin projects, when a press there grabs the robot (the
// sample's r_hand has no shape of its own: its origin is the fist's centre, on r_lower_arm).
std::optional<QPointF> pixelOn(const Viewport& viewport, const Document& document, int link)
{
    const auto pixel = viewport.project(document.linkInWorld(link).translation());
    if (!pixel)
        return std::nullopt;
    const auto hit = render::pickPixel(viewport.scene(), viewport.width(), viewport.height(), Eigen::Vector2d(pixel->x(), pixel->y()));
    if (!hit)
        return std::nullopt;
    return pixel;
}

void postMouse(Viewport& viewport, QEvent::Type type, const QPointF& position, Qt::MouseButtons buttons)
{
    const Qt::MouseButton button = type == QEvent::MouseMove ? Qt::NoButton : Qt::LeftButton;
    QApplication::postEvent(&viewport, new QMouseEvent(type, position, viewport.mapToGlobal(position), button, buttons, Qt::NoModifier));
}

// size: the window's; empty for its default size
void dragStepInTheWindow(benchmark::State& state, QSize size)
{
    if (QGuiApplication::platformName() == QLatin1String("offscreen")) {
        state.SkipWithError("no OpenGL on the offscreen platform: run under xvfb-run -a -s \"-screen 0 1400x900x24\" "
                            "with QT_QPA_PLATFORM=xcb");
        return;
    }
    // the window at its default size: no geometry or docks restored from a user's settings
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("MarionetteBench"));
    QSettings().clear();
    MainWindow window;
    Viewport& viewport = *window.viewport();
    if (viewport.backend() != Viewport::Backend::Hardware) {
        state.SkipWithError(qPrintable(QStringLiteral("Qt cannot create an OpenGL 3.3 core context on the %1 platform")
                                           .arg(QGuiApplication::platformName())));
        return;
    }
    if (!size.isEmpty())
        window.resize(size);
    window.show();
    if (!processUntil([&] { return window.windowHandle() && window.windowHandle()->isExposed(); }, 10000)) {
        state.SkipWithError("the editor's window was not shown within 10 s");
        return;
    }
    if (MainWindow::sampleProject().isEmpty() || !window.openFile(MainWindow::sampleProject())) {
        state.SkipWithError("the sample project did not open");
        return;
    }
    viewport.waitForMeshes();
    if (!size.isEmpty() && window.size() != size) {
        state.SkipWithError(qPrintable(QStringLiteral("the window is %1×%2, not %3×%4: the screen is too small (xvfb-run -s \"-screen 0 2560x1440x24\")")
                                           .arg(window.width()).arg(window.height()).arg(size.width()).arg(size.height())));
        return;
    }
    auto* view = viewport.findChild<QOpenGLWidget*>();
    if (!view || !processUntil([&] { return view->isValid() && viewport.lastFrameMs() > 0.0; }, 10000)) {
        state.SkipWithError("the viewport's QOpenGLWidget drew no frame within 10 s");
        return;
    }
    int swaps = 0;
    QObject::connect(view, &QOpenGLWidget::frameSwapped, [&swaps] { ++swaps; });
    settle(swaps, 300);
    view->makeCurrent();
    QOpenGLFunctions* gl = view->context()->functions();
    const QString renderer = QString::fromLatin1(reinterpret_cast<const char*>(gl->glGetString(GL_RENDERER)));
    view->doneCurrent();
    state.SetLabel(qPrintable(QStringLiteral("%1, window %2×%3, viewport %4×%5")
                                  .arg(renderer).arg(window.width()).arg(window.height()).arg(viewport.width()).arg(viewport.height())));

    // press on the right hand: the drag session starts and the panels follow the selection
    Document& document = *window.document();
    const auto grab = pixelOn(viewport, document, document.model().findLink("r_hand"));
    if (!grab) {
        state.SkipWithError("no part of the robot is under the pixel where the sample's right hand projects");
        return;
    }
    postMouse(viewport, QEvent::MouseButtonPress, *grab, Qt::LeftButton);
    if (!processUntil([&] { return viewport.toolState() == Viewport::ToolState::DraggingPoint; }, 5000)) {
        state.SkipWithError("a press on the right hand started no drag");
        return;
    }
    settle(swaps, 300);

    int step = 0;
    // the mouse to and fro in 3 px steps, as under a hand dragging slowly
    const auto position = [&] {
        const int k = step % 20 < 10 ? step % 10 : 10 - step % 10;
        ++step;
        return *grab + QPointF(3.0 * k, -3.0 * k);
    };
    std::vector<double> steps;
    double handledMs = 0.0, solveMs = 0.0, paintMs = 0.0, composeMs = 0.0, finishMs = 0.0, scale = 0.0;
    // the composition of the window (the viewport's frame and the other widgets) and the swap
    QElapsedTimer composing;
    QObject::connect(view, &QOpenGLWidget::aboutToCompose, [&composing] { composing.start(); });
    const auto dragStep = [&]() -> std::optional<double> {
        QElapsedTimer timer;
        timer.start();
        postMouse(viewport, QEvent::MouseMove, position(), Qt::LeftButton);
        // the move's handling on its own (solve, the document's signals and their listeners),
        // then the event loop until the viewport's frame is on screen
        QCoreApplication::sendPostedEvents(&viewport, QEvent::MouseMove);
        const double handled = timer.nsecsElapsed() * 1e-6;
        if (!waitForFrame(*view, 5000))
            return std::nullopt;
        const double swapped = timer.nsecsElapsed() * 1e-6;
        composeMs += composing.nsecsElapsed() * 1e-6;
        view->makeCurrent();
        gl->glFinish();
        view->doneCurrent();
        const double total = timer.nsecsElapsed() * 1e-6;
        finishMs += total - swapped;
        handledMs += handled;
        paintMs += viewport.lastFrameMs();
        scale += viewport.lastFrameScale();
        if (const auto& solve = document.lastSolve())
            solveMs += solve->timeMs;
        return total;
    };
    for (int warmUp = 0; warmUp < 5; ++warmUp)
        dragStep();
    handledMs = solveMs = paintMs = composeMs = finishMs = scale = 0.0;
    for (auto _ : state) {
        const auto ms = dragStep();
        if (!ms) {
            state.SkipWithError("a drag step drew no frame within 5 s");
            break;
        }
        steps.push_back(*ms);
    }
    postMouse(viewport, QEvent::MouseButtonRelease, *grab, Qt::NoButton);
    settle(swaps, 300);
    if (steps.empty())
        return;
    const double n = double(steps.size());
    std::sort(steps.begin(), steps.end());
    double sum = 0.0;
    for (const double ms : steps)
        sum += ms;
    state.counters["step_ms_mean"] = sum / n;
    state.counters["step_ms_median"] = steps[steps.size() / 2];
    state.counters["step_ms_p90"] = steps[std::min(steps.size() - 1, std::size_t(0.9 * n))];
    state.counters["handled_ms"] = handledMs / n;
    state.counters["solve_ms"] = solveMs / n;
    state.counters["paintGL_ms"] = paintMs / n;
    state.counters["compose_ms"] = composeMs / n;
    state.counters["resolution_scale"] = scale / n; // of the width and height, 1 = full
    state.counters["finish_ms"] = finishMs / n;
    state.counters["rest_ms"] = (sum - handledMs - paintMs) / n;
}

void solveAndSoftwareRedraw960x540(benchmark::State& state) { dragUpdate(state, true); }
void solveOnly(benchmark::State& state) { dragUpdate(state, false); }
void solveOnlyAvoiding(benchmark::State& state) { dragUpdate(state, false, true); }
void solveAndHardwareRedraw960x540(benchmark::State& state) { hardwareDragUpdate(state, true); }
void hardwareRedrawOnly960x540(benchmark::State& state) { hardwareDragUpdate(state, false); }

} // namespace

BENCHMARK(solveAndSoftwareRedraw960x540)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(solveOnly)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(solveOnlyAvoiding)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(committedDrag)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(solveAndHardwareRedraw960x540)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(hardwareRedrawOnly960x540)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(dragStepInTheWindow, defaultSize, QSize())->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(60);
// a large window on a large screen: more of the viewport's pixels, and more window to compose
BENCHMARK_CAPTURE(dragStepInTheWindow, 2400x1350, QSize(2400, 1350))->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(60);

int main(int argc, char** argv)
{
    // headless unless a platform is asked for (xcb for the hardware path)
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication application(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
