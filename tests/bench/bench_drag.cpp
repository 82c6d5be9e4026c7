// One drag update in the editor on the sample humanoid: the whole-body solve of the moved
// target plus a redraw, on the software path (OSMesa) at 960×540. Target: ≤ 50 ms.

#include <marionette/editor/document.hpp>
#include <marionette/editor/mainwindow.hpp>
#include <marionette/editor/viewport.hpp>

#include <QApplication>
#include <QImage>

#include <benchmark/benchmark.h>

#include <cstdlib>

using namespace marionette;
using namespace marionette::editor;

namespace {

void dragUpdate(benchmark::State& state, bool redraw)
{
    auto opened = Document::open(MainWindow::sampleProject());
    if (!opened) {
        state.SkipWithError(opened.error().message().c_str());
        return;
    }
    Document& document = *opened.value();
    Viewport viewport;
    viewport.resize(960, 540);
    viewport.setDocument(&document);
    viewport.waitForMeshes();
    const int hand = document.model().findLink("r_hand");
    const std::string task = document.grabLink(hand, Eigen::Vector3d::Zero(), 7);
    const Task* grabbed = document.stack().find(task);
    const Eigen::Vector3d start = grabbed->targetPosition;
    int step = 0;
    for (auto _ : state) {
        // a hand moving to and fro in 2 mm steps, as under a dragging mouse
        const double phase = 0.002 * (step % 20 < 10 ? step % 10 : 10 - step % 10);
        ++step;
        document.moveTarget(task, start + Eigen::Vector3d(0.0, phase, phase), 7);
        if (redraw) {
            const QImage frame = viewport.grabFrame(true);
            benchmark::DoNotOptimize(frame.constBits());
        }
    }
    state.counters["solve_ms"] = document.lastSolve() ? document.lastSolve()->timeMs : 0.0;
}

void solveAndSoftwareRedraw960x540(benchmark::State& state) { dragUpdate(state, true); }
void solveOnly(benchmark::State& state) { dragUpdate(state, false); }

} // namespace

BENCHMARK(solveAndSoftwareRedraw960x540)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(solveOnly)->Unit(benchmark::kMillisecond)->MinTime(1.0);

int main(int argc, char** argv)
{
    qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication application(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
