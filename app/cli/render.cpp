// marionette-cli render: pictures of a robot at a pose, headless through OSMesa.

#include "arguments.hpp"
#include "commands.hpp"

#include <marionette/bake.hpp>
#include <marionette/kinematics.hpp>
#include <marionette/project.hpp>
#include <marionette/render/meshcache.hpp>
#include <marionette/render/offscreen.hpp>
#include <marionette/render/robotvisuals.hpp>
#include <marionette/render/scene.hpp>
#include <marionette/solver.hpp>
#include <marionette/urdf.hpp>

#include <QImage>
#include <QImageWriter>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <optional>
#include <sstream>

namespace marionette::cli {

namespace {

constexpr const char* usage =
    "marionette-cli render ROBOT.urdf|PROJECT [--package-path DIR]... [--pose JOINT=VALUE ...]\n"
    "                      [--clip NAME --frames A:B] [--camera front|side|top|iso|AZ,EL,DIST]\n"
    "                      [--size WxH] [--turntable N] -o out.png | out-%04d.png\n\n"
    "Renders the robot headless (OSMesa, no display needed) into PNG or JPEG files. Joint values are in\n"
    "rad (or m for prismatic joints), or in degrees with a 'deg' suffix; joints not given stay at 0.\n"
    "The robot rests on the ground (its lowest point at z = 0). --camera AZ,EL,DIST gives the\n"
    "azimuth and elevation (deg) and the distance (m) from the robot's centre; presets frame the\n"
    "whole robot. --turntable N renders N frames around the robot into a %d pattern. The file's\n"
    "extension picks PNG (.png) or JPEG (.jpg, .jpeg).\n\n"
    "With a project, the robot stands where the project's anchor puts it and the pose comes from a\n"
    "clip (--clip, default the first): --frames A:B renders its playback frames A to B (inclusive,\n"
    "at the clip's frame rate; frame F is F / frame_rate_hz seconds of playback), each into the\n"
    "pattern's file number F; without --frames a named clip renders all its frames, and no --clip\n"
    "renders frame 0 of the first clip. Task-space segments are solved as 'bake' solves them.";

struct Failure {
    std::string message;
};

[[noreturn]] void fail(const std::string& message) { throw Failure{message}; }

double parseNumber(const std::string& text, const std::string& what)
{
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value))
        fail(what + ": '" + text + "' is not a number");
    return value;
}

// "name=value" with value in rad/m or "30deg".
void applyPose(const Model& model, const std::string& assignment, Eigen::VectorXd& q)
{
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        fail("--pose: '" + assignment + "' is not JOINT=VALUE");
    const std::string name = assignment.substr(0, eq);
    std::string text = assignment.substr(eq + 1);
    double scale = 1.0;
    if (text.size() > 3 && text.compare(text.size() - 3, 3, "deg") == 0) {
        text.resize(text.size() - 3);
        scale = std::numbers::pi / 180.0;
    }
    const double value = parseNumber(text, "--pose " + name) * scale;
    const int joint = model.findJoint(name);
    if (joint < 0)
        fail("--pose: unknown joint '" + name + "'");
    const int dof = model.findDof(name);
    if (dof < 0)
        fail("--pose: joint '" + name + "' is " + (model.joints[joint].isMimic() ? "a mimic joint" : "fixed")
             + " and cannot be set");
    q[dof] = value;
}

std::pair<int, int> parseSize(const std::string& text)
{
    // digits only, at most 5 of them per side, so no value can wrap (4294967297 is not 1)
    const auto x = text.find_first_of("xX");
    auto side = [&](const std::string& digits) {
        if (digits.empty() || digits.size() > 5 || digits.find_first_not_of("0123456789") != std::string::npos)
            return 0;
        return std::stoi(digits);
    };
    const int width = x == std::string::npos ? 0 : side(text.substr(0, x));
    const int height = x == std::string::npos ? 0 : side(text.substr(x + 1));
    if (width < 1 || height < 1 || width > 8192 || height > 8192)
        fail("--size: '" + text + "' is not WxH with 1 ≤ W, H ≤ 8192 (e.g. 1280x720)");
    return {width, height};
}

std::string lower(std::string text)
{
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return text;
}

std::string frameFile(const std::string& pattern, int frame)
{
    if (pattern.find('%') == std::string::npos)
        return pattern;
    char buffer[4096];
    std::snprintf(buffer, sizeof buffer, pattern.c_str(), frame);
    return buffer;
}

// The image format an output file's extension names: PNG or JPEG; anything else is refused.
const char* imageFormatOf(const std::string& pattern)
{
    const std::string extension = lower(std::filesystem::path(pattern).extension().string());
    if (extension == ".png")
        return "png";
    if (extension == ".jpg" || extension == ".jpeg")
        return "jpeg";
    fail("-o: '" + pattern + "': write .png or .jpg (.jpeg) images");
}

// Checks an output pattern: one %d-style field at most, and only when there are several frames.
void checkOutput(const std::string& pattern, int frames)
{
    imageFormatOf(pattern);
    const auto percent = pattern.find('%');
    if (frames > 1 && percent == std::string::npos)
        fail("-o: several frames need a numbered file name such as out-%04d.png");
    if (percent != std::string::npos) {
        const auto conversion = pattern.find_first_not_of("0123456789", percent + 1);
        if (conversion == std::string::npos || pattern[conversion] != 'd' || pattern.find('%', conversion) != std::string::npos)
            fail("-o: '" + pattern + "' must hold exactly one %d field (e.g. out-%04d.png)");
    }
    const std::filesystem::path first(frameFile(pattern, 0));
    const std::filesystem::path dir = first.parent_path().empty() ? std::filesystem::path(".") : first.parent_path();
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
        fail("-o: cannot write '" + first.string() + "': folder '" + dir.string() + "' does not exist");
}

int render(ArgumentParser& parser)
{
    const auto& positionals = parser.positionals();
    if (positionals.empty())
        fail("give a robot (ROBOT.urdf)");
    const std::string input = positionals.front();
    const std::string extension = lower(std::filesystem::path(input).extension().string());
    const bool isProject = extension == ".marionette";
    if (!isProject && extension != ".urdf" && extension != ".xml")
        fail(input + ": give a robot (.urdf) or a project (.marionette)");
    if (!isProject && (parser.has("--clip") || parser.has("--frames")))
        fail("--clip/--frames: clips live in project files (.marionette), not in " + input);

    // options, all checked before any work
    std::vector<std::string> assignments;
    for (const std::string& value : parser.values("--pose")) {
        std::stringstream list(value);
        for (std::string item; std::getline(list, item, ',');)
            if (!item.empty())
                assignments.push_back(item);
    }
    for (std::size_t i = 1; i < positionals.size(); ++i) {
        if (positionals[i].find('=') == std::string::npos)
            fail("unexpected argument '" + positionals[i] + "'");
        assignments.push_back(positionals[i]);
    }
    const auto [width, height] = parseSize(parser.value("--size").value_or("1280x720"));
    if (isProject && !assignments.empty())
        fail("--pose: a project's poses come from its clip (--clip, --frames)");
    int frames = 1;
    if (const auto turntable = parser.value("--turntable")) {
        frames = static_cast<int>(parseNumber(*turntable, "--turntable"));
        if (frames < 1 || frames > 100000 || std::to_string(frames) != *turntable)
            fail("--turntable: '" + *turntable + "' is not a whole number of frames ≥ 1");
    }
    const auto output = parser.value("-o") ? parser.value("-o") : parser.value("--output");
    if (!output)
        fail("give an output file with -o out.png");
    std::optional<std::pair<int, int>> frameRange;
    if (const auto range = parser.value("--frames")) {
        int first = -1, last = -1;
        char colon = 0, extra = 0;
        if (std::sscanf(range->c_str(), "%d%c%d%c", &first, &colon, &last, &extra) != 3 || colon != ':' || first < 0 || last < first)
            fail("--frames: '" + *range + "' is not A:B with 0 ≤ A ≤ B (frame numbers)");
        frameRange = std::pair{first, last};
    }
    if (frames > 1 && (frameRange || parser.has("--clip")))
        fail("--turntable: a turntable turns around one pose; leave out --clip and --frames");
    if (!isProject)
        checkOutput(*output, frames);

    const std::string cameraText = parser.value("--camera").value_or("iso");
    std::optional<render::Camera> preset = render::cameraPreset(cameraText);
    std::optional<Eigen::Vector3d> orbit; // azimuth, elevation (deg), distance (m)
    if (!preset) {
        std::stringstream list(cameraText);
        std::vector<double> numbers;
        for (std::string item; std::getline(list, item, ',');)
            numbers.push_back(parseNumber(item, "--camera"));
        if (numbers.size() != 3 || numbers[2] <= 0 || std::abs(numbers[1]) > 90)
            fail("--camera: '" + cameraText + "' is neither front, side, top, iso nor AZ,EL,DIST (deg, deg, m > 0)");
        orbit = Eigen::Vector3d(numbers[0], numbers[1], numbers[2]);
        preset = render::Camera{};
    }

    // robot and poses: one from --pose, or a clip's frames
    std::shared_ptr<const Model> model;
    std::vector<Eigen::VectorXd> poses; // one per frame rendered
    std::vector<int> frameNumbers;      // the file number of each
    Anchor anchor;
    bool restOnGround = true;
    if (isProject) {
        ProjectLoadOptions options;
        options.extraPackagePaths = parser.values("--package-path");
        auto loaded = loadProject(input, options);
        if (!loaded)
            fail(loaded.error().message());
        for (const Warning& warning : loaded->warnings)
            std::cerr << "warning: " << warning.message() << "\n";
        model = loaded->model;
        const Project& project = loaded->project;
        const Clip* clip = parser.value("--clip") ? project.findClip(*parser.value("--clip")) : project.clips.empty() ? nullptr : &project.clips.front();
        if (!clip)
            fail(input + ": " + (parser.value("--clip") ? "no clip named '" + *parser.value("--clip") + "'" : std::string("the project has no clip")));
        // playback frames at the clip's frame rate, solved as a bake solves them
        Solver solver(model);
        BakeOptions bake;
        bake.rate = clip->frameRate;
        bake.keepEndVelocities = true; // frame F shows the clip at F / frame rate, ends included
        const auto start = std::chrono::steady_clock::now();
        bake.progress = [&](int done, int total) {
            if (std::chrono::steady_clock::now() - start > std::chrono::seconds(1))
                std::cerr << "\rsolving '" << clip->name << "': " << done << "/" << total << " frames" << (done == total ? "\n" : "") << std::flush;
        };
        auto baked = bakeClip(project, *model, *clip, solverFunction(solver), bake);
        if (!baked)
            fail(input + ": " + baked.error().message());
        const int count = baked->frameCount();
        const auto [first, last] = frameRange ? *frameRange : parser.has("--clip") ? std::pair{0, count - 1} : std::pair{0, 0};
        if (last >= count)
            fail("--frames: clip '" + clip->name + "' has frames 0 to " + std::to_string(count - 1) + " at " +
                 std::to_string(int(std::lround(clip->frameRate))) + " frames per second");
        for (int f = first; f <= last; ++f) {
            poses.push_back(baked->positions.col(f));
            frameNumbers.push_back(f);
        }
        anchor.link = std::max(0, model->findLink(project.anchorLink));
        anchor.linkInWorld = project.anchorInWorld;
        restOnGround = false; // the project's anchor already stands the robot where it belongs
        if (poses.size() > 1)
            frames = int(poses.size());
        checkOutput(*output, frames);
    } else {
        UrdfOptions urdfOptions;
        urdfOptions.packagePaths = parser.values("--package-path");
        auto loaded = loadUrdfFile(input, urdfOptions);
        if (!loaded)
            fail(loaded.error().message());
        model = loaded->model;
        for (const Warning& warning : loaded->warnings)
            std::cerr << "warning: " << warning.message() << "\n";
        Eigen::VectorXd q = Eigen::VectorXd::Zero(model->dofCount());
        for (const std::string& assignment : assignments)
            applyPose(*model, assignment, q);
        poses.push_back(q);
        frameNumbers.push_back(0);
    }

    // meshes on worker threads, each file once
    auto cache = std::make_shared<render::MeshCache>();
    {
        render::MeshLoadJob job(cache, render::meshFilesOf(*model));
        job.wait();
    }
    const auto visuals = render::buildRobotVisuals(model, *cache);
    for (const Warning& warning : visuals->warnings)
        std::cerr << "warning: " << warning.message() << "\n";

    // every frame's placement, and one camera that frames them all
    KinematicsData data(*model);
    std::vector<std::vector<Eigen::Isometry3d>> placements;
    Eigen::AlignedBox3d bounds;
    for (const Eigen::VectorXd& q : poses) {
        forwardKinematics(*model, data, q);
        placeInWorld(*model, data, anchor);
        if (restOnGround) {
            // a bare robot rests on the ground
            const Eigen::AlignedBox3d placed = render::robotBounds(*visuals, data.linkInWorld);
            if (!placed.isEmpty()) {
                Anchor lifted;
                lifted.linkInWorld.translation().z() = -placed.min().z();
                placeInWorld(*model, data, lifted);
            }
        }
        placements.push_back(data.linkInWorld);
        bounds.extend(render::robotBounds(*visuals, data.linkInWorld));
    }

    render::Scene scene;
    render::RobotInstance robot;
    robot.visuals = visuals;
    robot.linkInWorld = placements.front();
    scene.robots.push_back(robot);
    scene.camera = *preset;
    const double aspect = double(width) / height;
    render::frameBounds(scene.camera, bounds, aspect);
    if (orbit) {
        scene.camera.azimuth = orbit->x();
        scene.camera.elevation = orbit->y();
        scene.camera.distance = orbit->z();
        scene.camera.nearPlane = std::max(0.01, orbit->z() * 0.005);
        scene.camera.farPlane = orbit->z() * 10 + 50;
    }
    scene.options.gridExtent = std::max(2.0, 1.5 * std::max(bounds.sizes().x(), bounds.sizes().y()));
    scene.options.axisLength = std::clamp(0.2 * bounds.sizes().maxCoeff(), 0.05, 0.5);

    render::OffscreenRenderer renderer;
    if (!renderer.ok()) {
        std::cerr << "marionette-cli render: " << renderer.error() << "\n";
        return 1;
    }
    const double startAzimuth = scene.camera.azimuth;
    const char* format = imageFormatOf(*output);
    const bool turning = !isProject; // a project's frames keep their clip frame numbers, even just one
    for (int frame = 0; frame < frames; ++frame) {
        if (turning)
            scene.camera.azimuth = startAzimuth + 360.0 * frame / frames;
        else
            scene.robots.front().linkInWorld = placements[frame];
        const QImage image = renderer.render(scene, width, height);
        const std::string file = frameFile(*output, turning ? frame : frameNumbers[frame]);
        QImageWriter writer(QString::fromStdString(file), format);
        if (image.isNull() || !writer.write(image))
            fail("-o: cannot write '" + file + "': " + writer.errorString().toStdString());
    }
    return 0;
}

} // namespace

int runRender(const Arguments& args)
{
    ArgumentParser parser("marionette-cli render", usage);
    parser.addOption("--package-path", "a package root for package:// URIs (repeatable)", "DIR");
    parser.addOption("--pose", "JOINT=VALUE[,JOINT=VALUE...] (rad or m, or e.g. 30deg); repeatable", "JOINT=VALUE");
    parser.addOption("--clip", "a project's clip to render, by id or name (default: the first)", "NAME");
    parser.addOption("--frames", "the clip's playback frames A:B, inclusive, at its frame rate", "A:B");
    parser.addOption("--camera", "front, side, top, iso (default) or AZ,EL,DIST (deg, deg, m)", "VIEW");
    parser.addOption("--size", "image size in pixels (default 1280x720)", "WxH");
    parser.addOption("--turntable", "N frames orbiting the robot once", "N");
    parser.addOption("-o", "output PNG, or a pattern such as out-%04d.png for several frames", "FILE");
    parser.addOption("--output", "the same as -o", "FILE");
    if (!parser.parse(args)) {
        std::cerr << "marionette-cli render: " << parser.error() << "\n";
        return 2;
    }
    if (parser.helpRequested()) {
        std::cout << parser.helpText();
        return 0;
    }
    try {
        return render(parser);
    } catch (const Failure& failure) {
        std::cerr << "marionette-cli render: " << failure.message << "\n";
        return 2;
    }
}

} // namespace marionette::cli
