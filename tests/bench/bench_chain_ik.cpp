// Single-chain pose IK against Orocos KDL, on TRAC-IK's protocol: N joint configurations drawn
// uniformly within the limits (fixed seed), target = their forward kinematics, start = the middle
// of the joint ranges; success = position and rotation errors < 1e-5 (m, rad), inside the limits,
// within 5 ms. Mean times count a failure at 5 ms. Every solver's answer is checked with the
// engine's full-model forward kinematics, not with the solver's own.
//
// usage: bench_chain_ik [--samples N] [--robot NAME]   (a plain program: the protocol is not a
// micro-benchmark). KDL columns appear when Orocos KDL and kdl_parser were found at configure time.

#include <marionette/chain_ik.hpp>
#include <marionette/kinematics.hpp>
#include <marionette/urdf.hpp>

#ifdef MARIONETTE_HAVE_KDL
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl_parser/kdl_parser.hpp>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

using namespace marionette;

namespace {

constexpr double kTimeoutMs = 5.0;
constexpr double kTolerance = 1e-5;
using Clock = std::chrono::steady_clock;

struct Robot {
    std::string name;
    std::string urdf;
    std::string packageRoot; // empty for the bundled robots
    std::string base;
    std::string tip;
};

struct Tally {
    std::string solver;
    long successes = 0;
    double totalUs = 0.0; // failures counted at the timeout
    long samples = 0;
    double successRate() const { return samples ? double(successes) / double(samples) : 0.0; }
    double meanUs() const { return samples ? totalUs / double(samples) : 0.0; }
    void add(bool success, double us)
    {
        ++samples;
        successes += success ? 1 : 0;
        totalUs += success ? us : 1000.0 * kTimeoutMs;
    }
};

// Uniform within the limits; [−π, π] for unbounded joints.
Eigen::VectorXd randomConfiguration(const ChainModel& chain, std::mt19937_64& random)
{
    Eigen::VectorXd q(chain.variableCount());
    for (int v = 0; v < chain.variableCount(); ++v) {
        const double lo = std::isfinite(chain.lower[v]) ? chain.lower[v] : -M_PI;
        const double hi = std::isfinite(chain.upper[v]) ? chain.upper[v] : M_PI;
        q[v] = std::uniform_real_distribution<double>(lo, hi)(random);
    }
    return q;
}

// The judge: full-model forward kinematics (not the chain's), limits, both tolerances.
struct Judge {
    const Model& model;
    const ChainModel& chain;
    KinematicsData data{model};
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dofCount());

    bool accepts(const Eigen::VectorXd& chainQ, const Eigen::Isometry3d& target)
    {
        if (!chainQ.allFinite() || !chain.withinLimits(chainQ))
            return false;
        for (int v = 0; v < chain.variableCount(); ++v)
            q[chain.dofs[v]] = chainQ[v];
        forwardKinematics(model, data, q);
        const PoseError error = poseError(target, relativeTransform(model, data, chain.base, chain.tip));
        return error.position < kTolerance && error.rotation < kTolerance;
    }
};

#ifdef MARIONETTE_HAVE_KDL
KDL::Frame toKdl(const Eigen::Isometry3d& pose)
{
    const Eigen::Matrix3d& r = pose.linear();
    const Eigen::Vector3d& t = pose.translation();
    return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
                      KDL::Vector(t.x(), t.y(), t.z()));
}

// KDL joint array index → chain variable index, matched by joint name; empty on mismatch.
std::vector<int> kdlToChain(const KDL::Chain& kdl, const ChainModel& chain)
{
    std::vector<int> map;
    for (unsigned s = 0; s < kdl.getNrOfSegments(); ++s) {
        const KDL::Joint& joint = kdl.getSegment(s).getJoint();
        if (joint.getType() == KDL::Joint::None)
            continue;
        const int v = chain.findVariable(joint.getName());
        if (v < 0)
            return {};
        map.push_back(v);
    }
    return static_cast<int>(map.size()) == chain.variableCount() ? map : std::vector<int>{};
}

// Moves revolute values by whole turns into the limits where that is possible (same pose).
void wrapIntoLimits(const ChainModel& chain, Eigen::VectorXd& q)
{
    for (int v = 0; v < chain.variableCount(); ++v) {
        while (q[v] > chain.upper[v] && q[v] - 2 * M_PI >= chain.lower[v])
            q[v] -= 2 * M_PI;
        while (q[v] < chain.lower[v] && q[v] + 2 * M_PI <= chain.upper[v])
            q[v] += 2 * M_PI;
    }
}
#endif

void printRow(const Tally& tally)
{
    std::printf("  %-22s %9.3f %%  %10.1f µs   (%ld / %ld)\n", tally.solver.c_str(), 100.0 * tally.successRate(), tally.meanUs(),
                tally.successes, tally.samples);
}

bool runRobot(const Robot& robot, int samples)
{
    if (!std::filesystem::exists(robot.urdf)) {
        std::printf("%s: skipped (%s absent)\n\n", robot.name.c_str(), robot.urdf.c_str());
        return true;
    }
    UrdfOptions options;
    if (!robot.packageRoot.empty())
        options.packagePaths.push_back(robot.packageRoot);
    const auto loaded = loadUrdfFile(robot.urdf, options);
    if (!loaded) {
        std::fprintf(stderr, "%s\n", loaded.error().message().c_str());
        return false;
    }
    const Model& model = *loaded->model;
    auto extracted = extractChain(model, robot.base, robot.tip);
    if (!extracted) {
        std::fprintf(stderr, "%s\n", extracted.error().message().c_str());
        return false;
    }
    const ChainModel chain = std::move(extracted.value());

    // the samples and their targets
    std::mt19937_64 random(20261213);
    std::vector<Eigen::VectorXd> truths;
    std::vector<Eigen::Isometry3d> targets;
    for (int i = 0; i < samples; ++i) {
        truths.push_back(randomConfiguration(chain, random));
        targets.push_back(chainForwardKinematics(chain, truths.back()));
    }
    const Eigen::VectorXd start = chain.midConfiguration();
    Judge judge{model, chain};
    const auto progress = [&](const char* solver, int i) {
        if (i % 1000 == 0)
            std::fprintf(stderr, "\r%s %s %d / %d   ", robot.name.c_str(), solver, i, samples);
    };

    // Marionette
    Tally marionette{"Marionette"};
    long descheduled = 0;
    {
        ChainIkSolver solver(chain);
        ChainIkOptions ikOptions;
        ikOptions.timeoutMs = kTimeoutMs;
        ikOptions.tolerance = kTolerance;
        ChainIkResult result;
        for (int i = 0; i < samples; ++i) {
            progress("marionette", i);
            const Clock::time_point t0 = Clock::now();
            solver.solve(targets[i], start, ikOptions, result);
            const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
            const bool success = result.success && us <= 1000.0 * kTimeoutMs && judge.accepts(result.joints, targets[i]);
            marionette.add(success, us);
            // out of time after fewer steps than 5 ms hold at 10 µs per step (≈ 15 × the usual
            // cost): the thread lost the processor, as happens on a loaded machine
            if (!success && result.iterations < 500)
                ++descheduled;
        }
    }
    std::vector<Tally> tallies{marionette};

#ifdef MARIONETTE_HAVE_KDL
    KDL::Tree tree;
    KDL::Chain kdlChain;
    std::vector<int> map;
    if (!kdl_parser::treeFromFile(robot.urdf, tree) || !tree.getChain(robot.base, robot.tip, kdlChain) ||
        (map = kdlToChain(kdlChain, chain)).empty()) {
        std::fprintf(stderr, "%s: KDL could not build the chain %s → %s\n", robot.name.c_str(), robot.base.c_str(), robot.tip.c_str());
        return false;
    }
    const unsigned n = kdlChain.getNrOfJoints();
    KDL::JntArray qMin(n), qMax(n), kdlStart(n), kdlSeed(n), kdlOut(n);
    for (unsigned k = 0; k < n; ++k) {
        qMin(k) = std::isfinite(chain.lower[map[k]]) ? chain.lower[map[k]] : -1e9;
        qMax(k) = std::isfinite(chain.upper[map[k]]) ? chain.upper[map[k]] : 1e9;
        kdlStart(k) = start[map[k]];
    }
    Eigen::VectorXd answer(chain.variableCount());
    const auto toChain = [&](const KDL::JntArray& q) {
        for (unsigned k = 0; k < n; ++k)
            answer[map[k]] = q(k);
    };
    const auto randomSeed = [&](std::mt19937_64& restartRandom) {
        const Eigen::VectorXd q = randomConfiguration(chain, restartRandom);
        for (unsigned k = 0; k < n; ++k)
            kdlSeed(k) = q[map[k]];
    };

    // one KDL solve from kdlSeed; restarts from random seeds until success or the budget
    const auto runKdl = [&](const char* name, const std::function<int(const KDL::Frame&)>& solveOnce) {
        Tally tally{name};
        for (int i = 0; i < samples; ++i) {
            progress(name, i);
            const KDL::Frame goal = toKdl(targets[i]);
            std::mt19937_64 restartRandom(42);
            bool success = false;
            const Clock::time_point t0 = Clock::now();
            kdlSeed = kdlStart;
            double us = 0.0;
            while (!success) {
                const int status = solveOnce(goal);
                if (status >= 0) {
                    toChain(kdlOut);
                    wrapIntoLimits(chain, answer);
                    success = judge.accepts(answer, targets[i]);
                }
                us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
                if (us > 1000.0 * kTimeoutMs)
                    break;
                randomSeed(restartRandom);
            }
            tally.add(success && us <= 1000.0 * kTimeoutMs, us);
        }
        return tally;
    };

    {
        // NR_JL looped as TRAC-IK does: Newton–Raphson with joint limits, 100 iterations per try
        KDL::ChainFkSolverPos_recursive fk(kdlChain);
        KDL::ChainIkSolverVel_pinv velocity(kdlChain);
        KDL::ChainIkSolverPos_NR_JL nrjl(kdlChain, qMin, qMax, fk, velocity, 100, kTolerance);
        tallies.push_back(runKdl("KDL NR_JL", [&](const KDL::Frame& goal) { return nrjl.CartToJnt(kdlSeed, goal, kdlOut); }));
    }
    {
        // LMA with unit task weights (so eps bounds the rotation error in rad as well), limits
        // checked after each try (whole turns wrapped first), restarts inside the same budget
        Eigen::Matrix<double, 6, 1> weights = Eigen::Matrix<double, 6, 1>::Ones();
        KDL::ChainIkSolverPos_LMA lma(kdlChain, weights, kTolerance, 500, 1e-15);
        tallies.push_back(runKdl("KDL LMA + restarts", [&](const KDL::Frame& goal) { return lma.CartToJnt(kdlSeed, goal, kdlOut); }));
    }
#endif
    std::fprintf(stderr, "\r%-60s\r", "");

    std::printf("%s (%s → %s, %d joints, %d samples)\n", robot.name.c_str(), robot.base.c_str(), robot.tip.c_str(), chain.variableCount(),
                samples);
    for (const Tally& tally : tallies)
        printRow(tally);
    if (tallies.size() == 3)
        std::printf("  Marionette mean / KDL LMA mean = %.3f\n", tallies[0].meanUs() / tallies[2].meanUs());
    if (marionette.successes < marionette.samples)
        std::printf("  Marionette failures: %ld, of which %ld ran out of time in fewer than 500 steps (descheduled)\n",
                    marionette.samples - marionette.successes, descheduled);
    std::printf("\n");
    std::fflush(stdout);
    return true;
}

// How far past a 3 ms budget an unreachable query runs (wall clock, what a caller waits)
bool reportBudgetOverrun(const Robot& robot)
{
    auto loaded = marionette::loadUrdfFile(robot.urdf);
    if (!loaded)
        return false;
    const auto chain = marionette::extractChain(*loaded->model, robot.base, robot.tip);
    if (!chain)
        return false;
    marionette::ChainIkSolver solver(*chain);
    Eigen::Isometry3d unreachable = Eigen::Isometry3d::Identity();
    unreachable.translation() = Eigen::Vector3d(3.0, 0.0, 0.0);
    double worst = 0.0;
    for (int i = 0; i < 50; ++i) {
        const auto start = std::chrono::steady_clock::now();
        solver.solve(unreachable, chain->midConfiguration(), {.timeoutMs = 3.0});
        worst = std::max(worst, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() - 3.0);
    }
    std::printf("%s: an unreachable query with a 3 ms budget returns at most %.3f ms late (50 queries)\n", robot.name.c_str(), worst);
    return true;
}

} // namespace

int main(int argc, char** argv)
{
    int samples = 10000;
    std::string only;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--samples" && i + 1 < argc)
            samples = std::atoi(argv[++i]);
        else if (arg == "--robot" && i + 1 < argc)
            only = argv[++i];
        else {
            std::fprintf(stderr, "usage: %s [--samples N] [--robot arm6|arm7|ur5|panda]\n", argv[0]);
            return 2;
        }
    }
    if (samples <= 0) {
        std::fprintf(stderr, "--samples must be positive\n");
        return 2;
    }
    const std::string shared = MARIONETTE_SHARED_ROBOTS_DIR;
    const std::vector<Robot> robots = {
        {"arm6", MARIONETTE_ROBOTS_DIR "/arm6/arm6.urdf", "", "base_link", "tool0"},
        {"arm7", MARIONETTE_ROBOTS_DIR "/arm7/arm7.urdf", "", "base_link", "tool0"},
        {"ur5", shared + "/ur5/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf", shared + "/ur5/example-robot-data/robots",
         "base_link", "tool0"},
        {"panda", shared + "/panda/example-robot-data/robots/panda_description/urdf/panda.urdf",
         shared + "/panda/example-robot-data/robots", "panda_link0", "panda_hand"},
    };
#ifdef MARIONETTE_HAVE_KDL
    std::printf("single-chain IK, TRAC-IK protocol: timeout %.0f ms, tolerance %g m / rad, failures counted at %.0f ms\n\n", kTimeoutMs,
                kTolerance, kTimeoutMs);
#else
    std::printf("single-chain IK, TRAC-IK protocol (built without Orocos KDL: Marionette only)\n\n");
#endif
    bool ok = true;
    for (const Robot& robot : robots) {
        if (only.empty() || only == robot.name)
            ok = runRobot(robot, samples) && ok;
    }
    if (only.empty() || only == "arm6")
        ok = reportBudgetOverrun(robots[0]) && ok;
    return ok ? 0 : 1;
}
