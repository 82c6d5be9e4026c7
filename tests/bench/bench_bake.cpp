// Baking speed: 10 s of the humanoid kick at 100 Hz, every frame a whole-body solve warm-started
// from the previous one (target: ≤ 0.5 s on one core). Loads the shipped sample project.

#include <marionette/bake.hpp>
#include <marionette/project.hpp>
#include <marionette/solver.hpp>

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>

using namespace marionette;

namespace {

const LoadedProject& kick()
{
    static const LoadedProject project = [] {
        auto loaded = loadProject(MARIONETTE_PROJECTS_DIR "/kid_kick.marionette");
        if (!loaded) {
            std::fprintf(stderr, "%s\n", loaded.error().message().c_str());
            std::exit(2);
        }
        return std::move(loaded.value());
    }();
    return project;
}

void bakeKick(benchmark::State& state)
{
    const LoadedProject& loaded = kick();
    const Clip& clip = loaded.project.clips.front();
    Solver solver(loaded.model);
    BakeOptions options;
    options.rate = 100.0;
    int solves = 0;
    for (auto _ : state) {
        auto baked = bakeClip(loaded.project, *loaded.model, clip, solverFunction(solver), options);
        if (!baked) {
            state.SkipWithError(baked.error().message().c_str());
            return;
        }
        solves = baked->solves;
        benchmark::DoNotOptimize(baked->positions.data());
    }
    state.counters["solves"] = solves;
    state.counters["frames"] = frameCountOf(clip, options.rate);
}
BENCHMARK(bakeKick)->Unit(benchmark::kMillisecond)->MinTime(2.0);

} // namespace

BENCHMARK_MAIN();
