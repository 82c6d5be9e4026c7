#pragma once
// The timeline dock: the clips of the project, a time ruler to scrub, the current clip's keys as
// markers (select, box-select, drag, copy, paste, duplicate, delete, interpolation and space from
// the context menu), the feasibility check's violations as red intervals, and playback (play,
// pause, stop, loop or ping-pong, speed, step by frame or key, a play range).
//
// Times are clip times in seconds; the grid is the clip's frame rate. Every key edit is an undo
// command of the document; scrubbing and playback only move the current time.

#include <marionette/motion.hpp>

#include <QElapsedTimer>
#include <QTimer>
#include <QString>
#include <QWidget>

#include <optional>
#include <string>
#include <vector>

class QAction;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QMenu;
class QToolButton;

namespace marionette::editor {

class ClipAnalysis;
class Document;

// Plays the current clip by moving the document's time.
class Playback : public QObject {
    Q_OBJECT
public:
    enum class Mode { Once, Loop, PingPong };
    explicit Playback(QObject* parent = nullptr);
    void setDocument(Document* document);

    bool isPlaying() const { return m_timer.isActive(); }
    void play();
    void pause();
    void togglePlay() { isPlaying() ? pause() : play(); }
    void stop(); // pauses and returns to the start of the play range

    Mode mode() const { return m_mode; }
    void setMode(Mode mode) { m_mode = mode; }
    double speed() const { return m_speed; } // preview speed, 0.1× … 2×, on top of the clip's own
    void setSpeed(double speed);
    // The play range, s of clip time; unset plays the whole clip.
    std::optional<std::pair<double, double>> range() const { return m_range; }
    void setRange(std::optional<std::pair<double, double>> range);
    double rangeStart() const;
    double rangeEnd() const;

    // One frame of the clip's grid, or to the previous/next key.
    void stepFrame(int frames);
    void stepKey(int direction);
    // Advances playback by `seconds` of wall-clock time (what the timer does each tick).
    void advance(double seconds);

signals:
    void stateChanged();

private:
    void tick();
    Document* m_document = nullptr;
    QTimer m_timer;
    QElapsedTimer m_clock;
    Mode m_mode = Mode::Loop;
    double m_speed = 1.0;
    int m_direction = 1;
    double m_time = 0.0; // unquantised playback position, s of clip time
    std::optional<std::pair<double, double>> m_range;
};

// The ruler, key markers, segments and violations of the current clip.
class TimelineView : public QWidget {
    Q_OBJECT
public:
    explicit TimelineView(QWidget* parent = nullptr);
    void setDocument(Document* document);
    void setAnalysis(ClipAnalysis* analysis);
    void setPlayback(Playback* playback);

    // Geometry, for drawing and for tests: clip time ↔ widget x, and where a key's marker is.
    double xOfTime(double time) const;
    double timeOfX(double x) const;
    QPointF keyPosition(const std::string& keyId) const;
    int keyTrackY() const;
    int rulerHeight() const { return 22; }
    // The ruler's labels: widget x and text, in seconds of playback (clip time / speed).
    std::vector<std::pair<double, QString>> rulerLabels() const;
    // Clip time snapped to the clip's frame grid.
    double snap(double time) const;

    // Edits on the selected keys (also in the context menu and on keys).
    void copyKeys();
    void pasteKeys();
    void duplicateKeys();
    void deleteKeys();
    QMenu* contextMenuAt(const QPoint& position); // built for `position`; the caller shows it

    QSize sizeHint() const override { return {800, 96}; }
    QSize minimumSizeHint() const override { return {200, 80}; }

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void contextMenuEvent(QContextMenuEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    bool event(QEvent* event) override; // tooltips of violations

private:
    enum class Gesture { None, Scrub, MoveKeys, BoxSelect };
    std::string keyAt(const QPointF& position) const;
    const Clip* clip() const;

    Document* m_document = nullptr;
    ClipAnalysis* m_analysis = nullptr;
    Playback* m_playback = nullptr;
    Gesture m_gesture = Gesture::None;
    QPointF m_pressPosition;
    QPointF m_lastPosition;
    double m_pressTime = 0.0;
    double m_movedBy = 0.0; // s, applied so far in this key drag
    std::string m_pressKey;
    std::vector<Keyframe> m_clipboard;
};

class FlowLayout;

// The timeline dock: its controls, in groups that wrap to fit the dock's width, above the track.
class TimelinePanel : public QWidget {
    Q_OBJECT
public:
    explicit TimelinePanel(QWidget* parent = nullptr);
    void setDocument(Document* document);
    void setAnalysis(ClipAnalysis* analysis);

    TimelineView* view() const { return m_view; }
    Playback* playback() const { return m_playback; }
    QComboBox* clipBox() const { return m_clips; }
    QToolButton* fixTimingButton() const { return m_fix; }
    QAction* fixTimingAction() const { return m_fixAction; } // shown when the clip is too fast
    QToolButton* newClipButton() const { return m_newClip; }
    QWidget* controls() const { return m_controls; }

    // Applies the feasibility check's time-scaling fix to the current clip (one undo entry).
    void fixTiming();
    // A new clip named "clip", "clip 2", … with one key of the current pose (the + button).
    void newClip();

private:
    void refreshClips();
    void refreshTime();
    void refreshFeasibility();

    Document* m_document = nullptr;
    ClipAnalysis* m_analysis = nullptr;
    Playback* m_playback = nullptr;
    TimelineView* m_view = nullptr;
    QWidget* m_controls = nullptr;
    FlowLayout* m_flow = nullptr;
    QComboBox* m_clips = nullptr;
    QToolButton* m_newClip = nullptr;
    QToolButton* m_play = nullptr;
    QComboBox* m_mode = nullptr;
    QComboBox* m_speed = nullptr;
    QDoubleSpinBox* m_duration = nullptr;
    QDoubleSpinBox* m_frameRate = nullptr;
    QDoubleSpinBox* m_clipSpeed = nullptr;
    QCheckBox* m_autoKey = nullptr;
    QLabel* m_time = nullptr;
    QLabel* m_verdict = nullptr;
    QToolButton* m_fix = nullptr;
    QAction* m_fixAction = nullptr;
    bool m_updating = false;
};

} // namespace marionette::editor
