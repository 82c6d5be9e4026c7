// Retargeting: each humanoid sample project carried over to the humanoids in ../shared/robots,
// checked by forward kinematics of both bakes: the feet stay pinned where the source's were and
// the hand paths, normalised by arm reach, stay within 20 % of the source's; the roles found.

#include "testsupport.hpp"

#include <marionette/bake.hpp>
#include <marionette/kinematics.hpp>
#include <marionette/project.hpp>
#include <marionette/retarget.hpp>
#include <marionette/roles.hpp>
#include <marionette/solver.hpp>
#include <marionette/urdf.hpp>

#include <QProcessEnvironment>
#include <QtTest>

using namespace marionette;

class TestRetarget : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }
    void rolesOfHumanoids_data();
    void rolesOfHumanoids();
    void samplesOnOtherHumanoids_data();
    void samplesOnOtherHumanoids();
    void armIsNotRetargeted();
};

namespace {

const char* wolfgang = "wolfgang/wolfgang_description/urdf/robot.urdf";
const char* icub = "icub/example-robot-data/robots/icub_description/robots/icub.urdf";

bool requireSharedRobots()
{
    if (test::haveSharedRobots())
        return true;
    if (QProcessEnvironment::systemEnvironment().value("CI") == "true")
        qFatal("../shared/robots is missing");
    return false;
}

std::shared_ptr<const Model> loadQuietly(const std::string& path)
{
    auto loaded = loadUrdfFile(path);
    if (!loaded)
        qFatal("%s", loaded.error().message().c_str());
    return loaded->model;
}

struct Paths {
    // in the trunk's frame, its axes turned onto the anchor sole's at the zero pose (forward, left,
    // up on every humanoid: a trunk's own axes differ from robot to robot), m
    Eigen::Matrix3Xd leftHand, rightHand;
    Eigen::Matrix3Xd otherFoot;           // the other sole in the anchor sole's frame, m
};

Paths pathsOf(const Model& model, const Project& project, const BakedClip& baked)
{
    const BodyRoles roles = bodyRoles(model);
    const int anchor = model.findLink(project.anchorLink);
    const int other = anchor == roles.leftFoot ? roles.rightFoot : roles.leftFoot;
    Paths paths{Eigen::Matrix3Xd(3, baked.frameCount()), Eigen::Matrix3Xd(3, baked.frameCount()), Eigen::Matrix3Xd(3, baked.frameCount())};
    KinematicsData data(model);
    forwardKinematics(model, data, model.clamp(Eigen::VectorXd::Zero(model.dofCount())));
    const Eigen::Matrix3d aligned = relativeTransform(model, data, anchor, roles.trunk).linear();
    for (int f = 0; f < baked.frameCount(); ++f) {
        forwardKinematics(model, data, baked.positions.col(f));
        paths.leftHand.col(f) = aligned * relativeTransform(model, data, roles.trunk, roles.leftHand).translation();
        paths.rightHand.col(f) = aligned * relativeTransform(model, data, roles.trunk, roles.rightHand).translation();
        paths.otherFoot.col(f) = relativeTransform(model, data, anchor, other).translation();
    }
    return paths;
}

} // namespace

void TestRetarget::rolesOfHumanoids_data()
{
    QTest::addColumn<QString>("robot");
    QTest::addColumn<bool>("shared");
    QTest::addColumn<QString>("expected"); // left foot, right foot, left hand, right hand, head, trunk
    QTest::newRow("kid") << "kid/kid.urdf" << false << "l_sole r_sole l_hand r_hand head torso";
    QTest::newRow("wolfgang") << wolfgang << true << "l_sole r_sole l_wrist r_wrist head torso";
    // the hands are seen from what both arms hang from: iCub's chest, above its three torso joints
    QTest::newRow("icub") << icub << true << "l_sole r_sole l_hand r_hand head chest";
}

void TestRetarget::rolesOfHumanoids()
{
    QFETCH(QString, robot);
    QFETCH(bool, shared);
    QFETCH(QString, expected);
    if (shared && !requireSharedRobots())
        QSKIP("../shared/robots is absent");
    const auto model = loadQuietly(shared ? test::sharedRobotPath(robot) : test::robotPath(robot.toUtf8().constData()));
    const BodyRoles roles = bodyRoles(*model);
    QVERIFY(roles.isHumanoid() && roles.head >= 0);
    QStringList found;
    for (const int link : {roles.leftFoot, roles.rightFoot, roles.leftHand, roles.rightHand, roles.head, roles.trunk})
        found << QString::fromStdString(model->links[link].name);
    QCOMPARE(found.join(' '), expected);
    QVERIFY(legLength(*model, roles) > 0.1 && armReach(*model, roles) > 0.1);
}

void TestRetarget::samplesOnOtherHumanoids_data()
{
    QTest::addColumn<QString>("sample");
    QTest::addColumn<QString>("robot");
    for (const char* sample : {"kid_wave", "kid_kick", "kid_squat"})
        for (const auto& [name, path] : {std::pair{"wolfgang", wolfgang}, std::pair{"icub", icub}})
            QTest::addRow("%s on %s", sample, name) << QString(sample) << QString(path);
}

void TestRetarget::samplesOnOtherHumanoids()
{
    QFETCH(QString, sample);
    QFETCH(QString, robot);
    if (!requireSharedRobots())
        QSKIP("../shared/robots is absent");
    auto source = loadProject((test::robotsDir() + "/../resources/projects/" + sample + ".marionette").toStdString());
    QVERIFY2(source, source ? "" : source.error().message().c_str());
    const std::string urdf = test::sharedRobotPath(robot);
    const auto target = loadQuietly(urdf);
    RetargetReport report;
    auto project = retargetProject(source->project, *source->model, target, urdf, "/tmp/retargeted.marionette", &report);
    QVERIFY2(project, project ? "" : project.error().message().c_str());
    int sourceKeys = 0;
    for (const Clip& clip : source->project.clips)
        sourceKeys += int(clip.keyframes.size());
    QCOMPARE(report.keys, sourceKeys); // every key re-solved
    QCOMPARE(project->clips.size(), source->project.clips.size());

    const Clip& sourceClip = source->project.clips.front();
    const Clip& targetClip = project->clips.front();
    QCOMPARE(targetClip.keyframes.size(), sourceClip.keyframes.size());
    Solver sourceSolver(source->model), targetSolver(target);
    BakeOptions options;
    options.rate = 30.0;
    auto sourceBaked = bakeClip(source->project, *source->model, sourceClip, solverFunction(sourceSolver), options);
    auto targetBaked = bakeClip(project.value(), *target, targetClip, solverFunction(targetSolver), options);
    QVERIFY(sourceBaked && targetBaked);
    QCOMPARE(targetBaked->frameCount(), sourceBaked->frameCount());

    const Paths s = pathsOf(*source->model, source->project, sourceBaked.value());
    const Paths t = pathsOf(*target, project.value(), targetBaked.value());
    // feet: where the source's other foot stood still, the target's does too
    for (int f = 1; f < sourceBaked->frameCount(); ++f) {
        const bool sourceStill = (s.otherFoot.col(f) - s.otherFoot.col(f - 1)).norm() < 1e-5;
        if (sourceStill)
            QVERIFY2((t.otherFoot.col(f) - t.otherFoot.col(f - 1)).norm() < 1e-3, qPrintable(QString("the other foot slides at frame %1").arg(f)));
    }
    // hands: displacement from the first frame over arm reach, within 0.2 of the source's
    double worst = 0.0;
    for (int f = 0; f < sourceBaked->frameCount(); ++f)
        for (const auto& [sp, tp] : {std::pair{&s.leftHand, &t.leftHand}, std::pair{&s.rightHand, &t.rightHand}}) {
            const Eigen::Vector3d a = (sp->col(f) - sp->col(0)) / report.sourceArm;
            const Eigen::Vector3d b = (tp->col(f) - tp->col(0)) / report.targetArm;
            worst = std::max(worst, (a - b).norm());
        }
    qInfo("%s: the hand paths differ by at most %.3g arm reach", qPrintable(sample), worst);
    QVERIFY2(worst <= 0.2, qPrintable(QString("hand paths differ by %1 arm reach").arg(worst)));
}

void TestRetarget::armIsNotRetargeted()
{
    auto source = loadProject((test::robotsDir() + "/../resources/projects/arm7_square.marionette").toStdString());
    QVERIFY(source);
    const auto kid = loadQuietly(test::robotPath("kid/kid.urdf"));
    auto project = retargetProject(source->project, *source->model, kid, test::robotPath("kid/kid.urdf"), "/tmp/x.marionette");
    QVERIFY(!project);
    QVERIFY2(QString::fromStdString(project.error().message()).contains("only humanoids are retargeted"), project.error().message().c_str());
}

QTEST_GUILESS_MAIN(TestRetarget)
#include "test_retarget.moc"
