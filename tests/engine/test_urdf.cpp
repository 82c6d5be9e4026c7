// Loading URDF: the bundled robots, the shared third-party robots, mesh URIs and bad input.

#include "testsupport.hpp"

#include <marionette/urdf.hpp>

#include <QtTest>

#include <cstdlib>
#include <filesystem>

using namespace marionette;

class TestUrdf : public QObject {
    Q_OBJECT

private slots:
    void bundledRobots_data();
    void bundledRobots();
    void sharedRobots_data();
    void sharedRobots();
    void badInput_data();
    void badInput();
    void unresolvedMeshWarnsAndLoads();
    void resourceUris();
    void packagePathOption();
    void rosPackagePath();
    void geometryAndMaterials();
    void mimicJoints();
    void jointLimits();
    void preOrderTree();
    void loopFrames();
};

namespace {

struct Counts {
    int links, revolute, prismatic, continuous, fixed, dof;
};

Counts countJoints(const Model& model)
{
    Counts counts{model.linkCount(), 0, 0, 0, 0, model.dofCount()};
    for (const Joint& joint : model.joints) {
        switch (joint.type) {
        case JointType::Revolute: ++counts.revolute; break;
        case JointType::Prismatic: ++counts.prismatic; break;
        case JointType::Continuous: ++counts.continuous; break;
        case JointType::Fixed: ++counts.fixed; break;
        }
    }
    return counts;
}

void addCountsRow(const char* name, const QString& path, int links, int revolute, int prismatic, int continuous, int fixed, int dof)
{
    QTest::newRow(name) << path << links << revolute << prismatic << continuous << fixed << dof;
}

void addCountColumns()
{
    QTest::addColumn<QString>("path");
    QTest::addColumn<int>("links");
    QTest::addColumn<int>("revolute");
    QTest::addColumn<int>("prismatic");
    QTest::addColumn<int>("continuous");
    QTest::addColumn<int>("fixed");
    QTest::addColumn<int>("dof");
}

void checkCounts(const std::string& path)
{
    QFETCH(int, links);
    QFETCH(int, revolute);
    QFETCH(int, prismatic);
    QFETCH(int, continuous);
    QFETCH(int, fixed);
    QFETCH(int, dof);
    const auto loaded = loadUrdfFile(path);
    QVERIFY2(loaded.ok(), loaded.ok() ? "" : loaded.error().message().c_str());
    for (const Warning& warning : loaded->warnings)
        qInfo("warning: %s", warning.message().c_str());
    QVERIFY2(loaded->warnings.empty(), "a mesh did not resolve");
    const Counts counts = countJoints(*loaded->model);
    QCOMPARE(counts.links, links);
    QCOMPARE(counts.revolute, revolute);
    QCOMPARE(counts.prismatic, prismatic);
    QCOMPARE(counts.continuous, continuous);
    QCOMPARE(counts.fixed, fixed);
    QCOMPARE(counts.dof, dof);
    QVERIFY(loaded->model->totalMass > 0.0);
}

} // namespace

void TestUrdf::bundledRobots_data()
{
    addCountColumns();
    // counts from robots/README.md
    addCountsRow("planar3", "planar3/planar3.urdf", 5, 3, 0, 0, 1, 3);
    addCountsRow("two_arms", "two_arms/two_arms.urdf", 6, 3, 0, 0, 2, 3);
    addCountsRow("rhomboid", "rhomboid/rhomboid.urdf", 9, 5, 0, 0, 3, 5);
    addCountsRow("arm6", "arm6/arm6.urdf", 8, 6, 0, 0, 1, 6);
    addCountsRow("arm7", "arm7/arm7.urdf", 9, 7, 0, 0, 1, 7);
    addCountsRow("kid", "kid/kid.urdf", 26, 20, 0, 0, 5, 20);
}

void TestUrdf::bundledRobots()
{
    QFETCH(QString, path);
    checkCounts(test::robotPath(path.toUtf8().constData()));
}

void TestUrdf::sharedRobots_data()
{
    addCountColumns();
    // counts from ../shared/robots/README.md
    addCountsRow("wolfgang", "wolfgang/wolfgang_description/urdf/robot.urdf", 47, 20, 0, 0, 26, 20);
    addCountsRow("icub", "icub/example-robot-data/robots/icub_description/robots/icub.urdf", 56, 32, 0, 0, 23, 32);
    addCountsRow("ur5", "ur5/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf", 11, 6, 0, 0, 4, 6);
    addCountsRow("panda", "panda/example-robot-data/robots/panda_description/urdf/panda.urdf", 13, 7, 2, 0, 3, 8);
    addCountsRow("solo12", "solo12/example-robot-data/robots/solo_description/robots/solo12.urdf", 17, 12, 0, 0, 4, 12);
}

void TestUrdf::sharedRobots()
{
    MARIONETTE_REQUIRE_SHARED_ROBOTS();
    QFETCH(QString, path);
    checkCounts(test::sharedRobotPath(path));
}

void TestUrdf::badInput_data()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<QStringList>("mentions"); // every one must appear in the message

    QTest::newRow("missing file") << "bad/does_not_exist.urdf" << QStringList{"does_not_exist.urdf", "no such file"};
    QTest::newRow("empty file") << "bad/empty.urdf" << QStringList{"empty.urdf", "not well-formed XML"};
    QTest::newRow("not XML") << "bad/not_xml.urdf" << QStringList{"not_xml.urdf", "line 2", "not well-formed XML", "MISMATCHED_ELEMENT", "link"};
    QTest::newRow("XML that is not URDF") << "bad/not_urdf.urdf" << QStringList{"not_urdf.urdf", "<sdf>", "expected <robot>"};
    QTest::newRow("joint naming a missing link") << "bad/missing_link.urdf" << QStringList{"missing_link.urdf", "joint 'shoulder'", "line 5", "'forearm' does not exist"};
    QTest::newRow("two roots") << "bad/two_roots.urdf" << QStringList{"two_roots.urdf", "2 root links", "'base'", "'stray'"};
    QTest::newRow("cycle") << "bad/cycle.urdf" << QStringList{"cycle.urdf", "cycle", "a_to_b", "b_to_base"};
    QTest::newRow("NaN in an origin") << "bad/nan_origin.urdf" << QStringList{"nan_origin.urdf", "joint 'shoulder'", "<origin>", "line 6", "xyz", "'nan' is not a finite number"};
    QTest::newRow("empty string in an origin") << "bad/empty_origin.urdf" << QStringList{"empty_origin.urdf", "joint 'elbow'", "<origin>", "line 6", "xyz is empty"};
    QTest::newRow("mimic naming a missing joint") << "bad/mimic_missing.urdf" << QStringList{"mimic_missing.urdf", "joint 'finger_joint'", "<mimic>", "'thumb_joint', which does not exist"};
    QTest::newRow("floating joint") << "bad/floating.urdf" << QStringList{"floating.urdf", "joint 'free_flyer'", "'floating' are not supported", "anchor"};
    QTest::newRow("planar joint") << "bad/planar.urdf" << QStringList{"planar.urdf", "joint 'slide'", "'planar' are not supported"};
}

void TestUrdf::badInput()
{
    QFETCH(QString, file);
    QFETCH(QStringList, mentions);
    const auto loaded = loadUrdfFile(test::testDataPath("urdf/") + file.toStdString());
    QVERIFY(!loaded.ok());
    const QString message = QString::fromStdString(loaded.error().message());
    for (const QString& mention : mentions)
        QVERIFY2(message.contains(mention), qPrintable("'" + mention + "' missing from: " + message));
}

void TestUrdf::unresolvedMeshWarnsAndLoads()
{
    const auto loaded = loadUrdfFile(test::testDataPath("urdf/unresolved_mesh.urdf"));
    QVERIFY(loaded.ok());
    QCOMPARE(loaded->model->linkCount(), 2);
    // one warning for the mesh (the robot also has no inertials, which is a warning of its own)
    QStringList meshWarnings;
    for (const auto& warning : loaded->warnings)
        if (QString::fromStdString(warning.message()).contains("package://"))
            meshWarnings << QString::fromStdString(warning.message());
    QCOMPARE(meshWarnings.size(), 1);
    const QString message = meshWarnings.front();
    QVERIFY2(message.contains("link 'base'") && message.contains("package://nowhere_description/meshes/base.stl"), qPrintable(message));
    QVERIFY(loaded->model->links[0].visuals[0].geometry.meshPath.empty());
}

void TestUrdf::resourceUris()
{
    namespace fs = std::filesystem;
    const fs::path packages = fs::path(test::testDataPath("urdf/packages"));
    const std::string urdfDir = (packages / "demo_description/urdf").string();
    const UrdfOptions none{{}, false};
    const auto expect = [](const std::string& resolved, const fs::path& file) {
        QVERIFY2(!resolved.empty(), file.string().c_str());
        QCOMPARE(fs::canonical(resolved), fs::canonical(file));
    };
    // package://PKG/REST through the ancestors of the URDF's folder (PKG is the folder's parent)
    expect(resolveResourceUri("package://demo_description/meshes/tip.stl", urdfDir, none), packages / "demo_description/meshes/tip.stl");
    // the extension's case differs from the file on disk
    expect(resolveResourceUri("package://demo_description/meshes/body.stl", urdfDir, none), packages / "demo_description/meshes/Body.STL");
    // package:///REST: no package name
    expect(resolveResourceUri("package:///meshes/tip.stl", urdfDir, none), packages / "demo_description/meshes/tip.stl");
    // relative to the URDF's folder, plain and as file://
    expect(resolveResourceUri("hand.stl", urdfDir, none), packages / "demo_description/urdf/hand.stl");
    expect(resolveResourceUri("file://../meshes/tip.stl", urdfDir, none), packages / "demo_description/meshes/tip.stl");
    // absolute file://
    const std::string absolute = fs::canonical(packages / "demo_description/meshes/tip.stl").string();
    expect(resolveResourceUri("file://" + absolute, "/", none), absolute);
    // nothing there
    QVERIFY(resolveResourceUri("package://demo_description/meshes/none.stl", urdfDir, none).empty());
    QVERIFY(resolveResourceUri("package://other_description/meshes/tip.stl", urdfDir, none).empty());
}

void TestUrdf::packagePathOption()
{
    namespace fs = std::filesystem;
    const fs::path packages = fs::path(test::testDataPath("urdf/packages"));
    // a URDF far from its package finds it only through the search list
    const std::string elsewhere = "/tmp";
    QVERIFY(resolveResourceUri("package://demo_description/meshes/tip.stl", elsewhere, UrdfOptions{{}, false}).empty());
    UrdfOptions options{{packages.string()}, false};
    QVERIFY(!resolveResourceUri("package://demo_description/meshes/tip.stl", elsewhere, options).empty());
    // a root that is the package itself
    options.packagePaths = {(packages / "demo_description").string()};
    QVERIFY(!resolveResourceUri("package://demo_description/meshes/tip.stl", elsewhere, options).empty());
    QVERIFY(!resolveResourceUri("package:///meshes/tip.stl", elsewhere, options).empty());
}

void TestUrdf::rosPackagePath()
{
    const std::string packages = test::testDataPath("urdf/packages");
    qputenv("ROS_PACKAGE_PATH", QByteArray("/nonexistent:") + packages.c_str());
    QVERIFY(!resolveResourceUri("package://demo_description/meshes/tip.stl", "/tmp", UrdfOptions{}).empty());
    QVERIFY(resolveResourceUri("package://demo_description/meshes/tip.stl", "/tmp", UrdfOptions{{}, false}).empty());
    qunsetenv("ROS_PACKAGE_PATH");
    QVERIFY(resolveResourceUri("package://demo_description/meshes/tip.stl", "/tmp", UrdfOptions{}).empty());
}

void TestUrdf::geometryAndMaterials()
{
    const auto loaded = loadUrdfFile(test::testDataPath("urdf/packages/demo_description/urdf/demo.urdf"));
    QVERIFY2(loaded.ok(), loaded.ok() ? "" : loaded.error().message().c_str());
    QVERIFY(loaded->warnings.empty());
    const Model& model = *loaded->model;
    const Link& base = model.links[model.findLink("base")];
    QCOMPARE(base.visuals.size(), std::size_t(2));
    QVERIFY(base.visuals[0].geometry.type == GeometryType::Mesh);
    QVERIFY(base.visuals[0].geometry.meshPath.ends_with("Body.STL"));
    QCOMPARE(base.visuals[0].materialName, std::string("steel"));
    QVERIFY(base.visuals[0].hasColor);
    QVERIFY((base.visuals[0].color - Eigen::Vector4d(0.5, 0.55, 0.6, 1.0)).norm() < 1e-6);
    QVERIFY((base.visuals[1].color - Eigen::Vector4d(1, 0, 0, 1)).norm() < 1e-6);
    QCOMPARE(base.visuals[1].geometry.meshScale, Eigen::Vector3d(-1, 1, 1)); // mirrored
    QVERIFY((base.visuals[1].origin.translation() - Eigen::Vector3d(0, 0, 0.2)).norm() < 1e-12);
    QCOMPARE(base.collisions.size(), std::size_t(1));
    QVERIFY(base.collisions[0].geometry.type == GeometryType::Cylinder);
    QCOMPARE(base.collisions[0].geometry.size, Eigen::Vector3d(0.05, 0.1, 0.0));
    QCOMPARE(base.mass, 2.0);
    QCOMPARE(base.centerOfMass, Eigen::Vector3d(0, 0, 0.05));
    const Link& hand = model.links[model.findLink("hand")];
    QCOMPARE(hand.visuals.size(), std::size_t(3));
    QCOMPARE(hand.visuals[0].geometry.meshScale, Eigen::Vector3d(0.001, 0.001, 0.001));
    QVERIFY(hand.visuals[2].geometry.type == GeometryType::Sphere);
    QCOMPARE(model.totalMass, 2.5);
}

void TestUrdf::mimicJoints()
{
    const auto loaded = loadUrdfFile(test::testDataPath("urdf/packages/demo_description/urdf/demo.urdf"));
    QVERIFY(loaded.ok());
    const Model& model = *loaded->model;
    QCOMPARE(model.jointCount(), 3);
    QCOMPARE(model.dofCount(), 2); // the mimic is no degree of freedom
    const Joint& thumb = model.joints[model.findJoint("thumb_joint")];
    const Joint& finger = model.joints[model.findJoint("finger_joint")];
    QVERIFY(thumb.isMimic());
    QCOMPARE(thumb.dof, finger.dof);
    QCOMPARE(thumb.offset, 0.001);
    QCOMPARE(model.findDof("thumb_joint"), -1);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(2);
    q[finger.dof] = 0.02;
    QCOMPARE(model.jointValue(model.findJoint("thumb_joint"), q), 0.021);

    MARIONETTE_REQUIRE_SHARED_ROBOTS();
    const auto panda = loadUrdfFile(test::sharedRobotPath("panda/example-robot-data/robots/panda_description/urdf/panda.urdf"));
    QVERIFY(panda.ok());
    const Joint& finger2 = panda->model->joints[panda->model->findJoint("panda_finger_joint2")];
    QVERIFY(finger2.isMimic());
    QCOMPARE(panda->model->joints[finger2.mimicOf].name, std::string("panda_finger_joint1"));
}

void TestUrdf::jointLimits()
{
    const auto loaded = loadUrdfFile(test::testDataPath("urdf/packages/demo_description/urdf/demo.urdf"));
    QVERIFY(loaded.ok());
    const Model& model = *loaded->model;
    const Joint& wrist = model.joints[model.findJoint("wrist")];
    QVERIFY(wrist.type == JointType::Continuous);
    QVERIFY(!wrist.limits.bounded()); // continuous joints are unbounded
    QCOMPARE(wrist.limits.velocity, 3.0);
    QCOMPARE(wrist.limits.effort, 5.0);
    QVERIFY((wrist.axis - Eigen::Vector3d::UnitZ()).norm() < 1e-12); // normalised
    const Joint& finger = model.joints[model.findJoint("finger_joint")];
    QCOMPARE(finger.limits.lower, 0.0);
    QCOMPARE(finger.limits.upper, 0.04);
    QCOMPARE(finger.limits.velocity, 0.2);
    QCOMPARE(finger.limits.effort, 10.0);
    QCOMPARE(model.clamp(Eigen::Vector2d(5.0, 1.0))[finger.dof], 0.04);
}

void TestUrdf::preOrderTree()
{
    const auto loaded = loadUrdfFile(test::robotPath("kid/kid.urdf"));
    QVERIFY(loaded.ok());
    const Model& model = *loaded->model;
    QCOMPARE(model.links[0].name, std::string("torso"));
    for (int i = 1; i < model.linkCount(); ++i) {
        const Link& link = model.links[i];
        QVERIFY(link.parentLink < i);
        QVERIFY(link.subtreeEnd > i && link.subtreeEnd <= model.links[link.parentLink].subtreeEnd);
        QCOMPARE(model.joints[link.parentJoint].childLink, i);
        QCOMPARE(model.joints[link.parentJoint].parentLink, link.parentLink);
    }
    const int lSole = model.findLink("l_sole");
    const int rHand = model.findLink("r_hand");
    QVERIFY(lSole > 0 && rHand > 0);
    QCOMPARE(model.commonAncestor(lSole, rHand), 0);
    QVERIFY(model.isAncestorOrSelf(0, lSole));
    QVERIFY(!model.isAncestorOrSelf(rHand, lSole));
}

void TestUrdf::loopFrames()
{
    const auto loaded = loadUrdfFile(test::robotPath("rhomboid/rhomboid.urdf"));
    QVERIFY(loaded.ok());
    QCOMPARE(loaded->model->loopFrames.size(), std::size_t(1));
    const auto& loop = loaded->model->loopFrames.front();
    QCOMPARE(loop.name, std::string("rhombus"));
    QCOMPARE(loaded->model->links[loop.first].name, std::string("closing_rhombus_1"));
    QCOMPARE(loaded->model->links[loop.second].name, std::string("closing_rhombus_2"));
}

QTEST_GUILESS_MAIN(TestUrdf)
#include "test_urdf.moc"
