// One drag update in the editor on the sample humanoid: the whole-body solve of the moved
// target plus a redraw at 960×540. Target: ≤ 50 ms. The counter snapshots_per_update counts full
// copies of the document state per update (the drag session takes one at its start, none after).
//
// The software path (OSMesa) always runs. The hardware path (the viewport's QOpenGLWidget) needs
// a display with OpenGL, e.g.
//   xvfb-run -a -s "-screen 0 1400x900x24" env QT_QPA_PLATFORM=xcb tests/bench/bench_drag
// and says why it skipped otherwise. Without a GPU, Xvfb's GLX is Mesa's llvmpipe: a CPU
// rasteriser too, so those figures are not a GPU's.

#include <marionette/editor/document.hpp>
#include <marionette/editor/mainwindow.hpp>
#include <marionette/editor/viewport.hpp>

#include <QApplication>
#include <QElapsedTimer>
#include <QImage>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QOpenGLWidget>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <memory>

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

void dragUpdate(benchmark::State& state, bool redraw)
{
    Grabbed grabbed;
    if (!grabbed.open(state))
        return;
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

void solveAndSoftwareRedraw960x540(benchmark::State& state) { dragUpdate(state, true); }
void solveOnly(benchmark::State& state) { dragUpdate(state, false); }
void solveAndHardwareRedraw960x540(benchmark::State& state) { hardwareDragUpdate(state, true); }
void hardwareRedrawOnly960x540(benchmark::State& state) { hardwareDragUpdate(state, false); }

} // namespace

BENCHMARK(solveAndSoftwareRedraw960x540)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(solveOnly)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(solveAndHardwareRedraw960x540)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(hardwareRedrawOnly960x540)->Unit(benchmark::kMillisecond)->MinTime(2.0);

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
