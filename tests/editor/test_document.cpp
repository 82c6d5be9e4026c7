// The editor's document core, headless (QT_QPA_PLATFORM=offscreen) with real widgets: what the
// animator authored stays apart from what the engine evaluated, the preview is the bake, the pose
// tool's click and drag, undo that refreshes what the panels show, samples as templates and the
// lock that tells a live second window from a crashed one.

#include "editorwindow.hpp"
#include "documenthelpers.hpp"
#include "testsupport.hpp"

#include <marionette/avoidance.hpp>
#include <marionette/bake.hpp>
#include <marionette/collision.hpp>
#include <marionette/render/meshpoints.hpp>
#include <marionette/editor/autosave.hpp>
#include <marionette/editor/document.hpp>
#include <marionette/editor/exportdialog.hpp>
#include <marionette/editor/mainwindow.hpp>
#include <marionette/editor/panels.hpp>
#include <marionette/editor/posetool.hpp>
#include <marionette/editor/viewport.hpp>
#include <marionette/kinematics.hpp>
#include <marionette/project.hpp>

#include <QDir>
#include <QFile>
#include <QLineEdit>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTreeWidgetItem>
#include <QUndoStack>
#include <marionette/editor/samples.hpp>

#include <QtTest>

#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>

using namespace marionette;
using namespace marionette::editor;

class TestDocument : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void proposedFolderExists();
    void unkeyedEditChangesNoClip();
    void scrubbingLeavesTheProjectUnmodified();
    void previewEqualsBake_data();
    void previewEqualsBake();
    void clickAddsNoTask();
    void dragLeavesNoStiffLink();
    void dragUpdateCopiesNoProject();
    void hotEditsCopyNoProject_data();
    void poseToolStatesWithoutAWidget();
    void avoidanceRowTogglesAndShowsTheClosestPair();
    void hotEditsCopyNoProject();
    void ringOnPositionTaskIsOneLabelledStep();
    void undoRefreshesResidualsAndSolver();
    void sampleOpensAsUntitledCopy();
    void secondWindowIsNotACrash();
};

namespace {

// A shown main window with a file open and its meshes loaded.
struct Window {
    MainWindow window;
    bool opened = false;
    explicit Window(const QString& path)
    {
        window.resize(1200, 800);
        opened = test::showAndOpen(window, path);
    }
    Document& document() { return *window.document(); }
    Viewport& viewport() { return *window.viewport(); }
};

QString samplePath(const char* name) { return QStringLiteral(MARIONETTE_SOURCE_DIR "/resources/projects/") + QLatin1String(name); }

QByteArray readAll(const QString& path)
{
    QFile file(path);
    return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
}

nlohmann::json readJson(const QString& path)
{
    std::ifstream in(path.toStdString());
    return nlohmann::json::parse(in, nullptr, false);
}

// Every clip of a project file baked, as `marionette-cli bake` does: positions by clip id.
std::map<std::string, Eigen::MatrixXd> bakeAll(const QString& path)
{
    std::map<std::string, Eigen::MatrixXd> baked;
    auto loaded = loadProject(path.toStdString());
    if (!loaded) {
        qWarning("%s", loaded.error().message().c_str());
        return baked;
    }
    Solver solver(loaded->model);
    for (const Clip& clip : loaded->project.clips) {
        auto result = bakeClip(loaded->project, *loaded->model, clip, solverFunction(solver));
        if (result)
            baked[clip.id] = result->positions;
        else
            qWarning("%s", result.error().message().c_str());
    }
    return baked;
}

bool identical(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b)
{
    return a.rows() == b.rows() && a.cols() == b.cols() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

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

// kid (fresh from its URDF) seen from the front, its right hand in the middle of the view
QPoint lookAtRightHand(Window& w)
{
    Viewport& viewport = w.viewport();
    viewport.setViewPreset(QStringLiteral("front"));
    render::Camera camera = viewport.camera();
    camera.target = worldOf(w.document(), "r_hand");
    camera.distance = 0.5;
    viewport.setCamera(camera);
    const auto pixel = viewport.project(worldOf(w.document(), "r_hand"));
    return pixel ? pixel->toPoint() : QPoint(-1, -1);
}

int tasksOnLink(const TaskStack& stack, int link)
{
    int count = 0;
    for (const Task& task : stack.tasks)
        count += task.link == link ? 1 : 0;
    return count;
}

} // namespace

void TestDocument::initTestCase()
{
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("MarionetteTests"));
    QCoreApplication::setApplicationName(QStringLiteral("test_document"));
    QDir(AutoSave::recoveryFolder()).removeRecursively();
}

void TestDocument::unkeyedEditChangesNoClip()
{
    // the wave with a second clip, saved: what every clip bakes to
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("two_clips.marionette"));
    {
        auto opened = Document::open(samplePath("kid_wave.marionette"));
        QVERIFY(opened);
        Document& document = **opened;
        document.duplicateClip("wave");
        QCOMPARE(int(document.clips().size()), 2);
        QVERIFY(!document.save(path));
    }
    const auto before = bakeAll(path);
    QCOMPARE(int(before.size()), 2);

    auto opened = Document::open(path);
    QVERIFY(opened);
    Document& document = **opened;
    document.setCurrentClip("wave");
    document.setCurrentTime(0.0);
    QVERIFY(document.selectedKeys().empty());
    QVERIFY(!document.autoKey());
    // the left hand (a target no key of the wave holds) moved by 8 cm with no key selected
    const Task* hand = document.stack().find("l_hand");
    QVERIFY(hand);
    document.moveTarget("l_hand", hand->targetPosition + Eigen::Vector3d(0.0, 0.02, 0.08));
    QVERIFY(document.hasUnkeyedChange());
    QVERIFY(document.editScope() == EditScope::Unkeyed);
    // working in the other clip, then saving and reloading
    const std::string other = document.clips()[1].id;
    document.setCurrentClip(other);
    QVERIFY(!document.hasUnkeyedChange()); // the change went with the time
    QVERIFY(!document.save(path));
    const auto after = bakeAll(path);
    QCOMPARE(int(after.size()), 2);
    for (const auto& [clip, positions] : before) {
        QVERIFY2(after.count(clip), clip.c_str());
        QVERIFY2(identical(positions, after.at(clip)), qPrintable(QStringLiteral("clip %1 bakes differently after an unkeyed edit").arg(QString::fromStdString(clip))));
    }
}

void TestDocument::scrubbingLeavesTheProjectUnmodified()
{
    QTemporaryDir folder;
    auto opened = Document::open(samplePath("kid_wave.marionette"));
    QVERIFY(opened);
    Document& document = **opened;
    const QString first = folder.filePath(QStringLiteral("first.marionette"));
    QVERIFY(!document.saveCopy(first));
    const int revision = document.revision();
    for (const double time : {0.35, 1.5, 4.2, 7.0, 2.25})
        document.setCurrentTime(time);
    QVERIFY(!document.isModified());
    QCOMPARE(document.undoStack()->count(), 0);
    QCOMPARE(document.revision(), revision);
    // the targets shown moved with the clip, the authored ones did not
    const Task* shown = document.stack().find("r_hand");
    const Task* authored = document.authoredStack().find("r_hand");
    QVERIFY(shown && authored);
    QVERIFY((shown->targetPosition - authored->targetPosition).norm() > 1e-3);
    const QString second = folder.filePath(QStringLiteral("second.marionette"));
    QVERIFY(!document.saveCopy(second));
    const nlohmann::json a = readJson(first), b = readJson(second);
    QVERIFY(a.is_object() && b.is_object());
    for (const char* section : {"stack", "clips", "anchor", "contacts", "export", "robot"})
        QVERIFY2(a[section] == b[section], qPrintable(QStringLiteral("scrubbing changed the project's %1").arg(QLatin1String(section))));
}

void TestDocument::previewEqualsBake_data()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<bool>("avoid"); // with self-collision avoidance on, as the bake then solves
    for (const char* name : {"kid_wave.marionette", "kid_squat.marionette", "kid_kick.marionette", "arm7_square.marionette"})
        QTest::newRow(name) << samplePath(name) << false;
    // an arm passed through the torso: avoidance changes the bake, and the preview follows it
    QTest::newRow("kid_arm_through_torso, avoiding") << QString::fromStdString(test::testDataPath("projects/kid_arm_through_torso.marionette")) << true;
}

void TestDocument::previewEqualsBake()
{
    QFETCH(QString, file);
    QFETCH(bool, avoid);
    auto loaded = loadProject(file.toStdString());
    QVERIFY(loaded);
    auto opened = Document::open(file);
    QVERIFY(opened);
    Document& document = **opened;
    Solver solver(loaded->model);
    std::optional<AvoidingSolver> avoiding;
    if (avoid) {
        // as export and check do: the project's collision model, meshes read as hulls
        document.setCollisionAvoidance(true, loaded->project.collision.margin);
        loaded->project.collision.avoid = true;
        std::vector<Warning> warnings;
        CollisionBuildOptions options;
        options.readMesh = render::meshPointsReader();
        auto collision = projectCollisionModel(loaded->project, *loaded->model, file.toStdString(), options, warnings);
        QVERIFY(collision);
        avoiding.emplace(loaded->model, std::make_shared<const CollisionModel>(std::move(collision.value())), avoidanceSettingsOf(loaded->project, *loaded->model));
    }
    for (const Clip& clip : loaded->project.clips) {
        // the clip's own timing: the bake's easing of the ends (a retiming on top of the evaluator)
        // would put bake frame f at another clip time than the one scrubbed to
        BakeOptions ownTiming;
        ownTiming.keepEndVelocities = true;
        auto baked = bakeClip(loaded->project, *loaded->model, clip, avoiding ? avoidingSolverFunction(*avoiding) : solverFunction(solver), ownTiming);
        QVERIFY2(baked, baked ? "" : baked.error().message().c_str());
        if (avoiding) {
            // avoidance changes this clip's poses, so that the row compares what a solver without it would miss
            auto plain = bakeClip(loaded->project, *loaded->model, clip, solverFunction(solver), ownTiming);
            QVERIFY(plain);
            const double changed = (plain->positions - baked->positions).cwiseAbs().maxCoeff();
            qInfo("avoidance moves the bake by up to %.3g rad", changed);
            QVERIFY(changed > 1e-3);
        }
        document.setCurrentClip(clip.id);
        int solvedFrames = 0;
        for (int f = 0; f < baked->frameCount(); f += 10) {
            // the frame the user scrubs to, left to finish when the editor is idle
            document.setCurrentTime(std::min(clip.duration, baked->time(f) * clip.speed));
            QCoreApplication::processEvents();
            QVERIFY(document.evaluationFinished());
            const double difference = (document.configuration() - baked->positions.col(f)).cwiseAbs().maxCoeff();
            QVERIFY2(difference <= 1e-9, qPrintable(QStringLiteral("clip %1, frame %2 (%3 s): the preview is %4 rad from the bake")
                                                         .arg(QString::fromStdString(clip.name)).arg(f).arg(baked->time(f)).arg(difference)));
            solvedFrames += baked->spaces[f] == InterpolationSpace::Task ? 1 : 0;
        }
        qInfo("%s: %d of the frames compared were solved", clip.name.c_str(), solvedFrames);
    }
}

void TestDocument::clickAddsNoTask()
{
    Window w(QString::fromStdString(test::robotPath("kid/kid.urdf")));
    QVERIFY(w.opened);
    Document& document = w.document();
    const QPoint hand = lookAtRightHand(w);
    QVERIFY(w.viewport().rect().contains(hand));
    const std::size_t tasks = document.stack().tasks.size();
    const std::size_t authored = document.authoredStack().tasks.size();
    const Eigen::VectorXd q = document.configuration();
    const auto hit = render::pickPixel(w.viewport().scene(), w.viewport().width(), w.viewport().height(), Eigen::Vector2d(hand.x(), hand.y()));
    QVERIFY2(hit, "nothing under the right hand's pixel");
    QTest::mouseClick(&w.viewport(), Qt::LeftButton, Qt::NoModifier, hand);
    QCOMPARE(document.selectedLink(), hit->link); // a click selects the link under the mouse
    QCOMPARE(document.stack().tasks.size(), tasks);                         // and changes nothing else
    QCOMPARE(document.authoredStack().tasks.size(), authored);
    QCOMPARE(document.undoStack()->count(), 0);
    QVERIFY(!document.isModified());
    QVERIFY(document.configuration() == q);
}

void TestDocument::dragLeavesNoStiffLink()
{
    Window w(QString::fromStdString(test::robotPath("kid/kid.urdf")));
    QVERIFY(w.opened);
    Document& document = w.document();
    const int link = document.model().findLink("r_hand");
    const QPoint hand = lookAtRightHand(w);
    // a link without a task: the automatic setup readies the hands, so take the hand's task away
    std::vector<std::string> onHand;
    for (const Task& task : document.stack().tasks)
        if (task.link == link)
            onHand.push_back(task.id);
    for (const std::string& id : onHand)
        document.removeTask(id);
    document.undoStack()->clear();
    QCOMPARE(tasksOnLink(document.stack(), link), 0);
    const Eigen::Vector3d start = worldOf(document, "r_hand");
    const Eigen::VectorXd before = document.configuration();
    drag(&w.viewport(), hand, hand + QPoint(60, -40));
    // the pose stays where the drag left it
    const double moved = (worldOf(document, "r_hand") - start).norm();
    QVERIFY2(moved > 0.01, qPrintable(QStringLiteral("the hand moved %1 m").arg(moved)));
    QCOMPARE(document.undoStack()->count(), 1);
    // and nothing holds the hand there: no task on it, shown or authored
    QCOMPARE(tasksOnLink(document.stack(), link), 0);
    QCOMPARE(tasksOnLink(document.authoredStack(), link), 0);
    for (const Task& task : document.authoredStack().tasks)
        QVERIFY2(task.id.rfind("drag_", 0) != 0, task.id.c_str());
    QVERIFY(!document.stack().find(document.selectedTask()) || document.selectedTask().empty());
    document.undoStack()->undo();
    QVERIFY(document.configuration() == before);
}

void TestDocument::dragUpdateCopiesNoProject()
{
    // the drag session takes one snapshot at its start and none per update
    auto opened = Document::open(samplePath("kid_wave.marionette"));
    QVERIFY(opened);
    Document& document = **opened;
    const std::string task = document.beginDrag(document.model().findLink("r_hand"), Eigen::Vector3d::Zero());
    QCOMPARE(task, std::string("r_hand"));
    const Eigen::Vector3d start = document.stack().find(task)->targetPosition;
    const long long snapshots = Document::snapshotCount();
    for (int i = 1; i <= 20; ++i)
        document.dragTo(start + Eigen::Vector3d(0.0, 0.001 * i, 0.001 * i));
    QCOMPARE(Document::snapshotCount() - snapshots, 0LL);
    QCOMPARE(document.undoStack()->count(), 0);
    document.commitDrag();
    QCOMPARE(document.undoStack()->count(), 1);
}

void TestDocument::hotEditsCopyNoProject_data()
{
    QTest::addColumn<QString>("path");
    QTest::addColumn<bool>("autoKey");
    QTest::addColumn<QString>("scope"); // where the edits of the pose go
    QTest::newRow("unkeyed (kid_wave)") << samplePath("kid_wave.marionette") << false << "unkeyed";
    QTest::newRow("auto-key (kid_wave)") << samplePath("kid_wave.marionette") << true << "key";
    QTest::newRow("rest pose (kid.urdf)") << QString::fromStdString(test::robotPath("kid/kid.urdf")) << false << "rest";
}

void TestDocument::hotEditsCopyNoProject()
{
    // a drag, a target moved, a joint slid, a pose pasted and keys dragged: none copies the
    // project, each is one undo entry, undo gives back the saved project byte for byte and redo
    // the edited one; and undo of a drag leaves the task panel's rows in place (no stackChanged)
    QFETCH(QString, path);
    QFETCH(bool, autoKey);
    QFETCH(QString, scope);
    auto opened = Document::open(path);
    QVERIFY2(opened, opened ? "" : opened.error().message().c_str());
    Document& document = **opened;
    if (document.currentClip())
        document.setCurrentTime(1.0);
    document.setAutoKey(autoKey);
    QCOMPARE(document.editScope(), scope == "key" ? EditScope::Key : scope == "rest" ? EditScope::RestPose : EditScope::Unkeyed);
    QTemporaryDir folder;
    const QString original = folder.filePath("original.marionette"), edited = folder.filePath("edited.marionette"),
                  undone = folder.filePath("undone.marionette"), redone = folder.filePath("redone.marionette");
    QVERIFY(!document.saveCopy(original));
    const int hand = document.model().findLink("r_hand");
    QVERIFY(hand >= 0);

    const long long snapshots = Document::snapshotCount();
    const std::string task = document.beginDrag(hand, Eigen::Vector3d::Zero());
    QVERIFY(!task.empty());
    const Eigen::Vector3d start = document.stack().find(task)->targetPosition;
    for (int i = 1; i <= 10; ++i)
        document.dragTo(start + Eigen::Vector3d(0.0, 0.003 * i, 0.002 * i));
    document.commitDrag();
    QVERIFY(document.stack().find(task)); // the hand's own task: it outlives the drag
    document.moveTarget(task, document.stack().find(task)->targetPosition + Eigen::Vector3d(0.0, 0.0, 0.01));
    const int elbow = document.model().findDof("r_elbow");
    QVERIFY(elbow >= 0);
    document.beginGesture(); // a slider's drag
    for (int i = 1; i <= 5; ++i)
        document.setJointValue(elbow, document.configuration()[elbow] + 0.02, false);
    document.endGesture();
    Eigen::VectorXd pasted = document.configuration();
    pasted[elbow] += 0.05;
    document.setPose(pasted, QStringLiteral("Paste pose"));
    int entries = 4;
    if (const Clip* clip = document.currentClip(); clip && clip->keyframes.size() > 2) {
        document.selectKeys({clip->keyframes[1].id});
        document.beginGesture(); // a drag of the key's marker
        for (int i = 1; i <= 3; ++i)
            document.moveKeys({clip->keyframes[1].id}, 0.01);
        document.endGesture();
        entries = 5;
    }
    QCOMPARE(Document::snapshotCount() - snapshots, 0LL);
    QCOMPARE(document.undoStack()->count(), entries); // the slider's and the keys' drags merged
    QVERIFY(!document.saveCopy(edited));
    QVERIFY(readAll(edited) != readAll(original));

    QSignalSpy structure(&document, &Document::stackChanged);
    QSignalSpy targets(&document, &Document::targetsChanged);
    QSignalSpy solved(&document, &Document::solved);
    while (document.undoStack()->canUndo())
        document.undoStack()->undo();
    QCOMPARE(structure.count(), 0);
    QVERIFY(targets.count() >= entries);
    QVERIFY(solved.count() >= entries);
    QVERIFY(!document.saveCopy(undone));
    QCOMPARE(readAll(undone), readAll(original));
    while (document.undoStack()->canRedo())
        document.undoStack()->redo();
    QVERIFY(!document.saveCopy(redone));
    QCOMPARE(readAll(redone), readAll(edited));
    QCOMPARE(Document::snapshotCount() - snapshots, 0LL);
}

void TestDocument::poseToolStatesWithoutAWidget()
{
    // the pose tool is driven through its events alone: no widget, a stand-in for picking that
    // finds the right hand near the pixel it projects to and the background elsewhere
    auto opened = Document::open(samplePath("kid_wave.marionette"));
    QVERIFY(opened);
    Document& document = **opened;
    const int hand = document.model().findLink("r_hand");
    PoseTool* toolPointer = nullptr;
    PoseTool tool(PoseTool::View{[] { return QSize(800, 600); },
                                 [&](const QPointF& position) -> std::optional<render::PickResult> {
                                     const Eigen::Vector3d point = document.linkInWorld(hand).translation();
                                     const auto pixel = toolPointer->project(point);
                                     if (!pixel || QLineF(*pixel, position).length() > 6.0)
                                         return std::nullopt;
                                     render::PickResult hit;
                                     hit.link = hand;
                                     hit.pointInWorld = point;
                                     return hit;
                                 },
                                 [] { return false; }});
    toolPointer = &tool;
    tool.setDocument(&document);
    render::Camera& camera = tool.camera();
    camera.target = document.linkInWorld(hand).translation();
    camera.distance = 1.5;
    const QPointF onHand = *tool.project(document.linkInWorld(hand).translation());
    const QPointF background = onHand + QPointF(200, 150);
    using Type = PointerEvent::Type;

    // hovering the hand, then a click on it: selected, nothing else changes
    tool.handle(tool.pointer(Type::Move, onHand));
    QCOMPARE(tool.state(), PoseTool::State::Hovering);
    QCOMPARE(tool.hoveredLink(), hand);
    const Eigen::VectorXd before = document.configuration();
    const std::size_t tasks = document.stack().tasks.size();
    tool.handle(tool.pointer(Type::Press, onHand, Qt::LeftButton));
    QCOMPARE(tool.state(), PoseTool::State::DraggingPoint);
    tool.handle(tool.pointer(Type::Release, onHand, Qt::LeftButton));
    QCOMPARE(document.selectedLink(), hand);
    QCOMPARE(document.undoStack()->count(), 0);
    QVERIFY(document.configuration() == before);
    QCOMPARE(document.stack().tasks.size(), tasks);

    // a drag moves the body through the document's session; Esc puts everything back
    tool.handle(tool.pointer(Type::Press, onHand, Qt::LeftButton));
    for (int i = 1; i <= 5; ++i)
        tool.handle(tool.pointer(Type::Move, onHand + QPointF(8 * i, -5 * i), Qt::LeftButton));
    QVERIFY(document.configuration() != before);
    QVERIFY(document.isDragging());
    QVERIFY(tool.keyPress(Qt::Key_Escape));
    QCOMPARE(tool.state(), PoseTool::State::Idle);
    QVERIFY(!document.isDragging());
    QVERIFY(document.configuration() == before);
    QCOMPARE(document.undoStack()->count(), 0);

    // the same drag let go: one undo entry, the tool hovering or idle again
    tool.handle(tool.pointer(Type::Press, onHand, Qt::LeftButton));
    for (int i = 1; i <= 5; ++i)
        tool.handle(tool.pointer(Type::Move, onHand + QPointF(8 * i, -5 * i), Qt::LeftButton));
    tool.handle(tool.pointer(Type::Release, onHand + QPointF(40, -25), Qt::LeftButton));
    QVERIFY(!tool.busy());
    QCOMPARE(document.undoStack()->count(), 1);
    QVERIFY(document.configuration() != before);

    // R held: the same press turns the hand instead
    QVERIFY(tool.keyPress(Qt::Key_R));
    const QPointF handNow = *tool.project(document.linkInWorld(hand).translation());
    tool.handle(tool.pointer(Type::Press, handNow, Qt::LeftButton));
    QCOMPARE(tool.state(), PoseTool::State::Rotating);
    tool.keyPress(Qt::Key_Escape);
    tool.keyRelease(Qt::Key_R);

    // the background orbits; Esc gives the camera back
    const double azimuth = camera.azimuth;
    tool.handle(tool.pointer(Type::Press, background, Qt::LeftButton));
    QCOMPARE(tool.state(), PoseTool::State::Orbiting);
    tool.handle(tool.pointer(Type::Move, background + QPointF(50, 0), Qt::LeftButton));
    QVERIFY(std::abs(camera.azimuth - (azimuth - 20.0)) < 1e-9);
    tool.abort();
    QCOMPARE(camera.azimuth, azimuth);
    tool.handle(tool.pointer(Type::Release, background + QPointF(50, 0), Qt::LeftButton));

    // a right click without moving asks for the menu over what is under it; a right drag pans
    QSignalSpy menu(&tool, &PoseTool::contextMenuRequested);
    tool.handle(tool.pointer(Type::Press, handNow, Qt::RightButton));
    QCOMPARE(tool.state(), PoseTool::State::Panning);
    tool.handle(tool.pointer(Type::Release, handNow, Qt::RightButton));
    QCOMPARE(menu.count(), 1);
    QCOMPARE(menu.front().at(1).toInt(), hand);
    const Eigen::Vector3d target = camera.target;
    tool.handle(tool.pointer(Type::Press, background, Qt::RightButton));
    tool.handle(tool.pointer(Type::Move, background + QPointF(30, 0), Qt::RightButton));
    tool.handle(tool.pointer(Type::Release, background + QPointF(30, 0), Qt::RightButton));
    QVERIFY((camera.target - target).norm() > 1e-3);
    QCOMPARE(menu.count(), 1);
    QCOMPARE(document.undoStack()->count(), 1);
}

void TestDocument::avoidanceRowTogglesAndShowsTheClosestPair()
{
    // the task panel's self-collision row turns avoidance on as one undo entry; the solves then
    // avoid as the bake does, the row names the closest pair and the viewport draws it
    auto opened = Document::open(samplePath("kid_hug.marionette"));
    QVERIFY(opened);
    Document& document = **opened;
    document.setCurrentTime(3.0); // the arms round the body
    TaskTree tree;
    tree.setDocument(&document);
    QTreeWidgetItem* row = tree.topLevelItem(0);
    QVERIFY2(row->text(0).startsWith("Self-collision"), qPrintable(row->text(0)));
    QCOMPARE(row->checkState(0), Qt::Unchecked);
    QVERIFY(row->text(3).isEmpty());
    const int entries = document.undoStack()->count();
    row->setCheckState(0, Qt::Checked);
    QTRY_VERIFY(document.avoidsCollisions()); // the edit runs once the item's signal is done
    QCOMPARE(document.undoStack()->count(), entries + 1);
    row = tree.topLevelItem(0);
    QCOMPARE(row->checkState(0), Qt::Checked);
    QVERIFY2(document.closestPair().first >= 0, "no pair within the influence distance");
    QVERIFY2(row->text(3).contains(" / ") && row->text(3).endsWith("mm"), qPrintable(row->text(3)));
    QVERIFY2(document.closestPair().distance >= document.collisionMargin() - 1e-3, qPrintable(QString::number(document.closestPair().distance)));
    Viewport viewport;
    viewport.resize(400, 300);
    viewport.setDocument(&document);
    viewport.waitForMeshes();
    const std::size_t lines = viewport.scene().overlays.lines.size();
    QVERIFY(lines > 0);
    document.undoStack()->undo();
    QVERIFY(!document.avoidsCollisions());
    QCOMPARE(tree.topLevelItem(0)->checkState(0), Qt::Unchecked);
    QVERIFY(tree.topLevelItem(0)->text(3).isEmpty());
    QCOMPARE(viewport.scene().overlays.lines.size(), lines - 1);
}

void TestDocument::ringOnPositionTaskIsOneLabelledStep()
{
    Window w(QString::fromStdString(test::robotPath("arm7/arm7.urdf")));
    QVERIFY(w.opened);
    Document& document = w.document();
    Viewport& viewport = w.viewport();
    Eigen::VectorXd ready(7);
    ready << 0, 0.3, 0, -2.0, 0, 0.84, 0;
    document.setPose(ready, QStringLiteral("ready"));
    const int tool = document.model().findLink("tool0");
    // the automatic setup's own pose task on the tool would take the ring: this position task alone
    test::removeTasksOnLink(document, tool);
    Task position;
    position.id = "tool";
    position.name = "tool";
    position.kind = TaskKind::Position;
    position.level = 3;
    position.base = document.anchorLink();
    position.link = tool;
    position.targetPosition = relativeTransform(document.model(), document.kinematics(), position.base, tool).translation();
    document.addTask(position);
    viewport.setViewPreset(QStringLiteral("front"));
    render::Camera camera = viewport.camera();
    camera.target = document.linkInWorld(tool).translation();
    camera.distance = 0.8;
    viewport.setCamera(camera);
    document.selectLink(tool);
    QTest::keyClick(&viewport, Qt::Key_E);
    const auto grab = viewport.handlePosition(Viewport::GizmoHandle::RingX);
    const auto center = viewport.project(*viewport.gizmoCenter());
    QVERIFY(grab && center);

    QSignalSpy messages(&document, &Document::message);
    const Eigen::VectorXd before = document.configuration();
    const int undoBefore = document.undoStack()->count();
    const QPointF from = *grab - *center;
    const double turn = M_PI / 6.0;
    const QPointF to(from.x() * std::cos(turn) + from.y() * std::sin(turn), -from.x() * std::sin(turn) + from.y() * std::cos(turn));
    drag(&viewport, grab->toPoint(), (*center + to).toPoint());

    // one step, saying what happened to the task, in the undo text and the status bar
    QCOMPARE(document.undoStack()->count(), undoBefore + 1);
    QVERIFY(document.stack().find("tool")->kind == TaskKind::Pose);
    QVERIFY(document.authoredStack().find("tool")->kind == TaskKind::Pose);
    const QString text = document.undoStack()->text(document.undoStack()->count() - 1);
    QVERIFY2(text.contains(QStringLiteral("pose task")), qPrintable(text));
    QVERIFY(messages.count() >= 1);
    QVERIFY2(messages.first().first().toString().contains(QStringLiteral("orientation")), qPrintable(messages.first().first().toString()));
    // the tool turned
    QVERIFY((document.configuration() - before).norm() > 1e-3);
    // and one undo gives the position task back
    document.undoStack()->undo();
    QVERIFY(document.stack().find("tool")->kind == TaskKind::Position);
    QVERIFY(document.authoredStack().find("tool")->kind == TaskKind::Position);
    QVERIFY(document.configuration() == before);
}

void TestDocument::undoRefreshesResidualsAndSolver()
{
    Window w(samplePath("kid_wave.marionette"));
    QVERIFY(w.opened);
    Document& document = w.document();
    TaskTree* tree = w.window.taskPanel()->tree();
    const Eigen::Vector3d start = document.stack().find("r_hand")->targetPosition;
    // the residual column reads "met", or how far the hand is short with its unit
    const auto residual = [&] { return tree->taskItem("r_hand")->text(3); };
    const auto centimetres = [&] { return residual().endsWith(QStringLiteral(" cm")) ? residual().chopped(3).toDouble() : 0.0; };
    document.moveTarget("r_hand", start + Eigen::Vector3d(0.0, -0.01, 0.01)); // within reach
    QCOMPARE(residual(), QStringLiteral("met"));
    const QString reached = w.window.solverPanel()->text();
    document.moveTarget("r_hand", start + Eigen::Vector3d(0.6, 0.0, 0.6)); // far out of reach
    QVERIFY2(centimetres() > 10.0, qPrintable(residual()));
    QVERIFY(w.window.solverPanel()->text().contains(QStringLiteral("short of its target")));
    document.undoStack()->undo();
    // the rows and the solver panel show the restored pose, not the undone solve
    QCOMPARE(residual(), QStringLiteral("met"));
    QCOMPARE(w.window.solverPanel()->text(), reached);
    document.undoStack()->redo();
    QVERIFY2(centimetres() > 10.0, qPrintable(residual()));
}

void TestDocument::sampleOpensAsUntitledCopy()
{
    const QString sample = MainWindow::sampleProject();
    const QByteArray original = readAll(sample);
    QVERIFY(!original.isEmpty());
    const QString sampleFolder = QFileInfo(sample).absolutePath();
    {
        Window w(sample);
        QVERIFY(w.opened);
        Document& document = w.document();
        QVERIFY(document.filePath().isEmpty()); // Save asks where
        QVERIFY(w.window.windowTitle().contains(QStringLiteral("kid_wave")));
        QVERIFY(!document.isModified());
        document.moveTarget("r_hand", document.stack().find("r_hand")->targetPosition + Eigen::Vector3d(0.0, -0.02, 0.02));
        // autosave writes elsewhere
        QVERIFY(!w.window.autoSave()->writeNow());
        const QString recovery = w.window.autoSave()->recoveryPath();
        QVERIFY(QFile::exists(recovery));
        QVERIFY2(!QFileInfo(recovery).absolutePath().startsWith(sampleFolder), qPrintable(recovery));
        QVERIFY(!QFile::exists(sampleFolder + QStringLiteral("/.kid_wave.marionette.recovery")));
        // the export dialog proposes a folder outside the install and the source tree
        ExportDialog dialog(document, &w.window);
        const auto* path = dialog.findChild<QLineEdit*>(QStringLiteral("exportPath"));
        QVERIFY(path);
        QVERIFY2(!QFileInfo(path->text()).absolutePath().startsWith(sampleFolder), qPrintable(path->text()));
        QVERIFY2(!QFileInfo(path->text()).absolutePath().startsWith(QStringLiteral(MARIONETTE_SOURCE_DIR)), qPrintable(path->text()));
        w.window.autoSave()->discard();
    }
    QCOMPARE(readAll(sample), original);
}

// A fresh account has no ~/Documents: the folder a save or an export proposes must exist, or
// the export fails with "cannot create a temporary file".
void TestDocument::proposedFolderExists()
{
    QTemporaryDir home;
    QVERIFY(home.isValid());
    // a home without Documents and without user-dirs.dirs: Qt proposes $HOME/Documents
    const QByteArray savedHome = qgetenv("HOME"), savedConfig = qgetenv("XDG_CONFIG_HOME");
    qputenv("HOME", home.path().toUtf8());
    qputenv("XDG_CONFIG_HOME", home.filePath(QStringLiteral("config")).toUtf8());
    const QString proposed = writableFolderFor(QString());
    qputenv("HOME", savedHome);
    if (savedConfig.isEmpty())
        qunsetenv("XDG_CONFIG_HOME");
    else
        qputenv("XDG_CONFIG_HOME", savedConfig);
    QVERIFY2(proposed.startsWith(home.path()), qPrintable(proposed));
    QVERIFY2(QFileInfo(proposed).isDir(), qPrintable(proposed));
}

void TestDocument::secondWindowIsNotACrash()
{
    QTemporaryDir folder;
    const QString project = folder.filePath(QStringLiteral("live.marionette"));
    auto* first = new Window(samplePath("kid_wave.marionette"));
    QVERIFY(first->opened);
    QVERIFY(first->window.saveAs(project));
    first->document().moveTarget("r_hand", first->document().stack().find("r_hand")->targetPosition + Eigen::Vector3d(0.0, -0.02, 0.02));
    QVERIFY(!first->window.autoSave()->writeNow());
    const QString recovery = first->window.autoSave()->recoveryPath();
    QVERIFY(QFile::exists(recovery));

    // a second window while the first still works: nothing to recover, no question asked
    {
        Window second{QString()};
        QVERIFY(!AutoSave::pendingRecoveries().contains(recovery));
        QString question;
        const QPointer<QTimer> answer = test::answerNextDialog({QStringLiteral("Later")}, &question);
        QVERIFY(!second.window.offerRecovery());
        QCoreApplication::processEvents();
        QVERIFY2(question.isEmpty(), qPrintable(question));
        if (answer)
            answer->deleteLater();
    }
    // the first window goes away without closing (as in a crash): now its work is recoverable
    first->window.hide();
    delete first;
    QVERIFY(AutoSave::pendingRecoveries().contains(recovery));
    AutoSave::forget(recovery);
}

QTEST_MAIN(TestDocument)
#include "test_document.moc"
