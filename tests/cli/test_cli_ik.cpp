// marionette-cli ik as a user runs it: the built executable through QProcess, JSON lines piped
// on stdin. Answers are checked with the engine's forward kinematics, not the command's own.

#include "testsupport.hpp"

#include <marionette/chain_ik.hpp>
#include <marionette/kinematics.hpp>
#include <marionette/urdf.hpp>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryFile>
#include <QtTest>

#include <random>

using namespace marionette;

class TestCliIk : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }

    void answersRoundTripInInputOrder_data();
    void answersRoundTripInInputOrder();
    void bulkInputGetsOneAnswerPerLine_data();
    void bulkInputGetsOneAnswerPerLine();
    void malformedLinesGetErrorsAndTheRestGoesOn();
    void seedsPickTheStartingPose();
    void badArgumentsExitTwo_data();
    void badArgumentsExitTwo();
};

namespace {

struct Run {
    int exitCode = -1;
    QList<QJsonObject> answers;
    QByteArray stdErr;
};

// Runs marionette-cli ik with `input` on stdin, piped or (fromFile) redirected from a file.
Run runIk(const QStringList& arguments, const QByteArray& input, bool fromFile = false)
{
    QProcess process;
    QTemporaryFile file;
    if (fromFile) {
        if (!file.open() || file.write(input) != input.size() || !file.flush())
            qWarning("cannot write the input file");
        process.setStandardInputFile(file.fileName());
    }
    process.start(QStringLiteral(MARIONETTE_CLI), QStringList{QStringLiteral("ik")} + arguments);
    Run run;
    if (!process.waitForStarted(10000)) {
        qWarning("marionette-cli did not start");
        return run;
    }
    if (!fromFile)
        process.write(input);
    process.closeWriteChannel();
    if (!process.waitForFinished(120000)) {
        process.kill();
        qWarning("marionette-cli did not finish");
        return run;
    }
    run.exitCode = process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1;
    run.stdErr = process.readAllStandardError();
    for (const QByteArray& line : process.readAllStandardOutput().split('\n')) {
        if (line.isEmpty())
            continue;
        QJsonParseError error;
        const QJsonDocument document = QJsonDocument::fromJson(line, &error);
        if (!document.isObject())
            qWarning("not a JSON object: %s", line.constData());
        run.answers.append(document.object());
    }
    return run;
}

QStringList arm6Arguments()
{
    return {QString::fromStdString(test::robotPath("arm6/arm6.urdf")), QStringLiteral("--base"), QStringLiteral("base_link"),
            QStringLiteral("--tip"), QStringLiteral("tool0")};
}

struct Arm6 {
    std::shared_ptr<const Model> model = loadUrdfFile(test::robotPath("arm6/arm6.urdf"))->model;
    ChainModel chain = extractChain(*model, "base_link", "tool0").value();
    KinematicsData data{*model};

    Eigen::VectorXd random(std::mt19937_64& generator) const
    {
        Eigen::VectorXd q(chain.variableCount());
        for (int v = 0; v < chain.variableCount(); ++v)
            q[v] = std::uniform_real_distribution<double>(chain.lower[v], chain.upper[v])(generator);
        return q;
    }
    // ^base_link T_tool0 by the full model's forward kinematics, from joint names → values
    Eigen::Isometry3d pose(const QJsonObject& joints)
    {
        Eigen::VectorXd q = Eigen::VectorXd::Zero(model->dofCount());
        for (auto it = joints.begin(); it != joints.end(); ++it)
            q[model->findDof(it.key().toStdString())] = it.value().toDouble();
        forwardKinematics(*model, data, q);
        return relativeTransform(*model, data, model->findLink("base_link"), model->findLink("tool0"));
    }
    Eigen::Isometry3d pose(const Eigen::VectorXd& chainQ)
    {
        QJsonObject joints;
        for (int v = 0; v < chain.variableCount(); ++v)
            joints[QString::fromStdString(chain.variableNames[v])] = chainQ[v];
        return pose(joints);
    }
};

QByteArray queryLine(const QJsonValue& id, const Eigen::Isometry3d& target, const QJsonObject& seed = {})
{
    const Eigen::Quaterniond q(target.linear());
    const Eigen::Vector3d& p = target.translation();
    QJsonObject query{{QStringLiteral("id"), id},
                      {QStringLiteral("target"),
                       QJsonObject{{QStringLiteral("position"), QJsonArray{p.x(), p.y(), p.z()}},
                                   {QStringLiteral("orientation"),
                                    QJsonObject{{QStringLiteral("x"), q.x()}, {QStringLiteral("y"), q.y()}, {QStringLiteral("z"), q.z()},
                                                {QStringLiteral("w"), q.w()}}}}}};
    if (!seed.isEmpty())
        query[QStringLiteral("seed")] = seed;
    return QJsonDocument(query).toJson(QJsonDocument::Compact) + '\n';
}

// The answer's joints exist, lie within the limits, and put the tip on the target.
void checkSolved(Arm6& arm, const QJsonObject& answer, const Eigen::Isometry3d& target)
{
    QVERIFY2(answer[QStringLiteral("success")].toBool(), QJsonDocument(answer).toJson().constData());
    const QJsonObject joints = answer[QStringLiteral("joints")].toObject();
    QCOMPARE(joints.size(), arm.chain.variableCount());
    for (int v = 0; v < arm.chain.variableCount(); ++v) {
        const QString name = QString::fromStdString(arm.chain.variableNames[v]);
        QVERIFY(joints.contains(name));
        QVERIFY(joints[name].toDouble() >= arm.chain.lower[v] && joints[name].toDouble() <= arm.chain.upper[v]);
    }
    const PoseError error = poseError(target, arm.pose(joints));
    QVERIFY(error.position < 1e-5 && error.rotation < 1e-5);
    QVERIFY(answer[QStringLiteral("position_error")].toDouble() < 1e-5);
    QVERIFY(answer[QStringLiteral("rotation_error")].toDouble() < 1e-5);
    QVERIFY(answer.contains(QStringLiteral("iterations")));
    QVERIFY(answer[QStringLiteral("time_us")].toDouble() > 0.0);
}

} // namespace

void TestCliIk::answersRoundTripInInputOrder_data()
{
    QTest::addColumn<int>("threads");
    QTest::newRow("one thread") << 1;
    QTest::newRow("two threads") << 2;
}

void TestCliIk::answersRoundTripInInputOrder()
{
    // FK of random configurations → marionette-cli ik → FK lands on the target, answers in order
    QFETCH(int, threads);
    Arm6 arm;
    std::mt19937_64 random(17);
    std::vector<Eigen::Isometry3d> targets;
    QByteArray input;
    for (int i = 0; i < 60; ++i) {
        targets.push_back(arm.pose(arm.random(random)));
        input += queryLine(i, targets.back());
    }
    const Run run = runIk(arm6Arguments() + QStringList{QStringLiteral("--threads"), QString::number(threads),
                                                        QStringLiteral("--timeout-ms"), QStringLiteral("50")},
                          input);
    QCOMPARE(run.exitCode, 0);
    QCOMPARE(run.answers.size(), 60);
    for (int i = 0; i < 60; ++i) {
        QCOMPARE(run.answers[i][QStringLiteral("id")].toInt(), i);
        checkSolved(arm, run.answers[i], targets[i]);
    }
}

void TestCliIk::bulkInputGetsOneAnswerPerLine_data()
{
    QTest::addColumn<int>("threads");
    QTest::addColumn<bool>("fromFile");
    QTest::newRow("one thread, piped") << 1 << false;
    QTest::newRow("two threads, piped") << 2 << false;
    QTest::newRow("one thread, from a file") << 1 << true;
    QTest::newRow("two threads, from a file") << 2 << true;
}

void TestCliIk::bulkInputGetsOneAnswerPerLine()
{
    // reading and writing overlap on a long stream: nothing lost, doubled or reordered
    QFETCH(int, threads);
    QFETCH(bool, fromFile);
    Arm6 arm;
    std::mt19937_64 random(29);
    std::vector<QByteArray> lines;
    for (int i = 0; i < 16; ++i)
        lines.push_back(queryLine(0, arm.pose(arm.random(random))));
    QByteArray input;
    const int count = 6000;
    for (int i = 0; i < count; ++i) {
        QByteArray line = lines[i % lines.size()];
        line.replace("\"id\":0", "\"id\":" + QByteArray::number(i));
        input += line;
    }
    const Run run = runIk(arm6Arguments() + QStringList{QStringLiteral("--threads"), QString::number(threads)}, input, fromFile);
    QCOMPARE(run.answers.size(), count);
    for (int i = 0; i < count; ++i)
        QCOMPARE(run.answers[i][QStringLiteral("id")].toInt(), i);
}

void TestCliIk::malformedLinesGetErrorsAndTheRestGoesOn()
{
    Arm6 arm;
    std::mt19937_64 random(23);
    const Eigen::Isometry3d a = arm.pose(arm.random(random));
    const Eigen::Isometry3d b = arm.pose(arm.random(random));
    QByteArray input;
    input += queryLine(QStringLiteral("first"), a);                                                         // line 1
    input += "this is not json\n";                                                                          // line 2
    input += "\n";                                                                                          // line 3: blank, skipped
    input += R"({"id": 11, "target": {"position": [0.4, 0.1], "orientation": {"x": 0, "y": 0, "z": 0, "w": 1}}})" "\n"; // line 4
    input += R"({"id": 12, "target": {"position": [1e300, 0, 0.5], "orientation": {"x": 0, "y": 0, "z": 0, "w": 1}}})" "\n"; // 5
    input += R"({"id": 13, "target": {"position": [0.4, 0, 0.5], "orientation": {"x": 0, "y": 0, "z": 0, "w": 0}}})" "\n"; // 6
    input += R"({"id": 14, "target": {"position": [0.4, 0, 0.5], "orientation": {"x": 0, "y": 0, "z": 0, "w": 1}}, "seed": {"elbow": 0.3}})" "\n"; // 7
    input += R"({"id": 15, "target": {"position": [0.4, 0, 0.5], "orientation": {"x": 0, "y": 0, "z": 0, "w": 1}}, "seed": {"joint2": "up"}})" "\n"; // 8
    input += R"([1, 2, 3])" "\n";                                                                           // line 9
    input += queryLine(QStringLiteral("last"), b);                                                          // line 10
    input += R"({"id": 16, "target": {"position": [9, 0, 0], "orientation": {"x": 0, "y": 0, "z": 0, "w": 1}}})" "\n"; // 11: unreachable
    input += R"({"id": 17, "target": {"position": [1e999, 0, 0], "orientation": {"x": 0, "y": 0, "z": 0, "w": 1}}})" "\n"; // 12
    const Run run = runIk(arm6Arguments() + QStringList{QStringLiteral("--threads"), QStringLiteral("2"),
                                                        QStringLiteral("--timeout-ms"), QStringLiteral("50")},
                          input);
    QCOMPARE(run.exitCode, 1); // not every query succeeded
    QCOMPARE(run.answers.size(), 11);

    checkSolved(arm, run.answers[0], a);
    QCOMPARE(run.answers[0][QStringLiteral("id")].toString(), QStringLiteral("first"));

    // each malformed line: success false, its id (null when unreadable), its line, what is wrong
    const struct {
        int answer;
        QJsonValue id;
        int line;
        const char* mentions;
    } errors[] = {
        {1, QJsonValue::Null, 2, "not JSON"},
        {2, 11, 4, "target.position"},
        {3, 12, 5, "target.position[0]"},
        {4, 13, 6, "target.orientation"},
        {5, 14, 7, "seed.elbow"},
        {6, 15, 8, "seed.joint2"},
        {7, QJsonValue::Null, 9, "object"},
        {10, QJsonValue::Null, 12, "1e999"}, // JSON cannot say infinity; the parser refuses the number
    };
    for (const auto& expected : errors) {
        const QJsonObject& answer = run.answers[expected.answer];
        QVERIFY2(!answer[QStringLiteral("success")].toBool(), QJsonDocument(answer).toJson().constData());
        QVERIFY(answer[QStringLiteral("id")] == expected.id);
        QCOMPARE(answer[QStringLiteral("line")].toInt(), expected.line);
        QVERIFY2(answer[QStringLiteral("error")].toString().contains(QLatin1String(expected.mentions)),
                 qPrintable(answer[QStringLiteral("error")].toString()));
        QVERIFY(!answer.contains(QStringLiteral("joints")));
    }

    checkSolved(arm, run.answers[8], b);
    QCOMPARE(run.answers[8][QStringLiteral("id")].toString(), QStringLiteral("last"));
    // an unreachable target is an answer, not an error: best effort, within the limits
    const QJsonObject& far = run.answers[9];
    QCOMPARE(far[QStringLiteral("id")].toInt(), 16);
    QVERIFY(!far[QStringLiteral("success")].toBool());
    QVERIFY(!far.contains(QStringLiteral("error")));
    QVERIFY(far[QStringLiteral("position_error")].toDouble() > 7.0);
    QCOMPARE(far[QStringLiteral("joints")].toObject().size(), 6);
}

void TestCliIk::seedsPickTheStartingPose()
{
    // from a seed next to a solution the answer is that solution; without a seed the same target
    // can come out on another branch
    Arm6 arm;
    const Eigen::VectorXd truth = (Eigen::VectorXd(6) << 1.2, 0.4, -0.9, 1.0, -0.7, 0.5).finished();
    const Eigen::Isometry3d target = arm.pose(truth);
    QJsonObject seed;
    for (int v = 0; v < 6; ++v)
        seed[QString::fromStdString(arm.chain.variableNames[v])] = truth[v] + 0.05;
    QJsonObject partialSeed{{QStringLiteral("joint1"), truth[0] + 0.05}}; // others at mid-range
    const Run run = runIk(arm6Arguments(), queryLine(1, target, seed) + queryLine(2, target, partialSeed) + queryLine(3, target));
    QCOMPARE(run.exitCode, 0);
    QCOMPARE(run.answers.size(), 3);
    for (int i = 0; i < 3; ++i)
        checkSolved(arm, run.answers[i], target);
    const QJsonObject joints = run.answers[0][QStringLiteral("joints")].toObject();
    for (int v = 0; v < 6; ++v)
        QVERIFY(std::abs(joints[QString::fromStdString(arm.chain.variableNames[v])].toDouble() - truth[v]) < 1e-4);
    QVERIFY(run.answers[0][QStringLiteral("iterations")].toInt() < 20);
}

void TestCliIk::badArgumentsExitTwo_data()
{
    const QString arm6 = QString::fromStdString(test::robotPath("arm6/arm6.urdf"));
    QTest::addColumn<QStringList>("arguments");
    QTest::addColumn<QString>("mentions");
    QTest::newRow("unknown tip") << QStringList{arm6, "--base", "base_link", "--tip", "flange"} << "flange";
    QTest::newRow("unknown base") << QStringList{arm6, "--base", "plinth", "--tip", "tool0"} << "plinth";
    QTest::newRow("same link") << QStringList{arm6, "--base", "tool0", "--tip", "tool0"} << "same link";
    QTest::newRow("no tip") << QStringList{arm6, "--base", "base_link"} << "--tip";
    QTest::newRow("no robot") << QStringList{"--base", "base_link", "--tip", "tool0"} << "URDF";
    QTest::newRow("missing file") << QStringList{"/nonexistent/robot.urdf", "--base", "a", "--tip", "b"} << "robot.urdf";
    QTest::newRow("zero threads") << QStringList{arm6, "--base", "base_link", "--tip", "tool0", "--threads", "0"} << "--threads";
    QTest::newRow("bad timeout") << QStringList{arm6, "--base", "base_link", "--tip", "tool0", "--timeout-ms", "-1"} << "--timeout-ms";
    QTest::newRow("unknown option") << QStringList{arm6, "--base", "base_link", "--tip", "tool0", "--speed", "9"} << "--speed";
}

void TestCliIk::badArgumentsExitTwo()
{
    QFETCH(QStringList, arguments);
    QFETCH(QString, mentions);
    const Run run = runIk(arguments, QByteArray());
    QCOMPARE(run.exitCode, 2);
    QVERIFY(run.answers.isEmpty());
    QVERIFY2(QString::fromUtf8(run.stdErr).contains(mentions), run.stdErr.constData());
}

QTEST_GUILESS_MAIN(TestCliIk)
#include "test_cli_ik.moc"
