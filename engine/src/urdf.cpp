// URDF loading: a validation pass over the XML (for messages that name the element and its
// line), then the model read from the same document, the link tree in depth-first pre-order.
// Over 600 lines on purpose: both passes walk the same elements, and one file keeps each rule next
// to the message that reports its breach.

#include "marionette/urdf.hpp"

#include "marionette/input.hpp"
#include "marionette/xacro.hpp"

#include <tinyxml2.h>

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
// validation of the XML: messages that name the element and its line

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
// reading the validated document
//
// The model is read from the tinyxml2 document the validator walked, with urdfdom's semantics
// (rpy as fixed-axis x-y-z angles, an absent <axis> along x, absent bounds 0, mimic multiplier 1
// and offset 0, a visual's material resolved by name against the robot's materials first).
// urdfdom parsed the text a second time, with TinyXML 1 and an istringstream per number: half of
// the load time of a 10,000-link robot. It stays the reference: test_urdf_reference compares both
// readings on every robot in robots/ and ../shared/robots.

const char* text(const tinyxml2::XMLElement* element, const char* name)
{
    const char* value = element ? element->Attribute(name) : nullptr;
    return value ? value : "";
}

// `count` numbers of a validated attribute, or `fallback` when it is absent
template <int N>
Eigen::Matrix<double, N, 1> vectorOf(const tinyxml2::XMLElement* element, const char* name, const Eigen::Matrix<double, N, 1>& fallback)
{
    const char* value = element ? element->Attribute(name) : nullptr;
    if (!value)
        return fallback;
    Eigen::Matrix<double, N, 1> out;
    const char* at = value;
    for (int i = 0; i < N; ++i) {
        char* end = nullptr;
        out[i] = std::strtod(at, &end);
        at = end;
    }
    return out;
}

double numberOf(const tinyxml2::XMLElement* element, const char* name, double fallback)
{
    return vectorOf<1>(element, name, Eigen::Matrix<double, 1, 1>(fallback))[0];
}

// the <origin> child of `parent`: xyz, and rpy as rotations about the fixed x, y, z axes
Eigen::Isometry3d originOf(const tinyxml2::XMLElement* parent)
{
    const auto* origin = parent->FirstChildElement("origin");
    Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
    if (!origin)
        return transform;
    const Eigen::Vector3d rpy = vectorOf<3>(origin, "rpy", Eigen::Vector3d::Zero());
    transform.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                             .toRotationMatrix();
    transform.translation() = vectorOf<3>(origin, "xyz", Eigen::Vector3d::Zero());
    return transform;
}

struct Material {
    bool hasColor = false;
    Eigen::Vector4d color = Eigen::Vector4d(0.0, 0.0, 0.0, 1.0);
    std::string texture;
};

Material materialOf(const tinyxml2::XMLElement* element)
{
    Material material;
    if (const auto* color = element->FirstChildElement("color"); color && color->Attribute("rgba")) {
        material.hasColor = true;
        material.color = vectorOf<4>(color, "rgba", material.color);
    }
    if (const auto* texture = element->FirstChildElement("texture"))
        material.texture = text(texture, "filename");
    return material;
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

// the shape of a validated <visual> or <collision>
Geometry geometryOf(const tinyxml2::XMLElement* part, const std::string& urdfDir, const UrdfOptions& options)
{
    Geometry geometry;
    const auto* shape = part->FirstChildElement("geometry")->FirstChildElement();
    const std::string_view kind = shape->Name();
    if (kind == "box") {
        geometry.type = GeometryType::Box;
        geometry.size = vectorOf<3>(shape, "size", Eigen::Vector3d::Zero());
    } else if (kind == "cylinder") {
        geometry.type = GeometryType::Cylinder;
        geometry.size = Eigen::Vector3d(numberOf(shape, "radius", 0.0), numberOf(shape, "length", 0.0), 0.0);
    } else if (kind == "sphere") {
        geometry.type = GeometryType::Sphere;
        geometry.size = Eigen::Vector3d(numberOf(shape, "radius", 0.0), 0.0, 0.0);
    } else {
        geometry.type = GeometryType::Mesh;
        geometry.meshUri = text(shape, "filename");
        geometry.meshScale = vectorOf<3>(shape, "scale", Eigen::Vector3d::Ones());
        geometry.meshPath = resolveResourceUri(geometry.meshUri, urdfDir, options);
    }
    return geometry;
}

struct Builder {
    const tinyxml2::XMLElement* robot;
    const Scan& scan;
    const std::string& file;
    const std::string& urdfDir;
    const UrdfOptions& options;
    Model model;
    std::vector<Warning> warnings;
    std::vector<UnresolvedResource> unresolved;
    std::map<std::string, int> linkIndex;
    std::map<std::string, int> jointIndex;
    std::map<std::string, const tinyxml2::XMLElement*> linkElements;
    std::map<std::string, const tinyxml2::XMLElement*> jointElements;
    std::map<std::string, std::vector<const tinyxml2::XMLElement*>> childJoints; // link → its child joints, in file order
    std::map<const tinyxml2::XMLElement*, Material> visualMaterials;            // <visual> → its resolved material

    // The elements by name, and each visual's material as urdfdom resolves it: the robot's
    // material of that name, else the first visual's own definition under that name.
    // Returns the root link (the validator made sure there is exactly one).
    std::string index()
    {
        std::map<std::string, Material> materials;
        for (const auto* element = robot->FirstChildElement("material"); element; element = element->NextSiblingElement("material"))
            materials.emplace(text(element, "name"), materialOf(element));
        std::set<std::string> children;
        for (const auto* element = robot->FirstChildElement(); element; element = element->NextSiblingElement()) {
            const std::string_view tag = element->Name();
            if (tag == "joint") {
                jointElements.emplace(text(element, "name"), element);
                childJoints[text(element->FirstChildElement("parent"), "link")].push_back(element);
                children.insert(text(element->FirstChildElement("child"), "link"));
            } else if (tag == "link") {
                linkElements.emplace(text(element, "name"), element);
                for (const auto* visual = element->FirstChildElement("visual"); visual; visual = visual->NextSiblingElement("visual")) {
                    const auto* material = visual->FirstChildElement("material");
                    if (!material)
                        continue;
                    const auto known = materials.emplace(text(material, "name"), materialOf(material)).first;
                    visualMaterials.emplace(visual, known->second);
                }
            }
        }
        for (const auto* element = robot->FirstChildElement("link"); element; element = element->NextSiblingElement("link"))
            if (!children.count(text(element, "name")))
                return text(element, "name");
        return {};
    }

    // The link tree from `root` in depth-first pre-order, each joint just before its child link
    // and siblings in file order, with an explicit stack: a chain of 100,000 links must not
    // overflow the call stack.
    void addTree(const std::string& root)
    {
        struct Step {
            const tinyxml2::XMLElement* link = nullptr;  // the link to add, or
            const tinyxml2::XMLElement* joint = nullptr; // the joint to add (then its child link), or
            int parentLink = -1;
            int finish = -1; // the link whose subtree is complete
        };
        std::vector<Step> pending{{linkElements.at(root), nullptr, -1, -1}};
        while (!pending.empty()) {
            const Step step = pending.back();
            pending.pop_back();
            if (step.finish >= 0) {
                model.links[step.finish].subtreeEnd = model.linkCount();
                continue;
            }
            int parentJoint = -1;
            const tinyxml2::XMLElement* link = step.link;
            if (step.joint) {
                parentJoint = addJoint(step.joint, step.parentLink);
                model.links[step.parentLink].childJoints.push_back(parentJoint);
                link = linkElements.at(text(step.joint->FirstChildElement("child"), "link"));
                model.joints[parentJoint].childLink = model.linkCount();
            }
            const int index = addLink(link, parentJoint, step.parentLink);
            pending.push_back(Step{nullptr, nullptr, -1, index});
            if (const auto found = childJoints.find(model.links[index].name); found != childJoints.end())
                for (auto child = found->second.rbegin(); child != found->second.rend(); ++child)
                    pending.push_back(Step{nullptr, *child, index, -1});
        }
    }

    int addLink(const tinyxml2::XMLElement* link, int parentJoint, int parentLink)
    {
        const int index = model.linkCount();
        Link& out = model.links.emplace_back();
        out.name = text(link, "name");
        linkIndex[out.name] = index;
        out.parentJoint = parentJoint;
        out.parentLink = parentLink;
        if (const auto* inertial = link->FirstChildElement("inertial")) {
            const Eigen::Isometry3d frame = originOf(inertial);
            out.mass = numberOf(inertial->FirstChildElement("mass"), "value", 0.0);
            out.centerOfMass = frame.translation();
            const auto* i = inertial->FirstChildElement("inertia");
            const double xx = numberOf(i, "ixx", 0.0), xy = numberOf(i, "ixy", 0.0), xz = numberOf(i, "ixz", 0.0);
            const double yy = numberOf(i, "iyy", 0.0), yz = numberOf(i, "iyz", 0.0), zz = numberOf(i, "izz", 0.0);
            Eigen::Matrix3d inertia;
            inertia << xx, xy, xz, xy, yy, yz, xz, yz, zz;
            out.inertia = frame.linear() * inertia * frame.linear().transpose();
        }
        addGeometry(link, out);
        return index;
    }

    void addGeometry(const tinyxml2::XMLElement* link, Link& out)
    {
        for (const auto* visual = link->FirstChildElement("visual"); visual; visual = visual->NextSiblingElement("visual")) {
            Visual& v = out.visuals.emplace_back();
            v.name = text(visual, "name");
            v.origin = originOf(visual);
            v.geometry = geometryOf(visual, urdfDir, options);
            if (const auto found = visualMaterials.find(visual); found != visualMaterials.end()) {
                const Material& material = found->second;
                v.materialName = text(visual->FirstChildElement("material"), "name");
                v.hasColor = material.hasColor;
                if (v.hasColor)
                    v.color = material.color;
                if (!material.texture.empty()) {
                    v.texturePath = resolveResourceUri(material.texture, urdfDir, options);
                    if (v.texturePath.empty())
                        warnUnresolved(out.name, material.texture, "texture", "texture");
                }
            }
            warnIfUnresolved(out.name, v.geometry, "visual");
        }
        for (const auto* collision = link->FirstChildElement("collision"); collision; collision = collision->NextSiblingElement("collision")) {
            Collision& c = out.collisions.emplace_back();
            c.name = text(collision, "name");
            c.origin = originOf(collision);
            c.geometry = geometryOf(collision, urdfDir, options);
            warnIfUnresolved(out.name, c.geometry, "collision");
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

    int addJoint(const tinyxml2::XMLElement* joint, int parentLink)
    {
        const int index = model.jointCount();
        Joint& out = model.joints.emplace_back();
        out.name = text(joint, "name");
        jointIndex[out.name] = index;
        out.parentLink = parentLink;
        out.origin = originOf(joint);
        // no <axis>: along x; an <axis> without xyz: the zero vector, as urdfdom reads them
        const auto* axis = joint->FirstChildElement("axis");
        out.axis = axis ? vectorOf<3>(axis, "xyz", Eigen::Vector3d::Zero()) : Eigen::Vector3d::UnitX();
        if (out.axis.norm() > 0.0)
            out.axis.normalize();
        const std::string_view type = text(joint, "type");
        out.type = type == "revolute" ? JointType::Revolute : type == "continuous" ? JointType::Continuous : type == "prismatic" ? JointType::Prismatic : JointType::Fixed;
        if (const auto* limit = joint->FirstChildElement("limit")) {
            if (out.type == JointType::Revolute || out.type == JointType::Prismatic) {
                out.limits.lower = numberOf(limit, "lower", 0.0);
                out.limits.upper = numberOf(limit, "upper", 0.0);
            }
            if (scan.unboundedLimits.count(out.name)) {
                out.limits.lower = -std::numeric_limits<double>::infinity();
                out.limits.upper = std::numeric_limits<double>::infinity();
                warnings.push_back(Warning{file, "joint '" + out.name + "' at line " + std::to_string(scan.joints.at(out.name).line),
                                           "the <limit> has neither lower nor upper: the joint is unlimited in position (velocity and effort kept)"});
            }
            if (const double velocity = numberOf(limit, "velocity", 0.0); velocity > 0.0)
                out.limits.velocity = velocity;
            if (const double effort = numberOf(limit, "effort", 0.0); effort > 0.0)
                out.limits.effort = effort;
        }
        return index;
    }

    // the <mimic> of a joint, or null
    const tinyxml2::XMLElement* mimicOf(const std::string& joint) const { return jointElements.at(joint)->FirstChildElement("mimic"); }
    bool fixedJoint(const std::string& joint) const { return std::string_view(text(jointElements.at(joint), "type")) == "fixed"; }

    // Degrees of freedom in pre-order of the joints; mimics resolved to their (transitive) leader.
    std::optional<Error> assignDofs()
    {
        // a movable joint that mimics a joint turned fixed (a reduced model) moves on its own
        std::set<std::string> ownDof;
        for (int j = 0; j < model.jointCount(); ++j) {
            const std::string& name = model.joints[j].name;
            const auto* mimic = mimicOf(name);
            if (!model.joints[j].movable() || !mimic)
                continue;
            const std::string leader = text(mimic, "joint");
            if (fixedJoint(leader)) {
                ownDof.insert(name);
                warnings.push_back(Warning{file, "joint '" + name + "' at line " + std::to_string(scan.joints.at(name).line),
                                           "mimics the fixed joint '" + leader + "': the <mimic> is ignored and the joint moves on its own"});
            }
        }
        for (int j = 0; j < model.jointCount(); ++j) {
            const std::string& name = model.joints[j].name;
            if (model.joints[j].movable() && (!mimicOf(name) || ownDof.count(name))) {
                model.joints[j].dof = model.dofCount();
                model.dofJoints.push_back(j);
            }
        }
        for (int j = 0; j < model.jointCount(); ++j) {
            Joint& joint = model.joints[j];
            const auto* mimic = mimicOf(joint.name);
            if (!mimic || ownDof.count(joint.name))
                continue;
            const std::string where = "joint '" + joint.name + "' at line " + std::to_string(scan.joints.at(joint.name).line);
            if (!joint.movable()) {
                // reduced models turn joints fixed and keep their <mimic>; check_urdf accepts them
                warnings.push_back(Warning{file, where, "a fixed joint cannot mimic another joint: its <mimic> of '" + std::string(text(mimic, "joint")) + "' is ignored"});
                continue;
            }
            joint.mimicOf = jointIndex.at(text(mimic, "joint"));
            double multiplier = 1.0;
            double offset = 0.0;
            std::string current = joint.name;
            std::set<std::string> visited;
            while (mimicOf(current) && !ownDof.count(current)) {
                if (!visited.insert(current).second)
                    return Error{file, where, "the mimic relations form a cycle"};
                const auto* step = mimicOf(current);
                offset = multiplier * numberOf(step, "offset", 0.0) + offset;
                multiplier *= numberOf(step, "multiplier", 1.0);
                current = text(step, "joint");
            }
            const Joint& leader = model.joints[jointIndex.at(current)];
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

    Builder builder{document.RootElement(), scan, sourceName, baseDir, options, {}, {}, {}, {}, {}, {}, {}, {}, {}};
    builder.model.name = scan.robotName;
    builder.model.sourcePath = sourceName;
    builder.addTree(builder.index());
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
