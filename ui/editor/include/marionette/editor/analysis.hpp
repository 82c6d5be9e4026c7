#pragma once
// The current clip, baked and checked in the background after edits: the timeline paints its
// feasibility violations, the curve view draws its solved segments, the viewport its ghosts and
// effector paths. A worker thread bakes a copy of the project, so the window never waits; a
// result is tagged with the document revision it was made from, and a newer edit cancels it.
// The check is `marionette-cli check`'s: self-collisions among the project's checked link pairs
// included, and the clip baked with avoidance when the project asks for it, so that the verdict
// the timeline shows is the one the command line and the export give.

#include <marionette/bake.hpp>
#include <marionette/feasibility.hpp>

#include <QFutureWatcher>
#include <QObject>
#include <QTimer>

#include <atomic>
#include <memory>
#include <string>

namespace marionette::editor {

class Document;

struct ClipAnalysisResult {
    std::string clipId;
    int revision = -1;   // Document::revision() it was made from
    BakedClip baked;     // at the project's export rate
    FeasibilityReport report;
    std::string error;   // why the clip could not be baked; empty on success
    double seconds = 0.0; // s, wall-clock time of the bake and check
};

class ClipAnalysis : public QObject {
    Q_OBJECT

public:
    explicit ClipAnalysis(QObject* parent = nullptr);
    ~ClipAnalysis() override; // cancels and waits for the worker

    void setDocument(Document* document); // null clears
    // ms of quiet after an edit before the check starts (a burst of edits runs it once)
    void setDelay(int milliseconds) { m_delay.setInterval(milliseconds); }

    // The newest finished result, or null.
    std::shared_ptr<const ClipAnalysisResult> latest() const { return m_latest; }
    // Whether the newest result belongs to the document's current clip and revision.
    bool isCurrent() const;
    bool isRunning() const { return m_watcher.isRunning(); }
    // Starts a check now (cancelling a running one).
    void runNow();
    // Runs events until a current result is there; false after `timeoutMs`.
    bool waitForCurrent(int timeoutMs = 30000);

signals:
    void started();
    void finished(); // latest() changed

private:
    void schedule();
    void collect();

    Document* m_document = nullptr;
    QTimer m_delay;
    QFutureWatcher<std::shared_ptr<ClipAnalysisResult>> m_watcher;
    std::shared_ptr<std::atomic<bool>> m_cancel;
    std::shared_ptr<const ClipAnalysisResult> m_latest;
    bool m_pending = false; // an edit came while the worker ran
    struct Collisions;
    std::shared_ptr<Collisions> m_collisions; // the self-collision model, built once per robot and settings
};

} // namespace marionette::editor
