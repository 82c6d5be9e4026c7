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
    void projectClipFrames();
    void badInput_data();
    void badInput();
    void oneProjectFrameKeepsItsNumber();
    void jpegOutputIsAJpeg();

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

void TestRenderCli::projectClipFrames()
{
    // the wave's frames 0, 36 and 37 (at its 30 frames per second): the arm is up by 1.2 s
    QTemporaryDir dir;
    const QString project = marionette::test::robotsDir() + "/../resources/projects/kid_wave.marionette";
    const Run result = run({project, "--clip", "wave", "--frames", "36:37", "--camera", "front", "--size", "160x120",
                            "-o", dir.filePath(QStringLiteral("wave-%03d.png"))});
    QVERIFY2(result.exitCode == 0, qPrintable(result.errors));
    QVERIFY(QFile::exists(dir.filePath(QStringLiteral("wave-036.png"))));
    QVERIFY(QFile::exists(dir.filePath(QStringLiteral("wave-037.png"))));
    QVERIFY(!QFile::exists(dir.filePath(QStringLiteral("wave-035.png"))));
    const Run first = run({project, "--camera", "front", "--size", "160x120", "-o", dir.filePath(QStringLiteral("first.png"))});
    QVERIFY2(first.exitCode == 0, qPrintable(first.errors));
    // the same camera frames every picture of one run; between the runs the pose differs
    const QImage rest(dir.filePath(QStringLiteral("first.png"))), raised(dir.filePath(QStringLiteral("wave-036.png")));
    QCOMPARE(raised.size(), QSize(160, 120));
    QVERIFY(rest != raised);
    QVERIFY(QImage(dir.filePath(QStringLiteral("wave-036.png"))) != QImage(dir.filePath(QStringLiteral("wave-037.png"))));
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
    const QString wave = marionette::test::robotsDir() + "/../resources/projects/kid_wave.marionette";
    QTest::newRow("missing project") << QStringList{"/no/such/scene.marionette", "-o", "/tmp/x.png"} << "scene.marionette";
    QTest::newRow("clip of a robot") << QStringList{arm, "--clip", "walk", "--frames", "0:10", "-o", "/tmp/x.png"} << "clips live in project files";
    QTest::newRow("unknown clip") << QStringList{wave, "--clip", "walk", "-o", "/tmp/x.png"} << "no clip named 'walk'";
    QTest::newRow("frames past the clip") << QStringList{wave, "--frames", "0:100000", "-o", "/tmp/x-%d.png"} << "has frames 0 to 216";
    QTest::newRow("backward frames") << QStringList{wave, "--frames", "5:2", "-o", "/tmp/x-%d.png"} << "--frames";
    QTest::newRow("pose of a project") << QStringList{wave, "--pose", "r_elbow=1", "-o", "/tmp/x.png"} << "come from its clip";
    QTest::newRow("clip frames without pattern") << QStringList{wave, "--frames", "0:3", "-o", "/tmp/x.png"} << "%04d";
    QTest::newRow("text file") << QStringList{"/tmp/notes.txt", "-o", "/tmp/x.png"} << "give a robot (.urdf) or a project";
    QTest::newRow("missing robot") << QStringList{"/no/such/robot.urdf", "-o", "/tmp/x.png"} << "robot.urdf";
    QTest::newRow("unknown option") << QStringList{arm, "--colour", "red", "-o", "/tmp/x.png"} << "unknown option";
    QTest::newRow("unknown image extension") << QStringList{arm, "-o", "/tmp/x.bmp"} << "write .png or .jpg";
    QTest::newRow("no image extension") << QStringList{wave, "--frames", "1:2", "-o", "/tmp/x-%d"} << "write .png or .jpg";
}

void TestRenderCli::badInput()
{
    QFETCH(QStringList, arguments);
    QFETCH(QString, message);
    const Run result = run(arguments);
    QCOMPARE(result.exitCode, 2);
    QVERIFY2(result.errors.contains(message), qPrintable(result.errors));
}

void TestRenderCli::oneProjectFrameKeepsItsNumber()
{
    // a range of one frame is still the clip's frame 135, not a turntable's frame 0
    QTemporaryDir dir;
    const QString project = marionette::test::robotsDir() + "/../resources/projects/kid_wave.marionette";
    const Run result = run({project, "--frames", "135:135", "--size", "64x48", "-o", dir.filePath(QStringLiteral("a-%04d.png"))});
    QVERIFY2(result.exitCode == 0, qPrintable(result.errors));
    QVERIFY(QFile::exists(dir.filePath(QStringLiteral("a-0135.png"))));
    QVERIFY(!QFile::exists(dir.filePath(QStringLiteral("a-0000.png"))));
}

void TestRenderCli::jpegOutputIsAJpeg()
{
    QTemporaryDir dir;
    const QString out = dir.filePath(QStringLiteral("x.jpg"));
    const Run result = run({marionette::test::robotsDir() + "/arm6/arm6.urdf", "--size", "64x48", "-o", out});
    QVERIFY2(result.exitCode == 0, qPrintable(result.errors));
    QFile file(out);
    QVERIFY(file.open(QIODevice::ReadOnly));
    const QByteArray head = file.read(3);
    QCOMPARE(head, QByteArray("\xFF\xD8\xFF", 3)); // the JPEG start-of-image marker, not PNG's \x89PNG
    QCOMPARE(QImage(out).size(), QSize(64, 48));
}

QTEST_GUILESS_MAIN(TestRenderCli)
#include "test_render_cli.moc"
