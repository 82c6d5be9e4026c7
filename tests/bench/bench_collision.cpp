// Self-collision costs on the bundled humanoid and on the largest robot of ../shared/robots
// (iCub, 56 links, collision meshes): building the collision model (hulls, FCL objects and the
// pair analysis over 3000 random configurations), one distance query of every checked pair
// within the influence distance (what avoidance adds to each solve), and a whole-body solve of
// the humanoid's 4-level stack with and without avoidance.
//
//   tests/bench/bench_collision            (from the build folder)

#include "humanoidstack.hpp"

#include <marionette/avoidance.hpp>
#include <marionette/collision.hpp>
#include <marionette/render/meshpoints.hpp>
#include <marionette/setup.hpp>
#include <marionette/solver.hpp>
#include <marionette/urdf.hpp>

#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <random>

using namespace marionette;

namespace {

const char* icubPath = MARIONETTE_SHARED_ROBOTS_DIR "/icub/example-robot-data/robots/icub_description/robots/icub.urdf";

std::shared_ptr<const Model> load(const std::string& path)
{
    auto loaded = loadUrdfFile(path);
    if (!loaded) {
        std::cerr << loaded.error().message() << "\n";
        std::abort();
    }
    return loaded->model;
}

std::shared_ptr<const Model> robot(int which)
{
    static const auto kid = load(MARIONETTE_ROBOTS_DIR "/kid/kid.urdf");
    static const auto icub = std::filesystem::exists(icubPath) ? load(icubPath) : nullptr;
    return which == 0 ? kid : icub;
}

CollisionBuildOptions buildOptions()
{
    CollisionBuildOptions options;
    options.readMesh = render::meshPointsReader();
    return options;
}

std::shared_ptr<const CollisionModel> collisionOf(int which)
{
    static std::shared_ptr<const CollisionModel> models[2];
    if (!models[which])
        models[which] = std::make_shared<const CollisionModel>(buildCollisionModel(*robot(which), buildOptions()).value());
    return models[which];
}

void BM_BuildCollisionModel(benchmark::State& state)
{
    const auto model = robot(int(state.range(0)));
    if (!model) {
        state.SkipWithError("../shared/robots is absent");
        return;
    }
    int shapes = 0, checked = 0;
    for (auto _ : state) {
        auto built = buildCollisionModel(*model, buildOptions());
        shapes = int(built->shapes.size());
        checked = built->enabledPairCount();
        benchmark::DoNotOptimize(built);
    }
    state.counters["shapes"] = shapes;
    state.counters["checked_pairs"] = checked;
    state.SetLabel(model->name);
}
BENCHMARK(BM_BuildCollisionModel)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

// placeShapes + pairDistances within 5 cm at random configurations: the avoidance's added cost
// in each round of a solve
void BM_DistanceQuery(benchmark::State& state)
{
    const auto model = robot(int(state.range(0)));
    if (!model) {
        state.SkipWithError("../shared/robots is absent");
        return;
    }
    const auto collision = collisionOf(int(state.range(0)));
    KinematicsData data(*model);
    CollisionData workspace(*collision);
    std::vector<PairDistance> distances;
    std::mt19937 random(3);
    std::vector<Eigen::VectorXd> poses;
    for (int i = 0; i < 64; ++i) {
        Eigen::VectorXd q = model->midConfiguration();
        for (int d = 0; d < q.size(); ++d)
            q[d] += std::uniform_real_distribution<double>(-0.3, 0.3)(random);
        poses.push_back(model->clamp(q));
    }
    std::size_t i = 0, found = 0;
    for (auto _ : state) {
        forwardKinematics(*model, data, poses[i++ % poses.size()]);
        placeShapes(*collision, data, workspace);
        pairDistances(*collision, workspace, 0.05, distances);
        found += distances.size();
    }
    state.counters["pairs_within_5cm"] = double(found) / double(state.iterations());
    state.counters["checked_pairs"] = collision->enabledPairCount();
    state.SetLabel(model->name);
}
BENCHMARK(BM_DistanceQuery)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// the humanoid's 4-level stack from the zero pose, hands at a squat's reach: plain and avoiding
void BM_HumanoidSolve(benchmark::State& state)
{
    const auto model = robot(0);
    const auto [left, right] = test::squatHands(*model, 0.3);
    const TaskStack stack = test::humanoidStack(*model, left, right);
    const Eigen::VectorXd seed = Eigen::VectorXd::Zero(model->dofCount());
    Solver plain(model);
    AvoidingSolver avoiding(model, collisionOf(0), AvoidanceSettings{});
    int iterations = 0, rounds = 0;
    for (auto _ : state) {
        auto solved = state.range(0) ? avoiding.solve(stack, seed) : plain.solve(stack, seed);
        iterations += solved->iterations;
        rounds += state.range(0) ? avoiding.closest().rounds : 1;
    }
    state.counters["solver_iterations"] = double(iterations) / double(state.iterations());
    state.counters["solves_per_call"] = double(rounds) / double(state.iterations());
    state.SetLabel(state.range(0) ? "with avoidance" : "without avoidance");
}
BENCHMARK(BM_HumanoidSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// A hand dragged into the chest, the robot fresh from its URDF (its default stack and ready
// pose): 40 steps from the hand's rest position to the torso's origin, each solved from the last,
// as the editor's drag does, without and with avoidance (its constraints below the feet's pins).
// Per step: time, solver iterations, and what avoidance adds per iteration.
void BM_DragIntoChest(benchmark::State& state)
{
    const int which = int(state.range(0));
    const bool avoid = state.range(1) != 0;
    const auto model = robot(which);
    if (!model) {
        state.SkipWithError("../shared/robots is absent");
        return;
    }
    SetupOptions setupOptions;
    setupOptions.readMesh = render::meshPointsReader();
    const RobotSetup setup = setupRobot(*model, nullptr, setupOptions);
    TaskStack stack = setup.stack.stack;
    Task* hand = nullptr;
    for (Task& task : stack.tasks)
        if (task.link == setup.roles.rightHand && task.kind != TaskKind::LoopClosure)
            hand = &task;
    const int torso = setup.roles.trunk;
    if (!hand || torso < 0) {
        state.SkipWithError("no right hand task or trunk");
        return;
    }
    KinematicsData data(*model);
    forwardKinematics(*model, data, setup.restPose);
    const Eigen::Vector3d from = hand->targetPosition;
    const Eigen::Vector3d to = relativeTransform(*model, data, hand->base, torso).translation();
    Solver plain(model);
    AvoidanceSettings settings;
    settings.supportLinks = supportLinksOf(setup.roles);
    AvoidingSolver avoiding(model, collisionOf(which), settings);
    constexpr int steps = 40;
    long iterations = 0, solves = 0, exhausted = 0;
    double spentMs = 0.0;
    for (auto _ : state) {
        const auto start = std::chrono::steady_clock::now();
        Eigen::VectorXd q = setup.restPose;
        for (int step = 1; step <= steps; ++step) {
            hand->targetPosition = from + (to - from) * (double(step) / steps);
            auto solved = avoid ? avoiding.solve(stack, q, setup.stack.options) : plain.solve(stack, q, setup.stack.options);
            q = solved->q;
            iterations += solved->iterations;
            exhausted += solved->status == SolveStatus::BudgetExhausted;
            ++solves;
        }
        spentMs += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
    state.counters["ms_per_step"] = spentMs / double(solves);
    state.counters["us_per_iteration"] = 1e3 * spentMs / double(iterations);
    state.counters["iterations_per_step"] = double(iterations) / double(solves);
    state.counters["budget_spent_steps"] = double(exhausted) / double(state.iterations());
    state.SetLabel(model->name + (avoid ? ", with avoidance" : ", without avoidance"));
}
BENCHMARK(BM_DragIntoChest)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMillisecond)->Iterations(3);

} // namespace

BENCHMARK_MAIN();
