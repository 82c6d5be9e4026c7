// Retargeting: each humanoid sample project carried over to the humanoids in ../shared/robots,
// checked by forward kinematics of both bakes: the feet stay pinned where the source's were, the
// hand paths, normalised by arm reach, stay within 20 % of the source's where the target follows
// them in task space, and the clip is feasible (limits, balance, residuals); the roles found, and
// the joints matched across robots by the way they move the body.

#include "testsupport.hpp"

#include <marionette/bake.hpp>
#include <marionette/feasibility.hpp>
#include <marionette/kinematics.hpp>
#include <marionette/project.hpp>
#include <marionette/retarget.hpp>
#include <marionette/roles.hpp>
#include <marionette/solver.hpp>
#include <marionette/urdf.hpp>

#include <random>
#include <set>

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
    void progressReachesTheEndAndCancels();
    void jointsMatchByHowTheyMove_data();
    void jointsMatchByHowTheyMove();
    void armReachIsTheStraightArm();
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
    for (const char* sample : {"kid_wave", "kid_kick", "kid_squat", "kid_hug"})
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
    // the source's keys, in order, and the keys added on the segments played in joint space
    std::size_t added = 0;
    for (const JointSpaceSegment& segment : report.jointSegments)
        added += segment.viaKeys.size();
    QCOMPARE(targetClip.keyframes.size(), sourceClip.keyframes.size() + added);
    for (std::size_t k = 0; k < sourceClip.keyframes.size(); ++k) {
        const Keyframe* key = targetClip.findKeyframe(sourceClip.keyframes[k].id);
        QVERIFY(key && key->time == sourceClip.keyframes[k].time);
    }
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
    // hands: displacement from the first frame over arm reach, within 0.2 of the source's at every
    // frame, plus what the report says is out of the target's reach (iCub's shoulders cannot bring
    // its hands to the hug's midline: its keys there miss by 78 mm); in the segments played in
    // joint space too, which follow the branch task space would through the keys added
    double unmet = 0.0;
    for (const UnmetTarget& miss : report.unmet)
        if (miss.clip == targetClip.id)
            unmet = std::max(unmet, miss.residual / report.targetArm);
    double worst = 0.0, worstJoint = 0.0;
    for (int f = 0; f < sourceBaked->frameCount(); ++f)
        for (const auto& [sp, tp] : {std::pair{&s.leftHand, &t.leftHand}, std::pair{&s.rightHand, &t.rightHand}}) {
            const Eigen::Vector3d a = (sp->col(f) - sp->col(0)) / report.sourceArm;
            const Eigen::Vector3d b = (tp->col(f) - tp->col(0)) / report.targetArm;
            double& bound = targetBaked->spaces[f] == InterpolationSpace::Task || sourceBaked->spaces[f] == InterpolationSpace::Joint ? worst : worstJoint;
            bound = std::max(bound, (a - b).norm());
        }
    qInfo("%s: the hand paths differ by at most %.3g arm reach in task space, %.3g in %zu segment(s) played in joint space (%zu keys added), %.3g out of reach",
          qPrintable(sample), worst, worstJoint, report.jointSegments.size(), added, unmet);
    QVERIFY2(worst <= 0.2 + unmet, qPrintable(QString("hand paths differ by %1 arm reach, %2 out of reach").arg(worst).arg(unmet)));
    QVERIFY2(worstJoint <= 0.2 + unmet, qPrintable(QString("in joint space, hand paths differ by %1 arm reach, %2 out of reach").arg(worstJoint).arg(unmet)));
    for (std::size_t k = 0; k + 1 < sourceClip.keyframes.size(); ++k) {
        const Keyframe& key = *targetClip.findKeyframe(sourceClip.keyframes[k].id);
        const bool listed = std::any_of(report.jointSegments.begin(), report.jointSegments.end(),
                                        [&](const JointSpaceSegment& g) { return g.clip == targetClip.id && g.fromKey == key.id; });
        if (key.space == InterpolationSpace::Joint && sourceClip.keyframes[k].space == InterpolationSpace::Task && !listed)
            QFAIL(qPrintable(QString("the segment from key %1 plays in joint space, but the report does not list it").arg(QString::fromStdString(key.id))));
    }

    // the retargeted clip is feasible on the target after 'check --fix-timing' (the self-collision
    // check, which reads meshes, is test_cli_motion's), at most twice as slow; at 100 Hz, as
    // 'marionette-cli check' bakes
    options.rate = 100.0;
    Clip timed = targetClip;
    auto fixed = fixTiming(project.value(), *target, timed, solverFunction(targetSolver), options);
    QVERIFY(fixed);
    qInfo("%s: played %.3g times slower", qPrintable(sample), fixed->factor);
    QVERIFY2(fixed->report.feasible(), reportToText(fixed->report).c_str());
    QVERIFY2(fixed->factor <= 2.0, qPrintable(QString("played %1 times slower").arg(fixed->factor)));
    // and the report says so
    double said = 1.0;
    for (const auto& [clip, factor] : report.slower)
        if (clip == targetClip.id)
            said = factor;
    QVERIFY2(std::abs(said - fixed->factor) <= 0.01 * fixed->factor, qPrintable(QString("the report says %1 times slower").arg(said)));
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

void TestRetarget::progressReachesTheEndAndCancels()
{
    // the hug on iCub follows the branch of every segment it plays in joint space, the long part of
    // a retarget: progress goes on through it, and a cancel there is heard
    if (!requireSharedRobots())
        QSKIP("../shared/robots is absent");
    auto source = loadProject((test::robotsDir() + "/../resources/projects/kid_hug.marionette").toStdString());
    QVERIFY(source);
    const std::string urdf = test::sharedRobotPath(icub);
    const auto target = loadQuietly(urdf);
    std::vector<std::pair<int, int>> calls;
    RetargetReport report;
    auto project = retargetProject(source->project, *source->model, target, urdf, "/tmp/retargeted.marionette", &report, 1e-3,
                                   [&](int done, int total) {
                                       calls.emplace_back(done, total);
                                       return true;
                                   });
    QVERIFY(project);
    QVERIFY(!report.jointSegments.empty());
    const int keys = int(source->project.clips.front().keyframes.size());
    QVERIFY(!calls.empty());
    QCOMPARE(calls.back(), std::make_pair(2 * keys - 1, 2 * keys - 1)); // every key, then every segment
    for (std::size_t i = 1; i < calls.size(); ++i)
        QVERIFY(calls[i].first >= calls[i - 1].first && calls[i].second == calls.front().second);
    const auto afterKeys = std::count_if(calls.begin(), calls.end(), [&](const std::pair<int, int>& call) { return call.first >= keys; });
    QVERIFY2(afterKeys > keys, "progress stands still while the segments are followed");

    // cancelled after the first segment followed: no project, the reason said
    auto cancelled = retargetProject(source->project, *source->model, target, urdf, "/tmp/retargeted.marionette", nullptr, 1e-3,
                                     [&](int done, int) { return done <= keys + 1; });
    QVERIFY(!cancelled);
    QVERIFY2(QString::fromStdString(cancelled.error().message()).contains("cancelled"), cancelled.error().message().c_str());
}

QTEST_GUILESS_MAIN(TestRetarget)
#include "test_retarget.moc"

void TestRetarget::jointsMatchByHowTheyMove_data()
{
    QTest::addColumn<QString>("robot");
    QTest::addColumn<QString>("kidJoint");
    QTest::addColumn<QString>("joint");
    QTest::addColumn<double>("sign");
    // iCub's hips and knees bend about -y where the kid's bend about +y; its ankles turn as the kid's
    QTest::newRow("icub knee") << QString(icub) << "l_knee" << "l_knee" << -1.0;
    QTest::newRow("icub hip pitch") << QString(icub) << "r_hip_pitch" << "r_hip_pitch" << -1.0;
    QTest::newRow("icub ankle pitch") << QString(icub) << "l_ankle_pitch" << "l_ankle_pitch" << 1.0;
    QTest::newRow("icub neck (by place)") << QString(icub) << "head_pitch" << "neck_pitch" << -1.0;
    // Wolfgang names its joints otherwise, and its knees bend opposite ways on the two sides
    QTest::newRow("wolfgang left knee") << QString(wolfgang) << "l_knee" << "LKnee" << 1.0;
    QTest::newRow("wolfgang right knee") << QString(wolfgang) << "r_knee" << "RKnee" << -1.0;
    QTest::newRow("wolfgang elbow") << QString(wolfgang) << "l_elbow" << "LElbow" << -1.0;
    QTest::newRow("wolfgang head") << QString(wolfgang) << "head_yaw" << "HeadPan" << 1.0;
}

void TestRetarget::jointsMatchByHowTheyMove()
{
    QFETCH(QString, robot);
    QFETCH(QString, kidJoint);
    QFETCH(QString, joint);
    QFETCH(double, sign);
    if (!requireSharedRobots())
        QSKIP("../shared/robots is absent");
    const auto kid = loadQuietly(test::robotPath("kid/kid.urdf"));
    const auto target = loadQuietly(test::sharedRobotPath(robot));
    const std::vector<JointMatch> matches = matchJoints(*kid, bodyRoles(*kid), *target, bodyRoles(*target));
    QCOMPARE(int(matches.size()), kid->dofCount());
    const JointMatch& match = matches[kid->findDof(kidJoint.toStdString())];
    QVERIFY2(match.dof >= 0, "no counterpart");
    QCOMPARE(QString::fromStdString(target->joints[target->dofJoints[match.dof]].name), joint);
    QCOMPARE(match.sign, sign);
    // every kid joint has one, and no target joint serves two
    std::set<int> used;
    for (const JointMatch& m : matches) {
        QVERIFY(m.dof >= 0);
        QVERIFY(used.insert(m.dof).second);
    }
}

void TestRetarget::armReachIsTheStraightArm()
{
    if (!requireSharedRobots())
        QSKIP("../shared/robots is absent");
    // iCub's arm segments sum to 0.306 m, but their sideways offsets keep the hand within 0.291 m
    // of the shoulder: the reach is how far the hand gets, no random pose inside the limits further
    const auto model = loadQuietly(test::sharedRobotPath(icub));
    const BodyRoles roles = bodyRoles(*model);
    const double reach = armReach(*model, roles);
    KinematicsData data(*model);
    std::mt19937 random(7);
    double farthest = 0.0;
    for (int sample = 0; sample < 4000; ++sample) {
        Eigen::VectorXd q(model->dofCount());
        for (int d = 0; d < q.size(); ++d) {
            const JointLimits& limits = model->joints[model->dofJoints[d]].limits;
            q[d] = std::uniform_real_distribution<double>(std::max(limits.lower, -M_PI), std::min(limits.upper, M_PI))(random);
        }
        forwardKinematics(*model, data, q);
        for (const int hand : {roles.leftHand, roles.rightHand})
            farthest = std::max(farthest, (data.linkInRoot[hand].translation() - data.linkInRoot[shoulderOf(*model, roles, hand)].translation()).norm());
    }
    QVERIFY2(farthest <= reach + 1e-3, qPrintable(QString("a pose reaches %1 m, the reach is %2 m").arg(farthest).arg(reach)));
    QVERIFY2(reach <= farthest + 0.005, qPrintable(QString("the reach %1 m is beyond the farthest sampled %2 m").arg(reach).arg(farthest)));
}
