// marionette-cli solve, run as a user runs it: the configuration and report, exit codes, and
// messages that name the file and the place.

#include "clirunner.hpp"
#include "testsupport.hpp"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

namespace test = marionette::test;

class TestCliSolve : public QObject {
    Q_OBJECT

private slots:
    void crouchJson();
    void loopFollowsTheDrivenJoint();
    void textReport();
    void warmStartFromPose();
    void fromTheStretchedZeroPose();
    void badInputExitsTwo_data();
    void badInputExitsTwo();
};

namespace {

using Run = marionette::test::CliRun;

Run cli(const QStringList& arguments) { return marionette::test::runCli(arguments); }

QString robot(const char* relative) { return test::robotsDir() + "/" + relative; }
QString stack(const char* name) { return QStringLiteral(MARIONETTE_TEST_DATA_DIR "/stacks/") + name; }

QJsonObject parse(const QByteArray& text)
{
    QJsonParseError error;
    const QJsonObject json = QJsonDocument::fromJson(text, &error).object();
    if (error.error != QJsonParseError::NoError)
        qWarning("not JSON: %s", text.constData());
    return json;
}

} // namespace

void TestCliSolve::crouchJson()
{
    const Run run = cli({"solve", robot("kid/kid.urdf"), stack("kid_crouch.json"), "--json"});
    QCOMPARE(run.exitCode, 0);
    const QJsonObject json = parse(run.out);
    QVERIFY(json["status"].toString() == "closest_reachable" || json["status"].toString() == "limited_by_joint_limits");
    const QJsonObject configuration = json["configuration"].toObject();
    QCOMPARE(configuration.size(), 20);
    QVERIFY(configuration["l_knee"].toDouble() > 0.1); // the legs bend to bring the hands down
    QCOMPARE(configuration["head_pitch"].toDouble(), 0.0); // locked
    QVERIFY(std::abs(configuration["head_yaw"].toDouble()) <= 0.5);
    const QJsonArray tasks = json["tasks"].toArray();
    QCOMPARE(tasks.size(), 5);
    for (const auto& task : tasks)
        if (task.toObject()["level"].toInt() < 4)
            QVERIFY2(task.toObject()["residual"].toDouble() < 1e-6, qPrintable(task.toObject()["id"].toString()));
    const QJsonArray levels = json["levels"].toArray();
    QCOMPARE(levels.size(), 4);
    QCOMPARE(levels[0].toObject()["rows"].toInt(), 6);
    QCOMPARE(levels[0].toObject()["rank"].toInt(), 6);
}

void TestCliSolve::loopFollowsTheDrivenJoint()
{
    const Run run = cli({"solve", robot("rhomboid/rhomboid.urdf"), stack("rhomboid_drive.json"), "--json"});
    QCOMPARE(run.exitCode, 0);
    const QJsonObject json = parse(run.out);
    QCOMPARE(json["status"].toString(), QString("converged"));
    const QJsonObject q = json["configuration"].toObject();
    QVERIFY(std::abs(q["joint1"].toDouble() - 0.4) < 1e-6);
    QVERIFY(std::abs(q["joint2"].toDouble() + 0.4) < 1e-6);
    QVERIFY(std::abs(q["joint3"].toDouble() - 0.4) < 1e-6);
    QVERIFY(std::abs(q["joint4"].toDouble() + 0.4) < 1e-6);
    const QJsonObject loop = json["tasks"].toArray()[0].toObject();
    QCOMPARE(loop["id"].toString(), QString("loop:rhombus"));
    QCOMPARE(loop["level"].toInt(), 0);
    QVERIFY(loop["residual"].toDouble() < 1e-9);
}

void TestCliSolve::textReport()
{
    const Run run = cli({"solve", robot("planar3/planar3.urdf"), stack("planar3_line.json")});
    QCOMPARE(run.exitCode, 0);
    const QString text = QString::fromUtf8(run.out);
    QVERIFY(text.contains("status: closest_reachable"));
    QVERIFY(text.contains("joint1"));
    QVERIFY(text.contains("level 2"));
    QVERIFY(text.contains("rank defect"));
}

void TestCliSolve::warmStartFromPose()
{
    QTemporaryDir dir;
    QFile pose(dir.filePath("pose.json"));
    QVERIFY(pose.open(QIODevice::WriteOnly));
    pose.write(R"({"joint1": 0.4, "joint2": 0.6, "joint3": 0.5})");
    pose.close();
    const Run run = cli({"solve", robot("planar3/planar3.urdf"), stack("planar3_line.json"), "--from", pose.fileName(), "--json"});
    QCOMPARE(run.exitCode, 0);
    const QJsonObject q = parse(run.out)["configuration"].toObject();
    // the finger ends at the target's projection onto the line, (2, 0)
    const double a = q["joint1"].toDouble(), b = a + q["joint2"].toDouble(), c = b + q["joint3"].toDouble();
    QVERIFY(std::abs(std::cos(a) + std::cos(b) + std::cos(c) - 2.0) < 1e-6);
    QVERIFY(std::abs(std::sin(a) + std::sin(b) + std::sin(c)) < 1e-6);
}

void TestCliSolve::fromTheStretchedZeroPose()
{
    // the zero pose stretches the arm along the line: a singular pose where the target's gradient
    // vanishes; the solve leaves it and ends at the projection (2, 0), 1 m from the target
    const Run run = cli({"solve", robot("planar3/planar3.urdf"), stack("planar3_line.json"), "--json"});
    QCOMPARE(run.exitCode, 0);
    const QJsonObject json = parse(run.out);
    QCOMPARE(json["status"].toString(), QString("closest_reachable"));
    const QJsonObject q = json["configuration"].toObject();
    const double a = q["joint1"].toDouble(), b = a + q["joint2"].toDouble(), c = b + q["joint3"].toDouble();
    QVERIFY2(std::abs(std::cos(a) + std::cos(b) + std::cos(c) - 2.0) < 1e-6, qPrintable(QString::fromUtf8(run.out)));
    QVERIFY(std::abs(std::sin(a) + std::sin(b) + std::sin(c)) < 1e-6);
    const QJsonArray tasks = json["tasks"].toArray();
    QCOMPARE(tasks[1].toObject()["id"].toString(), QString("target"));
    QVERIFY(std::abs(tasks[1].toObject()["residual"].toDouble() - 1.0) < 1e-6);
}

void TestCliSolve::badInputExitsTwo_data()
{
    QTest::addColumn<QStringList>("arguments");
    QTest::addColumn<QString>("message"); // must appear on stderr
    const QString planar = robot("planar3/planar3.urdf");
    QTest::newRow("unknown link") << QStringList{"solve", planar, stack("bad_unknown_link.json")} << "bad_unknown_link.json: tasks[1].link: unknown link 'no_such_link'";
    QTest::newRow("duplicate id") << QStringList{"solve", planar, stack("bad_duplicate_id.json")} << "tasks[1].id: duplicate task id 'reach'";
    QTest::newRow("infinite target") << QStringList{"solve", planar, stack("bad_infinite_target.json")} << "bad_infinite_target.json: line ";
    QTest::newRow("missing stack") << QStringList{"solve", planar, stack("nope.json")} << "nope.json: no such file";
    QTest::newRow("one argument") << QStringList{"solve", planar} << "expected ROBOT.urdf and STACK.json";
    QTest::newRow("bad pose") << QStringList{"solve", planar, stack("planar3_line.json"), "--from", stack("kid_crouch.json")} << "kid_crouch.json: solver: unknown joint";
}

void TestCliSolve::badInputExitsTwo()
{
    QFETCH(QStringList, arguments);
    QFETCH(QString, message);
    const Run run = cli(arguments);
    QCOMPARE(run.exitCode, 2);
    QVERIFY2(QString::fromUtf8(run.err).contains(message), run.err.constData());
    QVERIFY(run.out.isEmpty());
}

QTEST_GUILESS_MAIN(TestCliSolve)
#include "test_cli_solve.moc"
