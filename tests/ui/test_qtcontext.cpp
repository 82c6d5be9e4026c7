// The renderer in a Qt OpenGL context (the viewport's) gives the picture OSMesa gives; where Qt
// has no OpenGL (QT_QPA_PLATFORM=offscreen) the probe says so and OSMesa is the fallback.
// ctest runs this twice: headless (offscreen, fallback only) and, when xvfb-run exists, on Xvfb.

#include "testsupport.hpp"

#include <marionette/kinematics.hpp>
#include <marionette/render/offscreen.hpp>
#include <marionette/render/qtcontext.hpp>
#include <marionette/urdf.hpp>

#include <QGuiApplication>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QSurfaceFormat>
#include <QtTest>

using namespace marionette;
using namespace marionette::render;

class TestQtContext : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }
    void surfaceFormat();
    void offscreenPlatformFallsBackToOsMesa();
    void qtContextGivesTheOsMesaPicture();
};

namespace {

Scene kidScene(MeshCache& cache)
{
    const auto loaded = loadUrdfFile(test::robotPath("kid/kid.urdf"));
    if (!loaded)
        return {};
    const Model& model = *loaded->model;
    KinematicsData data(model);
    forwardKinematics(model, data, Eigen::VectorXd::Zero(model.dofCount()));
    placeInWorld(model, data, Anchor{});
    Scene scene;
    RobotInstance robot;
    robot.visuals = buildRobotVisuals(loaded->model, cache);
    robot.linkInWorld = data.linkInWorld;
    scene.robots.push_back(robot);
    scene.options.samples = 1; // multisampling patterns differ between drivers
    frameBounds(scene.camera, robotBounds(*robot.visuals, robot.linkInWorld), 4.0 / 3.0);
    return scene;
}

} // namespace

void TestQtContext::surfaceFormat()
{
    const QSurfaceFormat format = viewportSurfaceFormat(4);
    QCOMPARE(format.majorVersion(), 3);
    QCOMPARE(format.minorVersion(), 3);
    QCOMPARE(format.profile(), QSurfaceFormat::CoreProfile);
    QCOMPARE(format.depthBufferSize(), 24);
    QCOMPARE(format.samples(), 4);
}

void TestQtContext::offscreenPlatformFallsBackToOsMesa()
{
    if (QGuiApplication::platformName() != QLatin1String("offscreen"))
        QSKIP("only meaningful on the offscreen platform");
    QVERIFY(!qtCanCreateGlContext());
    // the fallback works inside a running Qt GUI application
    MeshCache cache;
    OffscreenRenderer renderer;
    QVERIFY2(renderer.ok(), renderer.error().c_str());
    const QImage image = renderer.render(kidScene(cache), 320, 240);
    QCOMPARE(image.size(), QSize(320, 240));
}

void TestQtContext::qtContextGivesTheOsMesaPicture()
{
    if (!qtCanCreateGlContext())
        QSKIP("Qt cannot create an OpenGL 3.3 context on this platform");
    MeshCache cache;
    const Scene scene = kidScene(cache);
    QImage fromQt;
    {
        QOpenGLContext context;
        context.setFormat(viewportSurfaceFormat(0));
        QVERIFY(context.create());
        QOffscreenSurface surface;
        surface.setFormat(context.format());
        surface.create();
        QVERIFY(context.makeCurrent(&surface));
        {
            Renderer renderer(qtGlLoader(), &context);
            QVERIFY2(renderer.ok(), renderer.error().c_str());
            qInfo("Qt context: OpenGL %s", renderer.glVersion().c_str());
            fromQt = renderer.renderImage(scene, 320, 240);
        }
        context.doneCurrent();
    }
    OffscreenRenderer osmesa;
    QVERIFY(osmesa.ok());
    const QImage fromOsMesa = osmesa.render(scene, 320, 240);
    QCOMPARE(fromQt.size(), fromOsMesa.size());
    // the same picture up to rasterisation: few pixels differ, and by little
    int different = 0;
    for (int y = 0; y < fromQt.height(); ++y)
        for (int x = 0; x < fromQt.width(); ++x) {
            const QColor a = fromQt.pixelColor(x, y), b = fromOsMesa.pixelColor(x, y);
            different += std::max({std::abs(a.red() - b.red()), std::abs(a.green() - b.green()), std::abs(a.blue() - b.blue())}) > 24;
        }
    QVERIFY2(different < fromQt.width() * fromQt.height() / 100, qPrintable(QString::number(different)));
}

QTEST_MAIN(TestQtContext)
#include "test_qtcontext.moc"
