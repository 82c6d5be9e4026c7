// marionette-cli setup and new, run as a user runs them; and the stack `setup` prints, solved by
// `marionette-cli solve` with each hand (or the trunk) moved 5 cm, keeps every foot where it was
// and the centre of mass inside the support polygon. Also `info`'s warnings.

#include "clirunner.hpp"
#include "requireshared.hpp"
#include "standingcheck.hpp"
#include "testsupport.hpp"

#include <marionette/kinematics.hpp>
#include <marionette/project.hpp>
#include <marionette/setup.hpp>
#include <marionette/urdf.hpp>

#include <nlohmann/json.hpp>

#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

namespace test = marionette::test;
using namespace marionette;
using nlohmann::json;

class TestCliSetup : public QObject {
    Q_OBJECT

private slots:
    void jsonShape();
    void textNamesTheRoles();
    void stackFileIsSolvable();
    void handDragKeepsFeet_data();
    void handDragKeepsFeet();
    void newWritesAProjectWithTheSetup();
    void badInput_data();
    void badInput();
    void infoListsWarnings();
};

namespace {

using Run = test::CliRun;

Run cli(const QStringList& arguments) { return test::runCli(arguments); }

json parse(const QByteArray& text)
{
    const json value = json::parse(text.toStdString(), nullptr, false);
    if (value.is_discarded())
        qFatal("not JSON: %s", text.left(400).constData());
    return value;
}

QString robotFile(const QString& path, bool shared)
{
    if (shared)
        return QString::fromStdString(test::sharedRobotPath(path));
    if (path.startsWith("tests:"))
        return QString::fromStdString(test::testDataPath(path.mid(6).toUtf8().constData()));
    return test::robotsDir() + "/" + path;
}

Eigen::Isometry3d poseOf(const json& anchor)
{
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    const auto& o = anchor["orientation"];
    pose.linear() = Eigen::Quaterniond(o["w"].get<double>(), o["x"].get<double>(), o["y"].get<double>(), o["z"].get<double>()).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(anchor["position"][0].get<double>(), anchor["position"][1].get<double>(), anchor["position"][2].get<double>());
    return pose;
}

void writeJson(const QString& path, const json& value)
{
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write(QByteArray::fromStdString(value.dump(2)));
}

} // namespace

void TestCliSetup::jsonShape()
{
    const Run run = cli({"setup", test::robotsDir() + "/kid/kid.urdf", "--json"});
    QCOMPARE(run.exitCode, 0);
    const json out = parse(run.out);
    QCOMPARE(out["kind"], "humanoid");
    const json& roles = out["roles"];
    QCOMPARE(roles["left_foot"], "l_sole");
    QCOMPARE(roles["right_foot"], "r_sole");
    QCOMPARE(roles["left_hand"], "l_hand");
    QCOMPARE(roles["right_hand"], "r_hand");
    QCOMPARE(roles["head"], "head");
    QCOMPARE(roles["trunk"], "torso");
    QCOMPARE(roles["feet"], json::array({"l_sole", "r_sole"}));
    QCOMPARE(roles["tools"], json::array({"l_hand", "r_hand"}));
    QVERIFY(out["support"].is_array() && out["support"].size() >= 4); // two box soles: a quadrilateral or more
    QVERIFY(out["stack"]["tasks"].is_array());
    QVERIFY(out["warnings"].is_array() && out["warnings"].empty());
    // an arm has no feet, hands or head: those keys are absent
    const Run arm = cli({"setup", test::robotsDir() + "/arm6/arm6.urdf", "--json"});
    QCOMPARE(arm.exitCode, 0);
    const json armOut = parse(arm.out);
    QCOMPARE(armOut["kind"], "arm");
    for (const char* key : {"left_foot", "right_foot", "left_hand", "right_hand", "head", "trunk", "feet"})
        QVERIFY2(!armOut["roles"].contains(key), key);
    QCOMPARE(armOut["roles"]["tools"], json::array({"tool0"}));
    QVERIFY(armOut["support"].empty());
}

void TestCliSetup::textNamesTheRoles()
{
    const Run run = cli({"setup", robotFile("tests:urdf/setup/dog.urdf", false)});
    QCOMPARE(run.exitCode, 0);
    const QString text = QString::fromUtf8(run.out);
    QVERIFY2(text.contains("): quadruped"), qPrintable(text));
    for (const char* foot : {"FL_foot", "FR_foot", "RL_foot", "RR_foot"})
        QVERIFY2(text.contains(QString("foot        %1").arg(foot)), foot);
    QVERIFY(text.contains("FL_foot, point contact"));
    QVERIFY(text.contains("anchor: FL_foot"));
    QVERIFY(text.contains("support polygon (m, world x/y)"));
    QVERIFY(text.contains("default stack (docs/stack-format.md):"));
}

void TestCliSetup::stackFileIsSolvable()
{
    QTemporaryDir dir;
    const QString stack = dir.filePath("stack.json");
    const QString urdf = test::robotsDir() + "/kid/kid.urdf";
    QCOMPARE(cli({"setup", urdf, "-o", stack}).exitCode, 0);
    const Run solved = cli({"solve", urdf, stack, "--json"});
    QCOMPARE(solved.exitCode, 0);
    const json out = parse(solved.out);
    QVERIFY2(out["status"] != "budget_exhausted", out.dump().c_str());
    // every task holds at once (the centre of mass moved over the middle of the feet), but the rest
    // pose, which the balance moved the robot away from
    for (const auto& task : out["tasks"])
        if (task["id"] != "rest")
            QVERIFY2(task["residual"].get<double>() < 1e-6, task.dump().c_str());
}

void TestCliSetup::handDragKeepsFeet_data()
{
    QTest::addColumn<QString>("path");
    QTest::addColumn<bool>("shared");
    QTest::newRow("kid") << "kid/kid.urdf" << false;
    QTest::newRow("biped (hand-written)") << "tests:urdf/setup/biped.urdf" << false;
    QTest::newRow("dog (hand-written)") << "tests:urdf/setup/dog.urdf" << false;
    QTest::newRow("wolfgang") << "wolfgang/wolfgang_description/urdf/robot.urdf" << true;
    QTest::newRow("icub") << "icub/example-robot-data/robots/icub_description/robots/icub.urdf" << true;
    QTest::newRow("solo12") << "solo12/example-robot-data/robots/solo_description/robots/solo12.urdf" << true;
}

void TestCliSetup::handDragKeepsFeet()
{
    QFETCH(QString, path);
    QFETCH(bool, shared);
    if (shared)
        MARIONETTE_REQUIRE_SHARED_ROBOTS();
    const QString urdf = robotFile(path, shared);
    const Run setupRun = cli({"setup", urdf, "--json"});
    QCOMPARE(setupRun.exitCode, 0);
    const json setup = parse(setupRun.out);
    const auto loaded = loadUrdfFile(urdf.toStdString());
    QVERIFY(loaded.ok());
    const Model& model = *loaded->model;
    const Eigen::Isometry3d anchorInWorld = poseOf(setup["anchor"]);
    const int anchor = model.findLink(setup["anchor"]["link"].get<std::string>());
    std::vector<Eigen::Vector2d> support;
    for (const auto& p : setup["support"])
        support.emplace_back(p[0].get<double>(), p[1].get<double>());
    // the feet as `setup` prints them: the sole frame, the sole point in it and whether it is flat
    std::vector<Foot> feet;
    for (const auto& contact : setup["roles"]["contacts"]) {
        Foot foot;
        foot.link = model.findLink(contact["link"].get<std::string>());
        QVERIFY(foot.link >= 0);
        foot.soleInLink = Eigen::Vector3d(contact["sole"][0].get<double>(), contact["sole"][1].get<double>(), contact["sole"][2].get<double>());
        foot.flat = contact["flat"].get<bool>();
        feet.push_back(foot);
    }
    QVERIFY(!feet.empty());

    // the feet (sole frames) in the world before any drag, at the rest pose the stack starts from
    auto placeFeet = [&](const json& configuration) {
        Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dofCount());
        for (auto it = configuration.begin(); it != configuration.end(); ++it)
            if (const int dof = model.findDof(it.key()); dof >= 0)
                q[dof] = it.value().get<double>();
        KinematicsData data(model);
        forwardKinematics(model, data, q);
        placeInWorld(model, data, Anchor{anchor, anchorInWorld});
        return data;
    };
    QTemporaryDir dir;
    const QString restFile = dir.filePath("rest.json");
    writeJson(restFile, setup["stack"]);
    const Run restRun = cli({"solve", urdf, restFile, "--json"});
    // the feet and the balance hold at once; a hand may stay a little off its target where the
    // lean over the middle of the soles asks more than straight arms give (iCub: 0.6 mm, exit 1)
    QVERIFY2(restRun.exitCode == 0 || restRun.exitCode == 1, restRun.err.constData());
    const json rest = parse(restRun.out);
    for (const auto& task : rest["tasks"])
        if (task["level"] == 1 || task["id"] == "balance")
            QVERIFY2(task["residual"].get<double>() < 1e-6, task.dump().c_str());
    const KinematicsData before = placeFeet(rest["configuration"]);

    std::vector<std::string> dragged;
    for (const auto& task : setup["stack"]["tasks"])
        if (task["id"] == "left_hand" || task["id"] == "right_hand")
            dragged.push_back(task["id"]);
    if (dragged.empty())
        dragged.push_back("trunk");
    int solves = 0;
    for (const std::string& id : dragged) {
        for (int axis = 0; axis < 3; ++axis) {
            for (const double step : {0.05, -0.05}) {
                json stack = setup["stack"];
                bool found = false;
                for (auto& task : stack["tasks"]) {
                    if (task["id"] != id)
                        continue;
                    found = true;
                    // the target is in the anchor's frame: 5 cm along a world axis
                    const Eigen::Vector3d delta = anchorInWorld.linear().transpose() * (step * Eigen::Vector3d::Unit(axis));
                    for (int k = 0; k < 3; ++k)
                        task["target"]["position"][k] = task["target"]["position"][k].get<double>() + delta[k];
                }
                QVERIFY2(found, id.c_str());
                const QString file = dir.filePath(QString("stack-%1.json").arg(solves++));
                writeJson(file, stack);
                const Run run = cli({"solve", urdf, file, "--json"});
                QVERIFY2(run.exitCode == 0 || run.exitCode == 1, run.err.constData());
                const json out = parse(run.out);
                const KinematicsData after = placeFeet(out["configuration"]);
                const QString row = QString("%1 %2 %3 cm").arg(QString::fromStdString(id)).arg("xyz"[axis]).arg(step * 100);
                const QString failure = test::standingFailure(model, feet, support, before, after);
                QVERIFY2(failure.isEmpty(), qPrintable(row + ": " + failure));
            }
        }
    }
}

void TestCliSetup::newWritesAProjectWithTheSetup()
{
    QTemporaryDir dir;
    const QString project = dir.filePath("biped.marionette");
    const Run run = cli({"new", robotFile("tests:urdf/setup/biped.urdf", false), "-o", project});
    QCOMPARE(run.exitCode, 0);
    QVERIFY2(run.out.contains("humanoid 'biped', anchor LeftFoot"), run.out.constData());
    const auto loaded = loadProject(project.toStdString());
    QVERIFY2(loaded.ok(), loaded.ok() ? "" : loaded.error().message().c_str());
    QCOMPARE(loaded->project.anchorLink, std::string("LeftFoot"));
    for (const char* id : {"right_foot", "balance", "left_hand", "right_hand", "head", "rest"})
        QVERIFY2(loaded->project.stack.stack.find(id), id);
    const auto roles = projectRoles(*loaded->model, loaded->project);
    QVERIFY(roles.ok());
    QVERIFY(roles->kind == RobotKind::Humanoid);
    // biped.srdf lies beside biped.urdf: its left arm, which ends at the forearm, wins
    QCOMPARE(loaded->model->links[roles->leftHand].name, std::string("LeftForeArm"));
    QCOMPARE(loaded->model->links[roles->rightHand].name, std::string("RightHand"));
    // the anchor foot stands on the ground
    QVERIFY(std::abs(loaded->project.anchorInWorld.translation().z()) < 0.2);
    // no overwrite without --force
    const Run again = cli({"new", robotFile("tests:urdf/setup/biped.urdf", false), "-o", project});
    QCOMPARE(again.exitCode, 2);
    QVERIFY(again.err.contains("already exists (--force overwrites it)"));
    QCOMPARE(cli({"new", robotFile("tests:urdf/setup/biped.urdf", false), "-o", project, "--force"}).exitCode, 0);
}

void TestCliSetup::badInput_data()
{
    QTest::addColumn<QStringList>("arguments");
    QTest::addColumn<QString>("message");
    QTest::newRow("no such robot") << QStringList{"setup", "/nonexistent/robot.urdf"} << "/nonexistent/robot.urdf: no such file";
    QTest::newRow("no such srdf") << QStringList{"setup", test::robotsDir() + "/kid/kid.urdf", "--srdf", "/nonexistent/kid.srdf"}
                                  << "/nonexistent/kid.srdf: no such file";
    QTest::newRow("new without -o") << QStringList{"new", test::robotsDir() + "/kid/kid.urdf"} << "-o PROJECT.marionette is required";
    QTest::newRow("setup without robot") << QStringList{"setup"} << "one URDF file";
}

void TestCliSetup::badInput()
{
    QFETCH(QStringList, arguments);
    QFETCH(QString, message);
    const Run run = cli(arguments);
    QCOMPARE(run.exitCode, 2);
    QVERIFY2(QString::fromUtf8(run.err).contains(message), run.err.constData());
}

void TestCliSetup::infoListsWarnings()
{
    const QString urdf = QString::fromStdString(test::testDataPath("urdf/lenient/fixed_mimic.urdf"));
    const Run run = cli({"info", urdf, "--json"});
    QCOMPARE(run.exitCode, 0);
    const json out = parse(run.out);
    QCOMPARE(out["warnings"].size(), std::size_t(1));
    QVERIFY(out["warnings"][0].get<std::string>().find("its <mimic> of 'finger_left_joint' is ignored") != std::string::npos);
    const Run text = cli({"info", urdf});
    QCOMPARE(text.exitCode, 0);
    QVERIFY(text.out.contains("\nwarnings: 1\n"));
    QVERIFY(text.out.contains("a fixed joint cannot mimic another joint"));
    // a clean robot: an empty array
    const Run clean = cli({"info", test::robotsDir() + "/kid/kid.urdf", "--json"});
    QVERIFY(parse(clean.out)["warnings"].empty());
}

QTEST_GUILESS_MAIN(TestCliSetup)
#include "test_cli_setup.moc"
