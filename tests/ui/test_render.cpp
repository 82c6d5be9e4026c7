// Pictures through OSMesa: where the robot is drawn, how it is lit, that frames repeat exactly,
// that two threads can render at once, and that the shared robots draw without missing meshes.

#include "testsupport.hpp"

#include <marionette/kinematics.hpp>
#include <marionette/render/meshcache.hpp>
#include <marionette/render/offscreen.hpp>
#include <marionette/render/picking.hpp>
#include <marionette/render/robotvisuals.hpp>
#include <marionette/urdf.hpp>

#include <QtTest>

#include <thread>

using namespace marionette;
using namespace marionette::render;

class TestRender : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void init() { test::failOnUnexpectedWarnings(); }
    void endLinkWhereKinematicsProjectsIt();
    void movingAJointMovesTheSilhouette();
    void mirroredMeshIsLitOutside();
    void texturesAreMapped();
    void sameFrameTwiceIsIdentical();
    void reducedFrameIsStretchedToFullSize();
    void twoThreadsTwoContexts();
    void ghostsAreTranslucent();
    void ghostsDoNotHideEachOther_data();
    void ghostsDoNotHideEachOther();
    void ghostsLeaveNoDepth();
    void onTopOverlayShowsThroughTheRobot();
    void overlaysAreDrawn();
    void sharedRobotsRender_data();
    void sharedRobotsRender();

private:
    std::unique_ptr<OffscreenRenderer> m_renderer;
};

namespace {

constexpr int width = 640;
constexpr int height = 480;
const Eigen::Vector4f background(0.9f, 0.9f, 0.95f, 1.0f);

struct Posed {
    std::shared_ptr<const Model> model;
    std::shared_ptr<const RobotVisuals> visuals;
    std::vector<Eigen::Isometry3d> linkInWorld;
};

Posed posed(const std::string& urdf, const Eigen::VectorXd& q = {}, const UrdfOptions& options = {})
{
    auto loaded = loadUrdfFile(urdf, options);
    if (!loaded) {
        qWarning("%s", loaded.error().message().c_str());
        return {};
    }
    const Model& model = *loaded->model;
    KinematicsData data(model);
    forwardKinematics(model, data, q.size() ? q : Eigen::VectorXd::Zero(model.dofCount()));
    placeInWorld(model, data, Anchor{});
    static MeshCache cache;
    return {loaded->model, buildRobotVisuals(loaded->model, cache), data.linkInWorld};
}

// A plain scene: no grid, no axes, a light background, the camera fixed.
Scene plainScene(const Posed& robot)
{
    Scene scene;
    RobotInstance instance;
    instance.visuals = robot.visuals;
    instance.linkInWorld = robot.linkInWorld;
    scene.robots.push_back(instance);
    scene.options.showGrid = false;
    scene.options.showWorldAxes = false;
    scene.options.background = background;
    scene.camera.target = Eigen::Vector3d(0.3, 0, 0.5);
    scene.camera.azimuth = 90; // from +y, the arm's side
    scene.camera.elevation = 10;
    scene.camera.distance = 2.0;
    return scene;
}

Eigen::Vector3f rgb(const QImage& image, const Eigen::Vector2d& pixel)
{
    const QColor c = image.pixelColor(int(pixel.x()), int(pixel.y()));
    return {float(c.redF()), float(c.greenF()), float(c.blueF())};
}

bool isBackground(const QImage& image, const Eigen::Vector2d& pixel)
{
    return (rgb(image, pixel) - background.head<3>()).cwiseAbs().maxCoeff() < 2.5f / 255;
}

// The pixel is `color` shaded by some light level, plus at most a little white highlight.
bool isShadeOf(const Eigen::Vector3f& pixel, const Eigen::Vector3f& color)
{
    if ((color.array() - color.mean()).abs().maxCoeff() < 1e-3f) {
        // grey: any grey pixel of a plausible brightness
        const float level = pixel.mean() / color.mean();
        return (pixel.array() - pixel.mean()).abs().maxCoeff() < 0.02f && level > 0.1f && level < 2.5f;
    }
    // least squares: pixel ≈ level · color + highlight · (1, 1, 1)
    Eigen::Matrix<float, 3, 2> basis;
    basis << color, Eigen::Vector3f::Ones();
    const Eigen::Vector2f fit = basis.colPivHouseholderQr().solve(pixel);
    const float residual = (basis * fit - pixel).cwiseAbs().maxCoeff();
    return fit[0] > 0.1f && fit[0] < 1.6f && fit[1] > -0.02f && fit[1] < 0.25f && residual < 0.04f;
}

int countNot(const QImage& image, const Eigen::Vector4f& color)
{
    int count = 0;
    const QRgb bg = qRgba(int(color[0] * 255 + 0.5f), int(color[1] * 255 + 0.5f), int(color[2] * 255 + 0.5f), 255);
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            count += image.pixel(x, y) != bg;
    return count;
}

Eigen::VectorXd armPose(double joint2)
{
    Eigen::VectorXd q(6);
    q << 0.0, joint2, 0.5, 0.0, -0.4, 0.0;
    return q;
}

const Eigen::Vector3f flangeDark(0.15f, 0.15f, 0.15f); // arm6's flange_dark material

// With MARIONETTE_TEST_IMAGES=DIR set, keeps the pictures for a human to look at.
void keep(const QImage& image, const QString& name)
{
    const QString dir = qEnvironmentVariable("MARIONETTE_TEST_IMAGES");
    if (!dir.isEmpty())
        image.save(dir + QLatin1Char('/') + name + QStringLiteral(".png"));
}

} // namespace

void TestRender::initTestCase()
{
    m_renderer = std::make_unique<OffscreenRenderer>();
    QVERIFY2(m_renderer->ok(), m_renderer->error().c_str());
    qInfo("OpenGL %s", m_renderer->renderer().glVersion().c_str());
}

void TestRender::endLinkWhereKinematicsProjectsIt()
{
    const Posed arm = posed(test::robotPath("arm6/arm6.urdf"), armPose(0.3));
    QVERIFY(arm.visuals);
    const Scene scene = plainScene(arm);
    const QImage image = m_renderer->render(scene, width, height);
    QCOMPARE(image.size(), QSize(width, height));
    // the flange centre (link6) projects onto flange-coloured pixels
    const int link6 = arm.model->findLink("link6");
    const Eigen::Vector3d flange = arm.linkInWorld[std::size_t(link6)] * Eigen::Vector3d(0.0175, 0, 0);
    const auto pixel = projectToPixel(scene.camera, width, height, flange);
    QVERIFY(pixel && pixel->x() > 0 && pixel->x() < width && pixel->y() > 0 && pixel->y() < height);
    const Eigen::Vector3f seen = rgb(image, *pixel);
    QVERIFY2(isShadeOf(seen, flangeDark), qPrintable(QStringLiteral("%1 %2 %3").arg(seen.x()).arg(seen.y()).arg(seen.z())));
    // selected, the flange turns to the selection colour
    Scene selected = scene;
    selected.robots[0].highlightLink = link6;
    const Eigen::Vector3f highlighted = rgb(m_renderer->render(selected, width, height), *pixel);
    const Eigen::Vector3f selection = 0.45f * flangeDark + 0.55f * scene.options.selectionColor.head<3>();
    QVERIFY2(isShadeOf(highlighted, selection),
             qPrintable(QStringLiteral("%1 %2 %3").arg(highlighted.x()).arg(highlighted.y()).arg(highlighted.z())));
    // the base, where its link frame projects, is robot too; a corner far from the robot is not
    const auto base = projectToPixel(scene.camera, width, height, Eigen::Vector3d(0, 0, 0.05));
    QVERIFY(base && !isBackground(image, *base));
    QVERIFY(isBackground(image, {8, 8}));
    QVERIFY(isBackground(image, {width - 8, height - 8}));
}

void TestRender::movingAJointMovesTheSilhouette()
{
    const int link6 = 6;
    const Posed before = posed(test::robotPath("arm6/arm6.urdf"), armPose(0.3));
    const Posed after = posed(test::robotPath("arm6/arm6.urdf"), armPose(-0.4)); // shoulder back
    QCOMPARE(before.model->links[std::size_t(link6)].name, std::string("link6"));
    const Scene sceneBefore = plainScene(before);
    const Scene sceneAfter = plainScene(after);
    const QImage imageBefore = m_renderer->render(sceneBefore, width, height);
    const QImage imageAfter = m_renderer->render(sceneAfter, width, height);
    keep(imageBefore, QStringLiteral("joint-before"));
    keep(imageAfter, QStringLiteral("joint-after"));
    const Eigen::Vector3d flangeLocal(0.03, 0, 0); // near the flange's outer face, clear of the wrist
    const auto pixelBefore = projectToPixel(sceneBefore.camera, width, height, before.linkInWorld[link6] * flangeLocal);
    const auto pixelAfter = projectToPixel(sceneAfter.camera, width, height, after.linkInWorld[link6] * flangeLocal);
    QVERIFY(pixelBefore && pixelAfter);
    QVERIFY((*pixelBefore - *pixelAfter).norm() > 40); // the flange moved across the picture
    // the flange is drawn where the projection now says, and has left where it was
    const Eigen::Vector3f seen = rgb(imageAfter, *pixelAfter);
    QVERIFY2(isShadeOf(seen, flangeDark), qPrintable(QStringLiteral("%1 %2 %3").arg(seen.x()).arg(seen.y()).arg(seen.z())));
    QCOMPARE(pickPixel(sceneAfter, width, height, *pixelAfter)->link, link6);
    QVERIFY(isBackground(imageAfter, *pixelBefore));
    QVERIFY(isBackground(imageBefore, *pixelAfter));
}

void TestRender::mirroredMeshIsLitOutside()
{
    const Posed boxes = posed(test::testDataPath("meshes/mirrored.urdf"));
    QVERIFY(boxes.visuals);
    QVERIFY(boxes.visuals->warnings.empty());
    Scene scene = plainScene(boxes);
    // looking at the +y faces of both cubes, square on, with the headlight behind the eye
    scene.camera.target = Eigen::Vector3d::Zero();
    scene.camera.azimuth = 90;
    scene.camera.elevation = 0;
    scene.camera.distance = 1.0;
    const QImage image = m_renderer->render(scene, width, height);
    keep(image, QStringLiteral("mirrored"));
    const Eigen::Vector3f orange(0.9f, 0.5f, 0.1f);
    const auto original = projectToPixel(scene.camera, width, height, {0.1, 0.05, 0.0});
    const auto mirrored = projectToPixel(scene.camera, width, height, {-0.1, 0.05, 0.0});
    QVERIFY(original && mirrored);
    const Eigen::Vector3f lit = rgb(image, *original);
    const Eigen::Vector3f mirror = rgb(image, *mirrored);
    QVERIFY(isShadeOf(lit, orange));
    QVERIFY(isShadeOf(mirror, orange));
    // a face turned to the headlight is bright: far above the unlit (ambient-only) level
    QVERIFY2(mirror.x() > 0.75f * orange.x(), qPrintable(QString::number(mirror.x())));
    QVERIFY((lit - mirror).cwiseAbs().maxCoeff() < 3.0f / 255);
}

void TestRender::texturesAreMapped()
{
    const Posed cube = posed(test::testDataPath("meshes/textured.urdf"));
    QVERIFY(cube.visuals);
    QVERIFY(cube.visuals->warnings.empty());
    QVERIFY(!cube.visuals->links[0].parts.at(0).mesh->subMeshes.at(0).texturePath.empty());
    Scene scene = plainScene(cube);
    scene.camera.target = Eigen::Vector3d::Zero();
    scene.camera.elevation = 0;
    scene.camera.distance = 0.5;
    const QImage image = m_renderer->render(scene, width, height);
    keep(image, QStringLiteral("textured"));
    // two neighbouring quarters of the +y face: one red, one blue
    const Eigen::Vector3f left = rgb(image, *projectToPixel(scene.camera, width, height, {-0.025, 0.05, -0.025}));
    const Eigen::Vector3f right = rgb(image, *projectToPixel(scene.camera, width, height, {0.025, 0.05, -0.025}));
    const auto red = [](const Eigen::Vector3f& c) { return c.x() > 2 * c.z() && c.x() > 0.4f; };
    const auto blue = [](const Eigen::Vector3f& c) { return c.z() > 2 * c.x() && c.z() > 0.4f; };
    QVERIFY2((red(left) && blue(right)) || (blue(left) && red(right)),
             qPrintable(QStringLiteral("%1 %2 %3 / %4 %5 %6").arg(left.x()).arg(left.y()).arg(left.z())
                            .arg(right.x()).arg(right.y()).arg(right.z())));
}

void TestRender::sameFrameTwiceIsIdentical()
{
    const Posed kid = posed(test::robotPath("kid/kid.urdf"));
    QVERIFY(kid.visuals);
    Scene scene = plainScene(kid);
    scene.options.showGrid = true;
    scene.options.showWorldAxes = true;
    frameBounds(scene.camera, robotBounds(*kid.visuals, kid.linkInWorld), double(width) / height);
    const QImage first = m_renderer->render(scene, width, height);
    const QImage second = m_renderer->render(scene, width, height);
    QVERIFY(!first.isNull());
    QVERIFY(first == second);
    QVERIFY(countNot(first, background) > width * height / 20); // and it is not empty
}

namespace {

// How far a reduced frame is from the full one: the mean channel difference, the pixels that
// differ by more than 0.15, and the robot's pixels (not background) in each.
struct Closeness {
    double meanDifference = 0.0;
    int differing = 0;
    int robotFull = 0, robotReduced = 0;
};

Closeness compare(const QImage& full, const QImage& reduced)
{
    Closeness c;
    for (int y = 0; y < full.height(); ++y)
        for (int x = 0; x < full.width(); ++x) {
            const Eigen::Vector2d pixel(x, y);
            const float d = (rgb(full, pixel) - rgb(reduced, pixel)).cwiseAbs().maxCoeff();
            c.meanDifference += d;
            c.differing += d > 0.15f;
            c.robotFull += !isBackground(full, pixel);
            c.robotReduced += !isBackground(reduced, pixel);
        }
    c.meanDifference /= double(full.width()) * full.height();
    return c;
}

} // namespace

void TestRender::reducedFrameIsStretchedToFullSize()
{
    const Posed kid = posed(test::robotPath("kid/kid.urdf"));
    QVERIFY(kid.visuals);
    Scene scene = plainScene(kid);
    frameBounds(scene.camera, robotBounds(*kid.visuals, kid.linkInWorld), double(width) / height);
    scene.options.samples = 1; // what a reduced frame is drawn with
    // a ghost beside the robot: its depth juggling happens at the reduced size too
    RobotInstance ghost = scene.robots[0];
    ghost.tint = Eigen::Vector4f(0.55f, 0.7f, 1.0f, 0.35f);
    for (Eigen::Isometry3d& placement : ghost.linkInWorld)
        placement.pretranslate(Eigen::Vector3d(0.0, 0.25, 0.0));
    for (const bool withGhost : {false, true}) {
        if (withGhost)
            scene.robots.push_back(ghost);
        const QImage full = m_renderer->render(scene, width, height);
        // scale 1 is the plain frame, pixel for pixel
        Scene same = scene;
        same.options.resolutionScale = 1.0;
        QVERIFY(m_renderer->render(same, width, height) == full);

        Scene reduced = scene;
        reduced.options.resolutionScale = 0.5;
        const QImage half = m_renderer->render(reduced, width, height);
        keep(full, withGhost ? QStringLiteral("reduced-full-ghost") : QStringLiteral("reduced-full"));
        keep(half, withGhost ? QStringLiteral("reduced-half-ghost") : QStringLiteral("reduced-half"));
        QCOMPARE(half.size(), QSize(width, height));
        QVERIFY(half != full); // drawn at 320 × 240 indeed
        // the same picture: the robot where it was, differing only along edges
        const Closeness c = compare(full, half);
        const QString figures = QStringLiteral("ghost %1: mean difference %2, %3 pixels differ, robot %4 / %5 pixels")
                                    .arg(withGhost).arg(c.meanDifference).arg(c.differing).arg(c.robotFull).arg(c.robotReduced);
        QVERIFY2(c.meanDifference < 0.01, qPrintable(figures));
        QVERIFY2(c.differing < width * height / 50, qPrintable(figures));
        QVERIFY2(std::abs(c.robotFull - c.robotReduced) < c.robotFull / 10, qPrintable(figures));
    }
}

void TestRender::twoThreadsTwoContexts()
{
    const Posed kid = posed(test::robotPath("kid/kid.urdf"));
    QVERIFY(kid.visuals);
    Scene scene = plainScene(kid);
    frameBounds(scene.camera, robotBounds(*kid.visuals, kid.linkInWorld), double(width) / height);
    const QImage reference = m_renderer->render(scene, width, height);
    QImage images[2];
    std::thread threads[2];
    for (int i = 0; i < 2; ++i) {
        threads[i] = std::thread([&, i] {
            OffscreenRenderer renderer;
            if (!renderer.ok())
                return;
            for (int frame = 0; frame < 3; ++frame)
                images[i] = renderer.render(scene, width, height);
        });
    }
    for (std::thread& thread : threads)
        thread.join();
    for (const QImage& image : images) {
        QVERIFY(!image.isNull());
        QVERIFY(image == reference);
    }
}

void TestRender::ghostsAreTranslucent()
{
    const Posed arm = posed(test::robotPath("arm6/arm6.urdf"), armPose(0.3));
    Scene scene = plainScene(arm);
    const int link6 = arm.model->findLink("link6");
    const auto pixel = projectToPixel(scene.camera, width, height, arm.linkInWorld[std::size_t(link6)] * Eigen::Vector3d(0.0175, 0, 0));
    const Eigen::Vector3f opaque = rgb(m_renderer->render(scene, width, height), *pixel);
    scene.robots[0].tint.w() = 0.5f;
    scene.robots[0].pickable = false;
    const Eigen::Vector3f ghost = rgb(m_renderer->render(scene, width, height), *pixel);
    // half way between the solid flange and the background, within shading and rounding
    const Eigen::Vector3f expected = 0.5f * opaque + 0.5f * background.head<3>();
    QVERIFY2((ghost - expected).cwiseAbs().maxCoeff() < 0.03f,
             qPrintable(QStringLiteral("%1 %2 %3").arg(ghost.x()).arg(ghost.y()).arg(ghost.z())));
}

void TestRender::ghostsDoNotHideEachOther_data()
{
    QTest::addColumn<int>("samples");
    QTest::newRow("multisampled") << 4;
    QTest::newRow("single-sampled") << 1;
}

void TestRender::ghostsDoNotHideEachOther()
{
    // two half-transparent ghosts in the same place: each shows its nearest surface, so the
    // flange is 3/4 of the way from the background to solid (one ghost's depth would hide the
    // other and leave it half way)
    QFETCH(int, samples);
    const Posed arm = posed(test::robotPath("arm6/arm6.urdf"), armPose(0.3));
    Scene scene = plainScene(arm);
    scene.options.samples = samples;
    const int link6 = arm.model->findLink("link6");
    const auto pixel = projectToPixel(scene.camera, width, height, arm.linkInWorld[std::size_t(link6)] * Eigen::Vector3d(0.0175, 0, 0));
    QVERIFY(pixel);
    const Eigen::Vector3f opaque = rgb(m_renderer->render(scene, width, height), *pixel);
    scene.robots[0].tint.w() = 0.5f;
    scene.robots[0].pickable = false;
    scene.robots.push_back(scene.robots[0]);
    const QImage image = m_renderer->render(scene, width, height);
    const Eigen::Vector3f ghosts = rgb(image, *pixel);
    // the picture stays opaque, or a compositor would show through where ghosts are
    QCOMPARE(image.pixelColor(int(pixel->x()), int(pixel->y())).alpha(), 255);
    const Eigen::Vector3f expected = 0.75f * opaque + 0.25f * background.head<3>();
    QVERIFY2((ghosts - expected).cwiseAbs().maxCoeff() < 0.03f,
             qPrintable(QStringLiteral("%1 %2 %3, expected %4 %5 %6").arg(ghosts.x()).arg(ghosts.y()).arg(ghosts.z())
                            .arg(expected.x()).arg(expected.y()).arg(expected.z())));
}

void TestRender::ghostsLeaveNoDepth()
{
    // a line behind a ghost is seen through it once: with the ghost's depth left in the buffer
    // the pass for lines hidden behind the robot would draw it a second time over the ghost
    const Posed arm = posed(test::robotPath("arm6/arm6.urdf"), armPose(0.3));
    Scene scene = plainScene(arm);
    scene.options.samples = 1; // a one-pixel line covers its pixel fully
    const int link6 = arm.model->findLink("link6");
    const Eigen::Vector3d flange = arm.linkInWorld[std::size_t(link6)] * Eigen::Vector3d(0.0175, 0, 0);
    const auto pixel = projectToPixel(scene.camera, width, height, flange);
    QVERIFY(pixel);
    const Eigen::Vector2d centre(std::floor(pixel->x()) + 0.5, std::floor(pixel->y()) + 0.5);
    const Ray ray = pixelRay(scene.camera, width, height, centre);
    const Eigen::Vector3d behind = ray.origin + ((flange - ray.origin).norm() + 0.2) * ray.direction;
    const Eigen::Vector3d right = ray.direction.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Line line{behind - 0.1 * right, behind + 0.1 * right, Eigen::Vector4f(1.0f, 0.0f, 1.0f, 1.0f)};
    scene.robots[0].tint.w() = 0.5f;
    const Eigen::Vector3f ghostOverBackground = rgb(m_renderer->render(scene, width, height), centre);
    scene.overlays.lines.push_back(line);
    const Eigen::Vector3f seen = rgb(m_renderer->render(scene, width, height), centre);
    // the ghost's own colour, blended once over the line
    const Eigen::Vector3f ghost = 2.0f * ghostOverBackground - background.head<3>();
    const Eigen::Vector3f expected = 0.5f * ghost + 0.5f * line.color.head<3>();
    QVERIFY2((seen - expected).cwiseAbs().maxCoeff() < 0.03f,
             qPrintable(QStringLiteral("%1 %2 %3, expected %4 %5 %6").arg(seen.x()).arg(seen.y()).arg(seen.z())
                            .arg(expected.x()).arg(expected.y()).arg(expected.z())));
}

void TestRender::onTopOverlayShowsThroughTheRobot()
{
    // a square well behind the arm, on top of it anyway, in exactly its colour
    const Posed arm = posed(test::robotPath("arm6/arm6.urdf"), armPose(0.3));
    Scene scene = plainScene(arm);
    const int link6 = arm.model->findLink("link6");
    const Eigen::Vector3d flange = arm.linkInWorld[std::size_t(link6)] * Eigen::Vector3d(0.0175, 0, 0);
    const auto pixel = projectToPixel(scene.camera, width, height, flange);
    QVERIFY(pixel);
    Polygon square;
    const Eigen::Vector3d eye = scene.camera.eye();
    const Eigen::Vector3d behind = eye + 1.25 * (flange - eye); // on the same line of sight
    square.vertices = {behind + Eigen::Vector3d(-0.02, 0, -0.02), behind + Eigen::Vector3d(0.02, 0, -0.02),
                       behind + Eigen::Vector3d(0.02, 0, 0.02), behind + Eigen::Vector3d(-0.02, 0, 0.02)};
    square.fill = Eigen::Vector4f(1.0f, 0.0f, 1.0f, 1.0f);
    square.outline = Eigen::Vector4f::Zero();
    scene.overlays.polygons.push_back(square);
    const QImage hidden = m_renderer->render(scene, width, height);
    QVERIFY(isShadeOf(rgb(hidden, *pixel), flangeDark)); // an ordinary polygon stays behind
    scene.overlays.polygons.clear();
    scene.overlays.onTop.polygons.push_back(square);
    const Eigen::Vector3f seen = rgb(m_renderer->render(scene, width, height), *pixel);
    QVERIFY2((seen - Eigen::Vector3f(1, 0, 1)).cwiseAbs().maxCoeff() < 2.5f / 255,
             qPrintable(QStringLiteral("%1 %2 %3").arg(seen.x()).arg(seen.y()).arg(seen.z())));
}

void TestRender::overlaysAreDrawn()
{
    const Posed arm = posed(test::robotPath("arm6/arm6.urdf"), armPose(0.3));
    Scene scene = plainScene(arm);
    scene.robots.clear();
    // a support polygon on the ground, the centre of mass above it, an effector and its target
    scene.camera.elevation = 60;
    scene.overlays.supportPolygon = {{-0.2, -0.2, 0}, {0.2, -0.2, 0}, {0.2, 0.2, 0}, {-0.2, 0.2, 0}};
    scene.overlays.centerOfMass.show = true;
    scene.overlays.centerOfMass.position = Eigen::Vector3d(0.0, 0.0, 0.4);
    EffectorMarker effector;
    effector.position = Eigen::Vector3d(0.5, 0.0, 0.6);
    effector.hasTarget = true;
    effector.target.translation() = Eigen::Vector3d(0.7, 0.0, 0.9);
    scene.overlays.effectors.push_back(effector);
    const QImage image = m_renderer->render(scene, width, height);
    keep(image, QStringLiteral("overlays"));
    const auto at = [&](const Eigen::Vector3d& p) { return *projectToPixel(scene.camera, width, height, p); };
    QVERIFY(!isBackground(image, at({0.1, 0.1, 0.0})));          // polygon fill
    QVERIFY(!isBackground(image, at({0.0, 0.0, 0.4})));          // centre of mass
    QVERIFY(!isBackground(image, at(effector.position)));        // effector marker
    QVERIFY(!isBackground(image, at({0.7, 0.0, 0.9})));          // target
    // the line from the effector to its target, while it is not reached
    const auto hasLineNear = [&](const QImage& picture) {
        const Eigen::Vector2d middle = at({0.6, 0.0, 0.75});
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
                if (!isBackground(picture, middle + Eigen::Vector2d(dx, dy)))
                    return true;
        return false;
    };
    QVERIFY(hasLineNear(image));
    scene.overlays.effectors[0].targetReached = true;
    QVERIFY(!hasLineNear(m_renderer->render(scene, width, height)));
}

void TestRender::sharedRobotsRender_data()
{
    QTest::addColumn<QString>("package");
    QTest::addColumn<QString>("urdf");
    QTest::newRow("wolfgang") << "wolfgang" << "wolfgang/wolfgang_description/urdf/robot.urdf";
    QTest::newRow("icub") << "icub" << "icub/example-robot-data/robots/icub_description/robots/icub.urdf";
    QTest::newRow("icub_reduced") << "icub" << "icub/example-robot-data/robots/icub_description/robots/icub_reduced.urdf";
    QTest::newRow("ur5") << "ur5" << "ur5/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf";
    QTest::newRow("ur5_gripper") << "ur5" << "ur5/example-robot-data/robots/ur_description/urdf/ur5_gripper.urdf";
    QTest::newRow("panda") << "panda" << "panda/example-robot-data/robots/panda_description/urdf/panda.urdf";
    QTest::newRow("solo12") << "solo12" << "solo12/example-robot-data/robots/solo_description/robots/solo12.urdf";
}

void TestRender::sharedRobotsRender()
{
    MARIONETTE_REQUIRE_SHARED_ROBOTS();
    QFETCH(QString, package);
    QFETCH(QString, urdf);
    UrdfOptions options;
    options.packagePaths.push_back(test::sharedRobotPath(package));
    const Posed robot = posed(test::sharedRobotPath(urdf), {}, options);
    QVERIFY(robot.visuals);
    for (const Warning& warning : robot.visuals->warnings)
        qInfo("%s", warning.message().c_str());
    QVERIFY2(robot.visuals->warnings.empty(), "a mesh is missing or unreadable");
    QVERIFY(robot.visuals->vertexCount > 1000);
    Scene scene = plainScene(robot);
    scene.camera.azimuth = 45;
    scene.camera.elevation = 20;
    frameBounds(scene.camera, robotBounds(*robot.visuals, robot.linkInWorld), double(width) / height);
    const QImage image = m_renderer->render(scene, width, height);
    keep(image, package + QLatin1Char('-') + QString::fromLatin1(QTest::currentDataTag()));
    // the framed robot covers a good part of the picture and its middle
    QVERIFY(countNot(image, background) > width * height / 30);
    // a ray through the middle of the first link with geometry hits the robot
    for (std::size_t l = 0; l < robot.visuals->links.size(); ++l) {
        const Eigen::AlignedBox3d& box = robot.visuals->links[l].bounds;
        if (box.isEmpty())
            continue;
        const auto pixel = projectToPixel(scene.camera, width, height, robot.linkInWorld[l] * box.center());
        QVERIFY(pixel);
        QVERIFY(pickPixel(scene, width, height, *pixel));
        QVERIFY(!isBackground(image, *pixel));
        break;
    }
}

QTEST_GUILESS_MAIN(TestRender)
#include "test_render.moc"
