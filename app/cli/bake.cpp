// marionette-cli bake: a clip of a project sampled into a joint trajectory file.

#include "arguments.hpp"
#include "commands.hpp"
#include "motion_cli.hpp"

#include <marionette/export.hpp>
#include <marionette/trajectory_io.hpp>

#include <chrono>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

namespace marionette::cli {

namespace {

std::string formatNumber(double value, int digits = 6)
{
    std::ostringstream text;
    text << std::setprecision(digits) << value;
    return text.str();
}

} // namespace

int runBake(const Arguments& args)
{
    const std::string command = "marionette-cli bake";
    ArgumentParser parser(command, "marionette-cli bake PROJECT [--clip NAME] [--rate HZ] [--from S] [--to S] -o OUT.csv|.yaml|.gltf|.glb|.json\n\n"
                                   "Samples a clip (the project's first unless named) at a fixed rate, re-solving the whole body at\n"
                                   "task-space samples, and writes the joint trajectory in the format the extension names: CSV\n"
                                   "(with a .meta.json sidecar), ROS 2 JointTrajectory YAML, glTF 2.0 (.gltf + .bin, or .glb) or\n"
                                   "Marionette's JSON trajectory. The trajectory starts and ends at rest (zero velocity and\n"
                                   "acceleration, eased in and out over at most 0.5 s) unless --keep-end-velocities is given.\n"
                                   "Prints a summary with the feasibility verdict.");
    parser.addOption("--clip", "the clip to bake, by id or name (default: the first)", "NAME");
    parser.addOption("--rate", "samples per second (default: the project's export rate, usually 100)", "HZ");
    parser.addOption("--from", "first playback time kept, seconds (default: 0); kept frames are timed from 0", "S");
    parser.addOption("--to", "last playback time kept, seconds (default: the clip's end)", "S");
    parser.addFlag("--keep-end-velocities", "keep the clip's own velocities at its ends (default: start and end at rest)");
    parser.addOption("-o", "the output file; its extension picks the format", "OUT");
    addProjectOptions(parser);
    if (const auto done = parser.parseCommand(args, 1, "one project file"))
        return *done;
    const auto out = parser.value("-o");
    if (!out) {
        std::cerr << command << ": -o OUT is required\n";
        return 2;
    }
    if (!writerForPath(*out)) {
        std::cerr << command << ": '" << *out << "': unknown trajectory format: use .csv, .yaml, .gltf, .glb or .json\n";
        return 2;
    }
    const auto rate = parser.number("--rate", 0.0);
    if (!rate || (parser.has("--rate") && !(*rate > 0.0))) { // 0 is no rate: only leaving --rate out means the project's
        std::cerr << command << ": " << (rate ? "option '--rate' must be a positive number of hertz, got '" + *parser.value("--rate") + "'" : parser.error()) << "\n";
        return 2;
    }

    const auto from = parser.number("--from", 0.0);
    const auto to = parser.number("--to", std::numeric_limits<double>::infinity());
    if (!from || !to || *from < 0.0 || *to < *from) {
        std::cerr << command << ": " << (from && to ? "the range --from S --to S must run forward from 0 s or later" : parser.error()) << "\n";
        return 2;
    }

    auto loaded = loadProjectForCli(command, parser, parser.positionals().front());
    if (!loaded)
        return 2;
    const Project& project = loaded->project;
    if (project.clips.empty()) {
        std::cerr << command << ": " << loaded->path << ": the project has no clip\n";
        return 2;
    }
    const Clip* clip = parser.value("--clip") ? project.findClip(*parser.value("--clip")) : &project.clips.front();
    if (!clip) {
        std::cerr << command << ": " << loaded->path << ": no clip named '" << *parser.value("--clip") << "'\n";
        return 2;
    }

    // progress on stderr once a bake takes longer than a second
    const auto start = std::chrono::steady_clock::now();
    auto lastReport = start;
    bool reported = false;
    BakeOptions options;
    options.rate = *rate;
    options.startTime = *from;
    options.endTime = *to;
    options.keepEndVelocities = parser.has("--keep-end-velocities");
    options.progress = [&](int done, int total) {
        const auto now = std::chrono::steady_clock::now();
        if (now - start < std::chrono::seconds(1) || (now - lastReport < std::chrono::milliseconds(250) && done < total))
            return;
        lastReport = now;
        reported = true;
        std::cerr << "\rbaking '" << clip->name << "': " << done << "/" << total << " frames (" << (100 * done / total) << "%)" << std::flush;
    };
    auto exported = exportClip(project, loaded->model, *clip, *out, options);
    if (reported)
        std::cerr << "\n";
    if (!exported) {
        std::cerr << command << ": " << (exported.error().file.empty() ? loaded->path + ": " : std::string()) << exported.error().message() << "\n";
        return 2;
    }
    const ExportSummary& summary = exported.value();
    const BakedClip& baked = summary.baked;
    std::cout << "baked clip '" << clip->name << "' (" << clip->id << "): " << baked.frameCount() << " frames, " << formatNumber(baked.duration())
              << " s at " << formatNumber(baked.rate) << " Hz, " << baked.solves << " whole-body solves in " << formatNumber(summary.seconds, 3) << " s\n"
              << "wrote";
    for (std::size_t i = 0; i < summary.files.size(); ++i)
        std::cout << (i == 0 ? " " : i + 1 == summary.files.size() ? " and " : ", ") << summary.files[i];
    std::cout << "\n"
              << "worst task residual " << formatNumber(summary.worstResidual, 3) << (summary.worstTask.empty() ? "" : " (" + summary.worstTask + ")") << "\n"
              << "feasibility: "
              << (summary.report.feasible() ? std::string("feasible")
                                            : "NOT feasible, " + std::to_string(summary.report.violations.size()) + " violation(s); see 'marionette-cli check'")
              << "\n";
    return 0;
}

} // namespace marionette::cli
