// Joint trajectory import: the CSV, ROS 2 YAML and JSON readers, curve simplification and the
// imported clip and project.

#include "marionette/import.hpp"

#include "marionette/stack_json.hpp"
#include "marionette/tasks.hpp"
#include "marionette/trajectory_io.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace marionette {

using nlohmann::json;

std::string_view toString(TrajectoryFormat format)
{
    switch (format) {
    case TrajectoryFormat::MarionetteCsv: return "marionette-csv";
    case TrajectoryFormat::GenericCsv: return "csv";
    case TrajectoryFormat::Ros2Yaml: return "ros2-yaml";
    case TrajectoryFormat::MarionetteJson: return "marionette-json";
    }
    return "?";
}

namespace {

// A string member, or "" when it is absent or not a string (nlohmann's value() would throw).
std::string stringMember(const json& object, const char* key)
{
    return object.is_object() && object.contains(key) && object[key].is_string() ? object[key].get<std::string>() : std::string();
}

std::string lowercase(std::string text)
{
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return text;
}

std::string trimmed(const std::string& text)
{
    const auto first = text.find_first_not_of(" \t");
    if (first == std::string::npos)
        return {};
    const auto last = text.find_last_not_of(" \t");
    std::string field = text.substr(first, last - first + 1);
    if (field.size() >= 2 && field.front() == '"' && field.back() == '"')
        field = field.substr(1, field.size() - 2);
    return field;
}

std::vector<std::string> splitFields(const std::string& line)
{
    std::vector<std::string> fields;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, ','))
        fields.push_back(trimmed(field));
    if (!line.empty() && line.back() == ',')
        fields.emplace_back();
    return fields;
}

bool parseNumber(const std::string& token, double& value)
{
    if (token.empty())
        return false;
    char* end = nullptr;
    value = std::strtod(token.c_str(), &end);
    return end == token.c_str() + token.size() && std::isfinite(value);
}

// times strictly increasing; shifted so the first is 0; the rate from the median spacing
std::optional<Error> finishSamples(JointSamples& samples, const std::string& file)
{
    if (samples.times.size() < 2)
        return Error{file, "", "a trajectory needs at least two samples"};
    if (samples.jointNames.empty())
        return Error{file, "", "the trajectory names no joint"};
    const double start = samples.times.front();
    if (start != 0.0) {
        for (double& t : samples.times)
            t -= start;
        samples.warnings.push_back(Warning{file, "", "the first sample is at " + formatFixed(start) + " s: times shifted to start at 0"});
    }
    if (samples.rate <= 0.0) {
        std::vector<double> steps;
        for (std::size_t i = 1; i < samples.times.size(); ++i)
            steps.push_back(samples.times[i] - samples.times[i - 1]);
        std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
        double rate = 1.0 / steps[steps.size() / 2];
        if (std::abs(rate - std::round(rate)) < 1e-6 * rate) // 99.9999999 Hz is 100 Hz written with 9 digits
            rate = std::round(rate);
        samples.rate = rate;
    }
    return std::nullopt;
}

// ---- CSV ----

Result<JointSamples> parseCsv(std::string_view text, const std::string& file, const TrajectoryReadOptions& options)
{
    std::istringstream in{std::string(text)};
    std::string line;
    if (!std::getline(in, line))
        return Error{file, "line 1", "empty file: expected a header of joint names"};
    if (!line.empty() && line.back() == '\r')
        line.pop_back();
    const std::vector<std::string> header = splitFields(line);

    // the time column: named by the caller, or one of the usual names
    int timeColumn = -1;
    for (std::size_t c = 0; c < header.size(); ++c) {
        const std::string name = lowercase(header[c]);
        if (options.timeColumn.empty() ? (name == "time" || name == "t" || name == "time_s" || name == "timestamp")
                                       : header[c] == options.timeColumn)
            timeColumn = int(c);
    }
    if (!options.timeColumn.empty() && timeColumn < 0)
        return Error{file, "line 1", "no column named '" + options.timeColumn + "'"};
    if (timeColumn < 0 && options.rate <= 0.0)
        return Error{file, "line 1", "no time column (time, t, time_s or timestamp): name it or give the sample rate"};

    JointSamples samples;
    samples.format = TrajectoryFormat::GenericCsv;
    std::set<std::string> seen;
    std::vector<int> columns;
    for (std::size_t c = 0; c < header.size(); ++c) {
        if (int(c) == timeColumn)
            continue;
        const std::string where = "line 1, column " + std::to_string(c + 1);
        if (header[c].empty())
            return Error{file, where, "a column without a name"};
        if (!seen.insert(header[c]).second)
            return Error{file, where, "joint '" + header[c] + "' appears twice"};
        samples.jointNames.push_back(header[c]);
        columns.push_back(int(c));
    }

    std::vector<std::vector<double>> rows;
    int lineNumber = 1;
    while (std::getline(in, line)) {
        ++lineNumber;
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (trimmed(line).empty())
            continue;
        const std::vector<std::string> fields = splitFields(line);
        const std::string where = "line " + std::to_string(lineNumber);
        if (fields.size() != header.size())
            return Error{file, where, "expected " + std::to_string(header.size()) + " values, found " + std::to_string(fields.size())};
        double time = double(rows.size()) / options.rate;
        if (timeColumn >= 0 && !parseNumber(fields[timeColumn], time))
            return Error{file, where + ", column " + std::to_string(timeColumn + 1), "'" + fields[timeColumn] + "' is not a finite number"};
        if (!samples.times.empty() && time <= samples.times.back())
            return Error{file, where + ", column " + std::to_string(timeColumn + 1), "times must increase"};
        samples.times.push_back(time);
        std::vector<double> row(columns.size());
        for (std::size_t j = 0; j < columns.size(); ++j)
            if (!parseNumber(fields[columns[j]], row[j]))
                return Error{file, where + ", column " + std::to_string(columns[j] + 1), "'" + fields[columns[j]] + "' is not a finite number"};
        rows.push_back(std::move(row));
    }
    samples.positions.resize(Eigen::Index(columns.size()), Eigen::Index(rows.size()));
    for (std::size_t s = 0; s < rows.size(); ++s)
        for (std::size_t j = 0; j < columns.size(); ++j)
            samples.positions(Eigen::Index(j), Eigen::Index(s)) = rows[s][j];
    if (timeColumn < 0)
        samples.rate = options.rate;

    // Marionette's own CSV: its sidecar names the clip, the rate and the anchor
    const std::string sidecar = csvSidecarPath(file);
    if (timeColumn == 0 && header[0] == "time" && !file.empty() && std::filesystem::exists(sidecar)) {
        auto meta = readJsonFile(sidecar);
        if (!meta)
            return meta.error();
        if (stringMember(*meta, "format") == "marionette-csv-sidecar") {
            samples.format = TrajectoryFormat::MarionetteCsv;
            samples.rate = meta->contains("rate_hz") && (*meta)["rate_hz"].is_number() ? (*meta)["rate_hz"].get<double>() : 0.0;
            samples.anchorLink = stringMember(*meta, "anchor_link");
            if (meta->contains("clip") && (*meta)["clip"].is_object())
                samples.clipName = stringMember((*meta)["clip"], "name");
        }
    }
    if (auto error = finishSamples(samples, file))
        return *error;
    return samples;
}

// ---- Marionette JSON ----

Result<JointSamples> parseJson(std::string_view text, const std::string& file)
{
    json doc;
    try {
        doc = json::parse(text);
    } catch (const json::parse_error& error) {
        return Error{file, "byte " + std::to_string(error.byte), "not JSON: " + std::string(error.what())};
    }
    if (!doc.is_object() || stringMember(doc, "format") != "marionette-trajectory")
        return Error{file, "/format", "not a Marionette trajectory (\"format\": \"marionette-trajectory\")"};
    JointSamples samples;
    samples.format = TrajectoryFormat::MarionetteJson;
    try {
        samples.jointNames = doc.at("joint_names").get<std::vector<std::string>>();
        const json& frames = doc.at("frames");
        if (!frames.is_array())
            return Error{file, "/frames", "expected an array of frames"};
        samples.positions.resize(Eigen::Index(samples.jointNames.size()), Eigen::Index(frames.size()));
        for (std::size_t f = 0; f < frames.size(); ++f) {
            const std::string where = "/frames/" + std::to_string(f);
            const double t = frames[f].at("t").get<double>();
            const std::vector<double> q = frames[f].at("q").get<std::vector<double>>();
            if (q.size() != samples.jointNames.size())
                return Error{file, where + "/q", "expected " + std::to_string(samples.jointNames.size()) + " values, found " + std::to_string(q.size())};
            if (!samples.times.empty() && t <= samples.times.back())
                return Error{file, where + "/t", "times must increase"};
            for (std::size_t j = 0; j < q.size(); ++j) {
                if (!std::isfinite(q[j]))
                    return Error{file, where + "/q/" + std::to_string(j), "not a finite number"};
                samples.positions(Eigen::Index(j), Eigen::Index(f)) = q[j];
            }
            samples.times.push_back(t);
        }
        samples.rate = doc.value("rate_hz", 0.0);
        samples.anchorLink = doc.value("anchor_link", "");
        if (doc.contains("clip") && doc["clip"].is_object())
            samples.clipName = doc["clip"].value("name", "");
    } catch (const json::exception& error) {
        return Error{file, "", std::string("malformed trajectory: ") + error.what()};
    }
    if (auto error = finishSamples(samples, file))
        return *error;
    return samples;
}

// ---- ROS 2 JointTrajectory YAML ----

std::string yamlPlace(const YAML::Mark& mark)
{
    return mark.line >= 0 ? "line " + std::to_string(mark.line + 1) + ", column " + std::to_string(mark.column + 1) : std::string();
}

// the first map holding joint_names and points, at any depth (a goal or a bag message may wrap it)
std::optional<YAML::Node> findTrajectory(const YAML::Node& node, int depth = 0)
{
    if (depth > 8)
        return std::nullopt;
    if (node.IsMap()) {
        if (node["joint_names"] && node["points"])
            return node;
        for (const auto& item : node)
            if (auto found = findTrajectory(item.second, depth + 1))
                return found;
    } else if (node.IsSequence()) {
        for (const auto& item : node)
            if (auto found = findTrajectory(item, depth + 1))
                return found;
    }
    return std::nullopt;
}

// time_from_start: {sec, nanosec} (ROS 2), {secs, nsecs} (ROS 1) or plain seconds
double timeFromStart(const YAML::Node& node)
{
    if (node.IsScalar())
        return node.as<double>();
    double seconds = 0.0;
    for (const char* key : {"sec", "secs"})
        if (node[key])
            seconds += node[key].as<double>();
    for (const char* key : {"nanosec", "nsecs"})
        if (node[key])
            seconds += node[key].as<double>() * 1e-9;
    return seconds;
}

Result<JointSamples> parseYaml(std::string_view text, const std::string& file)
{
    JointSamples samples;
    samples.format = TrajectoryFormat::Ros2Yaml;
    YAML::Mark mark;
    try {
        const std::vector<YAML::Node> documents = YAML::LoadAll(std::string(text));
        std::optional<YAML::Node> found;
        for (const YAML::Node& document : documents)
            if ((found = findTrajectory(document)))
                break;
        if (!found)
            return Error{file, "", "no JointTrajectory here: expected 'joint_names' and 'points'"};
        const YAML::Node trajectory = *found;
        mark = trajectory["joint_names"].Mark();
        samples.jointNames = trajectory["joint_names"].as<std::vector<std::string>>();
        const YAML::Node points = trajectory["points"];
        if (!points.IsSequence())
            return Error{file, yamlPlace(points.Mark()), "'points' must be a list"};
        samples.positions.resize(Eigen::Index(samples.jointNames.size()), Eigen::Index(points.size()));
        for (std::size_t p = 0; p < points.size(); ++p) {
            const YAML::Node point = points[p];
            mark = point.Mark();
            const std::string where = yamlPlace(mark) + (mark.line >= 0 ? ", " : "") + "point " + std::to_string(p);
            if (!point["positions"] || !point["time_from_start"])
                return Error{file, where, "a point needs 'positions' and 'time_from_start'"};
            const std::vector<double> q = point["positions"].as<std::vector<double>>();
            if (q.size() != samples.jointNames.size())
                return Error{file, where, "expected " + std::to_string(samples.jointNames.size()) + " positions, found " + std::to_string(q.size())};
            mark = point["time_from_start"].Mark();
            const double t = timeFromStart(point["time_from_start"]);
            if (!std::isfinite(t) || (!samples.times.empty() && t <= samples.times.back()))
                return Error{file, where, "time_from_start must increase"};
            for (std::size_t j = 0; j < q.size(); ++j) {
                if (!std::isfinite(q[j]))
                    return Error{file, where, "position " + std::to_string(j) + " is not a finite number"};
                samples.positions(Eigen::Index(j), Eigen::Index(p)) = q[j];
            }
            samples.times.push_back(t);
        }
    } catch (const YAML::Exception& error) {
        const YAML::Mark& at = error.mark.line >= 0 ? error.mark : mark;
        return Error{file, yamlPlace(at), error.msg.empty() ? std::string(error.what()) : error.msg};
    }
    std::set<std::string> seen;
    for (const std::string& name : samples.jointNames)
        if (!seen.insert(name).second)
            return Error{file, "joint_names", "joint '" + name + "' appears twice"};
    if (auto error = finishSamples(samples, file))
        return *error;
    return samples;
}

} // namespace

Result<JointSamples> parseJointSamples(std::string_view text, TrajectoryFormat format, const std::string& file, const TrajectoryReadOptions& options)
{
    switch (format) {
    case TrajectoryFormat::MarionetteCsv:
    case TrajectoryFormat::GenericCsv: return parseCsv(text, file, options);
    case TrajectoryFormat::Ros2Yaml: return parseYaml(text, file);
    case TrajectoryFormat::MarionetteJson: return parseJson(text, file);
    }
    return Error{file, "", "unknown format"};
}

Result<JointSamples> readJointSamples(const std::string& path, const TrajectoryReadOptions& options)
{
    const std::string extension = lowercase(std::filesystem::path(path).extension().string());
    TrajectoryFormat format;
    if (extension == ".csv")
        format = TrajectoryFormat::GenericCsv;
    else if (extension == ".yaml" || extension == ".yml")
        format = TrajectoryFormat::Ros2Yaml;
    else if (extension == ".json")
        format = TrajectoryFormat::MarionetteJson;
    else
        return Error{path, "", "unknown trajectory format: use .csv, .yaml or .json"};
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error{path, "", "cannot open the file"};
    std::ostringstream text;
    text << in.rdbuf();
    return parseJointSamples(text.str(), format, path, options);
}

std::vector<int> simplifyCurve(const std::vector<double>& times, const Eigen::MatrixXd& values, const Eigen::VectorXd& tolerance)
{
    const int n = int(times.size());
    if (n <= 2) {
        std::vector<int> all(n);
        for (int i = 0; i < n; ++i)
            all[i] = i;
        return all;
    }
    std::vector<char> keep(n, 0);
    keep[0] = keep[n - 1] = 1;
    // explicit stack of segments [first, last]: long trajectories would overflow a recursion
    std::vector<std::pair<int, int>> segments = {{0, n - 1}};
    while (!segments.empty()) {
        const auto [first, last] = segments.back();
        segments.pop_back();
        // the sample farthest from the chord, in units of each row's tolerance
        int worst = -1;
        double worstRatio = 1.0;
        const double span = times[last] - times[first];
        for (int i = first + 1; i < last; ++i) {
            const double s = (times[i] - times[first]) / span;
            for (Eigen::Index r = 0; r < values.rows(); ++r) {
                const double chord = values(r, first) + s * (values(r, last) - values(r, first));
                const double ratio = std::abs(values(r, i) - chord) / tolerance[r];
                if (ratio > worstRatio) {
                    worstRatio = ratio;
                    worst = i;
                }
            }
        }
        if (worst < 0)
            continue;
        keep[worst] = 1;
        segments.emplace_back(first, worst);
        segments.emplace_back(worst, last);
    }
    std::vector<int> kept;
    for (int i = 0; i < n; ++i)
        if (keep[i])
            kept.push_back(i);
    return kept;
}

Result<Clip> clipFromSamples(const JointSamples& samples, const Model& model, const Eigen::VectorXd& neutral, const ImportOptions& options,
                             ImportReport* report)
{
    ImportReport local;
    ImportReport& r = report ? *report : local;
    r = ImportReport{};
    r.format = samples.format;
    r.samples = int(samples.times.size());
    r.rate = samples.rate;
    r.duration = samples.times.empty() ? 0.0 : samples.times.back();
    r.warnings = samples.warnings;

    // match the file's joints to the robot's degrees of freedom
    std::vector<std::pair<int, int>> rowToDof; // sample row → dof
    std::set<int> covered;
    for (std::size_t row = 0; row < samples.jointNames.size(); ++row) {
        const std::string& name = samples.jointNames[row];
        const auto renamed = options.renames.find(name);
        const std::string robotName = renamed != options.renames.end() ? renamed->second : name;
        const int dof = model.findDof(robotName);
        if (dof < 0) {
            r.ignored.push_back(name);
            continue;
        }
        if (!covered.insert(dof).second)
            return Error{"", "joint '" + robotName + "'", "two columns of the trajectory map to this joint"};
        rowToDof.emplace_back(int(row), dof);
        r.matched.emplace_back(name, robotName);
    }
    if (rowToDof.empty())
        return Error{"", "", "no joint of the trajectory matches a movable joint of robot '" + model.name + "' (use --rename FILE=ROBOT)"};
    for (int d = 0; d < model.dofCount(); ++d)
        if (!covered.count(d))
            r.missing.push_back(model.joints[model.dofJoints[d]].name);

    // the matched rows, in robot units, with each joint's tolerance
    const int n = int(samples.times.size());
    Eigen::MatrixXd matched(Eigen::Index(rowToDof.size()), n);
    Eigen::VectorXd tolerance(Eigen::Index(rowToDof.size()));
    const Eigen::VectorXd lower = model.lowerLimits(), upper = model.upperLimits();
    for (std::size_t i = 0; i < rowToDof.size(); ++i) {
        const auto [row, dof] = rowToDof[i];
        matched.row(Eigen::Index(i)) = samples.positions.row(row);
        const bool prismatic = model.joints[model.dofJoints[dof]].type == JointType::Prismatic;
        tolerance[Eigen::Index(i)] = prismatic ? options.toleranceM : options.toleranceRad;
        const double slack = 1e-9;
        if (matched.row(Eigen::Index(i)).minCoeff() < lower[dof] - slack || matched.row(Eigen::Index(i)).maxCoeff() > upper[dof] + slack)
            r.outOfLimits.push_back(model.joints[model.dofJoints[dof]].name);
    }
    if (!(tolerance.array() > 0.0).all())
        return Error{"", "", "the tolerance must be positive"};

    // keys where the curve simplification keeps a sample
    const std::vector<int> kept = simplifyCurve(samples.times, matched, tolerance);
    Clip clip;
    clip.id = options.clipId;
    clip.name = samples.clipName.empty() ? options.clipId : samples.clipName;
    clip.duration = samples.times.back();
    clip.frameRate = samples.rate;
    for (const int s : kept) {
        Keyframe key;
        key.id = "k" + std::to_string(clip.keyframes.size() + 1);
        key.time = samples.times[s];
        key.q = neutral;
        for (std::size_t i = 0; i < rowToDof.size(); ++i)
            key.q[rowToDof[i].second] = matched(Eigen::Index(i), s);
        key.interpolation = Interpolation::Linear;
        key.space = InterpolationSpace::Joint;
        clip.keyframes.push_back(std::move(key));
    }
    r.keys = int(clip.keyframes.size());

    // the error the keys leave, measured at every sample
    for (std::size_t k = 0; k + 1 < kept.size(); ++k)
        for (int s = kept[k] + 1; s < kept[k + 1]; ++s) {
            const double u = (samples.times[s] - samples.times[kept[k]]) / (samples.times[kept[k + 1]] - samples.times[kept[k]]);
            for (Eigen::Index i = 0; i < matched.rows(); ++i) {
                const double line = matched(i, kept[k]) + u * (matched(i, kept[k + 1]) - matched(i, kept[k]));
                r.maxError = std::max(r.maxError, std::abs(matched(i, s) - line));
            }
        }
    return clip;
}

Result<Project> importTrajectoryProject(const JointSamples& samples, const Model& model, const std::string& urdfPath, const std::string& projectPath,
                                        const ImportOptions& options, ImportReport* report)
{
    auto project = newProject(model, urdfPath, projectPath);
    if (!project)
        return project.error();
    const Eigen::VectorXd neutral = model.clamp(Eigen::VectorXd::Zero(model.dofCount()));
    auto clip = clipFromSamples(samples, model, neutral, options, report);
    if (!clip)
        return clip.error();
    // loop closures stay active at every key
    std::vector<std::string> active;
    for (const Task& task : project->stack.stack.tasks)
        active.push_back(task.id);
    std::sort(active.begin(), active.end());
    for (Keyframe& key : clip->keyframes)
        key.activeTasks = active;
    if (!samples.anchorLink.empty() && model.findLink(samples.anchorLink) >= 0)
        project->anchorLink = samples.anchorLink;
    project->exports.rate = samples.rate;
    // a recorded trajectory carries its own timing (already at rest where it rests): baking it
    // again plays it as it was, without easing its ends a second time
    project->exports.keepEndVelocities = true;
    project->clips.push_back(std::move(clip.value()));
    return project;
}

std::string importReportText(const ImportReport& report)
{
    std::ostringstream text;
    text << "format: " << toString(report.format) << "\n"
         << "samples: " << report.samples << " over " << formatFixed(report.duration) << " s at " << formatFixed(report.rate) << " Hz\n"
         << "keys: " << report.keys << " (largest deviation from the samples " << formatFixed(report.maxError) << " rad or m)\n"
         << "joints matched: " << report.matched.size() << "\n";
    for (const auto& [from, to] : report.matched)
        if (from != to)
            text << "  " << from << " -> " << to << "\n";
    auto list = [&](const char* title, const std::vector<std::string>& names) {
        if (names.empty())
            return;
        text << title << " (" << names.size() << "):";
        for (const std::string& name : names)
            text << " " << name;
        text << "\n";
    };
    list("ignored, the robot has no such joint", report.ignored);
    list("not in the file, kept at the neutral pose", report.missing);
    list("outside the URDF limits", report.outOfLimits);
    return text.str();
}

json importReportJson(const ImportReport& report)
{
    json matched = json::object();
    for (const auto& [from, to] : report.matched)
        matched[from] = to;
    json warnings = json::array();
    for (const Warning& warning : report.warnings)
        warnings.push_back(warning.message());
    return {{"format", toString(report.format)},
            {"samples", report.samples},
            {"keys", report.keys},
            {"duration_s", report.duration},
            {"rate_hz", report.rate},
            {"max_deviation", report.maxError},
            {"matched", matched},
            {"ignored", report.ignored},
            {"missing", report.missing},
            {"out_of_limits", report.outOfLimits},
            {"warnings", warnings}};
}

} // namespace marionette
