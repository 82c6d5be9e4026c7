// The editor's animation side, headless (QT_QPA_PLATFORM=offscreen) with real widgets: keys on
// the timeline, interpolation in task and joint space, the curve view, dragging keys, the export
// dialog against `marionette-cli bake`, feasibility on the timeline, autosave and recovery.

#include "clirunner.hpp"
#include "editorwindow.hpp"
#include "testsupport.hpp"

#include <marionette/editor/analysis.hpp>
#include <marionette/editor/autosave.hpp>
#include <marionette/editor/curves.hpp>
#include <marionette/editor/document.hpp>
#include <marionette/editor/exportdialog.hpp>
#include <marionette/editor/mainwindow.hpp>
#include <marionette/editor/panels.hpp>
#include <marionette/editor/timeline.hpp>
#include <marionette/editor/viewport.hpp>
#include <marionette/kinematics.hpp>

#include <QAction>
#include <QCheckBox>
#include <QDockWidget>
#include <QListWidget>
#include <QProgressBar>
#include <QComboBox>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QMenu>
#include <QSettings>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QToolButton>
#include <QUndoStack>
#include <QtTest>

using namespace marionette;
using namespace marionette::editor;

class TestTimeline : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void cleanup();
    void taskSpaceSegmentInterpolatesTargets();
    void interpolationChangesTheCurve();
    void draggingAKeyMovesItAndUndoRestoresIt();
    void autoKeyAddsAKeyWhereTheUserPoses();
    void exportMatchesTheCommandLine();
    void feasibilityIsPaintedAndFixed();
    void selfCollisionsArePaintedAsTheCommandLineFindsThem();
    void recoveryFileIsRestoredByTheNextWindow();
    void playbackLoopsAndPingPongs();
};

namespace {

// A shown main window with a project open and its meshes loaded.
struct Window {
    MainWindow window;
    explicit Window(const QString& path = MainWindow::sampleProject())
    {
        window.resize(1280, 860);
        opened = test::showAndOpen(window, path);
    }
    bool opened = false;
    Document& document() { return *window.document(); }
    TimelineView& timeline() { return *window.timelinePanel()->view(); }
};

Eigen::Vector3d worldOf(Document& document, const char* link)
{
    return document.linkInWorld(document.model().findLink(link)).translation();
}

// The world position of a task's target, now.
Eigen::Vector3d targetInWorld(Document& document, const std::string& taskId)
{
    const Task* task = document.stack().find(taskId);
    return document.linkInWorld(task->base) * task->targetPosition;
}

// A new clip of `duration` s whose first key holds the current pose.
std::string newClip(Document& document, double duration)
{
    const std::string id = document.addClip("test");
    document.setClipTiming(id, duration, 30.0, 1.0, false);
    return id;
}

const Keyframe* keyAt(const Clip& clip, double time)
{
    for (const Keyframe& key : clip.keyframes)
        if (std::abs(key.time - time) < 1e-9)
            return &key;
    return nullptr;
}

QByteArray readAll(const QString& path)
{
    QFile file(path);
    return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
}

} // namespace

void TestTimeline::initTestCase()
{
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("MarionetteTests"));
    QCoreApplication::setApplicationName(QStringLiteral("test_timeline"));
    QSettings().clear();
    QDir(AutoSave::recoveryFolder()).removeRecursively();
}

void TestTimeline::cleanup()
{
    QSettings().remove(QStringLiteral("recovery"));
}

void TestTimeline::taskSpaceSegmentInterpolatesTargets()
{
    Window w;
    QVERIFY(w.opened);
    Document& document = w.document();
    // the wave's first two hand targets (seen from the torso, where the hand task is based)
    const Clip wave = *document.currentClip();
    const Eigen::Vector3d hand0 = wave.keyframes[0].targets.at("r_hand").position;
    const Eigen::Vector3d hand1 = wave.keyframes[1].targets.at("r_hand").position;
    QVERIFY((hand1 - hand0).norm() > 0.02);
    newClip(document, 1.0);
    const Eigen::Vector3d lSole = worldOf(document, "l_sole"), rSole = worldOf(document, "r_sole");
    const auto handInBase = [&] {
        const Task& hand = *document.stack().find("r_hand"); // edits replace the stack: look it up each time
        return relativeTransform(document.model(), document.kinematics(), hand.base, hand.link) * hand.pointInLink;
    };
    QVERIFY2((handInBase() - hand0).norm() < 1e-6, "the new clip's first key is not the wave's first pose");

    // at 1 s, with auto-key on, the right hand is moved to the wave's second target
    w.window.findChild<QCheckBox*>(QStringLiteral("autoKey"))->setChecked(true);
    document.setCurrentTime(1.0);
    document.moveTarget("r_hand", hand1);
    QCOMPARE(int(document.currentClip()->keyframes.size()), 2);
    w.window.findChild<QCheckBox*>(QStringLiteral("autoKey"))->setChecked(false);
    QVERIFY2((handInBase() - hand1).norm() < 1e-6, qPrintable(QString("the hand is %1 m from its key's target").arg((handInBase() - hand1).norm())));

    // the first segment in task space and linear, chosen from the timeline's context menu
    const std::string first = document.currentClip()->keyframes.front().id;
    std::unique_ptr<QMenu> menu(w.timeline().contextMenuAt(w.timeline().keyPosition(first).toPoint()));
    QAction* task = test::findAction(menu->actions(), QStringLiteral("Task Space"));
    QAction* linear = test::findAction(menu->actions(), QStringLiteral("Linear"));
    QVERIFY(task && linear);
    task->trigger();
    linear->trigger();
    QVERIFY(document.currentClip()->keyframes.front().space == InterpolationSpace::Task);
    QVERIFY(document.currentClip()->keyframes.front().interpolation == Interpolation::Linear);

    // scrub to 0.5 s with the mouse on the ruler
    QTest::mouseClick(&w.timeline(), Qt::LeftButton, Qt::NoModifier, QPoint(int(std::lround(w.timeline().xOfTime(0.5))), 8));
    QVERIFY(std::abs(document.currentTime() - 0.5) < 1.0 / 30.0 + 1e-9);
    document.setCurrentTime(0.5); // exactly half way
    const Eigen::Vector3d middle = 0.5 * (hand0 + hand1);
    QVERIFY2((document.stack().find("r_hand")->targetPosition - middle).norm() < 1e-12, "the target is not interpolated half way");
    QVERIFY2((handInBase() - middle).norm() < 1e-4, qPrintable(QString("the hand is %1 m from the interpolated target").arg((handInBase() - middle).norm())));
    QVERIFY((worldOf(document, "l_sole") - lSole).norm() < 1e-6);
    QVERIFY((worldOf(document, "r_sole") - rSole).norm() < 1e-6);
    const Eigen::VectorXd taskSpacePose = document.configuration();

    // in joint space the pose at 0.5 s is the average of the keys' joint values instead
    document.setKeySpace({first}, InterpolationSpace::Joint);
    document.setCurrentTime(0.5);
    const Clip& clip = *document.currentClip();
    const Eigen::VectorXd expected = 0.5 * (clip.keyframes[0].q + clip.keyframes[1].q);
    QVERIFY((document.configuration() - expected).norm() < 1e-12);
    QVERIFY2((document.configuration() - taskSpacePose).norm() > 1e-4, "joint and task space gave the same pose");
    // a straight line in joint space is no straight line for the hand
    QVERIFY((handInBase() - middle).norm() > 1e-4);
}

void TestTimeline::interpolationChangesTheCurve()
{
    Window w;
    QVERIFY(w.opened);
    Document& document = w.document();
    const std::string clip = newClip(document, 2.0);
    const int dof = document.model().findDof("r_elbow");
    QVERIFY(dof >= 0);
    const double q0 = document.configuration()[dof];
    const double q1 = -1.2, q2 = -1.5; // rad, inside the elbow's −2.6 … 0
    // keys at 1 s and 2 s with the elbow set in the joint panel's way (forward kinematics)
    for (const auto& [time, value] : {std::pair{1.0, q1}, std::pair{2.0, q2}}) {
        document.setCurrentTime(time);
        document.addKey(time);
        document.setJointValue(dof, value);
    }
    const std::vector<Keyframe> keys = document.currentClip()->keyframes; // a copy: edits replace the clips
    QCOMPARE(int(keys.size()), 3);
    QVERIFY(std::abs(keys[1].q[dof] - q1) < 1e-12 && std::abs(keys[2].q[dof] - q2) < 1e-12);
    std::vector<std::string> all;
    for (const Keyframe& key : keys)
        all.push_back(key.id);
    document.setKeyInterpolation(all, Interpolation::Linear);
    document.setKeySpace(all, InterpolationSpace::Joint);

    // the curve of the elbow, chosen in the curve panel's list
    CurvePanel& panel = *w.window.curvePanel();
    for (int row = 0; row < panel.jointList()->count(); ++row)
        panel.jointList()->item(row)->setCheckState(row == dof ? Qt::Checked : Qt::Unchecked);
    CurveView& curves = *panel.view();
    QCOMPARE(curves.joints(), std::vector<int>{dof});
    const auto linear = curves.valueAt(dof, 0.5);
    QVERIFY(linear);
    QVERIFY(std::abs(*linear - 0.5 * (q0 + q1)) < 1e-12);

    // smooth from the properties dock: a Catmull-Rom tangent at the middle key, rest at the start
    document.selectKeys({keys[0].id, keys[1].id});
    QComboBox* interpolation = w.window.propertiesPanel()->keyInterpolation();
    QVERIFY(interpolation->isEnabled());
    const int smooth = interpolation->findData(int(Interpolation::Smooth));
    interpolation->setCurrentIndex(smooth);
    emit interpolation->activated(smooth);
    QVERIFY(document.currentClip()->keyframes[0].interpolation == Interpolation::Smooth);
    const double tangent = (q2 - q0) / 2.0; // rad/s at the middle key
    const double hermite = 0.5 * q0 + 0.5 * q1 - 0.125 * 1.0 * tangent;
    const auto smoothed = curves.valueAt(dof, 0.5);
    QVERIFY(smoothed);
    QVERIFY2(std::abs(*smoothed - hermite) < 1e-12, qPrintable(QString("mid-segment %1 rad, expected %2 rad").arg(*smoothed).arg(hermite)));
    QVERIFY(std::abs(*smoothed - *linear) > 1e-3);

    // and the view draws it there
    w.window.findChild<QDockWidget*>(QStringLiteral("CurvesDock"))->show();
    curves.resize(600, 240);
    const QImage image = curves.grab().toImage();
    const QPoint at(int(std::lround(curves.xOfTime(0.5) * image.devicePixelRatio())), int(std::lround(curves.yOfValue(dof, *smoothed) * image.devicePixelRatio())));
    bool drawn = false;
    const QColor background = curves.palette().color(QPalette::Base);
    for (int dy = -2; dy <= 2; ++dy)
        drawn = drawn || image.pixelColor(at + QPoint(0, dy)) != background;
    QVERIFY2(drawn, "no curve where the smooth value lies");
    QCOMPARE(curves.jointAt(QPointF(curves.xOfTime(0.5), curves.yOfValue(dof, *smoothed))), dof);
    (void)clip;
}

void TestTimeline::draggingAKeyMovesItAndUndoRestoresIt()
{
    Window w;
    QVERIFY(w.opened);
    Document& document = w.document();
    TimelineView& view = w.timeline();
    const Clip clip = *document.currentClip(); // a copy: edits replace the clips
    QVERIFY(clip.keyframes.size() >= 3);
    const std::string id = clip.keyframes[1].id;
    const double before = clip.keyframes[1].time;
    const int entries = document.undoStack()->count();

    // drag the marker 40 px to the right in small steps
    const QPoint from = view.keyPosition(id).toPoint();
    const QPoint to = from + QPoint(40, 0);
    QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, from);
    for (int i = 1; i <= 8; ++i) {
        const QPoint at = from + (to - from) * i / 8;
        QMouseEvent move(QEvent::MouseMove, QPointF(at), view.mapToGlobal(QPointF(at)), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(&view, &move);
    }
    QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, to);

    const Keyframe* moved = document.currentClip()->findKeyframe(id);
    QVERIFY(moved);
    const double movedTime = moved->time; // undo and redo replace the clips
    const double expected = view.snap(before + (view.timeOfX(to.x()) - view.timeOfX(from.x())));
    QVERIFY2(std::abs(moved->time - expected) < 1.0 / clip.frameRate + 1e-9, qPrintable(QString("key at %1 s, expected about %2 s").arg(moved->time).arg(expected)));
    QVERIFY(moved->time > before + 0.05);
    // on the frame grid
    QVERIFY(std::abs(moved->time * clip.frameRate - std::round(moved->time * clip.frameRate)) < 1e-6 ||
            std::abs(moved->time - before) - std::round((moved->time - before) * clip.frameRate) / clip.frameRate < 1e-9);
    QCOMPARE(document.undoStack()->count(), entries + 1); // one drag, one entry

    document.undoStack()->undo();
    QCOMPARE(document.currentClip()->findKeyframe(id)->time, before);
    document.undoStack()->redo();
    QVERIFY(std::abs(document.currentClip()->findKeyframe(id)->time - movedTime) < 1e-12);

    // Delete with the focus on the timeline removes the selected key, not the selected task
    const int keys = int(document.currentClip()->keyframes.size());
    const int tasks = int(document.stack().tasks.size());
    document.selectTask(document.stack().tasks.back().id);
    document.selectKeys({id});
    view.setFocus();
    QTest::keyClick(&view, Qt::Key_Delete);
    QCOMPARE(int(document.currentClip()->keyframes.size()), keys - 1);
    QCOMPARE(int(document.stack().tasks.size()), tasks);
    QVERIFY(!document.currentClip()->findKeyframe(id));
}

void TestTimeline::autoKeyAddsAKeyWhereTheUserPoses()
{
    Window w;
    QVERIFY(w.opened);
    Document& document = w.document();
    const Clip clip = *document.currentClip();
    const int keys = int(clip.keyframes.size());
    const double between = w.timeline().snap(0.5 * (clip.keyframes[0].time + clip.keyframes[1].time));
    document.setCurrentTime(between);
    const Eigen::Vector3d target = targetInWorld(document, "r_hand") + Eigen::Vector3d(0.0, 0.0, 0.03);
    const Eigen::Isometry3d base = document.linkInWorld(document.stack().find("r_hand")->base);

    // auto-key off and no key selected: the pose changes, the keys do not
    document.selectKeys({});
    document.moveTarget("r_hand", base.inverse() * target);
    QCOMPARE(int(document.currentClip()->keyframes.size()), keys);

    // auto-key on: a key appears at the current time with the hand's new target
    w.window.findChild<QCheckBox*>(QStringLiteral("autoKey"))->setChecked(true);
    document.moveTarget("r_hand", base.inverse() * (target + Eigen::Vector3d(0.0, 0.0, 0.01)));
    QCOMPARE(int(document.currentClip()->keyframes.size()), keys + 1);
    const Keyframe* added = keyAt(*document.currentClip(), between);
    QVERIFY(added);
    QVERIFY((base * added->targets.at("r_hand").position - (target + Eigen::Vector3d(0.0, 0.0, 0.01))).norm() < 1e-12);
    QVERIFY((added->q - document.configuration()).norm() < 1e-12);

    // auto-key off with that key selected: posing edits it
    w.window.findChild<QCheckBox*>(QStringLiteral("autoKey"))->setChecked(false);
    document.selectKeys({added->id});
    document.moveTarget("r_hand", base.inverse() * target);
    QVERIFY((base * keyAt(*document.currentClip(), between)->targets.at("r_hand").position - target).norm() < 1e-12);
    // onion skin: ghosts at the keys around the current time; the selected link's path over the clip
    w.window.setOnionSkin(MainWindow::OnionSkin::Keys);
    QCOMPARE(int(w.window.viewport()->ghosts().size()), 2);
    document.setCurrentTime(0.0);
    QCOMPARE(int(w.window.viewport()->ghosts().size()), 1); // only a key after the first
    QVERIFY((w.window.viewport()->ghosts().front().q - document.configuration()).norm() > 1e-6);
    w.window.setOnionSkin(MainWindow::OnionSkin::Frames, 2);
    document.setCurrentTime(between);
    QCOMPARE(int(w.window.viewport()->ghosts().size()), 4);
    document.selectLink(document.model().findLink("r_hand"));
    w.window.setShowPaths(true);
    QCOMPARE(int(w.window.viewport()->paths().size()), 1);
    QVERIFY(w.window.viewport()->paths().front().points.size() > 10);
    w.window.setOnionSkin(MainWindow::OnionSkin::Off);
    w.window.setShowPaths(false);
    QVERIFY(w.window.viewport()->ghosts().empty() && w.window.viewport()->paths().empty());
    document.setCurrentTime(between);

    // and undo gives the key back its previous target
    document.undoStack()->undo();
    QVERIFY((base * keyAt(*document.currentClip(), between)->targets.at("r_hand").position - (target + Eigen::Vector3d(0.0, 0.0, 0.01))).norm() < 1e-12);
}

void TestTimeline::exportMatchesTheCommandLine()
{
    QTemporaryDir folder;
    QVERIFY(folder.isValid());
    QDir(folder.path()).mkpath(QStringLiteral("dialog"));
    QDir(folder.path()).mkpath(QStringLiteral("cli"));
    Window w;
    QVERIFY(w.opened);
    Document& document = w.document();
    const QString project = folder.filePath(QStringLiteral("wave.marionette"));
    QVERIFY(w.window.saveAs(project));

    for (const auto& [extension, range] : {std::pair{QStringLiteral(".csv"), false}, std::pair{QStringLiteral(".yaml"), true}}) {
        const QString name = QStringLiteral("wave") + extension;
        ExportDialog dialog(document, &w.window);
        dialog.setFormat(extension);
        dialog.setOutputPath(folder.filePath(QStringLiteral("dialog/") + name));
        dialog.setRate(50.0);
        if (range)
            dialog.setRange(std::pair{1.0, 2.5});
        QVERIFY(dialog.startExport());
        QVERIFY(dialog.waitForFinished());
        QVERIFY2(dialog.succeeded(), qPrintable(dialog.summary()));
        QVERIFY(dialog.summary().contains(QStringLiteral("frames")));
        QCOMPARE(dialog.progressBar()->value(), dialog.progressBar()->maximum());

        QStringList arguments{QStringLiteral("bake"), project, QStringLiteral("--rate"), QStringLiteral("50"), QStringLiteral("-o"),
                              folder.filePath(QStringLiteral("cli/") + name)};
        if (range)
            arguments << QStringLiteral("--from") << QStringLiteral("1") << QStringLiteral("--to") << QStringLiteral("2.5");
        const test::CliRun run = test::runCli(arguments);
        QVERIFY2(run.exitCode == 0, run.err.constData());
        const QByteArray dialogBytes = readAll(folder.filePath(QStringLiteral("dialog/") + name));
        QVERIFY(!dialogBytes.isEmpty());
        QCOMPARE(dialogBytes, readAll(folder.filePath(QStringLiteral("cli/") + name)));
        if (extension == QStringLiteral(".csv")) {
            const QString sidecar = QStringLiteral("wave.meta.json");
            QCOMPARE(readAll(folder.filePath(QStringLiteral("dialog/") + sidecar)), readAll(folder.filePath(QStringLiteral("cli/") + sidecar)));
            QCOMPARE(dialogBytes.count('\n'), 1 + int(std::floor(document.currentClip()->playbackDuration() * 50.0 + 1e-9)) + 1);
        } else {
            // 1 s to 2.5 s at 50 Hz: 76 points
            QCOMPARE(int(dialogBytes.count("time_from_start")), 76);
        }
    }

    // cancelling stops the bake and writes nothing
    ExportDialog dialog(document, &w.window);
    dialog.setOutputPath(folder.filePath(QStringLiteral("dialog/cancelled.csv")));
    dialog.setRate(2000.0);
    QVERIFY(dialog.startExport());
    dialog.cancelExport();
    QVERIFY(dialog.waitForFinished());
    QVERIFY(!dialog.succeeded());
    QVERIFY(!QFile::exists(folder.filePath(QStringLiteral("dialog/cancelled.csv"))));
}

void TestTimeline::feasibilityIsPaintedAndFixed()
{
    Window w(QStringLiteral(MARIONETTE_SOURCE_DIR "/resources/projects/kid_kick.marionette"));
    QVERIFY(w.opened);
    Document& document = w.document();
    ClipAnalysis& analysis = *w.window.analysis();
    // the kick played four times faster than it was made: too fast for the joints
    const Clip clip = *document.currentClip();
    document.setClipTiming(clip.id, clip.duration, clip.frameRate, 4.0 * clip.speed, clip.loop);
    QVERIFY(analysis.waitForCurrent());
    const auto result = analysis.latest();
    QVERIFY(result->error.empty());
    QVERIFY2(!result->report.feasible(), "the kick should be too fast for its limits");
    QVERIFY(result->report.onlyTiming());
    auto* verdict = w.window.findChild<QLabel*>(QStringLiteral("feasibilityVerdict"));
    QVERIFY(verdict->text().contains(QStringLiteral("violation")));
    QVERIFY(!verdict->toolTip().isEmpty());
    QVERIFY(w.window.timelinePanel()->fixTimingAction()->isVisible());

    // the band under the keys is red inside a violated interval
    TimelineView& view = w.timeline();
    const Violation& v = result->report.violations.front();
    const double middle = 0.5 * (v.startTime + v.endTime) * result->baked.speed;
    const QImage image = view.grab().toImage();
    const QColor band = image.pixelColor(int(std::lround(view.xOfTime(middle))), view.keyTrackY() + 19);
    QVERIFY2(band.red() > 150 && band.green() < 120, qPrintable(QString("band colour %1").arg(band.name())));

    const double speed = document.currentClip()->speed;
    w.window.timelinePanel()->fixTiming();
    QVERIFY(document.currentClip()->speed < speed);
    QVERIFY(analysis.waitForCurrent());
    QVERIFY2(analysis.latest()->report.feasible(), "still infeasible after the fix");
    QVERIFY(verdict->text().contains(QStringLiteral("feasible")));
    document.undoStack()->undo();
    QCOMPARE(document.currentClip()->speed, speed);
}

void TestTimeline::selfCollisionsArePaintedAsTheCommandLineFindsThem()
{
    // a clip that passes the right arm through the torso: the timeline's check finds the same
    // self-collisions as marionette-cli check (pair and frames), says so and paints them
    const QString path = QString::fromStdString(test::testDataPath("projects/kid_arm_through_torso.marionette"));
    Window w(path);
    QVERIFY(w.opened);
    ClipAnalysis& analysis = *w.window.analysis();
    QVERIFY(analysis.waitForCurrent());
    const auto result = analysis.latest();
    QVERIFY2(result->error.empty(), result->error.c_str());
    QVERIFY(result->report.collisionChecked);
    QStringList editor;
    const Violation* deepest = nullptr;
    for (const Violation& v : result->report.violations)
        if (v.kind == ViolationKind::SelfCollision) {
            editor << QString("%1 %2-%3").arg(QString::fromStdString(v.subject)).arg(v.firstFrame).arg(v.lastFrame);
            if (!deepest || v.worstValue < deepest->worstValue)
                deepest = &v;
        }
    QVERIFY2(deepest, "the check found no self-collision");
    const test::CliRun run = test::runCli({"check", path, "--json"});
    QCOMPARE(run.exitCode, 1);
    QStringList cli;
    const QJsonObject report = QJsonDocument::fromJson(run.out).object();
    const QJsonArray clips = report.contains("clips") ? report["clips"].toArray() : QJsonArray{report};
    for (const QJsonValue violation : clips.first().toObject()["violations"].toArray())
        if (violation["kind"].toString() == "self_collision")
            cli << QString("%1 %2-%3").arg(violation["subject"].toString()).arg(violation["first_frame"].toInt()).arg(violation["last_frame"].toInt());
    editor.sort();
    cli.sort();
    QCOMPARE(editor, cli);
    // the verdict names it, and the band under the keys is red in the middle of the interval
    auto* verdict = w.window.findChild<QLabel*>(QStringLiteral("feasibilityVerdict"));
    QVERIFY(verdict->text().contains(QStringLiteral("violation")));
    QVERIFY2(verdict->toolTip().contains(QStringLiteral("collide")), qPrintable(verdict->toolTip()));
    TimelineView& view = w.timeline();
    const double middle = 0.5 * (deepest->startTime + deepest->endTime) * result->baked.speed;
    const QColor band = view.grab().toImage().pixelColor(int(std::lround(view.xOfTime(middle))), view.keyTrackY() + 19);
    QVERIFY2(band.red() > 150 && band.green() < 120, qPrintable(QString("band colour %1").arg(band.name())));
}

void TestTimeline::recoveryFileIsRestoredByTheNextWindow()
{
    QTemporaryDir folder;
    QVERIFY(folder.isValid());
    const QString project = folder.filePath(QStringLiteral("work.marionette"));
    QByteArray saved;
    Eigen::VectorXd edited;
    Eigen::Vector3d editedTarget;
    QString recovery;
    {
        auto* first = new Window;
        QVERIFY(first->opened);
        QVERIFY(first->window.saveAs(project));
        saved = readAll(project);
        Document& document = first->document();
        // keyed (auto-key), so that the change is the project's and not an unkeyed one
        first->window.findChild<QCheckBox*>(QStringLiteral("autoKey"))->setChecked(true);
        const Task* hand = document.stack().find("r_hand");
        const Eigen::Vector3d moved = hand->targetPosition + Eigen::Vector3d(0.0, -0.03, 0.02);
        document.moveTarget("r_hand", moved);
        edited = document.configuration();
        editedTarget = document.stack().find("r_hand")->targetPosition;
        QVERIFY(!first->window.autoSave()->writeNow());
        recovery = first->window.autoSave()->recoveryPath();
        QVERIFY(QFile::exists(recovery));
        QCOMPARE(QFileInfo(recovery).absolutePath(), QFileInfo(project).absolutePath()); // beside the project
        QCOMPARE(readAll(project), saved); // the project itself is untouched
        // the window goes away without closing: as if the program had crashed
        first->window.hide();
        delete first;
    }
    QVERIFY(QFile::exists(recovery));
    QVERIFY(AutoSave::pendingRecoveries().contains(recovery));
    QCOMPARE(AutoSave::originalOf(recovery), QFileInfo(project).absoluteFilePath());

    Window second(QString{});
    QString question;
    const QPointer<QTimer> answer = test::answerNextDialog({QStringLiteral("Recover")}, &question);
    QVERIFY(second.window.offerRecovery());
    QVERIFY(question.contains(QStringLiteral("work.marionette")));
    Document& document = second.document();
    QCOMPARE(document.filePath(), QFileInfo(project).absoluteFilePath());
    QVERIFY(document.isModified());
    QVERIFY((document.configuration() - edited).norm() < 1e-12);
    QVERIFY((document.stack().find("r_hand")->targetPosition - editedTarget).norm() < 1e-12);
    QCOMPARE(readAll(project), saved);

    // saving makes the changes the project's and removes the recovery copy
    QVERIFY(second.window.save());
    QVERIFY(!QFile::exists(recovery));
    QVERIFY(AutoSave::pendingRecoveries().isEmpty());
}

void TestTimeline::playbackLoopsAndPingPongs()
{
    Window w;
    QVERIFY(w.opened);
    Document& document = w.document();
    Playback& playback = *w.window.timelinePanel()->playback();
    const double duration = document.currentClip()->duration;
    playback.setMode(Playback::Mode::Loop);
    playback.setSpeed(1.0);
    document.setCurrentTime(0.0);
    playback.play();
    QVERIFY(playback.isPlaying());
    playback.advance(duration + 0.5); // past the end: around to 0.5 s
    QVERIFY2(std::abs(document.currentTime() - 0.5) < 1.0 / 30 + 1e-9, qPrintable(QString::number(document.currentTime())));
    playback.setMode(Playback::Mode::PingPong);
    playback.advance(duration - 0.5 + 0.25); // to the end and 0.25 s back
    QVERIFY2(std::abs(document.currentTime() - (duration - 0.25)) < 1.0 / 30 + 1e-9, qPrintable(QString::number(document.currentTime())));
    playback.advance(0.1);
    QVERIFY(document.currentTime() < duration - 0.25); // still going backwards
    playback.setRange(std::pair{1.0, 2.0});
    playback.setMode(Playback::Mode::Once);
    playback.stop();
    QCOMPARE(document.currentTime(), 1.0);
    playback.play();
    playback.setSpeed(0.5);
    playback.advance(4.0); // 2 s of clip time at half speed: stops at the range's end
    QCOMPARE(document.currentTime(), 2.0);
    QVERIFY(!playback.isPlaying());
}

QTEST_MAIN(TestTimeline)
#include "test_timeline.moc"
