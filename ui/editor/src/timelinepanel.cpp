// The timeline dock: the clip's controls (clips, transport, timing, keying, the feasibility
// verdict and its fix) above the track.
#include "marionette/editor/timeline.hpp"

#include "marionette/editor/analysis.hpp"
#include "marionette/editor/document.hpp"
#include "marionette/editor/wording.hpp"

#include "flowlayout.hpp"

#include <marionette/solver.hpp>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFutureWatcher>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QMenu>
#include <QProgressDialog>
#include <QStyle>
#include <QAction>
#include <QToolButton>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <cmath>

namespace marionette::editor {

// ---- the panel ------------------------------------------------------------------------------

TimelinePanel::TimelinePanel(QWidget* parent) : QWidget(parent), m_playback(new Playback(this)), m_view(new TimelineView(this))
{
    setObjectName(QStringLiteral("timelinePanel"));
    m_view->setPlayback(m_playback);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 2, 4, 2);
    layout->setSpacing(2);
    // the controls in groups that wrap onto a second row in a narrow dock: all of them stay in view
    m_controls = new QWidget(this);
    m_controls->setObjectName(QStringLiteral("timelineControls"));
    m_flow = new FlowLayout(m_controls, 8);
    layout->addWidget(m_controls);
    layout->addWidget(m_view, 1);

    const auto group = [this] {
        auto* box = new QWidget(m_controls);
        auto* row = new QHBoxLayout(box);
        row->setContentsMargins(0, 0, 0, 0);
        row->setSpacing(2);
        m_flow->addWidget(box);
        return row;
    };
    const auto button = [this](QHBoxLayout* row, const QString& text, const QString& tip, QStyle::StandardPixmap icon, auto&& slot) {
        auto* b = new QToolButton(this);
        b->setText(text);
        b->setToolTip(tip);
        if (icon != QStyle::SP_CustomBase) {
            b->setIcon(style()->standardIcon(icon));
            b->setIconSize(QSize(16, 16));
        } else {
            b->setToolButtonStyle(Qt::ToolButtonTextOnly);
        }
        b->setAutoRaise(true);
        connect(b, &QToolButton::clicked, this, slot);
        row->addWidget(b);
        return b;
    };

    // clips
    QHBoxLayout* clips = group();
    m_clips = new QComboBox(this);
    m_clips->setObjectName(QStringLiteral("clipBox"));
    m_clips->setMinimumContentsLength(10);
    m_clips->setToolTip(tr("The clip shown on the timeline"));
    clips->addWidget(m_clips);
    connect(m_clips, &QComboBox::activated, this, [this](int index) {
        if (m_document && index >= 0)
            m_document->setCurrentClip(m_clips->itemData(index).toString().toStdString());
    });
    m_newClip = button(clips, QStringLiteral("+"), tr("New clip: one key of the current pose at 0 s"), QStyle::SP_CustomBase, [this] { newClip(); });
    m_newClip->setObjectName(QStringLiteral("newClip"));
    auto* clipMenu = new QMenu(this);
    clipMenu->addAction(tr("New Clip…"), this, [this] {
        bool ok = false;
        const QString name = QInputDialog::getText(this, tr("New clip"), tr("Name:"), QLineEdit::Normal, tr("clip"), &ok);
        if (ok && m_document)
            m_document->addClip(name.toStdString());
    });
    clipMenu->addAction(tr("Rename Clip…"), this, [this] {
        const Clip* clip = m_document ? m_document->currentClip() : nullptr;
        if (!clip)
            return;
        bool ok = false;
        const QString name = QInputDialog::getText(this, tr("Rename clip"), tr("Name:"), QLineEdit::Normal, QString::fromStdString(clip->name), &ok);
        if (ok && !name.isEmpty())
            m_document->renameClip(clip->id, name.toStdString());
    });
    clipMenu->addAction(tr("Duplicate Clip"), this, [this] {
        if (const Clip* clip = m_document ? m_document->currentClip() : nullptr)
            m_document->duplicateClip(clip->id);
    });
    clipMenu->addAction(tr("Delete Clip"), this, [this] {
        if (const Clip* clip = m_document ? m_document->currentClip() : nullptr)
            m_document->removeClip(clip->id);
    });
    auto* clipButton = new QToolButton(this);
    clipButton->setText(tr("Clip"));
    clipButton->setToolTip(tr("Add, rename, duplicate or delete clips"));
    clipButton->setMenu(clipMenu);
    clipButton->setPopupMode(QToolButton::InstantPopup);
    clipButton->setAutoRaise(true);
    clipButton->setToolButtonStyle(Qt::ToolButtonTextOnly);
    clips->addWidget(clipButton);

    // transport
    QHBoxLayout* transport = group();
    button(transport, tr("Start"), tr("Stop and go to the start of the play range (Shift+Space)"), QStyle::SP_MediaSkipBackward, [this] { m_playback->stop(); });
    button(transport, tr("Previous key"), tr("Previous key ([)"), QStyle::SP_MediaSeekBackward, [this] { m_playback->stepKey(-1); });
    button(transport, tr("Previous frame"), tr("Previous frame (,)"), QStyle::SP_ArrowLeft, [this] { m_playback->stepFrame(-1); });
    m_play = button(transport, tr("Play"), tr("Play or pause (Space)"), QStyle::SP_MediaPlay, [this] { m_playback->togglePlay(); });
    m_play->setObjectName(QStringLiteral("playButton"));
    button(transport, tr("Next frame"), tr("Next frame (.)"), QStyle::SP_ArrowRight, [this] { m_playback->stepFrame(1); });
    button(transport, tr("Next key"), tr("Next key (])"), QStyle::SP_MediaSeekForward, [this] { m_playback->stepKey(1); });
    m_mode = new QComboBox(this);
    m_mode->addItem(tr("Once"), int(Playback::Mode::Once));
    m_mode->addItem(tr("Loop"), int(Playback::Mode::Loop));
    m_mode->addItem(tr("Ping-pong"), int(Playback::Mode::PingPong));
    m_mode->setCurrentIndex(1);
    m_mode->setToolTip(tr("What playback does at the end of the play range"));
    transport->addWidget(m_mode);
    connect(m_mode, &QComboBox::activated, this, [this](int index) { m_playback->setMode(Playback::Mode(m_mode->itemData(index).toInt())); });
    m_speed = new QComboBox(this);
    for (const double speed : {0.1, 0.25, 0.5, 1.0, 1.5, 2.0})
        m_speed->addItem(QStringLiteral("%1×").arg(speed), speed);
    m_speed->setCurrentIndex(3);
    m_speed->setToolTip(tr("Preview speed (on top of the clip's own speed factor)"));
    transport->addWidget(m_speed);
    connect(m_speed, &QComboBox::activated, this, [this](int index) { m_playback->setSpeed(m_speed->itemData(index).toDouble()); });

    // keying
    QHBoxLayout* keying = group();
    button(keying, tr("Key"), tr("Key the current pose and targets at the current time (K)"), QStyle::SP_CustomBase, [this] {
        if (m_document)
            m_document->addKey(m_view->snap(m_document->currentTime()));
    })->setObjectName(QStringLiteral("keyButton"));
    m_autoKey = new QCheckBox(tr("Auto-key"), this);
    m_autoKey->setObjectName(QStringLiteral("autoKey"));
    m_autoKey->setToolTip(tr("Posing at a time without a key adds one there; otherwise posing edits the selected key"));
    keying->addWidget(m_autoKey);
    connect(m_autoKey, &QCheckBox::toggled, this, [this](bool on) {
        if (m_document)
            m_document->setAutoKey(on);
    });

    // the clip's timing: length in clip time, grid, and its own speed (what Fix timing changes)
    QHBoxLayout* timing = group();
    m_duration = new QDoubleSpinBox(this);
    m_duration->setObjectName(QStringLiteral("clipDuration"));
    m_duration->setRange(0.01, 3600);
    m_duration->setDecimals(3);
    m_duration->setSuffix(QStringLiteral(" s"));
    m_duration->setToolTip(tr("Clip duration, seconds of clip time (at speed ×1)"));
    m_duration->setKeyboardTracking(false);
    timing->addWidget(m_duration);
    m_frameRate = new QDoubleSpinBox(this);
    m_frameRate->setObjectName(QStringLiteral("clipFrameRate"));
    m_frameRate->setRange(1, 1000);
    m_frameRate->setDecimals(2);
    m_frameRate->setSuffix(QStringLiteral(" fps"));
    m_frameRate->setToolTip(tr("Frame rate of the timeline's grid, frames per second"));
    m_frameRate->setKeyboardTracking(false);
    timing->addWidget(m_frameRate);
    m_clipSpeed = new QDoubleSpinBox(this);
    m_clipSpeed->setObjectName(QStringLiteral("clipSpeed"));
    m_clipSpeed->setRange(0.01, 100);
    m_clipSpeed->setDecimals(3);
    m_clipSpeed->setSingleStep(0.1);
    m_clipSpeed->setPrefix(QStringLiteral("×"));
    m_clipSpeed->setToolTip(tr("The clip's speed: it plays in its duration divided by this (Fix timing lowers it)"));
    m_clipSpeed->setKeyboardTracking(false);
    timing->addWidget(m_clipSpeed);
    const auto applyTiming = [this] {
        const Clip* clip = m_document && !m_updating ? m_document->currentClip() : nullptr;
        if (clip)
            m_document->setClipTiming(clip->id, m_duration->value(), m_frameRate->value(), m_clipSpeed->value(), clip->loop);
    };
    connect(m_duration, &QDoubleSpinBox::valueChanged, this, applyTiming);
    connect(m_frameRate, &QDoubleSpinBox::valueChanged, this, applyTiming);
    connect(m_clipSpeed, &QDoubleSpinBox::valueChanged, this, applyTiming);

    // where the time is, in playback seconds and frames (refreshTime keeps its width steady)
    m_time = new QLabel(this);
    m_time->setObjectName(QStringLiteral("timeReadout"));
    group()->addWidget(m_time);

    // the feasibility verdict and its fix
    QHBoxLayout* feasibility = group();
    m_verdict = new QLabel(this);
    m_verdict->setObjectName(QStringLiteral("feasibilityVerdict"));
    m_verdict->setMinimumWidth(fontMetrics().horizontalAdvance(tr("✗ %n violation(s)", nullptr, 99)));
    feasibility->addWidget(m_verdict);
    m_fix = button(feasibility, tr("Fix timing"), tr("Slow the clip down uniformly until every velocity and acceleration limit holds"),
                   QStyle::SP_CustomBase, [this] { fixTiming(); });
    m_fix->setObjectName(QStringLiteral("fixTiming"));
    m_fixAction = new QAction(tr("Fix timing"), this);
    connect(m_fixAction, &QAction::changed, m_fix, [this] {
        m_fix->setVisible(m_fixAction->isVisible());
    });
    connect(m_fixAction, &QAction::triggered, this, &TimelinePanel::fixTiming);
    m_fixAction->setVisible(false);
    m_fix->setVisible(false);

    connect(m_playback, &Playback::stateChanged, this, [this] {
        m_play->setIcon(style()->standardIcon(m_playback->isPlaying() ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
        m_play->setText(m_playback->isPlaying() ? tr("Pause") : tr("Play"));
    });
}

void TimelinePanel::newClip()
{
    if (!m_document)
        return;
    // a fresh name: "clip", "clip 2", …
    QString name = tr("clip");
    for (int n = 2; std::any_of(m_document->clips().begin(), m_document->clips().end(), [&](const Clip& c) { return QString::fromStdString(c.name) == name; }); ++n)
        name = tr("clip %1").arg(n);
    m_document->addClip(name.toStdString());
}

void TimelinePanel::setDocument(Document* document)
{
    if (m_document)
        disconnect(m_document, nullptr, this, nullptr);
    m_document = document;
    m_playback->setDocument(document);
    m_view->setDocument(document);
    if (m_document) {
        connect(m_document, &Document::clipsChanged, this, &TimelinePanel::refreshClips);
        connect(m_document, &Document::timeChanged, this, &TimelinePanel::refreshTime);
        connect(m_document, &Document::timeChanged, this, &TimelinePanel::refreshClips);
        m_document->setAutoKey(m_autoKey->isChecked());
    }
    refreshClips();
    refreshTime();
    refreshFeasibility();
}

void TimelinePanel::setAnalysis(ClipAnalysis* analysis)
{
    m_analysis = analysis;
    m_view->setAnalysis(analysis);
    connect(analysis, &ClipAnalysis::finished, this, &TimelinePanel::refreshFeasibility);
    connect(analysis, &ClipAnalysis::started, this, &TimelinePanel::refreshFeasibility);
}

void TimelinePanel::refreshClips()
{
    m_updating = true;
    m_clips->clear();
    const Clip* current = m_document ? m_document->currentClip() : nullptr;
    if (m_document) {
        for (const Clip& clip : m_document->clips())
            m_clips->addItem(QString::fromStdString(clip.name), QString::fromStdString(clip.id));
    }
    if (current) {
        m_clips->setCurrentIndex(m_clips->findData(QString::fromStdString(current->id)));
        m_duration->setValue(current->duration);
        m_frameRate->setValue(current->frameRate);
        m_clipSpeed->setValue(current->speed);
    }
    m_duration->setEnabled(current);
    m_frameRate->setEnabled(current);
    m_clipSpeed->setEnabled(current);
    m_updating = false;
    refreshTime();
}

void TimelinePanel::refreshTime()
{
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    if (!clip) {
        m_time->setText(tr("no clip"));
        return;
    }
    // what playing shows: seconds and frames of playback, so a slowed clip reads longer
    const double t = m_document->currentTime() / clip->speed;
    const double end = clip->playbackDuration();
    // as wide as the clip's end needs, so that playing never re-wraps the controls
    const QString widest = tr("%1 s of %2 s · frame %3 / %4").arg(end, 0, 'f', 2).arg(end, 0, 'f', 2).arg(std::lround(end * clip->frameRate)).arg(std::lround(end * clip->frameRate));
    if (const int width = m_time->fontMetrics().horizontalAdvance(widest); m_time->minimumWidth() != width)
        m_time->setMinimumWidth(width);
    m_time->setText(tr("%1 s of %2 s · frame %3 / %4")
                        .arg(t, 0, 'f', 2)
                        .arg(end, 0, 'f', 2)
                        .arg(std::lround(t * clip->frameRate))
                        .arg(std::lround(end * clip->frameRate)));
    m_time->setToolTip(clip->speed == 1.0 ? tr("Playback time of the clip")
                                          : tr("Playback time: the clip's %1 s of clip time play at speed ×%2")
                                                .arg(clip->duration, 0, 'f', 3)
                                                .arg(clip->speed, 0, 'g', 4));
}

void TimelinePanel::refreshFeasibility()
{
    const auto latest = m_analysis ? m_analysis->latest() : nullptr;
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    m_fixAction->setVisible(false);
    if (!clip || !latest || latest->clipId != clip->id) {
        m_verdict->setText(clip ? tr("checking…") : QString());
        return;
    }
    const QString stale = m_analysis->isCurrent() ? QString() : tr(" (checking…)");
    if (!latest->error.empty()) {
        m_verdict->setText(tr("cannot bake") + stale);
        m_verdict->setToolTip(QString::fromStdString(latest->error));
        return;
    }
    const FeasibilityReport& report = latest->report;
    if (report.feasible()) {
        m_verdict->setText(tr("✓ feasible") + stale);
        m_verdict->setToolTip(tr("Every joint, velocity, acceleration, balance, loop and task check holds at %1 Hz").arg(report.rate));
    } else {
        m_verdict->setText(tr("✗ %n violation(s)", nullptr, int(report.violations.size())) + stale);
        QStringList lines;
        for (const Violation& v : report.violations)
            lines << violationText(v, &m_document->authoredStack(), &m_document->model());
        m_verdict->setToolTip(lines.join(QLatin1Char('\n')));
        m_fixAction->setVisible(report.timingFactor > 1.0 + 1e-9);
    }
}

void TimelinePanel::fixTiming()
{
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    if (!clip)
        return;
    // the fix re-bakes a few times: in a worker, with a progress dialog that can cancel it
    auto cancel = std::make_shared<std::atomic<bool>>(false);
    auto model = m_document->modelPointer();
    const Project project = m_document->project();
    const Clip copy = *clip;
    QProgressDialog progress(tr("Scaling the time of '%1'…").arg(QString::fromStdString(clip->name)), tr("Cancel"), 0, 0, this);
    progress.setWindowModality(Qt::WindowModal);
    progress.setMinimumDuration(300);
    QFutureWatcher<std::optional<double>> watcher;
    connect(&progress, &QProgressDialog::canceled, this, [cancel] { *cancel = true; });
    connect(&watcher, &QFutureWatcher<std::optional<double>>::finished, &progress, &QProgressDialog::reset);
    watcher.setFuture(QtConcurrent::run([project, model, copy, cancel]() -> std::optional<double> {
        Clip scaled = copy;
        Solver solver(model);
        BakeOptions options;
        options.cancelled = [cancel] { return cancel->load(); };
        auto fix = marionette::fixTiming(project, *model, scaled, solverFunction(solver), options);
        if (!fix || *cancel)
            return std::nullopt;
        return scaled.speed;
    }));
    progress.exec();
    watcher.waitForFinished();
    const std::optional<double> speed = watcher.result();
    if (speed && *speed != copy.speed)
        m_document->setClipSpeed(copy.id, *speed, tr("Fix timing (speed ×%1)").arg(*speed, 0, 'g', 4));
}

} // namespace marionette::editor
