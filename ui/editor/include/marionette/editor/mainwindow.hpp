#pragma once
// The editor's main window: the viewport in the middle, docks for the robot tree, the task
// stack, the joints, the selection's properties and the solver status; menus, a toolbar, a
// status bar and keyboard shortcuts. It owns the open document.

#include <marionette/posing.hpp>

#include <QMainWindow>
#include <QStringList>

#include <memory>

class QAction;
class QLabel;
class QMenu;
class QProgressBar;
class QToolButton;

namespace marionette::editor {

class AutoSave;
class ClipAnalysis;
class CurvePanel;
class Document;
class JointPanel;
class TimelinePanel;
class PropertiesPanel;
class RobotTreePanel;
class SolverPanel;
class TaskPanel;
class Viewport;

class MainWindow : public QMainWindow {
    Q_OBJECT

public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    // Opens a project or a URDF; on failure a dialog names the cause and the open document
    // stays as it was. Returns whether the file was opened.
    bool openFile(const QString& path);
    bool save();
    bool saveAs(const QString& path = QString());
    // Asks to save unsaved changes; false when the user cancels.
    bool confirmDiscard();

    Document* document() const { return m_document.get(); }
    Viewport* viewport() const { return m_viewport; }
    TaskPanel* taskPanel() const { return m_taskPanel; }
    JointPanel* jointPanel() const { return m_jointPanel; }
    SolverPanel* solverPanel() const { return m_solverPanel; }
    TimelinePanel* timelinePanel() const { return m_timelinePanel; }
    CurvePanel* curvePanel() const { return m_curvePanel; }
    PropertiesPanel* propertiesPanel() const { return m_propertiesPanel; }
    ClipAnalysis* analysis() const { return m_analysis; }
    AutoSave* autoSave() const { return m_autoSave; }
    QStringList packagePaths() const { return m_packagePaths; }
    void setPackagePaths(const QStringList& paths);

    // The bundled sample project (installed or in the source tree), empty when absent.
    static QString sampleProject();

    // Recovery files a crash left behind: asks, for each, whether to restore it (as an unsaved
    // document belonging to its project) or discard it. Returns whether one was restored.
    bool offerRecovery();

    // Onion skin: ghosts at the neighbouring keys, or at ±N frames around the current time.
    enum class OnionSkin { Off, Keys, Frames };
    void setOnionSkin(OnionSkin mode, int frames = 3);
    void setShowPaths(bool on);
    // The export dialog on the current clip.
    void exportTrajectory();

    // Posing helpers, also on the Edit menu.
    void mirrorPose();
    void copyPose();
    void pastePose();
    void resetPose(bool restPose);
    // The viewport's context menu for `link` (−1: the background): pin, unpin, frame, select the
    // parent, add a task on the link, key or discard an unkeyed change. The caller owns it.
    QMenu* viewportMenu(int link);

protected:
    void closeEvent(QCloseEvent* event) override;
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dropEvent(QDropEvent* event) override;

private:
    void createActions();
    void createDocks();
    void setDocument(std::unique_ptr<Document> document);
    void updateTitle();
    void updateRecentMenu();
    void addRecent(const QString& path);
    void showError(const QString& title, const QString& text);
    void editMirrorMapping();
    void updateOnionSkin();
    void createAnimationMenu();

    std::unique_ptr<Document> m_document;
    Viewport* m_viewport = nullptr;
    TaskPanel* m_taskPanel = nullptr;
    JointPanel* m_jointPanel = nullptr;
    RobotTreePanel* m_robotPanel = nullptr;
    PropertiesPanel* m_propertiesPanel = nullptr;
    SolverPanel* m_solverPanel = nullptr;
    TimelinePanel* m_timelinePanel = nullptr;
    CurvePanel* m_curvePanel = nullptr;
    ClipAnalysis* m_analysis = nullptr;
    AutoSave* m_autoSave = nullptr;
    OnionSkin m_onionSkin = OnionSkin::Off;
    int m_onionFrames = 3;
    bool m_showPaths = false;
    QMenu* m_recentMenu = nullptr;
    QMenu* m_viewMenu = nullptr;
    QAction* m_undoAction = nullptr;
    QAction* m_redoAction = nullptr;
    QProgressBar* m_progress = nullptr;
    QToolButton* m_cancelLoad = nullptr;
    QLabel* m_hoverLabel = nullptr;
    QStringList m_packagePaths;
};

} // namespace marionette::editor
