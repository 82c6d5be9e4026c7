// Renderer speed through OSMesa (llvmpipe): a 1280×720 frame of the bundled humanoid, and loading
// plus first frame of a robot with about a million mesh vertices (with the process's peak memory).
//
// Targets (issue 5, two cores): humanoid frame ≤ 30 ms; million-vertex load + first frame ≤ 3 s
// with peak memory ≤ 500 MiB. Run: tests/bench/bench_render (from the build folder).

#include <marionette/kinematics.hpp>
#include <marionette/render/meshcache.hpp>
#include <marionette/render/offscreen.hpp>
#include <marionette/render/robotvisuals.hpp>
#include <marionette/urdf.hpp>

#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

using namespace marionette;
using namespace marionette::render;

namespace {

double peakMemoryMiB()
{
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return double(usage.ru_maxrss) / 1024.0; // ru_maxrss is in KiB on Linux
}

// A wavy height field of side × side vertices (2·(side−1)² triangles) as binary STL, metres.
void writeTerrainStl(const std::string& path, int side, double phase)
{
    std::ofstream out(path, std::ios::binary);
    char header[80] = "marionette bench terrain";
    out.write(header, sizeof header);
    const auto triangles = static_cast<std::uint32_t>(2 * (side - 1) * (side - 1));
    out.write(reinterpret_cast<const char*>(&triangles), 4);
    const auto vertex = [&](int i, int j) {
        const float x = 0.2f * float(i) / float(side - 1), y = 0.2f * float(j) / float(side - 1);
        return std::array<float, 3>{x, y, 0.01f * float(std::sin(60.0 * x + phase) * std::cos(45.0 * y))};
    };
    const auto facet = [&](const std::array<float, 3>& a, const std::array<float, 3>& b, const std::array<float, 3>& c) {
        const float zero[3] = {0, 0, 0};
        const std::uint16_t attributes = 0;
        out.write(reinterpret_cast<const char*>(zero), 12);
        for (const auto& p : {a, b, c})
            out.write(reinterpret_cast<const char*>(p.data()), 12);
        out.write(reinterpret_cast<const char*>(&attributes), 2);
    };
    for (int i = 0; i + 1 < side; ++i) {
        for (int j = 0; j + 1 < side; ++j) {
            facet(vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1));
            facet(vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1));
        }
    }
}

// Ten links in a chain, each with its own 100 489-vertex mesh: about a million vertices.
std::string writeMillionVertexRobot()
{
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "marionette_bench_render";
    std::filesystem::create_directories(dir);
    const std::filesystem::path urdf = dir / "million.urdf";
    if (std::filesystem::exists(urdf))
        return urdf.string();
    std::ofstream out(urdf);
    out << "<?xml version=\"1.0\"?>\n<robot name=\"million\">\n";
    for (int i = 0; i < 10; ++i) {
        const std::string mesh = "terrain" + std::to_string(i) + ".stl";
        writeTerrainStl((dir / mesh).string(), 317, 0.3 * i);
        out << "  <link name=\"link" << i << "\"><visual><geometry><mesh filename=\"" << mesh
            << "\"/></geometry></visual></link>\n";
        if (i > 0)
            out << "  <joint name=\"joint" << i << "\" type=\"revolute\"><parent link=\"link" << i - 1
                << "\"/><child link=\"link" << i << "\"/><origin xyz=\"0 0 0.05\" rpy=\"0 0 0.3\"/>"
                << "<axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>\n";
    }
    out << "</robot>\n";
    return urdf.string();
}

Scene sceneOf(const std::shared_ptr<const RobotVisuals>& visuals, const Model& model)
{
    KinematicsData data(model);
    forwardKinematics(model, data, Eigen::VectorXd::Zero(model.dofCount()));
    placeInWorld(model, data, Anchor{});
    Scene scene;
    RobotInstance robot;
    robot.visuals = visuals;
    robot.linkInWorld = data.linkInWorld;
    scene.robots.push_back(robot);
    frameBounds(scene.camera, robotBounds(*visuals, robot.linkInWorld), 1280.0 / 720.0);
    return scene;
}

// First and once, so that the peak memory is this one load's own (run it alone for that:
// --benchmark_filter=Million).
void BM_MillionVertexRobotLoadAndFirstFrame(benchmark::State& state)
{
    const std::string urdf = writeMillionVertexRobot();
    std::size_t vertices = 0;
    double meshSeconds = 0, frameSeconds = 0;
    using Clock = std::chrono::steady_clock;
    for (auto _ : state) {
        // URDF, meshes on worker threads, visuals, then the first 1280×720 frame
        auto loaded = loadUrdfFile(urdf);
        if (!loaded) {
            state.SkipWithError(loaded.error().message().c_str());
            return;
        }
        const auto start = Clock::now();
        auto cache = std::make_shared<MeshCache>();
        {
            MeshLoadJob job(cache, meshFilesOf(*loaded->model));
            job.wait();
        }
        const auto visuals = buildRobotVisuals(loaded->model, *cache);
        vertices = visuals->vertexCount;
        const auto loadedAt = Clock::now();
        OffscreenRenderer renderer;
        const QImage image = renderer.render(sceneOf(visuals, *loaded->model), 1280, 720);
        benchmark::DoNotOptimize(image.constBits());
        meshSeconds += std::chrono::duration<double>(loadedAt - start).count();
        frameSeconds += std::chrono::duration<double>(Clock::now() - loadedAt).count();
    }
    state.counters["meshes_s"] = meshSeconds / double(state.iterations());
    state.counters["first_frame_s"] = frameSeconds / double(state.iterations());
    state.counters["vertices"] = double(vertices);
    state.counters["peak_MiB"] = peakMemoryMiB();
}
BENCHMARK(BM_MillionVertexRobotLoadAndFirstFrame)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

// A 1280×720 frame of kid.urdf with grid and axes, read back into an image; arg = multisampling.
void BM_HumanoidFrame1280x720(benchmark::State& state)
{
    auto loaded = loadUrdfFile(MARIONETTE_ROBOTS_DIR "/kid/kid.urdf");
    if (!loaded) {
        state.SkipWithError(loaded.error().message().c_str());
        return;
    }
    MeshCache cache;
    Scene scene = sceneOf(buildRobotVisuals(loaded->model, cache), *loaded->model);
    scene.options.samples = static_cast<int>(state.range(0));
    OffscreenRenderer renderer;
    if (!renderer.ok()) {
        state.SkipWithError(renderer.error().c_str());
        return;
    }
    renderer.render(scene, 1280, 720); // uploads
    for (auto _ : state) {
        const QImage image = renderer.render(scene, 1280, 720);
        benchmark::DoNotOptimize(image.constBits());
    }
}
BENCHMARK(BM_HumanoidFrame1280x720)->Arg(4)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace

BENCHMARK_MAIN();
