// marionette-cli import: a joint trajectory (CSV, ROS 2 YAML, JSON) or motion capture (BVH) made
// into a motion project.

#include "arguments.hpp"
#include "commands.hpp"

#include <marionette/bvh.hpp>
#include <marionette/import.hpp>
#include <marionette/mocap.hpp>
#include <marionette/urdf.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

namespace marionette::cli {

namespace {

int importBvh(const std::string& command, const ArgumentParser& parser, const std::string& input, const std::string& robot,
              const std::string& out, const std::shared_ptr<const Model>& model)
{
    MocapOptions options;
    for (const std::string& map : parser.values("--map")) {
        const auto eq = map.find('=');
        const std::string part = eq == std::string::npos ? map : map.substr(0, eq);
        const auto known = std::find_if(humanParts().begin(), humanParts().end(), [&](HumanPart p) { return toString(p) == part; });
        if (eq == std::string::npos || eq + 1 == map.size() || known == humanParts().end()) {
            std::cerr << command << ": --map expects PART=JOINT with PART one of hips, head, left_hand, right_hand, left_foot, right_foot; got '"
                      << map << "'\n";
            return 2;
        }
        options.mapping[*known] = map.substr(eq + 1);
    }
    const auto motion = readBvhFile(input);
    if (!motion) {
        std::cerr << command << ": " << motion.error().message() << "\n";
        return 2;
    }
    MocapReport report;
    options.progress = [](int done, int total) {
        std::cerr << "\rkeys solved: " << done << "/" << total << (done == total ? "\n" : "") << std::flush;
        return true;
    };
    const auto project = importBvhProject(motion.value(), model, robot, out, options, &report);
    if (!project) {
        const Error& error = project.error();
        std::cerr << command << ": " << (error.file.empty() ? input + ": " : std::string()) << error.message() << "\n";
        return 2;
    }
    if (auto error = saveProject(out, *model, project.value())) {
        std::cerr << command << ": " << error->message() << "\n";
        return 2;
    }
    if (parser.has("--json")) {
        nlohmann::json json = mocapReportJson(report);
        json["project"] = out;
        std::cout << json.dump(2) << "\n";
    } else {
        std::cout << mocapReportText(report) << "wrote " << out << "\n";
    }
    return 0;
}

} // namespace

int runImport(const Arguments& args)
{
    const std::string command = "marionette-cli import";
    ArgumentParser parser(command,
                          "marionette-cli import TRAJECTORY --robot ROBOT.urdf -o OUT.marionette [--rename FILE=ROBOT]... [--rate HZ]\n"
                          "                      [--time-column NAME] [--tolerance DEG] [--json]\n"
                          "marionette-cli import MOTION.bvh --robot ROBOT.urdf -o OUT.marionette [--map PART=JOINT]... [--json]\n\n"
                          "Reads a joint trajectory and writes a motion project for the robot with one clip of editable keys.\n"
                          "Formats by extension: .csv (Marionette's own, with its .meta.json sidecar, or any CSV whose header\n"
                          "names the joints, with a time column in seconds or a fixed --rate), .yaml/.yml (ROS 2\n"
                          "trajectory_msgs/JointTrajectory) and .json (Marionette's JSON trajectory). Values are rad, or m for\n"
                          "prismatic joints. Joints are matched by name; robot joints the file lacks stay at zero. Keys are\n"
                          "placed by Ramer-Douglas-Peucker: linear keys that stay within the tolerance of every sample.\n\n"
                          "A .bvh file (motion capture) becomes a task-space clip: the robot's hands and feet follow the\n"
                          "performer's, scaled by arm reach and leg length, its feet pinned while the performer's stand, its\n"
                          "centre of mass over the support. The report names the phases the robot cannot follow.");
    parser.addOption("--robot", "the robot the motion is for", "ROBOT.urdf");
    parser.addOption("-o", "the project to write", "OUT.marionette");
    parser.addOption("--rename", "a joint of the file that is named otherwise on the robot (repeatable)", "FILE=ROBOT");
    parser.addOption("--rate", "CSV without a time column: samples per second", "HZ");
    parser.addOption("--time-column", "CSV: the name of the time column (default: time, t, time_s or timestamp)", "NAME");
    parser.addOption("--tolerance", "largest deviation of the keys from the samples, degrees; mm for prismatic joints (default 0.5)", "DEG");
    parser.addOption("--package-path", "a package root for package:// URIs (repeatable)", "DIR");
    parser.addOption("--map", "BVH: the skeleton joint for a part: hips, head, left_hand, right_hand, left_foot, right_foot (repeatable)",
                     "PART=JOINT");
    parser.addFlag("--json", "print the report as one JSON object");
    if (const auto done = parser.parseCommand(args, 1, "one trajectory file"))
        return *done;
    const auto robot = parser.value("--robot");
    const auto out = parser.value("-o");
    if (!robot || !out) {
        std::cerr << command << ": --robot ROBOT.urdf and -o OUT.marionette are required\n";
        return 2;
    }
    const auto rate = parser.number("--rate", 0.0);
    const auto tolerance = parser.number("--tolerance", 0.5);
    if (!rate || !tolerance) {
        std::cerr << command << ": " << parser.error() << "\n";
        return 2;
    }
    if (*rate < 0.0 || !(*tolerance > 0.0)) {
        std::cerr << command << ": " << (*rate < 0.0 ? "option '--rate' must be positive" : "option '--tolerance' must be positive") << "\n";
        return 2;
    }
    ImportOptions options;
    for (const std::string& rename : parser.values("--rename")) {
        const auto eq = rename.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == rename.size()) {
            std::cerr << command << ": --rename expects FILE=ROBOT, got '" << rename << "'\n";
            return 2;
        }
        options.renames[rename.substr(0, eq)] = rename.substr(eq + 1);
    }
    options.toleranceRad = *tolerance * std::numbers::pi / 180.0;
    options.toleranceM = *tolerance * 1e-3;

    UrdfOptions urdfOptions;
    urdfOptions.packagePaths = parser.values("--package-path");
    const auto loaded = loadUrdfFile(*robot, urdfOptions);
    if (!loaded) {
        std::cerr << command << ": " << loaded.error().message() << "\n";
        return 2;
    }
    const std::string input = parser.positionals().front();
    if (input.size() > 4 && (input.substr(input.size() - 4) == ".bvh" || input.substr(input.size() - 4) == ".BVH"))
        return importBvh(command, parser, input, *robot, *out, loaded->model);
    TrajectoryReadOptions readOptions;
    readOptions.rate = *rate;
    readOptions.timeColumn = parser.value("--time-column").value_or("");
    const auto samples = readJointSamples(parser.positionals().front(), readOptions);
    if (!samples) {
        std::cerr << command << ": " << samples.error().message() << "\n";
        return 2;
    }
    ImportReport report;
    const auto project = importTrajectoryProject(samples.value(), *loaded->model, *robot, *out, options, &report);
    if (!project) {
        const Error& error = project.error();
        std::cerr << command << ": " << (error.file.empty() ? parser.positionals().front() + ": " : std::string()) << error.message() << "\n";
        return 2;
    }
    if (auto error = saveProject(*out, *loaded->model, project.value())) {
        std::cerr << command << ": " << error->message() << "\n";
        return 2;
    }
    for (const Warning& warning : report.warnings)
        std::cerr << "warning: " << warning.message() << "\n";
    if (parser.has("--json")) {
        nlohmann::json json = importReportJson(report);
        json["project"] = *out;
        std::cout << json.dump(2) << "\n";
    } else {
        std::cout << importReportText(report) << "wrote " << *out << "\n";
    }
    return 0;
}

} // namespace marionette::cli
