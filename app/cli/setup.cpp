// marionette-cli setup: the automatic robot setup (kind, roles, support, default stack).

#include "arguments.hpp"
#include "commands.hpp"
#include "robot_setup.hpp"

#include <marionette/atomic_file.hpp>

#include <nlohmann/json.hpp>

#include <iomanip>
#include <iostream>
#include <sstream>

namespace marionette::cli {

namespace {

std::string format(double value)
{
    std::ostringstream text;
    text << std::setprecision(4) << std::fixed << value;
    return text.str();
}

std::string linkName(const Model& model, int link) { return link >= 0 ? model.links[link].name : std::string("—"); }

} // namespace

int runSetup(const Arguments& args)
{
    ArgumentParser parser("marionette-cli setup",
                          "marionette-cli setup ROBOT.urdf [--srdf FILE] [--package-path DIR]... [--json] [-o STACK.json]\n\n"
                          "Classifies the robot (humanoid, quadruped, multi_legged, wheeled, arm, other), names its roles\n"
                          "(feet with their soles, hands or tools, head, trunk), stands it on the ground (lowest sole at\n"
                          "z = 0, a foot as the anchor) and prints the support polygon (m, world x/y) and the default stack\n"
                          "(docs/stack-format.md; `marionette-cli solve ROBOT.urdf STACK.json` reads it). Roles named by an\n"
                          "SRDF (--srdf, or ROBOT.srdf beside the URDF) win over the guesses.");
    addSetupOptions(parser);
    parser.addFlag("--json", "print one JSON object instead of text");
    parser.addOption("-o", "also write the default stack to this file", "STACK.json");
    if (const auto done = parser.parseCommand(args, 1, "one URDF file"))
        return *done;
    const auto robot = loadRobotWithSetup("marionette-cli setup", parser, parser.positionals().front());
    if (!robot)
        return 2;
    const Model& model = *robot->model;
    const RobotSetup& setup = robot->setup;
    nlohmann::json json = setupToJson(model, setup);
    json["robot"] = model.name;
    json["file"] = model.sourcePath;
    if (!robot->srdfPath.empty())
        json["srdf"] = robot->srdfPath;
    json["warnings"] = nlohmann::json::array();
    for (const Warning& warning : robot->warnings)
        json["warnings"].push_back(warning.where.empty() ? warning.reason : warning.where + ": " + warning.reason);

    if (const auto out = parser.value("-o")) {
        if (const auto error = writeFileAtomically(*out, json["stack"].dump(2) + "\n")) {
            std::cerr << "marionette-cli setup: " << error->message() << "\n";
            return 2;
        }
    }
    if (parser.has("--json")) {
        std::cout << json.dump(2) << "\n";
        return 0;
    }

    const RobotRoles& roles = setup.roles;
    std::cout << "robot '" << model.name << "' (" << model.sourcePath << "): " << toString(roles.kind) << "\n";
    for (const std::string& note : roles.notes)
        std::cout << "  " << note << "\n";
    std::cout << "\nroles (link names):\n";
    for (int i = 0; i < int(roles.feet.size()); ++i) {
        const Foot& foot = roles.feet[i];
        std::cout << "  foot        " << linkName(model, foot.link) << (i == roles.leftFoot ? " (left)" : i == roles.rightFoot ? " (right)" : "")
                  << (foot.flat ? ", flat" : ", point contact") << ", sole at " << format(foot.soleInLink.x()) << " " << format(foot.soleInLink.y())
                  << " " << format(foot.soleInLink.z()) << " m in the link frame" << (i == roles.anchorFoot ? ", the anchor" : "") << "\n";
    }
    for (const int tool : roles.tools)
        std::cout << "  " << (tool == roles.leftHand ? "left hand   " : tool == roles.rightHand ? "right hand  " : "tool        ") << linkName(model, tool) << "\n";
    if (roles.head >= 0)
        std::cout << "  head        " << linkName(model, roles.head) << "\n";
    if (roles.trunk >= 0)
        std::cout << "  trunk       " << linkName(model, roles.trunk) << "\n";
    for (const int wheel : roles.wheels)
        std::cout << "  wheel       " << linkName(model, wheel) << "\n";
    const Eigen::Vector3d anchorAt = setup.anchor.linkInWorld.translation();
    std::cout << "\nanchor: " << linkName(model, setup.anchor.link) << " at " << format(anchorAt.x()) << " " << format(anchorAt.y()) << " "
              << format(anchorAt.z()) << " m (world)\n";
    if (!setup.supportPolygon.empty()) {
        std::cout << "support polygon (m, world x/y):";
        for (const auto& p : setup.supportPolygon)
            std::cout << "  (" << format(p.x()) << ", " << format(p.y()) << ")";
        std::cout << "\n";
    }
    for (const NamedPose& pose : setup.namedPoses)
        std::cout << "named pose (SRDF): " << pose.name << "\n";
    std::cout << "\ndefault stack (docs/stack-format.md):\n" << json["stack"].dump(2) << "\n";
    return 0;
}

} // namespace marionette::cli
