// The project file: save → load → save is byte-identical, unknown fields survive, older versions
// migrate step by step, malformed files fail with the file, the JSON path or line and the reason,
// a changed URDF still loads and reports its joint changes, saves are atomic.

#include "testsupport.hpp"

#include <marionette/atomic_file.hpp>
#include <marionette/project.hpp>
#include <marionette/sha256.hpp>

#include <QtTest>

#include <filesystem>
#include <fstream>

using namespace marionette;
using nlohmann::json;

class TestProject : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }
    void saveLoadSaveIsByteIdentical_data();
    void saveLoadSaveIsByteIdentical();
    void projectReadsWhatWasWritten();
    void unknownFieldsAreKept();
    void migrationStepOneToTwo();
    void migrationStepTwoToThree();
    void olderFileMigrates();
    void malformedFilesAreRejected_data();
    void malformedFilesAreRejected();
    void changedUrdfLoadsAndListsJointChanges();
    void renameMapKeepsTheValues();
    void saveIsAtomicAndRelative();
};

namespace {

QString projectsDir() { return QStringLiteral(MARIONETTE_ROBOTS_DIR "/../resources/projects"); }

std::string samplePath(const char* name)
{
    return std::filesystem::path((projectsDir() + "/" + name).toStdString()).lexically_normal().string();
}

std::string readText(const std::string& path)
{
    auto text = readWholeFile(path);
    if (!text)
        qFatal("%s", text.error().message().c_str());
    return text.value();
}

LoadedProject loadOrDie(const std::string& path, const ProjectLoadOptions& options = {})
{
    auto loaded = loadProject(path, options);
    if (!loaded)
        qFatal("%s", loaded.error().message().c_str());
    return std::move(loaded.value());
}

} // namespace

void TestProject::saveLoadSaveIsByteIdentical_data()
{
    QTest::addColumn<QString>("file");
    for (const char* name : {"kid_wave.marionette", "kid_squat.marionette", "kid_kick.marionette", "arm7_square.marionette"})
        QTest::newRow(name) << name;
}

void TestProject::saveLoadSaveIsByteIdentical()
{
    QFETCH(QString, file);
    const std::string path = samplePath(file.toUtf8().constData());
    const std::string saved = readText(path);
    const LoadedProject loaded = loadOrDie(path);
    QVERIFY(!loaded.robotChanges.changed);
    QVERIFY(loaded.warnings.empty());
    QVERIFY(writeProject(*loaded.model, loaded.project) == saved);
    // and through a real save elsewhere: only the robot path, rewritten for the new folder, differs
    QTemporaryDir dir;
    const std::string copy = (dir.path() + "/copy.marionette").toStdString();
    QVERIFY(!saveProject(copy, *loaded.model, loaded.project));
    const LoadedProject again = loadOrDie(copy);
    QVERIFY(std::filesystem::path(again.project.robot.path).is_relative());
    QCOMPARE(QString::fromStdString(resolveRobotPath(copy, again.project.robot.path)), QString::fromStdString(loaded.model->sourcePath));
    Project back = again.project;
    back.robot.path = loaded.project.robot.path;
    QVERIFY(writeProject(*again.model, back) == saved);
}

void TestProject::projectReadsWhatWasWritten()
{
    const LoadedProject loaded = loadOrDie(samplePath("kid_kick.marionette"));
    const Project& project = loaded.project;
    QCOMPARE(QString::fromStdString(project.anchorLink), QString("r_sole"));
    QCOMPARE(project.contacts.size(), std::size_t(2));
    QCOMPARE(project.clips.size(), std::size_t(1));
    const Clip& clip = project.clips.front();
    QCOMPARE(clip.duration, 10.0);
    QCOMPARE(clip.keyframes.size(), std::size_t(10));
    const Keyframe& kick = *clip.findKeyframe("k5");
    QCOMPARE(kick.time, 3.8);
    QVERIFY(kick.space == InterpolationSpace::Task);
    QVERIFY(kick.interpolation == Interpolation::MinimumJerk);
    QVERIFY(!kick.isActive("pin_l_sole") && kick.isActive("l_foot"));
    QVERIFY(kick.targets.count("l_foot"));
    QCOMPARE(kick.q.size(), loaded.model->dofCount());
    QCOMPARE(QString::fromStdString(project.robot.sha256), QString::fromStdString(sha256OfFile(loaded.model->sourcePath).value()));
    QCOMPARE(project.robot.joints.size(), std::size_t(20));
    QVERIFY(project.editor.contains("camera"));
}

void TestProject::unknownFieldsAreKept()
{
    const std::string path = samplePath("kid_squat.marionette");
    json doc = json::parse(readText(path));
    doc["future_section"] = {{"nested", {1, 2, 3}}};
    doc["robot"]["future_robot_field"] = "x";
    doc["clips"][0]["future_clip_field"] = true;
    doc["clips"][0]["keyframes"][2]["future_key_field"] = {{"a", 1}};
    doc["feasibility"]["future_limit"] = 3.5;
    doc["export"]["future_format"] = "bvh";
    doc["editor"]["dock_layout"] = "AAAA==";
    doc["stack"]["future_stack_field"] = 7;
    auto loaded = readProject(doc.dump(2), path);
    QVERIFY2(loaded, loaded ? "" : loaded.error().message().c_str());
    const json written = json::parse(writeProject(*loaded->model, loaded->project));
    QVERIFY(written == doc);
}

void TestProject::migrationStepOneToTwo()
{
    const json v1 = {{"format", "marionette-project"},
                     {"format_version", 1},
                     {"clips", {{{"id", "a"}, {"fps", 24}, {"keyframes", {{{"time", 0.5}, {"interpolation", "cubic"}}, {{"time", 1.0}, {"interpolation", "step"}}}}}}}};
    auto v2 = migrateProjectStep(v1, 1, "f");
    QVERIFY(v2);
    QCOMPARE(v2.value()["format_version"].get<int>(), 2);
    const json& clip = v2.value()["clips"][0];
    QVERIFY(!clip.contains("fps"));
    QCOMPARE(clip["frame_rate_hz"].get<int>(), 24);
    QCOMPARE(clip["keyframes"][0]["time_s"].get<double>(), 0.5);
    QVERIFY(!clip["keyframes"][0].contains("time"));
    QCOMPARE(QString::fromStdString(clip["keyframes"][0]["interpolation"]), QString("smooth"));
    QCOMPARE(QString::fromStdString(clip["keyframes"][1]["interpolation"]), QString("step"));
}

void TestProject::migrationStepTwoToThree()
{
    const json v2 = {{"format", "marionette-project"},
                     {"format_version", 2},
                     {"camera", {{"distance_m", 2}}},
                     {"selection", {"hand"}},
                     {"clips", {{{"id", "a"}, {"length", 3.0}}}}};
    auto v3 = migrateProjectStep(v2, 2, "f");
    QVERIFY(v3);
    QCOMPARE(v3.value()["format_version"].get<int>(), 3);
    QVERIFY(!v3.value().contains("camera") && !v3.value().contains("selection"));
    QCOMPARE(v3.value()["editor"]["camera"]["distance_m"].get<int>(), 2);
    QCOMPARE(QString::fromStdString(v3.value()["editor"]["selection"][0]), QString("hand"));
    QCOMPARE(v3.value()["clips"][0]["duration_s"].get<double>(), 3.0);
    QVERIFY(!migrateProjectStep(v2, 3, "f")); // no step from the current version
}

void TestProject::olderFileMigrates()
{
    const LoadedProject old = loadOrDie(test::testDataPath("projects/kid_squat_v1.marionette"));
    LoadedProject current = loadOrDie(samplePath("kid_squat.marionette"));
    current.project.clips[0].keyframes[1].interpolation = Interpolation::Smooth; // "cubic" in version 1
    current.project.robot.path = old.project.robot.path;
    current.project.generator = old.project.generator;
    current.project.collision = old.project.collision; // version 1 had no collision settings
    QVERIFY(writeProject(*old.model, old.project) == writeProject(*current.model, current.project));
    QCOMPARE(json::parse(writeProject(*old.model, old.project))["format_version"].get<int>(), projectFormatVersion);
}

void TestProject::malformedFilesAreRejected_data()
{
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("where");
    QTest::addColumn<QString>("reason");
    const std::string good = readText(samplePath("kid_squat.marionette"));
    auto edit = [&](auto change) {
        json doc = json::parse(good);
        change(doc);
        return QString::fromStdString(doc.dump(2));
    };
    QTest::newRow("truncated") << QString::fromStdString(good.substr(0, good.size() / 2)) << "line " << "not valid JSON"; // wherever the cut falls
    QTest::newRow("empty") << "" << "line 1, column 1" << "not valid JSON";
    QTest::newRow("not an object") << "[1, 2]" << "" << "expected a JSON object";
    QTest::newRow("not a project") << edit([](json& d) { d["format"] = "something-else"; }) << "format" << "not a Marionette project";
    QTest::newRow("unknown version") << edit([](json& d) { d["format_version"] = 99; }) << "format_version" << "version 99 is newer";
    QTest::newRow("version of the wrong type") << edit([](json& d) { d["format_version"] = "3"; }) << "format_version" << "expected a whole number";
    QTest::newRow("missing robot") << edit([](json& d) { d.erase("robot"); }) << "robot" << "missing";
    QTest::newRow("robot file absent") << edit([](json& d) { d["robot"]["urdf"] = "../nowhere/robot.urdf"; }) << "robot.urdf" << "does not exist";
    QTest::newRow("time of the wrong type") << edit([](json& d) { d["clips"][0]["keyframes"][1]["time_s"] = "soon"; })
                                            << "clips[0].keyframes[1].time_s" << "expected a number, found a string";
    QTest::newRow("joints of the wrong type") << edit([](json& d) { d["clips"][0]["keyframes"][0]["joints"] = {1, 2}; })
                                              << "clips[0].keyframes[0].joints" << "expected an object, found an array";
    QTest::newRow("unknown interpolation") << edit([](json& d) { d["clips"][0]["keyframes"][0]["interpolation"] = "bouncy"; })
                                           << "clips[0].keyframes[0].interpolation" << "unknown interpolation 'bouncy'";
    {
        std::string text = edit([](json& d) { d["clips"][0]["keyframes"][0]["targets"]["com"]["position_m"][0] = 12345.5; }).toStdString();
        text.replace(text.find("12345.5"), 7, "NaN");
        QTest::newRow("NaN target") << QString::fromStdString(text) << "line " << "not valid JSON";
    }
    {
        std::string text = edit([](json& d) { d["clips"][0]["keyframes"][0]["targets"]["com"]["position_m"][0] = 12345.5; }).toStdString();
        text.replace(text.find("12345.5"), 7, "1e999");
        QTest::newRow("infinite target") << QString::fromStdString(text) << "line " << "the number 1e999 is out of the range of a double";
    }
    QTest::newRow("non-unit orientation") << edit([](json& d) { d["anchor"]["orientation_wxyz"] = {0.0, 0.0, 0.0, 0.0}; }) << "anchor.orientation_wxyz"
                                          << "not a unit quaternion";
    QTest::newRow("target of an unknown task") << edit([](json& d) { d["clips"][0]["keyframes"][0]["targets"]["nobody"] = json::object(); })
                                               << "clips[0].keyframes[0].targets.nobody" << "no task has the id 'nobody'";
    QTest::newRow("duplicate keyframe ids") << edit([](json& d) { d["clips"][0]["keyframes"][1]["id"] = "k1"; }) << "clips[0].keyframes[1].id"
                                            << "duplicate keyframe id 'k1'";
    QTest::newRow("duplicate clip ids") << edit([](json& d) { d["clips"].push_back(d["clips"][0]); }) << "clips[1].id" << "duplicate clip id 'squat'";
    QTest::newRow("duplicate task ids") << edit([](json& d) { d["stack"]["tasks"][1]["id"] = d["stack"]["tasks"][0]["id"]; }) << "stack.tasks[1]"
                                        << "'pin_r_sole'";
    QTest::newRow("keyframe outside the clip") << edit([](json& d) { d["clips"][0]["keyframes"][4]["time_s"] = 60.0; })
                                               << "clips[0].keyframes[4].time_s" << "outside the clip";
    QTest::newRow("unknown anchor") << edit([](json& d) { d["anchor"]["link"] = "tail"; }) << "anchor.link" << "no link 'tail'";
    QTest::newRow("negative speed") << edit([](json& d) { d["clips"][0]["speed"] = -1; }) << "clips[0].speed" << "greater than zero";
}

void TestProject::malformedFilesAreRejected()
{
    QFETCH(QString, text);
    QFETCH(QString, where);
    QFETCH(QString, reason);
    const std::string path = samplePath("broken.marionette");
    auto loaded = readProject(text.toStdString(), path);
    QVERIFY(!loaded);
    const Error& error = loaded.error();
    QCOMPARE(QString::fromStdString(error.file), QString::fromStdString(path));
    QVERIFY2(QString::fromStdString(error.where).startsWith(where), error.message().c_str());
    QVERIFY2(QString::fromStdString(error.reason).contains(reason), error.message().c_str());
}

namespace {

// the humanoid with l_knee renamed, and the squat project next to it
struct RenamedRobot {
    QTemporaryDir dir;
    std::string project;
    RenamedRobot()
    {
        std::string urdf = readText(test::robotPath("kid/kid.urdf"));
        const std::string from = "joint name=\"l_knee\"";
        urdf.replace(urdf.find(from), from.size(), "joint name=\"l_knee_joint\"");
        std::ofstream(dir.path().toStdString() + "/kid.urdf") << urdf;
        json doc = json::parse(readText(samplePath("kid_squat.marionette")));
        doc["robot"]["urdf"] = "kid.urdf";
        project = dir.path().toStdString() + "/squat.marionette";
        std::ofstream(project) << doc.dump(2);
    }
};

} // namespace

void TestProject::changedUrdfLoadsAndListsJointChanges()
{
    RenamedRobot robot;
    auto loaded = loadProject(robot.project);
    QVERIFY2(loaded, loaded ? "" : loaded.error().message().c_str());
    const RobotChanges& changes = loaded->robotChanges;
    QVERIFY(changes.changed);
    QCOMPARE(changes.added, std::vector<std::string>{"l_knee_joint"});
    QCOMPARE(changes.removed, std::vector<std::string>{"l_knee"});
    QCOMPARE(changes.likelyRenames.size(), std::size_t(1));
    QCOMPARE(QString::fromStdString(changes.likelyRenames[0].second), QString("l_knee_joint"));
    QVERIFY(QString::fromStdString(changes.summary()).contains("probably renamed"));
    QVERIFY(!loaded->warnings.empty());
    // without a rename map the knee's values are gone: the new joint takes its neutral value
    const int knee = loaded->model->findDof("l_knee_joint");
    QCOMPARE(loaded->project.clips[0].keyframes[1].q[knee], 0.0);
    // the project now belongs to the new URDF
    QCOMPARE(QString::fromStdString(loaded->project.robot.sha256), QString::fromStdString(sha256OfFile(robot.dir.path().toStdString() + "/kid.urdf").value()));
}

void TestProject::renameMapKeepsTheValues()
{
    RenamedRobot robot;
    ProjectLoadOptions options;
    options.jointRenames["l_knee"] = "l_knee_joint";
    auto loaded = loadProject(robot.project, options);
    QVERIFY2(loaded, loaded ? "" : loaded.error().message().c_str());
    QCOMPARE(loaded->robotChanges.renamed.size(), std::size_t(1));
    QVERIFY(loaded->robotChanges.added.empty());
    QVERIFY(loaded->robotChanges.removed.empty());
    const int knee = loaded->model->findDof("l_knee_joint");
    QCOMPARE(loaded->project.clips[0].keyframes[1].q[knee], 1.6); // the squat's deep knee
    const Task* posture = loaded->project.stack.stack.find("posture");
    QCOMPARE(posture->restPose[knee], 0.4); // renamed inside the stack too
}

void TestProject::saveIsAtomicAndRelative()
{
    const LoadedProject loaded = loadOrDie(samplePath("arm7_square.marionette"));
    QTemporaryDir dir;
    const std::string path = dir.path().toStdString() + "/square.marionette";
    QVERIFY(!saveProject(path, *loaded.model, loaded.project));
    const std::string first = readText(path);
    Project changed = loaded.project;
    changed.clips[0].name = "renamed";
    QVERIFY(!saveProject(path, *loaded.model, changed));
    QVERIFY(readText(path) != first);
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden).size(), 1); // no temporary left behind
    // a failed save keeps the previous file
    std::filesystem::create_directory(dir.path().toStdString() + "/taken.marionette");
    std::ofstream(dir.path().toStdString() + "/taken.marionette/x") << "x";
    QVERIFY(saveProject(dir.path().toStdString() + "/taken.marionette", *loaded.model, changed));
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden).size(), 1);
    // the robot path is relative to wherever the project went
    const LoadedProject again = loadOrDie(path);
    QVERIFY(std::filesystem::path(again.project.robot.path).is_relative());
    QCOMPARE(QString::fromStdString(again.project.clips[0].name), QString("renamed"));
}

QTEST_GUILESS_MAIN(TestProject)
#include "test_project.moc"
