// Kinematics speed on the bundled humanoid: world placement of all links plus a 6 × nDoF
// Jacobian, and the centre of mass with its Jacobian (targets: ≤ 2 µs each).

#include <marionette/kinematics.hpp>
#include <marionette/urdf.hpp>

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <random>

using namespace marionette;

namespace {

const Model& humanoid()
{
    static const std::shared_ptr<const Model> model = [] {
        auto loaded = loadUrdfFile(MARIONETTE_ROBOTS_DIR "/kid/kid.urdf");
        if (!loaded) {
            fprintf(stderr, "%s\n", loaded.error().message().c_str());
            std::exit(2);
        }
        return loaded->model;
    }();
    return *model;
}

std::vector<Eigen::VectorXd> configurations(const Model& model, int count)
{
    std::mt19937 random(1);
    std::vector<Eigen::VectorXd> qs;
    for (int i = 0; i < count; ++i) {
        Eigen::VectorXd q(model.dofCount());
        for (int d = 0; d < model.dofCount(); ++d) {
            const JointLimits& limits = model.joints[model.dofJoints[d]].limits;
            q[d] = std::uniform_real_distribution<double>(limits.lower, limits.upper)(random);
        }
        qs.push_back(q);
    }
    return qs;
}

// forward kinematics + world placement of all links + 6 × nDoF Jacobian (left sole → right hand)
void placementAndFrameJacobian(benchmark::State& state)
{
    const Model& model = humanoid();
    KinematicsData data(model);
    const auto qs = configurations(model, 64);
    const int base = model.findLink("l_sole");
    const int tip = model.findLink("r_hand");
    const Anchor anchor{base, Eigen::Isometry3d::Identity()};
    Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, model.dofCount());
    std::size_t i = 0;
    for (auto _ : state) {
        forwardKinematics(model, data, qs[i++ % qs.size()]);
        placeInWorld(model, data, anchor);
        frameJacobian(model, data, base, tip, Eigen::Vector3d::Zero(), jacobian);
        benchmark::DoNotOptimize(jacobian.data());
        benchmark::DoNotOptimize(data.linkInWorld.data());
    }
}
BENCHMARK(placementAndFrameJacobian);

// centre of mass and its Jacobian seen from the left sole, forward kinematics included
void centerOfMassAndJacobian(benchmark::State& state)
{
    const Model& model = humanoid();
    KinematicsData data(model);
    const auto qs = configurations(model, 64);
    const int base = model.findLink("l_sole");
    Eigen::Matrix3Xd jacobian(3, model.dofCount());
    std::size_t i = 0;
    for (auto _ : state) {
        forwardKinematics(model, data, qs[i++ % qs.size()]);
        Eigen::Vector3d com = centerOfMass(model, data, base);
        centerOfMassJacobian(model, data, base, jacobian);
        benchmark::DoNotOptimize(com.data());
        benchmark::DoNotOptimize(jacobian.data());
    }
}
BENCHMARK(centerOfMassAndJacobian);

// the parts alone
void forwardKinematicsOnly(benchmark::State& state)
{
    const Model& model = humanoid();
    KinematicsData data(model);
    const auto qs = configurations(model, 64);
    std::size_t i = 0;
    for (auto _ : state) {
        forwardKinematics(model, data, qs[i++ % qs.size()]);
        benchmark::DoNotOptimize(data.linkInRoot.data());
    }
}
BENCHMARK(forwardKinematicsOnly);

} // namespace

BENCHMARK_MAIN();
