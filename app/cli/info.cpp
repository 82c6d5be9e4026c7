// marionette-cli info: what a URDF describes, as Marionette understands it.

#include "arguments.hpp"
#include "commands.hpp"

#include <marionette/kinematics.hpp>
#include <marionette/urdf.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace marionette::cli {

namespace {

nlohmann::json finiteOrNull(double value)
{
    return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

std::string unitOf(const Joint& joint)
{
    return joint.type == JointType::Prismatic ? "m" : "rad";
}

std::string formatNumber(double value)
{
    std::ostringstream text;
    text << std::setprecision(6) << value;
    return text.str();
}

std::string describeJoint(const Model& model, const Joint& joint)
{
    std::ostringstream text;
    text << joint.name << " [" << toString(joint.type);
    if (joint.movable()) {
        text << ", axis " << formatNumber(joint.axis.x()) << " " << formatNumber(joint.axis.y()) << " " << formatNumber(joint.axis.z());
        if (joint.limits.bounded())
            text << ", " << formatNumber(joint.limits.lower) << " … " << formatNumber(joint.limits.upper) << " " << unitOf(joint);
        else
            text << ", unbounded";
        if (std::isfinite(joint.limits.velocity))
            text << ", " << formatNumber(joint.limits.velocity) << " " << unitOf(joint) << "/s";
        if (joint.isMimic())
            text << ", mimics " << model.joints[joint.mimicOf].name << " (× " << formatNumber(joint.multiplier) << " + " << formatNumber(joint.offset) << ")";
    }
    text << "]";
    return text.str();
}

// Indentation grows with depth up to this many levels; deeper lines say their depth instead, so
// a long chain prints in linear, not quadratic, space.
constexpr int maxIndentDepth = 32;

std::string indent(int depth)
{
    if (depth <= maxIndentDepth)
        return std::string(2 * depth, ' ');
    return std::string(2 * maxIndentDepth, ' ') + "[depth " + std::to_string(depth) + "] ";
}

// The link tree in pre-order (the model's link order), without recursion.
void printTree(const Model& model, std::ostream& out)
{
    std::vector<int> depth(model.links.size(), 1);
    for (int link = 0; link < model.linkCount(); ++link) {
        const Link& l = model.links[link];
        if (l.parentLink >= 0)
            depth[link] = depth[l.parentLink] + 2;
        if (l.parentJoint >= 0)
            out << indent(depth[link] - 1) << "└ " << describeJoint(model, model.joints[l.parentJoint]) << "\n";
        out << indent(depth[link]) << l.name;
        if (l.mass > 0.0)
            out << "  " << formatNumber(l.mass) << " kg";
        out << "\n";
    }
}

} // namespace

int runInfo(const Arguments& args)
{
    ArgumentParser parser("marionette-cli info", "marionette-cli info ROBOT.urdf [--package-path DIR]... [--json]\n\n"
                                                 "Prints the link tree, the joints with their type, axis and limits (rad or m), mimic\n"
                                                 "relations, the degrees of freedom, the total mass (kg), the centre of mass at the\n"
                                                 "zero pose (m, in the root link's frame), the meshes that do not resolve and every warning\n"
                                                 "(ignored <mimic> on fixed joints, limits without bounds, missing inertials, unpaired loop frames).");
    parser.addOption("--package-path", "a package root for package:// URIs (repeatable)", "DIR");
    parser.addFlag("--json", "print one JSON object instead of text");
    if (const auto done = parser.parseCommand(args, 1, "one URDF file"))
        return *done;

    UrdfOptions options;
    options.packagePaths = parser.values("--package-path");
    const auto loaded = loadUrdfFile(parser.positionals().front(), options);
    if (!loaded) {
        std::cerr << "marionette-cli info: " << loaded.error().message() << "\n";
        return 2;
    }
    const Model& model = *loaded->model;
    for (const Warning& warning : loaded->warnings)
        std::cerr << "warning: " << warning.message() << "\n";

    KinematicsData data(model);
    forwardKinematics(model, data, Eigen::VectorXd::Zero(model.dofCount()));
    const Eigen::Vector3d com = model.totalMass > 0.0 ? centerOfMass(model, data, 0) : Eigen::Vector3d::Zero();

    // every warning as "place: reason"; the unresolved meshes and textures also on their own
    std::vector<std::string> warnings;
    std::vector<std::string> unresolved;
    for (const Warning& warning : loaded->warnings) {
        const std::string line = warning.where.empty() ? warning.reason : warning.where + ": " + warning.reason;
        warnings.push_back(line);
        if (warning.reason.find("does not resolve to a file") != std::string::npos)
            unresolved.push_back(line);
    }

    if (parser.has("--json")) {
        nlohmann::json json;
        json["name"] = model.name;
        json["file"] = model.sourcePath;
        json["root"] = model.links.front().name;
        json["links"] = nlohmann::json::array();
        for (const Link& link : model.links) {
            json["links"].push_back({{"name", link.name},
                                     {"parent", link.parentLink < 0 ? nlohmann::json(nullptr) : nlohmann::json(model.links[link.parentLink].name)},
                                     {"mass", link.mass},
                                     {"visuals", link.visuals.size()},
                                     {"collisions", link.collisions.size()}});
        }
        json["joints"] = nlohmann::json::array();
        for (const Joint& joint : model.joints) {
            nlohmann::json mimic = nullptr;
            if (joint.isMimic())
                mimic = {{"joint", model.joints[joint.mimicOf].name}, {"multiplier", joint.multiplier}, {"offset", joint.offset}};
            json["joints"].push_back({{"name", joint.name},
                                      {"type", std::string(toString(joint.type))},
                                      {"parent", model.links[joint.parentLink].name},
                                      {"child", model.links[joint.childLink].name},
                                      {"axis", {joint.axis.x(), joint.axis.y(), joint.axis.z()}},
                                      {"lower", joint.movable() ? finiteOrNull(joint.limits.lower) : nlohmann::json(nullptr)},
                                      {"upper", joint.movable() ? finiteOrNull(joint.limits.upper) : nlohmann::json(nullptr)},
                                      {"velocity", joint.movable() ? finiteOrNull(joint.limits.velocity) : nlohmann::json(nullptr)},
                                      {"effort", joint.movable() ? finiteOrNull(joint.limits.effort) : nlohmann::json(nullptr)},
                                      {"unit", joint.movable() ? unitOf(joint) : std::string()},
                                      {"mimic", mimic}});
        }
        json["dof"] = model.dofCount();
        json["mass"] = model.totalMass;
        json["com"] = {com.x(), com.y(), com.z()};
        json["com_frame"] = model.links.front().name;
        json["units"] = {{"length", "m"}, {"angle", "rad"}, {"mass", "kg"}};
        json["loops"] = nlohmann::json::array();
        for (const auto& loop : model.loopFrames)
            json["loops"].push_back({{"name", loop.name}, {"first", model.links[loop.first].name}, {"second", model.links[loop.second].name}});
        json["unresolved_meshes"] = unresolved;
        json["warnings"] = warnings;
        std::cout << json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n"; // a file name need not be UTF-8
        return 0;
    }

    int counts[4] = {0, 0, 0, 0};
    int mimics = 0;
    for (const Joint& joint : model.joints) {
        ++counts[static_cast<int>(joint.type)];
        mimics += joint.isMimic() ? 1 : 0;
    }
    std::cout << "robot '" << model.name << "' (" << model.sourcePath << ")\n"
              << model.linkCount() << " links, " << model.jointCount() << " joints: " << counts[0] << " revolute, " << counts[1]
              << " continuous, " << counts[2] << " prismatic, " << counts[3] << " fixed; " << mimics << " mimic\n"
              << model.dofCount() << " degrees of freedom\n"
              << "total mass " << formatNumber(model.totalMass) << " kg\n"
              << "centre of mass at the zero pose: " << formatNumber(com.x()) << " " << formatNumber(com.y()) << " " << formatNumber(com.z())
              << " m in the frame of root link '" << model.links.front().name << "'\n";
    for (const auto& loop : model.loopFrames)
        std::cout << "loop '" << loop.name << "': " << model.links[loop.first].name << " ↔ " << model.links[loop.second].name << "\n";
    std::cout << "\ntree:\n";
    printTree(model, std::cout);
    std::cout << "\nunresolved meshes: " << (unresolved.empty() ? "none" : std::to_string(unresolved.size())) << "\n";
    for (const auto& line : unresolved)
        std::cout << "  " << line << "\n";
    std::cout << "\nwarnings: " << (warnings.empty() ? "none" : std::to_string(warnings.size())) << "\n";
    for (const auto& line : warnings)
        std::cout << "  " << line << "\n";
    return 0;
}

} // namespace marionette::cli
