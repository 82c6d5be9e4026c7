// Whole-body solver speed on the bundled humanoid, the stack of the issue (4 levels: left sole as
// base with the right sole's pose pinned | centre of mass x/y over the support | both hands'
// positions | rest pose). Each benchmark reports the median and 90th percentile of single solves
// in this thread's CPU time (the machine is shared; wall time would count other processes).
//
//   tests/bench/bench_wholebody            (from the build folder)

#include "humanoidstack.hpp"

#include <marionette/solver.hpp>
#include <marionette/urdf.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <iostream>
#include <vector>

using namespace marionette;

namespace {

std::shared_ptr<const Model> kid()
{
    static const auto model = [] {
        auto loaded = loadUrdfFile(MARIONETTE_ROBOTS_DIR "/kid/kid.urdf");
        if (!loaded) {
            std::cerr << loaded.error().message() << "\n";
            std::abort();
        }
        return loaded->model;
    }();
    return model;
}

// the stack with the hands where a squat of depth a puts them
TaskStack humanoidStack(const Model& model, double squat)
{
    const auto [left, right] = test::squatHands(model, squat);
    return test::humanoidStack(model, left, right);
}

double cpuMs()
{
    timespec now{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
    return 1e3 * double(now.tv_sec) + 1e-6 * double(now.tv_nsec);
}

void report(benchmark::State& state, std::vector<double>& times, double worstResidual, double iterations, long solves)
{
    std::sort(times.begin(), times.end());
    state.counters["median_cpu_ms"] = times[times.size() / 2];
    state.counters["p90_cpu_ms"] = times[times.size() * 9 / 10];
    state.counters["max_cpu_ms"] = times.back();
    state.counters["iterations"] = iterations / double(solves);
    state.counters["worst_task_residual_m"] = worstResidual; // of the levels 1–3
}

double worstMetricResidual(const SolveResult& result)
{
    double worst = 0.0;
    for (const TaskReport& task : result.tasks)
        if (task.level < 4)
            worst = std::max(worst, task.residual);
    return worst;
}

} // namespace

// 1 cm steps of the left hand's target around a 5 cm square, each solve warm-started from the
// previous converged pose (what the editor does on every mouse move)
static void BM_HandStep1cm(benchmark::State& state)
{
    const auto model = kid();
    Solver solver(model);
    TaskStack stack = humanoidStack(*model, 0.4);
    auto converged = solver.solve(stack, Eigen::VectorXd::Zero(model->dofCount()));
    Eigen::VectorXd q = converged->q;
    const Eigen::Vector3d directions[] = {{0.01, 0, 0}, {0, 0.01, 0}, {-0.01, 0, 0}, {0, -0.01, 0}};
    std::vector<double> times;
    double worst = 0.0, iterations = 0.0;
    long step = 0;
    for (auto _ : state) {
        stack.tasks[2].targetPosition += directions[(step / 5) % 4];
        ++step;
        const double start = cpuMs();
        const auto result = solver.solve(stack, q);
        times.push_back(cpuMs() - start);
        q = result->q;
        worst = std::max(worst, worstMetricResidual(*result));
        iterations += result->iterations;
        benchmark::DoNotOptimize(q.data());
    }
    report(state, times, worst, iterations, step);
}
BENCHMARK(BM_HandStep1cm)->Unit(benchmark::kMillisecond)->Iterations(2000);

// from the zero pose to a crouch (hands where a squat of 0.5 rad puts them)
static void BM_ZeroToCrouch(benchmark::State& state)
{
    const auto model = kid();
    Solver solver(model);
    const TaskStack stack = humanoidStack(*model, 0.5);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model->dofCount());
    std::vector<double> times;
    double worst = 0.0, iterations = 0.0;
    long solves = 0;
    for (auto _ : state) {
        const double start = cpuMs();
        const auto result = solver.solve(stack, zero);
        times.push_back(cpuMs() - start);
        worst = std::max(worst, worstMetricResidual(*result));
        iterations += result->iterations;
        ++solves;
        benchmark::DoNotOptimize(result->q.data());
    }
    report(state, times, worst, iterations, solves);
}
BENCHMARK(BM_ZeroToCrouch)->Unit(benchmark::kMillisecond)->Iterations(300);

BENCHMARK_MAIN();
