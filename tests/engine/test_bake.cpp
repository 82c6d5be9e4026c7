// Baking and the feasibility check on the sample motions: every sample is feasible, a pinned foot
// does not slide in task space, bakes are deterministic, a too-fast clip fails and passes after
// the timing fix, a kick keeps the centre of mass over the support foot.

#include "sample_projects.hpp"
#include "testsupport.hpp"

#include <marionette/collision.hpp>
#include <marionette/feasibility.hpp>
#include <marionette/kinematics.hpp>
#include <marionette/trajectory_io.hpp>

#include <QtTest>

using namespace marionette;

class TestBake : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }
    void samplesAreFeasible_data();
    void samplesAreFeasible();
    void pinnedFootDoesNotSlide();
    void bakeIsDeterministic();
    void tooFastClipFailsThenTimingFixPasses_data();
    void tooFastClipFailsThenTimingFixPasses();
    void kickKeepsTheCentreOfMassOverTheSupportFoot();
    void violationsAreIntervals();
    void supportPolygonGeometry();
};

namespace {

using Builder = samples::Sample (*)(const std::string&, const std::string&);

Builder builder(const QString& name)
{
    if (name == "kid_wave")
        return samples::kidWave;
    if (name == "kid_squat")
        return samples::kidSquat;
    if (name == "kid_kick")
        return samples::kidKick;
    if (name == "kid_hug")
        return samples::kidHug;
    return samples::arm7Square;
}

samples::Sample build(const QString& name)
{
    return builder(name)(test::robotsDir().toStdString(), "/tmp/marionette-sample.marionette");
}

BakedClip bake(const samples::Sample& sample, const Clip& clip, double rate = 100.0)
{
    Solver solver(sample.model);
    BakeOptions options;
    options.rate = rate;
    auto baked = bakeClip(sample.project, *sample.model, clip, solverFunction(solver), options);
    if (!baked)
        qFatal("%s", baked.error().message().c_str());
    return std::move(baked.value());
}

} // namespace

void TestBake::samplesAreFeasible_data()
{
    QTest::addColumn<QString>("name");
    for (const char* name : {"kid_wave", "kid_squat", "kid_kick", "arm7_square", "kid_hug"})
        QTest::newRow(name) << name;
}

void TestBake::samplesAreFeasible()
{
    QFETCH(QString, name);
    const samples::Sample sample = build(name);
    const BakedClip baked = bake(sample, sample.project.clips.front());
    std::vector<Warning> warnings;
    const auto collision = projectCollisionModel(sample.project, *sample.model, "/tmp/marionette-sample.marionette", {}, warnings); // primitives only: no mesh reader
    QVERIFY(collision);
    const FeasibilityReport report = checkFeasibility(sample.project, *sample.model, baked, &collision.value());
    QVERIFY2(report.feasible(), reportToText(report).c_str());
    QVERIFY(report.worstTaskResidual < 1e-3);
    QVERIFY(report.collisionChecked && report.smallestCollisionDistance > 0);
    if (name == "kid_hug") // the hands come close to the body
        QVERIFY2(report.smallestCollisionDistance < 0.03, reportToText(report).c_str());
    if (name.startsWith("kid"))
        QVERIFY(report.balanceChecked && report.smallestSupportDistance > 0.01);
}

void TestBake::pinnedFootDoesNotSlide()
{
    const samples::Sample sample = build("kid_wave");
    const Model& model = *sample.model;
    const BakedClip baked = bake(sample, sample.project.clips.front());
    QVERIFY(baked.solves == baked.frameCount()); // task space throughout
    const Task& pin = *sample.project.stack.stack.find("pin_r_sole");
    KinematicsData data(model);
    const Anchor anchor{model.findLink("l_sole"), Eigen::Isometry3d::Identity()};
    double worst = 0.0;
    Eigen::Vector3d start;
    for (int f = 0; f < baked.frameCount(); ++f) {
        forwardKinematics(model, data, baked.positions.col(f));
        placeInWorld(model, data, anchor);
        const Eigen::Vector3d sole = data.linkInWorld[pin.link].translation();
        if (f == 0)
            start = sole;
        worst = std::max(worst, (sole - pin.targetPosition).norm());
        worst = std::max(worst, (sole - start).norm());
    }
    QVERIFY2(worst <= 1e-6, qPrintable(QString("the pinned foot moved %1 m").arg(worst)));
    // and the waving hand did move
    QVERIFY((baked.positions.col(120) - baked.positions.col(0)).norm() > 0.5);
}

void TestBake::bakeIsDeterministic()
{
    const samples::Sample sample = build("kid_kick");
    const Clip& clip = sample.project.clips.front();
    BakeOptions options;
    options.rate = 50.0;
    Solver reused(sample.model);
    auto a = bakeClip(sample.project, *sample.model, clip, solverFunction(reused), options);
    auto b = bakeClip(sample.project, *sample.model, clip, solverFunction(reused), options); // the same solver again
    const BakedClip c = bake(sample, clip, 50.0);                                            // a fresh one
    QVERIFY(a && b);
    const TrajectoryWriter* writer = writerForPath("x.json");
    const std::string bytes = writer->encode("x.json", *sample.model, a.value())->front().bytes;
    QVERIFY(writer->encode("x.json", *sample.model, b.value())->front().bytes == bytes);
    QVERIFY(writer->encode("x.json", *sample.model, c)->front().bytes == bytes);
}

void TestBake::tooFastClipFailsThenTimingFixPasses_data()
{
    QTest::addColumn<QString>("name");
    QTest::addColumn<double>("speed");
    QTest::newRow("joint space squat ×6") << "kid_squat" << 6.0;
    QTest::newRow("task space wave ×5") << "kid_wave" << 5.0;
}

void TestBake::tooFastClipFailsThenTimingFixPasses()
{
    QFETCH(QString, name);
    QFETCH(double, speed);
    samples::Sample sample = build(name);
    Clip& clip = sample.project.clips.front();
    clip.speed = speed;
    const BakedClip fast = bake(sample, clip);
    const FeasibilityReport before = checkFeasibility(sample.project, *sample.model, fast);
    QVERIFY(!before.feasible());
    QVERIFY(before.onlyTiming());
    QVERIFY(before.timingFactor > 1.2);
    const auto velocity = std::find_if(before.violations.begin(), before.violations.end(),
                                       [](const Violation& v) { return v.kind == ViolationKind::VelocityLimit || v.kind == ViolationKind::AccelerationLimit; });
    QVERIFY(velocity != before.violations.end());
    QVERIFY(velocity->worstValue > velocity->limit);
    QVERIFY(reportToText(before).find("times slower") != std::string::npos);

    Solver solver(sample.model);
    BakeOptions options;
    options.rate = 100.0;
    auto fixed = fixTiming(sample.project, *sample.model, clip, solverFunction(solver), options);
    QVERIFY(fixed);
    QVERIFY2(fixed->report.feasible(), reportToText(fixed->report).c_str());
    QVERIFY(fixed->factor >= before.timingFactor);
    // not much more than needed (solved frames' derivatives are finite differences, so a little)
    QVERIFY2(fixed->factor < before.timingFactor * 1.3, qPrintable(QString("%1 vs %2").arg(fixed->factor).arg(before.timingFactor)));
    QCOMPARE(clip.speed, speed / fixed->factor);
    QVERIFY(std::abs(fixed->baked.duration() - fast.duration() * fixed->factor) < 0.02);
}

void TestBake::kickKeepsTheCentreOfMassOverTheSupportFoot()
{
    const samples::Sample sample = build("kid_kick");
    const Model& model = *sample.model;
    const BakedClip baked = bake(sample, sample.project.clips.front());
    QCOMPARE(baked.frameCount(), 1001);
    const int pin = 0, foot = 2;
    QCOMPARE(QString::fromStdString(baked.taskIds[pin]), QString("pin_l_sole"));
    KinematicsData data(model);
    const int frame = 380; // 3.8 s: the kick, on the right foot only
    QVERIFY(std::isnan(baked.residuals(pin, frame)));
    QVERIFY(!std::isnan(baked.residuals(foot, frame)));
    forwardKinematics(model, data, baked.positions.col(frame));
    const Eigen::Vector3d com = centerOfMass(model, data, model.findLink("r_sole"));
    QVERIFY2(com.head<2>().norm() < 1e-4, qPrintable(QString("com %1 %2").arg(com.x()).arg(com.y())));
    const Eigen::Vector3d lFoot = relativeTransform(model, data, model.findLink("r_sole"), model.findLink("l_sole")).translation();
    QVERIFY(lFoot.z() > 0.04); // the foot is off the ground
}

void TestBake::violationsAreIntervals()
{
    samples::Sample sample = build("kid_squat");
    // a tighter soft limit on the knees than the squat reaches: the deep parts violate it
    Eigen::VectorXd upper = sample.model->upperLimits();
    upper[sample.model->findDof("l_knee")] = 1.2;
    sample.project.stack.options.lowerLimits = sample.model->lowerLimits();
    sample.project.stack.options.upperLimits = upper;
    const BakedClip baked = bake(sample, sample.project.clips.front());
    const FeasibilityReport report = checkFeasibility(sample.project, *sample.model, baked);
    std::vector<Violation> knee;
    for (const Violation& v : report.violations)
        if (v.kind == ViolationKind::PositionLimit && v.subject == "l_knee")
            knee.push_back(v);
    QCOMPARE(knee.size(), std::size_t(2)); // two squats, two intervals
    QCOMPARE(knee[0].limit, 1.2);
    QVERIFY(std::abs(knee[0].worstValue - 1.6) < 1e-9);
    QVERIFY(std::abs(knee[0].worstFrame / 100.0 - 1.5) < 1e-9);
    QVERIFY(knee[0].startTime < 1.5 && knee[0].endTime > 1.5 && knee[0].endTime < 3.0);
    const nlohmann::json json = reportToJson(report);
    QCOMPARE(json["feasible"].get<bool>(), false);
    QCOMPARE(QString::fromStdString(json["violations"][0]["kind"]), QString("position_limit"));
}

void TestBake::supportPolygonGeometry()
{
    const auto hull = convexHull({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {1, 0}});
    QCOMPARE(hull.size(), std::size_t(4));
    QCOMPARE(signedDistanceInside(hull, {0.5, 0.5}), 0.5);
    QCOMPARE(signedDistanceInside(hull, {0.5, 0.9}), 0.1 + 0 * 0.0 + (0.9 - 0.9));
    QVERIFY(std::abs(signedDistanceInside(hull, {0.5, 1.2}) + 0.2) < 1e-12);
    QVERIFY(std::abs(signedDistanceInside(hull, {2, 2}) + std::sqrt(2.0)) < 1e-12);
}

QTEST_GUILESS_MAIN(TestBake)
#include "test_bake.moc"
