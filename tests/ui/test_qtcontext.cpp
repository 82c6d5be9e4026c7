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
#include <QOpenGLFramebufferObject>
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
    void ghostsAndOnTopInTheCallersFramebuffer();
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

// Pixels that differ by more than rasterisation does between drivers.
int differentPixels(const QImage& a, const QImage& b)
{
    int different = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const QColor p = a.pixelColor(x, y), q = b.pixelColor(x, y);
            different += std::max({std::abs(p.red() - q.red()), std::abs(p.green() - q.green()), std::abs(p.blue() - q.blue())}) > 24;
        }
    return different;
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
    const int different = differentPixels(fromQt, fromOsMesa);
    QVERIFY2(different < fromQt.width() * fromQt.height() / 100, qPrintable(QString::number(different)));
}

void TestQtContext::ghostsAndOnTopInTheCallersFramebuffer()
{
    // as the viewport's QOpenGLWidget draws: into a framebuffer the renderer did not make, with a
    // ghost (whose depth handling needs a buffer of the renderer's own) and an on-top overlay
    if (!qtCanCreateGlContext())
        QSKIP("Qt cannot create an OpenGL 3.3 context on this platform");
    MeshCache cache;
    Scene scene = kidScene(cache);
    RobotInstance ghost = scene.robots[0];
    ghost.tint = Eigen::Vector4f(0.3f, 0.5f, 1.0f, 0.4f);
    ghost.pickable = false;
    for (Eigen::Isometry3d& placement : ghost.linkInWorld)
        placement.translation().y() += 0.15;
    scene.robots.push_back(ghost);
    Polygon square;
    const Eigen::Vector3d middle = scene.camera.target;
    square.vertices = {middle + Eigen::Vector3d(0, -0.05, -0.05), middle + Eigen::Vector3d(0, 0.05, -0.05),
                       middle + Eigen::Vector3d(0, 0.05, 0.05), middle + Eigen::Vector3d(0, -0.05, 0.05)};
    square.fill = Eigen::Vector4f(1.0f, 0.0f, 1.0f, 1.0f);
    scene.overlays.onTop.polygons.push_back(square);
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
            QOpenGLFramebufferObject framebuffer(320, 240, QOpenGLFramebufferObject::CombinedDepthStencil);
            Renderer renderer(qtGlLoader(), &context);
            QVERIFY2(renderer.ok(), renderer.error().c_str());
            renderer.render(scene, framebuffer.handle(), 320, 240);
            fromQt = framebuffer.toImage();
        }
        context.doneCurrent();
    }
    OffscreenRenderer osmesa;
    QVERIFY(osmesa.ok());
    const QImage fromOsMesa = osmesa.render(scene, 320, 240);
    QCOMPARE(fromQt.size(), fromOsMesa.size());
    const int different = differentPixels(fromQt, fromOsMesa);
    QVERIFY2(different < fromQt.width() * fromQt.height() / 100, qPrintable(QString::number(different)));
    const auto pixel = projectToPixel(scene.camera, 320, 240, middle);
    QVERIFY(pixel);
    QCOMPARE(fromQt.pixelColor(int(pixel->x()), int(pixel->y())), QColor(255, 0, 255));
    QCOMPARE(fromQt.pixelColor(int(pixel->x()), int(pixel->y()) + 30).alpha(), 255);
}

QTEST_MAIN(TestQtContext)
#include "test_qtcontext.moc"
