// One frame of playback in the editor on the sample humanoid's wave (task-space segments): the
// time moves one frame, the targets are interpolated, the whole body is solved, every panel
// updates and the viewport draws the frame at 960×540 (software path, OSMesa). A clip at 30 fps
// plays in real time while a frame costs less than 33 ms.
//
//   QT_QPA_PLATFORM=offscreen tests/bench/bench_playback

#include <marionette/editor/document.hpp>
#include <marionette/editor/mainwindow.hpp>
#include <marionette/editor/viewport.hpp>

#include <marionette/bake.hpp>

#include <QApplication>

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

using namespace marionette;
using namespace marionette::editor;

namespace {

void playbackFrame(benchmark::State& state, bool redraw)
{
    MainWindow window;
    window.resize(1280, 860);
    window.show();
    if (!window.openFile(MainWindow::sampleProject())) {
        state.SkipWithError("the sample project does not open");
        return;
    }
    window.viewport()->waitForMeshes();
    window.viewport()->resize(960, 540);
    Document& document = *window.document();
    const Clip& clip = *document.currentClip();
    const double frame = 1.0 / clip.frameRate;
    int index = 0;
    int solved = 0;
    for (auto _ : state) {
        const double time = std::fmod(++index * frame, clip.duration);
        document.setCurrentTime(time);
        QApplication::processEvents(); // the panels' and the timeline's updates
        if (redraw) {
            const QImage image = window.viewport()->grabFrame(true);
            benchmark::DoNotOptimize(image.constBits());
        }
        solved += solvedAt(clip, time) ? 1 : 0;
    }
    state.counters["solved_fraction"] = double(solved) / std::max<std::int64_t>(1, state.iterations());
    state.counters["frame_budget_ms"] = 1000.0 * frame;
}

void BM_PlaybackFrame(benchmark::State& state) { playbackFrame(state, true); }
void BM_PlaybackSolveOnly(benchmark::State& state) { playbackFrame(state, false); }

} // namespace

BENCHMARK(BM_PlaybackFrame)->Unit(benchmark::kMillisecond)->Iterations(216);
BENCHMARK(BM_PlaybackSolveOnly)->Unit(benchmark::kMillisecond)->Iterations(216);

int main(int argc, char** argv)
{
    qputenv("QT_QPA_PLATFORM", qgetenv("QT_QPA_PLATFORM").isEmpty() ? QByteArray("offscreen") : qgetenv("QT_QPA_PLATFORM"));
    QApplication application(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
