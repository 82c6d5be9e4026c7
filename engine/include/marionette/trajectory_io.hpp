#pragma once
// Trajectory formats behind one writer interface: CSV with a JSON sidecar, ROS 2
// trajectory_msgs/JointTrajectory as YAML, glTF 2.0 (.gltf + .bin, or .glb) and Marionette's own
// JSON trajectory. Writers encode into bytes (deterministic: fixed number formatting) and the
// files are saved atomically. The CSV reads back into a clip of joint-space keyframes.

#include "marionette/bake.hpp"
#include "marionette/model.hpp"
#include "marionette/motion.hpp"
#include "marionette/result.hpp"

#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace marionette {

struct OutputFile {
    std::string path;
    std::string bytes;
};

class TrajectoryWriter {
public:
    virtual ~TrajectoryWriter() = default;
    virtual std::string_view name() const = 0;
    virtual std::string_view extension() const = 0; // with the dot, lowercase: ".csv"
    // Every file the format writes for `path` (the main file first, then sidecars).
    virtual Result<std::vector<OutputFile>> encode(const std::string& path, const Model& model, const BakedClip& baked) const = 0;
};

// Every writer: csv, ros2-yaml, gltf, glb, json.
const std::vector<const TrajectoryWriter*>& trajectoryWriters();
// The writer for a file name's extension, null when none fits.
const TrajectoryWriter* writerForPath(const std::string& path);

// Encodes with the writer the extension names and saves each file atomically.
std::optional<Error> writeTrajectory(const std::string& path, const Model& model, const BakedClip& baked);

// The CSV sidecar's path for a CSV file: "walk.csv" → "walk.meta.json".
std::string csvSidecarPath(const std::string& csvPath);

// Reads a CSV written by the CSV writer (header `time,<joint names>`, seconds, rad or m) into a
// clip: one linear joint-space keyframe per row. Joints the CSV lacks keep `neutral`'s values.
// Errors name the file, the line and the reason.
Result<Clip> readCsvClip(std::istream& in, const std::string& file, const Model& model, const Eigen::VectorXd& neutral,
                         const std::string& clipId, const std::vector<std::string>& activeTasks = {});

// "%.9g": enough digits for a double's value at the precision trajectories need, always the
// same text for the same number.
std::string formatFixed(double value);

} // namespace marionette
