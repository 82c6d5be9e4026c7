// marionette-cli retarget: a motion project carried over to another robot in task space.

#include "arguments.hpp"
#include "commands.hpp"
#include "motion_cli.hpp"
#include "robot_setup.hpp"

#include <marionette/retarget.hpp>
#include <marionette/urdf.hpp>

#include <iostream>

#ifdef MARIONETTE_HAVE_MESHES
#include <marionette/render/meshpoints.hpp>
#endif

namespace marionette::cli {

int runRetarget(const Arguments& args)
{
    const std::string command = "marionette-cli retarget";
    ArgumentParser parser(command,
                          "marionette-cli retarget SOURCE.marionette --robot TARGET.urdf [--package-path DIR]... [--srdf FILE]\n"
                          "                        -o OUT.marionette [--json]\n\n"
                          "Carries a humanoid's motion over to another humanoid. Tasks are mapped by role (left and right\n"
                          "foot, hands, head, trunk, centre of mass; other links by name), their targets taken as\n"
                          "displacements from each robot's zero pose seen from the task's base, scaled by leg length\n"
                          "(feet, trunk, centre of mass) or arm reach (hands); orientations turn as they turned on the\n"
                          "source. Every key is re-solved on the target; targets it cannot reach are kept at the closest\n"
                          "reachable pose and listed. Prints the mapping, the scales and the keys that missed; run\n"
                          "'marionette-cli check' (with --fix-timing where the target is slower) on the result.");
    parser.addOption("--robot", "the robot to carry the motion over to", "TARGET.urdf");
    parser.addOption("-o", "the project to write", "OUT.marionette");
    parser.addOption("--srdf", "the target's MoveIt SRDF, whose groups and end effectors name its roles (default: TARGET.srdf beside the URDF)", "FILE");
    parser.addOption("--tolerance", "a key's task missing its target by more is listed (m or rad, default 0.001)", "VALUE");
    parser.addFlag("--json", "print the report as one JSON object");
    addProjectOptions(parser);
    if (const auto done = parser.parseCommand(args, 1, "one project file"))
        return *done;
    const auto robot = parser.value("--robot");
    const auto out = parser.value("-o");
    if (!robot || !out) {
        std::cerr << command << ": --robot TARGET.urdf and -o OUT.marionette are required\n";
        return 2;
    }
    const auto tolerance = parser.number("--tolerance", 1e-3);
    if (!tolerance || !(*tolerance > 0.0)) {
        std::cerr << command << ": " << (tolerance ? "option '--tolerance' must be positive" : parser.error()) << "\n";
        return 2;
    }
    auto source = loadProjectForCli(command, parser, parser.positionals().front());
    if (!source)
        return 2;
    // the target with its setup's roles (an SRDF's, given or beside the URDF, win over the guesses)
    const auto target = loadRobotWithSetup(command, parser, *robot);
    if (!target)
        return 2;
    RetargetReport report;
    auto project = retargetProject(
        source->project, *source->model, target->model, *robot, *out, &report, *tolerance,
        [](int done, int total) {
            std::cerr << "\rretargeting: " << done << "/" << total << " keys and segments" << (done == total ? "\n" : "") << std::flush;
            return true;
        },
        &target->setup.roles,
#ifdef MARIONETTE_HAVE_MESHES
        render::meshPointsReader()
#else
        MeshPointsReader{}
#endif
    );
    if (!project) {
        const Error& error = project.error();
        std::cerr << command << ": " << (error.file.empty() ? source->path + ": " : std::string()) << error.message() << "\n";
        return 2;
    }
    if (auto error = saveProject(*out, *target->model, project.value())) {
        std::cerr << command << ": " << error->message() << "\n";
        return 2;
    }
    if (parser.has("--json")) {
        nlohmann::json json = retargetReportJson(report);
        json["project"] = *out;
        std::cout << json.dump(2) << "\n";
    } else {
        std::cout << retargetReportText(report) << "wrote " << *out << "\n";
    }
    return 0;
}

} // namespace marionette::cli
