#pragma once
// Autosave and recovery. Every interval (60 s unless the settings say otherwise) and after a
// burst of edits, the open document is written to a recovery file with the same atomic save as
// a project: beside the project as `.NAME.marionette.recovery`, or in the application data
// folder for an untitled project. The user's project itself is written only by an explicit save.
// A clean exit, a save or closing the document removes its recovery file; the files still
// listed at the next start are what a crash left behind.

#include <QObject>
#include <QString>
#include <QStringList>
#include <QTimer>

#include <optional>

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

    // Recovery files an earlier run left behind (most recent first), and the project each one
    // belongs to (empty for an untitled project).
    static QStringList pendingRecoveries();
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
};

} // namespace marionette::editor
