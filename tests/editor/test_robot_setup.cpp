// The editor with a bare robot: the automatic setup applied on opening (feet pinned, balance,
// hands ready), dragging a hand keeps the feet and the balance, the Robot setup dialog edits the
// roles as one undo entry, and the notice after opening lists every warning without blocking.

#include "dialogs.hpp"
#include "requireshared.hpp"
#include "standingcheck.hpp"
#include "testsupport.hpp"

#include <marionette/editor/document.hpp>
#include <marionette/editor/mainwindow.hpp>
#include <marionette/editor/robotsetupdialog.hpp>
#include <marionette/editor/viewport.hpp>

#include <QApplication>
#include <QComboBox>
#include <QLineEdit>
#include <QPushButton>
#include <QTemporaryDir>
#include <QtTest>

namespace test = marionette::test;
using namespace marionette;
using namespace marionette::editor;

class TestRobotSetup : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void bareRobotGetsTheSetup();
    void dragKeepsFeetAndBalance_data();
    void dragKeepsFeetAndBalance();
    void mouseDragOfAHandKeepsTheFeet();
    void dialogEditsTheRoles();
    void undoOfASetupRestoresTheRoles();
    void namedPoseBecomesTheRestPose();
    void noticeListsEveryWarningWithoutBlocking();
};

namespace {

std::unique_ptr<Document> openDocument(const std::string& path)
{
    auto opened = Document::open(QString::fromStdString(path));
    if (!opened)
        qFatal("%s", opened.error().message().c_str());
    return std::move(opened.value());
}

std::string robotFile(const QString& path, bool shared)
{
    if (shared)
        return test::sharedRobotPath(path);
    if (path.startsWith("tests:"))
        return test::testDataPath(path.mid(6).toUtf8().constData());
    return test::robotPath(path.toUtf8().constData());
}

std::vector<Eigen::Vector2d> supportOf(const Document& document)
{
    auto roles = projectRoles(document.model(), document.project());
    if (!roles)
        qFatal("%s", roles.error().message().c_str());
    return buildSetup(document.model(), roles.value()).supportPolygon;
}

} // namespace

void TestRobotSetup::initTestCase() { test::failOnUnexpectedWarnings(); }

void TestRobotSetup::bareRobotGetsTheSetup()
{
    const auto document = openDocument(test::robotPath("kid/kid.urdf"));
    const Model& model = document->model();
    QCOMPARE(model.links[document->anchorLink()].name, std::string("l_sole"));
    for (const char* id : {"right_foot", "balance", "left_hand", "right_hand", "head", "rest"})
        QVERIFY2(document->stack().find(id), id);
    // standing on the ground, with the saved roles
    QVERIFY(std::abs(document->linkInWorld(model.findLink("l_sole")).translation().z()) < 1e-9);
    QVERIFY(std::abs(document->linkInWorld(model.findLink("r_sole")).translation().z()) < 1e-9);
    const auto roles = projectRoles(model, document->project());
    QVERIFY(roles.ok());
    QVERIFY(roles->kind == RobotKind::Humanoid);
    // an arm: the base is the anchor and the tool's pose is a task
    const auto arm = openDocument(test::robotPath("arm7/arm7.urdf"));
    QCOMPARE(arm->model().links[arm->anchorLink()].name, std::string("base_link"));
    QVERIFY(arm->stack().find("tool_tool0"));
}

void TestRobotSetup::dragKeepsFeetAndBalance_data()
{
    QTest::addColumn<QString>("path");
    QTest::addColumn<bool>("shared");
    QTest::newRow("kid") << "kid/kid.urdf" << false;
    QTest::newRow("biped (hand-written)") << "tests:urdf/setup/biped.urdf" << false;
    QTest::newRow("dog (hand-written)") << "tests:urdf/setup/dog.urdf" << false;
    QTest::newRow("wolfgang") << "wolfgang/wolfgang_description/urdf/robot.urdf" << true;
    QTest::newRow("icub") << "icub/example-robot-data/robots/icub_description/robots/icub.urdf" << true;
    QTest::newRow("solo12") << "solo12/example-robot-data/robots/solo_description/robots/solo12.urdf" << true;
}

void TestRobotSetup::dragKeepsFeetAndBalance()
{
    QFETCH(QString, path);
    QFETCH(bool, shared);
    if (shared)
        MARIONETTE_REQUIRE_SHARED_ROBOTS();
    const auto document = openDocument(robotFile(path, shared));
    const Model& model = document->model();
    const auto roles = projectRoles(model, document->project());
    QVERIFY(roles.ok());
    const std::vector<Eigen::Vector2d> support = supportOf(*document);
    std::vector<std::string> dragged;
    for (const char* id : {"left_hand", "right_hand"})
        if (document->stack().find(id))
            dragged.push_back(id);
    if (dragged.empty())
        dragged.push_back("trunk");
    QVERIFY(document->stack().find(dragged.front()));
    const KinematicsData before = document->kinematics();
    for (const std::string& id : dragged) {
        for (int axis = 0; axis < 3; ++axis) {
            for (const double step : {0.05, -0.05}) {
                const Task start = *document->stack().find(id);
                const Eigen::Isometry3d base = document->linkInWorld(start.base);
                // 10 target moves, 5 cm along a world axis in all
                for (int k = 1; k <= 10; ++k)
                    document->moveTarget(id, start.targetPosition + base.linear().transpose() * (k * step / 10 * Eigen::Vector3d::Unit(axis)));
                const QString row = QString("%1 %2 %3 cm").arg(QString::fromStdString(id)).arg("xyz"[axis]).arg(step * 100);
                const QString failure = test::standingFailure(model, roles->feet, support, before, document->kinematics());
                QVERIFY2(failure.isEmpty(), qPrintable(row + ": " + failure));
                for (int k = 1; k <= 10; ++k) // each move is an entry: back to the start
                    document->undoStack()->undo();
                QVERIFY(document->stack().find(id)->targetPosition.isApprox(start.targetPosition, 1e-12));
            }
        }
    }
}

void TestRobotSetup::mouseDragOfAHandKeepsTheFeet()
{
    MainWindow window;
    window.resize(1200, 800);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.openFile(QString::fromStdString(test::robotPath("kid/kid.urdf"))));
    Viewport& viewport = *window.viewport();
    viewport.waitForMeshes();
    Document& document = *window.document();
    viewport.setViewPreset(QStringLiteral("front"));
    render::Camera camera = viewport.camera();
    const int hand = document.model().findLink("l_hand");
    camera.target = document.linkInWorld(hand).translation();
    camera.distance = 0.3;
    viewport.setCamera(camera);
    const auto pixel = viewport.project(document.linkInWorld(hand).translation());
    QVERIFY(pixel);
    const QPoint from = pixel->toPoint();
    const Eigen::Isometry3d rSole = document.linkInWorld(document.model().findLink("r_sole"));
    const Eigen::Vector3d before = document.linkInWorld(hand).translation();
    QTest::mousePress(&viewport, Qt::LeftButton, Qt::NoModifier, from);
    for (int k = 1; k <= 10; ++k) {
        QMouseEvent move(QEvent::MouseMove, QPointF(from + QPoint(0, -8 * k)), viewport.mapToGlobal(QPointF(from + QPoint(0, -8 * k))), Qt::NoButton,
                         Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(&viewport, &move);
    }
    QTest::mouseRelease(&viewport, Qt::LeftButton, Qt::NoModifier, from + QPoint(0, -80));
    const Eigen::Vector3d after = document.linkInWorld(hand).translation();
    QVERIFY2(after.z() - before.z() > 0.02, qPrintable(QString("the hand rose %1 m").arg(after.z() - before.z())));
    const Eigen::Isometry3d rSoleAfter = document.linkInWorld(document.model().findLink("r_sole"));
    QVERIFY((rSoleAfter.translation() - rSole.translation()).norm() < 1e-6);
    QVERIFY(Eigen::AngleAxisd(rSole.linear().transpose() * rSoleAfter.linear()).angle() < 1e-6);
}

void TestRobotSetup::dialogEditsTheRoles()
{
    const auto document = openDocument(test::testDataPath("urdf/setup/biped.urdf"));
    const Model& model = document->model();
    RobotSetupDialog dialog(*document);
    QCOMPARE(dialog.combo("kind")->currentText(), QString("humanoid"));
    // biped.srdf beside the URDF names the forearm as the left arm's tip
    QCOMPARE(dialog.combo("left_hand")->currentText(), QString("LeftForeArm"));
    QCOMPARE(dialog.list("feet")->text(), QString("LeftFoot, RightFoot"));
    // the robot is drawn: the picture is not one flat colour
    const QImage picture = dialog.preview();
    QVERIFY(!picture.isNull());
    const QRgb corner = picture.pixel(0, 0);
    int different = 0;
    for (int y = 0; y < picture.height(); y += 4)
        for (int x = 0; x < picture.width(); x += 4)
            different += picture.pixel(x, y) != corner ? 1 : 0;
    QVERIFY2(different > 200, qPrintable(QString("%1 pixels differ from the background").arg(different)));
    // the left hand becomes the hand link: one undo entry
    const int entries = document->undoStack()->count();
    dialog.combo("left_hand")->setCurrentText("LeftHand");
    dialog.list("tools")->setText("LeftHand, RightHand");
    QVERIFY(dialog.apply());
    QCOMPARE(document->undoStack()->count(), entries + 1);
    QCOMPARE(document->stack().find("left_hand")->link, model.findLink("LeftHand"));
    QCOMPARE(model.links[projectRoles(model, document->project())->leftHand].name, std::string("LeftHand"));
    document->undoStack()->undo();
    QCOMPARE(document->stack().find("left_hand")->link, model.findLink("LeftForeArm"));
    // a role naming no link is refused with the reason
    dialog.list("feet")->setText("LeftFoot, NoSuchFoot");
    QVERIFY(!dialog.apply());
    QVERIFY(!dialog.roles().ok());
    QCOMPARE(QString::fromStdString(dialog.roles().error().reason), QString("the robot has no link 'NoSuchFoot'"));
}

void TestRobotSetup::undoOfASetupRestoresTheRoles()
{
    const auto document = openDocument(test::testDataPath("urdf/setup/biped.urdf"));
    const Model& model = document->model();
    auto savedLeftHand = [&](const Project& project) {
        const auto roles = projectRoles(model, project);
        return roles && roles->leftHand >= 0 ? QString::fromStdString(model.links[roles->leftHand].name) : QString();
    };
    auto savedFeet = [&](const Project& project) {
        QStringList feet;
        for (const ContactSurface& contact : project.contacts)
            feet << QString::fromStdString(contact.link);
        return feet;
    };
    QTemporaryDir dir;
    const QString file = dir.filePath("biped.marionette");
    {
        // the SRDF's forearm becomes the hand, the right foot is no foot any more, the right sole the anchor
        RobotSetupDialog dialog(*document);
        dialog.combo("left_hand")->setCurrentText("LeftHand");
        dialog.list("tools")->setText("LeftHand, RightHand");
        dialog.combo("left_foot")->setCurrentText(QString::fromUtf8("—"));
        dialog.list("feet")->setText("RightFoot");
        dialog.combo("anchor")->setCurrentText("RightFoot");
        QVERIFY(dialog.apply());
    }
    QCOMPARE(savedLeftHand(document->project()), QString("LeftHand"));
    QCOMPARE(savedFeet(document->project()), QStringList{"RightFoot"});
    QCOMPARE(model.links[document->anchorLink()].name, std::string("RightFoot"));

    // one undo: the roles, the contacts, the anchor and the stack as they were
    document->undoStack()->undo();
    QCOMPARE(savedLeftHand(document->project()), QString("LeftForeArm"));
    QCOMPARE(savedFeet(document->project()), (QStringList{"LeftFoot", "RightFoot"}));
    QCOMPARE(model.links[document->anchorLink()].name, std::string("LeftFoot"));
    QVERIFY(document->stack().find("right_foot"));
    {
        // the dialog opened now shows the old roles
        RobotSetupDialog dialog(*document);
        QCOMPARE(dialog.combo("left_hand")->currentText(), QString("LeftForeArm"));
        QCOMPARE(dialog.list("feet")->text(), QString("LeftFoot, RightFoot"));
        QCOMPARE(dialog.combo("anchor")->currentText(), QString("LeftFoot"));
    }
    // and the project saved after the undo holds them
    QVERIFY(!document->save(file));
    const auto loaded = loadProject(file.toStdString());
    QVERIFY2(loaded.ok(), loaded.ok() ? "" : loaded.error().message().c_str());
    QCOMPARE(savedLeftHand(loaded->project), QString("LeftForeArm"));
    QCOMPARE(savedFeet(loaded->project), (QStringList{"LeftFoot", "RightFoot"}));

    // redo applies the edited roles again
    document->undoStack()->redo();
    QCOMPARE(savedLeftHand(document->project()), QString("LeftHand"));
    QCOMPARE(savedFeet(document->project()), QStringList{"RightFoot"});
    QCOMPARE(model.links[document->anchorLink()].name, std::string("RightFoot"));
    QVERIFY(!document->stack().find("right_foot"));
}

void TestRobotSetup::namedPoseBecomesTheRestPose()
{
    const auto document = openDocument(test::testDataPath("urdf/setup/biped.urdf"));
    const Model& model = document->model();
    // the default rest pose is the ready pose: the zero pose with the elbows, which rest on their
    // limit (0 rad) there, bent 0.15 rad off it; every other joint at zero
    const Eigen::VectorXd zero = document->authoredStack().find("rest")->restPose;
    QCOMPARE(zero.size(), model.dofCount());
    for (int dof = 0; dof < model.dofCount(); ++dof) {
        const std::string& joint = model.joints[model.dofJoints[dof]].name;
        const double expected = joint == "LeftElbow" || joint == "RightElbow" ? -0.15 : 0.0;
        QVERIFY2(std::abs(zero[dof] - expected) < 1e-12, qPrintable(QString("%1 rests at %2 rad").arg(joint.c_str()).arg(zero[dof])));
    }
    QTemporaryDir dir;
    const QString file = dir.filePath("biped.marionette");
    {
        // biped.srdf names two poses: both offered after the ready pose
        RobotSetupDialog dialog(*document);
        QComboBox* rest = dialog.combo("rest");
        QVERIFY(rest);
        QStringList offered;
        for (int i = 0; i < rest->count(); ++i)
            offered << rest->itemText(i);
        QCOMPARE(offered, (QStringList{"Ready pose (URDF zero)", "arms_forward", "left_arm_bent"}));
        QCOMPARE(rest->currentText(), QString("Ready pose (URDF zero)"));
        const int entries = document->undoStack()->count();
        rest->setCurrentText("left_arm_bent");
        QVERIFY(dialog.apply());
        QCOMPARE(document->undoStack()->count(), entries + 1);
    }
    // the rest task pulls toward the named state's values (rad), every other joint at zero
    auto restTarget = [&](const TaskStack& stack, const char* joint) { return stack.find("rest")->restPose[model.findDof(joint)]; };
    QCOMPARE(restTarget(document->authoredStack(), "LeftShoulderPitch"), -0.4);
    QCOMPARE(restTarget(document->authoredStack(), "LeftShoulderRoll"), 0.3);
    QCOMPARE(restTarget(document->authoredStack(), "LeftElbow"), -0.8);
    QCOMPARE(document->authoredStack().find("rest")->restPose.cwiseAbs().sum(), 1.5);
    // the robot is shown in it: the left elbow bent
    QVERIFY2(document->configuration()[model.findDof("LeftElbow")] < -0.4, qPrintable(QString::number(document->configuration()[model.findDof("LeftElbow")])));

    // saved in the project, and offered again when it is opened
    QVERIFY(!document->save(file));
    {
        const auto reopened = openDocument(file.toStdString());
        QCOMPARE(restTarget(reopened->authoredStack(), "LeftElbow"), -0.8);
        QCOMPARE(restTarget(reopened->authoredStack(), "LeftShoulderPitch"), -0.4);
        QCOMPARE(projectRestPoseName(reopened->project()), std::string("left_arm_bent"));
        RobotSetupDialog dialog(*reopened);
        QCOMPARE(dialog.combo("rest")->currentText(), QString("left_arm_bent"));
        QCOMPARE(dialog.combo("rest")->count(), 3);
    }

    // undo: the ready pose again
    document->undoStack()->undo();
    QCOMPARE(document->authoredStack().find("rest")->restPose, zero);
    QCOMPARE(projectRestPoseName(document->project()), std::string());
    RobotSetupDialog dialog(*document);
    QCOMPARE(dialog.combo("rest")->currentText(), QString("Ready pose (URDF zero)"));
}

void TestRobotSetup::noticeListsEveryWarningWithoutBlocking()
{
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QString seen;
    const QPointer<QTimer> dismisser = test::answerNextDialog({QStringLiteral("No")}, &seen);
    window.setPackagePaths({QString::fromStdString(test::testDataPath("urdf/packages"))});
    QVERIFY(window.openFile(QString::fromStdString(test::testDataPath("urdf/lenient/missing_meshes.urdf"))));
    QVERIFY2(seen.isEmpty(), qPrintable(seen)); // nothing modal came up
    if (dismisser)
        dismisser->deleteLater();
    QVERIFY(window.document()); // the robot is there at once
    const auto notices = window.findChildren<RobotNotice*>();
    QCOMPARE(notices.size(), 1);
    const RobotNotice* notice = notices.front();
    QVERIFY(notice->isVisible() && !notice->isModal());
    const QString text = notice->text();
    QVERIFY2(text.contains("package 'nowhere_description' not found"), qPrintable(text));
    QVERIFY2(text.contains("absent.stl' does not resolve to a file: file absent (package 'demo_description' found at"), qPrintable(text));
    QVERIFY2(text.contains("meshes/arm_collision.stl' does not resolve to a file: file absent"), qPrintable(text));
    QVERIFY(notice->findChild<QPushButton*>("addPackagePath"));
}

QTEST_MAIN(TestRobotSetup)
#include "test_robot_setup.moc"

