// BVH motion capture: the reader (hierarchy, motion, channel orders, bad input), the default
// mapping of common skeleton names, and a person waving made into a robot clip that raises the
// same hand at the same time and keeps both feet on the ground.

#include "testsupport.hpp"

#include <marionette/bake.hpp>
#include <marionette/bvh.hpp>
#include <marionette/kinematics.hpp>
#include <marionette/mocap.hpp>
#include <marionette/solver.hpp>
#include <marionette/urdf.hpp>

#include <QtTest>

#include <cmath>
#include <numbers>
#include <sstream>

using namespace marionette;

class TestBvh : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }
    void channelOrder_data();
    void channelOrder();
    void badInputIsAnError_data();
    void badInputIsAnError();
    void defaultMapping_data();
    void defaultMapping();
    void wavingPerson();
};

namespace {

std::string twoJoints(const char* order, const char* values)
{
    return std::string("HIERARCHY\nROOT A\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                       "  JOINT B\n  {\n    OFFSET 1 0 0\n    CHANNELS 2 ") +
           order + "\n    End Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n1 2 3 90 0 0 " + values + "\n";
}

constexpr int waveFrames = 91;            // 3 s at 30 Hz
constexpr double waveFrameTime = 1.0 / 30.0;
constexpr int wavePeakFrame = 45;         // the right arm is highest at 1.5 s

// A person 1.7 m tall (centimetres, y up, facing +z, left at +x) standing still and raising the
// right arm sideways to 160° and back (sin² bump), waving the hand at the wrist meanwhile.
std::string wavingBvh(const std::string& prefix)
{
    auto leg = [&](const char* side, double x) {
        const std::string s = prefix + side;
        return "  JOINT " + s + "UpLeg\n  {\n    OFFSET " + std::to_string(x) + " -5 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n" +
               "    JOINT " + s + "Leg\n    {\n      OFFSET 0 -42 0\n      CHANNELS 3 Zrotation Xrotation Yrotation\n" +
               "      JOINT " + s + "Foot\n      {\n        OFFSET 0 -40 0\n        CHANNELS 3 Zrotation Xrotation Yrotation\n" +
               "        End Site\n        {\n          OFFSET 0 -5 12\n        }\n      }\n    }\n  }\n";
    };
    auto arm = [&](const char* side, double x) {
        const std::string s = prefix + side;
        return "    JOINT " + s + "Shoulder\n    {\n      OFFSET " + std::to_string(x * 5) + " 35 0\n      CHANNELS 3 Zrotation Xrotation Yrotation\n" +
               "      JOINT " + s + "Arm\n      {\n        OFFSET " + std::to_string(x * 12) + " 0 0\n        CHANNELS 3 Zrotation Xrotation Yrotation\n" +
               "        JOINT " + s + "ForeArm\n        {\n          OFFSET 0 -28 0\n          CHANNELS 3 Zrotation Xrotation Yrotation\n" +
               "          JOINT " + s + "Hand\n          {\n            OFFSET 0 -25 0\n            CHANNELS 3 Zrotation Xrotation Yrotation\n" +
               "            End Site\n            {\n              OFFSET 0 -8 0\n            }\n          }\n        }\n      }\n    }\n";
    };
    std::string text = "HIERARCHY\nROOT " + prefix + "Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
    text += leg("Left", 9) + leg("Right", -9);
    text += "  JOINT " + prefix + "Spine\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 Xrotation Yrotation Zrotation\n";
    text += "    JOINT " + prefix + "Neck\n    {\n      OFFSET 0 40 0\n      CHANNELS 3 Zrotation Xrotation Yrotation\n";
    text += "      JOINT " + prefix + "Head\n      {\n        OFFSET 0 10 0\n        CHANNELS 3 Zrotation Xrotation Yrotation\n";
    text += "        End Site\n        {\n          OFFSET 0 15 0\n        }\n      }\n    }\n";
    text += arm("Left", 1) + arm("Right", -1) + "  }\n}\n";
    text += "MOTION\nFrames: " + std::to_string(waveFrames) + "\nFrame Time: 0.0333333333\n";
    // channels in hierarchy order: hips 6, legs 3 × 3 each, spine, neck, head, arms 4 × 3 each
    for (int f = 0; f < waveFrames; ++f) {
        const double t = f * waveFrameTime;
        const double raise = std::pow(std::sin(std::numbers::pi * t / 3.0), 2); // 0 → 1 at 1.5 s → 0
        std::ostringstream row;
        row << "0 92 0 0 0 0";
        for (int i = 0; i < 6 + 3; ++i) // legs, spine, neck, head
            row << " 0 0 0";
        for (int i = 0; i < 4; ++i) // left arm at rest
            row << " 0 0 0";
        row << " 0 0 0";                                                 // right shoulder
        row << " " << -160.0 * raise << " 0 0";                          // right arm: sideways up (−z turns −y towards −x)
        row << " 0 0 0";                                                 // right forearm
        row << " " << 30.0 * std::sin(4 * std::numbers::pi * t) << " 0 0"; // right hand waves at the wrist
        text += row.str() + "\n";
    }
    return text;
}

} // namespace

void TestBvh::channelOrder_data()
{
    QTest::addColumn<QString>("order");
    QTest::addColumn<QString>("values");
    QTest::addColumn<double>("x");
    QTest::addColumn<double>("y");
    QTest::addColumn<double>("z");
    // end = T(1,2,3) Rz(90) · T(1,0,0) R(order) · (0,1,0)
    QTest::newRow("X then Z") << "Xrotation Zrotation" << "90 90" << 1.0 << 2.0 << 3.0;
    QTest::newRow("Z then X") << "Zrotation Xrotation" << "90 90" << 1.0 << 3.0 << 4.0;
    QTest::newRow("lower case, X only") << "xrotation zrotation" << "90 0" << 1.0 << 3.0 << 4.0;
}

void TestBvh::channelOrder()
{
    QFETCH(QString, order);
    QFETCH(QString, values);
    QFETCH(double, x);
    QFETCH(double, y);
    QFETCH(double, z);
    auto motion = parseBvh(twoJoints(order.toUtf8().constData(), values.toUtf8().constData()), "two.bvh");
    QVERIFY2(motion, motion ? "" : motion.error().message().c_str());
    QCOMPARE(int(motion->joints.size()), 3);
    QCOMPARE(motion->channelCount(), 8);
    QCOMPARE(motion->frameTime, 0.04);
    QCOMPARE(motion->joints[2].name, std::string("B_end"));
    const auto world = bvhForwardKinematics(motion.value(), 0);
    QVERIFY2((world[2].translation() - Eigen::Vector3d(x, y, z)).norm() < 1e-12,
             qPrintable(QString("end at %1 %2 %3").arg(world[2].translation().x()).arg(world[2].translation().y()).arg(world[2].translation().z())));
}

void TestBvh::badInputIsAnError_data()
{
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("mention");
    const QString good = QString::fromStdString(twoJoints("Xrotation Zrotation", "0 0"));
    QTest::newRow("empty") << "" << "line 1: expected 'HIERARCHY', found the end of the file";
    QTest::newRow("no root") << "HIERARCHY\nMOTION\n" << "line 2: expected ROOT";
    QTest::newRow("unknown channel") << QString(good).replace("Xrotation Zrotation", "Xrotation Wrotation") << "line 9: unknown channel 'Wrotation'";
    QTest::newRow("too many channels") << QString(good).replace("CHANNELS 2", "CHANNELS 9") << "line 9: CHANNELS needs a count from 0 to 6";
    QTest::newRow("offset not a number") << QString(good).replace("OFFSET 1 0 0", "OFFSET 1 zero 0") << "line 8: 'zero' is not a finite number";
    QTest::newRow("unclosed") << QString(good).replace("}\nMOTION", "MOTION") << "expected JOINT, End Site or '}', found 'MOTION'";
    QTest::newRow("short frame") << QString(good).replace("1 2 3 90 0 0 0 0", "1 2 3 90 0 0 0") << "the file ends in frame 1 of 1";
    QTest::newRow("extra values") << QString(good).replace("1 2 3 90 0 0 0 0", "1 2 3 90 0 0 0 0 7") << "more values than 1 frames of 8 channels";
    QTest::newRow("nan value") << QString(good).replace("1 2 3 90 0 0 0 0", "1 2 3 nan 0 0 0 0") << "line 19: 'nan' is not a finite number";
    QTest::newRow("no frames") << QString(good).replace("Frames: 1", "Frames: 0") << "'Frames:' needs a positive whole number";
    QTest::newRow("zero frame time") << QString(good).replace("Frame Time: 0.04", "Frame Time: 0") << "'Frame Time:' needs a positive number";
    QTest::newRow("duplicate joint") << QString(good).replace("JOINT B", "JOINT A") << "line 6: joint 'A' appears twice";
}

void TestBvh::badInputIsAnError()
{
    QFETCH(QString, text);
    QFETCH(QString, mention);
    auto motion = parseBvh(text.toStdString(), "bad.bvh");
    QVERIFY(!motion);
    const QString message = QString::fromStdString(motion.error().message());
    QVERIFY2(message.startsWith("bad.bvh: "), qPrintable(message));
    QVERIFY2(message.contains(mention), qPrintable(message));
}

void TestBvh::defaultMapping_data()
{
    QTest::addColumn<QString>("prefix");
    QTest::newRow("plain") << "";
    QTest::newRow("Mixamo") << "mixamorig:";
    QTest::newRow("another namespace") << "Performer1:";
}

void TestBvh::defaultMapping()
{
    QFETCH(QString, prefix);
    auto motion = parseBvh(wavingBvh(prefix.toStdString()), "wave.bvh");
    QVERIFY2(motion, motion ? "" : motion.error().message().c_str());
    const auto mapping = defaultBvhMapping(motion.value());
    QCOMPARE(int(mapping.size()), 6);
    QCOMPARE(QString::fromStdString(motion->joints[mapping.at(HumanPart::RightHand)].name), prefix + "RightHand");
    QCOMPARE(QString::fromStdString(motion->joints[mapping.at(HumanPart::LeftFoot)].name), prefix + "LeftFoot");
    QCOMPARE(QString::fromStdString(motion->joints[mapping.at(HumanPart::Head)].name), prefix + "Head");

    // CMU's original names
    const std::string cmu = "HIERARCHY\nROOT root\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
                            " JOINT lfemur\n {\n  OFFSET 1 0 0\n  CHANNELS 0\n  JOINT lfoot\n  {\n   OFFSET 0 -1 0\n   CHANNELS 0\n   End Site\n   {\n    OFFSET 0 0 1\n   }\n  }\n }\n"
                            " JOINT lhand\n {\n  OFFSET 1 1 0\n  CHANNELS 0\n  End Site\n  {\n   OFFSET 0 0 1\n  }\n }\n"
                            "}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0\n";
    auto cmuMotion = parseBvh(cmu, "cmu.bvh");
    QVERIFY2(cmuMotion, cmuMotion ? "" : cmuMotion.error().message().c_str());
    const auto cmuMapping = defaultBvhMapping(cmuMotion.value());
    QCOMPARE(cmuMotion->joints[cmuMapping.at(HumanPart::Hips)].name, std::string("root"));
    QCOMPARE(cmuMotion->joints[cmuMapping.at(HumanPart::LeftFoot)].name, std::string("lfoot"));
    QCOMPARE(cmuMotion->joints[cmuMapping.at(HumanPart::LeftHand)].name, std::string("lhand"));
    QVERIFY(!cmuMapping.count(HumanPart::RightHand));
}

void TestBvh::wavingPerson()
{
    auto motion = parseBvh(wavingBvh("mixamorig:"), "wave.bvh");
    QVERIFY2(motion, motion ? "" : motion.error().message().c_str());
    auto robot = loadUrdfFile(test::robotPath("kid/kid.urdf"));
    QVERIFY(robot);
    const std::shared_ptr<const Model> model = robot->model;
    MocapReport report;
    auto project = importBvhProject(motion.value(), model, test::robotPath("kid/kid.urdf"), test::robotPath("kid/wave.marionette"), {}, &report);
    QVERIFY2(project, project ? "" : project.error().message().c_str());
    // the performer stood still: both feet stand the whole time, nothing the robot cannot do with its feet
    QCOMPARE(int(report.stance.size()), 2);
    for (const MocapPhase& phase : report.stance)
        QVERIFY(phase.start == 0.0 && std::abs(phase.end - 3.0) < 1e-6);
    QVERIFY(report.legScale > 0.0 && report.armScale > 0.0);
    QVERIFY2(report.keys < waveFrames / 2, qPrintable(QString("%1 keys").arg(report.keys)));

    // baked at the capture's rate
    Solver solver(model);
    BakeOptions options;
    options.rate = 30.0;
    auto baked = bakeClip(project.value(), *model, project->clips.front(), solverFunction(solver), options);
    QVERIFY2(baked, baked ? "" : baked.error().message().c_str());
    QCOMPARE(baked->frameCount(), waveFrames);
    KinematicsData data(*model);
    const int anchor = model->findLink(project->anchorLink);
    const int leftSole = model->findLink("l_sole"), rightSole = model->findLink("r_sole");
    const int leftHand = model->findLink("l_hand"), rightHand = model->findLink("r_hand");
    forwardKinematics(*model, data, baked->positions.col(0));
    const Eigen::Isometry3d feet0 = relativeTransform(*model, data, leftSole, rightSole);
    const double leftHand0 = relativeTransform(*model, data, anchor, leftHand).translation().z();
    double highest = -1e9, leftLift = 0.0, feetDrift = 0.0;
    int peak = -1;
    for (int f = 0; f < baked->frameCount(); ++f) {
        forwardKinematics(*model, data, baked->positions.col(f));
        const double height = relativeTransform(*model, data, anchor, rightHand).translation().z();
        if (height > highest) {
            highest = height;
            peak = f;
        }
        leftLift = std::max(leftLift, std::abs(relativeTransform(*model, data, anchor, leftHand).translation().z() - leftHand0));
        const Eigen::Isometry3d feet = relativeTransform(*model, data, leftSole, rightSole);
        feetDrift = std::max(feetDrift, (feet.translation() - feet0.translation()).norm());
    }
    forwardKinematics(*model, data, baked->positions.col(0));
    const double rightHand0 = relativeTransform(*model, data, anchor, rightHand).translation().z();
    // the right hand rises (by most of the robot's arm reach), the left does not; at the same time
    QVERIFY2(highest - rightHand0 > 0.8 * report.robotArm, qPrintable(QString("raised by %1 m, arm %2 m").arg(highest - rightHand0).arg(report.robotArm)));
    QVERIFY2(leftLift < 0.02, qPrintable(QString("left hand moved %1 m").arg(leftLift)));
    QVERIFY2(std::abs(peak - wavePeakFrame) <= 1, qPrintable(QString("peak at frame %1").arg(peak)));
    // both feet stay where they stood (the anchor foot by construction, the other by its pin)
    QVERIFY2(feetDrift < 1e-3, qPrintable(QString("feet moved %1 m apart").arg(feetDrift)));
    QCOMPARE(project->anchorLink, std::string("l_sole"));
}

QTEST_GUILESS_MAIN(TestBvh)
#include "test_bvh.moc"
