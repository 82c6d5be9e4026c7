// A new animator's first hour, headless (QT_QPA_PLATFORM=offscreen) with real widgets at the
// window's default size: what they must be able to see and reach without a stumble — the
// timeline's controls, full task names, statuses in words, no false alarms, the clip's timing
// after Fix timing, a + that makes a clip, Save As's shortcut, panels that come back, a pin that
// is drawn, a tree that stays put, a context menu in the view, and a joint value typed in the
// joint panel that the next drag does not undo.

#include "editorwindow.hpp"
#include "requireshared.hpp"
#include "testsupport.hpp"

#include <marionette/editor/analysis.hpp>
#include <marionette/editor/document.hpp>
#include <marionette/editor/mainwindow.hpp>
#include <marionette/editor/panels.hpp>
#include <marionette/editor/timeline.hpp>
#include <marionette/editor/viewport.hpp>
#include <marionette/editor/wording.hpp>

#include <QAbstractButton>
#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QRegularExpression>
#include <QScrollBar>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTableWidget>
#include <QToolButton>
#include <QToolTip>
#include <QUndoStack>
#include <QVector3D>
#include <QtTest>

using namespace marionette;
using namespace marionette::editor;

class TestEditorFirstHour : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void init();
    void timelineControlsAreInView_data();
    void timelineControlsAreInView();
    void taskNamesAreShownInFull();
    void outOfReachIsSaidInWords();
    void violationsAreSaidInWords();
    void restPoseLevelIsNoAlarm();
    void defectMattersOnlyForAMissedTask();
    void fixTimingShowsTheNewDurationAndSpeed();
    void plusButtonMakesAClip();
    void saveAsHasCtrlShiftS();
    void closedPanelComesBackFromTheViewMenu();
    void pinIsADrawnIcon();
    void selectingALinkKeepsTheTreeInPlace();
    void viewportRightClickOffersTheLinkMenu();
    void typedJointValueSurvivesTheNextDrag();
    void typedJointValueCanLockTheJoint();
    void typedJointValueOnAKeyStaysOnThatKey();
    void dragMovesTheNearerChainNotTheHead();
    void pressOnTheHandDragsIt();
    void frontViewLooksAtTheRobotsFront_data();
    void frontViewLooksAtTheRobotsFront();
    void handDragOnARealRobotMovesItsArm_data();
    void handDragOnARealRobotMovesItsArm();
    void forearmDragCarriesTheHand();
};

namespace {

const QString KidKick = QStringLiteral(MARIONETTE_SOURCE_DIR "/resources/projects/kid_kick.marionette");

// A main window at its default size (or `size`), shown, with a project open and its meshes loaded.
struct Window {
    MainWindow window;
    bool opened = false;
    explicit Window(const QString& path = MainWindow::sampleProject(), QSize size = {})
    {
        if (size.isValid())
            window.resize(size);
        opened = test::showAndOpen(window, path);
        settle();
    }
    Document& document() { return *window.document(); }
    // layout requests (a dock growing to its controls' rows) are events: let them run
    static void settle()
    {
        for (int i = 0; i < 5; ++i) {
            QCoreApplication::processEvents();
            QTest::qWait(10);
        }
    }
    template <class T> T* child(const char* name) { return window.findChild<T*>(QString::fromLatin1(name)); }
};

// Every text the window shows or offers as a tooltip: labels, buttons, tree rows, the status bar.
QStringList shownTexts(MainWindow& window)
{
    QStringList texts;
    for (const QLabel* label : window.findChildren<QLabel*>())
        texts << label->text() << label->toolTip();
    for (const QAbstractButton* button : window.findChildren<QAbstractButton*>())
        texts << button->text() << button->toolTip();
    for (const QTreeWidget* tree : window.findChildren<QTreeWidget*>())
        for (QTreeWidgetItemIterator it(const_cast<QTreeWidget*>(tree)); *it; ++it)
            for (int column = 0; column < tree->columnCount(); ++column)
                texts << (*it)->text(column) << (*it)->toolTip(column);
    texts << window.statusBar()->currentMessage();
    return texts;
}

// The engine's identifiers a person should never have to read.
void verifyNoIdentifiers(const QStringList& texts)
{
    static const QStringList identifiers = {QStringLiteral("closest_reachable"), QStringLiteral("budget_exhausted"),
                                            QStringLiteral("limited_by_joint_limits"), QStringLiteral("task_residual"),
                                            QStringLiteral("velocity_limit"), QStringLiteral("acceleration_limit"),
                                            QStringLiteral("position_limit"), QStringLiteral("self_collision"),
                                            QStringLiteral("loop_closure"), QStringLiteral("center_of_mass"),
                                            QStringLiteral("near singular")};
    for (const QString& text : texts)
        for (const QString& identifier : identifiers)
            QVERIFY2(!text.contains(identifier), qPrintable(QStringLiteral("'%1' shows '%2'").arg(text, identifier)));
}

QTreeWidgetItem* taskRow(TaskTree& tree, const std::string& id)
{
    QTreeWidgetItem* item = tree.taskItem(id);
    if (!item)
        qWarning("no row for task %s", id.c_str());
    return item;
}

// Types `degrees` into a joint's value box in the joint panel, as a user does (Enter commits it).
void typeJointValue(JointPanel& panel, int dof, double degrees)
{
    auto* box = static_cast<QDoubleSpinBox*>(panel.table()->cellWidget(dof, JointPanel::Value));
    box->setFocus();
    box->selectAll();
    QTest::keyClicks(box, QString::number(degrees, 'f', 1));
    QTest::keyClick(box, Qt::Key_Return);
}

// One drag of a link's origin by `offset` (base frame, m), pressed, moved in ten steps, released.
void dragLink(Document& document, const char* link, const Eigen::Vector3d& offset)
{
    const std::string task = document.beginDrag(document.model().findLink(link), Eigen::Vector3d::Zero());
    QVERIFY(!task.empty());
    const Eigen::Vector3d start = document.stack().find(task)->targetPosition;
    for (int step = 1; step <= 10; ++step)
        document.dragTo(start + offset * (step / 10.0));
    document.commitDrag();
}

double degrees(double radians) { return radians * 180.0 / M_PI; }

// Waits for the timeline's feasibility check of the current clip.
bool checked(MainWindow& window)
{
    const bool done = window.analysis()->waitForCurrent();
    Window::settle();
    return done;
}

} // namespace

void TestEditorFirstHour::initTestCase()
{
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("MarionetteTests"));
    QCoreApplication::setApplicationName(QStringLiteral("test_editor_first_hour"));
}

void TestEditorFirstHour::init()
{
    // a first start: no saved geometry, no dock layout, no recent files
    QSettings().clear();
}

void TestEditorFirstHour::timelineControlsAreInView_data()
{
    QTest::addColumn<QSize>("size");
    QTest::newRow("default size") << QSize();
    QTest::newRow("screenshot size 1280x800") << QSize(1280, 800);
}

void TestEditorFirstHour::timelineControlsAreInView()
{
    QFETCH(QSize, size);
    Window w(MainWindow::sampleProject(), size);
    QVERIFY(w.opened);
    if (!size.isValid())
        QCOMPARE(w.window.size(), QSize(1400, 880));
    auto* dock = w.child<QDockWidget>("TimelineDock");
    QVERIFY(dock && dock->isVisible());
    TimelinePanel* panel = w.window.timelinePanel();
    const QList<QWidget*> controls = {w.child<QDoubleSpinBox>("clipDuration"), w.child<QDoubleSpinBox>("clipFrameRate"),
                                      w.child<QDoubleSpinBox>("clipSpeed"),    w.child<QToolButton>("keyButton"),
                                      w.child<QCheckBox>("autoKey"),           w.child<QLabel>("feasibilityVerdict"),
                                      w.child<QLabel>("timeReadout"),          panel->newClipButton(),
                                      w.child<QToolButton>("playButton"),      panel->clipBox()};
    const auto verifyInView = [&](const QString& when) {
        for (QWidget* control : controls) {
            QVERIFY(control);
            const QString name = (control->objectName().isEmpty() ? control->metaObject()->className() : control->objectName()) + QLatin1Char(' ') + when;
            QVERIFY2(control->isVisible(), qPrintable(name + QStringLiteral(": hidden")));
            const QRect inDock(control->mapTo(dock, QPoint(0, 0)), control->size());
            QVERIFY2(dock->rect().contains(inDock), qPrintable(QStringLiteral("%1: at %2,%3 %4×%5, outside the dock's %6×%7")
                                                                   .arg(name)
                                                                   .arg(inDock.x())
                                                                   .arg(inDock.y())
                                                                   .arg(inDock.width())
                                                                   .arg(inDock.height())
                                                                   .arg(dock->width())
                                                                   .arg(dock->height())));
            // the wrapped rows leave the track its own place
            QVERIFY2(inDock.bottom() < panel->view()->mapTo(dock, QPoint(0, 0)).y(), qPrintable(name + QStringLiteral(": overlaps the track")));
        }
    };
    // while the first check runs ("checking…"), and when its verdict is in
    Window::settle();
    verifyInView(QStringLiteral("while checking"));
    QVERIFY(checked(w.window));
    verifyInView(QStringLiteral("after the check"));
    // an edit makes the verdict stale ("✓ feasible (checking…)", a longer text): still in view
    w.child<QDoubleSpinBox>("clipFrameRate")->setValue(25.0);
    Window::settle();
    verifyInView(QStringLiteral("after an edit"));
    QVERIFY(checked(w.window));
    verifyInView(QStringLiteral("after the second check"));
    QVERIFY(w.child<QLabel>("feasibilityVerdict")->text().contains(QStringLiteral("feasible")));
    // the track keeps room for its ruler and keys
    QVERIFY(panel->view()->height() >= panel->view()->minimumSizeHint().height());
}

void TestEditorFirstHour::taskNamesAreShownInFull()
{
    Window w;
    QVERIFY(w.opened);
    TaskTree& tree = *w.window.taskPanel()->tree();
    QTreeWidgetItem* left = taskRow(tree, "l_hand");
    QTreeWidgetItem* right = taskRow(tree, "r_hand");
    QVERIFY(left && right);
    const int checkbox = tree.style()->pixelMetric(QStyle::PM_IndicatorWidth);
    for (QTreeWidgetItem* row : {left, right}) {
        // the cell is wide enough for the check box and the whole name: nothing is cut to "…"
        const QRect cell = tree.visualItemRect(row);
        const int needed = checkbox + tree.fontMetrics().horizontalAdvance(row->text(0));
        QVERIFY2(cell.width() >= needed, qPrintable(QStringLiteral("'%1' needs %2 px, its cell is %3 px").arg(row->text(0)).arg(needed).arg(cell.width())));
        QVERIFY(row->toolTip(0).contains(row->text(0)));
    }
    QVERIFY(left->text(0).contains(QStringLiteral("l_hand")));
    QVERIFY(right->text(0).contains(QStringLiteral("r_hand")));
    QVERIFY(left->text(0) != right->text(0));
    // the kinds in words too
    QTreeWidgetItem* com = taskRow(tree, "com");
    QVERIFY(com);
    QCOMPARE(com->text(1), QStringLiteral("centre of mass"));
}

void TestEditorFirstHour::outOfReachIsSaidInWords()
{
    Window w;
    QVERIFY(w.opened);
    Document& document = w.document();
    const Task* hand = document.stack().find("r_hand");
    QVERIFY(hand);
    // a metre out to the side: no arm of the kid reaches that
    document.moveTarget("r_hand", hand->targetPosition + Eigen::Vector3d(0.0, -1.0, 0.3));
    QVERIFY(document.lastSolve());
    QVERIFY(document.lastSolve()->status != SolveStatus::Converged);
    Window::settle();
    const QString solver = w.window.solverPanel()->text();
    QVERIFY2(solver.contains(QStringLiteral("r_hand")) && solver.contains(QStringLiteral("short")), qPrintable(solver));
    QVERIFY2(solver.contains(QStringLiteral(" cm")) || solver.contains(QStringLiteral(" m ")), qPrintable(solver));
    if (document.lastSolve()->status == SolveStatus::ClosestReachable)
        QVERIFY2(solver.contains(QStringLiteral("cannot reach its target; it is as close as it gets")), qPrintable(solver));
    // the task's row says how far, with its unit
    QTreeWidgetItem* row = taskRow(*w.window.taskPanel()->tree(), "r_hand");
    QVERIFY(row);
    QVERIFY2(row->text(3).endsWith(QStringLiteral(" cm")) || row->text(3).endsWith(QStringLiteral(" m")), qPrintable(row->text(3)));
    verifyNoIdentifiers(shownTexts(w.window));
}

void TestEditorFirstHour::violationsAreSaidInWords()
{
    Window w(KidKick);
    QVERIFY(w.opened);
    Document& document = w.document();
    const Clip clip = *document.currentClip();
    // eight times faster than it was made: too fast for the joints' velocity limits
    document.setClipTiming(clip.id, clip.duration, clip.frameRate, 8.0 * clip.speed, clip.loop);
    QVERIFY(checked(w.window));
    const auto latest = w.window.analysis()->latest();
    QVERIFY(std::any_of(latest->report.violations.begin(), latest->report.violations.end(),
                        [](const Violation& v) { return v.kind == ViolationKind::VelocityLimit; }));
    auto* verdict = w.child<QLabel>("feasibilityVerdict");
    QVERIFY2(verdict->toolTip().contains(QStringLiteral("moves too fast")), qPrintable(verdict->toolTip()));
    QVERIFY2(verdict->toolTip().contains(QStringLiteral("°/s")), qPrintable(verdict->toolTip()));
    verifyNoIdentifiers(shownTexts(w.window));

    // the red band's tooltip says it the same way
    TimelineView& view = *w.window.timelinePanel()->view();
    const Violation& v = *std::find_if(latest->report.violations.begin(), latest->report.violations.end(),
                                       [](const Violation& x) { return x.kind == ViolationKind::VelocityLimit; });
    const QPoint at(int(view.xOfTime(0.5 * (v.startTime + v.endTime) * latest->baked.speed)), view.keyTrackY() + 19);
    QHelpEvent help(QEvent::ToolTip, at, view.mapToGlobal(at));
    QApplication::sendEvent(&view, &help);
    const QString tip = QToolTip::text();
    QVERIFY2(tip.contains(QStringLiteral("too fast")) || tip.contains(QStringLiteral("too sharply")), qPrintable(tip));
    verifyNoIdentifiers({tip});
    QToolTip::hideText();
}

void TestEditorFirstHour::restPoseLevelIsNoAlarm()
{
    Window w;
    QVERIFY(w.opened);
    Document& document = w.document();
    const Task* hand = document.stack().find("r_hand");
    QVERIFY(hand);
    // a reachable move: every task is met, the rest pose gives way
    document.moveTarget("r_hand", hand->targetPosition + Eigen::Vector3d(0.02, 0.0, 0.02));
    QVERIFY(document.lastSolve());
    const Task* posture = document.stack().find("posture");
    QVERIFY(posture);
    const auto& levels = document.lastSolve()->levels;
    const auto rest = std::find_if(levels.begin(), levels.end(), [&](const LevelReport& l) { return l.level == posture->level; });
    QVERIFY(rest != levels.end());
    // what the old panels painted orange: a rest-pose level with a large rank defect
    QVERIFY2(rest->rankDefect > 0.5, qPrintable(QString("the rest-pose level's defect is %1").arg(rest->rankDefect)));
    Window::settle();
    QTreeWidgetItem* group = w.window.taskPanel()->tree()->levelItem(posture->level);
    QVERIFY(group);
    QCOMPARE(group->foreground(0).color(), w.window.taskPanel()->tree()->palette().color(QPalette::Text));
    QVERIFY2(!group->text(0).contains(QStringLiteral("defect")), qPrintable(group->text(0)));
    const QString solver = w.window.solverPanel()->text();
    QVERIFY2(!solver.contains(QStringLiteral("too few free directions")) && !solver.contains(QStringLiteral("singular")), qPrintable(solver));
}

void TestEditorFirstHour::defectMattersOnlyForAMissedTask()
{
    TaskStack stack;
    Task rest;
    rest.id = "rest";
    rest.kind = TaskKind::Posture;
    rest.level = 4;
    Task hand;
    hand.id = "hand";
    hand.kind = TaskKind::Position;
    hand.level = 3;
    stack.tasks = {hand, rest};
    SolveResult result;
    result.levels = {{3, 3, 2, 1.0}, {4, 20, 6, 14.0}};
    result.tasks = {{"hand", 3, 1e-5}, {"rest", 4, 0.4}};
    // a rest pose far from its target with defect 14: expected, no warning
    QVERIFY(!defectMatters(result.levels[1], result, stack));
    // a met hand task on a defective level: no warning either
    QVERIFY(!defectMatters(result.levels[0], result, stack));
    // the hand 6.6 cm short on that level: the defect is why, warn
    result.tasks[0].residual = 0.066;
    QVERIFY(defectMatters(result.levels[0], result, stack));
    QCOMPARE(residualText(hand, Model{}, 0.066), QStringLiteral("6.6 cm"));
}

void TestEditorFirstHour::fixTimingShowsTheNewDurationAndSpeed()
{
    Window w(KidKick);
    QVERIFY(w.opened);
    Document& document = w.document();
    const Clip clip = *document.currentClip();
    document.setClipTiming(clip.id, clip.duration, clip.frameRate, 4.0 * clip.speed, clip.loop);
    QVERIFY(checked(w.window));
    auto* readout = w.child<QLabel>("timeReadout");
    auto* speed = w.child<QDoubleSpinBox>("clipSpeed");
    TimelineView& view = *w.window.timelinePanel()->view();
    const QString before = readout->text();
    const double fastEnd = view.rulerLabels().back().second.toDouble();

    w.window.timelinePanel()->fixTiming();
    Window::settle();
    const Clip& fixed = *document.currentClip();
    QVERIFY(fixed.speed < 4.0 * clip.speed);
    // the speed box, the readout and the ruler all show the slower clip
    QCOMPARE(speed->value(), std::round(fixed.speed * 1000.0) / 1000.0);
    const QString end = QString::number(fixed.playbackDuration(), 'f', 2);
    const QString frames = QString::number(std::lround(fixed.playbackDuration() * fixed.frameRate));
    QVERIFY2(readout->text().contains(QStringLiteral("of %1 s").arg(end)), qPrintable(readout->text()));
    QVERIFY2(readout->text().contains(QStringLiteral("/ %1").arg(frames)), qPrintable(readout->text()));
    QVERIFY(readout->text() != before);
    const double slowEnd = view.rulerLabels().back().second.toDouble();
    QVERIFY2(slowEnd > fastEnd, qPrintable(QString("the ruler ends at %1 s, as fast as before (%2 s)").arg(slowEnd).arg(fastEnd)));
    QVERIFY(slowEnd <= fixed.playbackDuration() + 1e-9);
    QVERIFY(slowEnd > fixed.playbackDuration() - 1.0);

    // undo brings the fast clip's numbers back
    document.undoStack()->undo();
    Window::settle();
    QCOMPARE(readout->text(), before);
    QCOMPARE(speed->value(), 4.0 * clip.speed);
}

void TestEditorFirstHour::plusButtonMakesAClip()
{
    Window w(QString::fromStdString(test::robotPath("arm7/arm7.urdf")));
    QVERIFY(w.opened);
    Document& document = w.document();
    QVERIFY(document.clips().empty());
    QToolButton* plus = w.window.timelinePanel()->newClipButton();
    QVERIFY(plus->isVisible());
    QCOMPARE(plus->text(), QStringLiteral("+"));
    QTest::mouseClick(plus, Qt::LeftButton);
    QCOMPARE(document.clips().size(), std::size_t(1));
    QVERIFY(document.currentClip());
    QCOMPARE(document.currentClip()->keyframes.size(), std::size_t(1));
    QCOMPARE(w.window.timelinePanel()->clipBox()->currentText(), QStringLiteral("clip"));
    QTest::mouseClick(plus, Qt::LeftButton);
    QCOMPARE(w.window.timelinePanel()->clipBox()->currentText(), QStringLiteral("clip 2"));
    document.undoStack()->undo();
    document.undoStack()->undo();
    QVERIFY(document.clips().empty());
}

void TestEditorFirstHour::saveAsHasCtrlShiftS()
{
    Window w;
    QVERIFY(w.opened);
    QAction* saveAs = test::findAction(w.window.menuBar()->actions(), QStringLiteral("Save As"));
    QVERIFY(saveAs);
    QCOMPARE(saveAs->shortcut(), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S));
    // the keys bring up the save dialog
    QString opened;
    QTimer watch;
    connect(&watch, &QTimer::timeout, this, [&] {
        if (QWidget* modal = QApplication::activeModalWidget()) {
            opened = QString::fromLatin1(modal->metaObject()->className());
            modal->close();
        }
    });
    watch.start(20);
    w.window.activateWindow();
    w.window.viewport()->setFocus();
    QTest::keyClick(w.window.viewport(), Qt::Key_S, Qt::ControlModifier | Qt::ShiftModifier);
    watch.stop();
    QCOMPARE(opened, QStringLiteral("QFileDialog"));
}

void TestEditorFirstHour::closedPanelComesBackFromTheViewMenu()
{
    Window w;
    QVERIFY(w.opened);
    auto* tasks = w.child<QDockWidget>("TaskDock");
    QVERIFY(tasks->isVisible());
    tasks->close();
    QVERIFY(!tasks->isVisible());
    QAction* show = test::findAction(w.child<QMenu>("panelsMenu")->actions(), QStringLiteral("Task stack"));
    QVERIFY(show);
    QVERIFY(!show->isChecked());
    show->trigger();
    QVERIFY(tasks->isVisible());
    // every dock is there
    QCOMPARE(w.child<QMenu>("panelsMenu")->actions().size(), w.window.findChildren<QDockWidget*>().size());
}

void TestEditorFirstHour::pinIsADrawnIcon()
{
    Window w;
    QVERIFY(w.opened);
    Document& document = w.document();
    const int hand = document.model().findLink("r_hand");
    document.pinLink(hand, PinMode::Pose);
    Window::settle();
    auto* tree = w.window.findChild<RobotTreePanel*>();
    QVERIFY(tree);
    QTreeWidgetItem* row = nullptr;
    for (QTreeWidgetItemIterator it(tree); *it; ++it)
        if ((*it)->text(0) == QStringLiteral("r_hand"))
            row = *it;
    QVERIFY2(row, "no row reads exactly r_hand: a glyph is stuck to the name");
    QVERIFY(!row->icon(0).isNull());
    const QImage icon = row->icon(0).pixmap(16, 16).toImage();
    int opaque = 0;
    for (int y = 0; y < icon.height(); ++y)
        for (int x = 0; x < icon.width(); ++x)
            opaque += qAlpha(icon.pixel(x, y)) > 128;
    QVERIFY2(opaque > 20, qPrintable(QString("the pin icon has %1 opaque pixels").arg(opaque)));
    QVERIFY(row->toolTip(0).contains(QStringLiteral("pinned")));
    document.unpinLink(hand);
    Window::settle();
    for (QTreeWidgetItemIterator it(tree); *it; ++it)
        if ((*it)->text(0) == QStringLiteral("r_hand"))
            QVERIFY((*it)->icon(0).isNull());
}

void TestEditorFirstHour::selectingALinkKeepsTheTreeInPlace()
{
    Window w;
    QVERIFY(w.opened);
    auto* tree = w.window.findChild<RobotTreePanel*>();
    QScrollBar* sideways = tree->horizontalScrollBar();
    QVERIFY2(sideways->maximum() > 0, "the tree fits its dock: nothing could scroll sideways");
    // the user scrolled right to read the Type column
    const int position = sideways->maximum();
    sideways->setValue(position);
    Document& document = w.document();
    // selections from the view, near the root and deep down, leave it where it is
    for (const char* link : {"torso", "r_hand", "l_hand", "camera", "r_sole"}) {
        document.selectLink(document.model().findLink(link));
        QVERIFY(tree->currentItem());
        QVERIFY2(sideways->value() == position, qPrintable(QString("selecting %1 scrolled the tree to %2 (was %3)").arg(link).arg(sideways->value()).arg(position)));
    }
    // and so does choosing a row by its Type cell
    sideways->setValue(0);
    QTreeWidgetItem* row = tree->topLevelItem(0)->child(0);
    QVERIFY(row);
    tree->setCurrentItem(row, 1);
    QCOMPARE(sideways->value(), 0);
}

void TestEditorFirstHour::viewportRightClickOffersTheLinkMenu()
{
    Window w;
    QVERIFY(w.opened);
    Document& document = w.document();
    Viewport& viewport = *w.window.viewport();
    viewport.setViewPreset(QStringLiteral("front"));
    const int hand = document.model().findLink("r_hand");
    const auto pixel = viewport.project(document.linkInWorld(hand).translation());
    QVERIFY(pixel);
    const render::Camera camera = viewport.camera();
    QTest::mouseClick(&viewport, Qt::RightButton, Qt::NoModifier, pixel->toPoint());
    auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget());
    QVERIFY2(menu, "a right click on the hand opened no menu");
    QCOMPARE(menu->objectName(), QStringLiteral("viewportMenu"));
    QVERIFY(viewport.camera().target == camera.target && viewport.camera().distance == camera.distance); // no pan
    const QString link = QString::fromStdString(document.model().links[document.selectedLink()].name);
    QVERIFY2(link.contains(QStringLiteral("hand")) || link.contains(QStringLiteral("arm")), qPrintable(link));
    for (const QString& text : {QStringLiteral("Pin "), QStringLiteral("Unpin "), QStringLiteral("Frame "), QStringLiteral("Select Parent"),
                                QStringLiteral("Add Task on "), QStringLiteral("Key the Unkeyed Change"), QStringLiteral("Discard the Unkeyed Change")})
        QVERIFY2(test::findAction(menu->actions(), text), qPrintable(text + QStringLiteral(" is missing")));
    QVERIFY(!test::findAction(menu->actions(), QStringLiteral("Unpin "))->isEnabled());
    QVERIFY(!test::findAction(menu->actions(), QStringLiteral("Discard the Unkeyed Change"))->isEnabled());
    const int undo = document.undoStack()->count();
    test::findAction(menu->actions(), QStringLiteral("Pin ") + link)->trigger();
    menu->close();
    QVERIFY(!document.pinOf(document.selectedLink()).empty());
    QCOMPARE(document.undoStack()->count(), undo + 1);
    document.undoStack()->undo();
    QVERIFY(document.pinOf(document.selectedLink()).empty());

    // Select Parent walks up the chain
    QMenu* again = w.window.viewportMenu(hand);
    const int parent = document.model().links[hand].parentLink;
    test::findAction(again->actions(), QStringLiteral("Select Parent"))->trigger();
    QCOMPARE(document.selectedLink(), parent);
    delete again;

    // an unkeyed change (a move at a time between keys) can be discarded from the menu
    document.setCurrentTime(0.5 * document.currentClip()->duration);
    const Task* rHand = document.stack().find("r_hand");
    document.moveTarget("r_hand", rHand->targetPosition + Eigen::Vector3d(0.0, 0.0, 0.02));
    QVERIFY(document.hasUnkeyedChange());
    QMenu* unkeyed = w.window.viewportMenu(-1);
    QAction* discard = test::findAction(unkeyed->actions(), QStringLiteral("Discard the Unkeyed Change"));
    QVERIFY(discard->isEnabled());
    discard->trigger();
    QVERIFY(!document.hasUnkeyedChange());
    delete unkeyed;
}

void TestEditorFirstHour::typedJointValueSurvivesTheNextDrag()
{
    // a humanoid fresh from its URDF: the automatic setup's rest pose holds every joint, and its
    // head task holds the head's orientation
    Window w(QString::fromStdString(test::robotPath("kid/kid.urdf")));
    QVERIFY(w.opened);
    Document& document = w.document();
    JointPanel& panel = *w.window.jointPanel();
    QCOMPARE(document.editScope(), EditScope::RestPose);
    const Model& model = document.model();
    const int yaw = model.findDof("head_yaw");
    typeJointValue(panel, yaw, 30.0);
    QVERIFY2(std::abs(degrees(document.configuration()[yaw]) - 30.0) < 0.05, qPrintable(QString::number(degrees(document.configuration()[yaw]))));
    // the value became the rest target, visibly, and is authored (saved with the project)
    QVERIFY(std::abs(degrees(document.restTarget(yaw)) - 30.0) < 0.05);
    QCOMPARE(panel.table()->item(yaw, JointPanel::Rest)->text(), QStringLiteral("30.0 °"));
    // and readable: the column is as wide as the widest rest target (−85.9 °), not cut to "…"
    const QFontMetrics metrics(panel.table()->font());
    QVERIFY2(panel.table()->columnWidth(JointPanel::Rest) >= metrics.horizontalAdvance(QStringLiteral("-85.9 °")),
             qPrintable(QString::number(panel.table()->columnWidth(JointPanel::Rest))));
    const Task* posture = nullptr;
    for (const Task& task : document.authoredStack().tasks)
        if (task.kind == TaskKind::Posture)
            posture = &task;
    QVERIFY(posture);
    QVERIFY(std::abs(degrees(posture->restPose[yaw]) - 30.0) < 0.05);
    QVERIFY2(document.undoStack()->undoText().contains(QStringLiteral("rest target")), qPrintable(document.undoStack()->undoText()));
    // the head task was carried along: the next drag of a hand keeps the head looking where the
    // user turned it (the body may turn a little under it; the head's orientation stays)
    const int head = model.findLink("head");
    const Eigen::Quaterniond looking(document.linkInWorld(head).linear());
    dragLink(document, "r_hand", Eigen::Vector3d(0.04, -0.03, 0.05));
    const double turned = degrees(Eigen::Quaterniond(document.linkInWorld(head).linear()).angularDistance(looking));
    QVERIFY2(turned < 0.5, qPrintable(QStringLiteral("the head turned %1°").arg(turned)));
    Window::settle();
    QCOMPARE(panel.table()->item(yaw, JointPanel::Rest)->text(), QStringLiteral("30.0 °"));
    // undo of the drag, then of the value: the rest target is back to the setup's
    document.undoStack()->undo();
    document.undoStack()->undo();
    QVERIFY(std::abs(document.restTarget(yaw)) < 1e-9);

    // the sample, whose head no task holds: the rest target alone keeps the typed value through
    // a drag of a hand (an unkeyed change there, as the clip has keys)
    Window sample;
    QVERIFY(sample.opened);
    Document& wave = sample.document();
    typeJointValue(*sample.window.jointPanel(), yaw, -25.0);
    QCOMPARE(wave.editScope(), EditScope::Unkeyed);
    dragLink(wave, "r_hand", Eigen::Vector3d(0.03, -0.02, 0.04));
    QVERIFY2(std::abs(degrees(wave.configuration()[yaw]) + 25.0) < 0.1, qPrintable(QString::number(degrees(wave.configuration()[yaw]))));
}

void TestEditorFirstHour::typedJointValueCanLockTheJoint()
{
    Window w(QString::fromStdString(test::robotPath("kid/kid.urdf")));
    QVERIFY(w.opened);
    Document& document = w.document();
    JointPanel& panel = *w.window.jointPanel();
    panel.valueMode()->setCurrentIndex(panel.valueMode()->findData(int(JointValueMode::Lock)));
    QCOMPARE(document.jointValueMode(), JointValueMode::Lock);
    const int elbow = document.model().findDof("r_elbow");
    const double restBefore = document.restTarget(elbow);
    typeJointValue(panel, elbow, -60.0);
    Window::settle();
    QVERIFY(document.solverOptions().locked.size() > std::size_t(elbow) && document.solverOptions().locked[elbow]);
    QVERIFY(static_cast<QCheckBox*>(panel.table()->cellWidget(elbow, JointPanel::Lock))->isChecked());
    QCOMPARE(document.restTarget(elbow), restBefore); // a lock, not a rest target
    // a drag of that hand moves the shoulder, never the locked elbow
    const double value = document.configuration()[elbow];
    QVERIFY(std::abs(degrees(value) + 60.0) < 0.05);
    dragLink(document, "r_hand", Eigen::Vector3d(0.03, 0.0, 0.04));
    QCOMPARE(document.configuration()[elbow], value);
    document.undoStack()->undo(); // the drag
    document.undoStack()->undo(); // the value and its lock
    QVERIFY(document.solverOptions().locked.size() <= std::size_t(elbow) || !document.solverOptions().locked[elbow]);
}

void TestEditorFirstHour::typedJointValueOnAKeyStaysOnThatKey()
{
    Window w(QString::fromStdString(test::robotPath("kid/kid.urdf")));
    QVERIFY(w.opened);
    Document& document = w.document();
    JointPanel& panel = *w.window.jointPanel();
    QVERIFY(!document.addClip("nod").empty());
    document.setCurrentTime(1.0);
    const std::string key = document.addKey(1.0);
    document.selectKeys({key});
    QCOMPARE(document.editScope(), EditScope::Key);
    const int pitch = document.model().findDof("head_pitch");
    const double authoredRest = document.restTarget(pitch);
    QVERIFY(std::isfinite(authoredRest));
    typeJointValue(panel, pitch, 20.0);
    // the key holds the new rest target; the rest pose of the project (what other keys and
    // clips fall back on) is what it was
    const Keyframe* keyed = document.currentClip()->findKeyframe(key);
    QVERIFY(keyed);
    bool found = false;
    for (const auto& [id, target] : keyed->targets)
        if (target.restPose.size() == document.model().dofCount()) {
            QVERIFY(std::abs(degrees(target.restPose[pitch]) - 20.0) < 0.05);
            found = true;
        }
    QVERIFY(found);
    for (const Task& task : document.authoredStack().tasks)
        if (task.kind == TaskKind::Posture)
            QCOMPARE(task.restPose[pitch], authoredRest);
    // back at the clip's start the head is at the rest pose's pitch, and at 1 s at the key's
    document.setCurrentTime(0.0);
    document.finishEvaluation();
    QVERIFY(std::abs(document.restTarget(pitch) - authoredRest) < 1e-9);
    document.setCurrentTime(1.0);
    document.finishEvaluation();
    QVERIFY(std::abs(degrees(document.restTarget(pitch)) - 20.0) < 0.05);
    QVERIFY(std::abs(degrees(document.configuration()[pitch]) - 20.0) < 0.5);
}

void TestEditorFirstHour::dragMovesTheNearerChainNotTheHead()
{
    // the sample with its left hand pinned: a drag of the right hand moves the right arm; the head,
    // far from it, stays put, and no joint off that arm is driven to a limit
    Window w;
    QVERIFY(w.opened);
    Document& document = w.document();
    const Model& model = document.model();
    document.pinLink(model.findLink("l_hand"), PinMode::Pose);
    const Eigen::VectorXd before = document.configuration();
    dragLink(document, "r_hand", Eigen::Vector3d(0.04, -0.04, 0.05));
    const Eigen::VectorXd after = document.configuration();
    for (const char* head : {"head_yaw", "head_pitch"}) {
        const int dof = model.findDof(head);
        QVERIFY2(std::abs(degrees(after[dof] - before[dof])) < 1.0,
                 qPrintable(QStringLiteral("%1 moved %2°").arg(head).arg(degrees(after[dof] - before[dof]))));
    }
    const Eigen::VectorXd lower = document.lowerLimits(), upper = document.upperLimits();
    for (int d = 0; d < model.dofCount(); ++d) {
        const std::string& joint = model.joints[model.dofJoints[d]].name;
        if (joint.rfind("r_", 0) == 0 && joint.find("shoulder") != std::string::npos)
            continue; // the dragged arm may stretch
        if (joint == "r_elbow")
            continue;
        const double margin = 1.0 * M_PI / 180.0;
        const bool atLimit = after[d] < lower[d] + margin || after[d] > upper[d] - margin;
        const bool wasAtLimit = before[d] < lower[d] + margin || before[d] > upper[d] - margin;
        QVERIFY2(!atLimit || wasAtLimit, qPrintable(QStringLiteral("%1 was driven to its limit (%2°)").arg(QString::fromStdString(joint)).arg(degrees(after[d]))));
    }
    // the hand followed, and the solver settled within the drag's frame budget
    QVERIFY(document.lastSolve());
    QVERIFY2(document.lastSolve()->status != SolveStatus::BudgetExhausted, std::string(toString(document.lastSolve()->status)).c_str());
    for (const TaskReport& report : document.lastSolve()->tasks)
        if (report.id == "r_hand")
            QVERIFY2(report.residual < 0.005, qPrintable(QString::number(report.residual)));
    // the balance level, still inside its region, says so rather than "rank 0 of 2", and no alarm
    Window::settle();
    TaskTree& tree = *w.window.taskPanel()->tree();
    QTreeWidgetItem* balance = nullptr;
    for (int i = 0; i < tree.topLevelItemCount(); ++i)
        if (tree.topLevelItem(i)->text(0).startsWith(QStringLiteral("Level 2")))
            balance = tree.topLevelItem(i);
    QVERIFY(balance);
    QVERIFY2(balance->text(0).contains(QStringLiteral("inside its region")), qPrintable(balance->text(0)));
    QCOMPARE(balance->foreground(0).color(), tree.palette().color(QPalette::Text));
}

void TestEditorFirstHour::pressOnTheHandDragsIt()
{
    // a press on the sample's right hand from the default camera, and a drag up and out, moves
    // the hand (one undo entry, named after it): the walk through the editor does the same
    Window w;
    QVERIFY(w.opened);
    Document& document = w.document();
    Viewport& viewport = *w.window.viewport();
    const Task* hand = document.stack().find("r_hand");
    QVERIFY(hand);
    const auto pixel = viewport.project(document.linkInWorld(hand->link) * hand->pointInLink);
    QVERIFY(pixel);
    const Eigen::Vector3d before = document.linkInWorld(hand->link) * hand->pointInLink;
    const QPoint from = pixel->toPoint();
    QTest::mousePress(&viewport, Qt::LeftButton, Qt::NoModifier, from);
    for (int step = 1; step <= 6; ++step)
        QTest::mouseMove(&viewport, from + QPoint(4 * step, -5 * step));
    QTest::mouseRelease(&viewport, Qt::LeftButton, Qt::NoModifier, from + QPoint(24, -30));
    QVERIFY2(document.undoStack()->undoText().contains(QStringLiteral("r_hand")), qPrintable(document.undoStack()->undoText()));
    const Eigen::Vector3d after = document.linkInWorld(hand->link) * hand->pointInLink;
    QVERIFY2((after - before).norm() > 0.01, qPrintable(QString::number((after - before).norm())));
}

void TestEditorFirstHour::frontViewLooksAtTheRobotsFront_data()
{
    QTest::addColumn<QString>("path"); // in ../shared/robots, or empty for the sample project
    QTest::addColumn<double>("azimuth"); // deg about world +z of the front view's camera
    QTest::newRow("the sample") << QString() << 0.0;
    QTest::newRow("wolfgang") << "wolfgang/wolfgang_description/urdf/robot.urdf" << 0.0;
    // iCub's URDF makes it face −x (its root's x axis points backward)
    QTest::newRow("icub") << "icub/example-robot-data/robots/icub_description/robots/icub.urdf" << 180.0;
}

void TestEditorFirstHour::frontViewLooksAtTheRobotsFront()
{
    // the front view (key 1) and the view a robot opens in are taken from where its feet make it
    // face, not from its URDF's axes: a robot facing −x is not first seen from behind
    QFETCH(QString, path);
    QFETCH(double, azimuth);
    if (!path.isEmpty())
        MARIONETTE_REQUIRE_SHARED_ROBOTS();
    Window w(path.isEmpty() ? MainWindow::sampleProject() : QString::fromStdString(test::sharedRobotPath(path)));
    QVERIFY(w.opened);
    Viewport& viewport = *w.window.viewport();
    const double opened = viewport.camera().azimuth;
    viewport.setViewPreset(QStringLiteral("front"));
    QCOMPARE(viewport.camera().azimuth, azimuth);
    // it opens seen from its front-left, as the sample does
    QCOMPARE(std::remainder(opened - azimuth, 360.0), render::cameraPreset("iso")->azimuth);
}

void TestEditorFirstHour::handDragOnARealRobotMovesItsArm_data()
{
    QTest::addColumn<QString>("path");
    QTest::addColumn<QString>("pressed"); // the link pressed: the right hand's, or its forearm's
    QTest::addColumn<QString>("arm");     // the dragged arm's joints (a pattern of their names)
    QTest::addColumn<QString>("legs");    // the legs' joints
    QTest::addColumn<QList<QVector3D>>("offsets"); // the drags, in the base frame (m)
    // back and up (the walk-through's drag on this robot), forward and up, out, down
    QTest::newRow("wolfgang") << "wolfgang/wolfgang_description/urdf/robot.urdf" << "r_lower_arm" << "^R(Shoulder|Elbow)" << "Hip|Knee|Ankle"
                              << QList<QVector3D>{{-0.047f, 0.004f, 0.045f}, {0.05f, 0.0f, 0.05f}, {0.0f, -0.04f, 0.0f}, {0.0f, 0.0f, -0.04f}};
    // forward and out: iCub's shoulder swings back 5° at most and its arm hangs nearly straight,
    // so a hand moved up, back or down takes the trunk along, as the task needs
    QTest::newRow("icub") << "icub/example-robot-data/robots/icub_description/robots/icub.urdf" << "r_hand" << "^r_(shoulder|elbow|wrist)"
                          << "hip|knee|ankle" << QList<QVector3D>{{0.04f, 0.0f, 0.0f}, {0.0f, -0.04f, 0.0f}};
}

void TestEditorFirstHour::handDragOnARealRobotMovesItsArm()
{
    // a humanoid fresh from its URDF (both hands and the head held where they are, the feet
    // pinned, the balance held): a drag of the right hand moves the right arm. The legs, the trunk,
    // the other arm and the head barely move, no joint is driven to a limit it did not rest on, and
    // every step of the drag settles within the drag's frame budget
    MARIONETTE_REQUIRE_SHARED_ROBOTS();
    QFETCH(QString, path);
    QFETCH(QString, pressed);
    QFETCH(QString, arm);
    QFETCH(QString, legs);
    QFETCH(QList<QVector3D>, offsets);
    auto opened = Document::open(QString::fromStdString(test::sharedRobotPath(path)));
    QVERIFY2(opened.ok(), opened.ok() ? "" : opened.error().message().c_str());
    Document& document = *opened.value();
    const Model& model = document.model();
    const Eigen::VectorXd lower = document.lowerLimits(), upper = document.upperLimits();
    const Eigen::VectorXd start = document.configuration();
    // it starts in the setup's ready pose
    QCOMPARE(start, document.authoredStack().find("rest")->restPose);
    const int link = model.findLink(pressed.toStdString());
    QVERIFY(link >= 0);
    const QRegularExpression armJoint(arm), legJoint(legs);
    for (const QVector3D& drag : offsets) {
        const Eigen::Vector3d offset(drag.x(), drag.y(), drag.z());
        const QString row = QString("drag by (%1, %2, %3) m").arg(offset.x()).arg(offset.y()).arg(offset.z());
        const std::string task = document.beginDrag(link, Eigen::Vector3d::Zero());
        QCOMPARE(task, std::string("right_hand"));
        const Eigen::Vector3d from = document.stack().find(task)->targetPosition;
        double worstLeg = 0.0, worstOther = 0.0;
        QString worstLegJoint, worstOtherJoint;
        for (int step = 1; step <= 10; ++step) {
            document.dragTo(from + offset * (step / 10.0));
            QVERIFY(document.lastSolve());
            QVERIFY2(document.lastSolve()->status != SolveStatus::BudgetExhausted, qPrintable(row + QString(", step %1").arg(step)));
            const Eigen::VectorXd q = document.configuration();
            for (int d = 0; d < model.dofCount(); ++d) {
                const QString joint = QString::fromStdString(model.joints[model.dofJoints[d]].name);
                if (armJoint.match(joint).hasMatch())
                    continue; // the dragged arm
                const double moved = std::abs(degrees(q[d] - start[d]));
                const bool leg = legJoint.match(joint).hasMatch();
                if (moved > (leg ? worstLeg : worstOther)) {
                    (leg ? worstLeg : worstOther) = moved;
                    (leg ? worstLegJoint : worstOtherJoint) = joint;
                }
                // no joint is driven to a limit it did not rest on (Wolfgang's knees rest on theirs)
                const double margin = 1.0 * M_PI / 180.0;
                const bool atLimit = q[d] < lower[d] + margin || q[d] > upper[d] - margin;
                const bool wasAtLimit = start[d] < lower[d] + margin || start[d] > upper[d] - margin;
                QVERIFY2(!atLimit || wasAtLimit, qPrintable(row + QString(": %1 driven to its limit (%2°)").arg(joint).arg(degrees(q[d]))));
            }
        }
        document.commitDrag();
        // the hand is where it was dragged to (the drags are within the arm's reach)
        for (const TaskReport& report : document.lastSolve()->tasks)
            if (report.id == "right_hand")
                QVERIFY2(report.residual < 1e-3, qPrintable(row + QString(": the hand is %1 m off").arg(report.residual)));
        // measured on Wolfgang: the legs 1.0–3.3°, the left arm and the head 1.8–6.8° (the left hand
        // and the head are held while the trunk turns a little); on iCub the legs 2.1–3.1°, the
        // rest 5–6°. Before the ready pose, Wolfgang's hips folded to 99°
        qInfo("%s: the legs moved at most %.1f° (%s), the trunk, the left arm and the head %.1f° (%s)", qPrintable(row), worstLeg,
              qPrintable(worstLegJoint), worstOther, qPrintable(worstOtherJoint));
        QVERIFY2(worstLeg < 5.0, qPrintable(row + QString(": %1 moved %2°").arg(worstLegJoint).arg(worstLeg)));
        QVERIFY2(worstOther < 10.0, qPrintable(row + QString(": %1 moved %2°").arg(worstOtherJoint).arg(worstOther)));
        document.undoStack()->undo();
        QVERIFY((document.configuration() - start).norm() < 1e-12);
    }
}

void TestEditorFirstHour::forearmDragCarriesTheHand()
{
    // iCub fresh from its URDF: its forearm has no task (the hand beyond the wrist holds the
    // hand's), so a drag of it adds a temporary one. The hand's task follows the forearm instead
    // of holding the hand where it was: held, it fought the drag at the same level, and after a
    // drag of 10 cm forward and up the hand was 2.7 cm off its task and the forearm short of
    // where it was dragged
    MARIONETTE_REQUIRE_SHARED_ROBOTS();
    auto opened = Document::open(QString::fromStdString(test::sharedRobotPath("icub/example-robot-data/robots/icub_description/robots/icub.urdf")));
    QVERIFY2(opened.ok(), opened.ok() ? "" : opened.error().message().c_str());
    Document& document = *opened.value();
    const Model& model = document.model();
    const Eigen::VectorXd start = document.configuration();
    const int forearm = model.findLink("r_forearm");
    QVERIFY(forearm >= 0);
    const std::string task = document.beginDrag(forearm, Eigen::Vector3d::Zero());
    QVERIFY2(task.rfind("drag_", 0) == 0, task.c_str()); // a temporary task
    const Eigen::Vector3d from = document.stack().find(task)->targetPosition;
    for (int step = 1; step <= 10; ++step)
        document.dragTo(from + Eigen::Vector3d(0.08, 0.0, 0.06) * (step / 10.0)); // forward and up (m, base frame)
    document.commitDrag();
    double hips = 0.0;
    for (int d = 0; d < model.dofCount(); ++d)
        if (model.joints[model.dofJoints[d]].name.find("hip") != std::string::npos)
            hips = std::max(hips, std::abs(degrees(document.configuration()[d] - start[d])));
    qInfo("the hips moved at most %.1f°", hips);
    QVERIFY2(hips < 5.0, qPrintable(QString::number(hips)));
    // the hand's task is on again after the drag, holding the hand where the drag left it
    const Task* hand = document.stack().find("right_hand");
    QVERIFY(hand && hand->enabled);
    for (const TaskReport& report : document.lastSolve()->tasks)
        if (report.id == "right_hand")
            QVERIFY2(report.residual < 1e-4, qPrintable(QString::number(report.residual)));
    // and undo gives the hand its task's old target back
    document.undoStack()->undo();
    QVERIFY((document.configuration() - start).cwiseAbs().maxCoeff() < 1e-9);
}

QTEST_MAIN(TestEditorFirstHour)
#include "test_editor_first_hour.moc"
