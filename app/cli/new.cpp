// marionette-cli new: a project for a robot, with its automatic setup.

#include "arguments.hpp"
#include "commands.hpp"
#include "robot_setup.hpp"

#include <marionette/project.hpp>

#include <filesystem>
#include <iostream>

namespace marionette::cli {

int runNew(const Arguments& args)
{
    ArgumentParser parser("marionette-cli new",
                          "marionette-cli new ROBOT.urdf -o PROJECT.marionette [--srdf FILE] [--package-path DIR]... [--force]\n\n"
                          "Writes a motion project (docs/project-format.md) for the robot with its automatic setup\n"
                          "(`marionette-cli setup`): the anchor foot on the ground, the default stack and the roles.");
    addSetupOptions(parser);
    parser.addOption("-o", "the project file to write", "PROJECT.marionette");
    parser.addFlag("--force", "overwrite an existing project file");
    if (const auto done = parser.parseCommand(args, 1, "one URDF file"))
        return *done;
    const auto out = parser.value("-o");
    if (!out) {
        std::cerr << "marionette-cli new: -o PROJECT.marionette is required\n";
        return 2;
    }
    std::error_code error;
    if (std::filesystem::exists(*out, error) && !parser.has("--force")) {
        std::cerr << "marionette-cli new: " << *out << ": already exists (--force overwrites it)\n";
        return 2;
    }
    const std::string urdfPath = parser.positionals().front();
    const auto robot = loadRobotWithSetup("marionette-cli new", parser, urdfPath);
    if (!robot)
        return 2;
    auto project = newProject(*robot->model, urdfPath, *out);
    if (!project) {
        std::cerr << "marionette-cli new: " << project.error().message() << "\n";
        return 2;
    }
    project->packagePaths = parser.values("--package-path");
    applySetup(*robot->model, robot->setup, project.value());
    if (const auto failed = saveProject(*out, *robot->model, project.value())) {
        std::cerr << "marionette-cli new: " << failed->message() << "\n";
        return 2;
    }
    std::cout << "wrote " << *out << ": " << toString(robot->setup.roles.kind) << " '" << robot->model->name << "', anchor "
              << robot->model->links[robot->setup.anchor.link].name << ", " << robot->setup.stack.stack.tasks.size() << " tasks\n";
    return 0;
}

} // namespace marionette::cli
