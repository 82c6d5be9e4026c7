// Automatic robot setup: every bundled and third-party robot gets the roles a person would give it,
// stands on the ground, and its default stack keeps the feet pinned and the centre of mass over
// the support polygon while a hand (or the trunk) is dragged. SRDF roles win; xacro runs.

#include "requireshared.hpp"
#include "standingcheck.hpp"
#include "testsupport.hpp"

#include <marionette/kinematics.hpp>
#include <marionette/project.hpp>
#include <marionette/setup.hpp>
#include <marionette/solver.hpp>
#include <marionette/srdf.hpp>
#include <marionette/urdf.hpp>
#include <marionette/xacro.hpp>
#ifdef MARIONETTE_HAVE_MESHES
#include <marionette/render/meshpoints.hpp>
#endif

#include <nlohmann/json.hpp>

#include <QTemporaryDir>
#include <QtTest>

namespace test = marionette::test;
using namespace marionette;

class TestSetup : public QObject {
    Q_OBJECT

private slots:
    void roles_data();
    void roles();
    void standsOnTheGround_data();
    void standsOnTheGround();
    void draggingKeepsFeetAndBalance_data();
    void draggingKeepsFeetAndBalance();
    void nearerChainFirst();
    void readyPoseKeepsTheArmsOffTheirLimits_data();
    void readyPoseKeepsTheArmsOffTheirLimits();
    void rolesRoundTripThroughAProject();
    void meshFeetStandOnTheirSoles_data();
    void meshFeetStandOnTheirSoles();
    void srdfRolesWin();
    void srdfErrorsNameThePlace();
    void xacroRunsTheUsersProgram();
    void xacroWithoutProgramSaysHowToConvert();
    void polygonInside();
};

namespace {

struct Robot {
    QString path;
    bool shared = false;
};

std::string robotFile(const Robot& robot)
{
    return robot.shared ? test::sharedRobotPath(robot.path) : robot.path.startsWith("tests:") ? test::testDataPath(robot.path.mid(6).toUtf8().constData())
                                                                                                : test::robotPath(robot.path.toUtf8().constData());
}

std::shared_ptr<const Model> loadRobot(const Robot& robot)
{
    auto loaded = loadUrdfFile(robotFile(robot));
    if (!loaded)
        qFatal("%s", loaded.error().message().c_str());
    return loaded->model;
}

// The setup as the editor and the CLI make it: meshes of every format read for the feet.
SetupOptions withMeshes()
{
    SetupOptions options;
#ifdef MARIONETTE_HAVE_MESHES
    options.readMesh = render::meshPointsReader();
#endif
    return options;
}

// m², of a convex polygon
double area(const std::vector<Eigen::Vector2d>& polygon)
{
    double twice = 0.0;
    for (std::size_t i = 0; i < polygon.size(); ++i)
        twice += polygon[i].x() * polygon[(i + 1) % polygon.size()].y() - polygon[(i + 1) % polygon.size()].x() * polygon[i].y();
    return 0.5 * std::abs(twice);
}

QString linkName(const Model& model, int link) { return link >= 0 ? QString::fromStdString(model.links[link].name) : QString(); }

QStringList linkNames(const Model& model, const std::vector<int>& links)
{
    QStringList names;
    for (const int link : links)
        names << linkName(model, link);
    return names;
}

// The legged robots of the tests: the URDF and whether it lies in ../shared/robots.
void addLeggedRows()
{
    QTest::addColumn<QString>("path");
    QTest::addColumn<bool>("shared");
    QTest::newRow("kid") << "kid/kid.urdf" << false;
    QTest::newRow("biped (hand-written)") << "tests:urdf/setup/biped.urdf" << false;
    QTest::newRow("dog (hand-written)") << "tests:urdf/setup/dog.urdf" << false;
    QTest::newRow("wolfgang") << "wolfgang/wolfgang_description/urdf/robot.urdf" << true;
    QTest::newRow("icub") << "icub/example-robot-data/robots/icub_description/robots/icub.urdf" << true;
    QTest::newRow("icub_reduced") << "icub/example-robot-data/robots/icub_description/robots/icub_reduced.urdf" << true;
    QTest::newRow("solo12") << "solo12/example-robot-data/robots/solo_description/robots/solo12.urdf" << true;
}

} // namespace

void TestSetup::roles_data()
{
    QTest::addColumn<QString>("path");
    QTest::addColumn<bool>("shared");
    QTest::addColumn<QString>("kind");
    QTest::addColumn<QString>("leftFoot");
    QTest::addColumn<QString>("rightFoot");
    QTest::addColumn<QString>("leftHand");
    QTest::addColumn<QString>("rightHand");
    QTest::addColumn<QString>("head");
    QTest::addColumn<QString>("trunk");
    QTest::addColumn<QStringList>("feet");
    QTest::addColumn<QStringList>("tools");
    QTest::addColumn<QString>("anchor");

    // bundled robots
    QTest::newRow("kid") << "kid/kid.urdf" << false << "humanoid" << "l_sole" << "r_sole" << "l_hand" << "r_hand" << "head" << "torso"
                         << QStringList{"l_sole", "r_sole"} << QStringList{"l_hand", "r_hand"} << "l_sole";
    QTest::newRow("arm6") << "arm6/arm6.urdf" << false << "arm" << "" << "" << "" << "" << "" << "" << QStringList{} << QStringList{"tool0"}
                          << "base_link";
    QTest::newRow("arm7") << "arm7/arm7.urdf" << false << "arm" << "" << "" << "" << "" << "" << "" << QStringList{} << QStringList{"tool0"}
                          << "base_link";
    QTest::newRow("planar3") << "planar3/planar3.urdf" << false << "arm" << "" << "" << "" << "" << "" << "" << QStringList{}
                             << QStringList{"finger"} << "base";
    QTest::newRow("rhomboid") << "rhomboid/rhomboid.urdf" << false << "arm" << "" << "" << "" << "" << "" << "" << QStringList{}
                              << QStringList{"finger"} << "base";
    QTest::newRow("two_arms") << "two_arms/two_arms.urdf" << false << "arm" << "" << "" << "finger_left" << "finger_right" << "" << ""
                              << QStringList{} << QStringList{"finger_left", "finger_right"} << "base";
    // written by hand for these tests, in naming conventions the detection was not tuned to
    QTest::newRow("biped (CamelCase)") << "tests:urdf/setup/biped.urdf" << false << "humanoid" << "LeftFoot" << "RightFoot" << "LeftHand"
                                       << "RightHand" << "Head" << "Hips" << QStringList{"LeftFoot", "RightFoot"}
                                       << QStringList{"LeftHand", "RightHand"} << "LeftFoot";
    QTest::newRow("dog (FL_foot)") << "tests:urdf/setup/dog.urdf" << false << "quadruped" << "" << "" << "" << "" << "" << "trunk"
                                   << QStringList{"FL_foot", "FR_foot", "RL_foot", "RR_foot"} << QStringList{} << "FL_foot";
    QTest::newRow("crane (link_N)") << "tests:urdf/setup/crane.urdf" << false << "arm" << "" << "" << "" << "" << "" << "" << QStringList{}
                                    << QStringList{"flange"} << "link_0";
    // third-party robots
    QTest::newRow("wolfgang") << "wolfgang/wolfgang_description/urdf/robot.urdf" << true << "humanoid" << "l_sole" << "r_sole" << "l_wrist"
                              << "r_wrist" << "head" << "torso" << QStringList{"r_sole", "l_sole"} << QStringList{"r_wrist", "l_wrist"}
                              << "l_sole";
    QTest::newRow("icub") << "icub/example-robot-data/robots/icub_description/robots/icub.urdf" << true << "humanoid" << "l_sole" << "r_sole"
                          << "l_hand" << "r_hand" << "head" << "root_link" << QStringList{"l_sole", "r_sole"} << QStringList{"l_hand", "r_hand"}
                          << "l_sole";
    // the reduced model fixes the neck: the head is part of the chest, no head to drag
    QTest::newRow("icub_reduced") << "icub/example-robot-data/robots/icub_description/robots/icub_reduced.urdf" << true << "humanoid" << "l_sole"
                                  << "r_sole" << "l_hand" << "r_hand" << "" << "root_link" << QStringList{"l_sole", "r_sole"}
                                  << QStringList{"l_hand", "r_hand"} << "l_sole";
    QTest::newRow("ur5") << "ur5/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf" << true << "arm" << "" << "" << "" << "" << ""
                         << "" << QStringList{} << QStringList{"tool0"} << "world";
    QTest::newRow("ur5_gripper") << "ur5/example-robot-data/robots/ur_description/urdf/ur5_gripper.urdf" << true << "arm" << "" << "" << ""
                                 << "" << "" << "" << QStringList{} << QStringList{"tool0"} << "world";
    QTest::newRow("panda") << "panda/example-robot-data/robots/panda_description/urdf/panda.urdf" << true << "arm" << "" << "" << "" << ""
                           << "" << "" << QStringList{} << QStringList{"panda_hand_tcp"} << "panda_link0";
    QTest::newRow("solo12") << "solo12/example-robot-data/robots/solo_description/robots/solo12.urdf" << true << "quadruped" << "" << "" << ""
                            << "" << "" << "base_link" << QStringList{"FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"} << QStringList{}
                            << "FL_FOOT";
}

void TestSetup::roles()
{
    QFETCH(QString, path);
    QFETCH(bool, shared);
    if (shared)
        MARIONETTE_REQUIRE_SHARED_ROBOTS();
    const auto model = loadRobot({path, shared});
    const RobotSetup setup = setupRobot(*model, nullptr, withMeshes());
    const RobotRoles& roles = setup.roles;
    QTEST(QString::fromUtf8(toString(roles.kind).data()), "kind");
    QTEST(roles.leftFoot >= 0 ? linkName(*model, roles.feet[roles.leftFoot].link) : QString(), "leftFoot");
    QTEST(roles.rightFoot >= 0 ? linkName(*model, roles.feet[roles.rightFoot].link) : QString(), "rightFoot");
    QTEST(linkName(*model, roles.leftHand), "leftHand");
    QTEST(linkName(*model, roles.rightHand), "rightHand");
    QTEST(linkName(*model, roles.head), "head");
    QTEST(linkName(*model, roles.trunk), "trunk");
    std::vector<int> feet;
    for (const Foot& foot : roles.feet)
        feet.push_back(foot.link);
    QTEST(linkNames(*model, feet), "feet");
    QTEST(linkNames(*model, roles.tools), "tools");
    QTEST(linkName(*model, setup.anchor.link), "anchor");
}

void TestSetup::standsOnTheGround_data() { addLeggedRows(); }

void TestSetup::standsOnTheGround()
{
    QFETCH(QString, path);
    QFETCH(bool, shared);
    if (shared)
        MARIONETTE_REQUIRE_SHARED_ROBOTS();
    const auto model = loadRobot({path, shared});
    const RobotSetup setup = setupRobot(*model, nullptr, withMeshes());
    KinematicsData data(*model);
    forwardKinematics(*model, data, setup.restPose);
    placeInWorld(*model, data, setup.anchor);
    // the lowest sole on the ground, every sole within 1 cm of it, the trunk above
    double lowest = 1e9;
    for (const Foot& foot : setup.roles.feet) {
        const double z = (data.linkInWorld[foot.link] * foot.soleInLink).z();
        lowest = std::min(lowest, z);
        QVERIFY2(z < 0.01, qPrintable(QString("sole of %1 at z = %2 m").arg(linkName(*model, foot.link)).arg(z)));
    }
    QVERIFY(std::abs(lowest) < 1e-9);
    QVERIFY(data.linkInWorld[setup.roles.trunk].translation().z() > 0.1);
    // the support polygon holds every sole, the centre of mass target lies inside it
    QVERIFY(!setup.supportPolygon.empty());
    for (const Foot& foot : setup.roles.feet) {
        const Eigen::Vector3d sole = data.linkInWorld[foot.link] * foot.soleInLink;
        QVERIFY(insidePolygon(setup.supportPolygon, sole.head<2>(), 1e-9));
    }
}

void TestSetup::draggingKeepsFeetAndBalance_data() { addLeggedRows(); }

void TestSetup::draggingKeepsFeetAndBalance()
{
    QFETCH(QString, path);
    QFETCH(bool, shared);
    if (shared)
        MARIONETTE_REQUIRE_SHARED_ROBOTS();
    const auto model = loadRobot({path, shared});
    const RobotSetup setup = setupRobot(*model, nullptr, withMeshes());
    const TaskStack& stack = setup.stack.stack;
    std::vector<std::string> dragged;
    for (const char* id : {"left_hand", "right_hand"})
        if (stack.find(id))
            dragged.push_back(id);
    if (dragged.empty()) {
        QVERIFY(stack.find("trunk")); // a robot without hands is dragged by its trunk
        dragged.push_back("trunk");
    }
    KinematicsData before(*model);
    forwardKinematics(*model, before, setup.restPose);
    placeInWorld(*model, before, setup.anchor);
    Solver solver(model);
    for (const std::string& id : dragged) {
        for (int axis = 0; axis < 3; ++axis) {
            for (const double step : {0.05, -0.05}) {
                TaskStack moved = stack;
                Task* task = moved.find(id);
                // 5 cm along a world axis, expressed in the task's base frame
                const Eigen::Matrix3d baseInWorld = before.linkInWorld[task->base].linear();
                task->targetPosition += baseInWorld.transpose() * (step * Eigen::Vector3d::Unit(axis));
                const auto solved = solver.solve(moved, setup.restPose, setup.stack.options);
                QVERIFY2(solved.ok(), solved.ok() ? "" : solved.error().message().c_str());
                KinematicsData after(*model);
                forwardKinematics(*model, after, solved->q);
                placeInWorld(*model, after, setup.anchor);
                const QString row = QString("%1 %2 %3 cm").arg(QString::fromStdString(id)).arg("xyz"[axis]).arg(step * 100);
                const QString failure = test::standingFailure(*model, setup.roles.feet, setup.supportPolygon, before, after);
                QVERIFY2(failure.isEmpty(), qPrintable(row + ": " + failure));
                if (id == "trunk")
                    continue; // the trunk of a quadruped has one free direction once its feet and balance are held
                // and the hand did move toward its target
                KinematicsData check(*model);
                forwardKinematics(*model, check, solved->q);
                const Eigen::Vector3d reached = relativeTransform(*model, check, task->base, task->link) * task->pointInLink;
                const Eigen::Vector3d start = relativeTransform(*model, before, task->base, task->link) * task->pointInLink;
                QVERIFY2((reached - start).dot(baseInWorld.transpose() * Eigen::Vector3d::Unit(axis)) * step > 0.0, qPrintable(row + ": did not move"));
            }
        }
    }
}

void TestSetup::nearerChainFirst()
{
    // the setup's rest pose holds a joint more firmly the farther it is from the hands and the
    // head: a drag of a hand bends the arm before it turns the hips, and the legs last
    const auto model = loadRobot({"kid/kid.urdf", false});
    const RobotSetup setup = setupRobot(*model, nullptr, withMeshes());
    const Task& rest = *setup.stack.stack.find("rest");
    const Eigen::VectorXd& w = rest.restWeights;
    QCOMPARE(int(w.size()), model->dofCount());
    auto weight = [&](const char* joint) { return w[model->findDof(joint)]; };
    QCOMPARE(weight("r_elbow"), 1.0 / 16.0);
    QCOMPARE(weight("head_pitch"), 1.0 / 16.0);
    QVERIFY(weight("r_shoulder_roll") < weight("r_shoulder_pitch"));
    QVERIFY(weight("r_shoulder_pitch") <= weight("l_hip_yaw"));
    QVERIFY(weight("l_hip_yaw") < weight("l_knee"));
    QCOMPARE(weight("l_knee"), 1.0);
    // a 7 cm drag of the right hand up, forward and out from the rest pose: the elbow does the
    // most, the hips the least
    TaskStack stack = setup.stack.stack;
    stack.find("right_hand")->targetPosition += Eigen::Vector3d(0.04, -0.03, 0.05);
    Solver solver(model);
    const auto weighted = solver.solve(stack, setup.restPose, setup.stack.options);
    stack.find("rest")->restWeights.resize(0);
    const auto unweighted = solver.solve(stack, setup.restPose, setup.stack.options);
    QVERIFY(weighted.ok() && unweighted.ok());
    QVERIFY2(weighted->status != SolveStatus::BudgetExhausted, toString(weighted->status).data());
    QVERIFY(weighted.ok() && unweighted.ok());
    const int elbow = model->findDof("r_elbow"), hip = model->findDof("l_hip_yaw");
    QVERIFY2(std::abs(weighted->q[hip]) < 0.7 * std::abs(unweighted->q[hip]),
             qPrintable(QString("hip yaw %1 rad weighted, %2 rad even").arg(weighted->q[hip]).arg(unweighted->q[hip])));
    QVERIFY(std::abs(weighted->q[elbow]) > std::abs(unweighted->q[elbow]));
}

void TestSetup::readyPoseKeepsTheArmsOffTheirLimits_data()
{
    addLeggedRows();
    QTest::newRow("arm7") << "arm7/arm7.urdf" << false;
    QTest::newRow("panda") << "panda/example-robot-data/robots/panda_description/urdf/panda.urdf" << true;
}

void TestSetup::readyPoseKeepsTheArmsOffTheirLimits()
{
    // the rest pose the setup starts from: the zero pose, with every joint between the trunk and a
    // hand, tool or the head that rests on a limit there moved 0.15 rad (at most a tenth of its
    // range) inside it, so that a drag can move it both ways; the legs as they are at zero
    QFETCH(QString, path);
    QFETCH(bool, shared);
    if (shared)
        MARIONETTE_REQUIRE_SHARED_ROBOTS();
    const auto model = loadRobot({path, shared});
    const RobotSetup setup = setupRobot(*model, nullptr, withMeshes());
    auto above = [&](const std::vector<int>& links) {
        std::vector<bool> marked(model->linkCount(), false);
        for (int link : links)
            for (; link >= 0; link = model->links[link].parentLink)
                marked[link] = true;
        return marked;
    };
    std::vector<int> effectors = setup.roles.tools, feet;
    if (setup.roles.head >= 0)
        effectors.push_back(setup.roles.head);
    for (const Foot& foot : setup.roles.feet)
        feet.push_back(foot.link);
    const std::vector<bool> carriesEffector = above(effectors), carriesFoot = above(feet);
    const Eigen::VectorXd lower = model->lowerLimits(), upper = model->upperLimits();
    const Eigen::VectorXd zero = model->clamp(Eigen::VectorXd::Zero(model->dofCount()));
    int moved = 0;
    for (const Joint& joint : model->joints) {
        if (!joint.movable() || joint.isMimic())
            continue;
        const int dof = joint.dof;
        const double q = setup.restPose[dof];
        const QString where = QString("%1 at %2 rad (limits %3 … %4)").arg(joint.name.c_str()).arg(q).arg(lower[dof]).arg(upper[dof]);
        QVERIFY2(q >= lower[dof] && q <= upper[dof], qPrintable(where));
        if (carriesEffector[joint.childLink] && !carriesFoot[joint.childLink]) {
            const double range = upper[dof] - lower[dof];
            const double margin = std::isfinite(range) ? std::min(0.15, 0.1 * range) : 0.15;
            QVERIFY2(q >= lower[dof] + margin - 1e-12 && q <= upper[dof] - margin + 1e-12, qPrintable(where));
            moved += q != zero[dof] ? 1 : 0;
        } else {
            QVERIFY2(q == zero[dof], qPrintable(where + ", moved off the zero pose"));
        }
    }
    qInfo("%d joints of the arms and neck moved off a limit", moved);
    // the default stack's targets are met at this pose: the robot starts at rest
    Solver solver(model);
    SolverOptions options = setup.stack.options;
    options.maxIterations = 0;
    const auto residuals = solver.solve(setup.stack.stack, setup.restPose, options);
    QVERIFY(residuals.ok());
    for (const TaskReport& task : residuals->tasks)
        if (task.id != "balance" && task.id != "rest")
            QVERIFY2(task.residual < 1e-9, qPrintable(QString("%1: %2").arg(task.id.c_str()).arg(task.residual)));
}

void TestSetup::rolesRoundTripThroughAProject()
{
    const auto model = loadRobot({"kid/kid.urdf", false});
    const RobotSetup setup = setupRobot(*model, nullptr, withMeshes());
    Project project;
    applySetup(*model, setup, project);
    QCOMPARE(project.anchorLink, std::string("l_sole"));
    QCOMPARE(project.contacts.size(), std::size_t(2));
    // through the project's JSON and back
    const auto roles = projectRoles(*model, project);
    QVERIFY2(roles.ok(), roles.ok() ? "" : roles.error().message().c_str());
    QCOMPARE(rolesToJson(*model, roles.value()), rolesToJson(*model, setup.roles));
    QVERIFY(roles->kind == RobotKind::Humanoid);
    // a role naming a link the robot lacks is an error naming the place
    nlohmann::json broken = project.extra["setup"];
    broken["roles"]["head"] = "no_such_link";
    const auto bad = rolesFromJson(*model, broken, "p.marionette", "setup");
    QVERIFY(!bad.ok());
    QCOMPARE(QString::fromStdString(bad.error().message()), QString("p.marionette: setup.roles.head: the robot has no link 'no_such_link'"));
}

void TestSetup::meshFeetStandOnTheirSoles_data()
{
    QTest::addColumn<QString>("path");
    QTest::addColumn<double>("minimumArea"); // m²
    // iCub's feet are COLLADA meshes: each sole a polygon of its own, the support between them an area
    QTest::newRow("icub") << "icub/example-robot-data/robots/icub_description/robots/icub.urdf" << 0.01;
    QTest::newRow("icub_reduced") << "icub/example-robot-data/robots/icub_description/robots/icub_reduced.urdf" << 0.01;
}

void TestSetup::meshFeetStandOnTheirSoles()
{
    QFETCH(QString, path);
    QFETCH(double, minimumArea);
#ifndef MARIONETTE_HAVE_MESHES
    QSKIP("built without ui/: no mesh reader for COLLADA feet");
#endif
    MARIONETTE_REQUIRE_SHARED_ROBOTS();
    const auto model = loadRobot({path, true});
    const RobotSetup setup = setupRobot(*model, nullptr, withMeshes());
    QCOMPARE(setup.roles.feet.size(), std::size_t(2));
    for (const Foot& foot : setup.roles.feet) {
        QVERIFY2(foot.flat, qPrintable(linkName(*model, foot.link)));
        QVERIFY2(foot.contactInLink.size() >= 3, qPrintable(QString("%1: %2 contact corners").arg(linkName(*model, foot.link)).arg(foot.contactInLink.size())));
        // the sole polygon lies in the sole plane
        for (const Eigen::Vector3d& corner : foot.contactInLink)
            QVERIFY(std::abs(corner.z() - foot.soleInLink.z()) < 1e-9);
    }
    for (const Warning& warning : setup.warnings)
        QVERIFY2(warning.reason.find("cannot be read for its contact") == std::string::npos, warning.message().c_str());
    QVERIFY2(area(setup.supportPolygon) > minimumArea, qPrintable(QString("support polygon of %1 m²").arg(area(setup.supportPolygon))));
    // the sole polygons are a foot's size: no more than 30 cm long
    KinematicsData data(*model);
    forwardKinematics(*model, data, setup.restPose);
    placeInWorld(*model, data, setup.anchor);
    for (const Foot& foot : setup.roles.feet) {
        double length = 0.0;
        for (const auto& a : foot.contactInLink)
            for (const auto& b : foot.contactInLink)
                length = std::max(length, (a - b).norm());
        QVERIFY2(length > 0.05 && length < 0.3, qPrintable(QString("%1 sole %2 m long").arg(linkName(*model, foot.link)).arg(length)));
        // on the ground: every corner at z = 0 (within 10 µm: iCub's sole frames are turned by
        // 3.14159 rad, not π, so the soles tilt by microradians)
        for (const auto& corner : foot.contactInLink)
            QVERIFY2(std::abs((data.linkInWorld[foot.link] * corner).z()) < 1e-5, qPrintable(QString("%1 corner %2 %3 %4 at z = %5 m").arg(linkName(*model, foot.link)).arg(corner.x()).arg(corner.y()).arg(corner.z()).arg((data.linkInWorld[foot.link] * corner).z())));
    }
    // without a mesh reader the same feet are points, as before
    const RobotSetup points = setupRobot(*model);
    QVERIFY(area(points.supportPolygon) < 1e-9);
}

void TestSetup::srdfRolesWin()
{
    const auto model = loadRobot({"tests:urdf/setup/biped.urdf", false});
    const auto srdf = readSrdfFile(test::testDataPath("urdf/setup/biped.srdf"));
    QVERIFY2(srdf.ok(), srdf.ok() ? "" : srdf.error().message().c_str());
    QCOMPARE(srdf->groups.size(), std::size_t(3));
    QCOMPARE(srdf->disabledCollisions.size(), std::size_t(2));
    QCOMPARE(srdf->disabledCollisions[0].link1, std::string("Hips"));
    QCOMPARE(srdf->disabledCollisions[0].reason, std::string("Adjacent"));
    QVERIFY(checkSrdf(*model, srdf.value(), "biped.srdf").empty());
    const RobotSetup setup = setupRobot(*model, &srdf.value());
    // the SRDF's left arm ends at the forearm, not at the hand the names suggest
    QCOMPARE(linkName(*model, setup.roles.leftHand), QString("LeftForeArm"));
    QCOMPARE(linkName(*model, setup.roles.rightHand), QString("RightHand"));
    QVERIFY(setup.stack.stack.find("left_hand"));
    QCOMPARE(setup.stack.stack.find("left_hand")->link, model->findLink("LeftForeArm"));
    QCOMPARE(setup.namedPoses.size(), std::size_t(2));
    QCOMPARE(setup.namedPoses[0].name, std::string("arms_forward"));
    QCOMPARE(setup.namedPoses[1].name, std::string("left_arm_bent"));
    // a named pose as a configuration: its joints set (rad), the others at zero
    const Eigen::VectorXd bent = namedPoseConfiguration(*model, setup.namedPoses[1]);
    QCOMPARE(bent[model->findDof("LeftShoulderPitch")], -0.4);
    QCOMPARE(bent[model->findDof("LeftShoulderRoll")], 0.3);
    QCOMPARE(bent[model->findDof("LeftElbow")], -0.8);
    QCOMPARE(bent.cwiseAbs().sum(), 1.5);
    // beyond the limits it is clamped, a joint the robot lacks is skipped
    const Eigen::VectorXd clamped = namedPoseConfiguration(*model, NamedPose{"bad", {{"LeftElbow", 1.0}, {"NoSuchJoint", 2.0}, {"LeftKnee", 3.0}}});
    QCOMPARE(clamped[model->findDof("LeftElbow")], 0.0);
    QCOMPARE(clamped[model->findDof("LeftKnee")], 2.5);
    QCOMPARE(clamped.cwiseAbs().sum(), 2.5);
    // found beside the URDF by name
    QCOMPARE(QString::fromStdString(findSrdfBeside(test::testDataPath("urdf/setup/biped.urdf"))).section('/', -1), QString("biped.srdf"));
}

void TestSetup::srdfErrorsNameThePlace()
{
    const auto bad = readSrdfString("<robot name=\"x\">\n<group name=\"arm\"><chain base_link=\"a\"/></group>\n</robot>", "x.srdf");
    QVERIFY(!bad.ok());
    QCOMPARE(QString::fromStdString(bad.error().message()), QString("x.srdf: <chain> at line 2: a chain needs base_link and tip_link"));
    const auto model = loadRobot({"kid/kid.urdf", false});
    const auto other = readSrdfString("<robot name=\"x\"><end_effector name=\"hand\" parent_link=\"gripper\"/></robot>", "x.srdf");
    QVERIFY(other.ok());
    const auto warnings = checkSrdf(*model, other.value(), "x.srdf");
    QCOMPARE(warnings.size(), std::size_t(1));
    QCOMPARE(QString::fromStdString(warnings[0].message()), QString("x.srdf: end_effector 'hand': the robot has no link 'gripper'"));
}

void TestSetup::xacroRunsTheUsersProgram()
{
    // a stand-in xacro on PATH: it substitutes $(arg name) and reports ROS_PACKAGE_PATH in a comment
    const QByteArray oldPath = qgetenv("PATH");
    qputenv("PATH", QByteArray(MARIONETTE_TEST_DATA_DIR "/xacro/bin:") + oldPath);
    UrdfOptions options;
    options.packagePaths = {"/some/packages"};
    const auto loaded = loadUrdfFile(test::testDataPath("xacro/pendulum.urdf.xacro"), options);
    const auto failing = loadUrdfFile(test::testDataPath("xacro/broken.urdf.xacro"));
    qputenv("PATH", oldPath);
    QVERIFY2(loaded.ok(), loaded.ok() ? "" : loaded.error().message().c_str());
    QCOMPARE(loaded->model->name, std::string("pendulum_from_xacro"));
    QCOMPARE(loaded->model->dofCount(), 1);
    QVERIFY(!failing.ok());
    QVERIFY2(QString::fromStdString(failing.error().message()).contains("failed: broken.urdf.xacro: undefined property 'length'"),
             failing.error().message().c_str());
}

void TestSetup::xacroWithoutProgramSaysHowToConvert()
{
    QTemporaryDir empty;
    const QByteArray oldPath = qgetenv("PATH");
    const QByteArray oldAment = qgetenv("AMENT_PREFIX_PATH");
    qputenv("PATH", empty.path().toUtf8());
    qputenv("AMENT_PREFIX_PATH", empty.path().toUtf8());
    const auto loaded = loadUrdfFile(test::testDataPath("xacro/pendulum.urdf.xacro"));
    qputenv("PATH", oldPath);
    qputenv("AMENT_PREFIX_PATH", oldAment);
    QVERIFY(!loaded.ok());
    const QString message = QString::fromStdString(loaded.error().message());
    QVERIFY2(message.contains("no 'xacro' program was found on PATH or under AMENT_PREFIX_PATH"), qPrintable(message));
    QVERIFY2(message.contains("xacro pendulum.urdf.xacro > pendulum.urdf"), qPrintable(message));
}

void TestSetup::polygonInside()
{
    const std::vector<Eigen::Vector2d> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    QVERIFY(insidePolygon(square, {0.5, 0.5}));
    QVERIFY(!insidePolygon(square, {1.1, 0.5}));
    QVERIFY(insidePolygon(square, {1.1, 0.5}, 0.2));
    const std::vector<Eigen::Vector2d> segment{{0, -0.1}, {0, 0.1}};
    QVERIFY(insidePolygon(segment, {0, 0.05}, 1e-9));
    QVERIFY(!insidePolygon(segment, {0.01, 0.05}, 1e-3));
}

QTEST_GUILESS_MAIN(TestSetup)
#include "test_setup.moc"
