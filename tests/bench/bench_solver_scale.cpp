// How one solver iteration grows with the robot: a chain of N revolute joints (0.01 m apart, all
// about z) whose tip is turned a quarter turn about z (level 1) above a rest pose of N rows
// (level 2): the dense decompositions of the rest-pose level dominate, about N³. Each run is one
// iteration with no time budget, timed in this thread's CPU time. The counter `madds_per_ms` is
// the rate in the solver's own cost model (svdCost in engine/src/solver.cpp): the solver's
// kMultiplyAddsPerMs, which decides what fits in a time budget, is set below the slowest rate
// seen here on a loaded machine.
//
//   tests/bench/bench_solver_scale         (from the build folder)

#include <marionette/solver.hpp>
#include <marionette/urdf.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <string>

using namespace marionette;

namespace {

std::shared_ptr<const Model> chain(int joints)
{
    std::string xml = "<robot name=\"chain\">";
    for (int i = 0; i <= joints; ++i) {
        xml += "<link name=\"l" + std::to_string(i) + "\"/>";
        if (i > 0)
            xml += "<joint name=\"j" + std::to_string(i) + "\" type=\"revolute\"><parent link=\"l" + std::to_string(i - 1) + "\"/><child link=\"l" +
                   std::to_string(i) + "\"/><origin xyz=\"0 0 0.01\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
    }
    xml += "</robot>";
    auto loaded = loadUrdfString(xml, "chain.urdf", ".", UrdfOptions{});
    if (!loaded) {
        std::cerr << loaded.error().message() << "\n";
        std::abort();
    }
    return loaded->model;
}

double cpuMs()
{
    timespec now{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
    return 1e3 * double(now.tv_sec) + 1e-6 * double(now.tv_nsec);
}

// the solver's cost model of one pass of each level (kept in step with solver.cpp)
double svdCost(double rows, double cols)
{
    const double small = std::min(rows, cols), large = std::max(rows, cols);
    return 2.0 * large * small * small + 4.0 * small * small * small;
}

void oneIteration(benchmark::State& state)
{
    const int n = int(state.range(0));
    const auto model = chain(n);
    TaskStack stack;
    Task tip;
    tip.id = "tip";
    tip.kind = TaskKind::Orientation;
    tip.level = 1;
    tip.link = model->linkCount() - 1;
    tip.targetOrientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * 3.141592653589793, Eigen::Vector3d::UnitZ()));
    Task rest;
    rest.id = "rest";
    rest.kind = TaskKind::Posture;
    rest.level = 2;
    rest.weight = 0.1;
    rest.restPose = Eigen::VectorXd::Constant(n, 0.1);
    stack.tasks = {tip, rest};
    SolverOptions options;
    options.maxIterations = 1;
    Solver solver(model);
    double total = 0.0;
    long runs = 0;
    for (auto _ : state) {
        const double before = cpuMs();
        auto result = solver.solve(stack, Eigen::VectorXd::Zero(n), options);
        total += cpuMs() - before;
        ++runs;
        benchmark::DoNotOptimize(result);
    }
    // one pass of each level, as Workspace::Group::estimate counts it
    auto pass = [](double m, double r, double n) {
        const double nullity = m > 0 && n - m > 0 && n - m < r ? n - m : 0.0;
        double cost = m * m * n + 2.0 * r * m * n + svdCost(r, n);
        if (nullity > 0)
            cost = std::max(cost, m * m * n + n * nullity * m + r * n * nullity + svdCost(r, nullity));
        return cost;
    };
    const double cost = pass(0, 3, n) + pass(3, n, n);
    state.counters["cpu_ms"] = total / double(runs);
    state.counters["madds_per_ms"] = cost / (total / double(runs));
}

} // namespace

BENCHMARK(oneIteration)->Arg(100)->Arg(200)->Arg(400)->Arg(800)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
