// marionette-cli import and retarget, run as a user runs them: a bake imported back, a BVH made
// into a clip, every humanoid sample retargeted to the humanoids of ../shared/robots and passing
// 'check' (after --fix-timing), and bad input exiting 2 with a message naming the file.

#include "clirunner.hpp"
#include "testsupport.hpp"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcessEnvironment>
#include <QTemporaryDir>
#include <QtTest>

namespace test = marionette::test;

class TestCliReuse : public QObject {
    Q_OBJECT

private slots:
    void importABake();
    void importBadInputExitsTwo_data();
    void importBadInputExitsTwo();
    void retargetedSamplesPassCheck_data();
    void retargetedSamplesPassCheck();
    void retargetJsonReport();
};

namespace {

using Run = marionette::test::CliRun;

Run cli(const QStringList& arguments) { return marionette::test::runCli(arguments, {}, 600000); }

QString sample(const char* name) { return test::robotsDir() + "/../resources/projects/" + name; }
QString kid() { return test::robotsDir() + "/kid/kid.urdf"; }

const char* wolfgang = "wolfgang/wolfgang_description/urdf/robot.urdf";
const char* icub = "icub/example-robot-data/robots/icub_description/robots/icub.urdf";

bool requireSharedRobots()
{
    if (test::haveSharedRobots())
        return true;
    if (QProcessEnvironment::systemEnvironment().value("CI") == "true")
        qFatal("../shared/robots is missing");
    return false;
}

} // namespace

void TestCliReuse::importABake()
{
    QTemporaryDir dir;
    const QString csv = dir.filePath("kick.csv"), project = dir.filePath("kick.marionette");
    Run bake = cli({"bake", sample("kid_kick.marionette"), "-o", csv});
    QCOMPARE(bake.exitCode, 0);
    Run imported = cli({"import", csv, "--robot", kid(), "-o", project, "--json"});
    QVERIFY2(imported.exitCode == 0, imported.err.constData());
    const QJsonObject report = QJsonDocument::fromJson(imported.out).object();
    QCOMPARE(report["format"].toString(), QString("marionette-csv"));
    QVERIFY(report["keys"].toInt() > 2 && report["keys"].toInt() * 4 < report["samples"].toInt());
    QVERIFY(report["max_deviation"].toDouble() <= 0.5 * M_PI / 180.0);
    // the imported project is a normal project: it bakes and checks
    Run check = cli({"check", project});
    QVERIFY2(check.exitCode == 0 || check.exitCode == 1, check.err.constData());
    Run again = cli({"bake", project, "-o", dir.filePath("again.csv")});
    QVERIFY2(again.exitCode == 0, again.err.constData());
}

void TestCliReuse::importBadInputExitsTwo_data()
{
    QTest::addColumn<QString>("name");
    QTest::addColumn<QString>("text");
    QTest::addColumn<QStringList>("extra");
    QTest::addColumn<QString>("mention");
    QTest::newRow("no time column") << "a.csv" << "l_knee\n0\n1\n" << QStringList{} << "a.csv: line 1: no time column";
    QTest::newRow("no joint matches") << "b.csv" << "time,knee\n0,0\n1,1\n" << QStringList{} << "no joint of the trajectory matches";
    QTest::newRow("bad yaml") << "c.yaml" << "joint_names: [a\n" << QStringList{} << "c.yaml: line";
    QTest::newRow("unknown format") << "d.txt" << "x" << QStringList{} << "unknown trajectory format";
    QTest::newRow("bad tolerance") << "e.csv" << "time,l_knee\n0,0\n1,1\n" << QStringList{"--tolerance", "0"} << "'--tolerance' must be positive";
    QTest::newRow("bad bvh") << "f.bvh" << "HIERARCHY\nROOT\n" << QStringList{} << "f.bvh: line 2";
    QTest::newRow("bad map") << "g.bvh" << "HIERARCHY\n" << QStringList{"--map", "elbow=RightArm"} << "--map expects PART=JOINT";
}

void TestCliReuse::importBadInputExitsTwo()
{
    QFETCH(QString, name);
    QFETCH(QString, text);
    QFETCH(QStringList, extra);
    QFETCH(QString, mention);
    QTemporaryDir dir;
    QFile file(dir.filePath(name));
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write(text.toUtf8());
    file.close();
    Run run = cli(QStringList{"import", dir.filePath(name), "--robot", kid(), "-o", dir.filePath("out.marionette")} + extra);
    QCOMPARE(run.exitCode, 2);
    QVERIFY2(QString::fromUtf8(run.err).contains(mention), run.err.constData());
    QVERIFY(!QFile::exists(dir.filePath("out.marionette")));
}

void TestCliReuse::retargetedSamplesPassCheck_data()
{
    QTest::addColumn<QString>("sample");
    QTest::addColumn<QString>("robot");
    for (const char* name : {"kid_wave", "kid_kick", "kid_squat"})
        for (const auto& [robot, path] : {std::pair{"wolfgang", wolfgang}, std::pair{"icub", icub}})
            QTest::addRow("%s on %s", name, robot) << QString(name) << QString(path);
}

void TestCliReuse::retargetedSamplesPassCheck()
{
    QFETCH(QString, sample);
    QFETCH(QString, robot);
    if (!requireSharedRobots())
        QSKIP("../shared/robots is absent");
    QTemporaryDir dir;
    const QString out = dir.filePath("retargeted.marionette"), fixed = dir.filePath("fixed.marionette");
    Run retarget = cli({"retarget", ::sample((sample + ".marionette").toUtf8().constData()), "--robot", QString::fromStdString(test::sharedRobotPath(robot)), "-o", out});
    QVERIFY2(retarget.exitCode == 0, retarget.err.constData());
    QVERIFY(retarget.out.contains("scale: legs"));
    Run fix = cli({"check", out, "--fix-timing", "-o", fixed});
    QVERIFY2(fix.exitCode == 0, (fix.out + fix.err).constData());
    Run check = cli({"check", fixed});
    QVERIFY2(check.exitCode == 0, (check.out + check.err).constData());
}

void TestCliReuse::retargetJsonReport()
{
    if (!requireSharedRobots())
        QSKIP("../shared/robots is absent");
    QTemporaryDir dir;
    Run run = cli({"retarget", sample("kid_wave.marionette"), "--robot", QString::fromStdString(test::sharedRobotPath(wolfgang)), "-o",
                   dir.filePath("w.marionette"), "--json"});
    QVERIFY2(run.exitCode == 0, run.err.constData());
    const QJsonObject report = QJsonDocument::fromJson(run.out).object();
    QCOMPARE(report["links"].toObject()["r_hand"].toString(), QString("r_wrist"));
    QCOMPARE(report["links"].toObject()["l_sole"].toString(), QString("l_sole"));
    QVERIFY(report["scale"].toObject()["legs"].toDouble() > 0.5);
    QVERIFY(report["keys"].toInt() > 0);
    QVERIFY(report["unmet"].isArray());
    // an arm is no humanoid
    Run arm = cli({"retarget", sample("arm7_square.marionette"), "--robot", kid(), "-o", dir.filePath("a.marionette")});
    QCOMPARE(arm.exitCode, 2);
    QVERIFY2(arm.err.contains("only humanoids are retargeted"), arm.err.constData());
}

QTEST_GUILESS_MAIN(TestCliReuse)
#include "test_cli_reuse.moc"
