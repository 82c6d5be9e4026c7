// Whole-body solves toward random hand targets, half of them out of reach, on each humanoid in
// robots/ and ../shared/robots with its default 4-level stack (tests/common/reachsweep.hpp):
// the median, 90th percentile and largest iteration count, the solves that spent their budget,
// did not settle, left a level worse than at the start or stopped off a stationary point, and
// the median solve time (wall, ms).
//
//   tests/bench/bench_reach [TARGETS_PER_ROBOT] [--gauss-newton]
//
// from the build folder; 1000 targets by default; --gauss-newton leaves the solver's Newton steps
// out (SolverOptions::newtonSteps), for comparison

#include "reachsweep.hpp"

#include <marionette/urdf.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

using namespace marionette;

int main(int argc, char** argv)
{
    int targets = 1000;
    SolverOptions options;
    for (int i = 1; i < argc; ++i) {
        if (std::string(argv[i]) == "--gauss-newton")
            options.newtonSteps = false;
        else
            targets = std::max(2, std::atoi(argv[i]));
    }
    std::printf("%-9s %6s %7s %7s %7s %8s %9s %9s %6s %9s %10s\n", "robot", "solves", "median", "p90", "max", "budget", "unsettled",
                "worse", "off-st", "converged", "median_ms");
    for (const auto& robot : test::humanoids()) {
        const std::string path = (robot.shared ? std::string(MARIONETTE_SHARED_ROBOTS_DIR) : std::string(MARIONETTE_ROBOTS_DIR)) + "/" + robot.urdf;
        if (!std::filesystem::exists(path)) {
            std::printf("%-9s missing: %s\n", robot.name.c_str(), path.c_str());
            continue;
        }
        auto loaded = loadUrdfFile(path);
        if (!loaded) {
            std::fprintf(stderr, "%s\n", loaded.error().message().c_str());
            return 2;
        }
        const auto& model = *loaded->model;
        Solver solver(loaded->model);
        std::vector<int> iterations;
        std::vector<double> times;
        int budget = 0, unsettled = 0, worse = 0, offStationary = 0, converged = 0;
        const auto list = test::handTargets(model, robot, targets / 2, 16);
        for (std::size_t i = 0; i < list.size(); ++i) {
            const auto c = test::sweepCase(solver, model, robot, list[i], options);
            iterations.push_back(c.iterations);
            times.push_back(c.timeMs);
            budget += c.status == SolveStatus::BudgetExhausted;
            unsettled += !c.settled;
            worse += c.worseLevel != 0;
            offStationary += c.descentLevel != 0;
            converged += c.status == SolveStatus::Converged;
            if (std::getenv("BENCH_REACH_VERBOSE") && (!c.settled || c.worseLevel || c.descentLevel || c.status == SolveStatus::BudgetExhausted))
                std::fprintf(stderr, "%s #%zu target %.3f %.3f %.3f: %s after %d, last motion %.2e, worse level %d, descent level %d, hand %.4f\n",
                             robot.name.c_str(), i, c.target.x(), c.target.y(), c.target.z(), std::string(toString(c.status)).c_str(), c.iterations,
                             c.lastMotion, c.worseLevel, c.descentLevel, c.handResidual);
            if ((i + 1) % 100 == 0)
                std::fprintf(stderr, "\r%s: %zu / %zu", robot.name.c_str(), i + 1, list.size());
        }
        std::fprintf(stderr, "\n");
        std::sort(iterations.begin(), iterations.end());
        std::sort(times.begin(), times.end());
        std::printf("%-9s %6zu %7d %7d %7d %8d %9d %9d %6d %9d %10.3f\n", robot.name.c_str(), list.size(), iterations[iterations.size() / 2],
                    iterations[iterations.size() * 9 / 10], iterations.back(), budget, unsettled, worse, offStationary, converged,
                    times[times.size() / 2]);
    }
    return 0;
}
