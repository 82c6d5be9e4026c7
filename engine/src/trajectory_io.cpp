// Trajectory writers (CSV + sidecar, ROS 2 YAML, glTF / GLB, JSON) and the CSV reader.

#include "marionette/trajectory_io.hpp"

#include "marionette/atomic_file.hpp"
#include "marionette/kinematics.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace marionette {

using nlohmann::json;

std::string formatFixed(double value)
{
    if (value == 0.0)
        return "0"; // no "-0"
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
}

std::string csvSidecarPath(const std::string& csvPath)
{
    std::filesystem::path path(csvPath);
    path.replace_extension(".meta.json");
    return path.string();
}

namespace {

std::string lowercaseExtension(const std::string& path)
{
    std::string extension = std::filesystem::path(path).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return extension;
}

std::string unitOf(const Joint& joint)
{
    return joint.type == JointType::Prismatic ? "m" : "rad";
}

json clipJson(const BakedClip& baked)
{
    return {{"id", baked.clipId}, {"name", baked.clipName}, {"speed", baked.speed}, {"loop", baked.loop}};
}

json jointUnits(const Model& model)
{
    json units = json::object();
    for (const int j : model.dofJoints)
        units[model.joints[j].name] = unitOf(model.joints[j]);
    return units;
}

// ---- CSV ----

class CsvWriter final : public TrajectoryWriter {
public:
    std::string_view name() const override { return "csv"; }
    std::string_view extension() const override { return ".csv"; }
    Result<std::vector<OutputFile>> encode(const std::string& path, const Model& model, const BakedClip& baked) const override
    {
        std::string csv = "time";
        for (const std::string& name : baked.jointNames) {
            if (name.find_first_of(",\"\r\n") != std::string::npos)
                return Error{path, "joint '" + name + "'", "a joint name with a comma, quote or line break cannot be a CSV column"};
            csv += "," + name;
        }
        csv += "\n";
        for (int f = 0; f < baked.frameCount(); ++f) {
            csv += formatFixed(baked.time(f));
            for (int d = 0; d < baked.positions.rows(); ++d)
                csv += "," + formatFixed(baked.positions(d, f));
            csv += "\n";
        }
        json sidecar = {{"format", "marionette-csv-sidecar"},
                        {"format_version", 1},
                        {"csv", std::filesystem::path(path).filename().string()},
                        {"clip", clipJson(baked)},
                        {"rate_hz", baked.rate},
                        {"frame_count", baked.frameCount()},
                        {"duration_s", baked.duration()},
                        {"columns", "time, then one column per joint in joint_order"},
                        {"joint_order", baked.jointNames},
                        {"units", {{"time", "s"}, {"revolute", "rad"}, {"continuous", "rad"}, {"prismatic", "m"}}},
                        {"joint_units", jointUnits(model)},
                        {"robot", model.name},
                        {"anchor_link", model.links[baked.anchorLink].name},
                        {"urdf_sha256", baked.urdfSha256}};
        return std::vector<OutputFile>{{path, csv}, {csvSidecarPath(path), sidecar.dump(2) + "\n"}};
    }
};

// ---- ROS 2 YAML ----

class RosYamlWriter final : public TrajectoryWriter {
public:
    std::string_view name() const override { return "ros2-yaml"; }
    std::string_view extension() const override { return ".yaml"; }
    Result<std::vector<OutputFile>> encode(const std::string& path, const Model&, const BakedClip& baked) const override
    {
        std::string yaml;
        yaml += "# trajectory_msgs/msg/JointTrajectory written by Marionette\n";
        yaml += "# clip '" + baked.clipName + "' (" + baked.clipId + "), " + formatFixed(baked.rate) + " Hz, " +
                std::to_string(baked.frameCount()) + " points; rad, rad/s, rad/s^2 (m for prismatic joints)\n";
        yaml += "# urdf sha256 " + baked.urdfSha256 + "\n";
        yaml += "header:\n  stamp:\n    sec: 0\n    nanosec: 0\n  frame_id: \"\"\n";
        yaml += "joint_names: [";
        for (std::size_t i = 0; i < baked.jointNames.size(); ++i)
            yaml += (i ? ", \"" : "\"") + baked.jointNames[i] + "\"";
        yaml += "]\npoints:\n";
        auto row = [&](const char* key, const Eigen::MatrixXd& values, int f) {
            yaml += std::string(key) + ": [";
            for (int d = 0; d < values.rows(); ++d)
                yaml += (d ? ", " : "") + formatFixed(values(d, f));
            yaml += "]\n";
        };
        for (int f = 0; f < baked.frameCount(); ++f) {
            yaml += "  - ";
            row("positions", baked.positions, f);
            yaml += "    ";
            row("velocities", baked.velocities, f);
            yaml += "    ";
            row("accelerations", baked.accelerations, f);
            yaml += "    effort: []\n";
            const long long nanoseconds = std::llround(baked.time(f) * 1e9);
            yaml += "    time_from_start:\n      sec: " + std::to_string(nanoseconds / 1000000000) + "\n      nanosec: " +
                    std::to_string(nanoseconds % 1000000000) + "\n";
        }
        return std::vector<OutputFile>{{path, yaml}};
    }
};

// ---- JSON trajectory ----

class JsonTrajectoryWriter final : public TrajectoryWriter {
public:
    std::string_view name() const override { return "json"; }
    std::string_view extension() const override { return ".json"; }
    Result<std::vector<OutputFile>> encode(const std::string& path, const Model& model, const BakedClip& baked) const override
    {
        json head = {{"format", "marionette-trajectory"},
                     {"format_version", 1},
                     {"clip", clipJson(baked)},
                     {"rate_hz", baked.rate},
                     {"frame_count", baked.frameCount()},
                     {"duration_s", baked.duration()},
                     {"joint_names", baked.jointNames},
                     {"joint_units", jointUnits(model)},
                     {"units", {{"time", "s"}, {"position", "rad or m"}, {"velocity", "rad/s or m/s"}, {"acceleration", "rad/s^2 or m/s^2"}}},
                     {"robot", model.name},
                     {"anchor_link", model.links[baked.anchorLink].name},
                     {"urdf_sha256", baked.urdfSha256}};
        std::string text = head.dump(2);
        text.resize(text.size() - 2); // drop "\n}"
        text += ",\n  \"frames\": [";
        for (int f = 0; f < baked.frameCount(); ++f) {
            const json frame = {{"t", baked.time(f)},
                                {"q", std::vector<double>(baked.positions.col(f).data(), baked.positions.col(f).data() + baked.positions.rows())},
                                {"v", std::vector<double>(baked.velocities.col(f).data(), baked.velocities.col(f).data() + baked.velocities.rows())},
                                {"a", std::vector<double>(baked.accelerations.col(f).data(),
                                                          baked.accelerations.col(f).data() + baked.accelerations.rows())}};
            text += (f ? ",\n    " : "\n    ") + frame.dump();
        }
        text += "\n  ]\n}\n";
        return std::vector<OutputFile>{{path, text}};
    }
};

// ---- glTF 2.0 ----

constexpr int floatComponent = 5126; // GL_FLOAT

class GltfWriter final : public TrajectoryWriter {
public:
    explicit GltfWriter(bool binary) : m_binary(binary) {}
    std::string_view name() const override { return m_binary ? "glb" : "gltf"; }
    std::string_view extension() const override { return m_binary ? ".glb" : ".gltf"; }

    Result<std::vector<OutputFile>> encode(const std::string& path, const Model& model, const BakedClip& baked) const override
    {
        static_assert(std::endian::native == std::endian::little, "glTF buffers are little-endian");
        const int frames = baked.frameCount();
        if (frames < 1)
            return Error{path, "", "nothing to export: the clip has no frames"};

        // link placements per frame: the root in the world, every other link in its parent
        KinematicsData data(model);
        const Anchor anchor{baked.anchorLink, baked.anchorInWorld};
        const int links = model.linkCount();
        std::vector<std::vector<Eigen::Isometry3d>> placements(frames, std::vector<Eigen::Isometry3d>(links));
        for (int f = 0; f < frames; ++f) {
            forwardKinematics(model, data, baked.positions.col(f));
            placeInWorld(model, data, anchor);
            placements[f][0] = data.linkInWorld[0];
            for (int l = 1; l < links; ++l)
                placements[f][l] = data.linkInParent[l];
        }
        // animated: links behind a movable joint, and the root when the anchor moves it
        std::vector<int> animated;
        for (int l = 0; l < links; ++l) {
            bool moves = l > 0 && model.joints[model.links[l].parentJoint].movable();
            if (l == 0)
                for (int f = 1; f < frames && !moves; ++f)
                    moves = !placements[f][0].isApprox(placements[0][0], 1e-12);
            if (moves)
                animated.push_back(l);
        }

        std::string bin;
        json accessors = json::array(), views = json::array();
        auto addAccessor = [&](const std::vector<float>& values, const char* type, int components, bool bounds) {
            const std::size_t offset = bin.size();
            bin.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
            views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(float)}});
            json accessor = {{"bufferView", views.size() - 1}, {"componentType", floatComponent}, {"count", values.size() / components}, {"type", type}};
            if (bounds) {
                accessor["min"] = {*std::min_element(values.begin(), values.end())};
                accessor["max"] = {*std::max_element(values.begin(), values.end())};
            }
            accessors.push_back(accessor);
            return static_cast<int>(accessors.size() - 1);
        };

        std::vector<float> times(frames);
        for (int f = 0; f < frames; ++f)
            times[f] = static_cast<float>(baked.time(f));
        const int input = addAccessor(times, "SCALAR", 1, true);

        json samplers = json::array(), channels = json::array();
        for (const int l : animated) {
            std::vector<float> translation, rotation;
            Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();
            for (int f = 0; f < frames; ++f) {
                const Eigen::Isometry3d& T = placements[f][l];
                Eigen::Quaterniond q(T.rotation());
                if (f > 0 && q.dot(previous) < 0) // the short way round for LINEAR slerp
                    q.coeffs() = -q.coeffs();
                previous = q;
                for (int i = 0; i < 3; ++i)
                    translation.push_back(static_cast<float>(T.translation()[i]));
                for (const double c : {q.x(), q.y(), q.z(), q.w()})
                    rotation.push_back(static_cast<float>(c));
            }
            const int node = 1 + l;
            samplers.push_back({{"input", input}, {"output", addAccessor(translation, "VEC3", 3, false)}, {"interpolation", "LINEAR"}});
            channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", "translation"}}}});
            samplers.push_back({{"input", input}, {"output", addAccessor(rotation, "VEC4", 4, false)}, {"interpolation", "LINEAR"}});
            channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", "rotation"}}}});
        }

        // node 0 turns Marionette's z-up world into glTF's y-up; node 1 + l is link l
        json nodes = json::array();
        nodes.push_back({{"name", "marionette_world"}, {"rotation", {-std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)}}, {"children", {1}}});
        for (int l = 0; l < links; ++l) {
            const Eigen::Isometry3d& T = placements[0][l];
            const Eigen::Quaterniond q(T.rotation());
            json node = {{"name", model.links[l].name},
                         {"translation", {T.translation().x(), T.translation().y(), T.translation().z()}},
                         {"rotation", {q.x(), q.y(), q.z(), q.w()}}};
            json children = json::array();
            for (const int j : model.links[l].childJoints)
                children.push_back(1 + model.joints[j].childLink);
            if (!children.empty())
                node["children"] = children;
            nodes.push_back(node);
        }

        const std::string binName = std::filesystem::path(path).stem().string() + ".bin";
        json buffer = {{"byteLength", bin.size()}};
        if (!m_binary)
            buffer["uri"] = binName;
        json gltf = {{"asset", {{"version", "2.0"}, {"generator", "Marionette"}}},
                     {"scene", 0},
                     {"scenes", {{{"name", model.name}, {"nodes", {0}}}}},
                     {"nodes", nodes},
                     {"accessors", accessors},
                     {"bufferViews", views},
                     {"buffers", {buffer}}};
        if (!channels.empty())
            gltf["animations"] = {{{"name", baked.clipName}, {"samplers", samplers}, {"channels", channels}}};

        if (!m_binary) {
            const std::string binPath = (std::filesystem::path(path).parent_path() / binName).string();
            return std::vector<OutputFile>{{path, gltf.dump(2) + "\n"}, {binPath, bin}};
        }
        // GLB: 12-byte header, a JSON chunk padded with spaces, a BIN chunk padded with zeros
        std::string text = gltf.dump();
        text.append((4 - text.size() % 4) % 4, ' ');
        bin.append((4 - bin.size() % 4) % 4, '\0');
        std::string glb;
        auto word = [&](std::uint32_t value) { glb.append(reinterpret_cast<const char*>(&value), 4); };
        word(0x46546C67); // "glTF"
        word(2);
        word(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
        word(static_cast<std::uint32_t>(text.size()));
        word(0x4E4F534A); // "JSON"
        glb += text;
        word(static_cast<std::uint32_t>(bin.size()));
        word(0x004E4942); // "BIN\0"
        glb += bin;
        return std::vector<OutputFile>{{path, glb}};
    }

private:
    bool m_binary;
};

// strict number: the whole token, finite
bool parseNumber(const std::string& token, double& value)
{
    if (token.empty())
        return false;
    char* end = nullptr;
    value = std::strtod(token.c_str(), &end);
    return end == token.c_str() + token.size() && std::isfinite(value);
}

std::vector<std::string> splitCsv(const std::string& line)
{
    std::vector<std::string> fields;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, ','))
        fields.push_back(field);
    if (!line.empty() && line.back() == ',')
        fields.emplace_back();
    return fields;
}

} // namespace

const std::vector<const TrajectoryWriter*>& trajectoryWriters()
{
    static const CsvWriter csv;
    static const RosYamlWriter yaml;
    static const GltfWriter gltf(false);
    static const GltfWriter glb(true);
    static const JsonTrajectoryWriter json;
    static const std::vector<const TrajectoryWriter*> all = {&csv, &yaml, &gltf, &glb, &json};
    return all;
}

const TrajectoryWriter* writerForPath(const std::string& path)
{
    std::string extension = lowercaseExtension(path);
    if (extension == ".yml")
        extension = ".yaml";
    for (const TrajectoryWriter* writer : trajectoryWriters())
        if (writer->extension() == extension)
            return writer;
    return nullptr;
}

std::optional<Error> writeTrajectory(const std::string& path, const Model& model, const BakedClip& baked)
{
    const TrajectoryWriter* writer = writerForPath(path);
    if (!writer)
        return Error{path, "", "unknown trajectory format: use .csv, .yaml, .gltf, .glb or .json"};
    auto files = writer->encode(path, model, baked);
    if (!files)
        return files.error();
    // replaced together: a glTF never goes with the previous save's .bin
    std::vector<FileContents> contents;
    for (const OutputFile& file : files.value())
        contents.push_back(FileContents{file.path, file.bytes});
    return writeFilesAtomically(contents);
}

Result<Clip> readCsvClip(std::istream& in, const std::string& file, const Model& model, const Eigen::VectorXd& neutral, const std::string& clipId,
                         const std::vector<std::string>& activeTasks)
{
    std::string line;
    if (!std::getline(in, line))
        return Error{file, "line 1", "empty file: expected a header 'time,<joint names>'"};
    if (!line.empty() && line.back() == '\r')
        line.pop_back();
    const std::vector<std::string> header = splitCsv(line);
    if (header.empty() || header[0] != "time")
        return Error{file, "line 1", "the first column must be 'time'"};
    std::vector<int> dofs;
    std::set<std::string> seen;
    for (std::size_t c = 1; c < header.size(); ++c) {
        const int dof = model.findDof(header[c]);
        if (dof < 0)
            return Error{file, "line 1, column " + std::to_string(c + 1), "the robot has no movable joint '" + header[c] + "'"};
        if (!seen.insert(header[c]).second)
            return Error{file, "line 1, column " + std::to_string(c + 1), "joint '" + header[c] + "' appears twice"};
        dofs.push_back(dof);
    }
    Clip clip;
    clip.id = clipId;
    clip.name = clipId;
    std::vector<std::string> active = activeTasks;
    std::sort(active.begin(), active.end());
    int lineNumber = 1;
    while (std::getline(in, line)) {
        ++lineNumber;
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (line.empty())
            continue;
        const std::vector<std::string> fields = splitCsv(line);
        const std::string where = "line " + std::to_string(lineNumber);
        if (fields.size() != header.size())
            return Error{file, where, "expected " + std::to_string(header.size()) + " values, found " + std::to_string(fields.size())};
        Keyframe key;
        if (!parseNumber(fields[0], key.time))
            return Error{file, where + ", column 1", "'" + fields[0] + "' is not a finite number"};
        if (key.time < 0.0 || (!clip.keyframes.empty() && key.time <= clip.keyframes.back().time))
            return Error{file, where + ", column 1", "times must start at 0 or later and increase"};
        key.q = neutral;
        for (std::size_t c = 1; c < fields.size(); ++c)
            if (!parseNumber(fields[c], key.q[dofs[c - 1]]))
                return Error{file, where + ", column " + std::to_string(c + 1), "'" + fields[c] + "' is not a finite number"};
        key.id = "k" + std::to_string(clip.keyframes.size() + 1);
        key.interpolation = Interpolation::Linear;
        key.space = InterpolationSpace::Joint;
        key.activeTasks = active;
        clip.keyframes.push_back(std::move(key));
    }
    if (clip.keyframes.size() < 2)
        return Error{file, "", "a clip needs at least two rows"};
    clip.duration = clip.keyframes.back().time;
    clip.frameRate = 1.0 / (clip.keyframes[1].time - clip.keyframes[0].time);
    return clip;
}

} // namespace marionette
