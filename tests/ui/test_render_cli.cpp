// marionette-cli render, run as a user would: headless PNGs and exit code 2 on bad input.

#include "testsupport.hpp"

#include <QImage>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

class TestRenderCli : public QObject {
    Q_OBJECT

private slots:
    void init() { marionette::test::failOnUnexpectedWarnings(); }
    void rendersAPng();
    void turntableFrames();
    void badInput_data();
    void badInput();

private:
    struct Run {
        int exitCode = -1;
        QString errors;
    };
    static Run run(const QStringList& arguments, bool withDisplay = false);
};

TestRenderCli::Run TestRenderCli::run(const QStringList& arguments, bool withDisplay)
{
    QProcess process;
    // no display and no Qt platform plugin: rendering must not need them
    QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
    if (!withDisplay) {
        environment.remove(QStringLiteral("DISPLAY"));
        environment.remove(QStringLiteral("WAYLAND_DISPLAY"));
        environment.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("no-such-platform"));
    }
    process.setProcessEnvironment(environment);
    process.start(QStringLiteral(MARIONETTE_CLI), QStringList{QStringLiteral("render")} + arguments);
    if (!process.waitForFinished(120000))
        return {};
    return {process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1,
            QString::fromUtf8(process.readAllStandardError())};
}

void TestRenderCli::rendersAPng()
{
    QTemporaryDir dir;
    const QString out = dir.filePath(QStringLiteral("arm.png"));
    const Run result = run({marionette::test::robotsDir() + "/arm6/arm6.urdf", "--pose", "joint2=0.4", "joint3=30deg",
                            "--camera", "side", "--size", "320x200", "-o", out});
    QVERIFY2(result.exitCode == 0, qPrintable(result.errors));
    const QImage image(out);
    QCOMPARE(image.size(), QSize(320, 200));
    // the framed robot covers a good part of the picture: pixels unlike the corner's background
    int robot = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            robot += qAbs(qGray(image.pixel(x, y)) - qGray(image.pixel(2, 2))) > 40;
    QVERIFY2(robot > image.width() * image.height() / 25, qPrintable(QString::number(robot)));
}

void TestRenderCli::turntableFrames()
{
    QTemporaryDir dir;
    const Run result = run({marionette::test::robotsDir() + "/planar3/planar3.urdf", "--turntable", "3", "--size", "64x48",
                            "-o", dir.filePath(QStringLiteral("turn-%04d.png"))});
    QVERIFY2(result.exitCode == 0, qPrintable(result.errors));
    for (int frame = 0; frame < 3; ++frame)
        QVERIFY(QFile::exists(dir.filePath(QStringLiteral("turn-%1.png").arg(frame, 4, 10, QLatin1Char('0')))));
    QVERIFY(QImage(dir.filePath(QStringLiteral("turn-0000.png"))) != QImage(dir.filePath(QStringLiteral("turn-0001.png"))));
}

void TestRenderCli::badInput_data()
{
    const QString arm = marionette::test::robotsDir() + "/arm6/arm6.urdf";
    QTest::addColumn<QStringList>("arguments");
    QTest::addColumn<QString>("message");
    QTest::newRow("unknown joint") << QStringList{arm, "--pose", "elbow=1", "-o", "/tmp/x.png"} << "unknown joint 'elbow'";
    QTest::newRow("fixed joint") << QStringList{arm, "--pose", "tool0_joint=1", "-o", "/tmp/x.png"} << "fixed";
    QTest::newRow("bad value") << QStringList{arm, "--pose", "joint1=abc", "-o", "/tmp/x.png"} << "not a number";
    QTest::newRow("bad size") << QStringList{arm, "--size", "12x", "-o", "/tmp/x.png"} << "--size";
    QTest::newRow("zero size") << QStringList{arm, "--size", "0x10", "-o", "/tmp/x.png"} << "--size";
    QTest::newRow("bad camera") << QStringList{arm, "--camera", "diagonal", "-o", "/tmp/x.png"} << "--camera";
    QTest::newRow("unwritable output") << QStringList{arm, "-o", "/no/such/folder/x.png"} << "cannot write";
    QTest::newRow("frames without pattern") << QStringList{arm, "--turntable", "4", "-o", "/tmp/x.png"} << "%04d";
    QTest::newRow("no output") << QStringList{arm} << "-o";
    QTest::newRow("project file") << QStringList{"scene.marionette", "-o", "/tmp/x.png"} << "project files are not supported yet";
    QTest::newRow("clip") << QStringList{arm, "--clip", "walk", "--frames", "0:10", "-o", "/tmp/x.png"} << "not supported yet";
    QTest::newRow("missing robot") << QStringList{"/no/such/robot.urdf", "-o", "/tmp/x.png"} << "robot.urdf";
    QTest::newRow("unknown option") << QStringList{arm, "--colour", "red", "-o", "/tmp/x.png"} << "unknown option";
}

void TestRenderCli::badInput()
{
    QFETCH(QStringList, arguments);
    QFETCH(QString, message);
    const Run result = run(arguments);
    QCOMPARE(result.exitCode, 2);
    QVERIFY2(result.errors.contains(message), qPrintable(result.errors));
}

QTEST_GUILESS_MAIN(TestRenderCli)
#include "test_render_cli.moc"
