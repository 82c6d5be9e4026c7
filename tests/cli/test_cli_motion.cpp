// marionette-cli bake and check, run as a user runs them: formats by extension, summaries,
// exit codes (0 feasible, 1 not, 2 bad input) and the timing fix.

#include "clirunner.hpp"
#include "testsupport.hpp"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtTest>

namespace test = marionette::test;

class TestCliMotion : public QObject {
    Q_OBJECT

private slots:
    void bakeWritesEachFormat_data();
    void bakeWritesEachFormat();
    void bakeKeepsATimeRange();
    void checkPassesTheSamples();
    void checkJson();
    void tooFastFailsThenFixTimingPasses();
    void badInputExitsTwo_data();
    void badInputExitsTwo();
    void retargetTakesTheTargetsSrdf();
    void retargetedSamplesPassCheck_data();
    void retargetedSamplesPassCheck();
};

namespace {

using Run = marionette::test::CliRun;

Run cli(const QStringList& arguments, const QByteArray& input = {}, int timeoutMs = 120000) { return marionette::test::runCli(arguments, input, timeoutMs); }

QString sample(const char* name) { return test::robotsDir() + "/../resources/projects/" + name; }

// the squat played six times too fast, in a temporary folder
QString tooFastSquat(const QTemporaryDir& dir)
{
    QFile file(sample("kid_squat.marionette"));
    file.open(QIODevice::ReadOnly);
    QJsonObject doc = QJsonDocument::fromJson(file.readAll()).object();
    QJsonObject robot = doc["robot"].toObject();
    robot["urdf"] = QDir(test::robotsDir()).absoluteFilePath("kid/kid.urdf");
    doc["robot"] = robot;
    QJsonArray clips = doc["clips"].toArray();
    QJsonObject clip = clips[0].toObject();
    clip["speed"] = 6.0;
    clips[0] = clip;
    doc["clips"] = clips;
    const QString path = dir.filePath("fast.marionette");
    QFile out(path);
    out.open(QIODevice::WriteOnly);
    out.write(QJsonDocument(doc).toJson());
    return path;
}

} // namespace

void TestCliMotion::bakeWritesEachFormat_data()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<QStringList>("expected");
    QTest::newRow("csv") << "squat.csv" << QStringList{"squat.csv", "squat.meta.json"};
    QTest::newRow("yaml") << "squat.yaml" << QStringList{"squat.yaml"};
    QTest::newRow("gltf") << "squat.gltf" << QStringList{"squat.gltf", "squat.bin"};
    QTest::newRow("glb") << "squat.glb" << QStringList{"squat.glb"};
    QTest::newRow("json") << "squat.json" << QStringList{"squat.json"};
}

void TestCliMotion::bakeWritesEachFormat()
{
    QFETCH(QString, file);
    QFETCH(QStringList, expected);
    QTemporaryDir dir;
    const Run run = cli({"bake", sample("kid_squat.marionette"), "--rate", "50", "-o", dir.filePath(file)});
    QVERIFY2(run.exitCode == 0, run.err.constData());
    for (const QString& name : expected)
        QVERIFY2(QFileInfo(dir.filePath(name)).size() > 0, qPrintable(name));
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden).size(), expected.size()); // no temporary files
    const QString summary = QString::fromUtf8(run.out);
    QVERIFY2(summary.contains("301 frames, 6 s at 50 Hz"), run.out.constData());
    QVERIFY(summary.contains("worst task residual"));
    QVERIFY(summary.contains("feasibility: feasible"));
    if (file.endsWith(".csv")) {
        QFile csv(dir.filePath(file));
        csv.open(QIODevice::ReadOnly);
        QVERIFY(csv.readLine().startsWith("time,head_yaw,"));
    }
}

void TestCliMotion::bakeKeepsATimeRange()
{
    QTemporaryDir dir;
    const Run whole = cli({"bake", sample("kid_squat.marionette"), "--rate", "50", "-o", dir.filePath("whole.csv")});
    QVERIFY2(whole.exitCode == 0, whole.err.constData());
    const Run part = cli({"bake", sample("kid_squat.marionette"), "--rate", "50", "--from", "1", "--to", "2.5", "-o", dir.filePath("part.csv")});
    QVERIFY2(part.exitCode == 0, part.err.constData());
    QVERIFY2(QString::fromUtf8(part.out).contains("76 frames, 1.5 s at 50 Hz"), part.out.constData());
    const auto rows = [&](const char* name) {
        QFile file(dir.filePath(name));
        file.open(QIODevice::ReadOnly);
        return QString::fromUtf8(file.readAll()).split('\n', Qt::SkipEmptyParts);
    };
    const QStringList all = rows("whole.csv"), kept = rows("part.csv");
    QCOMPARE(kept.size(), 1 + 76);
    // the kept frames are frames 50 … 125 of the whole clip, timed from 0
    for (int i = 1; i < kept.size(); ++i) {
        const QStringList a = kept[i].split(','), b = all[i + 50].split(',');
        QVERIFY(std::abs(a[0].toDouble() - (i - 1) / 50.0) < 1e-9);
        QCOMPARE(a.mid(1), b.mid(1));
    }
    const Run empty = cli({"bake", sample("kid_squat.marionette"), "--from", "7", "--to", "8", "-o", dir.filePath("none.csv")});
    QCOMPARE(empty.exitCode, 2);
    QVERIFY2(QString::fromUtf8(empty.err).contains("no frame lies between 7 s and 8 s"), empty.err.constData());
    QVERIFY(!QFile::exists(dir.filePath("none.csv")));
}

void TestCliMotion::checkPassesTheSamples()
{
    for (const char* name : {"kid_wave.marionette", "kid_squat.marionette", "kid_kick.marionette", "arm7_square.marionette"}) {
        const Run run = cli({"check", sample(name)});
        QVERIFY2(run.exitCode == 0, run.out.constData());
        QVERIFY(run.out.endsWith("feasible\n"));
    }
}

void TestCliMotion::checkJson()
{
    const Run run = cli({"check", sample("kid_kick.marionette"), "--clip", "kick", "--json"});
    QCOMPARE(run.exitCode, 0);
    const QJsonObject json = QJsonDocument::fromJson(run.out).object();
    QVERIFY(json["feasible"].toBool());
    const QJsonArray clips = json["clips"].toArray();
    QCOMPARE(clips.size(), 1);
    const QJsonObject clip = clips[0].toObject();
    for (const char* key : {"clip", "feasible", "frames", "duration_s", "rate_hz", "worst_task_residual", "support_distance_m", "timing_factor", "violations"})
        QVERIFY2(clip.contains(key), key);
    QCOMPARE(clip["frames"].toInt(), 1001);
}

void TestCliMotion::tooFastFailsThenFixTimingPasses()
{
    QTemporaryDir dir;
    const QString fast = tooFastSquat(dir);
    const Run failing = cli({"check", fast});
    QCOMPARE(failing.exitCode, 1);
    QVERIFY(failing.out.contains("velocity limit"));
    QVERIFY(failing.out.contains("times slower"));

    const Run json = cli({"check", fast, "--json"});
    QCOMPARE(json.exitCode, 1);
    const QJsonObject report = QJsonDocument::fromJson(json.out).object()["clips"].toArray()[0].toObject();
    const QJsonObject violation = report["violations"].toArray()[0].toObject();
    for (const char* key : {"kind", "subject", "start_s", "end_s", "worst", "limit", "unit"})
        QVERIFY2(violation.contains(key), key);

    const QString fixedPath = dir.filePath("fixed.marionette");
    const Run fixing = cli({"check", fast, "--fix-timing", "-o", fixedPath});
    QVERIFY2(fixing.exitCode == 0, fixing.out.constData());
    QVERIFY(fixing.out.contains("time scaled by"));
    const Run fixed = cli({"check", fixedPath});
    QVERIFY2(fixed.exitCode == 0, fixed.out.constData());
}

void TestCliMotion::badInputExitsTwo_data()
{
    QTest::addColumn<QStringList>("arguments");
    QTest::addColumn<QString>("mention");
    const QString squat = sample("kid_squat.marionette");
    const QString broken = QStringLiteral(MARIONETTE_TEST_DATA_DIR "/projects/truncated.marionette");
    QTest::newRow("no project") << QStringList{"check"} << "expected one project file";
    QTest::newRow("missing project") << QStringList{"check", "/nowhere/x.marionette"} << "/nowhere/x.marionette: no such file";
    QTest::newRow("truncated project") << QStringList{"check", broken} << "truncated.marionette: line ";
    QTest::newRow("unknown clip") << QStringList{"check", squat, "--clip", "moonwalk"} << "no clip named 'moonwalk'";
    QTest::newRow("bake without output") << QStringList{"bake", squat} << "-o OUT is required";
    QTest::newRow("bake to an unknown format") << QStringList{"bake", squat, "-o", "/tmp/x.txt"} << "unknown trajectory format";
    QTest::newRow("bad rate") << QStringList{"bake", squat, "--rate", "fast", "-o", "/tmp/x.csv"} << "is not a finite number";
    QTest::newRow("backward range") << QStringList{"bake", squat, "--from", "3", "--to", "1", "-o", "/tmp/x.csv"} << "must run forward";
    QTest::newRow("bad rename") << QStringList{"check", squat, "--rename", "l_knee"} << "--rename expects OLD=NEW";
    QTest::newRow("-o without --fix-timing") << QStringList{"check", squat, "-o", "/tmp/x.marionette"} << "only makes sense with --fix-timing";
}

void TestCliMotion::badInputExitsTwo()
{
    QFETCH(QStringList, arguments);
    QFETCH(QString, mention);
    const Run run = cli(arguments);
    QCOMPARE(run.exitCode, 2);
    QVERIFY(run.out.isEmpty());
    QVERIFY2(QString::fromUtf8(run.err).contains(mention), run.err.constData());
}

void TestCliMotion::retargetTakesTheTargetsSrdf()
{
    // the hand-written biped's SRDF ends its left arm at the forearm: with --srdf, the kid's left
    // hand goes to the forearm; without it (the URDF copied where no SRDF lies beside it), to the
    // link the names suggest
    QTemporaryDir dir;
    const QString urdf = dir.filePath("biped.urdf");
    QVERIFY(QFile::copy(QString::fromStdString(test::testDataPath("urdf/setup/biped.urdf")), urdf));
    const QString srdf = QString::fromStdString(test::testDataPath("urdf/setup/biped.srdf"));
    auto leftHandOf = [&](const QStringList& extra) {
        const Run run = cli(QStringList{"retarget", sample("kid_squat.marionette"), "--robot", urdf, "-o", dir.filePath("out.marionette"), "--json"} + extra);
        if (run.exitCode != 0)
            return QString("exit %1: %2").arg(run.exitCode).arg(QString::fromUtf8(run.err));
        return QJsonDocument::fromJson(run.out).object()["links"].toObject()["l_hand"].toString();
    };
    QCOMPARE(leftHandOf({}), QString("LeftHand"));
    QCOMPARE(leftHandOf({"--srdf", srdf}), QString("LeftForeArm"));
    // a missing SRDF is an error naming it, and nothing is written
    QFile::remove(dir.filePath("out.marionette"));
    const Run missing = cli({"retarget", sample("kid_squat.marionette"), "--robot", urdf, "-o", dir.filePath("out.marionette"), "--srdf", dir.filePath("none.srdf")});
    QCOMPARE(missing.exitCode, 2);
    QVERIFY2(QString::fromUtf8(missing.err).contains("none.srdf"), missing.err.constData());
    QVERIFY(!QFile::exists(dir.filePath("out.marionette")));
}

void TestCliMotion::retargetedSamplesPassCheck_data()
{
    QTest::addColumn<QString>("project");
    QTest::addColumn<QString>("robot");
    for (const char* project : {"kid_hug", "kid_kick", "kid_squat", "kid_wave"})
        for (const auto& [name, urdf] : {std::pair{"wolfgang", "wolfgang/wolfgang_description/urdf/robot.urdf"},
                                         std::pair{"icub", "icub/example-robot-data/robots/icub_description/robots/icub.urdf"}})
            QTest::addRow("%s on %s", project, name) << QString(project) << QString(urdf);
}

void TestCliMotion::retargetedSamplesPassCheck()
{
    // every sample carried over to each humanoid in ../shared/robots is feasible there, its
    // self-collisions included, as the user runs it: retarget, then check, with --fix-timing where
    // the robot's joints are slower than the path (at most twice as slow)
    QFETCH(QString, project);
    QFETCH(QString, robot);
    if (!test::haveSharedRobots()) {
        if (qEnvironmentVariable("CI") == "true")
            QFAIL("../shared/robots is missing");
        QSKIP("../shared/robots is absent");
    }
    QTemporaryDir dir;
    const QString out = dir.filePath("retargeted.marionette");
    const Run retarget = cli({"retarget", sample(qPrintable(project + ".marionette")), "--robot", QString::fromStdString(test::sharedRobotPath(robot)), "-o", out});
    QVERIFY2(retarget.exitCode == 0, retarget.err.constData());
    const QString fixed = dir.filePath("fixed.marionette");
    const Run check = cli({"check", out, "--fix-timing", "-o", fixed}, {}, 600000);
    QVERIFY2(check.exitCode == 0, (check.out + check.err).constData());
    const QString text = QString::fromUtf8(check.out);
    const QRegularExpressionMatch scaled = QRegularExpression("time scaled by ([0-9.]+)").match(text);
    if (scaled.hasMatch()) {
        QVERIFY2(text.contains("after the fix: clip") && text.contains("Hz: feasible"), check.out.constData());
        QVERIFY2(scaled.captured(1).toDouble() <= 2.0, check.out.constData());
        qInfo("%s: feasible %s times slower", qPrintable(project), qPrintable(scaled.captured(1)));
    } else {
        QVERIFY2(text.contains(": feasible"), check.out.constData());
    }
}

QTEST_GUILESS_MAIN(TestCliMotion)
#include "test_cli_motion.moc"
