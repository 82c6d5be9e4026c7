#pragma once
// A motion project: the robot it animates, the task stack, the clips with their keyframes,
// feasibility and export settings and the editor's view state. A plain value type (cheap to
// copy, everything keyed by stable names and ids), loaded and saved by free functions.
//
// The file (`.marionette`, JSON, UTF-8) is documented in docs/project-format.md. Its task stack
// is the stack format of stack_json.hpp, embedded as the "stack" member.

#include "marionette/kinematics.hpp"
#include "marionette/model.hpp"
#include "marionette/motion.hpp"
#include "marionette/result.hpp"
#include "marionette/stack_json.hpp"

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace marionette {

// The version this Marionette writes. Older files are migrated step by step on load.
constexpr int projectFormatVersion = 3;

struct RobotJointRecord {
    std::string name;   // a movable joint of the URDF as it was saved
    std::string parent; // parent link name
    std::string child;  // child link name
};

struct RobotReference {
    std::string path;   // URDF, relative to the project file's folder, '/'-separated
    std::string sha256; // of the URDF file's bytes, lowercase hex
    std::vector<RobotJointRecord> joints; // movable joints when saved, in URDF order
    nlohmann::json extra = nlohmann::json::object();
};

// A foot (or any link) that can carry the robot: its sole polygon, in the link's frame.
struct ContactSurface {
    std::string link;
    std::vector<Eigen::Vector2d> polygon; // m, x/y in the link frame, the sole's outline
};

struct FeasibilitySettings {
    double defaultAccelerationLimit = 20.0;             // rad/s² or m/s², for joints not listed
    std::map<std::string, double> accelerationLimits;   // by joint name
    double supportMargin = 0.01;                        // m, centre of mass inside the support polygon by
    double taskTolerance = 1e-3;                        // m or rad, residual of checked tasks
    std::map<std::string, double> taskTolerances;       // by task id; overrides the default
    double loopClosureTolerance = 1e-4;                 // m or rad
    nlohmann::json extra = nlohmann::json::object();
};

// Self-collision: how close links may come, and which link pairs the user switched on or off
// (on top of the automatic analysis, see collision.hpp).
struct CollisionSettings {
    double margin = 0.01;    // m: avoidance keeps every checked pair at least this far apart
    double influence = 0.05; // m: avoidance acts on pairs closer than this
    bool avoid = false;      // the solver keeps the margin (an inequality above the user's tasks)
    struct Choice {
        std::string first, second; // link names
        bool enabled = true;
    };
    std::vector<Choice> pairs;
    std::string srdf; // optional SRDF whose <disable_collisions> are honoured, relative to the file
    nlohmann::json extra = nlohmann::json::object();
};

struct ExportSettings {
    double rate = 100.0; // Hz, bake and export sampling rate
    bool keepEndVelocities = false; // false: trajectories start and end at rest (see BakeOptions)
    nlohmann::json extra = nlohmann::json::object();
};

struct Project {
    int formatVersion = projectFormatVersion;
    std::string generator = "marionette";
    RobotReference robot;
    std::vector<std::string> packagePaths; // package roots for package:// URIs, relative to the file
    std::string anchorLink;                // the link fixed in the world
    Eigen::Isometry3d anchorInWorld = Eigen::Isometry3d::Identity();
    StackDocument stack;                   // tasks with stable ids, solver options (locks, weights, soft limits)
    std::vector<ContactSurface> contacts;
    FeasibilitySettings feasibility;
    std::vector<Clip> clips;
    ExportSettings exports;
    CollisionSettings collision;
    nlohmann::json editor = nlohmann::json::object(); // camera, selection, dock layout: the editor's own
    nlohmann::json extra = nlohmann::json::object();  // top-level fields this version does not know
    nlohmann::json stackExtra = nlohmann::json::object(); // fields of "stack" the stack format does not know

    Clip* findClip(const std::string& idOrName);
    const Clip* findClip(const std::string& idOrName) const;
    std::string freshClipId() const;
};

// What changed in the URDF since the project was saved (its hash differs).
struct RobotChanges {
    bool changed = false;                  // the hash differs
    std::vector<std::string> added;        // movable joints the URDF has and the project did not know
    std::vector<std::string> removed;      // joints the project knew and the URDF lacks
    std::vector<std::pair<std::string, std::string>> renamed; // applied from the rename map: old → new
    std::vector<std::pair<std::string, std::string>> likelyRenames; // removed → added with the same links
    std::string summary() const;
};

struct ProjectLoadOptions {
    std::map<std::string, std::string> jointRenames; // old joint name → new, applied before reading
    std::vector<std::string> extraPackagePaths;
};

struct LoadedProject {
    Project project;
    std::shared_ptr<const Model> model;
    std::string path; // the project file
    RobotChanges robotChanges;
    std::vector<Warning> warnings;
};

// Reads, migrates, loads the robot and binds the project to it. Errors name the file, the
// JSON path (or line and column) and the reason; a failed load returns nothing half-read.
Result<LoadedProject> loadProject(const std::string& path, const ProjectLoadOptions& options = {});
// The same from the file's text; `path` names it and anchors relative paths.
Result<LoadedProject> readProject(const std::string& text, const std::string& path, const ProjectLoadOptions& options = {});

// The bytes saveProject writes (2-space indented JSON, keys sorted, shortest round-trip numbers).
std::string writeProject(const Model& model, const Project& project);
// Saves atomically; the robot path is rewritten relative to `path`'s folder.
std::optional<Error> saveProject(const std::string& path, const Model& model, const Project& project);

nlohmann::json projectToJson(const Model& model, const Project& project);
// Reads a migrated document for `model`. `projectDir` anchors nothing here (the robot is given).
Result<Project> projectFromJson(const nlohmann::json& json, const Model& model, const std::string& file);

// Migration: one small step per older version, each taking version v to v + 1.
Result<nlohmann::json> migrateProjectStep(const nlohmann::json& json, int fromVersion, const std::string& file);
// Every step from the document's format_version up to projectFormatVersion.
Result<nlohmann::json> migrateProject(nlohmann::json json, const std::string& file);

// A fresh project for a robot file: robot reference (hash, joints), anchor at the model's root.
Result<Project> newProject(const Model& model, const std::string& urdfPath, const std::string& projectPath);

// Finds the URDF the project refers to, from the project file's path.
std::string resolveRobotPath(const std::string& projectPath, const std::string& robotPath);

} // namespace marionette
