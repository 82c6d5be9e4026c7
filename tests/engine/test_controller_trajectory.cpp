// Exports a ROS 2 controller accepts: every clip of every shipped sample, exported as
// JointTrajectory YAML, passes the trajectory validation of ros2_controllers'
// joint_trajectory_controller with its default parameters (rules below), starts and ends at rest
// through its timing (no jump), and ends at the clip's end, also after a timing fix.

#include "testsupport.hpp"

#include <marionette/export.hpp>
#include <marionette/feasibility.hpp>
#include <marionette/project.hpp>
#include <marionette/solver.hpp>
#include <marionette/trajectory_io.hpp>

#include <nlohmann/json.hpp>

#include <QDir>
#include <QTemporaryDir>
#include <QtTest>

#include <fstream>
#include <set>
#include <sstream>

using namespace marionette;
using nlohmann::json;

class TestControllerTrajectory : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }
    void rosExportPassesTheControllersValidation_data();
    void rosExportPassesTheControllersValidation();
    void endsAtRestThroughTheTiming_data();
    void endsAtRestThroughTheTiming();
    void keepingEndVelocitiesIsAnOption();
    void lastSampleIsTheClipsEndAfterATimingFix();
};

namespace {

QString samplesDir() { return test::robotsDir() + QStringLiteral("/../resources/projects"); }

// Every (sample file, clip) pair.
void addSampleClipRows()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<QString>("clip");
    const QStringList files = QDir(samplesDir()).entryList({QStringLiteral("*.marionette")}, QDir::Files, QDir::Name);
    QVERIFY(files.size() >= 4);
    for (const QString& file : files) {
        auto loaded = loadProject((samplesDir() + QLatin1Char('/') + file).toStdString());
        QVERIFY2(loaded, loaded ? "" : loaded.error().message().c_str());
        for (const Clip& clip : loaded->project.clips)
            QTest::newRow(qPrintable(file + QLatin1Char('/') + QString::fromStdString(clip.name))) << file << QString::fromStdString(clip.name);
    }
}

// A trajectory_msgs/msg/JointTrajectory as read back from Marionette's YAML.
struct Point {
    std::vector<double> positions, velocities, accelerations, effort;
    long long sec = -1, nanosec = -1;
};
struct Trajectory {
    std::vector<std::string> jointNames;
    std::vector<Point> points;
};

// "[1, 2.5, -3]" → numbers; "["a", "b"]" → strings without quotes
std::vector<std::string> flowList(const std::string& line)
{
    const auto open = line.find('['), close = line.rfind(']');
    std::vector<std::string> items;
    if (open == std::string::npos || close == std::string::npos || close < open)
        return items;
    std::stringstream list(line.substr(open + 1, close - open - 1));
    for (std::string item; std::getline(list, item, ',');) {
        item.erase(0, item.find_first_not_of(" \""));
        item.erase(item.find_last_not_of(" \"") + 1);
        if (!item.empty())
            items.push_back(item);
    }
    return items;
}

std::vector<double> numbers(const std::string& line)
{
    std::vector<double> values;
    for (const std::string& item : flowList(line))
        values.push_back(std::stod(item));
    return values;
}

// Reads the block-and-flow YAML the writer produces, key by key.
Trajectory readRosYaml(const std::string& text)
{
    Trajectory trajectory;
    std::stringstream in(text);
    for (std::string line; std::getline(in, line);) {
        const std::string key = line.substr(line.find_first_not_of(" -"));
        if (key.rfind("joint_names:", 0) == 0)
            for (const std::string& name : flowList(key))
                trajectory.jointNames.push_back(name);
        if (line.rfind("  - ", 0) == 0)
            trajectory.points.emplace_back();
        if (trajectory.points.empty())
            continue;
        Point& point = trajectory.points.back();
        if (key.rfind("positions:", 0) == 0)
            point.positions = numbers(key);
        else if (key.rfind("velocities:", 0) == 0)
            point.velocities = numbers(key);
        else if (key.rfind("accelerations:", 0) == 0)
            point.accelerations = numbers(key);
        else if (key.rfind("effort:", 0) == 0)
            point.effort = numbers(key);
        else if (key.rfind("sec:", 0) == 0)
            point.sec = std::stoll(key.substr(4));
        else if (key.rfind("nanosec:", 0) == 0)
            point.nanosec = std::stoll(key.substr(8));
    }
    return trajectory;
}

// joint_trajectory_controller's validate_trajectory_msg with default parameters
// (allow_nonzero_velocity_at_trajectory_end false, no integration, no effort interface), and the
// joints' position limits. Returns the first broken rule, empty when the controller accepts it.
std::string controllerRejects(const Trajectory& trajectory, const Model& model)
{
    if (trajectory.points.empty())
        return "empty trajectory";
    const std::set<std::string> unique(trajectory.jointNames.begin(), trajectory.jointNames.end());
    if (unique.size() != trajectory.jointNames.size())
        return "joint names are not unique";
    for (const std::string& name : trajectory.jointNames)
        if (model.findDof(name) < 0)
            return "joint " + name + " is not a joint the controller commands";
    const std::size_t joints = trajectory.jointNames.size();
    for (const double v : trajectory.points.back().velocities)
        if (v != 0.0) // the controller allows float epsilon; Marionette writes exactly 0
            return "velocity of the last point is not zero: " + std::to_string(v);
    long long previous = -1;
    for (std::size_t i = 0; i < trajectory.points.size(); ++i) {
        const Point& point = trajectory.points[i];
        const std::string where = "point " + std::to_string(i) + ": ";
        if (point.sec < 0 || point.nanosec < 0 || point.nanosec >= 1000000000)
            return where + "time_from_start is not a duration";
        const long long time = point.sec * 1000000000 + point.nanosec;
        if (i > 0 && time <= previous)
            return where + "time_from_start is not strictly increasing";
        previous = time;
        if (point.positions.size() != joints)
            return where + "positions has " + std::to_string(point.positions.size()) + " values for " + std::to_string(joints) + " joints";
        if (!point.velocities.empty() && point.velocities.size() != joints)
            return where + "velocities has the wrong size";
        if (!point.accelerations.empty() && point.accelerations.size() != joints)
            return where + "accelerations has the wrong size";
        if (!point.effort.empty())
            return where + "effort given to a position controller";
        for (std::size_t d = 0; d < joints; ++d) {
            const Joint& joint = model.joints[model.dofJoints[model.findDof(trajectory.jointNames[d])]];
            if (joint.type == JointType::Continuous)
                continue;
            if (point.positions[d] < joint.limits.lower - 1e-9 || point.positions[d] > joint.limits.upper + 1e-9)
                return where + trajectory.jointNames[d] + " at " + std::to_string(point.positions[d]) + " is outside its limits";
        }
    }
    return {};
}

std::string readFile(const QString& path)
{
    std::ifstream in(path.toStdString(), std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct Exported {
    LoadedProject loaded;
    ExportSummary summary;
};

Exported exportSample(const QString& file, const QString& clipName, const QString& out, BakeOptions options = {})
{
    auto loaded = loadProject((samplesDir() + QLatin1Char('/') + file).toStdString());
    if (!loaded)
        qFatal("%s", loaded.error().message().c_str());
    const Clip* clip = loaded->project.findClip(clipName.toStdString());
    if (!clip)
        qFatal("no clip %s", qPrintable(clipName));
    auto exported = exportClip(loaded->project, loaded->model, *clip, out.toStdString(), options);
    if (!exported)
        qFatal("%s", exported.error().message().c_str());
    return {std::move(loaded.value()), std::move(exported.value())};
}

} // namespace

void TestControllerTrajectory::rosExportPassesTheControllersValidation_data() { addSampleClipRows(); }

void TestControllerTrajectory::rosExportPassesTheControllersValidation()
{
    QFETCH(QString, file);
    QFETCH(QString, clip);
    QTemporaryDir dir;
    const QString out = dir.filePath(QStringLiteral("clip.yaml"));
    const Exported exported = exportSample(file, clip, out);
    const Trajectory trajectory = readRosYaml(readFile(out));
    QCOMPARE(int(trajectory.points.size()), exported.summary.baked.frameCount());
    const std::string rejected = controllerRejects(trajectory, *exported.loaded.model);
    QVERIFY2(rejected.empty(), rejected.c_str());
    // at rest at both ends, every joint, exactly
    for (const Point* point : {&trajectory.points.front(), &trajectory.points.back()}) {
        QCOMPARE(point->velocities.size(), trajectory.jointNames.size());
        for (std::size_t d = 0; d < point->velocities.size(); ++d) {
            QCOMPARE(point->velocities[d], 0.0);
            QCOMPARE(point->accelerations[d], 0.0);
        }
    }
    // the rule checker does catch what the controller refuses
    Trajectory moving = trajectory;
    moving.points.back().velocities[0] = 0.0555;
    QVERIFY(!controllerRejects(moving, *exported.loaded.model).empty());
    Trajectory repeated = trajectory;
    repeated.points.back().sec = repeated.points[repeated.points.size() - 2].sec;
    repeated.points.back().nanosec = repeated.points[repeated.points.size() - 2].nanosec;
    QVERIFY(!controllerRejects(repeated, *exported.loaded.model).empty());
}

void TestControllerTrajectory::endsAtRestThroughTheTiming_data() { addSampleClipRows(); }

void TestControllerTrajectory::endsAtRestThroughTheTiming()
{
    // the written velocities are the derivative of the written positions near the ends: the rest
    // is reached by slowing down, not set by a jump
    QFETCH(QString, file);
    QFETCH(QString, clip);
    QTemporaryDir dir;
    const Exported exported = exportSample(file, clip, dir.filePath(QStringLiteral("clip.json")));
    const BakedClip& baked = exported.summary.baked;
    const int last = baked.frameCount() - 1;
    QVERIFY(baked.restsAtStart && baked.restsAtEnd);
    QVERIFY(baked.velocities.col(0).isZero(0.0) && baked.velocities.col(last).isZero(0.0));
    QVERIFY(baked.accelerations.col(0).isZero(0.0) && baked.accelerations.col(last).isZero(0.0));
    const double peak = baked.velocities.cwiseAbs().maxCoeff();
    QVERIFY(peak > 0.0);
    for (const int f : {0, last - 1}) {
        // the first and the last step move the joints by no more than a resting start allows
        const double step = (baked.positions.col(f + 1) - baked.positions.col(f)).cwiseAbs().maxCoeff() / (baked.time(f + 1) - baked.time(f));
        QVERIFY2(step < 0.05 * peak, qPrintable(QString("frame %1: %2 rad/s against a peak of %3").arg(f).arg(step).arg(peak)));
    }
    const json written = json::parse(readFile(dir.filePath(QStringLiteral("clip.json"))));
    for (const json& frame : {written["frames"].front(), written["frames"].back()})
        for (const json& v : frame["v"])
            QCOMPARE(v.get<double>(), 0.0);
}

void TestControllerTrajectory::keepingEndVelocitiesIsAnOption()
{
    // the wave moves at its ends; kept on request (for a controller that streams)
    QTemporaryDir dir;
    BakeOptions keep;
    keep.keepEndVelocities = true;
    const Exported kept = exportSample(QStringLiteral("kid_wave.marionette"), QStringLiteral("wave"), dir.filePath(QStringLiteral("kept.yaml")), keep);
    QVERIFY(!kept.summary.baked.restsAtEnd);
    QVERIFY(kept.summary.baked.velocities.col(kept.summary.baked.frameCount() - 1).cwiseAbs().maxCoeff() > 1e-3);
    const Trajectory trajectory = readRosYaml(readFile(dir.filePath(QStringLiteral("kept.yaml"))));
    QVERIFY(controllerRejects(trajectory, *kept.loaded.model).find("velocity of the last point") != std::string::npos);
}

void TestControllerTrajectory::lastSampleIsTheClipsEndAfterATimingFix()
{
    auto loaded = loadProject((samplesDir() + QStringLiteral("/kid_wave.marionette")).toStdString());
    QVERIFY(loaded);
    Project& project = loaded->project;
    Clip& clip = *project.findClip("wave");
    clip.speed = 5.0; // too fast: the fix slows it by a factor that puts the end between two ticks
    Solver solver(loaded->model);
    BakeOptions options;
    options.rate = 100.0;
    auto fixed = fixTiming(project, *loaded->model, clip, solverFunction(solver), options);
    QVERIFY(fixed);
    QVERIFY2(fixed->report.feasible(), reportToText(fixed->report).c_str());
    const BakedClip& baked = fixed->baked;
    const double end = clip.playbackDuration();
    QVERIFY(std::abs(end * 100.0 - std::round(end * 100.0)) > 1e-6); // off the grid, or the test shows nothing
    QCOMPARE(baked.duration(), end);
    QVERIFY(baked.time(baked.frameCount() - 1) > baked.time(baked.frameCount() - 2));
    // the last frame is the clip's last pose, at rest
    QVERIFY((baked.positions.col(baked.frameCount() - 1) - clip.keyframes.back().q).norm() < 1e-3);
    QVERIFY(baked.velocities.col(baked.frameCount() - 1).isZero(0.0));
    // and the written time stamps say so
    const TrajectoryWriter* writer = writerForPath("x.yaml");
    const Trajectory trajectory = readRosYaml(writer->encode("x.yaml", *loaded->model, baked)->front().bytes);
    const Point& lastPoint = trajectory.points.back();
    QCOMPARE(lastPoint.sec * 1000000000 + lastPoint.nanosec, std::llround(end * 1e9));
    QVERIFY(controllerRejects(trajectory, *loaded->model).empty());
}

QTEST_GUILESS_MAIN(TestControllerTrajectory)
#include "test_controller_trajectory.moc"
