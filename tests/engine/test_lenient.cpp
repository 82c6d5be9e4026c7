// Lenient URDF loading: what ROS tools accept loads, with a warning naming the element and the
// reason, and the model behaves as the warning says.

#include "testsupport.hpp"

#include <marionette/urdf.hpp>

#include <QtTest>

#include <cmath>

namespace test = marionette::test;
using namespace marionette;

class TestLenient : public QObject {
    Q_OBJECT

private slots:
    void warns_data();
    void warns();
    void fixedMimicIsIgnored();
    void mimicOfFixedJointMovesOnItsOwn();
    void limitWithoutBoundsIsUnlimited();
    void massWarnings();
    void unpairedClosingFrameIsNotALoop();
    void unresolvedMeshesSayWhy();
    void cleanRobotHasNoWarnings();
};

namespace {

LoadedModel load(const char* relative, const std::vector<std::string>& packagePaths = {})
{
    UrdfOptions options;
    options.packagePaths = packagePaths;
    options.useRosPackagePath = false;
    auto loaded = loadUrdfFile(test::testDataPath(relative), options);
    if (!loaded)
        qFatal("%s", loaded.error().message().c_str());
    return std::move(loaded).value();
}

// The warnings whose place and reason hold both fragments.
int countWarnings(const LoadedModel& loaded, const QString& where, const QString& reason)
{
    int count = 0;
    for (const Warning& warning : loaded.warnings)
        if (QString::fromStdString(warning.where).contains(where) && QString::fromStdString(warning.reason).contains(reason))
            ++count;
    return count;
}

QString allWarnings(const LoadedModel& loaded)
{
    QStringList lines;
    for (const Warning& warning : loaded.warnings)
        lines << QString::fromStdString(warning.message());
    return lines.join('\n');
}

} // namespace

void TestLenient::warns_data()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<QString>("where");
    QTest::addColumn<QString>("reason");
    QTest::newRow("mimic on a fixed joint") << "urdf/lenient/fixed_mimic.urdf" << "joint 'finger_right_joint' at line"
                                           << "a fixed joint cannot mimic another joint: its <mimic> of 'finger_left_joint' is ignored";
    QTest::newRow("mimic of a fixed joint") << "urdf/lenient/mimic_of_fixed.urdf" << "joint 'finger_right_joint' at line"
                                           << "mimics the fixed joint 'finger_left_joint': the <mimic> is ignored";
    QTest::newRow("limit without bounds") << "urdf/lenient/limit_without_bounds.urdf" << "joint 'crank_joint' at line 7"
                                         << "neither lower nor upper: the joint is unlimited in position";
    QTest::newRow("missing inertials") << "urdf/lenient/missing_inertials.urdf" << ""
                                      << "2 links have geometry but no <inertial> (mass 0 kg): 'base', 'upper_arm'";
    QTest::newRow("massless robot") << "urdf/lenient/massless.urdf" << "" << "the robot has no mass (0 kg)";
    QTest::newRow("unpaired closing frame") << "urdf/lenient/unpaired_closing.urdf" << "link 'closing_bar_1' at line"
                                           << "has no partner 'closing_bar_2': loop 'bar' is not closed";
}

void TestLenient::warns()
{
    QFETCH(QString, file);
    QFETCH(QString, where);
    QFETCH(QString, reason);
    const LoadedModel loaded = load(file.toUtf8().constData());
    QVERIFY2(countWarnings(loaded, where, reason) == 1, qPrintable(allWarnings(loaded)));
    for (const Warning& warning : loaded.warnings)
        QVERIFY2(QString::fromStdString(warning.file).endsWith(file.section('/', -1)), warning.file.c_str());
}

void TestLenient::fixedMimicIsIgnored()
{
    const LoadedModel loaded = load("urdf/lenient/fixed_mimic.urdf");
    const Model& model = *loaded.model;
    QCOMPARE(model.dofCount(), 1);
    const Joint& finger = model.joints[model.findJoint("finger_right_joint")];
    QVERIFY(!finger.isMimic());
    QCOMPARE(finger.dof, -1);
}

void TestLenient::mimicOfFixedJointMovesOnItsOwn()
{
    const LoadedModel loaded = load("urdf/lenient/mimic_of_fixed.urdf");
    const Model& model = *loaded.model;
    QCOMPARE(model.dofCount(), 1);
    QCOMPARE(model.findDof("finger_right_joint"), 0);
    QVERIFY(!model.joints[model.findJoint("finger_right_joint")].isMimic());
}

void TestLenient::limitWithoutBoundsIsUnlimited()
{
    const LoadedModel loaded = load("urdf/lenient/limit_without_bounds.urdf");
    const Model& model = *loaded.model;
    const Joint& crank = model.joints[model.findJoint("crank_joint")];
    QVERIFY(std::isinf(crank.limits.lower) && crank.limits.lower < 0);
    QVERIFY(std::isinf(crank.limits.upper) && crank.limits.upper > 0);
    QCOMPARE(crank.limits.velocity, 2.0);
    QCOMPARE(crank.limits.effort, 5.0);
    // a joint with bounds keeps them and is not warned about
    const Joint& slider = model.joints[model.findJoint("slider_joint")];
    QCOMPARE(slider.limits.lower, -0.1);
    QCOMPARE(slider.limits.upper, 0.1);
    QCOMPARE(countWarnings(loaded, "slider_joint", ""), 0);
    QCOMPARE(loaded.warnings.size(), std::size_t(1));
}

void TestLenient::massWarnings()
{
    // some mass: the links without inertials are named, the robot is not called massless
    const LoadedModel partly = load("urdf/lenient/missing_inertials.urdf");
    QCOMPARE(countWarnings(partly, "", "no mass"), 0);
    QCOMPARE(countWarnings(partly, "", "'tool'"), 0); // a frame without geometry needs no inertial
    QCOMPARE(partly.model->totalMass, 1.0);
    // no mass at all: both warnings
    const LoadedModel none = load("urdf/lenient/massless.urdf");
    QCOMPARE(countWarnings(none, "", "no <inertial>"), 1);
    QCOMPARE(countWarnings(none, "", "no mass"), 1);
}

void TestLenient::unpairedClosingFrameIsNotALoop()
{
    const LoadedModel loaded = load("urdf/lenient/unpaired_closing.urdf");
    QVERIFY(loaded.model->loopFrames.empty());
    // a paired loop stays silent
    UrdfOptions options;
    const auto rhomboid = loadUrdfFile(test::robotPath("rhomboid/rhomboid.urdf"), options);
    QVERIFY(rhomboid.ok());
    QCOMPARE(rhomboid->model->loopFrames.size(), std::size_t(1));
    for (const Warning& warning : rhomboid->warnings)
        QVERIFY2(warning.reason.find("partner") == std::string::npos, warning.message().c_str());
}

void TestLenient::unresolvedMeshesSayWhy()
{
    const LoadedModel loaded = load("urdf/lenient/missing_meshes.urdf", {test::testDataPath("urdf/packages")});
    QCOMPARE(loaded.unresolved.size(), std::size_t(3));
    QCOMPARE(loaded.unresolved[0].uri, std::string("package://nowhere_description/meshes/base.stl"));
    QCOMPARE(loaded.unresolved[0].package, std::string("nowhere_description"));
    QVERIFY(loaded.unresolved[0].packageNotFound);
    QCOMPARE(loaded.unresolved[1].package, std::string("demo_description"));
    QVERIFY(!loaded.unresolved[1].packageNotFound);
    QCOMPARE(loaded.unresolved[2].use, std::string("collision"));
    QVERIFY(!loaded.unresolved[2].packageNotFound);
    QCOMPARE(countWarnings(loaded, "link 'base'", "package 'nowhere_description' not found"), 1);
    QCOMPARE(countWarnings(loaded, "link 'arm'", "'package://demo_description/meshes/absent.stl' does not resolve to a file: file absent (package 'demo_description' found at"), 1);
    QCOMPARE(countWarnings(loaded, "link 'arm'", "collision mesh 'meshes/arm_collision.stl' does not resolve to a file: file absent"), 1);
}

void TestLenient::cleanRobotHasNoWarnings()
{
    const auto kid = loadUrdfFile(test::robotPath("kid/kid.urdf"));
    QVERIFY(kid.ok());
    QVERIFY2(kid->warnings.empty(), kid->warnings.empty() ? "" : kid->warnings.front().message().c_str());
}

QTEST_GUILESS_MAIN(TestLenient)
#include "test_lenient.moc"
