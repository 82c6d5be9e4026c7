#include "marionette/editor/mainwindow.hpp"

#include "marionette/editor/analysis.hpp"
#include "marionette/editor/autosave.hpp"
#include "marionette/editor/curves.hpp"
#include "marionette/editor/document.hpp"
#include "marionette/editor/samples.hpp"
#include "marionette/editor/exportdialog.hpp"
#include "marionette/editor/onionskin.hpp"
#include "marionette/editor/panels.hpp"
#include "marionette/editor/robotsetupdialog.hpp"
#include "marionette/editor/timeline.hpp"
#include "marionette/editor/viewport.hpp"
#include "marionette/editor/reusedialogs.hpp"

#include <marionette/kinematics.hpp>

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCheckBox>
#include <QClipboard>
#include <QCloseEvent>
#include <QCoreApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QInputDialog>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QStatusBar>
#include <QTableWidget>
#include <QToolBar>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>

namespace marionette::editor {

namespace {
constexpr int MaxRecentFiles = 8;
}

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent), m_viewport(new Viewport(this))
{
    setObjectName(QStringLiteral("MainWindow"));
    setCentralWidget(m_viewport);
    setAcceptDrops(true);
    m_analysis = new ClipAnalysis(this);
    m_autoSave = new AutoSave(this);
    connect(m_autoSave, &AutoSave::written, this, [this](const QString& path) {
        statusBar()->showMessage(tr("Recovery copy written to %1").arg(QDir::toNativeSeparators(path)), 3000);
    });
    connect(m_autoSave, &AutoSave::failed, this, [this](const QString& message) {
        statusBar()->showMessage(tr("Cannot write the recovery copy: %1").arg(message), 10000);
    });
    createDocks();
    createActions();

    m_progress = new QProgressBar(this);
    m_progress->setRange(0, 100);
    m_progress->setMaximumWidth(180);
    m_progress->setFormat(tr("meshes %p%"));
    m_progress->hide();
    m_cancelLoad = new QToolButton(this);
    m_cancelLoad->setText(tr("Cancel"));
    m_cancelLoad->hide();
    m_hoverLabel = new QLabel(this);
    statusBar()->addPermanentWidget(m_hoverLabel);
    statusBar()->addPermanentWidget(m_progress);
    statusBar()->addPermanentWidget(m_cancelLoad);
    connect(m_cancelLoad, &QToolButton::clicked, this, [this] {
        // without its meshes the robot is still drawn, from its primitives and placeholders
        m_viewport->setDocument(nullptr);
        statusBar()->showMessage(tr("Mesh loading cancelled"), 5000);
        m_progress->hide();
        m_cancelLoad->hide();
    });
    connect(m_viewport, &Viewport::loadProgressChanged, this, [this](double progress) {
        const bool loading = progress < 1.0;
        m_progress->setVisible(loading);
        m_cancelLoad->setVisible(loading);
        m_progress->setValue(int(progress * 100));
    });
    connect(m_viewport, &Viewport::contextMenuRequested, this, [this](const QPoint& globalPosition, int link) {
        QMenu* menu = viewportMenu(link);
        menu->setAttribute(Qt::WA_DeleteOnClose);
        menu->popup(globalPosition);
    });
    connect(m_viewport, &Viewport::message, this, [this](const QString& text) { statusBar()->showMessage(text, 8000); });
    // on a CPU rasteriser every repainted panel lengthens a drag's frame: while the mouse moves
    // the panels take their new values but show them when it rests or lets go
    connect(m_viewport, &Viewport::mouseMotionChanged, this, [this](bool moving) {
        if (!m_viewport->cpuRasterised())
            return;
        for (QDockWidget* dock : findChildren<QDockWidget*>(QString(), Qt::FindDirectChildrenOnly))
            if (QWidget* panel = dock->widget())
                panel->setUpdatesEnabled(!moving);
    });
    connect(m_viewport, &Viewport::hoveredLinkChanged, this, [this](int link) {
        m_hoverLabel->setText(link >= 0 && m_document ? QString::fromStdString(m_document->model().links[link].name) : QString());
    });

    QSettings settings;
    m_packagePaths = settings.value(QStringLiteral("packagePaths")).toStringList();
    restoreGeometry(settings.value(QStringLiteral("geometry")).toByteArray());
    restoreState(settings.value(QStringLiteral("windowState")).toByteArray());
    if (!settings.contains(QStringLiteral("geometry")))
        resize(1400, 880);
    updateRecentMenu();
    updateTitle();
}

MainWindow::~MainWindow()
{
    // every widget and the background check let go before the document goes
    m_timelinePanel->playback()->pause();
    setDocument(nullptr);
}

QString MainWindow::sampleProject()
{
    const QString name = QStringLiteral("kid_wave.marionette");
    const QString installed = QCoreApplication::applicationDirPath() + QStringLiteral("/../share/marionette/projects/") + name;
    if (QFileInfo::exists(installed))
        return QFileInfo(installed).absoluteFilePath();
    const QString source = QStringLiteral(MARIONETTE_SOURCE_DIR "/resources/projects/") + name;
    return QFileInfo::exists(source) ? source : QString();
}

void MainWindow::setPackagePaths(const QStringList& paths)
{
    m_packagePaths = paths;
    QSettings().setValue(QStringLiteral("packagePaths"), m_packagePaths);
}

void MainWindow::createDocks()
{
    const auto dock = [this](const QString& title, const QString& name, QWidget* widget, Qt::DockWidgetArea area) {
        auto* d = new QDockWidget(title, this);
        d->setObjectName(name);
        d->setWidget(widget);
        addDockWidget(area, d);
        return d;
    };
    m_robotPanel = new RobotTreePanel(this);
    m_taskPanel = new TaskPanel(this);
    m_jointPanel = new JointPanel(this);
    m_propertiesPanel = new PropertiesPanel(this);
    m_solverPanel = new SolverPanel(this);
    QDockWidget* robot = dock(tr("Robot"), QStringLiteral("RobotDock"), m_robotPanel, Qt::LeftDockWidgetArea);
    QDockWidget* tasks = dock(tr("Task stack"), QStringLiteral("TaskDock"), m_taskPanel, Qt::LeftDockWidgetArea);
    QDockWidget* joints = dock(tr("Joints"), QStringLiteral("JointDock"), m_jointPanel, Qt::RightDockWidgetArea);
    QDockWidget* properties = dock(tr("Properties"), QStringLiteral("PropertiesDock"), m_propertiesPanel, Qt::RightDockWidgetArea);
    QDockWidget* solver = dock(tr("Solver"), QStringLiteral("SolverDock"), m_solverPanel, Qt::RightDockWidgetArea);
    tabifyDockWidget(properties, solver);
    properties->raise();
    m_timelinePanel = new TimelinePanel(this);
    m_timelinePanel->setAnalysis(m_analysis);
    m_curvePanel = new CurvePanel(this);
    m_curvePanel->setAnalysis(m_analysis);
    QDockWidget* timeline = dock(tr("Timeline"), QStringLiteral("TimelineDock"), m_timelinePanel, Qt::BottomDockWidgetArea);
    QDockWidget* curves = dock(tr("Curves"), QStringLiteral("CurvesDock"), m_curvePanel, Qt::BottomDockWidgetArea);
    splitDockWidget(timeline, curves, Qt::Vertical);
    // the side docks reach down to the bottom; the timeline spans the viewport's width
    setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
    setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
    resizeDocks({robot, tasks}, {300, 300}, Qt::Vertical);
    resizeDocks({robot, joints}, {320, 420}, Qt::Horizontal);
    resizeDocks({timeline, curves}, {110, 170}, Qt::Vertical);
}

void MainWindow::createActions()
{
    const auto action = [this](QMenu* menu, const QString& text, const QKeySequence& shortcut, auto&& slot) {
        QAction* a = menu->addAction(text);
        if (!shortcut.isEmpty())
            a->setShortcut(shortcut);
        connect(a, &QAction::triggered, this, slot);
        return a;
    };

    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* newAction = action(file, tr("&New from URDF…"), QKeySequence::New, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("New project from a robot"), QString(), tr("URDF (*.urdf *.xml *.xacro)"));
        if (!path.isEmpty())
            openFile(path);
    });
    QAction* openAction = action(file, tr("&Open…"), QKeySequence::Open, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Open"), QString(), tr("Marionette projects and robots (*.marionette *.urdf *.xacro)"));
        if (!path.isEmpty())
            openFile(path);
    });
    m_recentMenu = file->addMenu(tr("Open &Recent"));
    QAction* saveAction = action(file, tr("&Save"), QKeySequence::Save, [this] { save(); });
    // explicit: the platform's SaveAs binding is empty on some desktops
    action(file, tr("Save &As…"), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S), [this] { saveAs(); });
    file->addSeparator();
    action(file, tr("&Import Motion…"), QKeySequence(), [this] {
        if (const QString path = importMotionInteractively(this, m_document.get(), m_packagePaths); !path.isEmpty())
            openFile(path);
    });
    action(file, tr("Re&target to Robot…"), QKeySequence(), [this] {
        if (!m_document)
            return;
        if (const QString path = retargetInteractively(this, *m_document, m_packagePaths); !path.isEmpty())
            openFile(path);
    });
    file->addSeparator();
    action(file, tr("Package &Paths…"), QKeySequence(), [this] {
        const QString folder = QFileDialog::getExistingDirectory(this, tr("Add a package root for package:// URIs"));
        if (!folder.isEmpty())
            setPackagePaths(m_packagePaths + QStringList{folder});
    });
    action(file, tr("&Autosave Interval…"), QKeySequence(), [this] {
        bool ok = false;
        const int seconds = QInputDialog::getInt(this, tr("Autosave"), tr("Write a recovery copy every (seconds, 0 = only after bursts of edits):"),
                                                 m_autoSave->interval(), 0, 3600, 10, &ok);
        if (ok)
            m_autoSave->setInterval(seconds);
    });
    file->addSeparator();
    action(file, tr("&Quit"), QKeySequence::Quit, [this] { close(); });

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    m_undoAction = action(edit, tr("&Undo"), QKeySequence::Undo, [this] {
        if (m_document)
            m_document->undoStack()->undo();
    });
    m_redoAction = action(edit, tr("&Redo"), QKeySequence::Redo, [this] {
        if (m_document)
            m_document->undoStack()->redo();
    });
    edit->addSeparator();
    action(edit, tr("&Copy Pose"), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_C), [this] { copyPose(); });
    action(edit, tr("&Paste Pose"), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_V), [this] { pastePose(); });
    QAction* mirrorAction = action(edit, tr("&Mirror Pose Left ↔ Right"), QKeySequence(Qt::Key_M), [this] { mirrorPose(); });
    action(edit, tr("Mirror Mapping…"), QKeySequence(), [this] { editMirrorMapping(); });
    action(edit, tr("Reset to &Zero Pose"), QKeySequence(Qt::CTRL | Qt::Key_0), [this] { resetPose(false); });
    action(edit, tr("Reset to Re&st Pose"), QKeySequence(Qt::CTRL | Qt::Key_R), [this] { resetPose(true); });

    m_viewMenu = menuBar()->addMenu(tr("&View"));
    for (const auto& [label, preset, key] : {std::tuple{tr("&Front"), "front", Qt::Key_1}, std::tuple{tr("&Side"), "side", Qt::Key_3},
                                             std::tuple{tr("&Top"), "top", Qt::Key_7}, std::tuple{tr("&Iso"), "iso", Qt::Key_5}}) {
        const QString name = QString::fromLatin1(preset);
        action(m_viewMenu, label, QKeySequence(key), [this, name] { m_viewport->setViewPreset(name); });
    }
    QAction* frameAction = action(m_viewMenu, tr("Frame &Selection"), QKeySequence(Qt::Key_F), [this] { m_viewport->frameSelection(); });
    action(m_viewMenu, tr("Frame &All"), QKeySequence(Qt::Key_A), [this] { m_viewport->frameRobot(); });
    m_viewMenu->addSeparator();
    const auto toggle = [this](const QString& text, const QKeySequence& key, bool ViewportOptions::*member) {
        QAction* a = m_viewMenu->addAction(text);
        a->setCheckable(true);
        a->setChecked(m_viewport->options().*member);
        a->setShortcut(key);
        connect(a, &QAction::toggled, this, [this, member](bool on) {
            ViewportOptions options = m_viewport->options();
            options.*member = on;
            m_viewport->setOptions(options);
        });
    };
    toggle(tr("&Centre of Mass and Support"), QKeySequence(Qt::Key_C), &ViewportOptions::showCenterOfMass);
    toggle(tr("&Targets"), QKeySequence(Qt::Key_T), &ViewportOptions::showTargets);
    toggle(tr("&Joint Axes"), QKeySequence(Qt::Key_J), &ViewportOptions::showJointAxes);
    toggle(tr("Link &Frames"), QKeySequence(Qt::Key_L), &ViewportOptions::showLinkFrames);
    toggle(tr("Link &Names"), QKeySequence(Qt::Key_N), &ViewportOptions::showLinkNames);
    toggle(tr("Translate / Rotate &Gizmo"), QKeySequence(), &ViewportOptions::showGizmo);
    m_viewMenu->addSeparator();
    // every dock, so that a closed panel can be shown again
    QMenu* panels = m_viewMenu->addMenu(tr("&Panels"));
    panels->setObjectName(QStringLiteral("panelsMenu"));
    for (QDockWidget* dock : findChildren<QDockWidget*>())
        panels->addAction(dock->toggleViewAction());
    createAnimationMenu();

    QMenu* robot = menuBar()->addMenu(tr("&Robot"));
    QAction* pinAction = action(robot, tr("&Pin Selected Link"), QKeySequence(Qt::Key_P), [this] {
        if (m_document && m_document->selectedLink() >= 0)
            m_document->pinLink(m_document->selectedLink(), PinMode::Pose);
    });
    action(robot, tr("Pin &Position Only"), QKeySequence(Qt::SHIFT | Qt::Key_P), [this] {
        if (m_document && m_document->selectedLink() >= 0)
            m_document->pinLink(m_document->selectedLink(), PinMode::Position);
    });
    action(robot, tr("&Unpin Selected Link"), QKeySequence(Qt::ALT | Qt::Key_P), [this] {
        if (m_document && m_document->selectedLink() >= 0)
            m_document->unpinLink(m_document->selectedLink());
    });
    action(robot, tr("Make Selected Link the &Anchor"), QKeySequence(Qt::CTRL | Qt::Key_K), [this] {
        if (m_document && m_document->selectedLink() >= 0)
            m_document->setAnchor(m_document->selectedLink());
    });
    action(robot, tr("&Remove Selected Task"), QKeySequence::Delete, [this] { m_taskPanel->removeSelected(); });
    robot->addSeparator();
    action(robot, tr("Robot &Setup…"), QKeySequence(), [this] {
        if (m_document)
            RobotSetupDialog(*m_document, this).exec();
    });

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    action(help, tr("&Keyboard Shortcuts"), QKeySequence::HelpContents, [this] {
        QMessageBox::information(this, tr("Keyboard shortcuts"),
                                 tr("<b>View</b>: drag on the background or Alt+drag to orbit, middle/right drag or Shift+drag to pan, "
                                    "wheel or +/− to zoom, arrows to orbit; 1 front, 3 side, 7 top, 5 iso; F frame selection, A frame all.<br>"
                                    "<b>Pose</b>: drag a link to move it, hold X, Y or Z to move along that world axis, H to stay at its height, "
                                    "R to turn it (about the view axis, or X, Y, Z held too); "
                                    "Esc aborts a drag; P pins the selected link, Shift+P its position only, Alt+P unpins; Ctrl+K makes it the anchor.<br>"
                                    "<b>Edit</b>: Ctrl+Z undo, Ctrl+Shift+Z redo, M mirror, Ctrl+0 zero pose, Ctrl+R rest pose, "
                                    "Ctrl+Shift+C / Ctrl+Shift+V copy / paste the pose.<br>"
                                    "<b>Show</b>: C centre of mass, T targets, J joint axes, L link frames, N link names, "
                                    "W / E the translate / rotate gizmo, G onion skin, Shift+G effector paths.<br>"
                                    "<b>Animate</b>: Space play / pause, Shift+Space stop, comma / period previous / next frame, "
                                    "[ / ] previous / next key, K key the pose, Shift+K auto-key, I / O play range start / end, Alt+O clear it, "
                                    "Ctrl+E export; on the timeline: drag keys, Shift or Ctrl to add to the selection, drag on the track to "
                                    "box-select, Delete, Ctrl+C / Ctrl+V / Ctrl+D copy / paste / duplicate keys, right-click for interpolation."));
    });
    action(help, tr("&About Marionette"), QKeySequence(), [this] {
        QMessageBox::about(this, tr("About Marionette"),
                           tr("<b>Marionette %1</b><br>Pose and animate robots with whole-body inverse kinematics.").arg(QCoreApplication::applicationVersion()));
    });

    QToolBar* bar = addToolBar(tr("Main"));
    bar->setObjectName(QStringLiteral("MainToolBar"));
    bar->addAction(newAction);
    bar->addAction(openAction);
    bar->addAction(saveAction);
    bar->addSeparator();
    bar->addAction(m_undoAction);
    bar->addAction(m_redoAction);
    bar->addSeparator();
    bar->addAction(pinAction);
    bar->addAction(mirrorAction);
    bar->addAction(frameAction);
}

// ---- documents ----------------------------------------------------------------------------

bool MainWindow::openFile(const QString& path)
{
    if (!confirmDiscard())
        return false;
    auto opened = Document::open(path, m_packagePaths);
    if (!opened) {
        showError(tr("Cannot open %1").arg(QFileInfo(path).fileName()), QString::fromStdString(opened.error().message()));
        return false;
    }
    std::unique_ptr<Document> document = std::move(opened.value());
    m_autoSave->discard(); // the document it replaces was saved or its changes discarded
    if (document->robotChanges().changed)
        statusBar()->showMessage(tr("The robot changed since the project was saved: %1").arg(QString::fromStdString(document->robotChanges().summary())), 15000);
    const std::vector<Warning> warnings = document->warnings();
    // a sample is a template: it opens as an untitled copy, never to be written over
    const bool sample = isInSampleFolder(path);
    if (sample)
        document->becomeUntitledCopy();
    setDocument(std::move(document));
    addRecent(QFileInfo(path).absoluteFilePath());
    if (sample)
        statusBar()->showMessage(tr("%1 is a sample: it opened as an untitled copy, Save asks where to keep it").arg(QFileInfo(path).fileName()), 10000);
    // drawn already: the warnings (missing meshes with the reason) in a notice that does not block
    if (!warnings.empty()) {
        auto* notice = new RobotNotice(QFileInfo(path).fileName(), warnings, this);
        connect(notice, &RobotNotice::packagePathChosen, this, [this, path](const QString& folder) {
            setPackagePaths(m_packagePaths + QStringList{folder});
            if (m_document && !m_document->isModified())
                openFile(path);
        });
        notice->show();
    }
    return true;
}

void MainWindow::setDocument(std::unique_ptr<Document> document)
{
    // widgets let go of the old document before it is destroyed
    m_viewport->setDocument(nullptr);
    m_taskPanel->setDocument(nullptr);
    m_jointPanel->setDocument(nullptr);
    m_robotPanel->setDocument(nullptr);
    m_propertiesPanel->setDocument(nullptr);
    m_solverPanel->setDocument(nullptr);
    m_timelinePanel->setDocument(nullptr);
    m_curvePanel->setDocument(nullptr);
    m_analysis->setDocument(nullptr);
    m_autoSave->setDocument(nullptr);
    m_document = std::move(document);
    Document* current = m_document.get();
    m_viewport->setDocument(current);
    m_taskPanel->setDocument(current);
    m_jointPanel->setDocument(current);
    m_robotPanel->setDocument(current);
    m_propertiesPanel->setDocument(current);
    m_solverPanel->setDocument(current);
    m_timelinePanel->setDocument(current);
    m_curvePanel->setDocument(current);
    m_analysis->setDocument(current);
    m_autoSave->setDocument(current);
    m_viewport->setGhosts({});
    m_viewport->setPaths({});
    if (current) {
        connect(current, &Document::timeChanged, this, &MainWindow::updateOnionSkin);
        connect(current, &Document::clipsChanged, this, &MainWindow::updateOnionSkin);
        connect(current, &Document::selectionChanged, this, &MainWindow::updateOnionSkin);
        connect(current, &Document::message, this, [this](const QString& text) { statusBar()->showMessage(text, 8000); });
        QUndoStack* undo = current->undoStack();
        connect(undo, &QUndoStack::cleanChanged, this, &MainWindow::updateTitle);
        connect(undo, &QUndoStack::canUndoChanged, m_undoAction, &QAction::setEnabled);
        connect(undo, &QUndoStack::canRedoChanged, m_redoAction, &QAction::setEnabled);
        connect(undo, &QUndoStack::undoTextChanged, this, [this](const QString& text) { m_undoAction->setText(tr("&Undo %1").arg(text)); });
        connect(undo, &QUndoStack::redoTextChanged, this, [this](const QString& text) { m_redoAction->setText(tr("&Redo %1").arg(text)); });
        connect(current, &Document::fileChanged, this, &MainWindow::updateTitle);
        m_undoAction->setEnabled(undo->canUndo());
        m_redoAction->setEnabled(undo->canRedo());
    }
    updateTitle();
}

bool MainWindow::save()
{
    if (!m_document)
        return false;
    if (m_document->filePath().isEmpty())
        return saveAs();
    if (auto error = m_document->save()) {
        showError(tr("Cannot save"), QString::fromStdString(error->message()));
        return false;
    }
    m_autoSave->discard();
    statusBar()->showMessage(tr("Saved %1").arg(m_document->filePath()), 4000);
    return true;
}

bool MainWindow::saveAs(const QString& path)
{
    if (!m_document)
        return false;
    QString target = path;
    if (target.isEmpty())
        target = QFileDialog::getSaveFileName(this, tr("Save project"),
                                              m_document->filePath().isEmpty() ? writableFolderFor(QString()) : m_document->filePath(),
                                              tr("Marionette projects (*.marionette)"));
    if (target.isEmpty())
        return false;
    if (!target.endsWith(QLatin1String(".marionette")))
        target += QLatin1String(".marionette");
    m_autoSave->discard(); // the recovery file of the old name
    if (auto error = m_document->save(target)) {
        showError(tr("Cannot save"), QString::fromStdString(error->message()));
        return false;
    }
    addRecent(m_document->filePath());
    return true;
}

bool MainWindow::confirmDiscard()
{
    if (!m_document || !m_document->isModified())
        return true;
    const auto answer = QMessageBox::question(this, tr("Unsaved changes"), tr("Save the changes to %1?").arg(m_document->displayName()),
                                              QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    if (answer == QMessageBox::Save)
        return save();
    return answer == QMessageBox::Discard;
}

void MainWindow::updateTitle()
{
    setWindowTitle(m_document ? QStringLiteral("%1[*] — Marionette").arg(m_document->displayName()) : QStringLiteral("Marionette"));
    setWindowModified(m_document && m_document->isModified());
}

void MainWindow::showError(const QString& title, const QString& text)
{
    QMessageBox box(QMessageBox::Warning, title, text, QMessageBox::Ok, this);
    box.setObjectName(QStringLiteral("errorDialog"));
    box.exec();
}

void MainWindow::addRecent(const QString& path)
{
    QSettings settings;
    QStringList recent = settings.value(QStringLiteral("recentFiles")).toStringList();
    recent.removeAll(path);
    recent.prepend(path);
    while (recent.size() > MaxRecentFiles)
        recent.removeLast();
    settings.setValue(QStringLiteral("recentFiles"), recent);
    updateRecentMenu();
}

void MainWindow::updateRecentMenu()
{
    m_recentMenu->clear();
    const QStringList recent = QSettings().value(QStringLiteral("recentFiles")).toStringList();
    for (const QString& path : recent)
        m_recentMenu->addAction(QFileInfo(path).fileName(), this, [this, path] { openFile(path); })->setToolTip(path);
    m_recentMenu->setEnabled(!recent.isEmpty());
}

// ---- window events --------------------------------------------------------------------------

void MainWindow::closeEvent(QCloseEvent* event)
{
    if (!confirmDiscard()) {
        event->ignore();
        return;
    }
    QSettings settings;
    settings.setValue(QStringLiteral("geometry"), saveGeometry());
    settings.setValue(QStringLiteral("windowState"), saveState());
    m_timelinePanel->playback()->pause();
    m_autoSave->discard(); // a clean exit leaves nothing to recover
    event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event)
{
    if (event->mimeData()->hasUrls())
        event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event)
{
    const QList<QUrl> urls = event->mimeData()->urls();
    if (!urls.isEmpty() && urls.first().isLocalFile()) {
        event->acceptProposedAction();
        const QString path = urls.first().toLocalFile();
        QMetaObject::invokeMethod(this, [this, path] { openFile(path); }, Qt::QueuedConnection);
    }
}

bool MainWindow::offerRecovery()
{
    bool restored = false;
    for (const QString& file : AutoSave::pendingRecoveries()) {
        const QString original = AutoSave::originalOf(file);
        const QString name = original.isEmpty() ? tr("an untitled project") : QFileInfo(original).fileName();
        QMessageBox box(QMessageBox::Question, tr("Recover unsaved work"),
                        tr("Marionette did not close cleanly last time. A recovery copy of %1 from %2 is there.\n\nRecover it?")
                            .arg(name, QFileInfo(file).lastModified().toString(QStringLiteral("yyyy-MM-dd hh:mm:ss"))),
                        QMessageBox::NoButton, this);
        box.setObjectName(QStringLiteral("recoveryDialog"));
        QPushButton* recover = box.addButton(tr("Recover"), QMessageBox::AcceptRole);
        QPushButton* discard = box.addButton(tr("Discard"), QMessageBox::DestructiveRole);
        box.addButton(tr("Later"), QMessageBox::RejectRole);
        box.setDefaultButton(recover);
        box.setDetailedText(file);
        box.exec();
        if (box.clickedButton() == discard) {
            AutoSave::forget(file);
            continue;
        }
        if (box.clickedButton() != recover || restored)
            continue;
        auto opened = Document::open(file, m_packagePaths);
        if (!opened) {
            showError(tr("Cannot recover %1").arg(name), QString::fromStdString(opened.error().message()));
            continue;
        }
        std::unique_ptr<Document> document = std::move(opened.value());
        document->adoptRecovered(original);
        setDocument(std::move(document));
        // the copy stays until the work is saved or discarded; from now on it is this document's
        AutoSave::forget(file);
        m_autoSave->writeNow();
        statusBar()->showMessage(tr("Recovered %1: save it to keep the changes").arg(name), 10000);
        restored = true;
    }
    return restored;
}

} // namespace marionette::editor
