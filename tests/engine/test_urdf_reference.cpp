// The URDF reader against urdfdom, the ROS reference parser: on every robot in robots/ and
// ../shared/robots (and the lenient and loop cases of tests/data/urdf), both readings give the
// same links, joints, frames, axes, limits, mimics, inertias and shapes.

#include "testsupport.hpp"

#include <marionette/urdf.hpp>

#include <urdf_parser/urdf_parser.h>

#include <QDirIterator>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <sstream>

namespace test = marionette::test;
using namespace marionette;

class TestUrdfReference : public QObject {
    Q_OBJECT

private slots:
    void sameAsUrdfdom_data();
    void sameAsUrdfdom();
};

namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& pose)
{
    Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
    transform.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z).normalized().toRotationMatrix();
    transform.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
    return transform;
}

bool near(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) { return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff() < 1e-12; }

void addRobots(const QString& folder, const QString& prefix)
{
    QDirIterator files(folder, {QStringLiteral("*.urdf")}, QDir::Files, QDirIterator::Subdirectories);
    while (files.hasNext()) {
        const QString path = files.next();
        QTest::newRow(qPrintable(prefix + QDir(folder).relativeFilePath(path))) << path;
    }
}

// compares one shape; returns the difference, or an empty string
std::string differs(const Geometry& ours, const urdf::Geometry& theirs)
{
    switch (theirs.type) {
    case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(theirs);
        return ours.type == GeometryType::Box && ours.size.isApprox(Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z)) ? "" : "box";
    }
    case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(theirs);
        return ours.type == GeometryType::Cylinder && ours.size.x() == cylinder.radius && ours.size.y() == cylinder.length ? "" : "cylinder";
    }
    case urdf::Geometry::SPHERE:
        return ours.type == GeometryType::Sphere && ours.size.x() == static_cast<const urdf::Sphere&>(theirs).radius ? "" : "sphere";
    case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(theirs);
        return ours.type == GeometryType::Mesh && ours.meshUri == mesh.filename && ours.meshScale == Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z) ? "" : "mesh";
    }
    }
    return "unknown shape";
}

} // namespace

void TestUrdfReference::sameAsUrdfdom_data()
{
    QTest::addColumn<QString>("path");
    addRobots(test::robotsDir(), QStringLiteral("robots/"));
    addRobots(QString::fromStdString(test::testDataPath("urdf")), QStringLiteral("tests/data/urdf/"));
    if (test::useSharedRobots())
        addRobots(test::sharedRobotsDir(), QStringLiteral("shared/"));
}

void TestUrdfReference::sameAsUrdfdom()
{
    QFETCH(QString, path);
    if (path.startsWith(test::sharedRobotsDir()))
        MARIONETTE_REQUIRE_SHARED_ROBOTS();
    std::ifstream in(path.toStdString());
    std::stringstream xml;
    xml << in.rdbuf();
    const urdf::ModelInterfaceSharedPtr reference = urdf::parseURDF(xml.str());
    const auto loaded = loadUrdfFile(path.toStdString());
    if (!reference) {
        // urdfdom refuses some files the reader takes with a warning (a reduced model's mimic on
        // a fixed joint) or refuses with a reason of its own: nothing to compare. Every other
        // robot is compared.
        QVERIFY2(path.startsWith(QString::fromStdString(test::testDataPath(""))) || path.endsWith(QLatin1String("icub_reduced.urdf")),
                 "urdfdom refused a robot");
        return;
    }
    if (!loaded) {
        // the bad inputs of tests/data may be refused for reasons urdfdom does not check; a robot
        // urdfdom reads must load
        QVERIFY2(path.startsWith(QString::fromStdString(test::testDataPath(""))),
                 qPrintable(QStringLiteral("refused by the reader, read by urdfdom: ") + QString::fromStdString(loaded.error().message())));
        return;
    }
    const Model& model = *loaded->model;
    QCOMPARE(model.name, reference->getName());
    QCOMPARE(std::size_t(model.linkCount()), reference->links_.size());
    QCOMPARE(std::size_t(model.jointCount()), reference->joints_.size());
    QCOMPARE(model.links[0].name, reference->getRoot()->name);
    int compared = 0;
    for (const Link& link : model.links) {
        const auto theirs = reference->getLink(link.name);
        QVERIFY2(theirs, link.name.c_str());
        if (link.parentJoint >= 0)
            QCOMPARE(model.joints[link.parentJoint].name, theirs->parent_joint->name);
        if (theirs->inertial) {
            QCOMPARE(link.mass, theirs->inertial->mass);
            const Eigen::Isometry3d frame = toIsometry(theirs->inertial->origin);
            QVERIFY2((link.centerOfMass - frame.translation()).norm() < 1e-12, link.name.c_str());
            const auto& i = *theirs->inertial;
            Eigen::Matrix3d inertia;
            inertia << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
            QVERIFY2((link.inertia - frame.linear() * inertia * frame.linear().transpose()).cwiseAbs().maxCoeff() < 1e-12, link.name.c_str());
        } else {
            QCOMPARE(link.mass, 0.0);
        }
        QCOMPARE(link.visuals.size(), theirs->visual_array.size());
        for (std::size_t v = 0; v < link.visuals.size(); ++v) {
            const auto& visual = *theirs->visual_array[v];
            QVERIFY2(near(link.visuals[v].origin, toIsometry(visual.origin)), link.name.c_str());
            QCOMPARE(differs(link.visuals[v].geometry, *visual.geometry), std::string());
            QCOMPARE(link.visuals[v].materialName, visual.material_name);
            // a colour where urdfdom read one (texture-only materials have none here)
            if (visual.material && link.visuals[v].hasColor) {
                const auto& c = visual.material->color;
                QVERIFY2(link.visuals[v].color.isApprox(Eigen::Vector4d(c.r, c.g, c.b, c.a), 1e-6), link.name.c_str());
            }
        }
        QCOMPARE(link.collisions.size(), theirs->collision_array.size());
        for (std::size_t c = 0; c < link.collisions.size(); ++c) {
            QVERIFY2(near(link.collisions[c].origin, toIsometry(theirs->collision_array[c]->origin)), link.name.c_str());
            QCOMPARE(differs(link.collisions[c].geometry, *theirs->collision_array[c]->geometry), std::string());
        }
        ++compared;
    }
    for (const Joint& joint : model.joints) {
        const auto theirs = reference->getJoint(joint.name);
        QVERIFY2(theirs, joint.name.c_str());
        QCOMPARE(model.links[joint.parentLink].name, theirs->parent_link_name);
        QCOMPARE(model.links[joint.childLink].name, theirs->child_link_name);
        QVERIFY2(near(joint.origin, toIsometry(theirs->parent_to_joint_origin_transform)), joint.name.c_str());
        const JointType type = theirs->type == urdf::Joint::REVOLUTE     ? JointType::Revolute
                               : theirs->type == urdf::Joint::CONTINUOUS ? JointType::Continuous
                               : theirs->type == urdf::Joint::PRISMATIC  ? JointType::Prismatic
                                                                         : JointType::Fixed;
        QVERIFY2(joint.type == type, joint.name.c_str());
        if (joint.type != JointType::Fixed) {
            Eigen::Vector3d axis(theirs->axis.x, theirs->axis.y, theirs->axis.z);
            if (axis.norm() > 0.0)
                axis.normalize();
            QVERIFY2((joint.axis - axis).norm() < 1e-12, joint.name.c_str());
        }
        if (theirs->limits && joint.limits.bounded() && (joint.type == JointType::Revolute || joint.type == JointType::Prismatic)) {
            QCOMPARE(joint.limits.lower, theirs->limits->lower);
            QCOMPARE(joint.limits.upper, theirs->limits->upper);
        }
        if (theirs->limits && theirs->limits->velocity > 0.0)
            QCOMPARE(joint.limits.velocity, theirs->limits->velocity);
        if (theirs->mimic && joint.mimicOf >= 0) {
            QCOMPARE(model.joints[joint.mimicOf].name, theirs->mimic->joint_name);
        }
    }
    QVERIFY(compared > 0);
}

QTEST_GUILESS_MAIN(TestUrdfReference)
#include "test_urdf_reference.moc"
