// The self-collision model on the bundled humanoid and on every robot of ../shared/robots: it
// builds from the URDF's geometry (meshes as convex hulls), its zero pose has no checked pair in
// contact, and FCL's distances agree with a brute-force distance between the placed hulls.

#include "testsupport.hpp"

#include <marionette/avoidance.hpp>
#include <marionette/collision.hpp>
#include <marionette/kinematics.hpp>
#include <marionette/project.hpp>
#include <marionette/setup.hpp>
#include <marionette/solver.hpp>
#include <marionette/render/meshpoints.hpp>
#include <marionette/urdf.hpp>

#include <QTemporaryDir>
#include <QtTest>

#include <fstream>
#include <numbers>
#include <random>
#include <set>

using namespace marionette;

class TestCollision : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }
    void hullOfPoints();
    void humanoidPairs();
    void sharedRobots_data();
    void sharedRobots();
    void srdfPairsAreHonoured();
    void userChoicesAreSavedInTheProject();
    void avoidanceLeavesTheRestPose_data();
    void avoidanceLeavesTheRestPose();
    void handDraggedIntoTheTorsoStopsAtTheMargin();
};

namespace {

// ---- brute force: the exact distance between two convex polytopes that do not overlap ----

// Ericson, Real-Time Collision Detection, 5.1.5
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0)
        return a;
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3)
        return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0)
        return a + d1 / (d1 - d3) * ab;
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6)
        return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0)
        return a + d2 / (d2 - d6) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
    const double denom = 1 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

// Ericson 5.1.9
double segmentDistance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2, const Eigen::Vector3d& q2)
{
    const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
    const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
    double s = 0, t = 0;
    if (a <= 1e-18 && e <= 1e-18)
        return r.norm();
    if (a <= 1e-18) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = d1.dot(r);
        if (e <= 1e-18) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = d1.dot(d2), denom = a * e - b * b;
            s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0) {
                t = 0;
                s = std::clamp(-c / a, 0.0, 1.0);
            } else if (t > 1) {
                t = 1;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    return ((p1 + d1 * s) - (p2 + d2 * t)).norm();
}

std::vector<Eigen::Vector3d> placed(const ConvexPolytope& hull, const Eigen::Isometry3d& pose)
{
    std::vector<Eigen::Vector3d> points;
    for (const Eigen::Vector3d& v : hull.vertices)
        points.push_back(pose * v);
    return points;
}

std::set<std::pair<int, int>> edgesOf(const ConvexPolytope& hull)
{
    std::set<std::pair<int, int>> edges;
    for (const auto& [a, b, c] : hull.triangles)
        for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}})
            edges.insert({std::min(u, v), std::max(u, v)});
    return edges;
}

// every vertex against every triangle both ways, every edge against every edge
double bruteForceDistance(const ConvexPolytope& a, const Eigen::Isometry3d& aPose, const ConvexPolytope& b, const Eigen::Isometry3d& bPose)
{
    const auto pa = placed(a, aPose), pb = placed(b, bPose);
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [points, other, hull] : {std::tuple{&pa, &pb, &b}, std::tuple{&pb, &pa, &a}})
        for (const Eigen::Vector3d& p : *points)
            for (const auto& [i, j, k] : hull->triangles)
                best = std::min(best, (p - closestOnTriangle(p, (*other)[i], (*other)[j], (*other)[k])).norm());
    const auto ea = edgesOf(a), eb = edgesOf(b);
    for (const auto& [i, j] : ea)
        for (const auto& [k, l] : eb)
            best = std::min(best, segmentDistance(pa[i], pa[j], pb[k], pb[l]));
    return best;
}

Eigen::VectorXd randomConfiguration(const Model& model, std::mt19937& random)
{
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Eigen::VectorXd q(model.dofCount());
    for (int d = 0; d < model.dofCount(); ++d) {
        const JointLimits& limits = model.joints[model.dofJoints[d]].limits;
        const double lower = std::isfinite(limits.lower) ? limits.lower : -std::numbers::pi;
        const double upper = std::isfinite(limits.upper) ? limits.upper : std::numbers::pi;
        q[d] = lower + unit(random) * (upper - lower);
    }
    return q;
}

std::shared_ptr<const Model> load(const std::string& path)
{
    auto loaded = loadUrdfFile(path);
    if (!loaded)
        qFatal("%s", loaded.error().message().c_str());
    return loaded->model;
}

CollisionModel build(const Model& model, int samples = 3000)
{
    CollisionBuildOptions options;
    options.readMesh = render::meshPointsReader();
    options.samples = samples;
    auto built = buildCollisionModel(model, options);
    if (!built)
        qFatal("%s", built.error().message().c_str());
    return std::move(built.value());
}

// every checked pair's distance at q against its avoidance margin: the most it falls short (m;
// negative when every pair is clear), and which pair
double shortfall(const Model& model, const CollisionModel& collision, const std::vector<double>& margins, const Eigen::VectorXd& q, std::string* pairName)
{
    KinematicsData data(model);
    CollisionData workspace(collision);
    std::vector<PairDistance> distances;
    forwardKinematics(model, data, q);
    placeShapes(collision, data, workspace);
    pairDistances(collision, workspace, 0.05, distances);
    double worst = -std::numeric_limits<double>::infinity();
    for (const PairDistance& d : distances)
        if (margins[d.pair] - d.distance > worst) {
            worst = margins[d.pair] - d.distance;
            if (pairName)
                *pairName = model.links[collision.pairs[d.pair].first].name + " / " + model.links[collision.pairs[d.pair].second].name;
        }
    return worst;
}

// the stack's task on a link (the hand a drag moves)
Task* taskOnLink(TaskStack& stack, int link)
{
    for (Task& task : stack.tasks)
        if (task.link == link && task.kind != TaskKind::LoopClosure)
            return &task;
    return nullptr;
}

QString name(PairState state) { return QString::fromUtf8(toString(state).data(), qsizetype(toString(state).size())); }

int pairOf(const Model& model, const CollisionModel& collision, const char* a, const char* b)
{
    const CollisionPair* pair = collision.findPair(model.findLink(a), model.findLink(b));
    return pair ? int(pair - collision.pairs.data()) : -1;
}

// the state of a pair by its links' names, or "no such pair" (links without shapes have none)
QString stateOf(const Model& model, const CollisionModel& collision, const char* a, const char* b)
{
    const int p = pairOf(model, collision, a, b);
    return p < 0 ? QStringLiteral("no such pair") : name(collision.pairs[std::size_t(p)].state);
}

} // namespace

void TestCollision::hullOfPoints()
{
    // a cube's corners with inner and repeated points: 8 vertices, 12 outward triangles
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 8; ++i)
        points.emplace_back(i & 1, i & 2 ? 1 : 0, i & 4 ? 1 : 0);
    points.emplace_back(0.5, 0.5, 0.5);
    points.emplace_back(1, 1, 1);
    auto hull = convexHullOf(points);
    QVERIFY2(hull, hull ? "" : hull.error().message().c_str());
    QCOMPARE(hull->vertices.size(), std::size_t(8));
    QCOMPARE(hull->triangles.size(), std::size_t(12));
    for (const auto& [a, b, c] : hull->triangles) {
        const Eigen::Vector3d normal = (hull->vertices[b] - hull->vertices[a]).cross(hull->vertices[c] - hull->vertices[a]);
        QVERIFY(normal.dot(hull->vertices[a] - Eigen::Vector3d(0.5, 0.5, 0.5)) > 0);
    }
    QVERIFY(!convexHullOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
}

void TestCollision::humanoidPairs()
{
    const auto model = load(test::robotPath("kid/kid.urdf"));
    const CollisionModel collision = build(*model);
    QVERIFY(collision.warnings.empty());
    // one shape per <collision> element
    QCOMPARE(int(collision.shapes.size()), 21);
    // parent and child are never checked; a hand against the torso and a hand against the other
    // hand are (random poses bring them together)
    QCOMPARE(stateOf(*model, collision, "torso", "l_shoulder"), name(PairState::Adjacent));
    QCOMPARE(stateOf(*model, collision, "l_upper_arm", "l_lower_arm"), name(PairState::Adjacent));
    QCOMPARE(stateOf(*model, collision, "r_lower_arm", "torso"), name(PairState::Enabled));
    QVERIFY(collision.enabledPairCount() > 20);
    // the zero pose and a pose with the right forearm across the torso
    KinematicsData data(*model);
    CollisionData workspace(collision);
    std::vector<PairDistance> distances;
    forwardKinematics(*model, data, Eigen::VectorXd::Zero(model->dofCount()));
    placeShapes(collision, data, workspace);
    pairDistances(collision, workspace, 1.0, distances);
    QVERIFY(!distances.empty());
    for (const PairDistance& d : distances)
        QVERIFY2(d.distance > 0, qPrintable(QString::fromStdString(model->links[collision.pairs[d.pair].first].name + " / " +
                                                                   model->links[collision.pairs[d.pair].second].name)));
    Eigen::VectorXd across = Eigen::VectorXd::Zero(model->dofCount());
    across[model->findDof("r_shoulder_pitch")] = -1.3;
    across[model->findDof("r_shoulder_roll")] = -0.2;
    across[model->findDof("r_elbow")] = -2.2;
    forwardKinematics(*model, data, across);
    placeShapes(collision, data, workspace);
    pairDistances(collision, workspace, 1.0, distances);
    double torso = std::numeric_limits<double>::infinity();
    for (const PairDistance& d : distances) {
        const CollisionPair& pair = collision.pairs[d.pair];
        if (pair.first == model->findLink("torso") && model->links[pair.second].name.rfind("r_", 0) == 0)
            torso = std::min(torso, d.distance);
        // the witness points are the distance apart (FCL gives them in the root frame)
        if (d.distance > 0)
            QVERIFY(std::abs((d.pointOnFirst - d.pointOnSecond).norm() - d.distance) < 1e-6);
    }
    QVERIFY2(torso < 0.02, qPrintable(QString::number(torso)));
}

void TestCollision::sharedRobots_data()
{
    QTest::addColumn<QString>("urdf");
    QTest::newRow("wolfgang") << "wolfgang/wolfgang_description/urdf/robot.urdf";
    QTest::newRow("icub") << "icub/example-robot-data/robots/icub_description/robots/icub.urdf";
    QTest::newRow("ur5") << "ur5/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf";
    QTest::newRow("panda") << "panda/example-robot-data/robots/panda_description/urdf/panda.urdf";
    QTest::newRow("solo12") << "solo12/example-robot-data/robots/solo_description/robots/solo12.urdf";
}

void TestCollision::sharedRobots()
{
    QFETCH(QString, urdf);
    if (!test::haveSharedRobots()) {
        if (qgetenv("CI") == "true")
            QFAIL(qPrintable("the shared robots are missing: " + test::sharedRobotsDir()));
        QSKIP("../shared/robots is absent");
    }
    const std::string path = test::sharedRobotPath(urdf);
    auto loaded = loadUrdfFile(path); // package roots: the URDF folder's ancestors
    QVERIFY2(loaded, loaded ? "" : loaded.error().message().c_str());
    const Model& model = *loaded->model;
    const CollisionModel collision = build(model);
    QVERIFY2(collision.warnings.empty(), collision.warnings.empty() ? "" : collision.warnings.front().message().c_str());
    QVERIFY(!collision.shapes.empty());
    QVERIFY(collision.enabledPairCount() > 0);

    // the zero pose: no checked pair in contact
    KinematicsData data(model);
    CollisionData workspace(collision);
    std::vector<PairDistance> distances;
    forwardKinematics(model, data, Eigen::VectorXd::Zero(model.dofCount()));
    placeShapes(collision, data, workspace);
    pairDistances(collision, workspace, 0.0, distances);
    for (const PairDistance& d : distances)
        QVERIFY2(d.distance > 0, qPrintable(QString::fromStdString(model.links[collision.pairs[d.pair].first].name + " / " +
                                                                   model.links[collision.pairs[d.pair].second].name)));

    // 1000 random configurations: the closest apart pair's FCL distance against brute force
    std::mt19937 random(7);
    int compared = 0;
    double worst = 0.0;
    for (int s = 0; s < 1000; ++s) {
        forwardKinematics(model, data, randomConfiguration(model, random));
        placeShapes(collision, data, workspace);
        pairDistances(collision, workspace, std::numeric_limits<double>::infinity(), distances);
        const PairDistance* nearest = nullptr;
        for (const PairDistance& d : distances)
            if (d.distance > 1e-4 && (!nearest || d.distance < nearest->distance))
                nearest = &d;
        if (!nearest)
            continue;
        const CollisionPair& pair = collision.pairs[nearest->pair];
        double brute = std::numeric_limits<double>::infinity();
        for (const int a : collision.linkShapes[pair.first])
            for (const int b : collision.linkShapes[pair.second])
                brute = std::min(brute, bruteForceDistance(collision.shapes[a].hull, data.linkInRoot[pair.first], collision.shapes[b].hull,
                                                           data.linkInRoot[pair.second]));
        worst = std::max(worst, std::abs(brute - nearest->distance));
        QVERIFY2(std::abs(brute - nearest->distance) < 1e-3,
                 qPrintable(QString("configuration %1, %2 / %3: FCL %4 m, brute force %5 m")
                                .arg(s)
                                .arg(QString::fromStdString(model.links[pair.first].name), QString::fromStdString(model.links[pair.second].name))
                                .arg(nearest->distance)
                                .arg(brute)));
        ++compared;
    }
    QVERIFY2(compared > 500, qPrintable(QString::number(compared)));
    qInfo("%d configurations compared, worst difference %.3g m", compared, worst);
}

void TestCollision::srdfPairsAreHonoured()
{
    QTemporaryDir dir;
    const QString srdf = dir.filePath(QStringLiteral("kid.srdf"));
    {
        std::ofstream out(srdf.toStdString());
        out << "<?xml version=\"1.0\"?>\n<robot name=\"kid\">\n  <disable_collisions link1=\"r_lower_arm\" link2=\"torso\" reason=\"Never\"/>\n</robot>\n";
    }
    auto pairs = readSrdfDisabledPairs(srdf.toStdString());
    QVERIFY(pairs);
    QCOMPARE(pairs->size(), std::size_t(1));
    const auto model = load(test::robotPath("kid/kid.urdf"));
    CollisionBuildOptions options;
    options.samples = 500;
    options.srdfDisabled = pairs.value();
    auto built = buildCollisionModel(*model, options);
    QVERIFY(built);
    QCOMPARE(stateOf(*model, *built, "r_lower_arm", "torso"), name(PairState::Srdf));
    // a broken SRDF names the file and the line
    {
        std::ofstream out(srdf.toStdString());
        out << "<robot>\n  <disable_collisions link1=\"a\"/>\n</robot>\n";
    }
    auto broken = readSrdfDisabledPairs(srdf.toStdString());
    QVERIFY(!broken);
    QVERIFY(broken.error().message().find("kid.srdf: line 2") != std::string::npos);
}

void TestCollision::userChoicesAreSavedInTheProject()
{
    const auto model = load(test::robotPath("kid/kid.urdf"));
    Project project;
    project.robot.path = test::robotPath("kid/kid.urdf");
    project.anchorLink = "l_sole";
    project.collision.pairs.push_back({"l_lower_arm", "r_lower_arm", false});
    project.collision.pairs.push_back({"torso", "l_shoulder", true});
    project.collision.margin = 0.02;
    QTemporaryDir dir;
    const std::string path = dir.filePath(QStringLiteral("p.marionette")).toStdString();
    QVERIFY(!saveProject(path, *model, project));
    auto loaded = loadProject(path);
    QVERIFY2(loaded, loaded ? "" : loaded.error().message().c_str());
    QCOMPARE(loaded->project.collision.margin, 0.02);
    QCOMPARE(loaded->project.collision.pairs.size(), std::size_t(2));
    std::vector<Warning> warnings;
    CollisionBuildOptions options;
    options.samples = 200;
    auto collision = projectCollisionModel(loaded->project, *loaded->model, path, options, warnings);
    QVERIFY(collision);
    QVERIFY(warnings.empty());
    QCOMPARE(stateOf(*model, *collision, "l_lower_arm", "r_lower_arm"), name(PairState::UserDisabled));
    QCOMPARE(stateOf(*model, *collision, "torso", "l_shoulder"), name(PairState::UserEnabled));
}

void TestCollision::avoidanceLeavesTheRestPose_data()
{
    QTest::addColumn<QString>("project"); // empty: the kid fresh from its URDF, at its ready pose
    QTest::newRow("kid, ready pose") << QString();
    for (const char* name : {"kid_wave", "kid_hug", "kid_squat", "kid_kick"})
        QTest::newRow(name) << QStringLiteral(MARIONETTE_ROBOTS_DIR "/../resources/projects/%1.marionette").arg(QLatin1String(name));
}

void TestCollision::avoidanceLeavesTheRestPose()
{
    // Turning avoidance on must not move a robot standing at its rest pose: a pair that rests
    // inside the margin (the sample projects' hips and thighs, 4.7 mm apart) keeps the distance it
    // has there instead of being pushed out to the margin, which moved the whole pose
    QFETCH(QString, project);
    std::shared_ptr<const Model> model;
    StackDocument stack;
    if (project.isEmpty()) {
        model = load(test::robotPath("kid/kid.urdf"));
        stack = setupRobot(*model).stack;
    } else {
        auto loaded = loadProject(project.toStdString());
        QVERIFY2(loaded, loaded ? "" : loaded.error().message().c_str());
        model = loaded->model;
        stack = loaded->project.stack;
    }
    const Task* rest = stack.stack.restPoseTask(model->dofCount());
    QVERIFY(rest);
    const auto collision = std::make_shared<const CollisionModel>(build(*model));
    AvoidanceSettings settings; // the default 1 cm margin
    const std::vector<double> margins = pairMargins(*model, *collision, settings, rest->restPose);
    int closer = 0;
    for (std::size_t p = 0; p < margins.size(); ++p)
        if (margins[p] < settings.margin) {
            ++closer;
            qInfo("%s / %s rests %.2f mm apart", model->links[collision->pairs[p].first].name.c_str(), model->links[collision->pairs[p].second].name.c_str(),
                  (margins[p] + 1e-4) * 1e3);
        }
    // the rest pose is clear of every margin
    QVERIFY(shortfall(*model, *collision, margins, rest->restPose, nullptr) <= 0.0);
    // and the stack solved from it is the same with avoidance as without
    Solver plain(model);
    AvoidingSolver avoiding(model, collision, settings);
    auto without = plain.solve(stack.stack, rest->restPose, stack.options);
    auto with = avoiding.solve(stack.stack, rest->restPose, stack.options);
    QVERIFY(without && with);
    std::string pair;
    if (shortfall(*model, *collision, margins, without->q, &pair) <= 0.0) {
        const double moved = (with->q - without->q).cwiseAbs().maxCoeff();
        QVERIFY2(moved < 1e-9, qPrintable(QString("avoidance moved the pose by %1 rad").arg(moved)));
    } else {
        qInfo("the stack's own solve brings %s inside its margin: avoidance moves it", pair.c_str());
        QVERIFY(shortfall(*model, *collision, margins, with->q, nullptr) < 5e-4);
    }
    // the margins are the solver's own
    QVERIFY(avoiding.margins() == margins);
    qInfo("%d pairs rest closer than the margin", closer);
}

void TestCollision::handDraggedIntoTheTorsoStopsAtTheMargin()
{
    // a drag of the kid's right hand into its chest, step by step as the editor solves it (each
    // step from the last pose): the arm stops at the margin, every pair keeps its margin, the
    // feet stay pinned and balance holds, and the legs do not fold into other contacts (with
    // constraints linearised once per solve and placed above the feet's pins, they did: the right
    // foot left its pin by 10 cm); dragged back, the hand follows
    const auto model = load(test::robotPath("kid/kid.urdf"));
    const auto collision = std::make_shared<const CollisionModel>(build(*model));
    const RobotSetup setup = setupRobot(*model);
    AvoidanceSettings settings;
    for (const Foot& foot : setup.roles.feet)
        settings.supportLinks.push_back(foot.link);
    AvoidingSolver avoiding(model, collision, settings);
    TaskStack stack = setup.stack.stack;
    Task* hand = taskOnLink(stack, setup.roles.rightHand);
    QVERIFY(hand && hand->kind == TaskKind::Position);
    KinematicsData data(*model);
    forwardKinematics(*model, data, setup.restPose);
    const Eigen::Vector3d from = hand->targetPosition;
    const Eigen::Isometry3d torso = relativeTransform(*model, data, hand->base, model->findLink("torso"));
    const Eigen::Vector3d to = torso.translation(); // the torso's origin, in the hand task's base frame (m)
    QVERIFY((to - from).norm() > 0.1);
    const std::vector<double> margins = pairMargins(*model, *collision, AvoidanceSettings{}, setup.restPose);
    Eigen::VectorXd q = setup.restPose;
    double worst = -1.0;
    std::string worstPair;
    constexpr int steps = 40;
    int exhausted = 0;
    for (int step = 1; step <= steps; ++step) {
        hand->targetPosition = from + (to - from) * (double(step) / steps);
        auto solved = avoiding.solve(stack, q, setup.stack.options);
        QVERIFY2(solved, solved ? "" : solved.error().message().c_str());
        exhausted += solved->status == SolveStatus::BudgetExhausted;
        q = solved->q;
        std::string pair;
        const double s = shortfall(*model, *collision, margins, q, &pair);
        if (s > worst) {
            worst = s;
            worstPair = pair;
        }
        // the levels above the hand hold: the feet and the balance
        for (const TaskReport& report : solved->tasks)
            if (report.level < hand->level)
                QVERIFY2(report.residual < 1e-4, qPrintable(QString("step %1: %2 off by %3").arg(step).arg(QString::fromStdString(report.id)).arg(report.residual)));
    }
    // no pair comes inside its margin by more than half a millimetre (the constraints' linearisation)
    QVERIFY2(worst < 5e-4, qPrintable(QString("%1 is %2 mm inside its margin").arg(QString::fromStdString(worstPair)).arg(worst * 1e3)));
    // the hand stopped short of its target inside the chest
    forwardKinematics(*model, data, q);
    const Eigen::Vector3d reached = relativeTransform(*model, data, hand->base, hand->link) * hand->pointInLink;
    QVERIFY((reached - to).norm() > 0.03);
    // the legs barely move: what gives way is the hand, not the stance
    double legs = 0.0;
    for (int d = 0; d < model->dofCount(); ++d) {
        const std::string& joint = model->joints[model->dofJoints[d]].name;
        if (joint.find("hip") != std::string::npos || joint.find("knee") != std::string::npos || joint.find("ankle") != std::string::npos)
            legs = std::max(legs, std::abs(q[d] - setup.restPose[d]));
    }
    qInfo("legs moved by up to %.3f rad; the closest pair is %.2f mm inside its margin; %d of %d steps spent the budget", legs, worst * 1e3, exhausted, steps);
    QVERIFY2(legs < 0.1, qPrintable(QString::number(legs)));
    // and every step settles (a frame of the editor's drag ends its solve)
    QCOMPARE(exhausted, 0);
    // dragged back out, the hand does not stick to the chest: it follows to where it started
    for (int step = steps - 1; step >= 0; --step) {
        hand->targetPosition = from + (to - from) * (double(step) / steps);
        auto solved = avoiding.solve(stack, q, setup.stack.options);
        QVERIFY(solved);
        q = solved->q;
    }
    forwardKinematics(*model, data, q);
    const Eigen::Vector3d back = relativeTransform(*model, data, hand->base, hand->link) * hand->pointInLink;
    QVERIFY2((back - from).norm() < 1e-4, qPrintable(QString::number((back - from).norm())));
}

QTEST_GUILESS_MAIN(TestCollision)
#include "test_collision.moc"
