// MoveIt SRDF reading (through tinyxml2) and the roles it names.

#include "marionette/srdf.hpp"

#include "marionette/setup.hpp"

#include <tinyxml2.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace marionette {

namespace {

std::string attr(const tinyxml2::XMLElement* element, const char* name)
{
    const char* value = element->Attribute(name);
    return value ? value : "";
}

std::string at(const tinyxml2::XMLElement* element) { return "<" + std::string(element->Name()) + "> at line " + std::to_string(element->GetLineNum()); }

std::string lowercase(std::string text)
{
    for (char& c : text)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return text;
}

// "left", "right" or "" from a group or effector name
std::string sideOf(const std::string& name)
{
    const std::string lower = lowercase(name);
    auto endsWith = [&](const char* suffix) { return lower.size() >= 2 && lower.compare(lower.size() - 2, 2, suffix) == 0; };
    if (lower.find("left") != std::string::npos || lower.rfind("l_", 0) == 0 || endsWith("_l"))
        return "left";
    if (lower.find("right") != std::string::npos || lower.rfind("r_", 0) == 0 || endsWith("_r"))
        return "right";
    return "";
}

} // namespace

Result<Srdf> readSrdfString(std::string_view xml, const std::string& sourceName)
{
    const std::string text(xml);
    tinyxml2::XMLDocument document;
    if (document.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
        return Error{sourceName, document.ErrorLineNum() > 0 ? "line " + std::to_string(document.ErrorLineNum()) : std::string(),
                     std::string("not well-formed XML (") + document.ErrorName() + ")"};
    const tinyxml2::XMLElement* robot = document.RootElement();
    if (!robot || std::string_view(robot->Name()) != "robot")
        return Error{sourceName, robot ? at(robot) : std::string(), "not an SRDF: the root element must be <robot>"};
    Srdf srdf;
    srdf.robotName = attr(robot, "name");
    for (const auto* element = robot->FirstChildElement(); element; element = element->NextSiblingElement()) {
        const std::string_view tag = element->Name();
        if (tag == "group") {
            Srdf::Group group;
            group.name = attr(element, "name");
            if (group.name.empty())
                return Error{sourceName, at(element), "a group needs a name"};
            for (const auto* part = element->FirstChildElement(); part; part = part->NextSiblingElement()) {
                const std::string_view kind = part->Name();
                if (kind == "link")
                    group.links.push_back(attr(part, "name"));
                else if (kind == "joint")
                    group.joints.push_back(attr(part, "name"));
                else if (kind == "chain") {
                    if (attr(part, "base_link").empty() || attr(part, "tip_link").empty())
                        return Error{sourceName, at(part), "a chain needs base_link and tip_link"};
                    group.chains.emplace_back(attr(part, "base_link"), attr(part, "tip_link"));
                } else if (kind == "group")
                    group.subgroups.push_back(attr(part, "name"));
            }
            srdf.groups.push_back(std::move(group));
        } else if (tag == "end_effector") {
            Srdf::EndEffector effector{attr(element, "name"), attr(element, "parent_link"), attr(element, "group"), attr(element, "parent_group")};
            if (effector.parentLink.empty())
                return Error{sourceName, at(element), "an end effector needs a parent_link"};
            srdf.endEffectors.push_back(std::move(effector));
        } else if (tag == "group_state") {
            Srdf::GroupState state{attr(element, "name"), attr(element, "group"), {}};
            for (const auto* joint = element->FirstChildElement("joint"); joint; joint = joint->NextSiblingElement("joint")) {
                const std::string value = attr(joint, "value");
                char* end = nullptr;
                const double number = std::strtod(value.c_str(), &end);
                if (value.empty() || *end != '\0' || !std::isfinite(number))
                    return Error{sourceName, at(joint), "joint '" + attr(joint, "name") + "' needs a finite value (rad or m)"};
                state.joints.emplace_back(attr(joint, "name"), number);
            }
            srdf.groupStates.push_back(std::move(state));
        } else if (tag == "disable_collisions") {
            Srdf::DisabledCollision pair{attr(element, "link1"), attr(element, "link2"), attr(element, "reason")};
            if (pair.link1.empty() || pair.link2.empty())
                return Error{sourceName, at(element), "disable_collisions needs link1 and link2"};
            srdf.disabledCollisions.push_back(std::move(pair));
        }
    }
    return srdf;
}

Result<Srdf> readSrdfFile(const std::string& path)
{
    std::ifstream stream(path, std::ios::binary);
    if (!stream)
        return Error{path, "", fs::exists(path) ? "cannot be opened for reading" : "no such file"};
    std::stringstream buffer;
    buffer << stream.rdbuf();
    return readSrdfString(buffer.str(), path);
}

std::string findSrdfBeside(const std::string& urdfPath)
{
    fs::path urdf(urdfPath);
    std::string stem = urdf.stem().string();
    if (fs::path(stem).extension() == ".urdf") // ROBOT.urdf.xacro
        stem = fs::path(stem).stem().string();
    std::error_code error;
    for (const fs::path& candidate : {urdf.parent_path() / (stem + ".srdf"), urdf.parent_path().parent_path() / "srdf" / (stem + ".srdf"),
                                      urdf.parent_path().parent_path() / "config" / (stem + ".srdf")})
        if (fs::is_regular_file(candidate, error))
            return candidate.string();
    return {};
}

std::vector<Warning> checkSrdf(const Model& model, const Srdf& srdf, const std::string& file)
{
    std::vector<Warning> warnings;
    std::set<std::string> reported;
    auto link = [&](const std::string& name, const std::string& where) {
        if (model.findLink(name) < 0 && reported.insert(name).second)
            warnings.push_back(Warning{file, where, "the robot has no link '" + name + "'"});
    };
    for (const auto& group : srdf.groups) {
        for (const auto& l : group.links)
            link(l, "group '" + group.name + "'");
        for (const auto& [base, tip] : group.chains) {
            link(base, "group '" + group.name + "'");
            link(tip, "group '" + group.name + "'");
        }
    }
    for (const auto& effector : srdf.endEffectors)
        link(effector.parentLink, "end_effector '" + effector.name + "'");
    for (const auto& state : srdf.groupStates)
        for (const auto& [joint, value] : state.joints)
            if (model.findJoint(joint) < 0 && reported.insert(joint).second)
                warnings.push_back(Warning{file, "group_state '" + state.name + "'", "the robot has no joint '" + joint + "'"});
    return warnings;
}

std::vector<std::string> applySrdfRoles(const Model& model, const Srdf& srdf, RobotRoles& roles)
{
    std::vector<std::string> changes;
    auto setHand = [&](const std::string& side, int link, const std::string& why) {
        if (std::find(roles.tools.begin(), roles.tools.end(), link) == roles.tools.end()) {
            // the SRDF's tool replaces the guessed tool on the same limb
            for (int& tool : roles.tools)
                if (model.commonAncestor(tool, link) == tool || model.commonAncestor(tool, link) == link) {
                    tool = link;
                    break;
                }
            if (std::find(roles.tools.begin(), roles.tools.end(), link) == roles.tools.end())
                roles.tools.push_back(link);
        }
        if (side == "left")
            roles.leftHand = link;
        else if (side == "right")
            roles.rightHand = link;
        changes.push_back("SRDF: " + why + " → tool '" + model.links[link].name + "'");
    };
    for (const auto& group : srdf.groups) {
        const std::string lower = lowercase(group.name);
        if (group.chains.empty())
            continue;
        const int tip = model.findLink(group.chains.back().second);
        if (tip < 0)
            continue;
        const std::string side = sideOf(group.name);
        if (lower.find("leg") != std::string::npos || lower.find("foot") != std::string::npos) {
            for (std::size_t i = 0; i < roles.feet.size(); ++i) {
                const int foot = roles.feet[i].link;
                if (model.commonAncestor(foot, tip) == foot || model.commonAncestor(foot, tip) == tip) {
                    if (side == "left")
                        roles.leftFoot = int(i);
                    else if (side == "right")
                        roles.rightFoot = int(i);
                    changes.push_back("SRDF: group '" + group.name + "' is the " + (side.empty() ? "" : side + " ") + "leg of foot '" +
                                      model.links[foot].name + "'");
                }
            }
        } else if (lower.find("head") != std::string::npos || lower.find("neck") != std::string::npos) {
            roles.head = tip;
            changes.push_back("SRDF: group '" + group.name + "' → head '" + model.links[tip].name + "'");
        } else if (lower.find("arm") != std::string::npos || lower.find("hand") != std::string::npos || lower.find("manipulator") != std::string::npos) {
            setHand(side, tip, "group '" + group.name + "'");
        }
    }
    for (const auto& effector : srdf.endEffectors) {
        const int link = model.findLink(effector.parentLink);
        if (link < 0)
            continue;
        setHand(sideOf(effector.name), link, "end effector '" + effector.name + "'");
    }
    return changes;
}

} // namespace marionette
