// The kinematics allocate nothing once the model and its workspace exist (STYLE.md point 2).

#include "allocationcounter.hpp"
#include "testsupport.hpp"

#include <marionette/kinematics.hpp>
#include <marionette/urdf.hpp>

#include <QtTest>

using namespace marionette;

class TestAllocations : public QObject {
    Q_OBJECT

private slots:
    void counterSeesAllocations();
    void kinematicsAllocateNothing();
};

void TestAllocations::counterSeesAllocations()
{
    // the counter itself must work, or the test below could not fail
    test::AllocationScope scope;
    auto* vector = new std::vector<double>(100);
    delete vector;
    QCOMPARE(scope.count(), 2L);
}

void TestAllocations::kinematicsAllocateNothing()
{
    const auto loaded = loadUrdfFile(test::robotPath("kid/kid.urdf"));
    QVERIFY(loaded.ok());
    const Model& model = *loaded->model;
    KinematicsData data(model);
    const int n = model.dofCount();
    Eigen::VectorXd q = Eigen::VectorXd::Constant(n, 0.1);
    Eigen::Matrix<double, 6, Eigen::Dynamic> frame(6, n);
    Eigen::Matrix3Xd jacobian(3, n);
    const int lSole = model.findLink("l_sole");
    const int rHand = model.findLink("r_hand");
    const Anchor anchor{lSole, Eigen::Isometry3d::Identity()};

    test::AllocationScope scope;
    for (int i = 0; i < 10; ++i) {
        q[i % n] += 0.01;
        forwardKinematics(model, data, q);
        placeInWorld(model, data, anchor);
        frameJacobian(model, data, lSole, rHand, Eigen::Vector3d::Zero(), frame);
        pointJacobian(model, data, lSole, rHand, Eigen::Vector3d(0.01, 0, 0), jacobian);
        angularJacobian(model, data, lSole, rHand, jacobian);
        axisJacobian(model, data, lSole, rHand, Eigen::Vector3d::UnitZ(), jacobian);
        const Eigen::Vector3d com = centerOfMass(model, data, lSole);
        centerOfMassJacobian(model, data, lSole, jacobian);
        const Eigen::Isometry3d relative = relativeTransform(model, data, lSole, rHand);
        QVERIFY(std::isfinite(com.x() + relative.translation().x()));
    }
    QCOMPARE(scope.count(), 0L);
}

QTEST_GUILESS_MAIN(TestAllocations)
#include "test_allocations.moc"
