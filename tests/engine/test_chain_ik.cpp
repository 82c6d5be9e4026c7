// Single-chain pose IK: the extracted chain against the full-model kinematics, round trips
// (FK of random configurations → IK → FK) on every bundled arm and the shared UR5 and Panda,
// joint limits, singular and unreachable targets, determinism, budgets and allocations.

#include "allocationcounter.hpp"
#include "testsupport.hpp"

#include <marionette/chain_ik.hpp>
#include <marionette/kinematics.hpp>
#include <marionette/urdf.hpp>

#include <QtTest>
#include <limits>

#include <random>

using namespace marionette;

class TestChainIk : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }

    void chainMatchesModelKinematics_data();
    void chainMatchesModelKinematics();
    void roundTrips_data();
    void roundTrips();
    void extractionErrorsNameTheLink();
    void seedNearSolutionStaysOnItsBranch();
    void unreachableTargetStaysWithinLimits();
    void limitsExcludeTheOtherBranch();
    void singularConfigurationsGiveNoNaN();
    void nonFiniteInputIsRefused();
    void sameQueryGivesSameAnswer();
    void budgetsAreRespected();
    void solveAllocatesNothing();
};

namespace {

// no wall-clock budget: success must not depend on how loaded the machine is
constexpr double kNoTimeout = std::numeric_limits<double>::infinity();


// base → j1 (revolute z) → j2 (continuous, oblique axis) → j3 (prismatic x) → j4 (mimic of j1,
// −0.5 · j1 + 0.1, about y) → j5 (revolute x) → tool: every joint kind the chain handles.
const char* kMixedUrdf = R"(<?xml version="1.0"?>
<robot name="mixed">
  <link name="base"/>
  <link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/><link name="l5"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.1 0 0.2" rpy="0.3 0 0.2"/><axis xyz="0.6 0.8 0"/></joint>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0 0.4" rpy="0 0.5 0"/><axis xyz="1 0 0"/><limit lower="-0.1" upper="0.3" effort="1" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
    <mimic joint="j1" multiplier="-0.5" offset="0.1"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0 0.1 0.1" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="l5"/><child link="tool"/><origin xyz="0.05 0 0.1" rpy="0 1.2 0"/></joint>
</robot>)";

std::shared_ptr<const Model> loadModel(const QString& robot)
{
    if (robot == QLatin1String("mixed")) {
        auto loaded = loadUrdfString(kMixedUrdf, "mixed", ".");
        return loaded ? loaded->model : nullptr;
    }
    const bool shared = robot.startsWith(QLatin1String("shared:"));
    const std::string path = shared ? test::sharedRobotPath(robot.mid(7)) : test::robotPath(robot.toUtf8().constData());
    auto loaded = loadUrdfFile(path);
    if (!loaded) {
        qWarning("%s", loaded.error().message().c_str());
        return nullptr;
    }
    return loaded->model;
}

Eigen::VectorXd randomConfiguration(const ChainModel& chain, std::mt19937_64& random)
{
    Eigen::VectorXd q(chain.variableCount());
    for (int v = 0; v < chain.variableCount(); ++v) {
        const double lower = std::isfinite(chain.lower[v]) ? chain.lower[v] : -M_PI;
        const double upper = std::isfinite(chain.upper[v]) ? chain.upper[v] : M_PI;
        q[v] = std::uniform_real_distribution<double>(lower, upper)(random);
    }
    return q;
}

// ^base T_tip through the full model's forward kinematics: the reference the chain must match.
struct Reference {
    const Model& model;
    const ChainModel& chain;
    KinematicsData data{model};
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dofCount());

    Eigen::Isometry3d pose(const Eigen::VectorXd& chainQ)
    {
        for (int v = 0; v < chain.variableCount(); ++v)
            q[chain.dofs[v]] = chainQ[v];
        forwardKinematics(model, data, q);
        return relativeTransform(model, data, chain.base, chain.tip);
    }
};

// Robots and chains: bundled, inline, and shared ones when ../shared/robots is present.
void addChainRows(bool withTurnarounds)
{
    QTest::addColumn<QString>("robot");
    QTest::addColumn<QString>("base");
    QTest::addColumn<QString>("tip");
    QTest::newRow("arm6") << "arm6/arm6.urdf" << "base_link" << "tool0";
    QTest::newRow("arm7") << "arm7/arm7.urdf" << "base_link" << "tool0";
    QTest::newRow("planar3") << "planar3/planar3.urdf" << "base" << "finger";
    QTest::newRow("mixed joints") << "mixed" << "base" << "tool";
    QTest::newRow("kid arm") << "kid/kid.urdf" << "torso" << "l_hand";
    if (withTurnarounds) {
        // paths through a turnaround: joints crossed towards the root move the base instead
        QTest::newRow("kid hand to hand") << "kid/kid.urdf" << "l_hand" << "r_hand";
        QTest::newRow("kid sole to hand") << "kid/kid.urdf" << "l_sole" << "r_hand";
        QTest::newRow("mixed reversed") << "mixed" << "tool" << "base";
    }
    if (test::useSharedRobots()) {
        QTest::newRow("ur5") << "shared:ur5/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf" << "base_link" << "tool0";
        QTest::newRow("panda") << "shared:panda/example-robot-data/robots/panda_description/urdf/panda.urdf" << "panda_link0"
                               << "panda_hand";
        if (withTurnarounds) // prismatic finger mimicking the other finger, whose joint is off the path
            QTest::newRow("panda right finger") << "shared:panda/example-robot-data/robots/panda_description/urdf/panda.urdf"
                                                << "panda_link0" << "panda_rightfinger";
    }
}

ChainModel chainOf(const Model& model, const QString& base, const QString& tip)
{
    auto chain = extractChain(model, base.toStdString(), tip.toStdString());
    if (!chain)
        qWarning("%s", chain.error().message().c_str());
    return chain ? chain.value() : ChainModel{};
}

Eigen::Isometry3d pose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation)
{
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = orientation.normalized().toRotationMatrix();
    out.translation() = position;
    return out;
}

} // namespace

void TestChainIk::chainMatchesModelKinematics_data() { addChainRows(true); }

void TestChainIk::chainMatchesModelKinematics()
{
    // one algorithm against another: the compact chain's FK against the full model's (eq. 2.5)
    QFETCH(QString, robot);
    QFETCH(QString, base);
    QFETCH(QString, tip);
    const auto model = loadModel(robot);
    QVERIFY(model);
    const ChainModel chain = chainOf(*model, base, tip);
    QVERIFY(chain.variableCount() > 0);
    Reference reference{*model, chain};
    std::mt19937_64 random(7);
    for (int i = 0; i < 200; ++i) {
        const Eigen::VectorXd q = randomConfiguration(chain, random);
        const PoseError error = poseError(reference.pose(q), chainForwardKinematics(chain, q));
        QVERIFY2(error.position < 1e-12 && error.rotation < 1e-12,
                 qPrintable(QStringLiteral("sample %1: %2 m, %3 rad").arg(i).arg(error.position).arg(error.rotation)));
    }
}

void TestChainIk::roundTrips_data() { addChainRows(true); }

void TestChainIk::roundTrips()
{
    // what a user notices: the tip reaches poses the robot can take, within the limits
    QFETCH(QString, robot);
    QFETCH(QString, base);
    QFETCH(QString, tip);
    const auto model = loadModel(robot);
    QVERIFY(model);
    const ChainModel chain = chainOf(*model, base, tip);
    Reference reference{*model, chain};
    ChainIkSolver solver(chain);
    ChainIkOptions options;
    options.timeoutMs = kNoTimeout; // answers, not speed: the iteration cap ends a query (bench_chain_ik times them)
    std::mt19937_64 random(11);
    const int samples = 200;
    int successes = 0;
    for (int i = 0; i < samples; ++i) {
        const Eigen::Isometry3d target = reference.pose(randomConfiguration(chain, random));
        const ChainIkResult result = solver.solve(target, chain.midConfiguration(), options);
        QVERIFY2(chain.withinLimits(result.joints), qPrintable(QStringLiteral("sample %1 left the limits").arg(i)));
        const PoseError error = poseError(target, reference.pose(result.joints));
        // the reported errors are the true ones
        QVERIFY(std::abs(error.position - result.positionError) < 1e-9);
        QVERIFY(std::abs(error.rotation - result.rotationError) < 1e-9);
        if (result.success) {
            ++successes;
            QVERIFY(error.position < options.tolerance && error.rotation < options.tolerance);
        }
    }
    QVERIFY2(successes >= samples - 1, qPrintable(QStringLiteral("%1 / %2 solved").arg(successes).arg(samples)));
}

void TestChainIk::extractionErrorsNameTheLink()
{
    const auto model = loadModel(QStringLiteral("arm6/arm6.urdf"));
    QVERIFY(model);
    const auto unknown = extractChain(*model, "base_link", "flange_of_nowhere");
    QVERIFY(!unknown.ok());
    QVERIFY(unknown.error().message().find("flange_of_nowhere") != std::string::npos);
    const auto same = extractChain(*model, "tool0", "tool0");
    QVERIFY(!same.ok());
    QVERIFY(same.error().message().find("same link") != std::string::npos);
    // a fixed-only path has nothing to solve for
    const auto kid = loadModel(QStringLiteral("kid/kid.urdf"));
    QVERIFY(kid);
    const auto fixedOnly = extractChain(*kid, "l_foot", "l_sole");
    QVERIFY(!fixedOnly.ok());
    QVERIFY(fixedOnly.error().message().find("no movable joint") != std::string::npos);
    // the variables are the path's joints in order, named as in the URDF
    const ChainModel chain = chainOf(*model, QStringLiteral("base_link"), QStringLiteral("tool0"));
    QCOMPARE(chain.variableNames, (std::vector<std::string>{"joint1", "joint2", "joint3", "joint4", "joint5", "joint6"}));
}

void TestChainIk::seedNearSolutionStaysOnItsBranch()
{
    // a small move of the target from a known pose needs no restart and lands next to the seed
    const auto model = loadModel(QStringLiteral("arm7/arm7.urdf"));
    QVERIFY(model);
    const ChainModel chain = chainOf(*model, QStringLiteral("base_link"), QStringLiteral("tool0"));
    ChainIkSolver solver(chain);
    std::mt19937_64 random(3);
    std::normal_distribution<double> noise(0.0, 0.02);
    for (int i = 0; i < 50; ++i) {
        Eigen::VectorXd truth = randomConfiguration(chain, random);
        truth = truth.cwiseMax((chain.lower.array() + 0.1).matrix()).cwiseMin((chain.upper.array() - 0.1).matrix());
        Eigen::VectorXd seed = truth;
        for (int v = 0; v < seed.size(); ++v)
            seed[v] += noise(random);
        const ChainIkResult result = solver.solve(chainForwardKinematics(chain, truth), seed, {.timeoutMs = kNoTimeout});
        QVERIFY(result.success);
        QCOMPARE(result.restarts, 0);
        QVERIFY2((result.joints - seed).norm() < 0.5, qPrintable(QStringLiteral("sample %1 jumped branch").arg(i)));
    }
}

void TestChainIk::unreachableTargetStaysWithinLimits()
{
    const auto model = loadModel(QStringLiteral("arm6/arm6.urdf"));
    QVERIFY(model);
    const ChainModel chain = chainOf(*model, QStringLiteral("base_link"), QStringLiteral("tool0"));
    ChainIkSolver solver(chain);
    // 5 m away: the arm reaches 0.9 m
    const ChainIkResult result =
        solver.solve(pose({5.0, 0.0, 0.5}, Eigen::Quaterniond::Identity()), chain.midConfiguration(), {.timeoutMs = 5.0});
    QVERIFY(!result.success);
    QVERIFY(chain.withinLimits(result.joints));
    QVERIFY(result.joints.allFinite());
    // the best effort stretches towards the target: within about reach of it
    QVERIFY(result.positionError < 4.5);
    QVERIFY(result.positionError > 3.0);
}

void TestChainIk::limitsExcludeTheOtherBranch()
{
    // planar3 with joint1 limited to [0, 0.5]: a pose whose two configurations (elbow up, elbow
    // down: joint1 = −1 or −0.7) both lie outside; the solver must not take either
    const auto model = loadModel(QStringLiteral("planar3/planar3.urdf"));
    QVERIFY(model);
    ChainModel chain = chainOf(*model, QStringLiteral("base"), QStringLiteral("finger"));
    chain.lower[0] = 0.0;
    chain.upper[0] = 0.5;
    ChainIkSolver solver(chain);
    const Eigen::VectorXd outside = (Eigen::VectorXd(3) << -1.0, 0.3, 0.4).finished();
    const ChainIkResult result = solver.solve(chainForwardKinematics(chain, outside), chain.midConfiguration(), {.timeoutMs = 5.0});
    QVERIFY(chain.withinLimits(result.joints));
    QVERIFY(result.joints[0] >= 0.0 && result.joints[0] <= 0.5);
    QVERIFY(!result.success);

    // and a seed outside the limits is clamped before the first step
    const Eigen::VectorXd reachable = (Eigen::VectorXd(3) << 0.3, 0.5, -0.4).finished();
    const Eigen::VectorXd badSeed = (Eigen::VectorXd(3) << 3.0, 0.0, 0.0).finished();
    const ChainIkResult fromBadSeed = solver.solve(chainForwardKinematics(chain, reachable), badSeed, {.timeoutMs = kNoTimeout});
    QVERIFY(fromBadSeed.success);
    QVERIFY(chain.withinLimits(fromBadSeed.joints));
    QVERIFY((fromBadSeed.joints - reachable).norm() < 1e-4);
}

void TestChainIk::singularConfigurationsGiveNoNaN()
{
    // arm7's zero pose is stretched straight up: the Jacobian loses rank
    const auto model = loadModel(QStringLiteral("arm7/arm7.urdf"));
    QVERIFY(model);
    const ChainModel chain = chainOf(*model, QStringLiteral("base_link"), QStringLiteral("tool0"));
    ChainIkSolver solver(chain);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(chain.variableCount());
    const Eigen::Isometry3d stretched = chainForwardKinematics(chain, zero);

    // already there: no step at all
    const ChainIkResult there = solver.solve(stretched, zero, {});
    QVERIFY(there.success);
    QCOMPARE(there.iterations, 0L);
    // a target straight above, just out of reach, seeded at the singularity
    Eigen::Isometry3d above = stretched;
    above.translation().z() += 0.01;
    const ChainIkResult beyond = solver.solve(above, zero, {.timeoutMs = 5.0});
    QVERIFY(beyond.joints.allFinite());
    QVERIFY(std::isfinite(beyond.positionError) && std::isfinite(beyond.rotationError));
    QVERIFY(chain.withinLimits(beyond.joints));
    QVERIFY(std::abs(beyond.positionError - 0.01) < 1e-6); // the best is to stay stretched
    // a target turned about the axis of the stretched arm, seeded at the singularity
    Eigen::Isometry3d turned = stretched;
    turned.linear() = stretched.linear() * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const ChainIkResult twist = solver.solve(turned, zero, {.timeoutMs = kNoTimeout});
    QVERIFY(twist.success);
    QVERIFY(twist.joints.allFinite());
}

void TestChainIk::nonFiniteInputIsRefused()
{
    // a NaN or infinite target or seed never reaches the iterations
    const auto model = loadModel(QStringLiteral("arm6/arm6.urdf"));
    QVERIFY(model);
    const ChainModel chain = chainOf(*model, QStringLiteral("base_link"), QStringLiteral("tool0"));
    ChainIkSolver solver(chain);
    const Eigen::VectorXd mid = chain.midConfiguration();
    const Eigen::Isometry3d reachable = chainForwardKinematics(chain, mid);
    Eigen::Isometry3d nanTarget = reachable;
    nanTarget.translation().x() = std::numeric_limits<double>::quiet_NaN();
    Eigen::Isometry3d infTarget = reachable;
    infTarget.linear()(0, 0) = std::numeric_limits<double>::infinity();
    Eigen::VectorXd nanSeed = mid;
    nanSeed[2] = std::numeric_limits<double>::quiet_NaN();
    for (const auto& [target, seed] : {std::pair{nanTarget, mid}, std::pair{infTarget, mid}, std::pair{reachable, nanSeed}}) {
        const ChainIkResult result = solver.solve(target, seed, {});
        QVERIFY(!result.success);
        QCOMPARE(result.iterations, 0L);
        QVERIFY(result.joints.allFinite());
        QVERIFY(chain.withinLimits(result.joints));
    }
    // and the solver is still fine afterwards
    QVERIFY(solver.solve(reachable, mid, {}).success);
}

void TestChainIk::sameQueryGivesSameAnswer()
{
    // restarts draw from a generator seeded per query: a batch is reproducible
    const auto model = loadModel(QStringLiteral("arm6/arm6.urdf"));
    QVERIFY(model);
    const ChainModel chain = chainOf(*model, QStringLiteral("base_link"), QStringLiteral("tool0"));
    ChainIkSolver first(chain);
    ChainIkSolver second(chain);
    std::mt19937_64 random(5);
    int restarted = 0;
    for (int i = 0; i < 100; ++i) {
        const Eigen::Isometry3d target = chainForwardKinematics(chain, randomConfiguration(chain, random));
        const ChainIkResult a = first.solve(target, chain.midConfiguration(), {.timeoutMs = 1000.0});
        first.solve(pose({0.3, 0.1, 0.4}, Eigen::Quaterniond::Identity()), chain.midConfiguration(), {.timeoutMs = 1.0});
        const ChainIkResult b = second.solve(target, chain.midConfiguration(), {.timeoutMs = 1000.0});
        const ChainIkResult c = first.solve(target, chain.midConfiguration(), {.timeoutMs = 1000.0});
        QVERIFY(a.success);
        QVERIFY(a.joints == b.joints);
        QVERIFY(a.joints == c.joints);
        QCOMPARE(a.iterations, c.iterations);
        restarted += a.restarts > 0 ? 1 : 0;
    }
    QVERIFY(restarted > 0); // the restarts were exercised
}

void TestChainIk::budgetsAreRespected()
{
    const auto model = loadModel(QStringLiteral("arm6/arm6.urdf"));
    QVERIFY(model);
    const ChainModel chain = chainOf(*model, QStringLiteral("base_link"), QStringLiteral("tool0"));
    ChainIkSolver solver(chain);
    const Eigen::Isometry3d unreachable = pose({3.0, 0.0, 0.0}, Eigen::Quaterniond::Identity());
    const ChainIkResult capped = solver.solve(unreachable, chain.midConfiguration(), {.timeoutMs = 1000.0, .maxIterations = 300});
    QVERIFY(!capped.success);
    QCOMPARE(capped.iterations, 300L); // restarts kept going until the cap, not past it
    // the time budget ends the query (how far past it is a benchmark figure: bench_chain_ik)
    const ChainIkResult timed = solver.solve(unreachable, chain.midConfiguration(), {.timeoutMs = 3.0});
    QVERIFY(!timed.success);
    QVERIFY(timed.restarts > 0);
    QVERIFY(timed.timeUs >= 3000.0);
    QVERIFY(timed.iterations < 100000L); // stopped by the clock, not by the iteration cap
}

void TestChainIk::solveAllocatesNothing()
{
    // STYLE.md point 2: with a reused result, a query (restarts included) allocates nothing
    const auto model = loadModel(QStringLiteral("arm7/arm7.urdf"));
    QVERIFY(model);
    const ChainModel chain = chainOf(*model, QStringLiteral("base_link"), QStringLiteral("tool0"));
    ChainIkSolver solver(chain);
    ChainIkResult result;
    const Eigen::VectorXd seed = chain.midConfiguration();
    std::mt19937_64 random(9);
    std::vector<Eigen::Isometry3d> targets;
    for (int i = 0; i < 20; ++i)
        targets.push_back(chainForwardKinematics(chain, randomConfiguration(chain, random)));
    solver.solve(targets[0], seed, {}, result); // sizes the result
    long restarts = 0;
    test::AllocationScope scope;
    for (const Eigen::Isometry3d& target : targets) {
        solver.solve(target, seed, {.timeoutMs = kNoTimeout}, result);
        restarts += result.restarts;
    }
    solver.solve(pose({3.0, 0.0, 0.0}, Eigen::Quaterniond::Identity()), seed, {.timeoutMs = 2.0}, result);
    QCOMPARE(scope.count(), 0L);
    QVERIFY(restarts > 0);
}

QTEST_GUILESS_MAIN(TestChainIk)
#include "test_chain_ik.moc"
