// Self-collisions from the command line: `check` reports a clip whose arm passes through the torso
// (exit 1, the pair and the interval, in text and JSON), the same clip re-baked with avoidance
// keeps every checked pair at least the margin apart, and `solve` names the closest pair.

#include "clirunner.hpp"
#include "testsupport.hpp"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

namespace test = marionette::test;

class TestCliCollision : public QObject {
    Q_OBJECT

private slots:
    void armThroughTheTorsoIsReported();
    void avoidanceKeepsTheMargin();
    void solveNamesTheClosestPair();
    void stackFileAsksForAvoidance();
};

namespace {

using Run = marionette::test::CliRun;

Run cli(const QStringList& arguments) { return marionette::test::runCli(arguments, {}, 600000); }

QString throughTorso() { return QString::fromStdString(test::testDataPath("projects/kid_arm_through_torso.marionette")); }

QJsonObject parse(const QByteArray& bytes) { return QJsonDocument::fromJson(bytes).object(); }

// the arm-through-the-torso project with avoidance switched on, in a temporary folder
QString withAvoidance(const QTemporaryDir& dir)
{
    QFile file(throughTorso());
    file.open(QIODevice::ReadOnly);
    QJsonObject doc = QJsonDocument::fromJson(file.readAll()).object();
    QJsonObject robot = doc["robot"].toObject();
    robot["urdf"] = QDir(test::robotsDir()).absoluteFilePath("kid/kid.urdf");
    doc["robot"] = robot;
    doc["collision"] = QJsonObject{{"avoid", true}, {"margin_m", 0.01}, {"influence_m", 0.05}};
    const QString path = dir.filePath("avoiding.marionette");
    QFile out(path);
    out.open(QIODevice::WriteOnly);
    out.write(QJsonDocument(doc).toJson());
    return path;
}

} // namespace

void TestCliCollision::armThroughTheTorsoIsReported()
{
    const Run text = cli({"check", throughTorso()});
    QCOMPARE(text.exitCode, 1);
    const QString out = QString::fromUtf8(text.out);
    QVERIFY2(out.contains("self-collision  torso / r_"), text.out.constData());
    QVERIFY(out.contains("NOT feasible"));

    const Run json = cli({"check", throughTorso(), "--json"});
    QCOMPARE(json.exitCode, 1);
    const QJsonObject clip = parse(json.out)["clips"].toArray()[0].toObject();
    QVERIFY(clip["collision_checked"].toBool());
    QVERIFY(clip["collision_distance_m"].toDouble() < 0);
    int collisions = 0;
    for (const QJsonValue& value : clip["violations"].toArray()) {
        const QJsonObject v = value.toObject();
        if (v["kind"].toString() != "self_collision")
            continue;
        ++collisions;
        QVERIFY2(v["subject"].toString().startsWith("torso / r_"), qPrintable(v["subject"].toString()));
        // the hand enters the chest on the way in and leaves it on the way back: around 1.5 s
        QVERIFY(v["start_s"].toDouble() > 0.2 && v["start_s"].toDouble() < 1.5);
        QVERIFY(v["end_s"].toDouble() > 1.5 && v["end_s"].toDouble() < 2.8);
        QVERIFY(v["worst"].toDouble() < 0);
        QCOMPARE(v["unit"].toString(), QString("m"));
    }
    QVERIFY(collisions >= 1);
    // the check can be left out
    const Run without = cli({"check", throughTorso(), "--no-collisions", "--json"});
    for (const QJsonValue& value : parse(without.out)["clips"].toArray()[0].toObject()["violations"].toArray())
        QVERIFY(value.toObject()["kind"].toString() != "self_collision");
}

void TestCliCollision::avoidanceKeepsTheMargin()
{
    QTemporaryDir dir;
    const Run run = cli({"check", withAvoidance(dir), "--json"});
    QVERIFY2(run.exitCode == 0 || run.exitCode == 1, run.err.constData());
    const QJsonObject clip = parse(run.out)["clips"].toArray()[0].toObject();
    for (const QJsonValue& value : clip["violations"].toArray())
        QVERIFY2(value.toObject()["kind"].toString() != "self_collision", qPrintable(value.toObject()["subject"].toString()));
    // every checked pair keeps its margin (to a tenth of a millimetre), at every frame: 1 cm, or
    // for the hips and thighs, which rest 4.7 mm apart, what they have at rest
    QVERIFY2(clip["margin_shortfall_m"].toDouble() <= 1e-4, qPrintable(clip["shortfall_pair"].toString() + " " + QString::number(clip["margin_shortfall_m"].toDouble())));
    QVERIFY(clip["collision_distance_m"].toDouble() > 0.004);
    // the hand cannot reach its target inside the chest: that task is what gives way
    bool handGaveWay = false;
    for (const QJsonValue& value : clip["violations"].toArray())
        handGaveWay = handGaveWay || (value.toObject()["kind"].toString() == "task_residual" && value.toObject()["subject"].toString() == "r_hand");
    QVERIFY(handGaveWay);
}

void TestCliCollision::solveNamesTheClosestPair()
{
    const QString stack = QString::fromStdString(test::testDataPath("stacks/kid_crouch.json"));
    const Run run = cli({"solve", test::robotsDir() + "/kid/kid.urdf", stack, "--collisions", "--json"});
    QVERIFY2(run.exitCode == 0, run.err.constData());
    const QJsonObject collision = parse(run.out)["self_collision"].toObject();
    QVERIFY(collision["closest_pair"].toString().contains(" / "));
    QVERIFY(collision["distance_m"].isDouble()); // m; the deep crouch may bring a hip and a thigh together
    QVERIFY(collision["checked_pairs"].toInt() > 20);
    const Run text = cli({"solve", test::robotsDir() + "/kid/kid.urdf", stack, "--avoid"});
    QVERIFY2(text.exitCode == 0 || text.exitCode == 1, text.err.constData()); // 1: the budget ran out with a constraint active
    QVERIFY2(QString::fromUtf8(text.out).contains("closest pair "), text.out.constData());
    const Run bad = cli({"solve", test::robotsDir() + "/kid/kid.urdf", stack, "--avoid", "--margin", "-1"});
    QCOMPARE(bad.exitCode, 2);
}

void TestCliCollision::stackFileAsksForAvoidance()
{
    // "self_collision" in the stack file: solve avoids with its margin, exactly as with the flags
    QTemporaryDir dir;
    QFile golden(QString::fromStdString(test::testDataPath("stacks/kid_crouch.json")));
    QVERIFY(golden.open(QIODevice::ReadOnly));
    QJsonObject stack = QJsonDocument::fromJson(golden.readAll()).object();
    stack["self_collision"] = QJsonObject{{"avoid", true}, {"margin_m", 0.02}};
    const QString path = dir.filePath("avoiding.json");
    QFile out(path);
    QVERIFY(out.open(QIODevice::WriteOnly));
    out.write(QJsonDocument(stack).toJson());
    out.close();
    const QString robot = test::robotsDir() + "/kid/kid.urdf";
    const Run asked = cli({"solve", robot, path, "--json"});
    QVERIFY2(asked.exitCode == 0 || asked.exitCode == 1, asked.err.constData());
    const QJsonObject report = parse(asked.out)["self_collision"].toObject();
    QVERIFY(report["avoidance"].toBool());
    QCOMPARE(report["margin_m"].toDouble(), 0.02);
    const Run flags = cli({"solve", robot, QString::fromStdString(test::testDataPath("stacks/kid_crouch.json")), "--avoid", "--margin", "0.02", "--json"});
    QCOMPARE(parse(flags.out)["configuration"].toObject(), parse(asked.out)["configuration"].toObject());
    const Run plain = cli({"solve", robot, QString::fromStdString(test::testDataPath("stacks/kid_crouch.json")), "--json"});
    QVERIFY(parse(plain.out)["configuration"].toObject() != parse(asked.out)["configuration"].toObject()); // avoidance changed the pose
    // a margin out of range names the file and the member
    stack["self_collision"] = QJsonObject{{"avoid", true}, {"margin_m", 0.2}};
    QVERIFY(out.open(QIODevice::WriteOnly | QIODevice::Truncate));
    out.write(QJsonDocument(stack).toJson());
    out.close();
    const Run bad = cli({"solve", robot, path});
    QCOMPARE(bad.exitCode, 2);
    QVERIFY2(bad.err.contains("avoiding.json") && bad.err.contains("self_collision.margin_m: must lie between 0 and 0.05 m"), bad.err.constData());
}

QTEST_GUILESS_MAIN(TestCliCollision)
#include "test_cli_collision.moc"
