// Forward kinematics and Jacobians: every Jacobian against central finite differences of the
// forward kinematics, on random configurations of every bundled and every shared robot.

#include "testsupport.hpp"

#include <marionette/kinematics.hpp>
#include <marionette/urdf.hpp>

#include <QtTest>

#include <random>

using namespace marionette;

class TestKinematics : public QObject {
    Q_OBJECT

private slots:
    void jacobiansMatchFiniteDifferences_data();
    void jacobiansMatchFiniteDifferences();
    void pathTransformMatchesRootTransform();
    void turnaroundJointDoesNotMoveSiblings();
    void planarArmForwardKinematics();
    void worldPlacementHoldsAnchor();
    void reanchorKeepsNewAnchorInPlace();
    void centerOfMassIsMassWeightedMean();
};

namespace {

std::shared_ptr<const Model> load(const std::string& path)
{
    auto loaded = loadUrdfFile(path);
    if (!loaded) {
        qWarning("%s", loaded.error().message().c_str());
        return nullptr;
    }
    return loaded->model;
}

Eigen::VectorXd randomConfiguration(const Model& model, std::mt19937& random)
{
    Eigen::VectorXd q(model.dofCount());
    for (int d = 0; d < model.dofCount(); ++d) {
        const JointLimits& limits = model.joints[model.dofJoints[d]].limits;
        const double lower = std::isfinite(limits.lower) ? limits.lower : -M_PI;
        const double upper = std::isfinite(limits.upper) ? limits.upper : M_PI;
        q[d] = std::uniform_real_distribution<double>(lower, upper)(random);
    }
    return q;
}

// Rotation vector of R (axis · angle).
Eigen::Vector3d rotationVector(const Eigen::Matrix3d& rotation)
{
    const Eigen::AngleAxisd angleAxis(rotation);
    return angleAxis.angle() * angleAxis.axis();
}

double relativeError(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric)
{
    return (analytic - numeric).cwiseAbs().maxCoeff() / std::max(1.0, numeric.cwiseAbs().maxCoeff());
}

struct Checker {
    const Model& model;
    KinematicsData data{model};
    static constexpr double step = 1e-6;

    // d f(q) / d q by central differences; f writes a 3-vector from data after forward kinematics
    template <typename F>
    Eigen::Matrix3Xd numeric(const Eigen::VectorXd& q, F&& f)
    {
        Eigen::Matrix3Xd jacobian(3, model.dofCount());
        for (int d = 0; d < model.dofCount(); ++d) {
            Eigen::VectorXd plus = q, minus = q;
            plus[d] += step;
            minus[d] -= step;
            forwardKinematics(model, data, plus);
            const Eigen::Vector3d fPlus = f();
            forwardKinematics(model, data, minus);
            const Eigen::Vector3d fMinus = f();
            jacobian.col(d) = (fPlus - fMinus) / (2 * step);
        }
        forwardKinematics(model, data, q);
        return jacobian;
    }

    // ω in base: log(R(q + h) R(q − h)ᵀ) / 2h with R = ^base R_link
    Eigen::Matrix3Xd numericAngular(const Eigen::VectorXd& q, int base, int link)
    {
        Eigen::Matrix3Xd jacobian(3, model.dofCount());
        for (int d = 0; d < model.dofCount(); ++d) {
            Eigen::VectorXd plus = q, minus = q;
            plus[d] += step;
            minus[d] -= step;
            forwardKinematics(model, data, plus);
            const Eigen::Matrix3d rPlus = relativeTransform(model, data, base, link).linear();
            forwardKinematics(model, data, minus);
            const Eigen::Matrix3d rMinus = relativeTransform(model, data, base, link).linear();
            jacobian.col(d) = rotationVector(rPlus * rMinus.transpose()) / (2 * step);
        }
        forwardKinematics(model, data, q);
        return jacobian;
    }

    double check(const Eigen::VectorXd& q, int base, int link)
    {
        const int n = model.dofCount();
        const Eigen::Vector3d point(0.03, -0.02, 0.05);
        const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
        double worst = 0.0;
        forwardKinematics(model, data, q);

        Eigen::Matrix3Xd analytic(3, n);
        pointJacobian(model, data, base, link, point, analytic);
        worst = std::max(worst, relativeError(analytic, numeric(q, [&] { return Eigen::Vector3d(relativeTransform(model, data, base, link) * point); })));

        Eigen::Matrix3Xd angular(3, n);
        angularJacobian(model, data, base, link, angular);
        worst = std::max(worst, relativeError(angular, numericAngular(q, base, link)));

        axisJacobian(model, data, base, link, axis, analytic);
        worst = std::max(worst, relativeError(analytic, numeric(q, [&] { return Eigen::Vector3d(relativeTransform(model, data, base, link).linear() * axis); })));

        Eigen::Matrix<double, 6, Eigen::Dynamic> frame(6, n);
        frameJacobian(model, data, base, link, point, frame);
        pointJacobian(model, data, base, link, point, analytic);
        worst = std::max(worst, relativeError(frame.topRows<3>(), analytic));
        worst = std::max(worst, relativeError(frame.bottomRows<3>(), angular));

        centerOfMassJacobian(model, data, base, analytic);
        worst = std::max(worst, relativeError(analytic, numeric(q, [&] { return centerOfMass(model, data, base); })));
        return worst;
    }
};

} // namespace

void TestKinematics::jacobiansMatchFiniteDifferences_data()
{
    QTest::addColumn<QString>("path");
    QTest::addColumn<bool>("shared");
    QTest::addColumn<QStringList>("pairs"); // base>end pairs checked besides random ones

    QTest::newRow("planar3") << "planar3/planar3.urdf" << false << QStringList{"base>finger", "finger>base", "link2>finger"};
    QTest::newRow("two_arms") << "two_arms/two_arms.urdf" << false << QStringList{"finger_left>finger_right", "arm_left>arm_right"};
    QTest::newRow("rhomboid") << "rhomboid/rhomboid.urdf" << false << QStringList{"closing_rhombus_1>closing_rhombus_2"};
    QTest::newRow("arm6") << "arm6/arm6.urdf" << false << QStringList{"base_link>tool0", "tool0>base_link"};
    QTest::newRow("arm7") << "arm7/arm7.urdf" << false << QStringList{"base_link>tool0"};
    QTest::newRow("kid") << "kid/kid.urdf" << false << QStringList{"l_sole>r_hand", "l_sole>r_sole", "r_hand>l_sole", "torso>head"};
    QTest::newRow("wolfgang") << "wolfgang/wolfgang_description/urdf/robot.urdf" << true << QStringList{"l_sole>r_wrist", "l_sole>r_sole"};
    QTest::newRow("icub") << "icub/example-robot-data/robots/icub_description/robots/icub.urdf" << true << QStringList{"l_sole>r_hand", "r_sole>l_sole"};
    QTest::newRow("ur5") << "ur5/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf" << true << QStringList{"base_link>tool0"};
    QTest::newRow("panda") << "panda/example-robot-data/robots/panda_description/urdf/panda.urdf" << true << QStringList{"panda_link0>panda_hand", "panda_leftfinger>panda_rightfinger"};
    QTest::newRow("solo12") << "solo12/example-robot-data/robots/solo_description/robots/solo12.urdf" << true << QStringList{"FL_FOOT>HR_FOOT"};
}

void TestKinematics::jacobiansMatchFiniteDifferences()
{
    QFETCH(QString, path);
    QFETCH(bool, shared);
    QFETCH(QStringList, pairs);
    if (shared)
        MARIONETTE_REQUIRE_SHARED_ROBOTS();
    const auto model = load(shared ? test::sharedRobotPath(path) : test::robotPath(path.toUtf8().constData()));
    QVERIFY(model);

    std::vector<std::pair<int, int>> checks;
    for (const QString& pair : pairs) {
        const QStringList names = pair.split('>');
        const int base = model->findLink(names[0].toStdString());
        const int end = model->findLink(names[1].toStdString());
        QVERIFY2(base >= 0 && end >= 0, qPrintable("unknown link in " + pair));
        checks.emplace_back(base, end);
    }
    std::mt19937 random(20261213);
    std::uniform_int_distribution<int> anyLink(0, model->linkCount() - 1);
    for (int i = 0; i < 6; ++i)
        checks.emplace_back(anyLink(random), anyLink(random));

    Checker checker{*model};
    double worst = 0.0;
    for (int sample = 0; sample < 5; ++sample) {
        const Eigen::VectorXd q = randomConfiguration(*model, random);
        for (const auto& [base, end] : checks) {
            const double error = checker.check(q, base, end);
            if (error > 1e-6)
                qInfo("%s → %s: relative error %g", model->links[base].name.c_str(), model->links[end].name.c_str(), error);
            worst = std::max(worst, error);
        }
    }
    QVERIFY2(worst <= 1e-6, qPrintable(QString("worst relative error %1").arg(worst)));
}

void TestKinematics::pathTransformMatchesRootTransform()
{
    const auto model = load(test::robotPath("kid/kid.urdf"));
    QVERIFY(model);
    KinematicsData data(*model);
    std::mt19937 random(7);
    forwardKinematics(*model, data, randomConfiguration(*model, random));
    for (int a = 0; a < model->linkCount(); ++a) {
        for (int b = 0; b < model->linkCount(); ++b) {
            const Eigen::Isometry3d viaRoot = data.linkInRoot[a].inverse(Eigen::Isometry) * data.linkInRoot[b];
            const Eigen::Isometry3d alongPath = relativeTransform(*model, data, a, b);
            QVERIFY((viaRoot.matrix() - alongPath.matrix()).cwiseAbs().maxCoeff() < 1e-12);
        }
    }
}

void TestKinematics::turnaroundJointDoesNotMoveSiblings()
{
    // thesis figure 2.4: ^3T_4 does not depend on joint 2, the turnaround node's own rotation
    const auto model = load(test::robotPath("two_arms/two_arms.urdf"));
    QVERIFY(model);
    KinematicsData data(*model);
    const int left = model->findLink("arm_left");
    const int right = model->findLink("arm_right");
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model->dofCount());
    q[model->findDof("left_joint")] = 0.4;
    q[model->findDof("right_joint")] = -0.7;
    forwardKinematics(*model, data, q);
    const Eigen::Isometry3d before = relativeTransform(*model, data, left, right);
    q[model->findDof("trunk_joint")] = 1.1;
    forwardKinematics(*model, data, q);
    QVERIFY((relativeTransform(*model, data, left, right).matrix() - before.matrix()).norm() < 1e-12);
    // but moving the base's own joint changes where the right arm is seen from the base
    q[model->findDof("right_joint")] = 0.2;
    forwardKinematics(*model, data, q);
    QVERIFY((relativeTransform(*model, data, left, right).matrix() - before.matrix()).norm() > 1e-3);
    // and the trunk joint moves both arms as seen from the base link
    Eigen::Matrix3Xd jacobian(3, model->dofCount());
    pointJacobian(*model, data, left, right, Eigen::Vector3d::Zero(), jacobian);
    QCOMPARE(jacobian.col(model->findDof("trunk_joint")).norm(), 0.0);
    pointJacobian(*model, data, model->findLink("base"), right, Eigen::Vector3d::Zero(), jacobian);
    QVERIFY(jacobian.col(model->findDof("trunk_joint")).norm() > 0.1);
}

void TestKinematics::planarArmForwardKinematics()
{
    // three 1 m links about +z: at (π/2, −π/2, 0) the finger is at (2, 1, 0)
    const auto model = load(test::robotPath("planar3/planar3.urdf"));
    QVERIFY(model);
    KinematicsData data(*model);
    const Eigen::Vector3d q(M_PI / 2, -M_PI / 2, 0.0);
    forwardKinematics(*model, data, q);
    const Eigen::Vector3d finger = relativeTransform(*model, data, 0, model->findLink("finger")).translation();
    QVERIFY2((finger - Eigen::Vector3d(2, 1, 0)).norm() < 1e-12, qPrintable(QString("%1 %2 %3").arg(finger.x()).arg(finger.y()).arg(finger.z())));
    // seen from the finger, the base is where the inverse says
    const Eigen::Isometry3d back = relativeTransform(*model, data, model->findLink("finger"), 0);
    QVERIFY((back * finger - Eigen::Vector3d::Zero()).norm() < 1e-12);
}

void TestKinematics::worldPlacementHoldsAnchor()
{
    const auto model = load(test::robotPath("kid/kid.urdf"));
    QVERIFY(model);
    KinematicsData data(*model);
    const int lSole = model->findLink("l_sole");
    Anchor anchor{lSole, Eigen::Isometry3d(Eigen::Translation3d(0.1, 0.2, 0.0))};
    std::mt19937 random(3);
    for (int i = 0; i < 5; ++i) {
        forwardKinematics(*model, data, randomConfiguration(*model, random));
        placeInWorld(*model, data, anchor);
        QVERIFY((data.linkInWorld[lSole].matrix() - anchor.linkInWorld.matrix()).norm() < 1e-12);
        const Eigen::Isometry3d expected = data.linkInWorld[0] * data.linkInRoot[model->findLink("r_hand")];
        QVERIFY((data.linkInWorld[model->findLink("r_hand")].matrix() - expected.matrix()).norm() < 1e-12);
    }
}

void TestKinematics::reanchorKeepsNewAnchorInPlace()
{
    const auto model = load(test::robotPath("kid/kid.urdf"));
    QVERIFY(model);
    KinematicsData data(*model);
    const int lSole = model->findLink("l_sole");
    const int rSole = model->findLink("r_sole");
    std::mt19937 random(11);
    forwardKinematics(*model, data, randomConfiguration(*model, random));
    placeInWorld(*model, data, Anchor{lSole, Eigen::Isometry3d::Identity()});
    const Eigen::Isometry3d rSoleBefore = data.linkInWorld[rSole];
    const Anchor anchor = reanchor(data, rSole);
    QCOMPARE(anchor.link, rSole);
    // a new pose moves the left foot but not the right one
    const Eigen::Isometry3d lSoleBefore = data.linkInWorld[lSole];
    forwardKinematics(*model, data, randomConfiguration(*model, random));
    placeInWorld(*model, data, anchor);
    QVERIFY((data.linkInWorld[rSole].matrix() - rSoleBefore.matrix()).norm() < 1e-12);
    QVERIFY((data.linkInWorld[lSole].matrix() - lSoleBefore.matrix()).norm() > 1e-3);
}

void TestKinematics::centerOfMassIsMassWeightedMean()
{
    const auto model = load(test::robotPath("kid/kid.urdf"));
    QVERIFY(model);
    KinematicsData data(*model);
    std::mt19937 random(5);
    forwardKinematics(*model, data, randomConfiguration(*model, random));
    const int base = model->findLink("r_sole");
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int i = 0; i < model->linkCount(); ++i)
        sum += model->links[i].mass * (relativeTransform(*model, data, base, i) * model->links[i].centerOfMass);
    QVERIFY((centerOfMass(*model, data, base) - sum / model->totalMass).norm() < 1e-12);
}

QTEST_GUILESS_MAIN(TestKinematics)
#include "test_kinematics.moc"
