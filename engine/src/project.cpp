// The project file: reading (with migration and URDF change detection), writing, saving.
// Over 600 lines on purpose: each member's reading, migration and writing stay together, so that
// a change of the format touches one file.

#include "marionette/project.hpp"

#include "marionette/atomic_file.hpp"
#include "marionette/input.hpp"
#include "marionette/sha256.hpp"
#include "marionette/task_kind.hpp"
#include "marionette/urdf.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>

namespace marionette {

using nlohmann::json;

namespace {

constexpr const char* formatName = "marionette-project";

// Thrown inside the reader only; loadProject turns it into an Error.
struct ReadError {
    std::string where;
    std::string reason;
};

[[noreturn]] void fail(const std::string& where, const std::string& reason)
{
    throw ReadError{where, reason};
}

std::string child(const std::string& path, const std::string& key)
{
    return path.empty() ? key : path + "." + key;
}

std::string child(const std::string& path, std::size_t index)
{
    return path + "[" + std::to_string(index) + "]";
}

std::string typeName(const json& value)
{
    return value.is_number() ? "a number" : value.is_string() ? "a string" : value.is_boolean() ? "a boolean"
         : value.is_array() ? "an array" : value.is_object() ? "an object" : "null";
}

const json& member(const json& object, const std::string& key, const std::string& path)
{
    const auto found = object.find(key);
    if (found == object.end())
        fail(child(path, key), "missing");
    return *found;
}

const json& objectAt(const json& value, const std::string& path)
{
    if (!value.is_object())
        fail(path, "expected an object, found " + typeName(value));
    return value;
}

const json& arrayAt(const json& value, const std::string& path)
{
    if (!value.is_array())
        fail(path, "expected an array, found " + typeName(value));
    return value;
}

double numberAt(const json& value, const std::string& path)
{
    if (!value.is_number())
        fail(path, "expected a number, found " + typeName(value));
    const double number = value.get<double>();
    if (!std::isfinite(number))
        fail(path, "not a finite number");
    return number;
}

double positiveAt(const json& value, const std::string& path)
{
    const double number = numberAt(value, path);
    if (!(number > 0.0))
        fail(path, "must be greater than zero");
    return number;
}

std::string stringAt(const json& value, const std::string& path)
{
    if (!value.is_string())
        fail(path, "expected a string, found " + typeName(value));
    return value.get<std::string>();
}

bool booleanAt(const json& value, const std::string& path)
{
    if (!value.is_boolean())
        fail(path, "expected true or false, found " + typeName(value));
    return value.get<bool>();
}

Eigen::Vector3d vector3At(const json& value, const std::string& path)
{
    arrayAt(value, path);
    if (value.size() != 3)
        fail(path, "expected 3 numbers, found " + std::to_string(value.size()));
    return {numberAt(value[0], child(path, 0)), numberAt(value[1], child(path, 1)), numberAt(value[2], child(path, 2))};
}

Eigen::Quaterniond quaternionAt(const json& value, const std::string& path)
{
    arrayAt(value, path);
    if (value.size() != 4)
        fail(path, "expected 4 numbers (w, x, y, z), found " + std::to_string(value.size()));
    Eigen::Quaterniond q(numberAt(value[0], child(path, 0)), numberAt(value[1], child(path, 1)), numberAt(value[2], child(path, 2)),
                         numberAt(value[3], child(path, 3)));
    const double norm = q.norm();
    if (norm < 0.5 || norm > 1.5)
        fail(path, "not a unit quaternion (norm " + std::to_string(norm) + ")");
    if (std::abs(norm - 1.0) > 1e-12)
        q.normalize();
    return q;
}

Eigen::Vector3d unitAt(const json& value, const std::string& path)
{
    Eigen::Vector3d v = vector3At(value, path);
    const double norm = v.norm();
    if (norm < 1e-9)
        fail(path, "a direction cannot be zero");
    if (std::abs(norm - 1.0) > 1e-12)
        v /= norm;
    return v;
}

json toJson(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json toJson(const Eigen::Quaterniond& q) { return json::array({q.w(), q.x(), q.y(), q.z()}); }

// Members of `object` other than `known`: fields this version does not know, kept verbatim.
json unknownMembers(const json& object, std::initializer_list<const char*> known)
{
    json extra = json::object();
    for (auto it = object.begin(); it != object.end(); ++it) {
        if (std::none_of(known.begin(), known.end(), [&](const char* k) { return it.key() == k; }))
            extra[it.key()] = it.value();
    }
    return extra;
}

void mergeUnknown(json& object, const json& extra)
{
    for (auto it = extra.begin(); it != extra.end(); ++it)
        if (!object.contains(it.key()))
            object[it.key()] = it.value();
}

// joint values by name → one value per degree of freedom; absent joints get `fallback`'s
Eigen::VectorXd jointValuesAt(const Model& model, const json& value, const std::string& path, const Eigen::VectorXd& fallback,
                              std::vector<Warning>* warnings, const std::string& file)
{
    objectAt(value, path);
    Eigen::VectorXd q = fallback;
    for (auto it = value.begin(); it != value.end(); ++it) {
        const int dof = model.findDof(it.key());
        const double number = numberAt(it.value(), child(path, it.key()));
        if (dof < 0) {
            if (warnings)
                warnings->push_back({file, child(path, it.key()), "the robot has no movable joint '" + it.key() + "'; its value is dropped"});
            continue;
        }
        q[dof] = number;
    }
    return q;
}

json jointValuesToJson(const Model& model, const Eigen::VectorXd& q)
{
    json values = json::object();
    for (int d = 0; d < model.dofCount() && d < q.size(); ++d)
        values[model.joints[model.dofJoints[d]].name] = q[d];
    return values;
}

// ---- migration steps: each takes version v to v + 1 and is tested on its own ----

// 1 → 2: clip "fps" became "frame_rate_hz", keyframe "time" became "time_s", "cubic" became "smooth"
json migrate1to2(json doc)
{
    if (doc.contains("clips") && doc["clips"].is_array()) {
        for (json& clip : doc["clips"]) {
            if (!clip.is_object())
                continue;
            if (clip.contains("fps")) {
                clip["frame_rate_hz"] = clip["fps"];
                clip.erase("fps");
            }
            if (!clip.contains("keyframes") || !clip["keyframes"].is_array())
                continue;
            for (json& key : clip["keyframes"]) {
                if (!key.is_object())
                    continue;
                if (key.contains("time")) {
                    key["time_s"] = key["time"];
                    key.erase("time");
                }
                if (key.contains("interpolation") && key["interpolation"] == "cubic")
                    key["interpolation"] = "smooth";
            }
        }
    }
    doc["format_version"] = 2;
    return doc;
}

// 2 → 3: the view state moved from top-level "camera" / "selection" into "editor"; clip
// "length" became "duration_s"
json migrate2to3(json doc)
{
    json editor = doc.contains("editor") && doc["editor"].is_object() ? doc["editor"] : json::object();
    for (const char* key : {"camera", "selection"}) {
        if (doc.contains(key)) {
            editor[key] = doc[key];
            doc.erase(key);
        }
    }
    doc["editor"] = editor;
    if (doc.contains("clips") && doc["clips"].is_array()) {
        for (json& clip : doc["clips"]) {
            if (clip.is_object() && clip.contains("length")) {
                clip["duration_s"] = clip["length"];
                clip.erase("length");
            }
        }
    }
    doc["format_version"] = 3;
    return doc;
}

// renames joints in the places of the project that hold joint names
void renameJoints(json& doc, const std::map<std::string, std::string>& renames)
{
    if (renames.empty())
        return;
    auto renameKeys = [&](json& object) {
        if (!object.is_object())
            return;
        json renamed = json::object();
        for (auto it = object.begin(); it != object.end(); ++it) {
            const auto found = renames.find(it.key());
            renamed[found == renames.end() ? it.key() : found->second] = it.value();
        }
        object = renamed;
    };
    // the stack format is not ours: every string and key equal to an old joint name is renamed
    std::function<void(json&)> walk = [&](json& value) {
        if (value.is_string()) {
            const auto found = renames.find(value.get<std::string>());
            if (found != renames.end())
                value = found->second;
        } else if (value.is_array()) {
            for (json& item : value)
                walk(item);
        } else if (value.is_object()) {
            renameKeys(value);
            for (auto it = value.begin(); it != value.end(); ++it)
                walk(it.value());
        }
    };
    if (doc.contains("stack"))
        walk(doc["stack"]);
    if (doc.contains("feasibility") && doc["feasibility"].is_object() && doc["feasibility"].contains("acceleration_limits"))
        renameKeys(doc["feasibility"]["acceleration_limits"]);
    if (!doc.contains("clips") || !doc["clips"].is_array())
        return;
    for (json& clip : doc["clips"]) {
        if (!clip.is_object() || !clip.contains("keyframes") || !clip["keyframes"].is_array())
            continue;
        for (json& key : clip["keyframes"]) {
            if (!key.is_object())
                continue;
            if (key.contains("joints"))
                renameKeys(key["joints"]);
            if (key.contains("targets") && key["targets"].is_object())
                for (auto it = key["targets"].begin(); it != key["targets"].end(); ++it)
                    if (it.value().is_object() && it.value().contains("rest_pose"))
                        renameKeys(it.value()["rest_pose"]);
        }
    }
}

// After a URDF change: drops the stack's per-joint entries (rest poses, soft limits, weights,
// locks: objects keyed by joint names, arrays of joint names) of joints the robot no longer has,
// so that the project still loads. The stack format is not ours, so its shape is recognised by
// its keys: an object whose keys are all joint names of the saved robot.
void pruneMissingJoints(json& stack, const Model& model, const std::set<std::string>& savedJoints, std::vector<Warning>& warnings,
                        const std::string& file)
{
    auto isJointName = [&](const std::string& name) { return savedJoints.count(name) > 0 || model.findDof(name) >= 0; };
    std::function<void(json&, const std::string&)> walk = [&](json& value, const std::string& path) {
        if (value.is_array()) {
            const bool names = !value.empty() && std::all_of(value.begin(), value.end(), [&](const json& v) { return v.is_string() && isJointName(v.get<std::string>()); });
            if (names) {
                json kept = json::array();
                for (const json& name : value)
                    if (model.findDof(name.get<std::string>()) >= 0)
                        kept.push_back(name);
                    else
                        warnings.push_back({file, path, "the robot has no movable joint '" + name.get<std::string>() + "' any more; dropped"});
                value = kept;
                return;
            }
            for (std::size_t i = 0; i < value.size(); ++i)
                walk(value[i], child(path, i));
            return;
        }
        if (!value.is_object())
            return;
        const bool byJoint = !value.empty() &&
                             [&] {
                                 for (auto it = value.begin(); it != value.end(); ++it)
                                     if (!isJointName(it.key()))
                                         return false;
                                 return true;
                             }();
        for (auto it = value.begin(); it != value.end();) {
            if (byJoint && model.findDof(it.key()) < 0) {
                warnings.push_back({file, child(path, it.key()), "the robot has no movable joint '" + it.key() + "' any more; dropped"});
                it = value.erase(it);
                continue;
            }
            walk(it.value(), child(path, it.key()));
            ++it;
        }
    };
    walk(stack, "stack");
}

std::vector<RobotJointRecord> jointRecords(const Model& model)
{
    std::vector<RobotJointRecord> records;
    for (const int j : model.dofJoints) {
        const Joint& joint = model.joints[j];
        records.push_back({joint.name, model.links[joint.parentLink].name, model.links[joint.childLink].name});
    }
    return records;
}

TaskTarget readTarget(const Model& model, const Task& task, const json& value, const std::string& path, std::vector<Warning>& warnings,
                      const std::string& file)
{
    objectAt(value, path);
    TaskTarget target = targetOf(task);
    auto need = [&](const char* key) -> const json& { return member(value, key, path); };
    // the members the kind's target holds, in the order a missing one is reported
    const TaskKindBehaviour& behaviour = behaviourOf(task.kind);
    if (!behaviour.keyable())
        fail(path, "a " + std::string(behaviour.humanName) + " has no keyframe target");
    const unsigned parts = behaviour.targetParts;
    if (parts & TargetPosition)
        target.position = vector3At(need("position_m"), child(path, "position_m"));
    if (parts & TargetOrientation)
        target.orientation = quaternionAt(need("orientation_wxyz"), child(path, "orientation_wxyz"));
    if (parts & TargetDirection)
        target.direction = unitAt(need("direction"), child(path, "direction"));
    if (parts & TargetValue)
        target.value = numberAt(need("value"), child(path, "value"));
    if (parts & TargetRestPose)
        target.restPose = jointValuesAt(model, need("rest_pose"), child(path, "rest_pose"),
                                        task.restPose.size() == model.dofCount() ? task.restPose : Eigen::VectorXd(Eigen::VectorXd::Zero(model.dofCount())),
                                        &warnings, file);
    return target;
}

json targetToJson(const Model& model, const Task& task, const TaskTarget& target)
{
    json value = json::object();
    const unsigned parts = behaviourOf(task.kind).targetParts;
    if (parts & TargetPosition)
        value["position_m"] = toJson(target.position);
    if (parts & TargetOrientation)
        value["orientation_wxyz"] = toJson(target.orientation);
    if (parts & TargetDirection)
        value["direction"] = toJson(target.direction);
    if (parts & TargetValue)
        value["value"] = target.value;
    if (parts & TargetRestPose)
        value["rest_pose"] = jointValuesToJson(model, target.restPose);
    return value;
}

Keyframe readKeyframe(const Model& model, const StackDocument& stack, const json& value, const std::string& path, const Eigen::VectorXd& neutral,
                      std::vector<Warning>& warnings, const std::string& file)
{
    objectAt(value, path);
    Keyframe key;
    key.id = stringAt(member(value, "id", path), child(path, "id"));
    if (key.id.empty())
        fail(child(path, "id"), "an id cannot be empty");
    key.time = numberAt(member(value, "time_s", path), child(path, "time_s"));
    if (value.contains("interpolation")) {
        const std::string text = stringAt(value["interpolation"], child(path, "interpolation"));
        const auto kind = interpolationFromString(text);
        if (!kind)
            fail(child(path, "interpolation"), "unknown interpolation '" + text + "' (step, linear, smooth or minimum_jerk)");
        key.interpolation = *kind;
    }
    if (value.contains("space")) {
        const std::string text = stringAt(value["space"], child(path, "space"));
        const auto space = interpolationSpaceFromString(text);
        if (!space)
            fail(child(path, "space"), "unknown interpolation space '" + text + "' (joint or task)");
        key.space = *space;
    }
    key.q = jointValuesAt(model, member(value, "joints", path), child(path, "joints"), neutral, &warnings, file);
    if (value.contains("targets")) {
        const std::string targetsPath = child(path, "targets");
        const json& targets = objectAt(value["targets"], targetsPath);
        for (auto it = targets.begin(); it != targets.end(); ++it) {
            const Task* task = stack.stack.find(it.key());
            if (!task)
                fail(child(targetsPath, it.key()), "no task has the id '" + it.key() + "'");
            key.targets[it.key()] = readTarget(model, *task, it.value(), child(targetsPath, it.key()), warnings, file);
        }
    }
    if (value.contains("active")) {
        const std::string activePath = child(path, "active");
        const json& active = arrayAt(value["active"], activePath);
        for (std::size_t i = 0; i < active.size(); ++i) {
            const std::string id = stringAt(active[i], child(activePath, i));
            if (!stack.stack.find(id))
                fail(child(activePath, i), "no task has the id '" + id + "'");
            key.activeTasks.push_back(id);
        }
    } else {
        for (const Task& task : stack.stack.tasks)
            if (task.enabled)
                key.activeTasks.push_back(task.id);
    }
    std::sort(key.activeTasks.begin(), key.activeTasks.end());
    key.activeTasks.erase(std::unique(key.activeTasks.begin(), key.activeTasks.end()), key.activeTasks.end());
    key.extra = unknownMembers(value, {"id", "time_s", "interpolation", "space", "joints", "targets", "active"});
    return key;
}

Clip readClip(const Model& model, const StackDocument& stack, const json& value, const std::string& path, const Eigen::VectorXd& neutral,
              std::vector<Warning>& warnings, const std::string& file)
{
    objectAt(value, path);
    Clip clip;
    clip.id = stringAt(member(value, "id", path), child(path, "id"));
    if (clip.id.empty())
        fail(child(path, "id"), "an id cannot be empty");
    clip.name = value.contains("name") ? stringAt(value["name"], child(path, "name")) : clip.id;
    clip.duration = positiveAt(member(value, "duration_s", path), child(path, "duration_s"));
    if (value.contains("frame_rate_hz"))
        clip.frameRate = positiveAt(value["frame_rate_hz"], child(path, "frame_rate_hz"));
    if (clip.frameRate > limits::maxSampleRateHz)
        fail(child(path, "frame_rate_hz"), "above the limit of " + std::to_string(int(limits::maxSampleRateHz)) + " Hz (docs/limits.md)");
    if (value.contains("speed"))
        clip.speed = positiveAt(value["speed"], child(path, "speed"));
    // playback frames, counted before anything allocates them (an editor's timeline, a render)
    if (!(clip.duration / clip.speed * clip.frameRate < double(limits::maxSamples)))
        fail(child(path, value.contains("speed") ? "speed" : "duration_s"),
             "playing " + std::to_string(clip.duration) + " s at speed " + std::to_string(clip.speed) + " and " + std::to_string(clip.frameRate) +
                 " Hz makes more than the limit of " + std::to_string(limits::maxSamples) + " frames (docs/limits.md)");
    if (value.contains("loop"))
        clip.loop = booleanAt(value["loop"], child(path, "loop"));
    const std::string keysPath = child(path, "keyframes");
    const json& keys = arrayAt(member(value, "keyframes", path), keysPath);
    std::set<std::string> ids;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        Keyframe key = readKeyframe(model, stack, keys[i], child(keysPath, i), neutral, warnings, file);
        if (!ids.insert(key.id).second)
            fail(child(child(keysPath, i), "id"), "duplicate keyframe id '" + key.id + "'");
        if (key.time < 0.0 || key.time > clip.duration + 1e-9)
            fail(child(child(keysPath, i), "time_s"), "outside the clip (0 to " + std::to_string(clip.duration) + " s)");
        for (const Keyframe& other : clip.keyframes)
            if (std::abs(other.time - key.time) <= 1e-9)
                fail(child(child(keysPath, i), "time_s"), "keyframes '" + other.id + "' and '" + key.id + "' share one time");
        clip.keyframes.push_back(std::move(key));
    }
    std::stable_sort(clip.keyframes.begin(), clip.keyframes.end(), [](const Keyframe& a, const Keyframe& b) { return a.time < b.time; });
    clip.extra = unknownMembers(value, {"id", "name", "duration_s", "frame_rate_hz", "speed", "loop", "keyframes"});
    return clip;
}

} // namespace

Clip* Project::findClip(const std::string& idOrName)
{
    for (Clip& clip : clips)
        if (clip.id == idOrName)
            return &clip;
    for (Clip& clip : clips)
        if (clip.name == idOrName)
            return &clip;
    return nullptr;
}

const Clip* Project::findClip(const std::string& idOrName) const
{
    return const_cast<Project*>(this)->findClip(idOrName);
}

std::string Project::freshClipId() const
{
    for (int i = 1;; ++i) {
        const std::string candidate = "clip" + std::to_string(i);
        if (std::none_of(clips.begin(), clips.end(), [&](const Clip& c) { return c.id == candidate; }))
            return candidate;
    }
}

std::string RobotChanges::summary() const
{
    if (!changed)
        return "the URDF is unchanged";
    std::ostringstream text;
    text << "the URDF changed since the project was saved";
    auto list = [&](const char* what, const std::vector<std::string>& names) {
        if (names.empty())
            return;
        text << "; " << what << ":";
        for (const auto& name : names)
            text << " " << name;
    };
    list("added joints", added);
    list("removed joints", removed);
    if (!renamed.empty()) {
        text << "; renamed:";
        for (const auto& [from, to] : renamed)
            text << " " << from << " → " << to;
    }
    if (!likelyRenames.empty()) {
        text << "; probably renamed (give a rename map to keep their values):";
        for (const auto& [from, to] : likelyRenames)
            text << " " << from << " → " << to;
    }
    return text.str();
}

std::string resolveRobotPath(const std::string& projectPath, const std::string& robotPath)
{
    const std::filesystem::path robot(robotPath);
    if (robot.is_absolute())
        return robot.lexically_normal().string();
    const std::filesystem::path folder = std::filesystem::absolute(std::filesystem::path(projectPath)).parent_path();
    return (folder / robot).lexically_normal().string();
}

namespace {

std::string relativeTo(const std::string& file, const std::string& projectPath)
{
    const std::filesystem::path target = std::filesystem::absolute(file).lexically_normal();
    const std::filesystem::path folder = std::filesystem::absolute(std::filesystem::path(projectPath)).parent_path().lexically_normal();
    const std::filesystem::path relative = target.lexically_relative(folder);
    return relative.empty() ? target.generic_string() : relative.generic_string();
}

} // namespace

Result<json> migrateProjectStep(const json& doc, int fromVersion, const std::string& file)
{
    switch (fromVersion) {
    case 1: return migrate1to2(doc);
    case 2: return migrate2to3(doc);
    default: return Error{file, "format_version", "no migration from version " + std::to_string(fromVersion)};
    }
}

Result<json> migrateProject(json doc, const std::string& file)
{
    if (!doc.is_object())
        return Error{file, "", "expected a JSON object at the top, found " + typeName(doc)};
    const auto format = doc.find("format");
    if (format == doc.end())
        return Error{file, "format", "missing: this is not a Marionette project"};
    if (!format->is_string() || format->get<std::string>() != formatName)
        return Error{file, "format", "expected \"" + std::string(formatName) + "\": this is not a Marionette project"};
    const auto version = doc.find("format_version");
    if (version == doc.end())
        return Error{file, "format_version", "missing"};
    if (!version->is_number_integer())
        return Error{file, "format_version", "expected a whole number, found " + typeName(*version)};
    int from = version->get<int>();
    if (from > projectFormatVersion)
        return Error{file, "format_version", "version " + std::to_string(from) + " is newer than this Marionette reads (" +
                                                 std::to_string(projectFormatVersion) + "); update Marionette to open it"};
    if (from < 1)
        return Error{file, "format_version", "unknown version " + std::to_string(from)};
    while (from < projectFormatVersion) {
        auto next = migrateProjectStep(doc, from, file);
        if (!next)
            return next.error();
        doc = std::move(next.value());
        ++from;
    }
    return doc;
}

json projectToJson(const Model& model, const Project& project)
{
    json doc = json::object();
    doc["format"] = formatName;
    doc["format_version"] = projectFormatVersion;
    doc["generator"] = project.generator;

    json robot = json::object();
    robot["urdf"] = project.robot.path;
    robot["sha256"] = project.robot.sha256;
    robot["joints"] = json::array();
    for (const RobotJointRecord& joint : project.robot.joints)
        robot["joints"].push_back({{"name", joint.name}, {"parent", joint.parent}, {"child", joint.child}});
    mergeUnknown(robot, project.robot.extra);
    doc["robot"] = robot;
    doc["package_paths"] = project.packagePaths;

    const Eigen::Quaterniond anchorRotation(project.anchorInWorld.rotation());
    doc["anchor"] = {{"link", project.anchorLink},
                     {"position_m", toJson(Eigen::Vector3d(project.anchorInWorld.translation()))},
                     {"orientation_wxyz", toJson(anchorRotation)}};

    // the stack reader normalises quaternions: write fixed points of normalize() so that a
    // saved file reads back to the same bits
    StackDocument canonical = project.stack;
    for (Task& task : canonical.stack.tasks)
        for (int i = 0; i < 4; ++i) {
            const Eigen::Quaterniond normalized = task.targetOrientation.normalized();
            if (normalized.coeffs() == task.targetOrientation.coeffs())
                break;
            task.targetOrientation = normalized;
        }
    json stack = stackToJson(model, canonical);
    mergeUnknown(stack, project.stackExtra);
    doc["stack"] = stack;

    doc["contacts"] = json::array();
    for (const ContactSurface& contact : project.contacts) {
        json polygon = json::array();
        for (const Eigen::Vector2d& p : contact.polygon)
            polygon.push_back({p.x(), p.y()});
        doc["contacts"].push_back({{"link", contact.link}, {"polygon_m", polygon}});
    }

    const FeasibilitySettings& f = project.feasibility;
    json feasibility = {{"default_acceleration_limit", f.defaultAccelerationLimit},
                        {"acceleration_limits", f.accelerationLimits},
                        {"support_margin_m", f.supportMargin},
                        {"task_tolerance", f.taskTolerance},
                        {"task_tolerances", f.taskTolerances},
                        {"loop_closure_tolerance", f.loopClosureTolerance}};
    if (f.accelerationLimits.empty())
        feasibility["acceleration_limits"] = json::object();
    if (f.taskTolerances.empty())
        feasibility["task_tolerances"] = json::object();
    mergeUnknown(feasibility, f.extra);
    doc["feasibility"] = feasibility;

    doc["clips"] = json::array();
    for (const Clip& clip : project.clips) {
        json keys = json::array();
        for (const Keyframe& key : clip.keyframes) {
            json targets = json::object();
            for (const auto& [taskId, target] : key.targets)
                if (const Task* task = project.stack.stack.find(taskId))
                    targets[taskId] = targetToJson(model, *task, target);
            json k = {{"id", key.id},
                      {"time_s", key.time},
                      {"interpolation", std::string(toString(key.interpolation))},
                      {"space", std::string(toString(key.space))},
                      {"joints", jointValuesToJson(model, key.q)},
                      {"targets", targets},
                      {"active", key.activeTasks}};
            if (key.activeTasks.empty())
                k["active"] = json::array();
            mergeUnknown(k, key.extra);
            keys.push_back(k);
        }
        json c = {{"id", clip.id},   {"name", clip.name}, {"duration_s", clip.duration}, {"frame_rate_hz", clip.frameRate},
                  {"speed", clip.speed}, {"loop", clip.loop}, {"keyframes", keys}};
        mergeUnknown(c, clip.extra);
        doc["clips"].push_back(c);
    }

    json exports = {{"rate_hz", project.exports.rate}};
    if (project.exports.keepEndVelocities)
        exports["keep_end_velocities"] = true;
    mergeUnknown(exports, project.exports.extra);
    doc["export"] = exports;
    json collision = {{"margin_m", project.collision.margin}, {"influence_m", project.collision.influence}, {"avoid", project.collision.avoid}};
    json choices = json::array();
    for (const CollisionSettings::Choice& choice : project.collision.pairs)
        choices.push_back({{"links", {choice.first, choice.second}}, {"enabled", choice.enabled}});
    collision["pairs"] = choices;
    if (!project.collision.srdf.empty())
        collision["srdf"] = project.collision.srdf;
    mergeUnknown(collision, project.collision.extra);
    const CollisionSettings defaults;
    if (collision != json{{"margin_m", defaults.margin}, {"influence_m", defaults.influence}, {"avoid", false}, {"pairs", json::array()}})
        doc["collision"] = collision; // written once it says more than the defaults
    doc["editor"] = project.editor.is_object() ? project.editor : json::object();
    mergeUnknown(doc, project.extra);
    return doc;
}

Result<Project> projectFromJson(const json& doc, const Model& model, const std::string& file)
{
    std::vector<Warning> warnings;
    try {
        Project project;
        objectAt(doc, "");
        project.formatVersion = projectFormatVersion;
        if (doc.contains("generator"))
            project.generator = stringAt(doc["generator"], "generator");

        const json& robot = objectAt(member(doc, "robot", ""), "robot");
        project.robot.path = stringAt(member(robot, "urdf", "robot"), "robot.urdf");
        if (robot.contains("sha256"))
            project.robot.sha256 = stringAt(robot["sha256"], "robot.sha256");
        if (robot.contains("joints")) {
            const json& joints = arrayAt(robot["joints"], "robot.joints");
            for (std::size_t i = 0; i < joints.size(); ++i) {
                const std::string path = child("robot.joints", i);
                objectAt(joints[i], path);
                RobotJointRecord record;
                record.name = stringAt(member(joints[i], "name", path), child(path, "name"));
                if (joints[i].contains("parent"))
                    record.parent = stringAt(joints[i]["parent"], child(path, "parent"));
                if (joints[i].contains("child"))
                    record.child = stringAt(joints[i]["child"], child(path, "child"));
                project.robot.joints.push_back(record);
            }
        }
        project.robot.extra = unknownMembers(robot, {"urdf", "sha256", "joints"});

        if (doc.contains("package_paths")) {
            const json& paths = arrayAt(doc["package_paths"], "package_paths");
            for (std::size_t i = 0; i < paths.size(); ++i)
                project.packagePaths.push_back(stringAt(paths[i], child("package_paths", i)));
        }

        const json& anchor = objectAt(member(doc, "anchor", ""), "anchor");
        project.anchorLink = stringAt(member(anchor, "link", "anchor"), "anchor.link");
        if (model.findLink(project.anchorLink) < 0)
            fail("anchor.link", "the robot has no link '" + project.anchorLink + "'");
        project.anchorInWorld = Eigen::Isometry3d::Identity();
        if (anchor.contains("position_m"))
            project.anchorInWorld.translation() = vector3At(anchor["position_m"], "anchor.position_m");
        if (anchor.contains("orientation_wxyz"))
            project.anchorInWorld.linear() = quaternionAt(anchor["orientation_wxyz"], "anchor.orientation_wxyz").toRotationMatrix();

        const json& stackJson = objectAt(member(doc, "stack", ""), "stack");
        auto stack = stackFromJson(model, stackJson, file, "stack");
        if (!stack)
            return stack.error();
        project.stack = std::move(stack.value());
        {
            std::set<std::string> ids;
            for (std::size_t i = 0; i < project.stack.stack.tasks.size(); ++i)
                if (!ids.insert(project.stack.stack.tasks[i].id).second)
                    fail("stack.tasks[" + std::to_string(i) + "].id", "duplicate task id '" + project.stack.stack.tasks[i].id + "'");
        }
        // what the stack format did not read is kept for the next save
        const json roundTrip = stackToJson(model, project.stack);
        for (auto it = stackJson.begin(); it != stackJson.end(); ++it)
            if (!roundTrip.contains(it.key()))
                project.stackExtra[it.key()] = it.value();

        if (doc.contains("contacts")) {
            const json& contacts = arrayAt(doc["contacts"], "contacts");
            for (std::size_t i = 0; i < contacts.size(); ++i) {
                const std::string path = child("contacts", i);
                objectAt(contacts[i], path);
                ContactSurface contact;
                contact.link = stringAt(member(contacts[i], "link", path), child(path, "link"));
                if (model.findLink(contact.link) < 0)
                    fail(child(path, "link"), "the robot has no link '" + contact.link + "'");
                const std::string polygonPath = child(path, "polygon_m");
                const json& polygon = arrayAt(member(contacts[i], "polygon_m", path), polygonPath);
                for (std::size_t p = 0; p < polygon.size(); ++p) {
                    const std::string pointPath = child(polygonPath, p);
                    if (!polygon[p].is_array() || polygon[p].size() != 2)
                        fail(pointPath, "expected a point [x, y]");
                    contact.polygon.emplace_back(numberAt(polygon[p][0], child(pointPath, 0)), numberAt(polygon[p][1], child(pointPath, 1)));
                }
                project.contacts.push_back(contact);
            }
        }

        if (doc.contains("feasibility")) {
            const json& f = objectAt(doc["feasibility"], "feasibility");
            FeasibilitySettings& s = project.feasibility;
            if (f.contains("default_acceleration_limit"))
                s.defaultAccelerationLimit = positiveAt(f["default_acceleration_limit"], "feasibility.default_acceleration_limit");
            if (f.contains("acceleration_limits")) {
                const json& limits = objectAt(f["acceleration_limits"], "feasibility.acceleration_limits");
                for (auto it = limits.begin(); it != limits.end(); ++it) {
                    const std::string path = child("feasibility.acceleration_limits", it.key());
                    if (model.findDof(it.key()) < 0)
                        warnings.push_back({file, path, "the robot has no movable joint '" + it.key() + "'"});
                    s.accelerationLimits[it.key()] = positiveAt(it.value(), path);
                }
            }
            if (f.contains("support_margin_m"))
                s.supportMargin = numberAt(f["support_margin_m"], "feasibility.support_margin_m");
            if (f.contains("task_tolerance"))
                s.taskTolerance = positiveAt(f["task_tolerance"], "feasibility.task_tolerance");
            if (f.contains("task_tolerances")) {
                const json& tolerances = objectAt(f["task_tolerances"], "feasibility.task_tolerances");
                for (auto it = tolerances.begin(); it != tolerances.end(); ++it)
                    s.taskTolerances[it.key()] = positiveAt(it.value(), child("feasibility.task_tolerances", it.key()));
            }
            if (f.contains("loop_closure_tolerance"))
                s.loopClosureTolerance = positiveAt(f["loop_closure_tolerance"], "feasibility.loop_closure_tolerance");
            s.extra = unknownMembers(f, {"default_acceleration_limit", "acceleration_limits", "support_margin_m", "task_tolerance",
                                         "task_tolerances", "loop_closure_tolerance"});
        }

        // joints a keyframe does not mention (added to the URDF later) take the middle of their range
        const Eigen::VectorXd neutral = model.clamp(Eigen::VectorXd::Zero(model.dofCount()));
        const json& clips = arrayAt(member(doc, "clips", ""), "clips");
        std::set<std::string> clipIds;
        for (std::size_t i = 0; i < clips.size(); ++i) {
            Clip clip = readClip(model, project.stack, clips[i], child("clips", i), neutral, warnings, file);
            if (!clipIds.insert(clip.id).second)
                fail(child(child("clips", i), "id"), "duplicate clip id '" + clip.id + "'");
            project.clips.push_back(std::move(clip));
        }

        if (doc.contains("export")) {
            const json& e = objectAt(doc["export"], "export");
            if (e.contains("rate_hz"))
                project.exports.rate = positiveAt(e["rate_hz"], "export.rate_hz");
            if (project.exports.rate > limits::maxSampleRateHz)
                fail("export.rate_hz", "above the limit of " + std::to_string(int(limits::maxSampleRateHz)) + " Hz (docs/limits.md)");
            if (e.contains("keep_end_velocities"))
                project.exports.keepEndVelocities = booleanAt(e["keep_end_velocities"], "export.keep_end_velocities");
            project.exports.extra = unknownMembers(e, {"rate_hz", "keep_end_velocities"});
        }
        if (doc.contains("collision")) {
            const json& c = objectAt(doc["collision"], "collision");
            if (c.contains("margin_m"))
                project.collision.margin = positiveAt(c["margin_m"], "collision.margin_m");
            if (c.contains("influence_m"))
                project.collision.influence = positiveAt(c["influence_m"], "collision.influence_m");
            if (project.collision.influence <= project.collision.margin)
                fail("collision.influence_m", "the influence distance must be larger than the margin");
            if (c.contains("avoid"))
                project.collision.avoid = booleanAt(c["avoid"], "collision.avoid");
            if (c.contains("srdf"))
                project.collision.srdf = stringAt(c["srdf"], "collision.srdf");
            if (c.contains("pairs")) {
                const json& pairs = c["pairs"];
                if (!pairs.is_array())
                    fail("collision.pairs", "expected an array, found " + typeName(pairs));
                for (std::size_t i = 0; i < pairs.size(); ++i) {
                    const std::string where = "collision.pairs[" + std::to_string(i) + "]";
                    const json& entry = objectAt(pairs[i], where);
                    if (!entry.contains("links") || !entry["links"].is_array() || entry["links"].size() != 2)
                        fail(where + ".links", "expected two link names");
                    CollisionSettings::Choice choice;
                    choice.first = stringAt(entry["links"][0], where + ".links[0]");
                    choice.second = stringAt(entry["links"][1], where + ".links[1]");
                    choice.enabled = entry.contains("enabled") ? booleanAt(entry["enabled"], where + ".enabled") : true;
                    project.collision.pairs.push_back(choice);
                }
            }
            project.collision.extra = unknownMembers(c, {"margin_m", "influence_m", "avoid", "pairs", "srdf"});
        }
        if (doc.contains("editor"))
            project.editor = objectAt(doc["editor"], "editor");
        project.extra = unknownMembers(doc, {"format", "format_version", "generator", "robot", "package_paths", "anchor", "stack", "contacts",
                                             "feasibility", "clips", "export", "collision", "editor"});
        return project;
    } catch (const ReadError& error) {
        return Error{file, error.where, error.reason};
    } catch (const json::exception& error) {
        return Error{file, "", error.what()};
    }
}

namespace {

// A keyframe joint that neither the robot nor the project's own record of the robot's joints
// knows is a mistake in the file (a typo), not a joint the URDF lost: an error, not a warning.
std::optional<Error> checkKeyframeJoints(const json& doc, const Model& model, const std::string& path)
{
    std::set<std::string> recorded;
    if (doc.contains("robot") && doc["robot"].is_object() && doc["robot"].contains("joints") && doc["robot"]["joints"].is_array())
        for (const json& joint : doc["robot"]["joints"])
            if (joint.is_object() && joint.contains("name") && joint["name"].is_string())
                recorded.insert(joint["name"].get<std::string>());
    if (!doc.contains("clips") || !doc["clips"].is_array())
        return std::nullopt; // the reader says what is wrong
    const json& clips = doc["clips"];
    for (std::size_t c = 0; c < clips.size(); ++c) {
        if (!clips[c].is_object() || !clips[c].contains("keyframes") || !clips[c]["keyframes"].is_array())
            continue;
        const json& keys = clips[c]["keyframes"];
        for (std::size_t k = 0; k < keys.size(); ++k) {
            if (!keys[k].is_object() || !keys[k].contains("joints") || !keys[k]["joints"].is_object())
                continue;
            for (auto it = keys[k]["joints"].begin(); it != keys[k]["joints"].end(); ++it)
                if (model.findJoint(it.key()) < 0 && !recorded.count(it.key()))
                    return Error{path, "clips[" + std::to_string(c) + "].keyframes[" + std::to_string(k) + "].joints." + it.key(),
                                 "the robot has no joint '" + it.key() + "' and the project never recorded one of that name"};
        }
    }
    return std::nullopt;
}

} // namespace

Result<LoadedProject> readProject(const std::string& text, const std::string& path, const ProjectLoadOptions& options)
{
    // nesting, duplicate keys and numbers out of range are errors with their line and column
    auto parsed = parseJson(text, path);
    if (!parsed)
        return parsed.error();
    json doc = std::move(parsed.value());
    auto migrated = migrateProject(std::move(doc), path);
    if (!migrated)
        return migrated.error();
    doc = std::move(migrated.value());

    // the robot, from the project's folder
    const auto robot = doc.find("robot");
    if (robot == doc.end())
        return Error{path, "robot", "missing: a project names the URDF it animates"};
    if (!robot->is_object())
        return Error{path, "robot", "expected an object, found " + typeName(*robot)};
    const auto urdf = robot->find("urdf");
    if (urdf == robot->end() || !urdf->is_string() || urdf->get<std::string>().empty())
        return Error{path, "robot.urdf", "missing: the path of the URDF, relative to the project file"};
    const std::string urdfPath = resolveRobotPath(path, urdf->get<std::string>());
    if (!std::filesystem::exists(urdfPath))
        return Error{path, "robot.urdf", "the robot '" + urdf->get<std::string>() + "' does not exist (looked for " + urdfPath + ")"};

    UrdfOptions urdfOptions;
    if (doc.contains("package_paths") && doc["package_paths"].is_array())
        for (const json& p : doc["package_paths"])
            if (p.is_string())
                urdfOptions.packagePaths.push_back(resolveRobotPath(path, p.get<std::string>()));
    for (const std::string& p : options.extraPackagePaths)
        urdfOptions.packagePaths.push_back(p);
    auto loaded = loadUrdfFile(urdfPath, urdfOptions);
    if (!loaded)
        return Error{path, "robot.urdf", "cannot load the robot: " + loaded.error().message()};
    const auto hash = sha256OfFile(urdfPath);
    if (!hash)
        return hash.error();

    LoadedProject result;
    result.model = loaded->model;
    result.path = path;
    result.warnings = loaded->warnings;
    const Model& model = *result.model;

    // what changed in the URDF, and the user's renames
    RobotChanges& changes = result.robotChanges;
    const std::string savedHash = robot->contains("sha256") && (*robot)["sha256"].is_string() ? (*robot)["sha256"].get<std::string>() : "";
    changes.changed = savedHash != hash.value();
    renameJoints(doc, options.jointRenames);
    if (changes.changed) {
        std::vector<RobotJointRecord> saved;
        if (doc["robot"].contains("joints") && doc["robot"]["joints"].is_array())
            for (const json& j : doc["robot"]["joints"])
                if (j.is_object() && j.contains("name") && j["name"].is_string())
                    saved.push_back({j["name"].get<std::string>(), j.contains("parent") && j["parent"].is_string() ? j["parent"].get<std::string>() : std::string(),
                                     j.contains("child") && j["child"].is_string() ? j["child"].get<std::string>() : std::string()});
        for (RobotJointRecord& record : saved) {
            const auto renamed = options.jointRenames.find(record.name);
            if (renamed != options.jointRenames.end()) {
                changes.renamed.emplace_back(record.name, renamed->second);
                record.name = renamed->second;
            }
        }
        const std::vector<RobotJointRecord> current = jointRecords(model);
        for (const RobotJointRecord& now : current)
            if (std::none_of(saved.begin(), saved.end(), [&](const RobotJointRecord& r) { return r.name == now.name; }))
                changes.added.push_back(now.name);
        for (const RobotJointRecord& before : saved)
            if (std::none_of(current.begin(), current.end(), [&](const RobotJointRecord& r) { return r.name == before.name; }))
                changes.removed.push_back(before.name);
        for (const std::string& gone : changes.removed) {
            const auto was = std::find_if(saved.begin(), saved.end(), [&](const RobotJointRecord& r) { return r.name == gone; });
            for (const std::string& fresh : changes.added) {
                const auto is = std::find_if(current.begin(), current.end(), [&](const RobotJointRecord& r) { return r.name == fresh; });
                if (!was->child.empty() && was->parent == is->parent && was->child == is->child)
                    changes.likelyRenames.emplace_back(gone, fresh);
            }
        }
        result.warnings.push_back({path, "robot.sha256", changes.summary()});
        std::set<std::string> savedJoints;
        for (const RobotJointRecord& record : saved)
            savedJoints.insert(record.name);
        if (doc.contains("stack"))
            pruneMissingJoints(doc["stack"], model, savedJoints, result.warnings, path);
    }

    if (auto error = checkKeyframeJoints(doc, model, path))
        return *error;
    auto project = projectFromJson(doc, model, path);
    if (!project)
        return project.error();
    result.project = std::move(project.value());
    // from now on the project belongs to the URDF as it is
    result.project.robot.sha256 = hash.value();
    result.project.robot.joints = jointRecords(model);
    return result;
}

Result<LoadedProject> loadProject(const std::string& path, const ProjectLoadOptions& options)
{
    auto text = readWholeFile(path);
    if (!text)
        return text.error();
    return readProject(text.value(), path, options);
}

std::string writeProject(const Model& model, const Project& project)
{
    return projectToJson(model, project).dump(2) + "\n";
}

std::optional<Error> saveProject(const std::string& path, const Model& model, const Project& project)
{
    Project copy = project;
    if (!model.sourcePath.empty())
        copy.robot.path = relativeTo(model.sourcePath, path);
    std::string bytes;
    try {
        bytes = writeProject(model, copy);
    } catch (const nlohmann::json::exception& error) {
        return Error{path, "", std::string("cannot write the project: ") + error.what()};
    }
    return writeFileAtomically(path, bytes);
}

Result<Project> newProject(const Model& model, const std::string& urdfPath, const std::string& projectPath)
{
    const auto hash = sha256OfFile(urdfPath);
    if (!hash)
        return hash.error();
    Project project;
    project.robot.path = relativeTo(urdfPath, projectPath);
    project.robot.sha256 = hash.value();
    project.robot.joints = jointRecords(model);
    project.anchorLink = model.links.front().name;
    project.stack.stack.tasks = loopClosureTasks(model, model.clamp(Eigen::VectorXd::Zero(model.dofCount())));
    return project;
}

} // namespace marionette
