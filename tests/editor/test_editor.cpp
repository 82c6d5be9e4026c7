// The editor, headless (QT_QPA_PLATFORM=offscreen), with real widgets and QTest input: what a
// user does with the mouse and the panels, and what they would see.

#include "testsupport.hpp"

#include <marionette/editor/document.hpp>
#include <marionette/editor/mainwindow.hpp>
#include <marionette/editor/panels.hpp>
#include <marionette/editor/viewport.hpp>

#include <QAbstractButton>
#include <QApplication>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QPointer>
#include <QMessageBox>
#include <QMimeData>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTimer>
#include <QWindow>
#include <QtTest>

using namespace marionette;
using namespace marionette::editor;

class TestEditor : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void opensTheSampleProject();
    void dragMovesTheHandAndKeepsTheFeet();
    void dropReordersPriorities();
    void softLimitHoldsDuringDrag();
    void windowShowsTheRobot();
    void badFilesLeaveTheDocumentIntact();
    void saveAndReopen();
    void mirrorPose();
    void rotateDragTurnsTheTool();
};

namespace {

// Closes the next modal dialog (choosing No or OK), so tests never block on one. The returned
// timer may be stopped when no dialog came.
QPointer<QTimer> dismissNextDialog(QString* seen = nullptr)
{
    auto* timer = new QTimer;
    timer->setInterval(20);
    QObject::connect(timer, &QTimer::timeout, [timer, seen] {
        QWidget* modal = QApplication::activeModalWidget();
        if (!modal)
            return;
        if (auto* box = qobject_cast<QMessageBox*>(modal)) {
            if (seen)
                *seen = box->text();
            if (QAbstractButton* no = box->button(QMessageBox::No))
                no->click();
            else if (QAbstractButton* ok = box->button(QMessageBox::Ok))
                ok->click();
            else
                box->reject();
        } else {
            modal->close();
        }
        timer->stop();
        timer->deleteLater();
    });
    timer->start();
    return timer;
}

struct Window {
    MainWindow window;
    Window()
    {
        window.resize(1200, 800);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
    }
    QString dialog; // the text of the last dialog that came up while opening
    Document& document() { return *window.document(); }
    Viewport& viewport() { return *window.viewport(); }
    bool open(const QString& path)
    {
        if (path.isEmpty())
            qWarning("no file to open (is the bundled sample project missing?)");
        // an unexpected dialog fails the open instead of blocking it
        const QPointer<QTimer> dismisser = dismissNextDialog(&dialog);
        const bool opened = window.openFile(path);
        if (dismisser)
            dismisser->deleteLater();
        if (opened)
            window.viewport()->waitForMeshes();
        return opened;
    }
};

Eigen::Vector3d worldOf(Document& document, const char* link)
{
    return document.linkInWorld(document.model().findLink(link)).translation();
}

// A drag in `steps` mouse moves, as a hand would make it.
void drag(QWidget* widget, QPoint from, QPoint to, int steps = 10)
{
    QTest::mousePress(widget, Qt::LeftButton, Qt::NoModifier, from);
    for (int i = 1; i <= steps; ++i) {
        const QPoint at = from + (to - from) * i / steps;
        QMouseEvent move(QEvent::MouseMove, QPointF(at), widget->mapToGlobal(QPointF(at)), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(widget, &move);
    }
    QTest::mouseRelease(widget, Qt::LeftButton, Qt::NoModifier, to);
}

// The world direction of screen-right at the camera.
Eigen::Vector3d screenRight(const render::Camera& camera)
{
    const Eigen::Vector3d forward = (camera.target - camera.eye()).normalized();
    return forward.cross(Eigen::Vector3d::UnitZ()).normalized();
}

} // namespace

void TestEditor::initTestCase()
{
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("MarionetteTests"));
    QCoreApplication::setApplicationName(QStringLiteral("test_editor"));
}

void TestEditor::opensTheSampleProject()
{
    Window w;
    QVERIFY(w.open(MainWindow::sampleProject()));
    QCOMPARE(w.document().model().dofCount(), 20);
    QVERIFY(w.viewport().meshesLoaded());
    QCOMPARE(w.viewport().backend(), Viewport::Backend::Software); // offscreen has no GL
    QVERIFY(w.window.windowTitle().contains("kid_wave"));
    QVERIFY(!w.document().isModified());
}

void TestEditor::dragMovesTheHandAndKeepsTheFeet()
{
    Window w;
    QVERIFY(w.open(MainWindow::sampleProject()));
    Document& document = w.document();
    Viewport& viewport = w.viewport();
    viewport.setViewPreset(QStringLiteral("front"));
    render::Camera camera = viewport.camera();
    camera.target = worldOf(document, "r_hand");
    camera.distance = 0.5; // 100 px is then a few centimetres, inside the arm's reach
    viewport.setCamera(camera);

    const Eigen::Vector3d hand = worldOf(document, "r_hand");
    const auto pixel = viewport.project(hand);
    QVERIFY(pixel);
    const QPoint from = pixel->toPoint();
    const QPoint to = from + QPoint(100, 0);
    const Eigen::Vector3d lSole = worldOf(document, "l_sole");
    const Eigen::Vector3d rSole = worldOf(document, "r_sole");
    const Eigen::VectorXd before = document.configuration();
    const int undoBefore = document.undoStack()->count();

    // the point under the mouse at the press is what the drag carries
    const auto hit = render::pickPixel(viewport.scene(), viewport.width(), viewport.height(), Eigen::Vector2d(from.x(), from.y()));
    QVERIFY2(hit, "nothing under the right hand's pixel");
    const double metres = 100.0 * viewport.metresPerPixel(hit->pointInWorld);

    drag(&viewport, from, to);
    const Task* task = document.stack().find(document.selectedTask());
    QVERIFY2(task, "the drag selected no task");
    const Eigen::Vector3d target = document.linkInWorld(task->base) * task->targetPosition;
    const Eigen::Vector3d effector = document.linkInWorld(task->link) * task->pointInLink;
    // the target moved 100 px worth to the right, in the plane facing the camera
    qInfo("target moved %.4f m for 100 px (expected %.4f m)", (target - hit->pointInWorld).dot(screenRight(camera)), metres);
    QVERIFY(document.undoStack()->count() == undoBefore + 1); // one drag, one undo entry
    QVERIFY2((effector - target).norm() < 1e-3, qPrintable(QString("the hand is %1 m from its target").arg((effector - target).norm())));
    QVERIFY((worldOf(document, "l_sole") - lSole).norm() < 1e-6); // the feet stayed
    QVERIFY((worldOf(document, "r_sole") - rSole).norm() < 1e-6);
    const double moved = (effector - hand).dot(screenRight(camera));
    QVERIFY2(std::abs(moved - metres) < 0.15 * metres + 2e-3, qPrintable(QString("hand moved %1 m, expected %2 m").arg(moved).arg(metres)));

    const Eigen::VectorXd after = document.configuration();
    document.undoStack()->undo();
    QVERIFY(document.configuration() == before); // exactly
    document.undoStack()->redo();
    QVERIFY(document.configuration() == after);
}

void TestEditor::dropReordersPriorities()
{
    Window w;
    QVERIFY(w.open(QString::fromStdString(test::robotPath("arm6/arm6.urdf"))));
    Document& document = w.document();
    const int tool = document.model().findLink("tool0");
    // two tasks on the tool, wanting different places: the more important one wins
    Task near;
    near.id = "near";
    near.kind = TaskKind::Position;
    near.level = 3;
    near.base = document.anchorLink();
    near.link = tool;
    near.targetPosition = relativeTransform(document.model(), document.kinematics(), near.base, tool).translation() + Eigen::Vector3d(0, 0.1, -0.1);
    Task far = near;
    far.id = "far";
    far.level = 4;
    far.targetPosition = near.targetPosition + Eigen::Vector3d(0, -0.25, 0);
    document.addTask(near);
    document.addTask(far);
    const auto residualOf = [&](const char* id) {
        for (const TaskReport& report : document.lastSolve()->tasks)
            if (report.id == id)
                return report.residual;
        return -1.0;
    };
    QVERIFY(residualOf("near") < 1e-4);
    QVERIFY(residualOf("far") > 0.1);

    // drag "near" onto the empty level below "far"
    TaskTree* tree = w.window.taskPanel()->tree();
    QTreeWidgetItem* item = tree->taskItem("near");
    QVERIFY(item);
    tree->setCurrentItem(item);
    QTreeWidgetItem* bottom = tree->topLevelItem(tree->topLevelItemCount() - 1);
    QCOMPARE(TaskTree::levelOf(bottom), 5);
    tree->scrollToItem(bottom);
    const QPoint at = tree->visualItemRect(bottom).center();
    std::unique_ptr<QMimeData> mime(tree->model()->mimeData({tree->currentIndex()}));
    // through the window, as a real drag arrives: enter, move, drop
    QWindow* window = w.window.windowHandle();
    const QPointF inWindow = tree->viewport()->mapTo(&w.window, QPointF(at));
    QDragEnterEvent enter(inWindow.toPoint(), Qt::MoveAction, mime.get(), Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(window, &enter);
    QDragMoveEvent move(inWindow.toPoint(), Qt::MoveAction, mime.get(), Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(window, &move);
    QDropEvent drop(inWindow, Qt::MoveAction, mime.get(), Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(window, &drop);
    QTRY_COMPARE(document.stack().find("near")->level, 5);
    // the conflict now resolves the other way
    QVERIFY(residualOf("far") < 1e-4);
    QVERIFY(residualOf("near") > 0.1);
}

void TestEditor::softLimitHoldsDuringDrag()
{
    Window w;
    QVERIFY(w.open(QString::fromStdString(test::robotPath("planar3/planar3.urdf"))));
    Document& document = w.document();
    Viewport& viewport = w.viewport();
    viewport.setViewPreset(QStringLiteral("top"));
    // tighten joint1 to [0°, 10°] in the joint panel
    QTableWidget* table = w.window.jointPanel()->table();
    const int dof = document.model().findDof("joint1");
    static_cast<QDoubleSpinBox*>(table->cellWidget(dof, JointPanel::SoftLower))->setValue(0.0);
    static_cast<QDoubleSpinBox*>(table->cellWidget(dof, JointPanel::SoftUpper))->setValue(10.0);
    QVERIFY(std::abs(document.upperLimits()[dof] - 10.0 * M_PI / 180.0) < 1e-9);
    // drag the finger a long way round: joint 1 would have to turn far past 10°
    const Eigen::Vector3d finger = worldOf(document, "finger");
    const auto from = viewport.project(finger - Eigen::Vector3d(0.3, 0, 0)); // on link3, near the tip
    const auto to = viewport.project(Eigen::Vector3d(-1.0, 2.0, 0.0));
    QVERIFY(from && to);
    drag(&viewport, from->toPoint(), to->toPoint());
    QVERIFY(document.stack().tasks.size() >= 1);
    QVERIFY(document.configuration()[dof] <= document.upperLimits()[dof] + 1e-12);
    QVERIFY(document.configuration()[dof] >= document.lowerLimits()[dof] - 1e-12);
}

void TestEditor::windowShowsTheRobot()
{
    Window w;
    QVERIFY(w.open(MainWindow::sampleProject()));
    Viewport& viewport = w.viewport();
    const QImage image = viewport.grab().toImage();
    QCOMPARE(image.size(), viewport.size() * viewport.devicePixelRatio());
    const QColor background = image.pixelColor(4, 4);
    int robotPixels = 0;
    for (const char* link : {"torso", "head", "l_upper_leg", "r_upper_leg", "l_foot"}) {
        // the link's centre of mass lies inside its body
        const int index = w.document().model().findLink(link);
        const auto pixel = viewport.project(w.document().worldPoint(index, w.document().model().links[index].centerOfMass));
        QVERIFY(pixel);
        const QColor color = image.pixelColor(pixel->toPoint());
        const int difference = std::abs(color.red() - background.red()) + std::abs(color.green() - background.green()) +
                               std::abs(color.blue() - background.blue());
        if (difference > 60)
            ++robotPixels;
        else
            qInfo("%s at (%d, %d) looks like background", link, pixel->toPoint().x(), pixel->toPoint().y());
    }
    QVERIFY(robotPixels >= 4);
}

void TestEditor::badFilesLeaveTheDocumentIntact()
{
    Window w;
    QVERIFY(w.open(MainWindow::sampleProject()));
    Document* before = w.window.document();
    const Eigen::VectorXd pose = before->configuration();
    QString message;
    dismissNextDialog(&message);
    QVERIFY(!w.window.openFile(QString::fromStdString(test::testDataPath("urdf/bad/not_xml.urdf"))));
    QVERIFY(message.contains("not well-formed XML"));
    QCOMPARE(w.window.document(), before);
    QVERIFY(before->configuration() == pose);

    QTemporaryDir folder;
    const QString truncated = folder.filePath("truncated.marionette");
    QFile file(truncated);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write("{\"format\": \"marionette-project\", \"format_version\": 3, \"robot\": {");
    file.close();
    dismissNextDialog(&message);
    QVERIFY(!w.window.openFile(truncated));
    QVERIFY2(message.contains("truncated.marionette"), qPrintable(message));
    QCOMPARE(w.window.document(), before);

    // a URDF whose mesh is missing opens, after the offer of a package path is declined
    QVERIFY(w.open(QString::fromStdString(test::testDataPath("urdf/unresolved_mesh.urdf"))));
    QVERIFY2(w.dialog.contains("do not resolve"), qPrintable(w.dialog));
    QCOMPARE(w.document().model().linkCount(), 2);
}

void TestEditor::saveAndReopen()
{
    Window w;
    QVERIFY(w.open(QString::fromStdString(test::robotPath("kid/kid.urdf"))));
    Document& document = w.document();
    document.pinLink(document.model().findLink("r_sole"), PinMode::Pose);
    document.setJointValue(document.model().findDof("head_yaw"), 0.3);
    QVERIFY(document.isModified());
    QVERIFY(w.window.windowTitle().contains("[*]") || w.window.isWindowModified());
    QTemporaryDir folder;
    const QString path = folder.filePath("posed.marionette");
    QVERIFY(w.window.saveAs(path));
    QVERIFY(!document.isModified());
    const Eigen::VectorXd saved = document.configuration();
    Window again;
    QVERIFY2(again.open(path), qPrintable(again.dialog));
    QVERIFY((again.document().configuration() - saved).norm() < 1e-12);
    QVERIFY(!again.document().pinOf(again.document().model().findLink("r_sole")).empty());
}

void TestEditor::mirrorPose()
{
    Window w;
    QVERIFY(w.open(QString::fromStdString(test::robotPath("kid/kid.urdf"))));
    Document& document = w.document();
    const int left = document.model().findDof("l_shoulder_roll");
    const int right = document.model().findDof("r_shoulder_roll");
    document.setJointValue(left, 0.5);
    const double leftValue = document.configuration()[left];
    w.window.mirrorPose();
    QCOMPARE(document.configuration()[right], leftValue);
    document.undoStack()->undo();
    QCOMPARE(document.configuration()[left], leftValue);
}

void TestEditor::rotateDragTurnsTheTool()
{
    Window w;
    QVERIFY(w.open(QString::fromStdString(test::robotPath("arm7/arm7.urdf"))));
    Document& document = w.document();
    Viewport& viewport = w.viewport();
    Eigen::VectorXd ready(7);
    ready << 0, 0.3, 0, -2.0, 0, 0.84, 0; // the tool points down in front of the arm
    document.setPose(ready, QStringLiteral("ready"));
    viewport.setViewPreset(QStringLiteral("front"));
    render::Camera camera = viewport.camera();
    const int tool = document.model().findLink("tool0");
    const int flange = document.model().findLink("link7");
    camera.target = document.linkInWorld(tool).translation();
    camera.distance = 0.8;
    viewport.setCamera(camera);
    // press on the last link and, with R held, move 60 px right: a 30° clockwise turn on screen
    const Eigen::Vector3d grab = document.linkInWorld(flange >= 0 ? flange : tool).translation();
    const auto pixel = viewport.project(grab);
    QVERIFY(pixel);
    const Eigen::Matrix3d before = document.linkInWorld(tool).linear();
    QTest::keyPress(&viewport, Qt::Key_R);
    drag(&viewport, pixel->toPoint(), pixel->toPoint() + QPoint(60, 0));
    QTest::keyRelease(&viewport, Qt::Key_R);
    const Task* task = document.stack().find(document.selectedTask());
    QVERIFY(task);
    QVERIFY(task->kind == TaskKind::Pose);
    const Eigen::Vector3d towardViewer = (camera.eye() - camera.target).normalized();
    const Eigen::AngleAxisd turn(document.linkInWorld(tool).linear() * before.transpose());
    const double about = (turn.angle() * turn.axis()).dot(towardViewer);
    QVERIFY2(std::abs(about + M_PI / 6.0) < 0.02, qPrintable(QString("turned %1 rad about the view axis").arg(about)));
}

QTEST_MAIN(TestEditor)
#include "test_editor.moc"
