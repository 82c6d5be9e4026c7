#pragma once
// The export dialog: a clip of the document baked and written as a joint trajectory (CSV with a
// JSON sidecar, ROS 2 JointTrajectory YAML, glTF, GLB or JSON) at a rate and over a range of
// playback time, with a progress bar and cancel, and a summary at the end. It goes through the
// same exportClip as `marionette-cli bake`, so the same settings write the same bytes.

#include <marionette/export.hpp>

#include <QDialog>
#include <QFutureWatcher>
#include <QTimer>

#include <atomic>
#include <memory>
#include <optional>
#include <string>

class QCheckBox;
class QComboBox;
class QDialogButtonBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;

namespace marionette::editor {

class Document;

class ExportDialog : public QDialog {
    Q_OBJECT
public:
    explicit ExportDialog(Document& document, QWidget* parent = nullptr);
    ~ExportDialog() override; // cancels a running export and waits for it

    // The settings, as the widgets hold them (tests set them the way a user would).
    void setFormat(const QString& extension); // ".csv", ".yaml", ".gltf", ".glb", ".json"
    QString format() const;
    void setClip(const std::string& clipId);
    void setRate(double hertz);
    // The playback time range, s; nullopt exports the whole clip.
    void setRange(std::optional<std::pair<double, double>> range);
    void setOutputPath(const QString& path);
    QString outputPath() const;

    // Starts the export in a worker thread; false when the settings are incomplete (the reason
    // is shown in the dialog).
    bool startExport();
    bool isRunning() const { return m_watcher.isRunning(); }
    void cancelExport();
    // Runs events until the export has finished; false after `timeoutMs`.
    bool waitForFinished(int timeoutMs = 60000);
    // After an export: whether it succeeded, and the summary or the error shown.
    bool succeeded() const { return m_succeeded; }
    QString summary() const;
    QProgressBar* progressBar() const { return m_progress; }

private:
    struct Outcome {
        std::optional<ExportSummary> summary;
        std::string error;
    };
    void updateExtension();
    void finish();

    Document& m_document;
    QComboBox* m_format = nullptr;
    QComboBox* m_clip = nullptr;
    QDoubleSpinBox* m_rate = nullptr;
    QCheckBox* m_wholeClip = nullptr;
    QDoubleSpinBox* m_from = nullptr;
    QDoubleSpinBox* m_to = nullptr;
    QLineEdit* m_path = nullptr;
    QProgressBar* m_progress = nullptr;
    QLabel* m_summary = nullptr;
    QPushButton* m_export = nullptr;
    QPushButton* m_cancel = nullptr;
    QFutureWatcher<Outcome> m_watcher;
    QTimer m_poll;
    std::shared_ptr<std::atomic<bool>> m_cancelFlag;
    std::shared_ptr<std::atomic<int>> m_done;
    std::shared_ptr<std::atomic<int>> m_total;
    bool m_succeeded = false;
};

} // namespace marionette::editor
