// marionette-cli info, run as a user runs it: exit codes, the JSON keys, messages on stderr.

#include "clirunner.hpp"
#include "testsupport.hpp"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QtTest>

namespace test = marionette::test;

class TestCliInfo : public QObject {
    Q_OBJECT

private slots:
    void jsonDescribesTheHumanoid();
    void textListsTheTree();
    void everySharedRobotLoads_data();
    void everySharedRobotLoads();
    void badInputExitsTwo_data();
    void badInputExitsTwo();
    void versionAndHelp();
};

namespace {

using Run = marionette::test::CliRun;

Run cli(const QStringList& arguments) { return marionette::test::runCli(arguments); }

} // namespace

void TestCliInfo::jsonDescribesTheHumanoid()
{
    const Run run = cli({"info", test::robotsDir() + "/kid/kid.urdf", "--json"});
    QCOMPARE(run.exitCode, 0);
    QJsonParseError error;
    const QJsonObject json = QJsonDocument::fromJson(run.out, &error).object();
    QCOMPARE(error.error, QJsonParseError::NoError);
    for (const char* key : {"links", "joints", "dof", "mass", "com", "unresolved_meshes"})
        QVERIFY2(json.contains(key), key);
    QCOMPARE(json["dof"].toInt(), 20);
    QCOMPARE(json["links"].toArray().size(), 26);
    QCOMPARE(json["joints"].toArray().size(), 25);
    QVERIFY(json["mass"].toDouble() > 4.0 && json["mass"].toDouble() < 7.0);
    QCOMPARE(json["com"].toArray().size(), 3);
    QVERIFY(json["unresolved_meshes"].toArray().isEmpty());
    bool sawKnee = false;
    for (const auto& value : json["joints"].toArray()) {
        const QJsonObject joint = value.toObject();
        for (const char* key : {"name", "type", "parent", "child", "axis", "lower", "upper", "velocity", "mimic"})
            QVERIFY2(joint.contains(key), key);
        if (joint["name"].toString() == "l_knee") {
            sawKnee = true;
            QCOMPARE(joint["type"].toString(), QString("revolute"));
            QVERIFY(joint["upper"].toDouble() > joint["lower"].toDouble());
        }
    }
    QVERIFY(sawKnee);
}

void TestCliInfo::textListsTheTree()
{
    const Run run = cli({"info", test::robotsDir() + "/kid/kid.urdf"});
    QCOMPARE(run.exitCode, 0);
    const QString text = QString::fromUtf8(run.out);
    QVERIFY(text.contains("20 degrees of freedom"));
    QVERIFY(text.contains("l_knee [revolute"));
    QVERIFY(text.contains("total mass"));
    QVERIFY(text.contains("unresolved meshes: none"));
}

void TestCliInfo::everySharedRobotLoads_data()
{
    QTest::addColumn<QString>("path");
    QTest::addColumn<int>("dof");
    QTest::newRow("wolfgang") << "wolfgang/wolfgang_description/urdf/robot.urdf" << 20;
    QTest::newRow("icub") << "icub/example-robot-data/robots/icub_description/robots/icub.urdf" << 32;
    QTest::newRow("icub_reduced") << "icub/example-robot-data/robots/icub_description/robots/icub_reduced.urdf" << -1;
    QTest::newRow("ur5") << "ur5/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf" << 6;
    QTest::newRow("ur5_gripper") << "ur5/example-robot-data/robots/ur_description/urdf/ur5_gripper.urdf" << -1;
    QTest::newRow("panda") << "panda/example-robot-data/robots/panda_description/urdf/panda.urdf" << 8;
    QTest::newRow("solo12") << "solo12/example-robot-data/robots/solo_description/robots/solo12.urdf" << 12;
}

void TestCliInfo::everySharedRobotLoads()
{
    MARIONETTE_REQUIRE_SHARED_ROBOTS();
    QFETCH(QString, path);
    QFETCH(int, dof);
    const Run run = cli({"info", test::sharedRobotsDir() + "/" + path, "--json"});
    QCOMPARE(run.exitCode, 0);
    const QJsonObject json = QJsonDocument::fromJson(run.out).object();
    if (dof >= 0)
        QCOMPARE(json["dof"].toInt(), dof);
    QVERIFY(json["dof"].toInt() > 0);
    QVERIFY2(json["unresolved_meshes"].toArray().isEmpty(), run.out.constData());
}

void TestCliInfo::badInputExitsTwo_data()
{
    QTest::addColumn<QStringList>("arguments");
    QTest::addColumn<QString>("mention");
    const QString bad = QStringLiteral(MARIONETTE_TEST_DATA_DIR "/urdf/bad/");
    QTest::newRow("missing file") << QStringList{"info", bad + "nothing_here.urdf"} << "nothing_here.urdf: no such file";
    QTest::newRow("malformed") << QStringList{"info", bad + "not_xml.urdf"} << "not_xml.urdf: line 2: not well-formed XML";
    QTest::newRow("invalid") << QStringList{"info", bad + "missing_link.urdf"} << "child link 'forearm' does not exist";
    QTest::newRow("no file given") << QStringList{"info"} << "expected one URDF file";
    QTest::newRow("unknown option") << QStringList{"info", "--jsn", bad + "cycle.urdf"} << "unknown option '--jsn'";
    QTest::newRow("option without value") << QStringList{"info", bad + "cycle.urdf", "--package-path"} << "needs a value";
    QTest::newRow("unknown command") << QStringList{"inof"} << "unknown command 'inof'";
}

void TestCliInfo::badInputExitsTwo()
{
    QFETCH(QStringList, arguments);
    QFETCH(QString, mention);
    const Run run = cli(arguments);
    QCOMPARE(run.exitCode, 2);
    QVERIFY(run.out.isEmpty());
    QVERIFY2(QString::fromUtf8(run.err).contains(mention), run.err.constData());
}

void TestCliInfo::versionAndHelp()
{
    const Run version = cli({"--version"});
    QCOMPARE(version.exitCode, 0);
    QVERIFY(version.out.startsWith("marionette-cli "));
    const Run help = cli({"info", "--help"});
    QCOMPARE(help.exitCode, 0);
    QVERIFY(help.out.contains("--package-path"));
    QVERIFY(help.out.contains("--json"));
}

QTEST_GUILESS_MAIN(TestCliInfo)
#include "test_cli_info.moc"
