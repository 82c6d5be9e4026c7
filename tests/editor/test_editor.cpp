// The editor, headless (QT_QPA_PLATFORM=offscreen), with real widgets and QTest input: what a
// user does with the mouse and the panels, and what they would see.

#include "dialogs.hpp"
#include "documenthelpers.hpp"
#include "testsupport.hpp"

#include <marionette/editor/analysis.hpp>
#include <marionette/editor/document.hpp>
#include <marionette/editor/mainwindow.hpp>
#include <marionette/editor/panels.hpp>
#include <marionette/editor/robotsetupdialog.hpp>
#include <marionette/editor/viewport.hpp>

#include <QAbstractButton>
#include <QApplication>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QPointer>
#include <QMessageBox>
#include <QMimeData>
#include <QStandardPaths>
#include <QSlider>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTimer>
#include <QWindow>
#include <QtTest>

#include <set>

using namespace marionette;
using namespace marionette::editor;

class TestEditor : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void opensTheSampleProject();
    void dragMovesTheHandAndKeepsTheFeet();
    void dragPreviewRefinesWhenTheMouseRests();
    void dropReordersPriorities();
    void softLimitHoldsDuringDrag();
    void windowShowsTheRobot();
    void badFilesLeaveTheDocumentIntact();
    void saveAndReopen();
    void mirrorPose();
    void sliderDragIsOneUndoEntry();
    void rotateDragTurnsTheTool();
    void gizmoArrowMovesTheTargetAlongItsAxis();
    void gizmoRingTurnsTheTargetAboutItsAxis();
    void gizmoDragAbortsWithEscape();
    void gizmoKeepsItsSizeOnScreen();
    void ghostsAndPathsDraw();
};

namespace {

// Closes the next modal dialog (choosing No or OK), so tests never block on one.
QPointer<QTimer> dismissNextDialog(QString* seen = nullptr)
{
    return test::answerNextDialog({QStringLiteral("No"), QStringLiteral("OK")}, seen);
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
    // The 7-DoF arm in its ready pose: the tool points down in front of it.
    bool openArmReady()
    {
        if (!open(QString::fromStdString(test::robotPath("arm7/arm7.urdf"))))
            return false;
        Eigen::VectorXd ready(7);
        ready << 0, 0.3, 0, -2.0, 0, 0.84, 0;
        document().setPose(ready, QStringLiteral("ready"));
        return true;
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
    camera.distance = 0.3; // 100 px is then about 5 cm, inside the arm's reach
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

namespace {

// Whether every joint's value in the joint panel is the document's, to the panel's decimals.
bool jointPanelShows(JointPanel& panel, const Eigen::VectorXd& q, QString* why)
{
    QTableWidget* table = panel.table();
    if (table->rowCount() != q.size()) {
        *why = QStringLiteral("%1 rows for %2 joints").arg(table->rowCount()).arg(q.size());
        return false;
    }
    for (int d = 0; d < q.size(); ++d) {
        const auto* value = static_cast<QDoubleSpinBox*>(table->cellWidget(d, JointPanel::Value));
        if (std::abs(value->value() - q[d] * panel.displayFactor(d)) > 0.051) {
            *why = QStringLiteral("joint %1 shows %2, is %3").arg(d).arg(value->value()).arg(q[d] * panel.displayFactor(d));
            return false;
        }
    }
    return true;
}

} // namespace

void TestEditor::dragPreviewRefinesWhenTheMouseRests()
{
    Window w;
    QVERIFY(w.open(MainWindow::sampleProject()));
    // the opening's background check done: its thread would slow the frames measured below
    QVERIFY(w.window.analysis()->waitForCurrent());
    Document& document = w.document();
    Viewport& viewport = w.viewport();
    JointPanel& joints = *w.window.jointPanel();
    QVERIFY(viewport.cpuRasterised()); // offscreen: OSMesa
    viewport.setViewPreset(QStringLiteral("front"));
    render::Camera camera = viewport.camera();
    camera.target = worldOf(document, "r_hand");
    camera.distance = 0.3;
    viewport.setCamera(camera);
    // every preview over budget: the drag's frames lower the resolution while that is quicker
    viewport.setPreviewBudget(0.0);
    const auto pixel = viewport.project(worldOf(document, "r_hand"));
    QVERIFY(pixel);
    const QPoint from = pixel->toPoint();
    const int undoBefore = document.undoStack()->count();
    QString why;

    const auto moveTo = [&](QPoint at) {
        QMouseEvent move(QEvent::MouseMove, QPointF(at), viewport.mapToGlobal(QPointF(at)), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(&viewport, &move);
        viewport.repaint(); // the frame now, before the event loop could see the mouse rest
    };
    QTest::mousePress(&viewport, Qt::LeftButton, Qt::NoModifier, from);
    QCOMPARE(viewport.toolState(), Viewport::ToolState::DraggingPoint);
    QVERIFY(!viewport.interactive()); // pressed, not yet moved: full quality
    for (int i = 1; i <= 8; ++i)
        moveTo(from + QPoint(6 * i, 0));
    // moving: previews at a lower resolution, the panels' painting held back
    QVERIFY(viewport.interactive());
    QVERIFY2(viewport.lastFrameScale() < 1.0, qPrintable(QString::number(viewport.lastFrameScale())));
    QVERIFY(!joints.updatesEnabled());

    // the mouse rests, the button still held: a full-quality frame, the panels shown as they are
    QTRY_VERIFY_WITH_TIMEOUT(!viewport.interactive(), 5 * Viewport::settleMs);
    QCOMPARE(viewport.toolState(), Viewport::ToolState::DraggingPoint);
    QTRY_COMPARE(viewport.lastFrameScale(), 1.0);
    QVERIFY(joints.updatesEnabled());
    QVERIFY2(jointPanelShows(joints, document.configuration(), &why), qPrintable(why));

    // moving on: previews again, at the resolution learnt
    const QPoint to = from + QPoint(60, -30);
    moveTo(from + QPoint(55, -25));
    moveTo(to);
    QVERIFY(viewport.interactive());
    QVERIFY2(viewport.lastFrameScale() < 1.0, qPrintable(QString::number(viewport.lastFrameScale())));
    QVERIFY(!joints.updatesEnabled());
    const Eigen::VectorXd q = document.configuration();

    // let go: full quality at once, the panels showing where the drag ended, one undo entry
    QTest::mouseRelease(&viewport, Qt::LeftButton, Qt::NoModifier, to);
    QVERIFY(!viewport.interactive());
    viewport.repaint();
    QCOMPARE(viewport.lastFrameScale(), 1.0);
    QVERIFY(joints.updatesEnabled());
    QCOMPARE(document.configuration(), q);
    QVERIFY2(jointPanelShows(joints, q, &why), qPrintable(why));
    QCOMPARE(document.undoStack()->count(), undoBefore + 1);
}

void TestEditor::dropReordersPriorities()
{
    Window w;
    QVERIFY(w.open(QString::fromStdString(test::robotPath("arm6/arm6.urdf"))));
    Document& document = w.document();
    const int tool = document.model().findLink("tool0");
    // the automatic setup's own tool task would hold the tool: these two alone decide here
    test::removeTasksOnLink(document, tool);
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
    // the setup's rest pose was the last level: it stays last, below both
    QCOMPARE(document.stack().find("rest")->level, 5);
    QVERIFY(residualOf("near") < 1e-4);
    QVERIFY(residualOf("far") > 0.1);

    // drag "near" onto the empty level below "far"
    TaskTree* tree = w.window.taskPanel()->tree();
    QTreeWidgetItem* item = tree->taskItem("near");
    QVERIFY(item);
    tree->setCurrentItem(item);
    QTreeWidgetItem* bottom = tree->topLevelItem(tree->topLevelItemCount() - 1);
    QCOMPARE(TaskTree::levelOf(bottom), 6);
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
    QTRY_COMPARE(document.stack().find("near")->level, 6);
    QCOMPARE(document.stack().find("rest")->level, 7);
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
    const Eigen::VectorXd before = document.configuration();
    drag(&viewport, from->toPoint(), to->toPoint());
    QVERIFY(document.configuration() != before); // the drag moved the arm (and left no task behind)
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

    // a URDF whose mesh is missing opens at once; a notice that does not block says why
    QVERIFY(w.open(QString::fromStdString(test::testDataPath("urdf/unresolved_mesh.urdf"))));
    QVERIFY2(w.dialog.isEmpty(), qPrintable(w.dialog));
    QCOMPARE(w.document().model().linkCount(), 2);
    const auto* notice = w.window.findChild<RobotNotice*>();
    QVERIFY(notice && notice->isVisible() && !notice->isModal());
    QVERIFY2(notice->text().contains("package 'nowhere_description' not found"), qPrintable(notice->text()));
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

void TestEditor::sliderDragIsOneUndoEntry()
{
    // a joint's slider dragged through many values: one undo entry, which gives the value back
    Window w;
    QVERIFY(w.open(QString::fromStdString(test::robotPath("kid/kid.urdf"))));
    Document& document = w.document();
    const int dof = document.model().findDof("head_yaw");
    auto* slider = qobject_cast<QSlider*>(w.window.jointPanel()->table()->cellWidget(dof, JointPanel::Slider));
    QVERIFY(slider);
    const double before = document.configuration()[dof];
    const int entries = document.undoStack()->count();
    slider->setSliderDown(true); // pressed
    for (int step = 1; step <= 12; ++step)
        slider->setValue(slider->value() + 15);
    slider->setSliderDown(false); // released
    QVERIFY(std::abs(document.configuration()[dof] - before) > 0.1);
    QCOMPARE(document.undoStack()->count(), entries + 1);
    QVERIFY(!document.inGesture());
    document.undoStack()->undo();
    QCOMPARE(document.configuration()[dof], before);
    // a second drag is an entry of its own
    slider->setSliderDown(true);
    slider->setValue(slider->value() - 30);
    slider->setSliderDown(false);
    slider->setSliderDown(true);
    slider->setValue(slider->value() - 30);
    slider->setSliderDown(false);
    QCOMPARE(document.undoStack()->count(), entries + 2);
}

void TestEditor::rotateDragTurnsTheTool()
{
    Window w;
    QVERIFY(w.openArmReady());
    Document& document = w.document();
    Viewport& viewport = w.viewport();
    viewport.setViewPreset(QStringLiteral("front"));
    render::Camera camera = viewport.camera();
    const int tool = document.model().findLink("tool0");
    const int flange = document.model().findLink("link7");
    camera.target = document.linkInWorld(tool).translation();
    camera.distance = 0.8;
    viewport.setCamera(camera);
    // press on the last link and, with R held, sweep 30° clockwise around the tool on screen: the
    // tool (the setup's tool task, on the frame fixed to that link) turns 30° clockwise about the
    // view axis
    const Eigen::Vector3d grab = document.linkInWorld(flange >= 0 ? flange : tool).translation();
    const auto pixel = viewport.project(grab);
    const auto pivot = viewport.project(document.linkInWorld(tool).translation());
    QVERIFY(pixel && pivot);
    const QPointF arm = *pixel - *pivot;
    QVERIFY2(std::hypot(arm.x(), arm.y()) > 30.0, "the press is too near the tool on screen to sweep around it");
    const double sweep = -M_PI / 6.0; // clockwise on screen (y down): the vector turns by −30° in y-up terms
    const QPointF swept(arm.x() * std::cos(sweep) + arm.y() * std::sin(sweep), -arm.x() * std::sin(sweep) + arm.y() * std::cos(sweep));
    const Eigen::Matrix3d before = document.linkInWorld(tool).linear();
    std::set<std::string> tasksBefore;
    for (const Task& task : document.stack().tasks)
        tasksBefore.insert(task.id);
    QTest::keyPress(&viewport, Qt::Key_R);
    drag(&viewport, pixel->toPoint(), (*pivot + swept).toPoint());
    QTest::keyRelease(&viewport, Qt::Key_R);
    // the drag left no task of its own behind
    for (const Task& task : document.stack().tasks) // the automatic setup's own tool task was there before
        QVERIFY2(task.link < 0 || (task.link != flange && task.link != tool) || tasksBefore.count(task.id), task.id.c_str());
    const Eigen::Vector3d towardViewer = (camera.eye() - camera.target).normalized();
    const Eigen::AngleAxisd turn(document.linkInWorld(tool).linear() * before.transpose());
    const double about = (turn.angle() * turn.axis()).dot(towardViewer);
    // to the pixel the release lands on (±1 px on a 30 px arm: about 2°)
    QVERIFY2(std::abs(about - sweep) < 0.04, qPrintable(QString("turned %1 rad about the view axis").arg(about)));
}

namespace {

// The mouse moving with no button held, as when hovering.
void hover(QWidget* widget, QPointF at)
{
    QMouseEvent move(QEvent::MouseMove, at, widget->mapToGlobal(at), Qt::NoButton, Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(widget, &move);
}

// The world placement of a task's target now.
Eigen::Isometry3d targetInWorld(Document& document, const Task& task)
{
    const Eigen::Isometry3d& base = document.linkInWorld(task.base);
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.translation() = base * task.targetPosition;
    target.linear() = base.linear() * task.targetOrientation.toRotationMatrix();
    return target;
}

// A task holding `link` where it is now, seen from the anchor (what the gizmo then moves).
void holdLink(Document& document, const char* link, TaskKind kind)
{
    Task task;
    task.id = link;
    task.name = link;
    task.kind = kind;
    task.level = 3;
    task.base = document.anchorLink();
    task.link = document.model().findLink(link);
    const Eigen::Isometry3d placement = relativeTransform(document.model(), document.kinematics(), task.base, task.link);
    task.targetPosition = placement.translation();
    task.targetOrientation = Eigen::Quaterniond(placement.linear());
    document.addTask(task);
}

// kid with the right elbow bent, seen from the front with its right hand selected in the middle
void poseKidHand(Window& w)
{
    Document& document = w.document();
    Eigen::VectorXd q = document.configuration();
    q[document.model().findDof("r_shoulder_pitch")] = -0.5;
    q[document.model().findDof("r_elbow")] = -1.2;
    document.setPose(q, QStringLiteral("bend the arm"));
    Viewport& viewport = w.viewport();
    viewport.setViewPreset(QStringLiteral("front"));
    render::Camera camera = viewport.camera();
    camera.target = worldOf(document, "r_hand");
    camera.distance = 0.8;
    viewport.setCamera(camera);
    document.selectLink(document.model().findLink("r_hand"));
}

// With MARIONETTE_TEST_IMAGES=DIR set, keeps what the viewport shows for a human to look at.
void keep(Viewport& viewport, const QString& name)
{
    const QString dir = qEnvironmentVariable("MARIONETTE_TEST_IMAGES");
    if (!dir.isEmpty())
        viewport.grab().toImage().save(dir + QLatin1Char('/') + name + QStringLiteral(".png"));
}

bool isBlueish(const QColor& c) { return c.blue() > c.red() + 60 && c.blue() > c.green() + 30; }
bool isYellowish(const QColor& c) { return c.red() > c.blue() + 60 && c.green() > c.blue() + 60; }

} // namespace

void TestEditor::gizmoArrowMovesTheTargetAlongItsAxis()
{
    Window w;
    QVERIFY(w.open(QString::fromStdString(test::robotPath("kid/kid.urdf"))));
    Document& document = w.document();
    Viewport& viewport = w.viewport();
    poseKidHand(w);
    QVERIFY(document.stack().find("right_hand")); // the automatic setup's hand task, which the arrow moves
    const int hand = document.model().findLink("r_hand");
    const auto center = viewport.gizmoCenter();
    QVERIFY(center);
    QVERIFY((*center - document.linkInWorld(hand).translation()).norm() < 1e-12); // the task's point: the link origin
    QCOMPARE(viewport.gizmoMode(), Viewport::GizmoMode::Translate);
    QVERIFY(!viewport.handlePosition(Viewport::GizmoHandle::RingZ)); // rings belong to the other mode
    QVERIFY(!viewport.handlePosition(Viewport::GizmoHandle::AxisX)); // x points at the camera
    const auto grab = viewport.handlePosition(Viewport::GizmoHandle::AxisZ);
    QVERIFY(grab);
    QVERIFY(grab->y() < viewport.project(*center)->y() - 20); // z is up on screen

    // the z arrow is blue, and yellow while the mouse is over it
    QVERIFY(isBlueish(viewport.grabFrame().pixelColor(grab->toPoint())));
    hover(&viewport, *grab);
    QCOMPARE(viewport.hoveredHandle(), Viewport::GizmoHandle::AxisZ);
    QVERIFY(isYellowish(viewport.grabFrame().pixelColor(grab->toPoint())));
    keep(viewport, QStringLiteral("gizmo-translate"));

    // 50 px up along the arrow
    const Eigen::VectorXd before = document.configuration();
    const std::size_t tasksBefore = document.stack().tasks.size();
    const int undoBefore = document.undoStack()->count();
    const double metres = 50.0 * viewport.metresPerPixel(*center);
    drag(&viewport, grab->toPoint(), grab->toPoint() - QPoint(0, 50));
    QCOMPARE(viewport.toolState(), Viewport::ToolState::Hovering); // released over the arrow
    const Task* task = document.stack().find(document.selectedTask());
    QVERIFY2(task, "the drag selected no task");
    QCOMPARE(task->link, hand);
    const Eigen::Vector3d target = targetInWorld(document, *task).translation();
    QVERIFY2(std::abs(target.x() - center->x()) < 1e-9 && std::abs(target.y() - center->y()) < 1e-9,
             qPrintable(QString("the target left the z axis by %1 m").arg((target - *center).head<2>().norm())));
    const double up = target.z() - center->z();
    QVERIFY2(std::abs(up - metres) < 0.1 * metres, qPrintable(QString("the target rose %1 m, expected %2 m").arg(up).arg(metres)));
    // the hand followed
    const Eigen::Vector3d effector = document.linkInWorld(task->link) * task->pointInLink;
    QVERIFY2((effector - target).norm() < 1e-3, qPrintable(QString("the hand is %1 m from its target").arg((effector - target).norm())));
    QVERIFY((*viewport.gizmoCenter() - effector).norm() < 1e-12); // and the gizmo with it

    // one drag, one undo entry, and undoing it restores exactly
    QCOMPARE(document.undoStack()->count(), undoBefore + 1);
    document.undoStack()->undo();
    QVERIFY(document.configuration() == before);
    QCOMPARE(document.stack().tasks.size(), tasksBefore);
}

void TestEditor::gizmoRingTurnsTheTargetAboutItsAxis()
{
    Window w;
    QVERIFY(w.openArmReady());
    Document& document = w.document();
    Viewport& viewport = w.viewport();
    const int tool = document.model().findLink("tool0");
    viewport.setViewPreset(QStringLiteral("front"));
    render::Camera camera = viewport.camera();
    camera.target = document.linkInWorld(tool).translation();
    camera.distance = 0.8;
    viewport.setCamera(camera);
    holdLink(document, "tool0", TaskKind::Pose); // the rings turn its target
    document.selectLink(tool);

    // E: rings; the x ring faces the camera (front view looks along −x)
    QTest::keyClick(&viewport, Qt::Key_E);
    QCOMPARE(viewport.gizmoMode(), Viewport::GizmoMode::Rotate);
    QVERIFY(!viewport.handlePosition(Viewport::GizmoHandle::AxisZ));
    const auto grab = viewport.handlePosition(Viewport::GizmoHandle::RingX);
    const auto center = viewport.project(*viewport.gizmoCenter());
    QVERIFY(grab && center);
    hover(&viewport, *grab);
    QCOMPARE(viewport.hoveredHandle(), Viewport::GizmoHandle::RingX);
    keep(viewport, QStringLiteral("gizmo-rotate"));

    // carry the grabbed point 30° counter-clockwise round the centre on screen
    const double turn = M_PI / 6.0;
    const QPointF from = *grab - *center;
    const QPointF to(from.x() * std::cos(turn) + from.y() * std::sin(turn), -from.x() * std::sin(turn) + from.y() * std::cos(turn));
    const Eigen::Matrix3d toolBefore = document.linkInWorld(tool).linear();
    const Eigen::VectorXd before = document.configuration();
    const int undoBefore = document.undoStack()->count();
    drag(&viewport, grab->toPoint(), (*center + to).toPoint());
    const Task* task = document.stack().find(document.selectedTask());
    QVERIFY(task);
    QVERIFY(task->kind == TaskKind::Pose);
    // the target turned about world x only, by the angle swept (x points at the viewer, so
    // counter-clockwise on screen is positive)
    const Eigen::AngleAxisd turned(targetInWorld(document, *task).linear() * toolBefore.transpose());
    const Eigen::Vector3d rotation = turned.angle() * turned.axis();
    QVERIFY2(rotation.tail<2>().norm() < 1e-9, qPrintable(QString("the target also turned %1 rad about y, z").arg(rotation.tail<2>().norm())));
    QVERIFY2(std::abs(rotation.x() - turn) < 0.03, qPrintable(QString("turned %1 rad about x, expected %2").arg(rotation.x()).arg(turn)));
    // the tool followed its target
    const Eigen::AngleAxisd followed(document.linkInWorld(tool).linear() * toolBefore.transpose());
    QVERIFY2(std::abs(followed.angle() - std::abs(rotation.x())) < 0.01,
             qPrintable(QString("the tool turned %1 rad").arg(followed.angle())));

    QCOMPARE(document.undoStack()->count(), undoBefore + 1);
    document.undoStack()->undo();
    QVERIFY(document.configuration() == before);
}

void TestEditor::gizmoDragAbortsWithEscape()
{
    Window w;
    QVERIFY(w.open(QString::fromStdString(test::robotPath("kid/kid.urdf"))));
    Document& document = w.document();
    Viewport& viewport = w.viewport();
    poseKidHand(w);
    const auto grab = viewport.handlePosition(Viewport::GizmoHandle::PlaneYZ);
    QVERIFY(grab);
    const Eigen::VectorXd before = document.configuration();
    const std::size_t tasksBefore = document.stack().tasks.size();
    const int undoBefore = document.undoStack()->count();
    QTest::mousePress(&viewport, Qt::LeftButton, Qt::NoModifier, grab->toPoint());
    QCOMPARE(viewport.toolState(), Viewport::ToolState::DraggingGizmo);
    const QPointF at = *grab + QPointF(-30, 20);
    QMouseEvent move(QEvent::MouseMove, at, viewport.mapToGlobal(at), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&viewport, &move);
    QVERIFY(document.configuration() != before);
    QTest::keyClick(&viewport, Qt::Key_Escape);
    QCOMPARE(viewport.toolState(), Viewport::ToolState::Idle);
    QTest::mouseRelease(&viewport, Qt::LeftButton, Qt::NoModifier, at.toPoint());
    QVERIFY(document.configuration() == before);
    QCOMPARE(document.stack().tasks.size(), tasksBefore);
    QCOMPARE(document.undoStack()->count(), undoBefore);
    QVERIFY(!document.undoStack()->canRedo());
}

void TestEditor::gizmoKeepsItsSizeOnScreen()
{
    Window w;
    QVERIFY(w.open(QString::fromStdString(test::robotPath("kid/kid.urdf"))));
    Document& document = w.document();
    Viewport& viewport = w.viewport();
    viewport.setViewPreset(QStringLiteral("iso"));
    document.selectLink(document.model().findLink("r_hand"));
    const Eigen::Vector3d center = *viewport.gizmoCenter();
    // from the gizmo's centre to a point on each arrow, near and far: the same pixels
    const auto reach = [&](double distance) {
        render::Camera camera = viewport.camera();
        camera.target = center;
        camera.distance = distance;
        viewport.setCamera(camera);
        std::vector<double> lengths;
        const QPointF middle = *viewport.project(center);
        for (auto handle : {Viewport::GizmoHandle::AxisX, Viewport::GizmoHandle::AxisY, Viewport::GizmoHandle::AxisZ}) {
            const auto at = viewport.handlePosition(handle);
            lengths.push_back(at ? QLineF(middle, *at).length() : -1.0);
        }
        return lengths;
    };
    const std::vector<double> near = reach(0.6);
    keep(viewport, QStringLiteral("gizmo-iso-near"));
    const std::vector<double> far = reach(2.4);
    keep(viewport, QStringLiteral("gizmo-iso-far"));
    for (std::size_t axis = 0; axis < 3; ++axis) {
        QVERIFY2(near[axis] > 30.0, "an arrow is missing from the iso view");
        QVERIFY2(std::abs(near[axis] - far[axis]) < 1.5, qPrintable(QString("%1 px near, %2 px far").arg(near[axis]).arg(far[axis])));
    }
    QTest::keyClick(&viewport, Qt::Key_E);
    for (auto ring : {Viewport::GizmoHandle::RingX, Viewport::GizmoHandle::RingY, Viewport::GizmoHandle::RingZ})
        QVERIFY(viewport.handlePosition(ring));
    keep(viewport, QStringLiteral("gizmo-iso-rotate"));
    QTest::keyClick(&viewport, Qt::Key_W);
    QCOMPARE(viewport.gizmoMode(), Viewport::GizmoMode::Translate);
}

void TestEditor::ghostsAndPathsDraw()
{
    Window w;
    QVERIFY(w.open(QString::fromStdString(test::robotPath("kid/kid.urdf"))));
    Document& document = w.document();
    Viewport& viewport = w.viewport();
    viewport.setViewPreset(QStringLiteral("front"));
    viewport.frameRobot();
    const Model& model = document.model();

    // a ghost with the right arm raised sideways: its forearm where the robot has nothing
    Ghost ghost;
    ghost.q = document.configuration();
    ghost.q[model.findDof("r_shoulder_roll")] = 1.5;
    ghost.tint = Eigen::Vector4f(0.2f, 0.45f, 1.0f, 0.6f);
    KinematicsData data(model);
    forwardKinematics(model, data, ghost.q);
    placeInWorld(model, data, document.anchor());
    const int forearm = model.findLink("r_lower_arm");
    const Eigen::Vector3d ghostForearm = data.linkInWorld[forearm] * model.links[forearm].centerOfMass;
    const auto pixel = viewport.project(ghostForearm);
    QVERIFY(pixel);
    QVERIFY((ghostForearm - document.worldPoint(forearm, model.links[forearm].centerOfMass)).norm() > 0.1);
    const auto pickedAt = [&] {
        return render::pickPixel(viewport.scene(), viewport.width(), viewport.height(), Eigen::Vector2d(pixel->x(), pixel->y()));
    };
    QVERIFY(!pickedAt());
    const QColor bare = viewport.grabFrame().pixelColor(pixel->toPoint());

    QSignalSpy messages(&viewport, &Viewport::message);
    Ghost misfit;
    misfit.q = Eigen::VectorXd::Zero(3); // not this robot's
    viewport.setGhosts({ghost, misfit});
    QCOMPARE(messages.count(), 1); // the misfit is left out, and said so
    const render::Scene scene = viewport.scene();
    QCOMPARE(scene.robots.size(), std::size_t(2));
    QVERIFY(!scene.robots[1].pickable);
    const QColor ghosted = viewport.grabFrame().pixelColor(pixel->toPoint());
    QVERIFY2(isBlueish(ghosted) && !isBlueish(bare),
             qPrintable(QString("%1 → %2").arg(bare.name(), ghosted.name())));
    QVERIFY(!pickedAt()); // seen, but not picked

    // a path across the empty space beside the robot: dots at its points, a line between them
    const Eigen::Vector3d side = ghostForearm + Eigen::Vector3d(0, 0, 0.15);
    Path path;
    path.points = {side, side + Eigen::Vector3d(0, 0.1, 0.0), side + Eigen::Vector3d(0, 0.2, 0.05)};
    path.color = Eigen::Vector4f(1.0f, 0.15f, 0.1f, 1.0f);
    const auto reddish = [](const QColor& c) { return c.red() > c.green() + 80 && c.red() > c.blue() + 80; };
    const auto middle = viewport.project(0.5 * (path.points[0] + path.points[1]));
    const auto dot = viewport.project(path.points[1]);
    QVERIFY(middle && dot);
    QImage frame = viewport.grabFrame();
    QVERIFY(!reddish(frame.pixelColor(dot->toPoint())));
    viewport.setPaths({path});
    frame = viewport.grabFrame();
    QVERIFY(reddish(frame.pixelColor(dot->toPoint())));
    bool line = false;
    for (int dy = -1; dy <= 1; ++dy)
        line = line || reddish(frame.pixelColor(middle->toPoint() + QPoint(0, dy)));
    QVERIFY(line);
    keep(viewport, QStringLiteral("ghosts-paths"));

    // another document starts without them
    QVERIFY(w.open(QString::fromStdString(test::robotPath("kid/kid.urdf"))));
    QVERIFY(viewport.ghosts().empty() && viewport.paths().empty());
}

QTEST_MAIN(TestEditor)
#include "test_editor.moc"
