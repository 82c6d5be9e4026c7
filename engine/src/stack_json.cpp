// The stack format: reading, with errors that name the file, the task and the member, and
// writing. Over 600 lines on purpose: each member of each task kind is read and written side by
// side, so that the reader and the writer cannot drift apart.

#include "marionette/stack_json.hpp"

#include "marionette/input.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace marionette {

namespace {

using nlohmann::json;

const std::pair<const char*, TaskKind> kKinds[] = {
    {"position", TaskKind::Position},          {"orientation", TaskKind::Orientation}, {"axis_alignment", TaskKind::AxisAlignment},
    {"pose", TaskKind::Pose},                  {"center_of_mass", TaskKind::CenterOfMass}, {"joint_value", TaskKind::JointValue},
    {"posture", TaskKind::Posture},            {"loop_closure", TaskKind::LoopClosure}};

json vector3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json quaternion(const Eigen::Quaterniond& q) { return json{{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}; }

bool isIdentity(const Eigen::Matrix3d& m) { return m.isApprox(Eigen::Matrix3d::Identity(), 1e-15); }

json selectionToJson(const AxisSelection& selection)
{
    json out;
    const int count = selection.count();
    const char* names[] = {"x", "y", "z"};
    if (count == 3) {
        out["select"] = "all";
    } else if (count == 2) {
        out["select"] = "line";
        for (int i = 0; i < 3; ++i)
            if (!selection.axes[i])
                out["along"] = names[i];
    } else if (count == 1) {
        out["select"] = "axis";
        for (int i = 0; i < 3; ++i)
            if (selection.axes[i])
                out["axis"] = names[i];
    } else {
        out["select"] = "none";
    }
    if (!isIdentity(selection.frame))
        out["frame"] = quaternion(Eigen::Quaterniond(selection.frame));
    return out;
}

// Reading: every failure names the file, the JSON path and the reason.
class Reader {
public:
    Reader(const Model& model, std::string file, std::string prefix) : m_model(model), m_file(std::move(file)), m_prefix(std::move(prefix)) {}

    Error error(const std::string& path, const std::string& reason) const
    {
        std::string where = m_prefix;
        if (!path.empty())
            where += (where.empty() || path.front() == '[') ? path : "." + path;
        return Error{m_file, where, reason};
    }

    std::optional<Error> number(const json& value, const std::string& path, double& out) const
    {
        if (!value.is_number())
            return error(path, "expected a number");
        out = value.get<double>();
        if (!std::isfinite(out))
            return error(path, "must be finite");
        return std::nullopt;
    }

    std::optional<Error> vector(const json& value, const std::string& path, Eigen::Vector3d& out) const
    {
        if (!value.is_array() || value.size() != 3)
            return error(path, "expected an array of 3 numbers");
        for (int i = 0; i < 3; ++i)
            if (auto e = number(value[i], path + "[" + std::to_string(i) + "]", out[i]))
                return e;
        return std::nullopt;
    }

    std::optional<Error> quat(const json& value, const std::string& path, Eigen::Quaterniond& out) const
    {
        if (!value.is_object())
            return error(path, "expected a quaternion {\"x\", \"y\", \"z\", \"w\"}");
        double c[4];
        const char* names[] = {"x", "y", "z", "w"};
        for (int i = 0; i < 4; ++i) {
            if (!value.contains(names[i]))
                return error(path, std::string("missing \"") + names[i] + "\"");
            if (auto e = number(value[names[i]], path + "." + names[i], c[i]))
                return e;
        }
        out = Eigen::Quaterniond(c[3], c[0], c[1], c[2]);
        if (out.norm() < 1e-9)
            return error(path, "quaternion has zero length");
        out.normalize();
        return std::nullopt;
    }

    std::optional<Error> link(const json& value, const std::string& path, int& out) const
    {
        if (!value.is_string())
            return error(path, "expected a link name");
        out = m_model.findLink(value.get<std::string>());
        if (out < 0)
            return error(path, "unknown link '" + value.get<std::string>() + "'");
        return std::nullopt;
    }

    std::optional<Error> dof(const json& value, const std::string& path, int& out) const
    {
        if (!value.is_string())
            return error(path, "expected a joint name");
        const std::string name = value.get<std::string>();
        out = m_model.findDof(name);
        if (out < 0)
            return error(path, m_model.findJoint(name) < 0 ? "unknown joint '" + name + "'" : "joint '" + name + "' is fixed or a mimic: not a degree of freedom");
        return std::nullopt;
    }

    // {"joint name": number, ...} into `out`, one value per degree of freedom, those left out at
    // `fill`: joint values, or weights (`weights`: positive)
    std::optional<Error> jointNumbers(const json& value, const std::string& path, bool weights, double fill, Eigen::VectorXd& out) const
    {
        if (!value.is_object())
            return error(path, weights ? "expected {\"joint name\": weight, ...}" : "expected {\"joint name\": value, ...}");
        out = Eigen::VectorXd::Constant(m_model.dofCount(), fill);
        for (auto it = value.begin(); it != value.end(); ++it) {
            const std::string at = path + "." + it.key();
            int d = -1;
            if (auto e = dof(json(it.key()), at, d))
                return e;
            if (auto e = number(it.value(), at, out[d]))
                return e;
            if (weights && out[d] <= 0.0)
                return error(at, "must be positive");
        }
        return std::nullopt;
    }

    std::optional<Error> boolean(const json& object, const char* key, const std::string& path, bool& out) const
    {
        if (!object.contains(key))
            return std::nullopt;
        if (!object[key].is_boolean())
            return error(path + "." + key, "expected true or false");
        out = object[key].get<bool>();
        return std::nullopt;
    }

    std::optional<Error> selection(const json& value, const std::string& path, AxisSelection& out) const
    {
        if (!value.is_object())
            return error(path, "expected an axis selection object");
        Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
        if (value.contains("frame")) {
            Eigen::Quaterniond q;
            if (auto e = quat(value["frame"], path + ".frame", q))
                return e;
            frame = q.toRotationMatrix();
        }
        auto axisIndex = [&](const char* key, int& index) -> std::optional<Error> {
            if (!value.contains(key) || !value[key].is_string())
                return error(path + "." + key, "expected \"x\", \"y\" or \"z\"");
            const std::string name = value[key].get<std::string>();
            index = name == "x" ? 0 : name == "y" ? 1 : name == "z" ? 2 : -1;
            if (index < 0)
                return error(path + "." + key, "expected \"x\", \"y\" or \"z\", got '" + name + "'");
            return std::nullopt;
        };
        if (value.contains("select") && !value["select"].is_string())
            return error(path + ".select", "expected \"all\", \"axis\", \"line\", \"plane\" or \"none\"");
        const std::string select = value.value("select", std::string("all"));
        int index = 0;
        if (select == "all") {
            out = AxisSelection::all(frame);
        } else if (select == "axis" || select == "plane") {
            if (auto e = axisIndex(select == "axis" ? "axis" : "normal", index))
                return e;
            out = AxisSelection::axis(index, frame);
        } else if (select == "line") {
            if (auto e = axisIndex("along", index))
                return e;
            out = AxisSelection::line(index, frame);
        } else if (select == "none") {
            out = AxisSelection{frame, {false, false, false}};
        } else {
            return error(path + ".select", "expected \"all\", \"axis\", \"line\", \"plane\" or \"none\", got '" + select + "'");
        }
        return std::nullopt;
    }

    std::optional<Error> task(const json& value, const std::string& path, Task& out) const;
    std::optional<Error> options(const json& value, const std::string& path, SolverOptions& out) const;
    std::optional<Error> selfCollision(const json& value, const std::string& path, SelfCollisionOptions& out) const;

private:
    const Model& m_model;
    std::string m_file;
    std::string m_prefix;
};

std::optional<Error> Reader::task(const json& value, const std::string& path, Task& out) const
{
    if (!value.is_object())
        return error(path, "expected a task object");
    if (!value.contains("id") || !value["id"].is_string() || value["id"].get<std::string>().empty())
        return error(path + ".id", "every task needs a non-empty string id");
    out.id = value["id"].get<std::string>();
    if (value.contains("name")) {
        if (!value["name"].is_string())
            return error(path + ".name", "expected a string");
        out.name = value["name"].get<std::string>();
    }
    if (!value.contains("kind") || !value["kind"].is_string())
        return error(path + ".kind", "expected one of position, orientation, axis_alignment, pose, center_of_mass, joint_value, posture, loop_closure");
    const std::string kind = value["kind"].get<std::string>();
    bool known = false;
    for (const auto& [name, k] : kKinds)
        if (kind == name) {
            out.kind = k;
            known = true;
        }
    if (!known)
        return error(path + ".kind", "unknown task kind '" + kind + "'");
    if (auto e = boolean(value, "enabled", path, out.enabled))
        return e;
    if (value.contains("level")) {
        const auto level = integerIn(value["level"], 0, 1000);
        if (!level)
            return error(path + ".level", "expected an integer from 0 to 1000");
        out.level = static_cast<int>(*level);
        if (out.level < 1 && out.kind != TaskKind::LoopClosure)
            return error(path + ".level", "levels start at 1 (loop closures always come first)");
    }
    if (value.contains("weight")) {
        if (auto e = number(value["weight"], path + ".weight", out.weight))
            return e;
        if (out.weight <= 0.0)
            return error(path + ".weight", "must be positive");
    }
    if (value.contains("base"))
        if (auto e = link(value["base"], path + ".base", out.base))
            return e;
    const bool needsLink = out.kind == TaskKind::Position || out.kind == TaskKind::Orientation || out.kind == TaskKind::AxisAlignment ||
                           out.kind == TaskKind::Pose || out.kind == TaskKind::LoopClosure;
    if (needsLink) {
        if (!value.contains("link"))
            return error(path + ".link", "this kind of task needs a link");
        if (auto e = link(value["link"], path + ".link", out.link))
            return e;
    }
    if (value.contains("point"))
        if (auto e = vector(value["point"], path + ".point", out.pointInLink))
            return e;
    if (value.contains("axis")) {
        if (auto e = vector(value["axis"], path + ".axis", out.axisInLink))
            return e;
        if (out.axisInLink.norm() < 1e-9)
            return error(path + ".axis", "must not be zero");
        out.axisInLink.normalize();
    }
    if (value.contains("axes"))
        if (auto e = selection(value["axes"], path + ".axes", out.linearAxes))
            return e;
    if (value.contains("angular_axes"))
        if (auto e = selection(value["angular_axes"], path + ".angular_axes", out.angularAxes))
            return e;
    if (value.contains("region_m")) {
        // offsets from the target along the two controlled axes (m): a convex polygon
        const json& region = value["region_m"];
        const std::string regionPath = path + ".region_m";
        if (out.kind != TaskKind::CenterOfMass)
            return error(regionPath, "only a center_of_mass task has a region");
        if (!region.is_array())
            return error(regionPath, "expected an array of [x, y] corners in metres");
        out.region.clear();
        for (std::size_t i = 0; i < region.size(); ++i) {
            const std::string cornerPath = regionPath + "[" + std::to_string(i) + "]";
            if (!region[i].is_array() || region[i].size() != 2)
                return error(cornerPath, "expected [x, y] in metres");
            Eigen::Vector2d corner;
            for (int c = 0; c < 2; ++c)
                if (auto e = number(region[i][c], cornerPath + "[" + std::to_string(c) + "]", corner[c]))
                    return e;
            out.region.push_back(corner);
        }
        if (!validRegion(out))
            return error(regionPath, "expected at least 3 corners of a convex counter-clockwise polygon around the target, "
                                     "on a task with two controlled axes");
    }

    const json target = value.contains("target") ? value["target"] : json::object();
    const std::string targetPath = path + ".target";
    if (!target.is_object())
        return error(targetPath, "expected an object");
    auto need = [&](const char* key) -> std::optional<Error> {
        if (!target.contains(key))
            return error(targetPath + "." + key, "missing");
        return std::nullopt;
    };
    switch (out.kind) {
    case TaskKind::Position:
    case TaskKind::CenterOfMass:
        if (auto e = need("position"))
            return e;
        if (auto e = vector(target["position"], targetPath + ".position", out.targetPosition))
            return e;
        break;
    case TaskKind::Orientation:
        if (auto e = need("orientation"))
            return e;
        if (auto e = quat(target["orientation"], targetPath + ".orientation", out.targetOrientation))
            return e;
        break;
    case TaskKind::Pose:
        if (auto e = need("position"))
            return e;
        if (auto e = vector(target["position"], targetPath + ".position", out.targetPosition))
            return e;
        if (auto e = need("orientation"))
            return e;
        if (auto e = quat(target["orientation"], targetPath + ".orientation", out.targetOrientation))
            return e;
        break;
    case TaskKind::AxisAlignment:
        if (auto e = need("direction"))
            return e;
        if (auto e = vector(target["direction"], targetPath + ".direction", out.targetDirection))
            return e;
        if (out.targetDirection.norm() < 1e-9)
            return error(targetPath + ".direction", "must not be zero");
        out.targetDirection.normalize();
        break;
    case TaskKind::JointValue:
        if (!value.contains("joint"))
            return error(path + ".joint", "a joint value task needs a joint");
        if (auto e = dof(value["joint"], path + ".joint", out.dof))
            return e;
        if (auto e = need("value"))
            return e;
        if (auto e = number(target["value"], targetPath + ".value", out.targetValue))
            return e;
        break;
    case TaskKind::Posture: {
        out.restPose = Eigen::VectorXd::Zero(m_model.dofCount());
        if (target.contains("rest"))
            if (auto e = jointNumbers(target["rest"], targetPath + ".rest", false, 0.0, out.restPose))
                return e;
        // how firmly the rest pose holds each joint (relative, > 0); joints left out: 1
        if (value.contains("rest_weights"))
            if (auto e = jointNumbers(value["rest_weights"], path + ".rest_weights", true, 1.0, out.restWeights))
                return e;
        break;
    }
    case TaskKind::LoopClosure:
        if (!value.contains("other_link"))
            return error(path + ".other_link", "a loop closure needs the other link");
        if (auto e = link(value["other_link"], path + ".other_link", out.otherLink))
            return e;
        out.base = out.link;
        out.level = 0;
        if (value.contains("offset")) {
            const json& offset = value["offset"];
            if (!offset.is_object())
                return error(path + ".offset", "expected {\"position\": [...], \"orientation\": {...}}");
            Eigen::Vector3d position = Eigen::Vector3d::Zero();
            Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
            if (offset.contains("position"))
                if (auto e = vector(offset["position"], path + ".offset.position", position))
                    return e;
            if (offset.contains("orientation"))
                if (auto e = quat(offset["orientation"], path + ".offset.orientation", orientation))
                    return e;
            out.closureOffset = Eigen::Isometry3d::Identity();
            out.closureOffset.linear() = orientation.toRotationMatrix();
            out.closureOffset.translation() = position;
        }
        if (auto e = boolean(value, "close_position", path, out.closePosition))
            return e;
        if (auto e = boolean(value, "close_orientation", path, out.closeOrientation))
            return e;
        break;
    }
    return std::nullopt;
}

std::optional<Error> Reader::selfCollision(const json& value, const std::string& path, SelfCollisionOptions& out) const
{
    if (!value.is_object())
        return error(path, "expected {\"avoid\": true, \"margin_m\": m, \"influence_m\": m}");
    if (auto e = boolean(value, "avoid", path, out.avoid))
        return e;
    if (value.contains("margin_m")) {
        if (auto e = number(value["margin_m"], path + ".margin_m", out.margin))
            return e;
        if (!(out.margin > 0.0) || out.margin >= 0.05)
            return error(path + ".margin_m", "must lie between 0 and 0.05 m");
    }
    out.influence = std::max(out.influence, 2.0 * out.margin);
    if (value.contains("influence_m")) {
        if (auto e = number(value["influence_m"], path + ".influence_m", out.influence))
            return e;
        if (!(out.influence > out.margin) || out.influence > 1.0)
            return error(path + ".influence_m", "must lie between the margin and 1 m");
    }
    return std::nullopt;
}

std::optional<Error> Reader::options(const json& value, const std::string& path, SolverOptions& out) const
{
    if (!value.is_object())
        return error(path, "expected an object");
    const int n = m_model.dofCount();
    if (value.contains("max_iterations")) {
        const auto iterations = integerIn(value["max_iterations"], 0, limits::maxIterations);
        if (!iterations)
            return error(path + ".max_iterations", "expected a whole number from 0 to " + std::to_string(limits::maxIterations) + " (the limit)");
        out.maxIterations = static_cast<int>(*iterations);
    }
    if (value.contains("tolerance")) {
        if (auto e = number(value["tolerance"], path + ".tolerance", out.tolerance))
            return e;
        if (out.tolerance <= 0.0)
            return error(path + ".tolerance", "must be positive");
    }
    if (value.contains("time_budget_ms")) {
        if (auto e = number(value["time_budget_ms"], path + ".time_budget_ms", out.timeBudgetMs))
            return e;
        if (out.timeBudgetMs < 0.0)
            return error(path + ".time_budget_ms", "must not be negative");
    }
    if (auto e = boolean(value, "close_loops", path, out.closeLoops))
        return e;
    if (value.contains("locked")) {
        const json& locked = value["locked"];
        if (!locked.is_array())
            return error(path + ".locked", "expected an array of joint names");
        out.locked.assign(n, false);
        for (std::size_t i = 0; i < locked.size(); ++i) {
            int d = -1;
            if (auto e = dof(locked[i], path + ".locked[" + std::to_string(i) + "]", d))
                return e;
            out.locked[d] = true;
        }
    }
    if (value.contains("weights"))
        if (auto e = jointNumbers(value["weights"], path + ".weights", true, 1.0, out.jointWeights))
            return e;
    if (value.contains("limits")) {
        const json& limits = value["limits"];
        if (!limits.is_object())
            return error(path + ".limits", "expected {\"joint name\": {\"lower\": a, \"upper\": b}, ...}");
        out.lowerLimits = m_model.lowerLimits();
        out.upperLimits = m_model.upperLimits();
        for (auto it = limits.begin(); it != limits.end(); ++it) {
            const std::string at = path + ".limits." + it.key();
            int d = -1;
            if (auto e = dof(json(it.key()), at, d))
                return e;
            if (!it.value().is_object())
                return error(at, "expected {\"lower\": a, \"upper\": b}");
            double lower = out.lowerLimits[d], upper = out.upperLimits[d];
            if (it.value().contains("lower"))
                if (auto e = number(it.value()["lower"], at + ".lower", lower))
                    return e;
            if (it.value().contains("upper"))
                if (auto e = number(it.value()["upper"], at + ".upper", upper))
                    return e;
            if (lower > upper)
                return error(at, "lower limit above the upper one");
            if (lower < m_model.lowerLimits()[d] || upper > m_model.upperLimits()[d])
                return error(at, "soft limits must lie inside the URDF's");
            out.lowerLimits[d] = lower;
            out.upperLimits[d] = upper;
        }
    }
    return std::nullopt;
}

} // namespace

nlohmann::json stackToJson(const Model& model, const StackDocument& document)
{
    json tasks = json::array();
    auto linkName = [&](int link) { return model.links[link].name; };
    auto dofName = [&](int d) { return model.joints[model.dofJoints[d]].name; };
    for (const Task& task : document.stack.tasks) {
        json out{{"id", task.id}, {"kind", std::string(toString(task.kind))}};
        if (!task.name.empty())
            out["name"] = task.name;
        if (!task.enabled)
            out["enabled"] = false;
        if (task.kind != TaskKind::LoopClosure)
            out["level"] = task.level;
        if (task.weight != 1.0)
            out["weight"] = task.weight;
        if (task.kind != TaskKind::LoopClosure && task.kind != TaskKind::JointValue && task.kind != TaskKind::Posture)
            out["base"] = linkName(task.base);
        json target = json::object();
        switch (task.kind) {
        case TaskKind::Position:
            out["link"] = linkName(task.link);
            out["point"] = vector3(task.pointInLink);
            out["axes"] = selectionToJson(task.linearAxes);
            target["position"] = vector3(task.targetPosition);
            break;
        case TaskKind::Orientation:
            out["link"] = linkName(task.link);
            out["angular_axes"] = selectionToJson(task.angularAxes);
            target["orientation"] = quaternion(task.targetOrientation);
            break;
        case TaskKind::AxisAlignment:
            out["link"] = linkName(task.link);
            out["axis"] = vector3(task.axisInLink);
            target["direction"] = vector3(task.targetDirection);
            break;
        case TaskKind::Pose:
            out["link"] = linkName(task.link);
            out["point"] = vector3(task.pointInLink);
            out["axes"] = selectionToJson(task.linearAxes);
            out["angular_axes"] = selectionToJson(task.angularAxes);
            target["position"] = vector3(task.targetPosition);
            target["orientation"] = quaternion(task.targetOrientation);
            break;
        case TaskKind::CenterOfMass:
            out["axes"] = selectionToJson(task.linearAxes);
            target["position"] = vector3(task.targetPosition);
            if (!task.region.empty()) {
                json region = json::array();
                for (const Eigen::Vector2d& corner : task.region)
                    region.push_back({corner.x(), corner.y()});
                out["region_m"] = region;
            }
            break;
        case TaskKind::JointValue:
            out["joint"] = dofName(task.dof);
            target["value"] = task.targetValue;
            break;
        case TaskKind::Posture: {
            json rest = json::object();
            for (int d = 0; d < model.dofCount() && d < task.restPose.size(); ++d)
                rest[dofName(d)] = task.restPose[d];
            target["rest"] = rest;
            if (task.restWeights.size() == model.dofCount()) {
                json weights = json::object();
                for (int d = 0; d < model.dofCount(); ++d)
                    weights[dofName(d)] = task.restWeights[d];
                out["rest_weights"] = weights;
            }
            break;
        }
        case TaskKind::LoopClosure:
            out["link"] = linkName(task.link);
            out["other_link"] = linkName(task.otherLink);
            out["offset"] = {{"position", vector3(task.closureOffset.translation())},
                             {"orientation", quaternion(Eigen::Quaterniond(task.closureOffset.linear()))}};
            out["close_position"] = task.closePosition;
            out["close_orientation"] = task.closeOrientation;
            out["axes"] = selectionToJson(task.linearAxes);
            out["angular_axes"] = selectionToJson(task.angularAxes);
            break;
        }
        if (!target.empty())
            out["target"] = target;
        tasks.push_back(out);
    }

    const SolverOptions& options = document.options;
    json solver{{"max_iterations", options.maxIterations}, {"tolerance", options.tolerance}, {"close_loops", options.closeLoops}};
    if (std::isfinite(options.timeBudgetMs))
        solver["time_budget_ms"] = options.timeBudgetMs;
    json locked = json::array();
    for (std::size_t d = 0; d < options.locked.size(); ++d)
        if (options.locked[d])
            locked.push_back(dofName(int(d)));
    if (!locked.empty())
        solver["locked"] = locked;
    if (options.jointWeights.size() == model.dofCount()) {
        json weights = json::object();
        for (int d = 0; d < model.dofCount(); ++d)
            if (options.jointWeights[d] != 1.0)
                weights[dofName(d)] = options.jointWeights[d];
        if (!weights.empty())
            solver["weights"] = weights;
    }
    if (options.lowerLimits.size() == model.dofCount() || options.upperLimits.size() == model.dofCount()) {
        const Eigen::VectorXd lower = model.lowerLimits(), upper = model.upperLimits();
        json limits = json::object();
        for (int d = 0; d < model.dofCount(); ++d) {
            const double lo = options.lowerLimits.size() ? std::max(options.lowerLimits[d], lower[d]) : lower[d];
            const double hi = options.upperLimits.size() ? std::min(options.upperLimits[d], upper[d]) : upper[d];
            if (lo != lower[d] || hi != upper[d]) {
                json limit = json::object();
                if (std::isfinite(lo))
                    limit["lower"] = lo;
                if (std::isfinite(hi))
                    limit["upper"] = hi;
                limits[dofName(d)] = limit;
            }
        }
        if (!limits.empty())
            solver["limits"] = limits;
    }
    json out{{"tasks", tasks}, {"solver", solver}};
    if (document.selfCollision)
        out["self_collision"] = {{"avoid", document.selfCollision->avoid},
                                 {"margin_m", document.selfCollision->margin},
                                 {"influence_m", document.selfCollision->influence}};
    return out;
}

Result<StackDocument> stackFromJson(const Model& model, const nlohmann::json& json, const std::string& file, const std::string& jsonPath)
{
    const Reader reader(model, file, jsonPath);
    if (!json.is_object())
        return reader.error("", "expected an object with \"tasks\" and \"solver\"");
    StackDocument document;
    if (!json.contains("tasks") || !json["tasks"].is_array())
        return reader.error("tasks", "expected an array of tasks");
    if (json["tasks"].size() > limits::maxStackTasks)
        return reader.error("tasks", std::to_string(json["tasks"].size()) + " tasks, more than the limit of " + std::to_string(limits::maxStackTasks) +
                                         " in one stack (docs/limits.md)");
    std::set<std::string> ids;
    const auto& tasks = json["tasks"];
    for (std::size_t i = 0; i < tasks.size(); ++i) {
        const std::string path = "tasks[" + std::to_string(i) + "]";
        Task task;
        if (auto error = reader.task(tasks[i], path, task))
            return *error;
        if (!ids.insert(task.id).second)
            return reader.error(path + ".id", "duplicate task id '" + task.id + "'");
        document.stack.tasks.push_back(std::move(task));
    }
    if (json.contains("solver"))
        if (auto error = reader.options(json["solver"], "solver", document.options))
            return *error;
    if (json.contains("self_collision")) {
        SelfCollisionOptions settings;
        if (auto error = reader.selfCollision(json["self_collision"], "self_collision", settings))
            return *error;
        document.selfCollision = settings;
    }
    return document;
}

Result<nlohmann::json> readJsonFile(const std::string& path)
{
    const auto text = readInputFile(path, "JSON file");
    if (!text)
        return text.error();
    return parseJson(text.value(), path); // nesting, duplicate keys and number range checked
}

Result<StackDocument> readStackFile(const Model& model, const std::string& path)
{
    auto json = readJsonFile(path);
    if (!json)
        return json.error();
    return stackFromJson(model, json.value(), path);
}

} // namespace marionette
