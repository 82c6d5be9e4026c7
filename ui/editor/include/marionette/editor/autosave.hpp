#pragma once
// Autosave and recovery. Every interval (60 s unless the settings say otherwise) and after a
// burst of edits, the open document is written to a recovery file with the same atomic save as
// a project: beside the project as `.NAME.marionette.recovery`, or in the application data
// folder for an untitled project. The user's project itself is written only by an explicit save.
// A clean exit, a save or closing the document removes its recovery file. Each window holds a
// lock file (QLockFile) while it lives, named in its recovery files: a file whose window still
// holds its lock is live work of another window; the others are what a crash left behind.

#include <QObject>
#include <QString>
#include <QStringList>
#include <QTimer>

#include <memory>
#include <optional>

class QLockFile;

namespace marionette {
struct Error;
}

namespace marionette::editor {

class Document;

class AutoSave : public QObject {
    Q_OBJECT
public:
    explicit AutoSave(QObject* parent = nullptr);
    ~AutoSave() override;

    void setDocument(Document* document); // the previous document's recovery file stays
    // Seconds between autosaves (settings key "autosave/interval_s"); 0 turns the timer off.
    void setInterval(int seconds);
    int interval() const { return m_intervalSeconds; }
    // Edits in a burst, and the quiet (ms) after which a burst is written.
    void setBurst(int edits, int quietMs);

    // Where the current document's recovery file goes.
    QString recoveryPath() const;
    // Writes the recovery file now (when the document has unsaved changes).
    std::optional<Error> writeNow();
    // Removes the current document's recovery file.
    void discard();

    // Recovery files a crashed window left behind (most recent first; a live window's are not
    // among them), and the project each one belongs to (empty for an untitled project).
    static QStringList pendingRecoveries();
    // Whether the window that wrote a recovery file still runs (holds its lock).
    static bool ownerIsAlive(const QString& recoveryFile);
    QString lockPath() const { return m_lockPath; }
    static QString originalOf(const QString& recoveryFile);
    static QString recoveryFolder();
    static void forget(const QString& recoveryFile); // deletes it and its listing

signals:
    void written(const QString& path);
    void failed(const QString& message); // a recovery copy could not be written (the file, the reason)

private:
    void edited();
    void remember(const QString& path, bool live);

    Document* m_document = nullptr;
    QTimer m_timer;
    QTimer m_quiet;
    int m_intervalSeconds = 60;
    int m_burstEdits = 20;
    int m_editsSinceWrite = 0;
    QString m_written; // the recovery file written for the current document
    QString m_lockPath;
    std::unique_ptr<QLockFile> m_lock;
};

} // namespace marionette::editor
