#pragma once
// Shared by `setup` and `new`: the robot loaded with its SRDF (given or found beside it) and its
// automatic setup, warnings on stderr.

#include "arguments.hpp"

#include <marionette/setup.hpp>
#include <marionette/srdf.hpp>
#include <marionette/urdf.hpp>
#ifdef MARIONETTE_HAVE_MESHES
#include <marionette/render/meshpoints.hpp>
#endif

#include <iostream>
#include <memory>
#include <optional>
#include <string>

namespace marionette::cli {

struct RobotWithSetup {
    std::shared_ptr<const Model> model;
    RobotSetup setup;
    std::vector<Warning> warnings; // the URDF's, the SRDF's and the setup's
    std::string srdfPath;          // empty when there was none
};

// Declares --srdf and --package-path on a parser.
inline void addSetupOptions(ArgumentParser& parser)
{
    parser.addOption("--srdf", "MoveIt SRDF whose groups and end effectors name the roles (default: ROBOT.srdf beside the URDF)", "FILE");
    parser.addOption("--package-path", "a package root for package:// URIs (repeatable)", "DIR");
}

// nullopt after printing the error
inline std::optional<RobotWithSetup> loadRobotWithSetup(const std::string& command, const ArgumentParser& parser, const std::string& urdfPath)
{
    UrdfOptions options;
    options.packagePaths = parser.values("--package-path");
    auto loaded = loadUrdfFile(urdfPath, options);
    if (!loaded) {
        std::cerr << command << ": " << loaded.error().message() << "\n";
        return std::nullopt;
    }
    RobotWithSetup robot;
    robot.model = loaded->model;
    robot.warnings = loaded->warnings;
    robot.srdfPath = parser.value("--srdf").value_or(findSrdfBeside(urdfPath));
    std::optional<Srdf> srdf;
    if (!robot.srdfPath.empty()) {
        auto read = readSrdfFile(robot.srdfPath);
        if (!read) {
            std::cerr << command << ": " << read.error().message() << "\n";
            return std::nullopt;
        }
        const auto checked = checkSrdf(*robot.model, read.value(), robot.srdfPath);
        robot.warnings.insert(robot.warnings.end(), checked.begin(), checked.end());
        srdf = std::move(read.value());
    }
    SetupOptions setupOptions;
#ifdef MARIONETTE_HAVE_MESHES
    setupOptions.readMesh = render::meshPointsReader(); // COLLADA and OBJ feet get their soles' polygons
#endif
    robot.setup = setupRobot(*robot.model, srdf ? &*srdf : nullptr, setupOptions);
    robot.warnings.insert(robot.warnings.end(), robot.setup.warnings.begin(), robot.setup.warnings.end());
    for (const Warning& warning : robot.warnings)
        std::cerr << "warning: " << warning.message() << "\n";
    return robot;
}

} // namespace marionette::cli
