// CPU picking against ground truth from the geometry itself, without any GPU.

#include "testsupport.hpp"

#include <marionette/kinematics.hpp>
#include <marionette/render/picking.hpp>
#include <marionette/render/robotvisuals.hpp>
#include <marionette/urdf.hpp>

#include <QtTest>

#include <limits>
#include <random>

using namespace marionette;
using namespace marionette::render;

class TestPicking : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }
    void randomRaysAgainstBoxes();
    void bvhMatchesBruteForce();
    void mirroredAndScaledMeshes();
    void pixelThroughArmEndLink();
    void ghostsAreNotPickable();
};

namespace {

// A robot of `count` boxes, one per link, with random sizes; placed later by random link frames.
std::shared_ptr<Model> boxRobot(int count, std::mt19937& random)
{
    std::uniform_real_distribution<double> size(0.05, 0.4);
    auto model = std::make_shared<Model>();
    model->name = "boxes";
    for (int i = 0; i < count; ++i) {
        Link link;
        link.name = "box" + std::to_string(i);
        link.parentLink = i - 1;
        link.subtreeEnd = count;
        Visual visual;
        visual.geometry.type = GeometryType::Box;
        visual.geometry.size = Eigen::Vector3d(size(random), size(random), size(random));
        visual.origin.translation() = Eigen::Vector3d(0.05, -0.02, 0.03); // off the link origin
        link.visuals.push_back(visual);
        model->links.push_back(link);
    }
    return model;
}

Eigen::Isometry3d randomPose(std::mt19937& random, double spread)
{
    std::uniform_real_distribution<double> position(-spread, spread);
    std::normal_distribution<double> gaussian;
    Eigen::Quaterniond rotation(gaussian(random), gaussian(random), gaussian(random), gaussian(random));
    rotation.normalize();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = rotation.toRotationMatrix();
    pose.translation() = Eigen::Vector3d(position(random), position(random), position(random));
    return pose;
}

// Entry distance of the ray into an oriented box (full extents `size`, placed by `boxInWorld`).
std::optional<double> rayBox(const Ray& ray, const Eigen::Isometry3d& boxInWorld, const Eigen::Vector3d& size)
{
    const Eigen::Vector3d origin = boxInWorld.inverse() * ray.origin;
    const Eigen::Vector3d direction = boxInWorld.linear().transpose() * ray.direction;
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 3; ++axis) {
        const double half = size[axis] / 2;
        if (std::abs(direction[axis]) < 1e-15) {
            if (std::abs(origin[axis]) > half)
                return std::nullopt;
            continue;
        }
        double a = (-half - origin[axis]) / direction[axis];
        double b = (half - origin[axis]) / direction[axis];
        if (a > b)
            std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
        if (t0 > t1)
            return std::nullopt;
    }
    return t0;
}

} // namespace

void TestPicking::randomRaysAgainstBoxes()
{
    std::mt19937 random(20261213);
    const auto model = boxRobot(8, random);
    MeshCache cache;
    Scene scene;
    RobotInstance robot;
    robot.visuals = buildRobotVisuals(model, cache);
    for (int i = 0; i < model->linkCount(); ++i)
        robot.linkInWorld.push_back(randomPose(random, 0.5));
    scene.robots.push_back(robot);

    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_int_distribution<int> anyLink(0, model->linkCount() - 1);
    int hits = 0, misses = 0;
    for (int r = 0; r < 50; ++r) {
        // from a point 3 m away, aimed at a random point near a random box (some rays miss)
        const Eigen::Vector3d from = 3.0 * Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
        const int aimed = anyLink(random);
        const Eigen::Isometry3d boxInWorld = robot.linkInWorld[std::size_t(aimed)] * model->links[std::size_t(aimed)].visuals[0].origin;
        const Eigen::Vector3d at = boxInWorld * (0.7 * Eigen::Vector3d(unit(random), unit(random), unit(random))
                                                       .cwiseProduct(model->links[std::size_t(aimed)].visuals[0].geometry.size));
        const Ray ray{from, (at - from).normalized()};

        // ground truth: the nearest analytic box
        int expectedLink = -1;
        double expectedDistance = std::numeric_limits<double>::infinity();
        for (int l = 0; l < model->linkCount(); ++l) {
            const Visual& visual = model->links[std::size_t(l)].visuals[0];
            const auto t = rayBox(ray, robot.linkInWorld[std::size_t(l)] * visual.origin, visual.geometry.size);
            if (t && *t < expectedDistance) {
                expectedDistance = *t;
                expectedLink = l;
            }
        }
        const auto picked = pick(scene, ray);
        if (expectedLink < 0) {
            QVERIFY2(!picked, qPrintable(QStringLiteral("ray %1 should miss").arg(r)));
            ++misses;
            continue;
        }
        QVERIFY2(picked, qPrintable(QStringLiteral("ray %1 should hit link %2").arg(r).arg(expectedLink)));
        QCOMPARE(picked->robot, 0);
        QCOMPARE(picked->link, expectedLink);
        QVERIFY(std::abs(picked->distance - expectedDistance) < 1e-5);
        QVERIFY((picked->pointInWorld - (ray.origin + expectedDistance * ray.direction)).norm() < 1e-5);
        QVERIFY(picked->normalInWorld.dot(ray.direction) < 0);
        ++hits;
    }
    QVERIFY(hits >= 30); // the rays mostly aim at boxes
    qInfo("%d hits, %d misses", hits, misses);
}

void TestPicking::bvhMatchesBruteForce()
{
    // a finely tessellated sphere: the hierarchy finds exactly the brute-force nearest triangle
    const auto sphere = makeSphereMesh(0.5f, 96, 64);
    std::mt19937 random(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int r = 0; r < 200; ++r) {
        const Eigen::Vector3d from = 2.0 * Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
        const Eigen::Vector3d to = 0.6 * Eigen::Vector3d(unit(random), unit(random), unit(random));
        const Eigen::Vector3d direction = (to - from).normalized();
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t t = 0; t < sphere->triangleCount(); ++t) {
            // Möller–Trumbore, written again
            const Eigen::Vector3d a = sphere->positions[sphere->indices[3 * t]].cast<double>();
            const Eigen::Vector3d e1 = sphere->positions[sphere->indices[3 * t + 1]].cast<double>() - a;
            const Eigen::Vector3d e2 = sphere->positions[sphere->indices[3 * t + 2]].cast<double>() - a;
            const Eigen::Vector3d p = direction.cross(e2);
            const double det = e1.dot(p);
            if (std::abs(det) < 1e-300)
                continue;
            const Eigen::Vector3d s = from - a;
            const double u = s.dot(p) / det;
            const Eigen::Vector3d q = s.cross(e1);
            const double v = direction.dot(q) / det;
            const double d = e2.dot(q) / det;
            if (u >= 0 && v >= 0 && u + v <= 1 && d >= 0)
                best = std::min(best, d);
        }
        const auto hit = sphere->bvh->intersect(*sphere, from, direction, std::numeric_limits<double>::infinity());
        QCOMPARE(bool(hit), std::isfinite(best));
        if (hit)
            QVERIFY(std::abs(hit->t - best) < 1e-9);
    }
}

void TestPicking::mirroredAndScaledMeshes()
{
    // the mirrored cube of mirrored.urdf is hit where the geometry says: x in [-0.15, -0.05]
    const auto loaded = loadUrdfFile(test::testDataPath("meshes/mirrored.urdf"));
    QVERIFY(loaded.ok());
    MeshCache cache;
    Scene scene;
    RobotInstance robot;
    robot.visuals = buildRobotVisuals(loaded->model, cache);
    robot.linkInWorld.assign(std::size_t(loaded->model->linkCount()), Eigen::Isometry3d::Identity());
    scene.robots.push_back(robot);
    const int mirrored = loaded->model->findLink("mirrored");
    const int original = loaded->model->findLink("original");
    for (double x : {-0.14, -0.1, -0.06}) {
        const auto hit = pick(scene, Ray{{x, 0.01, 1.0}, {0, 0, -1}});
        QVERIFY(hit);
        QCOMPARE(hit->link, mirrored);
        QVERIFY(std::abs(hit->pointInWorld.z() - 0.05) < 1e-6);
    }
    const auto right = pick(scene, Ray{{0.1, 0.0, 1.0}, {0, 0, -1}});
    QVERIFY(right && right->link == original);
    QVERIFY(!pick(scene, Ray{{0.0, 0.0, 1.0}, {0, 0, -1}})); // the gap between the two
}

void TestPicking::pixelThroughArmEndLink()
{
    const auto loaded = loadUrdfFile(test::robotPath("arm6/arm6.urdf"));
    QVERIFY(loaded.ok());
    const Model& model = *loaded->model;
    KinematicsData data(model);
    forwardKinematics(model, data, Eigen::VectorXd::Zero(model.dofCount()));
    placeInWorld(model, data, Anchor{});
    MeshCache cache;
    Scene scene;
    RobotInstance robot;
    robot.visuals = buildRobotVisuals(loaded->model, cache);
    robot.linkInWorld = data.linkInWorld;
    scene.robots.push_back(robot);
    scene.camera.target = Eigen::Vector3d(0.3, 0, 0.5);
    scene.camera.azimuth = 90;
    scene.camera.elevation = 10;
    scene.camera.distance = 2.0;
    // the centre of link6's flange, projected, picks link6
    const int link6 = model.findLink("link6");
    const Eigen::Vector3d flange = data.linkInWorld[std::size_t(link6)] * Eigen::Vector3d(0.0175, 0, 0);
    const auto pixel = projectToPixel(scene.camera, 640, 480, flange);
    QVERIFY(pixel);
    const auto hit = pickPixel(scene, 640, 480, *pixel);
    QVERIFY(hit);
    QCOMPARE(hit->link, link6);
    QVERIFY((hit->pointInWorld - flange).norm() < 0.04); // on the flange's near side (radius 35 mm)
    QVERIFY(!pickPixel(scene, 640, 480, {5, 5}));
}

void TestPicking::ghostsAreNotPickable()
{
    std::mt19937 random(3);
    const auto model = boxRobot(1, random);
    MeshCache cache;
    Scene scene;
    RobotInstance ghost;
    ghost.visuals = buildRobotVisuals(model, cache);
    ghost.linkInWorld = {Eigen::Isometry3d::Identity()};
    ghost.pickable = false;
    scene.robots.push_back(ghost);
    const Ray ray{{0.05, -0.02, 2}, {0, 0, -1}};
    QVERIFY(!pick(scene, ray));
    scene.robots[0].pickable = true;
    QVERIFY(pick(scene, ray));
}

QTEST_GUILESS_MAIN(TestPicking)
#include "test_picking.moc"
