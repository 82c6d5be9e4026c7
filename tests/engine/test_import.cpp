// Joint trajectory import: every sample project baked, written as CSV, ROS 2 YAML and JSON,
// imported back and re-baked lands within 0.5° of the original at every sample; hand-written
// YAML and generic CSV read; the curve simplification keeps its tolerance; bad input is an error
// naming the file and the place.

#include "testsupport.hpp"

#include <marionette/bake.hpp>
#include <marionette/import.hpp>
#include <marionette/project.hpp>
#include <marionette/solver.hpp>
#include <marionette/trajectory_io.hpp>
#include <marionette/urdf.hpp>

#include <QTemporaryDir>
#include <QtTest>

#include <fstream>
#include <map>
#include <numbers>
#include <random>

using namespace marionette;

class TestImport : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }
    void bakeRoundTrip_data();
    void bakeRoundTrip();
    void handWrittenRosYaml();
    void genericCsv_data();
    void genericCsv();
    void renamesAndUnknownJoints();
    void simplificationKeepsTolerance();
    void straightLineIsTwoKeys();
    void badInputIsAnError_data();
    void badInputIsAnError();
};

namespace {

constexpr double degree = std::numbers::pi / 180.0;

std::string sampleProjectPath(const QString& name)
{
    return (test::robotsDir() + "/../resources/projects/" + name).toStdString();
}

struct Baked {
    LoadedProject loaded;
    BakedClip baked;
};

// each sample project's first clip baked once at its export rate
const Baked& bakedSample(const QString& name)
{
    static std::map<QString, Baked> cache;
    auto found = cache.find(name);
    if (found != cache.end())
        return found->second;
    auto loaded = loadProject(sampleProjectPath(name));
    if (!loaded)
        qFatal("%s", loaded.error().message().c_str());
    Solver solver(loaded->model);
    auto baked = bakeClip(loaded->project, *loaded->model, loaded->project.clips.front(), solverFunction(solver));
    if (!baked)
        qFatal("%s", baked.error().message().c_str());
    return cache.emplace(name, Baked{std::move(loaded.value()), std::move(baked.value())}).first->second;
}

std::shared_ptr<const Model> kid()
{
    auto loaded = loadUrdfFile(test::robotPath("kid/kid.urdf"));
    if (!loaded)
        qFatal("%s", loaded.error().message().c_str());
    return loaded->model;
}

} // namespace

void TestImport::bakeRoundTrip_data()
{
    QTest::addColumn<QString>("project");
    QTest::addColumn<QString>("extension");
    for (const char* project : {"kid_wave.marionette", "kid_kick.marionette", "kid_squat.marionette", "arm7_square.marionette"})
        for (const char* extension : {"csv", "yaml", "json"})
            QTest::addRow("%s as %s", project, extension) << QString(project) << QString(extension);
}

void TestImport::bakeRoundTrip()
{
    QFETCH(QString, project);
    QFETCH(QString, extension);
    const Baked& original = bakedSample(project);
    const Model& model = *original.loaded.model;
    QTemporaryDir dir;
    const std::string file = (dir.path() + "/motion." + extension).toStdString();
    QVERIFY(!writeTrajectory(file, model, original.baked));

    auto samples = readJointSamples(file);
    QVERIFY2(samples, samples ? "" : samples.error().message().c_str());
    QCOMPARE(samples->rate, original.baked.rate);
    ImportReport report;
    const std::string urdf = resolveRobotPath(original.loaded.path, original.loaded.project.robot.path);
    auto imported = importTrajectoryProject(samples.value(), model, urdf, (dir.path() + "/imported.marionette").toStdString(), ImportOptions{}, &report);
    QVERIFY2(imported, imported ? "" : imported.error().message().c_str());
    QCOMPARE(int(report.matched.size()), model.dofCount());
    QVERIFY(report.ignored.empty() && report.missing.empty());
    // editable: far fewer keys than samples
    QVERIFY2(report.keys * 4 < report.samples, qPrintable(QString("%1 keys for %2 samples").arg(report.keys).arg(report.samples)));
    if (extension != "yaml") // the YAML names no anchor
        QCOMPARE(imported->anchorLink, original.loaded.project.anchorLink);

    // saved and loaded as a user would, then baked again: within 0.5° at every sample
    const std::string saved = (dir.path() + "/imported.marionette").toStdString();
    QVERIFY(!saveProject(saved, model, imported.value()));
    auto reloaded = loadProject(saved);
    QVERIFY2(reloaded, reloaded ? "" : reloaded.error().message().c_str());
    auto rebaked = bakeClip(reloaded->project, *reloaded->model, reloaded->project.clips.front(), {});
    QVERIFY2(rebaked, rebaked ? "" : rebaked.error().message().c_str());
    QCOMPARE(rebaked->frameCount(), original.baked.frameCount());
    const double worst = (rebaked->positions - original.baked.positions).cwiseAbs().maxCoeff();
    QVERIFY2(worst <= 0.5 * degree + 1e-9, qPrintable(QString("worst deviation %1°").arg(worst / degree)));
    QVERIFY(report.maxError <= 0.5 * degree + 1e-12);
}

void TestImport::handWrittenRosYaml()
{
    // a FollowJointTrajectory goal as people write it: comments, block lists, ROS 1 time fields
    const std::string text = R"(# wave the right arm
trajectory:
  header: {frame_id: base}
  joint_names:
    - r_shoulder_pitch
    - r_elbow
  points:
    - positions: [0.0, -0.4]
      time_from_start: {secs: 0, nsecs: 0}
    - positions:
        - -1.0
        - -0.8
      time_from_start: {secs: 1, nsecs: 500000000}
    - positions: [0.0, -0.4]
      time_from_start: 3.0
)";
    auto samples = parseJointSamples(text, TrajectoryFormat::Ros2Yaml, "goal.yaml");
    QVERIFY2(samples, samples ? "" : samples.error().message().c_str());
    QCOMPARE(samples->jointNames, (std::vector<std::string>{"r_shoulder_pitch", "r_elbow"}));
    QCOMPARE(samples->times, (std::vector<double>{0.0, 1.5, 3.0}));
    QCOMPARE(samples->positions(1, 1), -0.8);
    const auto model = kid();
    ImportReport report;
    auto clip = clipFromSamples(samples.value(), *model, Eigen::VectorXd::Zero(model->dofCount()), ImportOptions{}, &report);
    QVERIFY(clip);
    QCOMPARE(int(clip->keyframes.size()), 3); // a corner at every point
    QCOMPARE(clip->value(1.5)[model->findDof("r_shoulder_pitch")], -1.0);
    QCOMPARE(clip->value(0.75)[model->findDof("r_elbow")], -0.6);
    QCOMPARE(clip->value(1.5)[model->findDof("l_knee")], 0.0); // not in the file: neutral
    QCOMPARE(int(report.missing.size()), model->dofCount() - 2);
}

void TestImport::genericCsv_data()
{
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("timeColumn");
    QTest::addColumn<double>("rate");
    QTest::addColumn<double>("lastTime");
    QTest::newRow("time column first") << "time,r_elbow,l_elbow\n0,0,0\n0.5,0.2,0.1\n1,0.4,0.2\n" << "" << 0.0 << 1.0;
    QTest::newRow("time column last, spaces, CRLF") << "r_elbow , l_elbow , t\r\n0 , 0 , 0\r\n0.2 , 0.1 , 0.5\r\n0.4 , 0.2 , 1\r\n" << "" << 0.0 << 1.0;
    QTest::newRow("time column named") << "\"stamp\",\"r_elbow\",\"l_elbow\"\n10,0,0\n10.5,0.2,0.1\n11,0.4,0.2\n" << "stamp" << 0.0 << 1.0;
    QTest::newRow("no time column, rate") << "r_elbow,l_elbow\n0,0\n0.2,0.1\n0.4,0.2\n" << "" << 4.0 << 0.5;
}

void TestImport::genericCsv()
{
    QFETCH(QString, text);
    QFETCH(QString, timeColumn);
    QFETCH(double, rate);
    QFETCH(double, lastTime);
    TrajectoryReadOptions options;
    options.timeColumn = timeColumn.toStdString();
    options.rate = rate;
    auto samples = parseJointSamples(text.toStdString(), TrajectoryFormat::GenericCsv, "generic.csv", options);
    QVERIFY2(samples, samples ? "" : samples.error().message().c_str());
    QVERIFY(samples->format == TrajectoryFormat::GenericCsv);
    QCOMPARE(samples->jointNames, (std::vector<std::string>{"r_elbow", "l_elbow"}));
    QCOMPARE(samples->times.back(), lastTime);
    QCOMPARE(samples->positions(0, 2), 0.4);
    // a straight line in both joints: two keys
    const auto model = kid();
    auto clip = clipFromSamples(samples.value(), *model, Eigen::VectorXd::Zero(model->dofCount()), ImportOptions{});
    QVERIFY(clip);
    QCOMPARE(int(clip->keyframes.size()), 2);
}

void TestImport::renamesAndUnknownJoints()
{
    const std::string text = "time,RElbow,mystery\n0,0,1\n1,0.5,2\n";
    auto samples = parseJointSamples(text, TrajectoryFormat::GenericCsv, "other.csv");
    QVERIFY(samples);
    const auto model = kid();
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model->dofCount());
    auto none = clipFromSamples(samples.value(), *model, zero, ImportOptions{});
    QVERIFY(!none);
    QVERIFY2(QString::fromStdString(none.error().reason).contains("--rename"), none.error().reason.c_str());
    ImportOptions options;
    options.renames["RElbow"] = "r_elbow";
    ImportReport report;
    auto clip = clipFromSamples(samples.value(), *model, zero, options, &report);
    QVERIFY(clip);
    QCOMPARE(clip->keyframes.back().q[model->findDof("r_elbow")], 0.5);
    QCOMPARE(report.ignored, std::vector<std::string>{"mystery"});
    QVERIFY(report.outOfLimits.empty() || report.outOfLimits == std::vector<std::string>{"r_elbow"});
}

void TestImport::simplificationKeepsTolerance()
{
    // three noisy joints with different tolerances: the linear keys stay within each one's
    std::mt19937 random(7);
    std::normal_distribution<double> noise(0.0, 0.002);
    const int n = 500;
    std::vector<double> times(n);
    Eigen::MatrixXd values(3, n);
    for (int i = 0; i < n; ++i) {
        times[i] = i * 0.01 + (i % 3) * 1e-4; // uneven spacing
        values(0, i) = std::sin(times[i] * 3.0) + noise(random);
        values(1, i) = 0.3 * std::cos(times[i] * 7.0);
        values(2, i) = i < n / 2 ? 0.0 : 0.1; // a step
    }
    const Eigen::Vector3d tolerance(0.01, 0.001, 0.0005);
    const std::vector<int> kept = simplifyCurve(times, values, tolerance);
    QCOMPARE(kept.front(), 0);
    QCOMPARE(kept.back(), n - 1);
    QVERIFY(kept.size() < std::size_t(n) / 2);
    for (std::size_t k = 0; k + 1 < kept.size(); ++k)
        for (int i = kept[k]; i <= kept[k + 1]; ++i) {
            const double u = (times[i] - times[kept[k]]) / (times[kept[k + 1]] - times[kept[k]]);
            for (int r = 0; r < 3; ++r) {
                const double line = values(r, kept[k]) + u * (values(r, kept[k + 1]) - values(r, kept[k]));
                QVERIFY(std::abs(line - values(r, i)) <= tolerance[r]);
            }
        }
}

void TestImport::straightLineIsTwoKeys()
{
    std::vector<double> times;
    Eigen::MatrixXd values(1, 101);
    for (int i = 0; i <= 100; ++i) {
        times.push_back(i * 0.01);
        values(0, i) = i < 50 ? 0.02 * i : 1.0 - 0.02 * (i - 50); // a tent: the peak is the only inner key
    }
    QCOMPARE(simplifyCurve(times, values, Eigen::VectorXd::Constant(1, 1e-6)), (std::vector<int>{0, 50, 100}));
}

void TestImport::badInputIsAnError_data()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("mention");
    QTest::newRow("csv empty") << "a.csv" << "" << "a.csv: line 1: empty file";
    QTest::newRow("csv no time") << "a.csv" << "r_elbow\n0\n1\n" << "a.csv: line 1: no time column";
    QTest::newRow("csv short row") << "a.csv" << "time,r_elbow\n0,1\n1\n" << "a.csv: line 3: expected 2 values, found 1";
    QTest::newRow("csv nan") << "a.csv" << "time,r_elbow\n0,nan\n1,1\n" << "a.csv: line 2, column 2: 'nan' is not a finite number";
    QTest::newRow("csv time back") << "a.csv" << "time,r_elbow\n0,1\n0,2\n" << "a.csv: line 3, column 1: times must increase";
    QTest::newRow("csv one row") << "a.csv" << "time,r_elbow\n0,1\n" << "at least two samples";
    QTest::newRow("csv twice") << "a.csv" << "time,r_elbow,r_elbow\n0,1,1\n1,1,1\n" << "line 1, column 3: joint 'r_elbow' appears twice";
    QTest::newRow("yaml syntax") << "a.yaml" << "joint_names: [a, b\npoints: []\n" << "a.yaml: line";
    QTest::newRow("yaml no trajectory") << "a.yaml" << "hello: world\n" << "no JointTrajectory here";
    QTest::newRow("yaml short point") << "a.yaml"
                                      << "joint_names: [a, b]\npoints:\n  - positions: [1]\n    time_from_start: {sec: 0, nanosec: 0}\n"
                                      << "a.yaml: line 3, column 5, point 0: expected 2 positions, found 1";
    QTest::newRow("yaml text position") << "a.yaml" << "joint_names: [a]\npoints:\n  - positions: [x]\n    time_from_start: 0\n"
                                        << "a.yaml: line";
    QTest::newRow("yaml time back") << "a.yaml"
                                    << "joint_names: [a]\npoints:\n  - {positions: [1], time_from_start: 1}\n  - {positions: [1], time_from_start: 1}\n"
                                    << "point 1: time_from_start must increase";
    QTest::newRow("json not json") << "a.json" << "{\"format\": " << "a.json: byte";
    QTest::newRow("json wrong format") << "a.json" << "{\"format\": \"other\"}" << "a.json: /format: not a Marionette trajectory";
    QTest::newRow("json short frame") << "a.json"
                                      << "{\"format\": \"marionette-trajectory\", \"joint_names\": [\"a\", \"b\"], \"frames\": [{\"t\": 0, \"q\": [1]}]}"
                                      << "a.json: /frames/0/q: expected 2 values, found 1";
}

void TestImport::badInputIsAnError()
{
    QFETCH(QString, file);
    QFETCH(QString, text);
    QFETCH(QString, mention);
    const TrajectoryFormat format = file.endsWith(".csv") ? TrajectoryFormat::GenericCsv
                                    : file.endsWith(".yaml") ? TrajectoryFormat::Ros2Yaml
                                                              : TrajectoryFormat::MarionetteJson;
    auto samples = parseJointSamples(text.toStdString(), format, file.toStdString());
    QVERIFY(!samples);
    const QString message = QString::fromStdString(samples.error().message());
    QVERIFY2(message.startsWith(file + ": "), qPrintable(message));
    QVERIFY2(message.contains(mention), qPrintable(message));
}

QTEST_GUILESS_MAIN(TestImport)
#include "test_import.moc"
