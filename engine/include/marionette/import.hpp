#pragma once
// Importing joint trajectories: Marionette's own CSV (+ .meta.json sidecar) and JSON exports,
// ROS 2 trajectory_msgs/JointTrajectory YAML and generic CSV with a header of joint names. The
// samples are read into JointSamples, matched to a robot's joints by name and thinned into an
// editable clip of linear joint-space keys by Ramer–Douglas–Peucker within a stated tolerance.
//
// Times in seconds, joint values rad (revolute, continuous) or m (prismatic).

#include "marionette/model.hpp"
#include "marionette/motion.hpp"
#include "marionette/project.hpp"
#include "marionette/result.hpp"

#include <Eigen/Core>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace marionette {

enum class TrajectoryFormat {
    MarionetteCsv,  // header `time,<joints>`, with or without the .meta.json sidecar
    GenericCsv,     // header of joint names, a time column named or a fixed rate
    Ros2Yaml,       // trajectory_msgs/JointTrajectory (joint_names, points[].positions, time_from_start)
    MarionetteJson, // "format": "marionette-trajectory"
};
std::string_view toString(TrajectoryFormat format);

// A joint trajectory as a file holds it.
struct JointSamples {
    TrajectoryFormat format = TrajectoryFormat::GenericCsv;
    std::vector<std::string> jointNames; // as written in the file
    std::vector<double> times;           // s, strictly increasing, the first shifted to 0
    Eigen::MatrixXd positions;           // jointNames × times, rad or m
    double rate = 0.0;                   // Hz, from the file when it says, else from the sample spacing
    std::string clipName;                // from the file when it says, else empty
    std::string anchorLink;              // from the file when it says, else empty
    std::vector<Warning> warnings;
};

struct TrajectoryReadOptions {
    std::string timeColumn; // CSV: the time column's name; empty looks for time, t, time_s, timestamp
    double rate = 0.0;      // CSV without a time column: samples per second
};

// Reads the file with the reader its extension names (.csv, .yaml/.yml, .json). Errors name the
// file, the place (line and column, or JSON path) and the reason.
Result<JointSamples> readJointSamples(const std::string& path, const TrajectoryReadOptions& options = {});
// The same from text; `file` names it in messages (and finds the CSV sidecar when it exists).
Result<JointSamples> parseJointSamples(std::string_view text, TrajectoryFormat format, const std::string& file,
                                       const TrajectoryReadOptions& options = {});

// Ramer–Douglas–Peucker on a sampled vector curve: the samples to keep so that the linear
// interpolation through them stays within tolerance[r] of row r at every sample (vertical
// distance, per row). `values` is rows × samples; the first and last samples are always kept.
std::vector<int> simplifyCurve(const std::vector<double>& times, const Eigen::MatrixXd& values, const Eigen::VectorXd& tolerance);

struct ImportOptions {
    std::map<std::string, std::string> renames; // joint name in the file → joint name of the robot
    double toleranceRad = 0.5 * 3.14159265358979323846 / 180.0; // revolute and continuous joints
    double toleranceM = 0.0005;                                  // prismatic joints
    std::string clipId = "imported";
};

struct ImportReport {
    TrajectoryFormat format = TrajectoryFormat::GenericCsv;
    int samples = 0;
    int keys = 0;
    double duration = 0.0; // s
    double rate = 0.0;     // Hz
    std::vector<std::pair<std::string, std::string>> matched; // file joint → robot joint
    std::vector<std::string> ignored;  // joints of the file the robot lacks
    std::vector<std::string> missing;  // movable joints of the robot the file lacks (kept at neutral)
    std::vector<std::string> outOfLimits; // robot joints whose samples leave the URDF limits
    double maxError = 0.0;              // largest |key interpolation − sample| over every joint, rad or m
    std::vector<Warning> warnings;
};

// The samples as a clip of linear joint-space keys for `model`: joints matched by name after
// `renames`, the others at `neutral`, keys thinned by simplifyCurve. Fails when no joint matches.
Result<Clip> clipFromSamples(const JointSamples& samples, const Model& model, const Eigen::VectorXd& neutral,
                             const ImportOptions& options, ImportReport* report = nullptr);

// A new project for the robot at `urdfPath`, to be saved at `projectPath`, holding the imported
// clip (anchored at the file's anchor link when the robot has it, else at the root).
Result<Project> importTrajectoryProject(const JointSamples& samples, const Model& model, const std::string& urdfPath,
                                        const std::string& projectPath, const ImportOptions& options, ImportReport* report = nullptr);

// The report as text, one fact per line, and as JSON.
std::string importReportText(const ImportReport& report);
nlohmann::json importReportJson(const ImportReport& report);

} // namespace marionette
