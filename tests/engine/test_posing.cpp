// Mirroring poses: pairs from names, signs from axes, and the mirror image in space.

#include "testsupport.hpp"

#include <marionette/kinematics.hpp>
#include <marionette/posing.hpp>
#include <marionette/urdf.hpp>

#include <QtTest>

#include <random>

using namespace marionette;

class TestPosing : public QObject {
    Q_OBJECT

private slots:
    void mirroredNames_data();
    void mirroredNames();
    void humanoidPairs();
    void mirrorIsASpatialReflection_data();
    void mirrorIsASpatialReflection();
    void editedPairs();
};

void TestPosing::mirroredNames_data()
{
    QTest::addColumn<QString>("name");
    QTest::addColumn<QString>("mirrored");
    QTest::newRow("l_ prefix") << "l_hip_pitch" << "r_hip_pitch";
    QTest::newRow("r_ prefix") << "r_knee" << "l_knee";
    QTest::newRow("suffix") << "ankle_roll_l" << "ankle_roll_r";
    QTest::newRow("capital suffix") << "HipYaw_R" << "HipYaw_L";
    QTest::newRow("word") << "left_elbow" << "right_elbow";
    QTest::newRow("capital word") << "LeftShoulderPitch" << "RightShoulderPitch";
    QTest::newRow("inside") << "arm_l_wrist" << "arm_r_wrist";
    QTest::newRow("leading capital") << "LShoulderRoll" << "RShoulderRoll";
    QTest::newRow("no side") << "head_yaw" << "head_yaw";
    QTest::newRow("a word that starts with L") << "Lift" << "Lift";
}

void TestPosing::mirroredNames()
{
    QFETCH(QString, name);
    QFETCH(QString, mirrored);
    QCOMPARE(QString::fromStdString(mirroredName(name.toStdString())), mirrored);
}

void TestPosing::humanoidPairs()
{
    const auto loaded = loadUrdfFile(test::robotPath("kid/kid.urdf"));
    QVERIFY(loaded.ok());
    const Model& model = *loaded->model;
    const MirrorMap map = detectMirrorMap(model);
    QCOMPARE(mirrorPairs(model, map).size(), std::size_t(9)); // 3 per arm, 6 per leg
    QCOMPARE(map.partner[model.findDof("l_knee")], model.findDof("r_knee"));
    QCOMPARE(map.partner[model.findDof("head_yaw")], model.findDof("head_yaw"));
    QCOMPARE(map.sign[model.findDof("head_yaw")], -1.0); // a yaw on the plane turns the other way
    QCOMPARE(map.sign[model.findDof("head_pitch")], 1.0);
}

void TestPosing::mirrorIsASpatialReflection_data()
{
    QTest::addColumn<QString>("path");
    QTest::addColumn<QStringList>("pairs"); // link pairs that must mirror
    QTest::newRow("kid") << QString::fromStdString(test::robotPath("kid/kid.urdf")) << QStringList{"l_hand", "r_hand", "l_sole", "r_sole"};
    if (test::useSharedRobots())
        QTest::newRow("icub") << QString::fromStdString(test::sharedRobotPath("icub/example-robot-data/robots/icub_description/robots/icub.urdf"))
                              << QStringList{"l_sole", "r_sole"};
}

void TestPosing::mirrorIsASpatialReflection()
{
    QFETCH(QString, path);
    QFETCH(QStringList, pairs);
    const auto loaded = loadUrdfFile(path.toStdString());
    QVERIFY(loaded.ok());
    const Model& model = *loaded->model;
    const MirrorMap map = detectMirrorMap(model);
    KinematicsData data(model);
    std::mt19937 random(4);
    // a random pose inside the limits that are symmetric for both partners
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dofCount());
    for (int d = 0; d < model.dofCount(); ++d)
        q[d] = std::uniform_real_distribution<double>(-0.3, 0.3)(random);
    q = model.clamp(q);
    const Eigen::VectorXd mirrored = mirrorPose(model, map, q);
    forwardKinematics(model, data, q);
    std::vector<Eigen::Vector3d> before;
    for (const QString& name : pairs)
        before.push_back(data.linkInRoot[model.findLink(name.toStdString())].translation());
    forwardKinematics(model, data, mirrored);
    for (int i = 0; i + 1 < pairs.size(); i += 2) {
        // the left link now stands where the right one stood, reflected, and vice versa
        const Eigen::Vector3d left = data.linkInRoot[model.findLink(pairs[i].toStdString())].translation();
        const Eigen::Vector3d right = data.linkInRoot[model.findLink(pairs[i + 1].toStdString())].translation();
        const Eigen::Vector3d reflectedRight(before[i + 1].x(), -before[i + 1].y(), before[i + 1].z());
        const Eigen::Vector3d reflectedLeft(before[i].x(), -before[i].y(), before[i].z());
        QVERIFY2((left - reflectedRight).norm() < 1e-3, qPrintable(pairs[i]));
        QVERIFY2((right - reflectedLeft).norm() < 1e-3, qPrintable(pairs[i + 1]));
    }
}

void TestPosing::editedPairs()
{
    const auto loaded = loadUrdfFile(test::robotPath("kid/kid.urdf"));
    QVERIFY(loaded.ok());
    const Model& model = *loaded->model;
    const MirrorMap map = mirrorMapFromPairs(model, {{"l_elbow", "r_elbow"}, {"no_such", "r_knee"}});
    QCOMPARE(map.partner[model.findDof("l_elbow")], model.findDof("r_elbow"));
    QCOMPARE(map.partner[model.findDof("l_knee")], model.findDof("l_knee")); // not paired here
    QCOMPARE(map.partner[model.findDof("r_knee")], model.findDof("r_knee"));
}

QTEST_GUILESS_MAIN(TestPosing)
#include "test_posing.moc"
