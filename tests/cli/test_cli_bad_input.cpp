// The bad-input table (docs/limits.md): every row runs a program as a user would and asserts the
// documented exit status (2 for bad input), a message naming the file and the place, no output
// file and no temporary left behind, and no crash by a signal.

#include "badinputs.hpp"
#include "testsupport.hpp"

#include <QDir>
#include <QElapsedTimer>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <nlohmann/json.hpp>

#include <cmath>

#include <sys/resource.h>
#include <sys/stat.h>

namespace test = marionette::test;

class TestCliBadInput : public QObject {
    Q_OBJECT

private slots:
    void refused_data();
    void refused();
    void largeSolveHonoursItsTimeBudget();
};

namespace {

const QString cliProgram = QStringLiteral(MARIONETTE_CLI);

QString sample(const char* name) { return test::robotsDir() + QStringLiteral("/../resources/projects/") + QString::fromUtf8(name); }

// Which command reads a file, by its extension: a URDF is described, a stack solved, a project baked.
QStringList commandFor(const QString& fileName)
{
    if (fileName.endsWith(QLatin1String(".urdf")))
        return {QStringLiteral("info"), QStringLiteral("{in}"), QStringLiteral("--json")};
    if (fileName.endsWith(QLatin1String(".json")))
        return {QStringLiteral("solve"), test::arm7UrdfPath(), QStringLiteral("{in}"), QStringLiteral("--json")};
    return {QStringLiteral("bake"), QStringLiteral("{in}"), QStringLiteral("-o"), QStringLiteral("{dir}/out.csv")};
}

} // namespace

void TestCliBadInput::refused_data()
{
    QTest::addColumn<QString>("program");       // marionette-cli, or the editor
    QTest::addColumn<QStringList>("arguments"); // {in}: the input file, {dir}: the row's scratch folder
    QTest::addColumn<QString>("fileName");      // the input written into {dir}, empty for none
    QTest::addColumn<QByteArray>("content");
    QTest::addColumn<QByteArray>("input");      // standard input
    QTest::addColumn<int>("exitCode");
    QTest::addColumn<QStringList>("mentions");  // in stderr (stdout for `ik`, which answers per line)
    QTest::addColumn<QStringList>("outputs");   // files in {dir} that must not exist afterwards
    QTest::addColumn<qint64>("fileSizeLimit");  // RLIMIT_FSIZE of the run in bytes, 0 for none

    const QStringList noOutputs;
    const QStringList csv{QStringLiteral("out.csv"), QStringLiteral("out.meta.json")};

    // every bad file, read by the command its extension calls for
    for (const test::BadFile& bad : test::badFiles()) {
        const QStringList command = commandFor(bad.fileName);
        QTest::newRow(bad.name) << cliProgram << command << bad.fileName << bad.content << QByteArray() << 2
                                << (QStringList{QStringLiteral("{in}")} + bad.mentions) << (command.first() == QLatin1String("bake") ? csv : noOutputs)
                                << qint64(0);
    }

    // files that are not regular files
    const QString project = sample("arm7_square.marionette");
    QTest::newRow("not regular: info /dev/zero") << cliProgram << QStringList{"info", "/dev/zero"} << QString() << QByteArray() << QByteArray() << 2
                                                 << QStringList{"/dev/zero", "not a regular file"} << noOutputs << qint64(0);
    QTest::newRow("not regular: solve with /dev/zero as the stack")
        << cliProgram << QStringList{"solve", test::arm7UrdfPath(), "/dev/zero"} << QString() << QByteArray() << QByteArray() << 2
        << QStringList{"/dev/zero", "not a regular file"} << noOutputs << qint64(0);
    QTest::newRow("not regular: bake /dev/zero") << cliProgram << QStringList{"bake", "/dev/zero", "-o", "{dir}/out.csv"} << QString() << QByteArray()
                                                 << QByteArray() << 2 << QStringList{"/dev/zero", "not a regular file"} << csv << qint64(0);
    QTest::newRow("not regular: info on a pipe") << cliProgram << QStringList{"info", "{dir}/pipe.urdf"} << QStringLiteral("pipe.urdf")
                                                 << QByteArray("fifo") << QByteArray() << 2 << QStringList{"{dir}/pipe.urdf", "not a regular file"}
                                                 << noOutputs << qint64(0);
    QTest::newRow("not regular: info on a folder") << cliProgram << QStringList{"info", "{dir}"} << QString() << QByteArray() << QByteArray() << 2
                                                   << QStringList{"{dir}", "is a folder"} << noOutputs << qint64(0);

    // numbers that wrap
    const QString arm6 = test::robotsDir() + QStringLiteral("/arm6/arm6.urdf");
    QTest::newRow("wrap: render --size 4294967297x1")
        << cliProgram << QStringList{"render", arm6, "--size", "4294967297x1", "-o", "{dir}/out.png"} << QString() << QByteArray() << QByteArray() << 2
        << QStringList{"--size", "4294967297x1"} << QStringList{"out.png"} << qint64(0);
    QTest::newRow("wrap: render --size 640x18446744073709551617")
        << cliProgram << QStringList{"render", arm6, "--size", "640x18446744073709551617", "-o", "{dir}/out.png"} << QString() << QByteArray()
        << QByteArray() << 2 << QStringList{"--size"} << QStringList{"out.png"} << qint64(0);
    QTest::newRow("wrap: ik --max-iterations 2^63") << cliProgram
                                                    << QStringList{"ik", arm6, "--base", "base_link", "--tip", "tool0", "--max-iterations",
                                                                   "9223372036854775808"}
                                                    << QString() << QByteArray() << QByteArray() << 2 << QStringList{"--max-iterations"} << noOutputs
                                                    << qint64(0);

    // rates: no silent default, no explosion
    QTest::newRow("rate: bake --rate 0") << cliProgram << QStringList{"bake", project, "--rate", "0", "-o", "{dir}/out.csv"} << QString() << QByteArray()
                                         << QByteArray() << 2 << QStringList{"--rate", "'0'"} << csv << qint64(0);
    QTest::newRow("rate: bake --rate -5") << cliProgram << QStringList{"bake", project, "--rate", "-5", "-o", "{dir}/out.csv"} << QString()
                                          << QByteArray() << QByteArray() << 2 << QStringList{"--rate", "'-5'"} << csv << qint64(0);
    QTest::newRow("rate: check --rate 0") << cliProgram << QStringList{"check", project, "--rate", "0"} << QString() << QByteArray() << QByteArray()
                                          << 2 << QStringList{"--rate", "'0'"} << noOutputs << qint64(0);
    QTest::newRow("frames: bake --rate 1e9") << cliProgram << QStringList{"bake", project, "--rate", "1e9", "-o", "{dir}/out.csv"} << QString()
                                             << QByteArray() << QByteArray() << 2 << QStringList{"clip 'square'", "limit of 10000 Hz"} << csv
                                             << qint64(0);

    // over the file size limit: an error, no output, no temporary, and files that belong together stay together
    QTest::newRow("temporary: bake over the file size limit")
        << cliProgram << QStringList{"bake", project, "-o", "{dir}/out.csv"} << QString() << QByteArray() << QByteArray() << 2
        << QStringList{"{dir}/", "File too large"} << csv << qint64(4096);
    QTest::newRow("together: glTF and .bin over the file size limit")
        << cliProgram << QStringList{"bake", project, "-o", "{dir}/out.gltf"} << QString() << QByteArray() << QByteArray() << 2
        << QStringList{"{dir}/out.", "File too large"} << QStringList{"out.gltf", "out.bin"} << qint64(8192);

    // ik lines: each bad line is answered with its line number and what is wrong (status 1: not every query succeeded)
    const QStringList ik{"ik", arm6, "--base", "base_link", "--tip", "tool0"};
    const QByteArray orientation = R"("orientation": {"x": 0, "y": 0, "z": 0, "w": 1})";
    QTest::newRow("ik: a line nested 100000 deep") << cliProgram << ik << QString() << QByteArray() << (test::nested(100000) + "\n") << 1
                                                   << QStringList{"line 1: column 129", "nested more than 128"} << noOutputs << qint64(0);
    QTest::newRow("ik: id 2^64 + 1") << cliProgram << ik << QString() << QByteArray()
                                     << (R"({"id": 18446744073709551617, "target": {"position": [0.3, 0, 0.4], )" + orientation + "}}\n") << 1
                                     << QStringList{"line 1: id: expected a string or a whole number"} << noOutputs << qint64(0);
    QTest::newRow("ik: 1e999") << cliProgram << ik << QString() << QByteArray()
                               << (R"({"id": 3, "target": {"position": [1e999, 0, 0.4], )" + orientation + "}}\n") << 1
                               << QStringList{"line 1: column 35 (target.position[0])", "1e999"} << noOutputs << qint64(0);
    QTest::newRow("ik: duplicate key") << cliProgram << ik << QString() << QByteArray()
                                       << (R"({"id": 4, "id": 5, "target": {"position": [0.3, 0, 0.4], )" + orientation + "}}\n") << 1
                                       << QStringList{"line 1: column 11 (id)", "appears twice"} << noOutputs << qint64(0);
    QTest::newRow("ik: not UTF-8") << cliProgram << ik << QString() << QByteArray()
                                   << (R"({"id": "caf)" + QByteArray("\xE9") + R"(", "target": {"position": [0.3, 0, 0.4], )" + orientation + "}}\n")
                                   << 1 << QStringList{"line 1:", "UTF-8"} << noOutputs << qint64(0);

    // the programs' own arguments
    QTest::newRow("arguments: marionette-cli --frobnicate") << cliProgram << QStringList{"--frobnicate"} << QString() << QByteArray() << QByteArray()
                                                            << 2 << QStringList{"unknown command '--frobnicate'"} << noOutputs << qint64(0);
    QTest::newRow("arguments: info --frobnicate") << cliProgram << QStringList{"info", arm6, "--frobnicate"} << QString() << QByteArray()
                                                  << QByteArray() << 2 << QStringList{"unknown option '--frobnicate'"} << noOutputs << qint64(0);
#ifdef MARIONETTE_EDITOR
    QTest::newRow("arguments: marionette --frobnicate") << QStringLiteral(MARIONETTE_EDITOR) << QStringList{"--frobnicate"} << QString()
                                                        << QByteArray() << QByteArray() << 2 << QStringList{"frobnicate"} << noOutputs << qint64(0);
#endif

    // large trees load and print quickly (the documented status is 0)
    QTest::newRow("large: info on a 40000-link tree") << cliProgram << QStringList{"info", "{in}"} << QStringLiteral("tree.urdf")
                                                      << test::generatedRobot(40000, true) << QByteArray() << 0 << QStringList{"40000 links"}
                                                      << noOutputs << qint64(0);
    QTest::newRow("large: info --json on a 100000-link chain") << cliProgram << QStringList{"info", "{in}", "--json"} << QStringLiteral("chain.urdf")
                                                               << test::generatedRobot(100000, false) << QByteArray() << 0 << QStringList{"\"l99999\""}
                                                               << noOutputs << qint64(0);
}

void TestCliBadInput::refused()
{
    QFETCH(QString, program);
    QFETCH(QStringList, arguments);
    QFETCH(QString, fileName);
    QFETCH(QByteArray, content);
    QFETCH(QByteArray, input);
    QFETCH(int, exitCode);
    QFETCH(QStringList, mentions);
    QFETCH(QStringList, outputs);
    QFETCH(qint64, fileSizeLimit);

    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString in = dir.filePath(fileName);
    if (!fileName.isEmpty()) {
        if (content == "fifo") {
            QCOMPARE(::mkfifo(QFile::encodeName(in).constData(), 0600), 0);
        } else {
            QFile file(in);
            QVERIFY(file.open(QIODevice::WriteOnly));
            QCOMPARE(file.write(content), content.size());
        }
    }
    auto expand = [&](QString text) { return text.replace(QLatin1String("{in}"), in).replace(QLatin1String("{dir}"), dir.path()); };
    for (QString& argument : arguments)
        argument = expand(argument);

    QProcess process;
    if (fileSizeLimit > 0)
        process.setChildProcessModifier([fileSizeLimit] {
            const rlimit limit{rlim_t(fileSizeLimit), rlim_t(fileSizeLimit)};
            ::setrlimit(RLIMIT_FSIZE, &limit);
        });
    process.start(program, arguments);
    QVERIFY2(process.waitForStarted(), qPrintable(program));
    process.write(input);
    process.closeWriteChannel();
    QVERIFY2(process.waitForFinished(300000), "no answer within 300 s (a hang)");
    const QByteArray out = process.readAllStandardOutput();
    const QByteArray err = process.readAllStandardError();
    // errors go to stderr; `ik` answers a bad line on stdout, and a good run prints there
    const QByteArray messages = err + out;

    QVERIFY2(process.exitStatus() == QProcess::NormalExit, qPrintable(QStringLiteral("killed by a signal; stderr: ") + QString::fromUtf8(err)));
    QVERIFY2(process.exitCode() == exitCode, qPrintable(QStringLiteral("exit %1, expected %2; stderr: %3")
                                                            .arg(process.exitCode())
                                                            .arg(exitCode)
                                                            .arg(QString::fromUtf8(err.left(2000)))));
    for (const QString& mention : mentions)
        QVERIFY2(messages.contains(expand(mention).toUtf8()),
                 qPrintable(QStringLiteral("'%1' not in: %2").arg(expand(mention), QString::fromUtf8(messages.left(2000)))));
    for (const QString& output : outputs)
        QVERIFY2(!QFile::exists(dir.filePath(output)), qPrintable(output + QStringLiteral(" was written")));
    const QStringList temporaries = QDir(dir.path()).entryList(QStringList{QStringLiteral(".*.tmp-*")}, QDir::Files | QDir::Hidden);
    QVERIFY2(temporaries.isEmpty(), qPrintable(QStringLiteral("left behind: ") + temporaries.join(QLatin1String(", "))));
}

// A 10,000-link chain (9,999 joints): its tip turned above a rest pose of 9,999 rows, with one second and five
// iterations. Before, the solve ran for minutes in gigabytes; now it answers within the budget,
// the tip moved towards its target, the rest pose left out and said so.
void TestCliBadInput::largeSolveHonoursItsTimeBudget()
{
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString urdf = dir.filePath(QStringLiteral("chain.urdf"));
    const QString stack = dir.filePath(QStringLiteral("stack.json"));
    QFile robot(urdf);
    QVERIFY(robot.open(QIODevice::WriteOnly));
    robot.write(test::generatedRobot(10000, false));
    robot.close();
    // the chain stands straight up, 0.01 m a joint, every axis along z: the tip at z = 99.99 m
    // (root frame) can only turn about z; ask for a quarter turn of the tip about z
    QFile file(stack);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write(R"({"tasks": [
        {"id": "tip", "kind": "orientation", "level": 1, "base": "l0", "link": "l9999",
         "target": {"orientation": {"x": 0, "y": 0, "z": 0.7071067811865476, "w": 0.7071067811865476}}},
        {"id": "rest", "kind": "posture", "level": 2, "weight": 0.1, "target": {"rest": {}}}],
      "solver": {"time_budget_ms": 60000, "max_iterations": 200}})");
    file.close();

    QProcess process;
    QElapsedTimer clock;
    clock.start();
    process.start(cliProgram, {QStringLiteral("solve"), urdf, stack, QStringLiteral("--timeout-ms"), QStringLiteral("1000"),
                               QStringLiteral("--max-iterations"), QStringLiteral("5"), QStringLiteral("--json")});
    QVERIFY(process.waitForStarted());
    // a hang guard, not a speed test: the run took more than 120 s before
    QVERIFY2(process.waitForFinished(60000), "no answer within 60 s");
    const qint64 wallMs = clock.elapsed();
    QCOMPARE(process.exitStatus(), QProcess::NormalExit);
    QCOMPARE(process.exitCode(), 1); // budget exhausted, the documented status
    const auto json = nlohmann::json::parse(process.readAllStandardOutput().toStdString(), nullptr, false);
    QVERIFY2(json.is_object(), process.readAllStandardError().constData());
    QCOMPARE(QString::fromStdString(json.value("status", "")), QStringLiteral("budget_exhausted"));
    const QString note = QString::fromStdString(json.value("note", ""));
    QVERIFY2(note.contains(QLatin1String("level 2")) && note.contains(QLatin1String("9999 rows over 9999 degrees of freedom")), qPrintable(note));
    // the solver's own clock stays within the budget (the deadline is checked before every
    // costly step; cheap ones may end just after it)
    QVERIFY2(json.value("time_ms", 1e9) < 1500.0, qPrintable(QString::number(json.value("time_ms", 1e9))));
    qInfo("10,000-joint chain, 1 s budget: solver %.0f ms, the whole command %lld ms", json.value("time_ms", 0.0), wallMs);
    // the tip turned towards its target: the residual fell from the quarter turn (1.5708 rad)
    double tip = -1.0, rest = -1.0;
    for (const auto& task : json["tasks"]) {
        if (task["id"] == "tip")
            tip = task["residual"].get<double>();
        if (task["id"] == "rest")
            rest = task["residual"].get<double>();
    }
    QVERIFY2(tip >= 0.0 && tip < 0.5 * M_PI / 2.0, qPrintable(QString::number(tip)));
    QVERIFY2(rest > 0.0, "the rest pose's residual is reported at the answer");
}

QTEST_GUILESS_MAIN(TestCliBadInput)
#include "test_cli_bad_input.moc"
