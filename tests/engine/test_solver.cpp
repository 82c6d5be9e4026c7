// The whole-body solver: the thesis's figures on the bundled planar robots, the humanoid
// property test, joint limits, errors, warm starts and the allocation-free iterations.

#include "allocationcounter.hpp"
#include "humanoidstack.hpp"
#include "reachsweep.hpp"
#include "testsupport.hpp"

#include <marionette/solver.hpp>
#include <marionette/urdf.hpp>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <QtTest>
#include <random>

using namespace marionette;

namespace {

std::shared_ptr<const Model> load(const char* robot)
{
    auto loaded = loadUrdfFile(test::robotPath(robot));
    if (!loaded)
        qFatal("%s", loaded.error().message().c_str());
    return loaded->model;
}

Task positionTask(const std::string& id, int level, int link, const Eigen::Vector3d& target, const AxisSelection& axes = AxisSelection::all())
{
    Task task;
    task.id = id;
    task.kind = TaskKind::Position;
    task.level = level;
    task.link = link;
    task.targetPosition = target;
    task.linearAxes = axes;
    return task;
}

Eigen::Vector3d linkPosition(const Model& model, const Eigen::VectorXd& q, int link, int base = 0)
{
    KinematicsData data(model);
    forwardKinematics(model, data, q);
    return data.linkInRoot[base].inverse() * data.linkInRoot[link].translation();
}

// √(Σ w‖e‖²) of the enabled tasks of one level, computed here from taskError alone
double levelResidual(const Model& model, const TaskStack& stack, const Eigen::VectorXd& q, int level)
{
    KinematicsData data(model);
    forwardKinematics(model, data, q);
    double sum = 0.0;
    for (const Task& task : stack.tasks) {
        if (!task.enabled || task.level != level)
            continue;
        Eigen::VectorXd error(task.dimension(model));
        taskError(model, data, task, error);
        sum += task.weight * error.squaredNorm();
    }
    return std::sqrt(sum);
}

TaskStack levelsUpTo(const TaskStack& stack, int level)
{
    TaskStack truncated;
    for (const Task& task : stack.tasks)
        if (task.level <= level)
            truncated.tasks.push_back(task);
    return truncated;
}

bool insideLimits(const Eigen::VectorXd& q, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper)
{
    return (q.array() >= lower.array()).all() && (q.array() <= upper.array()).all();
}

// max |Δq| of the last 10 iterations of a solve (the solver is deterministic: the same solve
// stopped 10 iterations earlier)
// how far 10 more iterations from where a solve stopped move a joint (rad or m): a settled solve
// returns a fixed point
double nextTenIterationsMotion(Solver& solver, const TaskStack& stack, const SolveResult& result)
{
    SolverOptions further;
    further.maxIterations = 10;
    const auto after = solver.solve(stack, result.q, further);
    return after.ok() ? (after->q - result.q).lpNorm<Eigen::Infinity>() : INFINITY;
}

// the stacked weighted Jacobian and error of the enabled tasks of one level at q
void levelRows(const Model& model, const TaskStack& stack, const Eigen::VectorXd& q, int level, Eigen::MatrixXd& j, Eigen::VectorXd& e)
{
    KinematicsData data(model);
    forwardKinematics(model, data, q);
    j.resize(0, model.dofCount());
    e.resize(0);
    for (const Task& task : stack.tasks) {
        if (!task.enabled || task.level != level)
            continue;
        const int dim = task.dimension(model);
        Eigen::MatrixXd jt(dim, model.dofCount());
        Eigen::VectorXd et(dim);
        taskJacobian(model, data, task, jt);
        taskError(model, data, task, et);
        j.conservativeResize(j.rows() + dim, Eigen::NoChange);
        j.bottomRows(dim) = std::sqrt(task.weight) * jt;
        e.conservativeResize(e.size() + dim);
        e.tail(dim) = std::sqrt(task.weight) * et;
    }
}

// the damped least-squares step of eq. 3.24 with the per-direction damping λᵢ = ½ (uᵢᵀe)² + 1e-10
// of the first iteration, for any scalar type
template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> referenceStep(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& a, const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& e)
{
    Eigen::JacobiSVD<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> y = svd.matrixU().transpose() * e;
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> z = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(y.size());
    for (Eigen::Index i = 0; i < y.size(); ++i) {
        const Scalar sigma = svd.singularValues()[i];
        if (sigma > Scalar(1e-14) * svd.singularValues()[0])
            z[i] = sigma * y[i] / (sigma * sigma + Scalar(0.5) * y[i] * y[i] + Scalar(1e-10));
    }
    return svd.matrixV() * z;
}

} // namespace

class TestSolver : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }
    void figure42bConflictingTasksMeetHalfway();
    void figure51OptimalNullspaceProjection_data();
    void figure51OptimalNullspaceProjection();
    void figure61RhomboidLoopHasOneDegreeOfFreedom_data();
    void figure61RhomboidLoopHasOneDegreeOfFreedom();
    void figure72JointLimitsClosestReachable();
    void stretchedArmSettlesWithoutOscillation();
    void humanoidCrouchAndWarmStart();
    void humanoidPropertyRandomStacks();
    void lockedJointsAndWeights();
    void mimicJointsStayExact();
    void rejectsNonFiniteInput_data();
    void rejectsNonFiniteInput();
    void singularConfigurationsStayFinite();
    void budgetIsReported();
    void iterationsAllocateNothing();
    void singularZeroPoseReachesTheOptimum();
    void rhomboidJustOutOfReachSettles();
    void wholeBodyFarOutOfReachSettles();
    void wholeBodyTargetsSettleWithinTheBudget();
    void sharedHumanoidTargetsSettleWithinTheBudget();
    void levelStepLeavesTheLevelsAbove();
    void stabilisationKeepsNearSingularLevelsAbove();
    void balanceRegionLeavesTheBodyFree();
    void balanceRegionLeadsBackToItsEdge();
    void pseudoinverseMatchesLongDoubleNearSingularity_data();
    void pseudoinverseMatchesLongDoubleNearSingularity();
};

void TestSolver::figure42bConflictingTasksMeetHalfway()
{
    const auto model = load("planar3/planar3.urdf");
    Solver solver(model);
    const int finger = model->findLink("finger");
    TaskStack stack;
    stack.tasks = {positionTask("a", 1, finger, {1.0, 1.5, 0.0}), positionTask("b", 1, finger, {2.0, 0.5, 0.0})};
    const auto result = solver.solve(stack, Eigen::Vector3d(0.3, 0.3, 0.3));
    QVERIFY(result.ok());
    const Eigen::Vector3d finger3 = linkPosition(*model, result->q, finger);
    QVERIFY2((finger3 - Eigen::Vector3d(1.5, 1.0, 0.0)).norm() < 1e-6, qPrintable(QString("finger at %1 %2").arg(finger3.x()).arg(finger3.y())));
    QVERIFY(result->status == SolveStatus::ClosestReachable); // neither target can be met
    QCOMPARE(result->levels.size(), std::size_t(1));
    QCOMPARE(result->levels[0].rows, 6);
}

void TestSolver::figure51OptimalNullspaceProjection_data()
{
    QTest::addColumn<double>("distance");
    for (int i = 1; i <= 10; ++i)
        QTest::addRow("%.1f m off the line", 0.25 * i) << 0.25 * i;
}

void TestSolver::figure51OptimalNullspaceProjection()
{
    QFETCH(double, distance);
    const auto model = load("planar3/planar3.urdf");
    Solver solver(model);
    const int finger = model->findLink("finger");
    const Eigen::Vector3d target(2.0, -distance, 0.0);
    const Eigen::Vector3d projection(2.0, 0.0, 0.0);
    TaskStack stack;
    stack.tasks = {positionTask("line", 1, finger, {1.0, 0.0, 0.0}, AxisSelection::line(0)), positionTask("target", 2, finger, target)};
    const Eigen::Vector3d seed(0.4, 0.6, 0.5);
    const auto result = solver.solve(stack, seed);
    QVERIFY(result.ok());
    const double optimal = (linkPosition(*model, result->q, finger) - projection).norm();
    QVERIFY2(optimal <= 1e-6, qPrintable(QString("finger %1 m from the projection").arg(optimal)));

    // eq. 5.5, N J₂† e₂, iterated from the same seed: it settles off the projection
    Eigen::VectorXd q = seed;
    KinematicsData data(*model);
    for (int iteration = 0; iteration < 500; ++iteration) {
        forwardKinematics(*model, data, q);
        Eigen::MatrixXd j1(2, 3), j2(3, 3);
        Eigen::VectorXd e1(2), e2(3);
        taskJacobian(*model, data, stack.tasks[0], j1);
        taskError(*model, data, stack.tasks[0], e1);
        taskJacobian(*model, data, stack.tasks[1], j2);
        taskError(*model, data, stack.tasks[1], e2);
        const Eigen::MatrixXd j1Pinv = j1.completeOrthogonalDecomposition().pseudoInverse();
        const Eigen::MatrixXd nullspace = Eigen::Matrix3d::Identity() - j1Pinv * j1;
        const Eigen::VectorXd step = j1Pinv * e1 + nullspace * j2.completeOrthogonalDecomposition().pseudoInverse() * e2;
        q += 0.5 * step; // halved so that the naive scheme settles instead of oscillating
    }
    const double naive = (linkPosition(*model, q, finger) - projection).norm();
    qInfo("target %.2f m off the line: optimal (J N)† %.1e m, eq. 5.5 %.1e m from the projection", distance, optimal, naive);
    QVERIFY2(naive > optimal, "the non-optimal projection is worse");
    if (distance >= 1.0)
        QVERIFY2(naive > 1e-3, "far targets drag the naive solution visibly off the projection");
}

void TestSolver::figure61RhomboidLoopHasOneDegreeOfFreedom_data()
{
    QTest::addColumn<double>("a");
    QTest::newRow("0.3") << 0.3;
    QTest::newRow("-0.5") << -0.5;
    QTest::newRow("0.9") << 0.9;
}

void TestSolver::figure61RhomboidLoopHasOneDegreeOfFreedom()
{
    QFETCH(double, a);
    const auto model = load("rhomboid/rhomboid.urdf");
    const int n = model->dofCount();
    const auto loops = loopClosureTasks(*model, Eigen::VectorXd::Zero(n));
    QCOMPARE(loops.size(), std::size_t(1));

    // the range projector of the loop constraints: trace 3 over the 4 loop joints (ch. 6)
    KinematicsData data(*model);
    forwardKinematics(*model, data, Eigen::VectorXd::Zero(n));
    Eigen::MatrixXd constraint(6, n);
    taskJacobian(*model, data, loops[0], constraint);
    const Eigen::MatrixXd range = constraint.completeOrthogonalDecomposition().pseudoInverse() * constraint;
    double trace = 0.0;
    for (const char* joint : {"joint1", "joint2", "joint3", "joint4"})
        trace += range(model->findDof(joint), model->findDof(joint));
    QVERIFY2(std::abs(trace - 3.0) < 1e-9, qPrintable(QString("trace %1, full %2").arg(trace).arg(range.trace())));
    QVERIFY(range.col(model->findDof("joint5")).norm() < 1e-9); // joint 5 is not in the loop

    // driving joint 1 moves joints 2–4 along the closed family and keeps the loop closed
    Solver solver(model);
    TaskStack stack;
    Task drive;
    drive.id = "drive";
    drive.kind = TaskKind::JointValue;
    drive.level = 1;
    drive.dof = model->findDof("joint1");
    drive.targetValue = a;
    stack.tasks = {drive};
    const auto result = solver.solve(stack, Eigen::VectorXd::Zero(n));
    QVERIFY(result.ok());
    QVERIFY(result->status == SolveStatus::Converged);
    const Eigen::VectorXd& q = result->q;
    QVERIFY(std::abs(q[model->findDof("joint1")] - a) < 1e-6);
    QVERIFY(std::abs(q[model->findDof("joint2")] + a) < 1e-6);
    QVERIFY(std::abs(q[model->findDof("joint3")] - a) < 1e-6);
    QVERIFY(std::abs(q[model->findDof("joint4")] + a) < 1e-6);
    QCOMPARE(result->tasks.front().id, std::string("loop:rhombus"));
    QVERIFY2(result->tasks.front().residual <= 1e-9, qPrintable(QString("loop residual %1").arg(result->tasks.front().residual)));
    // the loop level: 6 rows of which 3 act in the plane, rank 3
    QCOMPARE(result->levels.front().level, 0);
    QCOMPARE(result->levels.front().rank, 3);
    QVERIFY(std::abs(result->levels.front().rows - result->levels.front().rankDefect - 3.0) < 1e-6);
}

void TestSolver::figure72JointLimitsClosestReachable()
{
    const auto model = load("planar3/planar3.urdf");
    Solver solver(model);
    const int finger = model->findLink("finger");
    const double deg = M_PI / 180.0;
    SolverOptions options;
    options.lowerLimits = Eigen::Vector3d(45 * deg, -45 * deg, -45 * deg);
    options.upperLimits = Eigen::Vector3d(90 * deg, 45 * deg, 45 * deg);
    TaskStack stack;
    stack.tasks = {positionTask("line", 1, finger, {1.0, 0.0, 0.0}, AxisSelection::line(0)), positionTask("target", 2, finger, {3.0, -1.0, 0.0})};
    const Eigen::Vector3d seed(60 * deg, -20 * deg, -30 * deg);

    // one iteration at a time: the residual of the target never grows, the line holds
    Eigen::VectorXd q = seed;
    double previous = levelResidual(*model, stack, q, 2);
    for (int iteration = 0; iteration < 60; ++iteration) {
        options.maxIterations = 1;
        const auto step = solver.solve(stack, q, options);
        QVERIFY(step.ok());
        q = step->q;
        QVERIFY(insideLimits(q, options.lowerLimits, options.upperLimits));
        const double residual = levelResidual(*model, stack, q, 2);
        QVERIFY2(residual <= previous + 1e-12, qPrintable(QString("iteration %1: %2 > %3").arg(iteration).arg(residual).arg(previous)));
        previous = residual;
    }
    options.maxIterations = 200;
    const auto result = solver.solve(stack, seed, options);
    QVERIFY(result.ok());
    QVERIFY(result->status == SolveStatus::LimitedByJointLimits);
    QVERIFY(insideLimits(result->q, options.lowerLimits, options.upperLimits));
    const Eigen::Vector3d tip = linkPosition(*model, result->q, finger);
    QVERIFY(std::abs(tip.y()) < 1e-6);

    // brute force: the reachable point of the line closest to the target
    double best = -1e9;
    for (double q1 = 45 * deg; q1 <= 90 * deg + 1e-12; q1 += 0.05 * deg)
        for (double q2 = -45 * deg; q2 <= 45 * deg + 1e-12; q2 += 0.05 * deg) {
            const double sine = -(std::sin(q1) + std::sin(q1 + q2));
            if (std::abs(sine) > 1.0)
                continue;
            const double q3 = std::asin(sine) - q1 - q2;
            if (q3 < -45 * deg || q3 > 45 * deg)
                continue;
            best = std::max(best, std::cos(q1) + std::cos(q1 + q2) + std::cos(q1 + q2 + q3));
        }
    QVERIFY2(std::abs(tip.x() - best) < 1e-3, qPrintable(QString("finger x %1, best reachable %2").arg(tip.x()).arg(best)));
    QVERIFY(tip.x() >= best - 1e-3);
}

void TestSolver::stretchedArmSettlesWithoutOscillation()
{
    const auto model = load("planar3/planar3.urdf");
    Solver solver(model);
    const int finger = model->findLink("finger");
    const double heading = 0.5;
    TaskStack stack;
    stack.tasks = {positionTask("far", 1, finger, 6.0 * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0))};
    Eigen::VectorXd q = Eigen::Vector3d(-0.4, 1.2, -0.9);
    double previous = levelResidual(*model, stack, q, 1);
    SolverOptions one;
    one.maxIterations = 1;
    int strides = 0;
    for (int iteration = 0; iteration < 40; ++iteration) {
        const auto step = solver.solve(stack, q, one);
        QVERIFY(step.ok());
        QVERIFY(step->q.allFinite());
        q = step->q;
        const double residual = levelResidual(*model, stack, q, 1);
        QVERIFY2(residual <= previous + 1e-12, "the residual never grows");
        strides += residual < previous - 1e-9 ? 1 : 0;
        previous = residual;
    }
    QVERIFY(strides > 3);
    const auto result = solver.solve(stack, Eigen::Vector3d(-0.4, 1.2, -0.9));
    QVERIFY(result.ok());
    QVERIFY(result->status == SolveStatus::ClosestReachable);
    QVERIFY2(result->iterations < 100, "settles well before the budget");
    // stretched straight toward the target, 3 m short of it
    QVERIFY2(std::abs(result->q[1]) < 1e-4 && std::abs(result->q[2]) < 1e-4, qPrintable(QString("bent %1 %2").arg(result->q[1]).arg(result->q[2])));
    QVERIFY(std::abs(std::remainder(result->q[0] - heading, 2 * M_PI)) < 1e-4);
    QVERIFY(std::abs(result->tasks[0].residual - 3.0) < 1e-6);
}

void TestSolver::humanoidCrouchAndWarmStart()
{
    const auto model = load("kid/kid.urdf");
    Solver solver(model);
    const int n = model->dofCount();
    const auto [left, right] = test::squatHands(*model, 0.5);
    const TaskStack stack = test::humanoidStack(*model, left, right, Eigen::Vector2d(-0.0026, -0.05));
    const auto result = solver.solve(stack, Eigen::VectorXd::Zero(n));
    QVERIFY(result.ok());
    QVERIFY(result->status != SolveStatus::BudgetExhausted);
    QVERIFY(insideLimits(result->q, model->lowerLimits(), model->upperLimits()));
    for (const TaskReport& report : result->tasks)
        if (report.level < 4)
            QVERIFY2(report.residual < 1e-6, qPrintable(QString::fromStdString(report.id) + QString(" residual %1").arg(report.residual)));
    QCOMPARE(result->levels.size(), std::size_t(4));
    QCOMPARE(result->levels[0].rows, 6);
    QCOMPARE(result->levels[0].rank, 6);
    QCOMPARE(result->levels[3].rows, 20);
    // the rest pose only moves in what the levels above and the joints at their limits leave
    QVERIFY(result->levels[3].rank >= 1 && result->levels[3].rank <= 20 - 14);
    QVERIFY(result->timeMs >= 0.0);

    // warm start from the answer: nothing left to do but to confirm the posture is settled
    const auto again = solver.solve(stack, result->q);
    QVERIFY(again.ok());
    QVERIFY((again->q - result->q).norm() < 1e-6);
    QVERIFY(again->iterations <= 2);
}

void TestSolver::humanoidPropertyRandomStacks()
{
    // 10,000 random stacks and seeds; each runs k iterations, then one more iteration of the full
    // stack is compared with one iteration of the same stack cut below each level
    const auto model = load("kid/kid.urdf");
    Solver solver(model);
    Solver truncatedSolver(model);
    const int n = model->dofCount();
    const Eigen::VectorXd lower = model->lowerLimits();
    const Eigen::VectorXd upper = model->upperLimits();
    std::mt19937 random(20240);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::uniform_int_distribution<int> iterationsBefore(0, 8);
    const auto [zeroLeft, zeroRight] = test::squatHands(*model, 0.0);
    double worst = 0.0;
    int cases = 0;
    for (; cases < 10000; ++cases) {
        Eigen::VectorXd seed(n);
        for (int i = 0; i < n; ++i)
            seed[i] = lower[i] + (upper[i] - lower[i]) * unit(random);
        auto jitter = [&](double size) { return Eigen::Vector3d(size * (2 * unit(random) - 1), size * (2 * unit(random) - 1), size * (2 * unit(random) - 1)); };
        const TaskStack stack = test::humanoidStack(*model, zeroLeft + jitter(0.25), zeroRight + jitter(0.25),
                                              Eigen::Vector2d(0.03 * (2 * unit(random) - 1), -0.05 + 0.05 * (2 * unit(random) - 1)));
        SolverOptions options;
        options.maxIterations = iterationsBefore(random);
        const auto before = solver.solve(stack, seed, options);
        QVERIFY(before.ok());
        QVERIFY(before->q.allFinite());
        QVERIFY(insideLimits(before->q, lower, upper));
        options.maxIterations = 1;
        const auto full = solver.solve(stack, before->q, options);
        QVERIFY(full.ok());
        QVERIFY(full->q.allFinite());
        QVERIFY(insideLimits(full->q, lower, upper));
        for (const TaskReport& report : full->tasks)
            QVERIFY(std::isfinite(report.residual));
        for (int level = 1; level <= 3; ++level) {
            const auto truncated = truncatedSolver.solve(levelsUpTo(stack, level), before->q, options);
            QVERIFY(truncated.ok());
            const double worsening = levelResidual(*model, stack, full->q, level) - levelResidual(*model, stack, truncated->q, level);
            worst = std::max(worst, worsening);
            if (worsening > 1e-9)
                QFAIL(qPrintable(QString("case %1: level %2 worsened by %3 by the levels below").arg(cases).arg(level).arg(worsening)));
        }
    }
    qInfo("%d cases, worst worsening of a level by the levels below: %.2e", cases, worst);
}

void TestSolver::lockedJointsAndWeights()
{
    const auto model = load("planar3/planar3.urdf");
    Solver solver(model);
    const int finger = model->findLink("finger");
    TaskStack stack;
    stack.tasks = {positionTask("reach", 1, finger, {1.5, 1.5, 0.0})};
    const Eigen::Vector3d seed(0.2, 0.2, 0.2);

    SolverOptions locked;
    locked.locked = {false, true, false};
    const auto withLock = solver.solve(stack, seed, locked);
    QVERIFY(withLock.ok());
    QCOMPARE(withLock->q[1], 0.2);
    QVERIFY(withLock->tasks[0].residual < 1e-6); // two joints still reach a point in the plane

    // redundant: a heavy joint moves less (the thesis's W, eq. 3.5); the point is reached anyway
    TaskStack onLine;
    onLine.tasks = {positionTask("x", 1, finger, {2.0, 0.0, 0.0}, AxisSelection::axis(0))};
    SolverOptions light, heavy;
    heavy.jointWeights = Eigen::Vector3d(100.0, 1.0, 1.0);
    const auto a = solver.solve(onLine, seed, light);
    const auto b = solver.solve(onLine, seed, heavy);
    QVERIFY(a.ok() && b.ok());
    QVERIFY(a->tasks[0].residual < 1e-6 && b->tasks[0].residual < 1e-6);
    QVERIFY(std::abs(b->q[0] - seed[0]) < std::abs(a->q[0] - seed[0]));
}

void TestSolver::mimicJointsStayExact()
{
    const std::string inertial = R"(<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)";
    const std::string limit = R"(<limit lower="-3" upper="3" effort="1" velocity="1"/>)";
    const std::string xml = R"(<robot name="mimic3">)"
                            "<link name=\"base\">" + inertial + "</link><link name=\"l1\">" + inertial + "</link><link name=\"l2\">" + inertial +
                            "</link><link name=\"l3\">" + inertial + "</link><link name=\"finger\">" + inertial + "</link>"
                            R"(<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>)" + limit + "</joint>"
                            R"(<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/>)" + limit + "</joint>"
                            R"(<joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/>)" + limit +
                            R"(<mimic joint="j2" multiplier="0.5" offset="0.1"/></joint>)"
                            R"(<joint name="tip" type="fixed"><parent link="l3"/><child link="finger"/><origin xyz="1 0 0"/></joint></robot>)";
    const auto loaded = loadUrdfString(xml, "mimic3", "");
    QVERIFY2(loaded.ok(), loaded.ok() ? "" : loaded.error().message().c_str());
    const auto model = loaded->model;
    QCOMPARE(model->dofCount(), 2);
    Solver solver(model);
    TaskStack stack;
    stack.tasks = {positionTask("reach", 1, model->findLink("finger"), {1.2, 1.9, 0.0})};
    const auto result = solver.solve(stack, Eigen::Vector2d(0.1, 0.1));
    QVERIFY(result.ok());
    QVERIFY(result->tasks[0].residual < 1e-6);
    KinematicsData data(*model);
    forwardKinematics(*model, data, result->q);
    const int j3 = model->findJoint("j3");
    QCOMPARE(data.jointValues[j3], 0.5 * result->q[model->findDof("j2")] + 0.1);
}

void TestSolver::rejectsNonFiniteInput_data()
{
    QTest::addColumn<int>("what");
    QTest::addColumn<QString>("where");
    QTest::newRow("NaN target") << 0 << "task 'reach'";
    QTest::newRow("infinite weight") << 1 << "task 'reach'";
    QTest::newRow("NaN seed") << 2 << "seed";
    QTest::newRow("unknown link") << 3 << "task 'reach'";
    QTest::newRow("wrong seed size") << 4 << "seed";
    QTest::newRow("NaN rest pose") << 5 << "task 'rest'";
    QTest::newRow("zero quaternion") << 6 << "task 'reach'";
}

void TestSolver::rejectsNonFiniteInput()
{
    QFETCH(int, what);
    QFETCH(QString, where);
    const auto model = load("planar3/planar3.urdf");
    Solver solver(model);
    TaskStack stack;
    stack.tasks = {positionTask("reach", 1, model->findLink("finger"), {1.0, 1.0, 0.0})};
    Task rest;
    rest.id = "rest";
    rest.kind = TaskKind::Posture;
    rest.level = 2;
    rest.restPose = Eigen::Vector3d::Zero();
    stack.tasks.push_back(rest);
    Eigen::VectorXd seed = Eigen::Vector3d(0.1, 0.2, 0.3);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    switch (what) {
    case 0: stack.tasks[0].targetPosition.y() = nan; break;
    case 1: stack.tasks[0].weight = std::numeric_limits<double>::infinity(); break;
    case 2: seed[1] = nan; break;
    case 3: stack.tasks[0].link = 99; break;
    case 4: seed = Eigen::Vector2d(0, 0); break;
    case 5: stack.tasks[1].restPose[2] = nan; break;
    case 6: stack.tasks[0].kind = TaskKind::Pose; stack.tasks[0].targetOrientation.coeffs().setZero(); break;
    }
    const auto result = solver.solve(stack, seed);
    QVERIFY(!result.ok());
    QCOMPARE(QString::fromStdString(result.error().where), where);
    QVERIFY(!result.error().reason.empty());
    // the solver is still usable afterwards
    stack.tasks[0] = positionTask("reach", 1, model->findLink("finger"), {1.0, 1.0, 0.0});
    stack.tasks[1].restPose = Eigen::Vector3d::Zero();
    QVERIFY(solver.solve(stack, Eigen::Vector3d(0.1, 0.2, 0.3)).ok());
}

void TestSolver::singularConfigurationsStayFinite()
{
    // stretched limb and aligned axes at the seed, targets along the singular direction
    const auto model = load("arm6/arm6.urdf");
    Solver solver(model);
    const int tool = model->findLink("tool0");
    TaskStack stack;
    Task pose;
    pose.id = "pose";
    pose.kind = TaskKind::Pose;
    pose.link = tool;
    pose.targetPosition = Eigen::Vector3d(2.0, 0.0, 0.725); // beyond reach, straight ahead
    pose.targetOrientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
    stack.tasks = {pose};
    for (const Eigen::VectorXd& seed : {Eigen::VectorXd(Eigen::VectorXd::Zero(6)), Eigen::VectorXd(Eigen::VectorXd::Constant(6, 1e-9))}) {
        const auto result = solver.solve(stack, seed);
        QVERIFY(result.ok());
        QVERIFY(result->q.allFinite());
        QVERIFY(std::isfinite(result->tasks[0].residual));
        QVERIFY(std::isfinite(result->levels[0].rankDefect));
    }
}

void TestSolver::budgetIsReported()
{
    const auto model = load("kid/kid.urdf");
    Solver solver(model);
    const auto [left, right] = test::squatHands(*model, 0.5);
    SolverOptions options;
    options.maxIterations = 1;
    const auto result = solver.solve(test::humanoidStack(*model, left, right, Eigen::Vector2d(-0.0026, -0.05)), Eigen::VectorXd::Zero(20), options);
    QVERIFY(result.ok());
    QVERIFY(result->status == SolveStatus::BudgetExhausted);
    QCOMPARE(result->iterations, 1);
    QCOMPARE(toString(SolveStatus::LimitedByJointLimits), std::string_view("limited_by_joint_limits"));
}

void TestSolver::iterationsAllocateNothing()
{
    // once a stack has been solved, further iterations allocate nothing: a solve of 1 iteration
    // and one of many allocate the same (the result itself is all that is allocated)
    const auto model = load("kid/kid.urdf");
    Solver solver(model);
    const auto [left, right] = test::squatHands(*model, 0.5);
    const TaskStack stack = test::humanoidStack(*model, left, right, Eigen::Vector2d(-0.0026, -0.05));
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(20);
    SolverOptions one, many;
    one.maxIterations = 1;
    many.maxIterations = 50;
    QVERIFY(solver.solve(stack, zero, many).ok()); // sizes the workspace
    long oneCount = 0, manyCount = 0;
    int iterations = 0;
    {
        test::AllocationScope scope;
        const auto result = solver.solve(stack, zero, one);
        oneCount = scope.count();
    }
    {
        test::AllocationScope scope;
        const auto result = solver.solve(stack, zero, many);
        manyCount = scope.count();
        iterations = result->iterations;
    }
    QVERIFY(iterations > 3);
    QCOMPARE(manyCount, oneCount);
    QVERIFY(oneCount < 20);
}

void TestSolver::singularZeroPoseReachesTheOptimum()
{
    // thesis fig. 5.1: finger on the line y = 0, then as close as it gets to (2, −1). The zero pose
    // stretches the arm along the line: the target's gradient vanishes there (a saddle, 1.41 m off)
    const auto model = load("planar3/planar3.urdf");
    Solver solver(model);
    const int finger = model->findLink("finger");
    TaskStack stack;
    stack.tasks = {positionTask("line", 1, finger, {1.0, 0.0, 0.0}, AxisSelection::line(0)), positionTask("target", 2, finger, {2.0, -1.0, 0.0})};
    const Eigen::VectorXd zero = Eigen::Vector3d::Zero();
    const auto result = solver.solve(stack, zero);
    QVERIFY(result.ok());
    QVERIFY(result->status == SolveStatus::ClosestReachable);
    const Eigen::Vector3d tip = linkPosition(*model, result->q, finger);
    QVERIFY2((tip - Eigen::Vector3d(2.0, 0.0, 0.0)).norm() < 1e-6, qPrintable(QString("finger at %1 %2").arg(tip.x()).arg(tip.y())));
    QVERIFY(std::abs(result->tasks[1].residual - 1.0) < 1e-6);
    qInfo("%d iterations, 10 more move a joint by %.1e rad", result->iterations, nextTenIterationsMotion(solver, stack, *result));
}

void TestSolver::rhomboidJustOutOfReachSettles()
{
    // the finger 3.3 mm beyond the farthest point it reaches toward (4, 3) m
    const auto model = load("rhomboid/rhomboid.urdf");
    Solver solver(model);
    const int n = model->dofCount();
    const int finger = model->findLink("finger");
    const Eigen::Vector3d far(4.0, 3.0, 0.0);
    TaskStack stack;
    stack.tasks = {positionTask("far", 1, finger, far)};
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    const auto edge = solver.solve(stack, zero);
    QVERIFY(edge.ok());
    const Eigen::Vector3d reach = linkPosition(*model, edge->q, finger);
    const Eigen::Vector3d target = reach + 0.0033 * (far - reach).normalized();
    stack.tasks[0].targetPosition = target;
    const auto result = solver.solve(stack, zero);
    QVERIFY(result.ok());
    QVERIFY2(result->status == SolveStatus::ClosestReachable, toString(result->status).data());
    QVERIFY2(std::abs(result->tasks[1].residual - 0.0033) < 1e-6, qPrintable(QString("%1 m short").arg(result->tasks[1].residual)));
    QVERIFY(result->tasks[0].residual < 1e-9); // the loop stays closed
    const double motion = nextTenIterationsMotion(solver, stack, *result);
    QVERIFY2(motion < 1e-9, qPrintable(QString("10 more iterations moved a joint by %1 rad").arg(motion)));
    qInfo("rhomboid 3.3 mm out of reach: %d iterations", result->iterations);
}

void TestSolver::wholeBodyFarOutOfReachSettles()
{
    // the kid's left hand toward a point two to three body heights away (the 16th target of
    // bench_reach), the default 4-level stack from the zero pose: Gauss–Newton alone converges
    // linearly at a rate close to 1 there (the optimum is large-residual: the body stretched
    // toward a point it cannot touch) and spends its 200 iterations; with Newton's steps the solve
    // settles at a stationary point of every level
    const auto model = load("kid/kid.urdf");
    Solver solver(model);
    const test::Humanoid robot = test::humanoids().front();
    const Eigen::Vector3d target = test::handTargets(*model, robot, 20, 16)[15];
    const test::SweepCase newton = test::sweepCase(solver, *model, robot, target);
    QVERIFY2(newton.status != SolveStatus::BudgetExhausted, qPrintable(QString("%1 iterations").arg(newton.iterations)));
    QVERIFY2(newton.settled, qPrintable(QString("10 more iterations moved a joint by %1 rad").arg(newton.lastMotion)));
    QCOMPARE(newton.worseLevel, 0);
    QCOMPARE(newton.descentLevel, 0);
    QVERIFY(newton.handResidual > 0.5); // out of reach indeed (m)
    SolverOptions gaussNewton;
    gaussNewton.newtonSteps = false;
    const test::SweepCase without = test::sweepCase(solver, *model, robot, target, gaussNewton);
    QVERIFY2(without.status == SolveStatus::BudgetExhausted, toString(without.status).data());
    qInfo("hand %.4f m short after %d iterations; %.4f m short after the %d of Gauss-Newton alone", newton.handResidual, newton.iterations,
          without.handResidual, without.iterations);
    // Newton's steps allocate nothing: the whole solve allocates what one iteration does
    const TaskStack stack = test::defaultWholeBodyStack(*model, robot, target);
    const Eigen::VectorXd start = test::startPose(*model);
    SolverOptions one;
    one.maxIterations = 1;
    long oneCount = 0, allCount = 0;
    {
        test::AllocationScope scope;
        QVERIFY(solver.solve(stack, start, one).ok());
        oneCount = scope.count();
    }
    {
        test::AllocationScope scope;
        QVERIFY(solver.solve(stack, start).ok());
        allCount = scope.count();
    }
    QCOMPARE(allCount, oneCount);
}

void TestSolver::wholeBodyTargetsSettleWithinTheBudget()
{
    // the first 40 targets of bench_reach on the kid, half of them two to three body heights
    // away: each solve ends before its 200 iterations, with no level worse than at the start.
    // Fails with Newton's steps clamped onto the joint limits (target 1 spends the budget) and,
    // with them shortened onto the first limit, while the multipliers counted the joints held
    // on a limit (target 9)
    const auto model = load("kid/kid.urdf");
    Solver solver(model);
    const test::Humanoid robot = test::humanoids().front();
    const auto targets = test::handTargets(*model, robot, 20, 16);
    int settled = 0, maxIterations = 0;
    for (std::size_t i = 0; i < targets.size(); ++i) {
        const test::SweepCase c = test::sweepCase(solver, *model, robot, targets[i]);
        QVERIFY2(c.status != SolveStatus::BudgetExhausted, qPrintable(QString("target %1: %2 iterations, hand %3 m short").arg(i).arg(c.iterations).arg(c.handResidual)));
        QVERIFY2(c.worseLevel == 0, qPrintable(QString("target %1: level %2 ended worse than it started").arg(i).arg(c.worseLevel)));
        QVERIFY2(c.descentLevel == 0, qPrintable(QString("target %1: level %2 stopped where a step still lowers it").arg(i).arg(c.descentLevel)));
        settled += c.settled;
        maxIterations = std::max(maxIterations, c.iterations);
        // target 4: the hand's Newton step at rounding level ended it after 27 iterations, where
        // Gauss–Newton's step still moved the robot 0.05 rad when started afresh
        if (i == 4)
            QVERIFY2(c.settled, qPrintable(QString("target 4: 10 more iterations move a joint by %1").arg(c.lastMotion)));
    }
    qInfo("%d of %zu settled (10 more iterations move no joint by 1e-9 rad); at most %d iterations", settled, targets.size(), maxIterations);
    // target 812 of bench_reach's 1000, 0.21 m above the left sole: the hand reaches it, and the
    // rest pose crept along the hand's curved manifold with steps the line search halved to 2⁻¹¹
    // until the budget ran out (before the rest pose took Newton's step there and the settling
    // test stopped counting iterations that lower no level); now it stops in 41 iterations
    const auto thousand = test::handTargets(*model, robot, 500, 16);
    const test::SweepCase creeping = test::sweepCase(solver, *model, robot, thousand[812]);
    QVERIFY2(creeping.status != SolveStatus::BudgetExhausted, qPrintable(QString("target 812: %1 iterations").arg(creeping.iterations)));
    QVERIFY(creeping.handResidual < 1e-6);
    QCOMPARE(creeping.worseLevel, 0);
    // targets where a solve started where the last one stopped moved the robot again:
    // - 574, reached: the rest pose's next step gains 1e-12 of it by letting the pinned foot slip
    //   2e-14 m (8e-7 rad);
    // - 9 and 259, out of reach: the rest pose stopped where its trials failed at every step
    //   length, the restoration trading the feet against the hand (1.6e-4 and 2.2e-4 rad);
    // - 929, out of reach: it spent the budget on trials that gained rounding of the hand's
    //   residual (now 38 iterations);
    // - 856, 5.7 mm out of reach: the hand's steps won back 3e-11 m of what the feet's and the
    //   centre of mass's corrections had cost it while moving the rest pose 3e-5 rad either way, a
    //   cycle that spent the budget (now 26 iterations, settled);
    // and two of the 2000 targets after those 1000 (bench_reach 3000, whose first 1000 are these):
    // - 1684, 9.9 cm out of reach: the rest pose gained 3.3e-7 an iteration for 2.1e-10 m of the
    //   hand at its optimum, which the hand's step won back for 9e-6 of the rest pose, a cycle
    //   that spent the budget (before the held optimum, kHeldOptimumRise);
    // - 1366, 4.7 cm out of reach: a hand step that won 4.4e-13 m raised the centre of mass by
    //   1.3e-11 m, whose correction then raised the hand (1.1e-4 rad when started afresh)
    const auto more = test::handTargets(*model, robot, 1500, 16);
    for (int i : {574, 9, 259, 929, 856, 1684, 1366}) {
        const test::SweepCase c = test::sweepCase(solver, *model, robot, more[i]);
        QVERIFY2(c.status != SolveStatus::BudgetExhausted, qPrintable(QString("target %1: %2 iterations").arg(i).arg(c.iterations)));
        QVERIFY2(c.settled, qPrintable(QString("target %1: 10 more iterations move a joint by %2").arg(i).arg(c.lastMotion)));
        QCOMPARE(c.worseLevel, 0);
    }
}

void TestSolver::sharedHumanoidTargetsSettleWithinTheBudget()
{
    // targets of bench_reach's 1000 on the humanoids from outside the project:
    // - iCub's 477, 623, 817 and 953, 1.7 to 2.3 m out of reach: the hand's Newton steps ran out
    //   the 200 iterations, in a cycle of a full step and one cut to 2⁻¹⁰, or converging linearly
    //   (a fresh start from iteration 100 reaches the optimum in 20), until a run of Newton's steps
    //   that gains too little goes back to Gauss–Newton;
    // - iCub's 643, 1.6 m out of reach: Newton's steps shrank by 2/3 an iteration toward a
    //   degenerate minimum (263 iterations), until they were offered their extrapolation;
    // - Wolfgang's 152, reached: its rest pose moved 2.3e-5 rad in 10 more iterations;
    // and of the 2000 after them (bench_reach 3000), iCub's 2552 and 2840, reached in the end: hand
    // steps that won less than 5e-10 m while raising the levels above by up to 5e-12 m spent the
    // budget (before such gains bought no rise beyond rounding)
    MARIONETTE_REQUIRE_SHARED_ROBOTS();
    const std::vector<std::pair<test::Humanoid, std::vector<int>>> cases = {{test::humanoids()[2], {477, 623, 643, 817, 953, 2552, 2840}},
                                                                           {test::humanoids()[1], {152}}};
    for (const auto& [robot, indices] : cases) {
        auto loaded = loadUrdfFile(test::sharedRobotPath(QString::fromStdString(robot.urdf)));
        QVERIFY2(loaded.ok(), loaded ? "" : loaded.error().message().c_str());
        const Model& model = *loaded->model;
        Solver solver(loaded->model);
        const auto targets = test::handTargets(model, robot, 1500, 16);
        for (int i : indices) {
            const test::SweepCase c = test::sweepCase(solver, model, robot, targets[i]);
            const QString what = QString::fromStdString(robot.name) + QString(" target %1").arg(i);
            QVERIFY2(c.status != SolveStatus::BudgetExhausted, qPrintable(what + QString(": %1 iterations, hand %2 m short").arg(c.iterations).arg(c.handResidual)));
            QVERIFY2(c.settled, qPrintable(what + QString(": 10 more iterations move a joint by %1").arg(c.lastMotion)));
            QCOMPARE(c.worseLevel, 0);
        }
    }
}

void TestSolver::levelStepLeavesTheLevelsAbove()
{
    // the projection itself, before any step-size control: on random humanoid configurations and
    // stacks, the step of levels 2–4 moves the levels above by less than 1e-13 per unit step
    // (1000 times below the 1e-10 the step-size control tolerates), joint-limit clamping included,
    // wherever the levels above keep full rank over the joints left free (smallest singular value
    // of their Jacobian at least 1e-3)
    const auto model = load("kid/kid.urdf");
    Solver solver(model);
    const int n = model->dofCount();
    const Eigen::VectorXd lower = model->lowerLimits(), upper = model->upperLimits();
    std::mt19937 random(4711);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto [zeroLeft, zeroRight] = test::squatHands(*model, 0.0);
    int checked = 0, clampedSteps = 0;
    double worst = 0.0;
    for (int c = 0; c < 1000; ++c) {
        Eigen::VectorXd q(n);
        for (int i = 0; i < n; ++i)
            q[i] = lower[i] + (0.1 + 0.8 * unit(random)) * (upper[i] - lower[i]);
        auto jitter = [&](double size) { return Eigen::Vector3d(size * (2 * unit(random) - 1), size * (2 * unit(random) - 1), size * (2 * unit(random) - 1)); };
        const TaskStack stack = test::humanoidStack(*model, zeroLeft + jitter(0.25), zeroRight + jitter(0.25), Eigen::Vector2d(0.03 * (2 * unit(random) - 1), -0.05));
        for (int level = 2; level <= 4; ++level) {
            const auto step = solver.levelStep(stack, q, level);
            QVERIFY(step.ok());
            Eigen::MatrixXd above(0, n), rows;
            Eigen::VectorXd errors;
            for (int higher = 1; higher < level; ++higher) {
                levelRows(*model, stack, q, higher, rows, errors);
                above.conservativeResize(above.rows() + rows.rows(), Eigen::NoChange);
                above.bottomRows(rows.rows()) = rows;
            }
            Eigen::MatrixXd free = above;
            bool clamped = false;
            for (int i = 0; i < n; ++i)
                if (q[i] + (*step)[i] <= lower[i] + 1e-12 || q[i] + (*step)[i] >= upper[i] - 1e-12) {
                    free.col(i).setZero();
                    clamped = true;
                }
            if (Eigen::JacobiSVD<Eigen::MatrixXd>(free).singularValues().minCoeff() < 1e-3 || step->norm() == 0.0)
                continue;
            const double leak = (above * *step).norm() / step->norm();
            worst = std::max(worst, leak);
            ++checked;
            clampedSteps += clamped ? 1 : 0;
            QVERIFY2(leak < 1e-13, qPrintable(QString("case %1, level %2: the levels above moved by %3 per unit step%4").arg(c).arg(level).arg(leak).arg(clamped ? " (joints clamped)" : "")));
        }
    }
    QVERIFY(checked > 2000);
    QVERIFY(clampedSteps > 200);
    qInfo("%d steps (%d with joints clamped onto their limits): the levels above moved by at most %.1e per unit step", checked, clampedSteps, worst);
}

void TestSolver::stabilisationKeepsNearSingularLevelsAbove()
{
    // eq. 5.9: level 1 holds the finger of a nearly stretched arm (its smallest singular value
    // about 4e-4, where the damped projector N = I − Ĵᵀ(ĴĴᵀ + εI)⁻¹Ĵ keeps ε / (σ² + ε) ≈ 6e-4 of
    // that direction); level 2 bends joint 2. The step must leave the finger where it is: without
    // the N³ of eq. 5.9 the step (J N)† e alone moves it
    const auto model = load("planar3/planar3.urdf");
    Solver solver(model);
    const int finger = model->findLink("finger");
    const Eigen::VectorXd q = Eigen::Vector3d(0.3, 1e-3, -5e-4);
    TaskStack stack;
    stack.tasks = {positionTask("hold", 1, finger, linkPosition(*model, q, finger))};
    Task bend;
    bend.id = "bend";
    bend.kind = TaskKind::JointValue;
    bend.level = 2;
    bend.dof = 1;
    bend.targetValue = 0.5;
    stack.tasks.push_back(bend);
    const auto step = solver.levelStep(stack, q, 2);
    QVERIFY(step.ok());
    Eigen::MatrixXd above, j2;
    Eigen::VectorXd e1, e2;
    levelRows(*model, stack, q, 1, above, e1);
    levelRows(*model, stack, q, 2, j2, e2);
    const double leak = (above * *step).norm();
    // the same step without the stabilisation
    const Eigen::MatrixXd gram = above * above.transpose() + 1e-10 * Eigen::MatrixXd::Identity(3, 3);
    const Eigen::MatrixXd nullspace = Eigen::Matrix3d::Identity() - above.transpose() * gram.ldlt().solve(above);
    const Eigen::VectorXd plain = referenceStep<double>(j2 * nullspace, e2);
    const double plainLeak = (above * plain).norm();
    qInfo("finger moved by %.2e m with N³, %.2e m without (steps %.2e and %.2e rad)", leak, plainLeak, step->norm(), plain.norm());
    QVERIFY2(plainLeak > 1e-9, "the case is near-singular enough for the unstabilised step to move the finger");
    QVERIFY2(leak < 1e-3 * plainLeak, qPrintable(QString("the finger moved by %1 m").arg(leak)));
}

namespace {

// the centre of mass's offset from the balance task's target, on its two controlled axes (m)
Eigen::Vector2d comOffset(const Model& model, const TaskStack& stack, const Eigen::VectorXd& q)
{
    KinematicsData data(model);
    forwardKinematics(model, data, q);
    const Task& balance = *stack.find("com");
    return (centerOfMass(model, data, balance.base) - balance.targetPosition).head<2>();
}

// the distance from `u` to the square of half-width `half` around the origin (0 inside)
double outsideSquare(const Eigen::Vector2d& u, double half)
{
    return (u.cwiseAbs().array() - half).cwiseMax(0.0).matrix().norm();
}

} // namespace

void TestSolver::balanceRegionLeavesTheBodyFree()
{
    // the hands reach 12 cm forward of a crouch: with the centre of mass held at a point the body
    // must hold it there exactly; with a region it may move, and stays inside
    const auto model = load("kid/kid.urdf");
    Solver solver(model);
    const auto [left, right] = test::squatHands(*model, 0.5);
    const Eigen::Vector3d forward(0.12, 0.0, 0.0);
    TaskStack point = test::humanoidStack(*model, left + forward, right + forward);
    const auto held = solver.solve(point, Eigen::VectorXd::Zero(model->dofCount()));
    QVERIFY(held.ok());
    QVERIFY(comOffset(*model, point, held->q).norm() < 1e-5);

    TaskStack region = point;
    const double half = 0.03; // m
    region.find("com")->region = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
    const auto free = solver.solve(region, Eigen::VectorXd::Zero(model->dofCount()));
    QVERIFY(free.ok());
    const Eigen::Vector2d offset = comOffset(*model, region, free->q);
    QVERIFY2(offset.norm() > 1e-3, qPrintable(QString("the centre of mass stayed at its point: %1 m").arg(offset.norm())));
    QVERIFY2(outsideSquare(offset, half) < 1e-5, qPrintable(QString("%1 m outside the region").arg(outsideSquare(offset, half))));
    // the freedom serves the hands: they end nearer their targets than with the point
    auto hands = [](const SolveResult& result) {
        double sum = 0.0;
        for (const TaskReport& report : result.tasks)
            if (report.level == 3)
                sum += report.residual;
        return sum;
    };
    QVERIFY2(hands(*free) <= hands(*held) + 1e-9, qPrintable(QString("%1 m against %2 m").arg(hands(*free)).arg(hands(*held))));
    QVERIFY(free->status != SolveStatus::BudgetExhausted);
}

void TestSolver::balanceRegionLeadsBackToItsEdge()
{
    // the target 20 cm behind the robot with a 3 cm region: the centre of mass goes to the edge of
    // the region nearest to where it is, not to the target
    const auto model = load("kid/kid.urdf");
    Solver solver(model);
    const auto [left, right] = test::squatHands(*model, 0.5);
    TaskStack stack = test::humanoidStack(*model, left, right);
    const Eigen::VectorXd start = solver.solve(stack, Eigen::VectorXd::Zero(model->dofCount()))->q;
    Task& balance = *stack.find("com");
    balance.targetPosition.x() += 0.05;
    const double half = 0.03;
    balance.region = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
    const auto result = solver.solve(stack, start);
    QVERIFY(result.ok());
    const Eigen::Vector2d offset = comOffset(*model, stack, result->q);
    QVERIFY2(outsideSquare(offset, half) < 1e-5, qPrintable(QString("%1 m outside the region").arg(outsideSquare(offset, half))));
    QVERIFY2(offset.x() < -half + 0.005, qPrintable(QString("offset %1 m: not at the near edge").arg(offset.x())));
    // the task reports no error inside its region
    for (const TaskReport& report : result->tasks)
        if (report.id == "com")
            QVERIFY(report.residual < 1e-5);
    // a region that is not convex around the target is refused, naming the task
    balance.region = {{0.01, 0.01}, {0.02, 0.01}, {0.02, 0.02}};
    const auto refused = solver.solve(stack, start);
    QVERIFY(!refused.ok());
    QVERIFY2(refused.error().message().find("com") != std::string::npos && refused.error().message().find("region") != std::string::npos,
             refused.error().message().c_str());
}

void TestSolver::pseudoinverseMatchesLongDoubleNearSingularity_data()
{
    QTest::addColumn<double>("bend"); // rad: the arm's distance from the stretched pose
    QTest::newRow("1e-3 rad from stretched") << 1e-3;
    QTest::newRow("1e-5 rad from stretched") << 1e-5;
    QTest::newRow("1e-7 rad from stretched") << 1e-7;
}

void TestSolver::pseudoinverseMatchesLongDoubleNearSingularity()
{
    // one level, the finger of a nearly stretched arm toward a point beside it: the solver's step
    // against the same damped pseudoinverse computed in long double from the same J and e
    QFETCH(double, bend);
    const auto model = load("planar3/planar3.urdf");
    Solver solver(model);
    const int finger = model->findLink("finger");
    const Eigen::VectorXd q = Eigen::Vector3d(0.3, bend, -0.5 * bend);
    const Eigen::Vector3d tip = linkPosition(*model, q, finger);
    const Eigen::Vector3d radial = tip.normalized();
    const Eigen::Vector3d tangent(-radial.y(), radial.x(), 0.0);
    TaskStack stack;
    stack.tasks = {positionTask("reach", 1, finger, tip + 1e-3 * tangent + 1e-9 * radial)};
    const auto step = solver.levelStep(stack, q, 1);
    QVERIFY(step.ok());
    Eigen::MatrixXd j;
    Eigen::VectorXd e;
    levelRows(*model, stack, q, 1, j, e);
    using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
    using VectorL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
    const VectorL reference = referenceStep<long double>(j.cast<long double>(), e.cast<long double>());
    const Eigen::VectorXd referenceD = reference.cast<double>();
    const double error = (*step - referenceD).norm() / referenceD.norm();
    const Eigen::JacobiSVD<MatrixL> svd(j.cast<long double>());
    qInfo("smallest singular value %.2Le, step %.3e rad, relative error %.2e", svd.singularValues()[1], referenceD.norm(), error);
    QVERIFY2(error < 1e-9, qPrintable(QString("relative error %1").arg(error)));
}

QTEST_GUILESS_MAIN(TestSolver)
#include "test_solver.moc"
