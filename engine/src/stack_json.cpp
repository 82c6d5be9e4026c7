// The stack format: reading, with errors that name the file, the task and the member, and
// writing. The members every task has are read and written here; each kind reads and writes its
// own beside its error and Jacobian (engine/src/task_kinds/), so that its reader and its writer
// cannot drift apart.

#include "marionette/stack_json.hpp"

#include "marionette/input.hpp"
#include "marionette/task_kind.hpp"

#include "stack_format.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace marionette {

using nlohmann::json;

namespace {

// "position, orientation, ...": every kind's format name
std::string kindNames()
{
    std::string names;
    for (const TaskKindBehaviour* behaviour : taskKinds())
        names += (names.empty() ? "" : ", ") + std::string(behaviour->name);
    return names;
}

} // namespace

std::optional<Error> StackReader::task(const json& value, const std::string& path, Task& out) const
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
        return error(path + ".kind", "expected one of " + kindNames());
    const std::string kind = value["kind"].get<std::string>();
    const std::optional<TaskKind> known = taskKindNamed(kind);
    if (!known)
        return error(path + ".kind", "unknown task kind '" + kind + "'");
    out.kind = *known;
    const TaskKindBehaviour& behaviour = behaviourOf(out.kind);
    if (auto e = boolean(value, "enabled", path, out.enabled))
        return e;
    if (value.contains("level")) {
        const auto level = integerIn(value["level"], 0, 1000);
        if (!level)
            return error(path + ".level", "expected an integer from 0 to 1000");
        out.level = static_cast<int>(*level);
        if (out.level < 1 && !behaviour.solvedFirst)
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
    if (behaviour.hasEffectorLink()) {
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
    if (!target.is_object())
        return error(path + ".target", "expected an object");
    return behaviour.readJson(*this, value, target, path, out);
}

std::optional<Error> StackReader::selfCollision(const json& value, const std::string& path, SelfCollisionOptions& out) const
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

std::optional<Error> StackReader::options(const json& value, const std::string& path, SolverOptions& out) const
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

nlohmann::json stackToJson(const Model& model, const StackDocument& document)
{
    json tasks = json::array();
    auto dofName = [&](int d) { return model.joints[model.dofJoints[d]].name; };
    for (const Task& task : document.stack.tasks) {
        const TaskKindBehaviour& behaviour = behaviourOf(task.kind);
        json out{{"id", task.id}, {"kind", std::string(behaviour.name)}};
        if (!task.name.empty())
            out["name"] = task.name;
        if (!task.enabled)
            out["enabled"] = false;
        if (!behaviour.solvedFirst)
            out["level"] = task.level;
        if (task.weight != 1.0)
            out["weight"] = task.weight;
        if (behaviour.seenFromBase())
            out["base"] = model.links[task.base].name;
        json target = json::object();
        behaviour.writeJson(model, task, out, target);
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
    const StackReader reader(model, file, jsonPath);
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
