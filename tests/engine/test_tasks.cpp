// Tasks: every kind's Jacobian against finite differences of its error, axis selections,
// loop closures found from closing_* frames.

#include "testsupport.hpp"

#include <marionette/stack_json.hpp>
#include <marionette/task_kind.hpp>
#include <marionette/tasks.hpp>
#include <marionette/urdf.hpp>

#include <QtTest>
#include <fstream>
#include <nlohmann/json.hpp>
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

// e(q) = target − ψ(q) and J = ∂ψ/∂q, so ∂e/∂q = −J; checked where the target equals ψ(q) so
// that the rotation-vector errors are exactly linear to first order
Eigen::MatrixXd numericJacobian(const Model& model, const Task& task, const Eigen::VectorXd& q)
{
    const int rows = task.dimension(model);
    Eigen::MatrixXd jacobian(rows, model.dofCount());
    KinematicsData data(model);
    Eigen::VectorXd plus(rows), minus(rows);
    const double h = 1e-6;
    for (int d = 0; d < model.dofCount(); ++d) {
        Eigen::VectorXd qp = q, qm = q;
        qp[d] += h;
        qm[d] -= h;
        forwardKinematics(model, data, qp);
        taskError(model, data, task, plus);
        forwardKinematics(model, data, qm);
        taskError(model, data, task, minus);
        jacobian.col(d) = -(plus - minus) / (2 * h);
    }
    return jacobian;
}

// sets the task's target to its current value at q (error zero)
void targetCurrent(const Model& model, Task& task, const Eigen::VectorXd& q)
{
    KinematicsData data(model);
    forwardKinematics(model, data, q);
    const Eigen::Isometry3d link = data.linkInRoot[task.base].inverse() * (task.link >= 0 ? data.linkInRoot[task.link] : Eigen::Isometry3d::Identity());
    task.targetPosition = task.kind == TaskKind::CenterOfMass ? centerOfMass(model, data, task.base) : Eigen::Vector3d(link * task.pointInLink);
    task.targetOrientation = Eigen::Quaterniond(link.linear());
    task.targetDirection = link.linear() * task.axisInLink;
    if (task.kind == TaskKind::JointValue)
        task.targetValue = q[task.dof];
    if (task.kind == TaskKind::Posture)
        task.restPose = q;
    if (task.kind == TaskKind::LoopClosure)
        task.closureOffset = data.linkInRoot[task.link].inverse() * data.linkInRoot[task.otherLink];
}

} // namespace

class TestTasks : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }
    void jacobianMatchesFiniteDifferences_data();
    void jacobianMatchesFiniteDifferences();
    void selections();
    void errorsPointTowardTarget();
    void axisAlignmentAntipodalStillTurns();
    void loopClosureTasksFromClosingFrames();
    void stackFindsById();
    void kindNames();
    void stackJsonRoundTrip();
    void stackJsonErrors_data();
    void stackJsonErrors();
};

void TestTasks::jacobianMatchesFiniteDifferences_data()
{
    QTest::addColumn<int>("kind");
    QTest::addColumn<QString>("base");
    QTest::addColumn<QString>("link");
    QTest::addColumn<int>("selection"); // 0 all, 1 axis y, 2 line along x, 3 plane normal z in a rotated frame
    // every registered kind: a new kind is checked as soon as it is registered
    for (const TaskKindBehaviour* behaviour : taskKinds()) {
        const TaskKind kind = behaviour->kind;
        const char* name = behaviour->name.data(); // a literal: null-terminated
        for (int selection = 0; selection < 4; ++selection) {
            QTest::addRow("%s torso→r_hand sel%d", name, selection) << int(kind) << "torso" << "r_hand" << selection;
            QTest::addRow("%s l_sole→r_hand sel%d", name, selection) << int(kind) << "l_sole" << "r_hand" << selection;
        }
        QTest::addRow("%s r_hand→l_sole", name) << int(kind) << "r_hand" << "l_sole" << 0;
    }
}

void TestTasks::jacobianMatchesFiniteDifferences()
{
    QFETCH(int, kind);
    QFETCH(QString, base);
    QFETCH(QString, link);
    QFETCH(int, selection);
    const auto model = load("kid/kid.urdf");
    Task task;
    task.kind = TaskKind(kind);
    task.base = model->findLink(base.toStdString());
    task.link = model->findLink(link.toStdString());
    task.otherLink = model->findLink("l_hand");
    task.pointInLink = Eigen::Vector3d(0.01, -0.02, 0.03);
    task.axisInLink = Eigen::Vector3d(1, 2, -0.5).normalized();
    task.dof = 7;
    const Eigen::Matrix3d frame = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    const AxisSelection selections[] = {AxisSelection::all(), AxisSelection::axis(1), AxisSelection::line(0), AxisSelection::plane(2, frame)};
    task.linearAxes = selections[selection];
    task.angularAxes = selections[(selection + 1) % 4];

    std::mt19937 random(42 + selection);
    std::uniform_real_distribution<double> angle(-0.8, 0.8);
    Eigen::VectorXd q(model->dofCount());
    for (int i = 0; i < q.size(); ++i)
        q[i] = angle(random);
    targetCurrent(*model, task, q);

    KinematicsData data(*model);
    forwardKinematics(*model, data, q);
    Eigen::MatrixXd jacobian(task.dimension(*model), model->dofCount());
    taskJacobian(*model, data, task, jacobian);
    Eigen::VectorXd error(task.dimension(*model));
    taskError(*model, data, task, error);
    QVERIFY2(error.norm() < 1e-12, "the target is the current value");
    const Eigen::MatrixXd numeric = numericJacobian(*model, task, q);
    QVERIFY(jacobian.allFinite());
    QVERIFY2((jacobian - numeric).lpNorm<Eigen::Infinity>() < 1e-7,
             qPrintable(QString("max difference %1").arg((jacobian - numeric).lpNorm<Eigen::Infinity>())));
    if (task.kind != TaskKind::JointValue && task.kind != TaskKind::Posture)
        QVERIFY2(jacobian.norm() > 1e-3, "the Jacobian is not trivially zero");
}

void TestTasks::selections()
{
    QCOMPARE(AxisSelection::all().count(), 3);
    QCOMPARE(AxisSelection::axis(2).count(), 1);
    QVERIFY(AxisSelection::axis(2).axes[2]);
    const AxisSelection line = AxisSelection::line(0);
    QCOMPARE(line.count(), 2);
    QVERIFY(!line.axes[0] && line.axes[1] && line.axes[2]);
    const AxisSelection plane = AxisSelection::plane(1);
    QCOMPARE(plane.count(), 1);
    QVERIFY(plane.axes[1]);

    // a position task on a line ignores the error along the line, in the given frame
    const auto model = load("planar3/planar3.urdf");
    Task task;
    task.kind = TaskKind::Position;
    task.link = model->findLink("finger");
    const Eigen::Matrix3d frame = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(); // x along world y
    task.linearAxes = AxisSelection::line(0, frame);
    task.targetPosition = Eigen::Vector3d(1.0, 5.0, 0.0);
    KinematicsData data(*model);
    forwardKinematics(*model, data, Eigen::VectorXd::Zero(3)); // finger at (3, 0, 0)
    Eigen::VectorXd error(task.dimension(*model));
    QCOMPARE(error.size(), 2);
    taskError(*model, data, task, error);
    // rows: frame y (= −world x) then frame z
    QVERIFY(std::abs(error[0] - 2.0) < 1e-12);
    QVERIFY(std::abs(error[1]) < 1e-12);
}

void TestTasks::errorsPointTowardTarget()
{
    const auto model = load("planar3/planar3.urdf");
    KinematicsData data(*model);
    forwardKinematics(*model, data, Eigen::VectorXd::Zero(3));
    Task orientation;
    orientation.kind = TaskKind::Orientation;
    orientation.link = model->findLink("finger");
    orientation.targetOrientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
    Eigen::VectorXd error(3);
    taskError(*model, data, orientation, error);
    QVERIFY((error - Eigen::Vector3d(0, 0, 0.3)).norm() < 1e-12); // rotation vector of R_target R_currentᵀ

    Task axis;
    axis.kind = TaskKind::AxisAlignment;
    axis.link = orientation.link;
    axis.axisInLink = Eigen::Vector3d::UnitX();
    axis.targetDirection = Eigen::Vector3d(0, 1, 0);
    Eigen::VectorXd axisError(axis.dimension(*model));
    QCOMPARE(axisError.size(), 2);
    taskError(*model, data, axis, axisError);
    QVERIFY(std::abs(axisError.norm() - M_PI / 2) < 1e-12); // the misalignment angle
}

void TestTasks::axisAlignmentAntipodalStillTurns()
{
    const auto model = load("planar3/planar3.urdf");
    KinematicsData data(*model);
    forwardKinematics(*model, data, Eigen::VectorXd::Zero(3));
    Task axis;
    axis.kind = TaskKind::AxisAlignment;
    axis.link = model->findLink("finger");
    axis.axisInLink = Eigen::Vector3d::UnitX();
    axis.targetDirection = Eigen::Vector3d(-1, 0, 0);
    Eigen::VectorXd error(2);
    taskError(*model, data, axis, error);
    QVERIFY(std::abs(error.norm() - M_PI) < 1e-12);
    QVERIFY(error.allFinite());
}

void TestTasks::loopClosureTasksFromClosingFrames()
{
    const auto rhomboid = load("rhomboid/rhomboid.urdf");
    const auto loops = loopClosureTasks(*rhomboid, Eigen::VectorXd::Zero(rhomboid->dofCount()));
    QCOMPARE(loops.size(), std::size_t(1));
    QVERIFY(loops[0].kind == TaskKind::LoopClosure);
    QCOMPARE(loops[0].id, std::string("loop:rhombus"));
    QCOMPARE(rhomboid->links[loops[0].link].name, std::string("closing_rhombus_1"));
    QCOMPARE(rhomboid->links[loops[0].otherLink].name, std::string("closing_rhombus_2"));
    QVERIFY(loops[0].closureOffset.isApprox(Eigen::Isometry3d::Identity(), 1e-12));
    QCOMPARE(loops[0].dimension(*rhomboid), 6);
    QVERIFY(loopClosureTasks(*load("planar3/planar3.urdf"), Eigen::VectorXd::Zero(3)).empty());
}

void TestTasks::stackFindsById()
{
    TaskStack stack;
    stack.tasks.resize(2);
    stack.tasks[0].id = "a";
    stack.tasks[1].id = "b";
    QCOMPARE(stack.find("b"), &stack.tasks[1]);
    QVERIFY(stack.find("c") == nullptr);
    const TaskStack& constant = stack;
    QCOMPARE(constant.find("a"), &stack.tasks[0]);
}

void TestTasks::kindNames()
{
    QCOMPARE(toString(TaskKind::CenterOfMass), std::string_view("center_of_mass"));
    QCOMPARE(toString(TaskKind::LoopClosure), std::string_view("loop_closure"));
    QCOMPARE(toString(TaskKind::AxisAlignment), std::string_view("axis_alignment"));
    // the registry: every kind once, found by its name, in the order of the enum
    for (std::size_t i = 0; i < taskKinds().size(); ++i) {
        const TaskKindBehaviour* behaviour = taskKinds()[i];
        QCOMPARE(int(behaviour->kind), int(i));
        QCOMPARE(&behaviourOf(behaviour->kind), behaviour);
        QCOMPARE(toString(behaviour->kind), behaviour->name);
        QVERIFY(taskKindNamed(behaviour->name) == behaviour->kind);
    }
    QVERIFY(!taskKindNamed("unknown"));
}

void TestTasks::stackJsonRoundTrip()
{
    // the golden file reads, and writes back to the same JSON
    const auto model = load("kid/kid.urdf");
    const std::string path = test::testDataPath("stacks/kid_crouch.json");
    const auto document = readStackFile(*model, path);
    QVERIFY2(document.ok(), document.ok() ? "" : document.error().message().c_str());
    QCOMPARE(document->stack.tasks.size(), std::size_t(5));
    const Task& foot = *document->stack.find("right_foot");
    QVERIFY(foot.kind == TaskKind::Pose);
    QCOMPARE(foot.base, model->findLink("l_sole"));
    QCOMPARE(foot.link, model->findLink("r_sole"));
    QVERIFY((foot.targetPosition - Eigen::Vector3d(0, -0.1, 0)).norm() < 1e-12);
    const Task& balance = *document->stack.find("balance");
    QVERIFY(balance.linearAxes.axes[0] && balance.linearAxes.axes[1] && !balance.linearAxes.axes[2]);
    QVERIFY(balance.region.empty());
    QCOMPARE(document->stack.find("rest")->weight, 0.1);
    QVERIFY(document->options.locked[model->findDof("head_pitch")]);
    QCOMPARE(document->options.upperLimits[model->findDof("head_yaw")], 0.5);
    std::ifstream in(path);
    nlohmann::json golden = nlohmann::json::parse(in);
    QCOMPARE(QString::fromStdString(stackToJson(*model, *document).dump(2)), QString::fromStdString(golden.dump(2)));

    // a balance region (m, offsets on the controlled axes) reads and writes back as well
    for (nlohmann::json& task : golden["tasks"])
        if (task["id"] == "balance")
            task["region_m"] = nlohmann::json::array({{-0.05, -0.02}, {0.05, -0.02}, {0.05, 0.02}, {-0.05, 0.02}});
    const auto withRegion = stackFromJson(*model, golden, path, "stack");
    QVERIFY2(withRegion.ok(), withRegion.ok() ? "" : withRegion.error().message().c_str());
    const Task& region = *withRegion->stack.find("balance");
    QCOMPARE(region.region.size(), std::size_t(4));
    QVERIFY((region.region[2] - Eigen::Vector2d(0.05, 0.02)).norm() < 1e-12);
    QCOMPARE(QString::fromStdString(stackToJson(*model, *withRegion).dump(2)), QString::fromStdString(golden.dump(2)));

    // self-collision avoidance as the stack asks for it (m) reads and writes back too
    QVERIFY(!document->selfCollision);
    golden["self_collision"] = {{"avoid", true}, {"margin_m", 0.02}, {"influence_m", 0.06}};
    const auto avoiding = stackFromJson(*model, golden, path, "stack");
    QVERIFY2(avoiding.ok(), avoiding.ok() ? "" : avoiding.error().message().c_str());
    QVERIFY(avoiding->selfCollision && avoiding->selfCollision->avoid);
    QCOMPARE(avoiding->selfCollision->margin, 0.02);
    QCOMPARE(avoiding->selfCollision->influence, 0.06);
    QCOMPARE(QString::fromStdString(stackToJson(*model, *avoiding).dump(2)), QString::fromStdString(golden.dump(2)));
}

void TestTasks::stackJsonErrors_data()
{
    QTest::addColumn<QString>("json");
    QTest::addColumn<QString>("where");
    QTest::addColumn<QString>("reason");
    QTest::newRow("unknown link") << R"({"tasks": [{"id": "a", "kind": "position", "link": "finger", "target": {"position": [0,0,0]}},
                                        {"id": "b", "kind": "position", "link": "nose", "target": {"position": [0,0,0]}}]})"
                                  << "stack.tasks[1].link" << "unknown link 'nose'";
    QTest::newRow("duplicate id") << R"({"tasks": [{"id": "a", "kind": "joint_value", "joint": "joint1", "target": {"value": 1}},
                                        {"id": "a", "kind": "joint_value", "joint": "joint2", "target": {"value": 1}}]})"
                                  << "stack.tasks[1].id" << "duplicate task id 'a'";
    QTest::newRow("infinite") << R"({"tasks": [{"id": "a", "kind": "position", "link": "finger", "target": {"position": [0,"INF",0]}}]})"
                              << "stack.tasks[0].target.position[1]" << "must be finite";
    QTest::newRow("missing target") << R"({"tasks": [{"id": "a", "kind": "pose", "link": "finger", "target": {"position": [0,0,0]}}]})"
                                    << "stack.tasks[0].target.orientation" << "missing";
    QTest::newRow("bad quaternion") << R"({"tasks": [{"id": "a", "kind": "orientation", "link": "finger", "target": {"orientation": {"x": 0, "y": 0, "z": 0, "w": 0}}}]})"
                                    << "stack.tasks[0].target.orientation" << "quaternion has zero length";
    QTest::newRow("unknown kind") << R"({"tasks": [{"id": "a", "kind": "teleport"}]})" << "stack.tasks[0].kind" << "unknown task kind 'teleport'";
    QTest::newRow("unknown joint") << R"({"tasks": [], "solver": {"locked": ["joint9"]}})" << "stack.solver.locked[0]" << "unknown joint 'joint9'";
    QTest::newRow("soft limit outside") << R"({"tasks": [], "solver": {"limits": {"joint1": {"lower": -4}}}})" << "stack.solver.limits.joint1"
                                        << "soft limits must lie inside the URDF's";
    QTest::newRow("bad axis") << R"({"tasks": [{"id": "a", "kind": "position", "link": "finger", "axes": {"select": "line", "along": "w"}, "target": {"position": [0,0,0]}}]})"
                              << "stack.tasks[0].axes.along" << "expected \"x\", \"y\" or \"z\", got 'w'";
    QTest::newRow("weight") << R"({"tasks": [{"id": "a", "kind": "posture", "weight": -1}]})" << "stack.tasks[0].weight" << "must be positive";
    QTest::newRow("no tasks") << R"({"solver": {}})" << "stack.tasks" << "expected an array of tasks";
    QTest::newRow("region on a position task")
        << R"({"tasks": [{"id": "a", "kind": "position", "link": "finger", "region_m": [[-1,-1],[1,-1],[1,1]], "target": {"position": [0,0,0]}}]})"
        << "stack.tasks[0].region_m" << "only a center_of_mass task has a region";
    QTest::newRow("region away from the target")
        << R"({"tasks": [{"id": "a", "kind": "center_of_mass", "axes": {"select": "line", "along": "z"}, "region_m": [[1,1],[2,1],[2,2]], "target": {"position": [0,0,0]}}]})"
        << "stack.tasks[0].region_m"
        << "expected at least 3 corners of a convex counter-clockwise polygon around the target, on a task with two controlled axes";
    QTest::newRow("rest weight") << R"({"tasks": [{"id": "a", "kind": "posture", "rest_weights": {"joint2": 0}}]})"
                                 << "stack.tasks[0].rest_weights.joint2" << "must be positive";
    QTest::newRow("region corner")
        << R"({"tasks": [{"id": "a", "kind": "center_of_mass", "axes": {"select": "line", "along": "z"}, "region_m": [[-1,-1],[1,"a"],[1,1]], "target": {"position": [0,0,0]}}]})"
        << "stack.tasks[0].region_m[1][1]" << "expected a number";
    QTest::newRow("self-collision margin") << R"({"tasks": [], "self_collision": {"avoid": true, "margin_m": 0.2}})"
                                           << "stack.self_collision.margin_m" << "must lie between 0 and 0.05 m";
    QTest::newRow("self-collision avoid") << R"({"tasks": [], "self_collision": {"avoid": "yes"}})"
                                          << "stack.self_collision.avoid" << "expected true or false";
}

void TestTasks::stackJsonErrors()
{
    QFETCH(QString, json);
    QFETCH(QString, where);
    QFETCH(QString, reason);
    const auto model = load("planar3/planar3.urdf");
    nlohmann::json parsed = nlohmann::json::parse(json.toStdString());
    if (json.contains("\"INF\"")) // JSON text cannot spell infinity; documents built in memory can
        parsed["tasks"][0]["target"]["position"][1] = std::numeric_limits<double>::infinity();
    const auto document = stackFromJson(*model, parsed, "project.marionette", "stack");
    QVERIFY(!document.ok());
    QCOMPARE(QString::fromStdString(document.error().file), QString("project.marionette"));
    QCOMPARE(QString::fromStdString(document.error().where), where);
    QCOMPARE(QString::fromStdString(document.error().reason), reason);
}

QTEST_GUILESS_MAIN(TestTasks)
#include "test_tasks.moc"
