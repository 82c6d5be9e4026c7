// URDF loading: a validation pass over the XML (for messages that name the element and its
// line), urdfdom for the model itself, then the link tree in depth-first pre-order.

#include "marionette/urdf.hpp"

#include "marionette/input.hpp"
#include "marionette/xacro.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <mutex>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace marionette {

namespace {

// ---------------------------------------------------------------------------------------------
// validation of the XML before urdfdom sees it

std::string lineOf(const tinyxml2::XMLElement* element)
{
    return "line " + std::to_string(element->GetLineNum());
}

std::string describe(const tinyxml2::XMLElement* element, const std::string& owner)
{
    std::string text = owner.empty() ? std::string() : owner + ", ";
    return text + "<" + element->Name() + "> at " + lineOf(element);
}

// Parses whitespace-separated numbers; returns a reason when the text is not `count` finite numbers.
std::string parseNumbers(const char* text, std::size_t count, std::vector<double>* out = nullptr)
{
    // tokens split by hand: an istringstream per attribute costs more than the rest of the check
    std::vector<double> values;
    std::string token;
    const std::string_view all(text);
    for (std::size_t at = 0; at < all.size();) {
        if (std::isspace(static_cast<unsigned char>(all[at]))) {
            ++at;
            continue;
        }
        std::size_t stop = at;
        while (stop < all.size() && !std::isspace(static_cast<unsigned char>(all[stop])))
            ++stop;
        token.assign(all.substr(at, stop - at));
        at = stop;
        char* end = nullptr;
        const double value = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0')
            return "'" + token + "' is not a number";
        if (!std::isfinite(value))
            return "'" + token + "' is not a finite number";
        values.push_back(value);
    }
    if (values.size() != count) {
        if (values.empty())
            return "is empty, expected " + std::to_string(count) + (count == 1 ? " number" : " numbers");
        return "has " + std::to_string(values.size()) + (values.size() == 1 ? " number" : " numbers") + ", expected " + std::to_string(count);
    }
    if (out)
        *out = std::move(values);
    return {};
}

struct ElementInfo {
    int line = 0;
    int order = 0; // position among elements of its kind in the document
};

struct Scan {
    std::string robotName;
    std::map<std::string, ElementInfo> links;
    std::map<std::string, ElementInfo> joints;
    std::map<std::string, std::string> jointParent; // joint → parent link
    std::map<std::string, std::string> jointChild;  // joint → child link
    std::set<std::string> unboundedLimits;           // revolute/prismatic joints whose <limit> has no lower nor upper
    std::vector<std::string> linksWithoutInertial;   // links with geometry but no <inertial>, in file order
};

class Validator {
public:
    explicit Validator(std::string file) : m_file(std::move(file)) {}

    std::optional<Error> run(const tinyxml2::XMLDocument& document, Scan& scan)
    {
        const tinyxml2::XMLElement* robot = document.RootElement();
        if (!robot)
            return fail("", "the document has no root element");
        if (std::string_view(robot->Name()) != "robot")
            return fail(lineOf(robot), std::string("not a URDF: the root element is <") + robot->Name() + ">, expected <robot>");
        if (const char* name = robot->Attribute("name"))
            scan.robotName = name;
        if (auto error = checkText(robot))
            return error;

        int linkOrder = 0;
        int jointOrder = 0;
        for (const auto* element = robot->FirstChildElement(); element; element = element->NextSiblingElement()) {
            const std::string_view tag = element->Name();
            if (tag == "link" && scan.links.size() >= limits::maxLinks)
                return fail(lineOf(element), "more than " + std::to_string(limits::maxLinks) + " links, the limit (docs/limits.md)");
            if (auto error = checkText(element))
                return error;
            if (tag == "link") {
                if (auto error = checkLink(element, scan, linkOrder++))
                    return error;
            } else if (tag == "joint") {
                if (auto error = checkJoint(element, scan, jointOrder++))
                    return error;
            } else if (tag == "material") {
                if (auto error = checkMaterial(element, "material '" + attr(element, "name") + "'"))
                    return error;
            }
        }
        if (scan.links.empty())
            return fail(lineOf(robot), "the robot has no <link>");
        return checkTree(scan, robot);
    }

private:
    // Names, URIs and every other attribute of an element and its descendants must be UTF-8:
    // they end up in JSON, which holds nothing else. An iterative walk (no recursion on depth).
    std::optional<Error> checkText(const tinyxml2::XMLElement* top) const
    {
        std::vector<const tinyxml2::XMLElement*> pending{top};
        while (!pending.empty()) {
            const tinyxml2::XMLElement* element = pending.back();
            pending.pop_back();
            if (!isUtf8(element->Name()))
                return fail(lineOf(element), "an element name is not UTF-8 text ('" + escapeNonUtf8(element->Name()) + "')");
            for (const auto* attribute = element->FirstAttribute(); attribute; attribute = attribute->Next())
                if (!isUtf8(attribute->Name()) || !isUtf8(attribute->Value()))
                    return fail(describe(element, ""), std::string("attribute ") + escapeNonUtf8(attribute->Name()) + " is not UTF-8 text ('" +
                                                           escapeNonUtf8(attribute->Value()) + "'): save the file as UTF-8");
            if (element != top || std::string_view(element->Name()) != "robot")
                for (const auto* child = element->FirstChildElement(); child; child = child->NextSiblingElement())
                    pending.push_back(child);
        }
        return std::nullopt;
    }

    static std::string attr(const tinyxml2::XMLElement* element, const char* name)
    {
        const char* value = element->Attribute(name);
        return value ? value : "";
    }

    Error fail(std::string where, std::string reason) const { return Error{m_file, std::move(where), std::move(reason)}; }

    // An attribute, when present, must hold `count` finite numbers.
    std::optional<Error> numbers(const tinyxml2::XMLElement* element, const char* name, std::size_t count, const std::string& owner)
    {
        const char* text = element->Attribute(name);
        if (!text)
            return std::nullopt;
        if (const std::string reason = parseNumbers(text, count); !reason.empty())
            return fail(describe(element, owner), std::string("attribute ") + name + " " + reason);
        return std::nullopt;
    }

    std::optional<Error> required(const tinyxml2::XMLElement* element, const char* name, std::size_t count, const std::string& owner)
    {
        if (!element->Attribute(name))
            return fail(describe(element, owner), std::string("attribute ") + name + " is missing");
        return numbers(element, name, count, owner);
    }

    std::optional<Error> checkOrigin(const tinyxml2::XMLElement* parent, const std::string& owner)
    {
        if (const auto* origin = parent->FirstChildElement("origin")) {
            if (auto error = numbers(origin, "xyz", 3, owner))
                return error;
            if (auto error = numbers(origin, "rpy", 3, owner))
                return error;
        }
        return std::nullopt;
    }

    std::optional<Error> checkGeometry(const tinyxml2::XMLElement* parent, const std::string& owner)
    {
        const auto* geometry = parent->FirstChildElement("geometry");
        if (!geometry)
            return fail(describe(parent, owner), "<geometry> is missing");
        const auto* shape = geometry->FirstChildElement();
        if (!shape)
            return fail(describe(geometry, owner), "the geometry has no shape (box, cylinder, sphere or mesh)");
        const std::string_view kind = shape->Name();
        if (kind == "box")
            return required(shape, "size", 3, owner);
        if (kind == "cylinder") {
            if (auto error = required(shape, "radius", 1, owner))
                return error;
            return required(shape, "length", 1, owner);
        }
        if (kind == "sphere")
            return required(shape, "radius", 1, owner);
        if (kind == "mesh") {
            if (attr(shape, "filename").empty())
                return fail(describe(shape, owner), "attribute filename is missing or empty");
            return numbers(shape, "scale", 3, owner);
        }
        return fail(describe(shape, owner), "unknown geometry <" + std::string(kind) + ">");
    }

    std::optional<Error> checkMaterial(const tinyxml2::XMLElement* material, const std::string& owner)
    {
        if (const auto* color = material->FirstChildElement("color"))
            return required(color, "rgba", 4, owner);
        return std::nullopt;
    }

    std::optional<Error> checkLink(const tinyxml2::XMLElement* link, Scan& scan, int order)
    {
        const std::string name = attr(link, "name");
        if (name.empty())
            return fail(lineOf(link), "a <link> has no name");
        if (const auto previous = scan.links.find(name); previous != scan.links.end())
            return fail(lineOf(link), "link '" + name + "' is defined twice (first at line " + std::to_string(previous->second.line) + ")");
        scan.links[name] = ElementInfo{link->GetLineNum(), order};
        const std::string owner = "link '" + name + "'";

        const auto* inertial = link->FirstChildElement("inertial");
        if (!inertial && (link->FirstChildElement("visual") || link->FirstChildElement("collision")))
            scan.linksWithoutInertial.push_back(name);
        if (inertial) {
            if (auto error = checkOrigin(inertial, owner))
                return error;
            const auto* mass = inertial->FirstChildElement("mass");
            if (!mass)
                return fail(describe(inertial, owner), "<mass> is missing");
            if (auto error = required(mass, "value", 1, owner))
                return error;
            if (mass->DoubleAttribute("value") < 0.0)
                return fail(describe(mass, owner), "the mass is negative");
            if (const auto* inertia = inertial->FirstChildElement("inertia")) {
                for (const char* component : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"})
                    if (auto error = required(inertia, component, 1, owner))
                        return error;
            }
        }
        for (const char* kind : {"visual", "collision"}) {
            for (const auto* part = link->FirstChildElement(kind); part; part = part->NextSiblingElement(kind)) {
                if (auto error = checkOrigin(part, owner))
                    return error;
                if (auto error = checkGeometry(part, owner))
                    return error;
                if (const auto* material = part->FirstChildElement("material"))
                    if (auto error = checkMaterial(material, owner))
                        return error;
            }
        }
        return std::nullopt;
    }

    std::optional<Error> checkJoint(const tinyxml2::XMLElement* joint, Scan& scan, int order)
    {
        const std::string name = attr(joint, "name");
        if (name.empty())
            return fail(lineOf(joint), "a <joint> has no name");
        if (const auto previous = scan.joints.find(name); previous != scan.joints.end())
            return fail(lineOf(joint), "joint '" + name + "' is defined twice (first at line " + std::to_string(previous->second.line) + ")");
        scan.joints[name] = ElementInfo{joint->GetLineNum(), order};
        const std::string owner = "joint '" + name + "'";
        const std::string where = owner + " at " + lineOf(joint);

        const std::string type = attr(joint, "type");
        if (type == "floating" || type == "planar")
            return fail(where, "joints of type '" + type + "' are not supported: Marionette lets the robot float and fixes one anchor link in the world instead; remove the joint (or make it fixed)");
        if (type != "revolute" && type != "continuous" && type != "prismatic" && type != "fixed")
            return fail(where, type.empty() ? "the joint has no type" : "unknown joint type '" + type + "'");

        const auto* parent = joint->FirstChildElement("parent");
        const auto* child = joint->FirstChildElement("child");
        if (!parent || attr(parent, "link").empty())
            return fail(where, "the joint has no <parent link=\"…\">");
        if (!child || attr(child, "link").empty())
            return fail(where, "the joint has no <child link=\"…\">");
        scan.jointParent[name] = attr(parent, "link");
        scan.jointChild[name] = attr(child, "link");

        if (auto error = checkOrigin(joint, owner))
            return error;
        if (const auto* axis = joint->FirstChildElement("axis")) {
            std::vector<double> xyz;
            if (auto error = numbers(axis, "xyz", 3, owner))
                return error;
            if (axis->Attribute("xyz") && type != "fixed") {
                parseNumbers(axis->Attribute("xyz"), 3, &xyz);
                if (std::hypot(xyz[0], xyz[1], xyz[2]) < 1e-12)
                    return fail(describe(axis, owner), "the axis is the zero vector");
            }
        }
        const auto* limit = joint->FirstChildElement("limit");
        if (limit) {
            for (const char* bound : {"lower", "upper", "effort", "velocity"})
                if (auto error = numbers(limit, bound, 1, owner))
                    return error;
            if ((type == "revolute" || type == "prismatic") && limit->DoubleAttribute("lower") > limit->DoubleAttribute("upper"))
                return fail(describe(limit, owner), "the lower limit is above the upper limit");
            // closed-loop mechanisms often give only effort and velocity: urdfdom would read 0 … 0
            if ((type == "revolute" || type == "prismatic") && !limit->Attribute("lower") && !limit->Attribute("upper"))
                scan.unboundedLimits.insert(name);
        } else if (type == "revolute" || type == "prismatic") {
            return fail(where, "a " + type + " joint needs a <limit> element");
        }
        if (const auto* mimic = joint->FirstChildElement("mimic")) {
            if (attr(mimic, "joint").empty())
                return fail(describe(mimic, owner), "attribute joint is missing");
            if (auto error = numbers(mimic, "multiplier", 1, owner))
                return error;
            if (auto error = numbers(mimic, "offset", 1, owner))
                return error;
        }
        if (const auto* dynamics = joint->FirstChildElement("dynamics")) {
            if (auto error = numbers(dynamics, "damping", 1, owner))
                return error;
            if (auto error = numbers(dynamics, "friction", 1, owner))
                return error;
        }
        return std::nullopt;
    }

    std::optional<Error> checkTree(const Scan& scan, const tinyxml2::XMLElement* robot)
    {
        std::map<std::string, std::string> parentJointOf; // link → joint
        for (const auto& [joint, parent] : scan.jointParent) {
            const std::string& child = scan.jointChild.at(joint);
            const std::string where = "joint '" + joint + "' at line " + std::to_string(scan.joints.at(joint).line);
            if (!scan.links.count(parent))
                return fail(where, "parent link '" + parent + "' does not exist");
            if (!scan.links.count(child))
                return fail(where, "child link '" + child + "' does not exist");
            if (parent == child)
                return fail(where, "the joint connects link '" + parent + "' to itself");
            if (const auto other = parentJointOf.find(child); other != parentJointOf.end())
                return fail(where, "link '" + child + "' already has the parent joint '" + other->second + "': a link can have only one parent");
            parentJointOf[child] = joint;
        }
        // mimics must name an existing joint
        for (const auto* element = robot->FirstChildElement("joint"); element; element = element->NextSiblingElement("joint")) {
            if (const auto* mimic = element->FirstChildElement("mimic")) {
                const std::string leader = attr(mimic, "joint");
                if (!scan.joints.count(leader))
                    return fail(describe(mimic, "joint '" + attr(element, "name") + "'"), "mimics joint '" + leader + "', which does not exist");
            }
        }
        std::vector<std::string> roots;
        for (const auto& [link, info] : scan.links)
            if (!parentJointOf.count(link))
                roots.push_back(link);
        std::sort(roots.begin(), roots.end(), [&](const std::string& a, const std::string& b) { return scan.links.at(a).line < scan.links.at(b).line; });
        if (roots.size() > 1) {
            std::string list;
            for (std::size_t i = 0; i < roots.size() && i < 4; ++i)
                list += (i ? ", '" : "'") + roots[i] + "' (line " + std::to_string(scan.links.at(roots[i]).line) + ")";
            return fail("", "the robot has " + std::to_string(roots.size()) + " root links, " + list + ": every link but one needs a parent joint");
        }
        // with one parent per link, links the root does not reach lie on a cycle
        std::set<std::string> reached;
        std::multimap<std::string, std::string> childrenOf; // link → child links, so the walk stays O(n log n)
        for (const auto& [joint, parent] : scan.jointParent)
            childrenOf.emplace(parent, scan.jointChild.at(joint));
        if (!roots.empty()) {
            std::vector<std::string> stack{roots.front()};
            while (!stack.empty()) {
                const std::string link = stack.back();
                stack.pop_back();
                reached.insert(link);
                const auto [first, last] = childrenOf.equal_range(link);
                for (auto child = first; child != last; ++child)
                    if (!reached.count(child->second))
                        stack.push_back(child->second);
            }
        }
        for (const auto& [link, info] : scan.links) {
            if (reached.count(link))
                continue;
            std::string cycle;
            std::string current = link;
            std::set<std::string> seen;
            while (!seen.count(current)) {
                seen.insert(current);
                const std::string& joint = parentJointOf.at(current);
                cycle += (cycle.empty() ? "" : " → ") + joint;
                current = scan.jointParent.at(joint);
            }
            return fail("joint '" + parentJointOf.at(link) + "' at line " + std::to_string(scan.joints.at(parentJointOf.at(link)).line),
                        "the joints form a cycle (" + cycle + "): a URDF must be a tree; declare loops with closing_<name>_1 / closing_<name>_2 frames instead");
        }
        return std::nullopt;
    }

    std::string m_file;
};

// ---------------------------------------------------------------------------------------------
// urdfdom, with its console messages captured instead of printed

class CapturingHandler final : public console_bridge::OutputHandler {
public:
    void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override
    {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
            errors.push_back(text);
    }
    std::vector<std::string> errors;
};

urdf::ModelInterfaceSharedPtr parseWithUrdfdom(const std::string& xml, std::vector<std::string>& errors)
{
    static std::mutex mutex; // console_bridge's output handler is process-wide
    const std::lock_guard lock(mutex);
    CapturingHandler handler;
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&handler);
    urdf::ModelInterfaceSharedPtr parsed;
    try {
        parsed = urdf::parseURDF(xml);
    } catch (const std::exception& exception) {
        handler.errors.push_back(exception.what());
    }
    console_bridge::useOutputHandler(previous);
    errors = std::move(handler.errors);
    return parsed;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose)
{
    Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
    // urdfdom stores the quaternion as x, y, z, w; Eigen's constructor takes w first
    const Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
    transform.linear() = rotation.normalized().toRotationMatrix();
    transform.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
    return transform;
}

// ---------------------------------------------------------------------------------------------
// resources

std::string lowercase(std::string text)
{
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

// The file itself, or a file in the same folder whose name differs only in case.
std::string existingFile(const fs::path& path)
{
    std::error_code error;
    if (fs::is_regular_file(path, error))
        return path.lexically_normal().string();
    const fs::path folder = path.parent_path();
    if (!fs::is_directory(folder, error))
        return {};
    const std::string wanted = lowercase(path.filename().string());
    for (const auto& entry : fs::directory_iterator(folder, error)) {
        if (lowercase(entry.path().filename().string()) == wanted && entry.is_regular_file(error))
            return entry.path().lexically_normal().string();
    }
    return {};
}

std::vector<fs::path> ancestors(const fs::path& folder)
{
    std::vector<fs::path> chain;
    fs::path current = fs::absolute(folder).lexically_normal();
    while (true) {
        chain.push_back(current);
        const fs::path parent = current.parent_path();
        if (parent == current || parent.empty())
            break;
        current = parent;
    }
    return chain;
}

std::vector<fs::path> packageRoots(const UrdfOptions& options)
{
    std::vector<fs::path> roots;
    for (const auto& path : options.packagePaths)
        roots.emplace_back(path);
    if (options.useRosPackagePath) {
        if (const char* ros = std::getenv("ROS_PACKAGE_PATH")) {
            std::stringstream list(ros);
            std::string entry;
            while (std::getline(list, entry, ':'))
                if (!entry.empty())
                    roots.emplace_back(entry);
        }
    }
    return roots;
}

} // namespace

std::string resolveResourceUri(std::string_view uriView, const std::string& urdfDir, const UrdfOptions& options)
{
    const std::string uri(uriView);
    const std::string packagePrefix = "package://";
    const std::string filePrefix = "file://";
    if (uri.rfind(packagePrefix, 0) == 0) {
        const std::string rest = uri.substr(packagePrefix.size());
        const std::vector<fs::path> roots = packageRoots(options);
        const std::vector<fs::path> up = ancestors(urdfDir);
        if (!rest.empty() && rest.front() == '/') {
            // package:///REST: no package name, REST relative to the roots, then to the URDF's folder and up
            const std::string relative = rest.substr(1);
            for (const auto& root : roots)
                if (auto found = existingFile(root / relative); !found.empty())
                    return found;
            for (const auto& folder : up)
                if (auto found = existingFile(folder / relative); !found.empty())
                    return found;
            return {};
        }
        const auto slash = rest.find('/');
        const std::string package = rest.substr(0, slash);
        const std::string relative = slash == std::string::npos ? std::string() : rest.substr(slash + 1);
        std::vector<fs::path> candidates = roots;
        candidates.insert(candidates.end(), up.begin(), up.end());
        for (const auto& root : candidates) {
            if (auto found = existingFile(root / package / relative); !found.empty())
                return found;
            if (root.filename() == package)
                if (auto found = existingFile(root / relative); !found.empty())
                    return found;
        }
        return {};
    }
    std::string path = uri;
    if (uri.rfind(filePrefix, 0) == 0)
        path = uri.substr(filePrefix.size());
    fs::path candidate(path);
    if (candidate.is_relative())
        candidate = fs::path(urdfDir) / candidate;
    return existingFile(candidate);
}

namespace {

// Why a URI did not resolve: its package is nowhere to be found, or the file is absent.
// Fills `resource`'s package fields and returns the reason as a sentence.
std::string unresolvedReason(const std::string& uri, const std::string& urdfDir, const UrdfOptions& options, UnresolvedResource& resource)
{
    const std::string packagePrefix = "package://";
    if (uri.rfind(packagePrefix, 0) != 0 || uri.size() <= packagePrefix.size() || uri[packagePrefix.size()] == '/')
        return "file absent";
    const std::string rest = uri.substr(packagePrefix.size());
    const std::string package = rest.substr(0, rest.find('/'));
    resource.package = package;
    std::vector<fs::path> candidates = packageRoots(options);
    const std::vector<fs::path> up = ancestors(urdfDir);
    candidates.insert(candidates.end(), up.begin(), up.end());
    std::error_code error;
    for (const auto& root : candidates) {
        if (fs::is_directory(root / package, error))
            return "file absent (package '" + package + "' found at " + (root / package).lexically_normal().string() + ")";
        if (root.filename() == package && fs::is_directory(root, error))
            return "file absent (package '" + package + "' found at " + root.lexically_normal().string() + ")";
    }
    resource.packageNotFound = true;
    return "package '" + package + "' not found (add the folder that holds it with --package-path or ROS_PACKAGE_PATH)";
}

Geometry convertGeometry(const urdf::GeometrySharedPtr& source, const std::string& urdfDir, const UrdfOptions& options)
{
    Geometry geometry;
    switch (source->type) {
    case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*source);
        geometry.type = GeometryType::Box;
        geometry.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
        break;
    }
    case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(*source);
        geometry.type = GeometryType::Cylinder;
        geometry.size = Eigen::Vector3d(cylinder.radius, cylinder.length, 0.0);
        break;
    }
    case urdf::Geometry::SPHERE: {
        const auto& sphere = static_cast<const urdf::Sphere&>(*source);
        geometry.type = GeometryType::Sphere;
        geometry.size = Eigen::Vector3d(sphere.radius, 0.0, 0.0);
        break;
    }
    case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(*source);
        geometry.type = GeometryType::Mesh;
        geometry.meshUri = mesh.filename;
        geometry.meshScale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
        geometry.meshPath = resolveResourceUri(mesh.filename, urdfDir, options);
        break;
    }
    }
    return geometry;
}

struct Builder {
    const urdf::ModelInterface& source;
    const Scan& scan;
    const std::string& file;
    const std::string& urdfDir;
    const UrdfOptions& options;
    Model model;
    std::vector<Warning> warnings;
    std::vector<UnresolvedResource> unresolved;
    std::map<std::string, int> linkIndex;
    std::map<std::string, int> jointIndex;

    // The link tree from `root` in depth-first pre-order, each joint just before its child link,
    // with an explicit stack: a chain of 100,000 links must not overflow the call stack.
    void addTree(const urdf::LinkConstSharedPtr& root)
    {
        struct Step {
            urdf::LinkConstSharedPtr link; // the link to add, or
            urdf::JointSharedPtr joint;    // the joint to add (then its child link), or
            int parentLink = -1;
            int finish = -1; // the link whose subtree is complete
        };
        std::vector<Step> pending{{root, nullptr, -1, -1}};
        while (!pending.empty()) {
            Step step = std::move(pending.back());
            pending.pop_back();
            if (step.finish >= 0) {
                model.links[step.finish].subtreeEnd = model.linkCount();
                continue;
            }
            int parentJoint = -1;
            urdf::LinkConstSharedPtr link = step.link;
            if (step.joint) {
                parentJoint = addJoint(*step.joint, step.parentLink);
                model.links[step.parentLink].childJoints.push_back(parentJoint);
                link = source.getLink(step.joint->child_link_name);
                model.joints[parentJoint].childLink = model.linkCount();
            }
            const int index = addLink(*link, parentJoint, step.parentLink);
            pending.push_back(Step{nullptr, nullptr, -1, index});
            // children in the order their joints appear in the file
            std::vector<urdf::JointSharedPtr> children = link->child_joints;
            std::sort(children.begin(), children.end(), [&](const auto& a, const auto& b) { return scan.joints.at(a->name).order < scan.joints.at(b->name).order; });
            for (auto child = children.rbegin(); child != children.rend(); ++child)
                pending.push_back(Step{nullptr, *child, index, -1});
        }
    }

    int addLink(const urdf::Link& link, int parentJoint, int parentLink)
    {
        const int index = model.linkCount();
        linkIndex[link.name] = index;
        Link& out = model.links.emplace_back();
        out.name = link.name;
        out.parentJoint = parentJoint;
        out.parentLink = parentLink;
        if (link.inertial) {
            const Eigen::Isometry3d frame = toIsometry(link.inertial->origin);
            out.mass = link.inertial->mass;
            out.centerOfMass = frame.translation();
            const auto& i = *link.inertial;
            Eigen::Matrix3d inertia;
            inertia << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
            out.inertia = frame.linear() * inertia * frame.linear().transpose();
        }
        addGeometry(link, out);
        return index;
    }

    void addGeometry(const urdf::Link& link, Link& out)
    {
        for (const auto& visual : link.visual_array) {
            if (!visual || !visual->geometry)
                continue;
            Visual& v = out.visuals.emplace_back();
            v.name = visual->name;
            v.origin = toIsometry(visual->origin);
            v.geometry = convertGeometry(visual->geometry, urdfDir, options);
            v.materialName = visual->material_name;
            urdf::MaterialSharedPtr material = visual->material;
            if (!material && !visual->material_name.empty())
                material = source.getMaterial(visual->material_name);
            if (material) {
                const auto& c = material->color;
                // urdfdom leaves the colour at 0,0,0,0 when a material has only a texture
                v.hasColor = c.r != 0.0f || c.g != 0.0f || c.b != 0.0f || c.a != 0.0f;
                if (v.hasColor)
                    v.color = Eigen::Vector4d(c.r, c.g, c.b, c.a);
                if (!material->texture_filename.empty()) {
                    v.texturePath = resolveResourceUri(material->texture_filename, urdfDir, options);
                    if (v.texturePath.empty())
                        warnUnresolved(link.name, material->texture_filename, "texture", "texture");
                }
            }
            warnIfUnresolved(link.name, v.geometry, "visual");
        }
        for (const auto& collision : link.collision_array) {
            if (!collision || !collision->geometry)
                continue;
            Collision& c = out.collisions.emplace_back();
            c.name = collision->name;
            c.origin = toIsometry(collision->origin);
            c.geometry = convertGeometry(collision->geometry, urdfDir, options);
            warnIfUnresolved(link.name, c.geometry, "collision");
        }
    }

    void warnIfUnresolved(const std::string& link, const Geometry& geometry, const char* kind)
    {
        if (geometry.type == GeometryType::Mesh && geometry.meshPath.empty())
            warnUnresolved(link, geometry.meshUri, kind, std::string(kind) + " mesh");
    }

    void warnUnresolved(const std::string& link, const std::string& uri, const char* use, const std::string& what)
    {
        UnresolvedResource& resource = unresolved.emplace_back(UnresolvedResource{link, uri, use, {}, false});
        const std::string reason = unresolvedReason(uri, urdfDir, options, resource);
        warnings.push_back(Warning{file, "link '" + link + "'", what + " '" + uri + "' does not resolve to a file: " + reason});
    }

    int addJoint(const urdf::Joint& joint, int parentLink)
    {
        const int index = model.jointCount();
        jointIndex[joint.name] = index;
        Joint& out = model.joints.emplace_back();
        out.name = joint.name;
        out.parentLink = parentLink;
        out.origin = toIsometry(joint.parent_to_joint_origin_transform);
        out.axis = Eigen::Vector3d(joint.axis.x, joint.axis.y, joint.axis.z);
        if (out.axis.norm() > 0.0)
            out.axis.normalize();
        switch (joint.type) {
        case urdf::Joint::REVOLUTE: out.type = JointType::Revolute; break;
        case urdf::Joint::CONTINUOUS: out.type = JointType::Continuous; break;
        case urdf::Joint::PRISMATIC: out.type = JointType::Prismatic; break;
        default: out.type = JointType::Fixed; break;
        }
        if (joint.limits) {
            if (out.type == JointType::Revolute || out.type == JointType::Prismatic) {
                out.limits.lower = joint.limits->lower;
                out.limits.upper = joint.limits->upper;
            }
            if (scan.unboundedLimits.count(joint.name)) {
                out.limits.lower = -std::numeric_limits<double>::infinity();
                out.limits.upper = std::numeric_limits<double>::infinity();
                warnings.push_back(Warning{file, "joint '" + joint.name + "' at line " + std::to_string(scan.joints.at(joint.name).line),
                                           "the <limit> has neither lower nor upper: the joint is unlimited in position (velocity and effort kept)"});
            }
            if (joint.limits->velocity > 0.0)
                out.limits.velocity = joint.limits->velocity;
            if (joint.limits->effort > 0.0)
                out.limits.effort = joint.limits->effort;
        }
        return index;
    }

    // Degrees of freedom in pre-order of the joints; mimics resolved to their (transitive) leader.
    std::optional<Error> assignDofs()
    {
        // a movable joint that mimics a joint turned fixed (a reduced model) moves on its own
        std::set<std::string> ownDof;
        for (int j = 0; j < model.jointCount(); ++j) {
            const urdf::JointConstSharedPtr sourceJoint = source.getJoint(model.joints[j].name);
            if (!model.joints[j].movable() || !sourceJoint->mimic)
                continue;
            const urdf::JointConstSharedPtr leader = source.getJoint(sourceJoint->mimic->joint_name);
            if (leader && leader->type == urdf::Joint::FIXED) {
                ownDof.insert(sourceJoint->name);
                warnings.push_back(Warning{file, "joint '" + sourceJoint->name + "' at line " + std::to_string(scan.joints.at(sourceJoint->name).line),
                                           "mimics the fixed joint '" + leader->name + "': the <mimic> is ignored and the joint moves on its own"});
            }
        }
        for (int j = 0; j < model.jointCount(); ++j) {
            const urdf::JointConstSharedPtr sourceJoint = source.getJoint(model.joints[j].name);
            if (model.joints[j].movable() && (!sourceJoint->mimic || ownDof.count(sourceJoint->name))) {
                model.joints[j].dof = model.dofCount();
                model.dofJoints.push_back(j);
            }
        }
        for (int j = 0; j < model.jointCount(); ++j) {
            Joint& joint = model.joints[j];
            const urdf::JointConstSharedPtr sourceJoint = source.getJoint(joint.name);
            if (!sourceJoint->mimic || ownDof.count(sourceJoint->name))
                continue;
            const std::string where = "joint '" + joint.name + "' at line " + std::to_string(scan.joints.at(joint.name).line);
            if (!joint.movable()) {
                // reduced models turn joints fixed and keep their <mimic>; check_urdf accepts them
                warnings.push_back(Warning{file, where, "a fixed joint cannot mimic another joint: its <mimic> of '" +
                                                            sourceJoint->mimic->joint_name + "' is ignored"});
                continue;
            }
            joint.mimicOf = jointIndex.at(sourceJoint->mimic->joint_name);
            double multiplier = 1.0;
            double offset = 0.0;
            urdf::JointConstSharedPtr current = sourceJoint;
            std::set<std::string> visited;
            while (current->mimic && !ownDof.count(current->name)) {
                if (!visited.insert(current->name).second)
                    return Error{file, where, "the mimic relations form a cycle"};
                offset = multiplier * current->mimic->offset + offset;
                multiplier *= current->mimic->multiplier;
                current = source.getJoint(current->mimic->joint_name);
            }
            const Joint& leader = model.joints[jointIndex.at(current->name)];
            if (!leader.movable())
                return Error{file, where, "mimics the fixed joint '" + leader.name + "'"};
            joint.dof = leader.dof;
            joint.multiplier = multiplier;
            joint.offset = offset;
        }
        return std::nullopt;
    }

    void findLoopFrames()
    {
        const std::string prefix = "closing_";
        for (const Link& link : model.links) {
            const std::string& name = link.name;
            if (name.rfind(prefix, 0) != 0 || name.size() < prefix.size() + 3)
                continue;
            const bool first = name.compare(name.size() - 2, 2, "_1") == 0;
            const bool second = name.compare(name.size() - 2, 2, "_2") == 0;
            if (!first && !second)
                continue;
            const std::string loop = name.substr(prefix.size(), name.size() - prefix.size() - 2);
            const std::string partner = prefix + loop + (first ? "_2" : "_1");
            const int partnerLink = model.findLink(partner);
            if (partnerLink < 0)
                warnings.push_back(Warning{file, "link '" + name + "' at line " + std::to_string(scan.links.at(name).line),
                                           "the loop frame has no partner '" + partner + "': loop '" + loop + "' is not closed"});
            else if (first)
                model.loopFrames.push_back(Model::LoopFrames{loop, model.findLink(name), partnerLink});
        }
    }

    // warnings about the mass: links without inertials, a robot without any mass
    void checkMass()
    {
        if (!scan.linksWithoutInertial.empty()) {
            std::string list;
            for (std::size_t i = 0; i < scan.linksWithoutInertial.size(); ++i) {
                if (i == 6) {
                    list += ", …";
                    break;
                }
                list += (i ? ", '" : "'") + scan.linksWithoutInertial[i] + "'";
            }
            const std::size_t count = scan.linksWithoutInertial.size();
            warnings.push_back(Warning{file, "", std::to_string(count) + (count == 1 ? " link has" : " links have") +
                                                     " geometry but no <inertial> (mass 0 kg): " + list});
        }
        if (model.totalMass <= 0.0)
            warnings.push_back(Warning{file, "", "the robot has no mass (0 kg): its centre of mass is undefined and centre-of-mass tasks are meaningless"});
    }
};

} // namespace

Result<LoadedModel> loadUrdfString(std::string_view xml, const std::string& sourceName, const std::string& baseDir,
                                   const UrdfOptions& options)
{
    const std::string text(xml);
    tinyxml2::XMLDocument document;
    if (document.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
        const int line = document.ErrorLineNum();
        // tinyxml2's text reads "Error=NAME ErrorID=N (0xN) Line number=L: DETAIL"; keep NAME and DETAIL
        std::string detail = document.ErrorStr() ? document.ErrorStr() : "";
        if (const auto colon = detail.find(": "); colon != std::string::npos)
            detail = detail.substr(colon + 2);
        std::string reason = std::string("not well-formed XML (") + document.ErrorName() + ")";
        if (!detail.empty() && detail.find("Error=") == std::string::npos)
            reason += ": " + detail;
        return Error{sourceName, line > 0 ? "line " + std::to_string(line) : std::string(), reason};
    }
    Scan scan;
    if (auto error = Validator(sourceName).run(document, scan))
        return *error;

    std::vector<std::string> urdfdomErrors;
    const urdf::ModelInterfaceSharedPtr parsed = parseWithUrdfdom(text, urdfdomErrors);
    if (!parsed) {
        std::string reason = "urdfdom rejected the file";
        if (!urdfdomErrors.empty())
            reason += ": " + urdfdomErrors.back();
        return Error{sourceName, "", reason};
    }

    Builder builder{*parsed, scan, sourceName, baseDir, options, {}, {}, {}, {}, {}};
    builder.model.name = parsed->getName();
    builder.model.sourcePath = sourceName;
    builder.addTree(parsed->getRoot());
    if (auto error = builder.assignDofs())
        return *error;
    builder.findLoopFrames();
    for (const Link& link : builder.model.links)
        builder.model.totalMass += link.mass;
    builder.checkMass();

    LoadedModel loaded;
    loaded.model = std::make_shared<const Model>(std::move(builder.model));
    loaded.warnings = std::move(builder.warnings);
    loaded.unresolved = std::move(builder.unresolved);
    return loaded;
}

Result<LoadedModel> loadUrdfFile(const std::string& path, const UrdfOptions& options)
{
    const auto text = readInputFile(path, "URDF file"); // regular files of bounded size only
    if (!text)
        return text.error();
    const std::string folder = fs::absolute(fs::path(path)).parent_path().string();
    if (isXacroFile(path)) {
        const auto expanded = expandXacro(path, options.packagePaths);
        if (!expanded)
            return expanded.error();
        return loadUrdfString(expanded.value(), path, folder, options);
    }
    return loadUrdfString(text.value(), path, folder, options);
}

} // namespace marionette
