// The timeline's track: the ruler, the key markers and segments, the feasibility band, and the
// mouse and keyboard gestures on them.
#include "marionette/editor/timeline.hpp"

#include "marionette/editor/analysis.hpp"
#include "marionette/editor/document.hpp"
#include "marionette/editor/wording.hpp"

#include <QApplication>
#include <QContextMenuEvent>
#include <QHelpEvent>
#include <QKeyEvent>
#include <QMenu>
#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>

#include <algorithm>
#include <cmath>

namespace marionette::editor {

namespace {

constexpr double Margin = 14.0;       // px left and right of the clip
constexpr double MarkerRadius = 6.0;  // px

QString seconds(double time)
{
    return QStringLiteral("%1 s").arg(time, 0, 'f', 3);
}

QColor interpolationColor(Interpolation interpolation)
{
    switch (interpolation) {
    case Interpolation::Step: return QColor(170, 170, 170);
    case Interpolation::Linear: return QColor(90, 160, 255);
    case Interpolation::Smooth: return QColor(110, 210, 120);
    case Interpolation::MinimumJerk: return QColor(200, 130, 255);
    }
    return Qt::white;
}

QString interpolationLabel(Interpolation interpolation)
{
    switch (interpolation) {
    case Interpolation::Step: return QObject::tr("Step");
    case Interpolation::Linear: return QObject::tr("Linear");
    case Interpolation::Smooth: return QObject::tr("Smooth");
    case Interpolation::MinimumJerk: return QObject::tr("Minimum jerk");
    }
    return {};
}

} // namespace

// ---- the view -------------------------------------------------------------------------------

TimelineView::TimelineView(QWidget* parent) : QWidget(parent)
{
    setObjectName(QStringLiteral("timelineView"));
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
}

void TimelineView::setDocument(Document* document)
{
    if (m_document)
        disconnect(m_document, nullptr, this, nullptr);
    m_document = document;
    m_gesture = Gesture::None;
    if (m_document) {
        connect(m_document, &Document::clipsChanged, this, qOverload<>(&QWidget::update));
        connect(m_document, &Document::timeChanged, this, qOverload<>(&QWidget::update));
        connect(m_document, &Document::keySelectionChanged, this, qOverload<>(&QWidget::update));
        connect(m_document, &Document::unkeyedChanged, this, qOverload<>(&QWidget::update));
    }
    update();
}

void TimelineView::setAnalysis(ClipAnalysis* analysis)
{
    m_analysis = analysis;
    connect(analysis, &ClipAnalysis::finished, this, qOverload<>(&QWidget::update));
    connect(analysis, &ClipAnalysis::started, this, qOverload<>(&QWidget::update));
}

void TimelineView::setPlayback(Playback* playback)
{
    m_playback = playback;
    connect(playback, &Playback::stateChanged, this, qOverload<>(&QWidget::update));
}

const Clip* TimelineView::clip() const
{
    return m_document ? m_document->currentClip() : nullptr;
}

double TimelineView::xOfTime(double time) const
{
    const Clip* c = clip();
    const double duration = c ? c->duration : 1.0;
    return Margin + time / duration * (width() - 2 * Margin);
}

double TimelineView::timeOfX(double x) const
{
    const Clip* c = clip();
    const double duration = c ? c->duration : 1.0;
    return std::clamp((x - Margin) / std::max(1.0, width() - 2 * Margin) * duration, 0.0, duration);
}

int TimelineView::keyTrackY() const
{
    return rulerHeight() + 20;
}

QPointF TimelineView::keyPosition(const std::string& keyId) const
{
    const Clip* c = clip();
    const Keyframe* key = c ? c->findKeyframe(keyId) : nullptr;
    return key ? QPointF(xOfTime(key->time), keyTrackY()) : QPointF(-1, -1);
}

std::vector<std::pair<double, QString>> TimelineView::rulerLabels() const
{
    const Clip* c = clip();
    if (!c)
        return {};
    // seconds of playback, so that a clip slowed by Fix timing reads longer
    const double speed = c->speed > 0.0 ? c->speed : 1.0;
    const double pxPerPlaybackSecond = (width() - 2 * Margin) / c->playbackDuration();
    double step = 0.1;
    for (const double candidate : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 30.0, 60.0}) {
        step = candidate;
        if (step * pxPerPlaybackSecond >= 48)
            break;
    }
    std::vector<std::pair<double, QString>> labels;
    for (int i = 0; i * step <= c->playbackDuration() + 1e-9; ++i)
        labels.emplace_back(xOfTime(i * step * speed), QString::number(i * step, 'g', 4));
    return labels;
}

double TimelineView::snap(double time) const
{
    const Clip* c = clip();
    if (!c)
        return time;
    return std::clamp(std::round(time * c->frameRate) / c->frameRate, 0.0, c->duration);
}

std::string TimelineView::keyAt(const QPointF& position) const
{
    const Clip* c = clip();
    if (!c || std::abs(position.y() - keyTrackY()) > MarkerRadius + 3)
        return {};
    std::string best;
    double closest = MarkerRadius + 3;
    for (const Keyframe& key : c->keyframes) {
        const double distance = std::abs(position.x() - xOfTime(key.time));
        if (distance <= closest) {
            closest = distance;
            best = key.id;
        }
    }
    return best;
}

void TimelineView::paintEvent(QPaintEvent*)
{
    QPainter painter(this);
    painter.setRenderHint(QPainter::Antialiasing);
    const QPalette& colors = palette();
    painter.fillRect(rect(), colors.color(QPalette::Base));
    const Clip* c = clip();
    if (!c) {
        painter.setPen(colors.color(QPalette::PlaceholderText));
        painter.drawText(rect(), Qt::AlignCenter, tr("No clip: add one with the + button above (or Clip ▸ New Clip)"));
        return;
    }
    const int w = width(), h = height();
    const int ruler = rulerHeight();
    const int track = keyTrackY();
    const int bandTop = track + 14, bandHeight = 10;

    // play range
    if (m_playback && m_playback->range()) {
        const double x0 = xOfTime(m_playback->rangeStart()), x1 = xOfTime(m_playback->rangeEnd());
        painter.fillRect(QRectF(0, 0, x0, h), QColor(0, 0, 0, 60));
        painter.fillRect(QRectF(x1, 0, w - x1, h), QColor(0, 0, 0, 60));
    }

    // ruler: a tick every frame when there is room, labels at whole or tenth seconds
    painter.fillRect(QRect(0, 0, w, ruler), colors.color(QPalette::AlternateBase));
    painter.setPen(colors.color(QPalette::Text));
    const double pxPerSecond = (w - 2 * Margin) / c->duration;
    const double frameStep = 1.0 / c->frameRate;
    if (frameStep * pxPerSecond >= 4) {
        painter.setPen(QColor(128, 128, 128, 120));
        for (double t = 0; t <= c->duration + 1e-9; t += frameStep)
            painter.drawLine(QPointF(xOfTime(t), ruler - 4), QPointF(xOfTime(t), ruler));
    }
    painter.setPen(colors.color(QPalette::Text));
    for (const auto& [x, text] : rulerLabels()) {
        painter.drawLine(QPointF(x, ruler - 8), QPointF(x, ruler));
        painter.drawText(QPointF(x + 2, ruler - 9), text);
    }
    const double speed = c->speed > 0.0 ? c->speed : 1.0;
    if (std::abs(speed - 1.0) > 1e-9) {
        // under the feasibility band, right-aligned: the ruler's labels stay readable
        const QString caption = tr("ruler in playback seconds: %1 s of clip time play in %2 s at ×%3")
                                    .arg(c->duration, 0, 'f', 2)
                                    .arg(c->playbackDuration(), 0, 'f', 2)
                                    .arg(speed, 0, 'g', 3);
        painter.drawText(QRectF(Margin, track + 26, w - 2 * Margin, painter.fontMetrics().height()), Qt::AlignRight | Qt::AlignVCenter, caption);
    }

    // segments: a bar per segment, solid for task space, thin for joint space
    const int n = int(c->keyframes.size());
    const int segments = c->loop ? n : n - 1;
    for (int i = 0; i < segments && n > 0; ++i) {
        const Keyframe& from = c->keyframes[i];
        const double t0 = from.time;
        const double t1 = i + 1 < n ? c->keyframes[i + 1].time : c->duration;
        const QColor color = interpolationColor(from.interpolation);
        const QRectF bar(xOfTime(t0), track - (from.space == InterpolationSpace::Task ? 4 : 1.5), xOfTime(t1) - xOfTime(t0),
                         from.space == InterpolationSpace::Task ? 8 : 3);
        painter.fillRect(bar, from.space == InterpolationSpace::Task ? QColor(230, 150, 60, 170) : QColor(color.red(), color.green(), color.blue(), 170));
        if (bar.width() > 60) {
            painter.setPen(colors.color(QPalette::Text));
            QFont small = font();
            small.setPointSizeF(std::max(6.0, small.pointSizeF() - 2));
            painter.setFont(small);
            painter.drawText(bar.adjusted(8, -14, 0, -8), Qt::AlignLeft | Qt::AlignVCenter,
                             QStringLiteral("%1 · %2").arg(interpolationLabel(from.interpolation), from.space == InterpolationSpace::Task ? tr("task") : tr("joint")));
            painter.setFont(font());
        }
    }

    // feasibility band
    const auto latest = m_analysis ? m_analysis->latest() : nullptr;
    const bool current = m_analysis && m_analysis->isCurrent();
    const QRectF band(Margin, bandTop, w - 2 * Margin, bandHeight);
    if (latest && latest->clipId == c->id) {
        painter.fillRect(band, latest->error.empty() ? QColor(60, 160, 80, current ? 140 : 60) : QColor(120, 120, 120, 100));
        for (const Violation& v : latest->report.violations) {
            const double speed = latest->baked.speed;
            const double x0 = xOfTime(v.startTime * speed), x1 = xOfTime(v.endTime * speed);
            painter.fillRect(QRectF(x0, bandTop, std::max(2.0, x1 - x0), bandHeight), QColor(230, 50, 50, current ? 230 : 110));
        }
    } else {
        painter.fillRect(band, QColor(120, 120, 120, 60));
    }

    // box selection
    if (m_gesture == Gesture::BoxSelect) {
        painter.setPen(QPen(colors.color(QPalette::Highlight), 1, Qt::DashLine));
        painter.setBrush(QColor(80, 140, 255, 40));
        painter.drawRect(QRectF(m_pressPosition, m_lastPosition).normalized());
    }

    // key markers
    const auto& selected = m_document->selectedKeys();
    for (const Keyframe& key : c->keyframes) {
        const QPointF at(xOfTime(key.time), track);
        const bool isSelected = std::binary_search(selected.begin(), selected.end(), key.id);
        painter.setPen(QPen(isSelected ? QColor(255, 200, 40) : QColor(20, 20, 20), isSelected ? 2.5 : 1.0));
        painter.setBrush(interpolationColor(key.interpolation));
        const double r = MarkerRadius;
        switch (key.interpolation) {
        case Interpolation::Step:
            painter.drawRect(QRectF(at.x() - r * 0.8, at.y() - r * 0.8, 1.6 * r, 1.6 * r));
            break;
        case Interpolation::Smooth:
            painter.drawEllipse(at, r, r);
            break;
        default: {
            const QPointF diamond[] = {at + QPointF(0, -r), at + QPointF(r, 0), at + QPointF(0, r), at + QPointF(-r, 0)};
            painter.drawPolygon(diamond, 4);
        }
        }
    }

    // the current time
    const double x = xOfTime(m_document->currentTime());
    painter.setPen(QPen(QColor(255, 80, 60), 1.5));
    painter.drawLine(QPointF(x, 0), QPointF(x, h));
    const QString label = QString::number(m_document->currentTime() / speed, 'f', 2); // playback s, as the ruler
    painter.fillRect(QRectF(x - 18, 0, 36, 13), QColor(255, 80, 60));
    painter.setPen(Qt::white);
    painter.drawText(QRectF(x - 18, 0, 36, 13), Qt::AlignCenter, label);
    if (m_document->hasUnkeyedChange()) {
        // an unkeyed change: a hollow orange key at the current time, until keyed or gone
        const double r = MarkerRadius + 2.0, y = track;
        const QPointF at(x, y);
        const QPointF diamond[] = {at + QPointF(0, -r), at + QPointF(r, 0), at + QPointF(0, r), at + QPointF(-r, 0)};
        painter.setBrush(Qt::NoBrush);
        painter.setPen(QPen(QColor(255, 160, 40), 2.0, Qt::DashLine));
        painter.drawPolygon(diamond, 4);
        painter.setPen(QColor(255, 160, 40));
        painter.drawText(QRectF(x + r + 3, y - 8, 140, 16), Qt::AlignLeft | Qt::AlignVCenter, tr("unkeyed (K keys it)"));
    }
}

void TimelineView::mousePressEvent(QMouseEvent* event)
{
    const Clip* c = clip();
    if (!c || event->button() != Qt::LeftButton) {
        QWidget::mousePressEvent(event);
        return;
    }
    m_pressPosition = m_lastPosition = event->position();
    m_pressTime = timeOfX(event->position().x());
    m_pressKey = keyAt(event->position());
    const bool adding = event->modifiers() & (Qt::ShiftModifier | Qt::ControlModifier);
    if (!m_pressKey.empty()) {
        std::vector<std::string> selection = m_document->selectedKeys();
        const bool isSelected = std::find(selection.begin(), selection.end(), m_pressKey) != selection.end();
        if (event->modifiers() & Qt::ControlModifier && isSelected)
            std::erase(selection, m_pressKey);
        else if (adding)
            selection.push_back(m_pressKey);
        else if (!isSelected)
            selection = {m_pressKey};
        m_document->selectKeys(selection);
        m_gesture = Gesture::MoveKeys;
        m_movedBy = 0.0;
        m_document->beginGesture(); // one drag of the markers, one undo entry
    } else if (event->position().y() <= rulerHeight() + 6) {
        m_gesture = Gesture::Scrub;
        if (m_playback)
            m_playback->pause();
        m_document->setCurrentTime(snap(m_pressTime));
    } else {
        m_gesture = Gesture::BoxSelect;
        if (!adding)
            m_document->selectKeys({});
    }
    update();
}

void TimelineView::mouseMoveEvent(QMouseEvent* event)
{
    const Clip* c = clip();
    if (!c)
        return;
    m_lastPosition = event->position();
    switch (m_gesture) {
    case Gesture::Scrub:
        m_document->setCurrentTime(snap(timeOfX(event->position().x())));
        break;
    case Gesture::MoveKeys: {
        // whole frames of the grid, as one undo entry per drag
        const double wanted = std::round((timeOfX(event->position().x()) - m_pressTime) * c->frameRate) / c->frameRate;
        if (std::abs(wanted - m_movedBy) > 1e-9) {
            const std::vector<std::string> ids = m_document->selectedKeys();
            const Keyframe* key = c->findKeyframe(m_pressKey);
            const double before = key ? key->time : 0.0;
            m_document->moveKeys(ids, wanted - m_movedBy);
            const Clip* after = clip();
            const Keyframe* moved = after ? after->findKeyframe(m_pressKey) : nullptr;
            if (moved)
                m_movedBy += moved->time - before;
        }
        break;
    }
    case Gesture::BoxSelect:
        update();
        break;
    case Gesture::None: {
        const std::string hovered = keyAt(event->position());
        setCursor(hovered.empty() ? Qt::ArrowCursor : Qt::SizeHorCursor);
        break;
    }
    }
}

void TimelineView::mouseReleaseEvent(QMouseEvent* event)
{
    const Clip* c = clip();
    if (!c || event->button() != Qt::LeftButton)
        return;
    if (m_gesture == Gesture::MoveKeys && std::abs(m_movedBy) < 1e-12 && (event->position() - m_pressPosition).manhattanLength() < 3) {
        // a click on a key: go to it
        if (const Keyframe* key = c->findKeyframe(m_pressKey)) {
            if (m_playback)
                m_playback->pause();
            m_document->setCurrentTime(key->time);
        }
    } else if (m_gesture == Gesture::BoxSelect) {
        const QRectF box = QRectF(m_pressPosition, event->position()).normalized().adjusted(-MarkerRadius, -MarkerRadius, MarkerRadius, MarkerRadius);
        std::vector<std::string> selection = (event->modifiers() & (Qt::ShiftModifier | Qt::ControlModifier)) ? m_document->selectedKeys()
                                                                                                                 : std::vector<std::string>{};
        for (const Keyframe& key : c->keyframes)
            if (box.contains(QPointF(xOfTime(key.time), keyTrackY())))
                selection.push_back(key.id);
        m_document->selectKeys(selection);
        if ((event->position() - m_pressPosition).manhattanLength() < 3)
            m_document->setCurrentTime(snap(m_pressTime)); // a click on the track moves the time there
    }
    if (m_gesture == Gesture::MoveKeys)
        m_document->endGesture();
    m_gesture = Gesture::None;
    update();
}

void TimelineView::mouseDoubleClickEvent(QMouseEvent* event)
{
    if (!clip() || event->button() != Qt::LeftButton || !keyAt(event->position()).empty())
        return;
    const double time = snap(timeOfX(event->position().x()));
    m_document->setCurrentTime(time);
    m_document->addKey(time);
}

QMenu* TimelineView::contextMenuAt(const QPoint& position)
{
    auto* menu = new QMenu(this);
    const Clip* c = clip();
    if (!c)
        return menu;
    const std::string key = keyAt(position);
    if (!key.empty() && std::find(m_document->selectedKeys().begin(), m_document->selectedKeys().end(), key) == m_document->selectedKeys().end())
        m_document->selectKeys({key});
    const double time = snap(timeOfX(position.x()));
    const std::vector<std::string> selection = m_document->selectedKeys();
    menu->addAction(tr("Add Key Here"), this, [this, time] {
        m_document->setCurrentTime(time);
        m_document->addKey(time);
    });
    QMenu* interpolation = menu->addMenu(tr("Interpolation"));
    for (const Interpolation kind : {Interpolation::Step, Interpolation::Linear, Interpolation::Smooth, Interpolation::MinimumJerk}) {
        QAction* action = interpolation->addAction(interpolationLabel(kind), this, [this, selection, kind] { m_document->setKeyInterpolation(selection, kind); });
        action->setCheckable(true);
        const Keyframe* first = selection.empty() ? nullptr : c->findKeyframe(selection.front());
        action->setChecked(first && first->interpolation == kind);
    }
    QMenu* space = menu->addMenu(tr("Segment Space"));
    for (const InterpolationSpace kind : {InterpolationSpace::Joint, InterpolationSpace::Task}) {
        QAction* action = space->addAction(kind == InterpolationSpace::Joint ? tr("Joint Space (interpolate joint values)")
                                                                             : tr("Task Space (interpolate targets, solve every frame)"),
                                           this, [this, selection, kind] { m_document->setKeySpace(selection, kind); });
        action->setCheckable(true);
        const Keyframe* first = selection.empty() ? nullptr : c->findKeyframe(selection.front());
        action->setChecked(first && first->space == kind);
    }
    interpolation->setEnabled(!selection.empty());
    space->setEnabled(!selection.empty());
    menu->addSeparator();
    menu->addAction(tr("Copy Keys"), this, &TimelineView::copyKeys)->setEnabled(!selection.empty());
    menu->addAction(tr("Paste Keys at Current Time"), this, &TimelineView::pasteKeys)->setEnabled(!m_clipboard.empty());
    menu->addAction(tr("Duplicate Keys"), this, &TimelineView::duplicateKeys)->setEnabled(!selection.empty());
    menu->addAction(tr("Delete Keys"), this, &TimelineView::deleteKeys)->setEnabled(!selection.empty());
    menu->addSeparator();
    if (m_playback) {
        menu->addAction(tr("Play Range Starts Here"), this, [this, time] {
            m_playback->setRange(std::pair{time, m_playback->range() ? m_playback->range()->second : clip()->duration});
        });
        menu->addAction(tr("Play Range Ends Here"), this, [this, time] {
            m_playback->setRange(std::pair{m_playback->range() ? m_playback->range()->first : 0.0, time});
        });
        menu->addAction(tr("Clear Play Range"), this, [this] { m_playback->setRange(std::nullopt); })->setEnabled(bool(m_playback->range()));
    }
    return menu;
}

void TimelineView::contextMenuEvent(QContextMenuEvent* event)
{
    QMenu* menu = contextMenuAt(event->pos());
    menu->setAttribute(Qt::WA_DeleteOnClose);
    menu->popup(event->globalPos());
}

void TimelineView::copyKeys()
{
    const Clip* c = clip();
    if (!c)
        return;
    m_clipboard.clear();
    for (const Keyframe& key : c->keyframes)
        if (std::binary_search(m_document->selectedKeys().begin(), m_document->selectedKeys().end(), key.id))
            m_clipboard.push_back(key);
}

void TimelineView::pasteKeys()
{
    if (clip() && !m_clipboard.empty())
        m_document->pasteKeys(m_clipboard, m_document->currentTime(), tr("Paste keys"));
}

void TimelineView::duplicateKeys()
{
    const Clip* c = clip();
    if (!c)
        return;
    std::vector<Keyframe> copies;
    for (const Keyframe& key : c->keyframes)
        if (std::binary_search(m_document->selectedKeys().begin(), m_document->selectedKeys().end(), key.id))
            copies.push_back(key);
    if (copies.empty())
        return;
    // at the current time, or a second after the selection when the time is on it
    double at = m_document->currentTime();
    if (at >= copies.front().time - 1e-9 && at <= copies.back().time + 1e-9)
        at = snap(copies.back().time + std::max(1.0 / c->frameRate, std::min(1.0, c->duration - copies.back().time)));
    m_document->pasteKeys(copies, at, tr("Duplicate keys"));
}

void TimelineView::deleteKeys()
{
    m_document->removeKeys(m_document->selectedKeys());
}

void TimelineView::keyPressEvent(QKeyEvent* event)
{
    if (!clip()) {
        QWidget::keyPressEvent(event);
        return;
    }
    if (event->matches(QKeySequence::Delete) || event->key() == Qt::Key_Backspace)
        deleteKeys();
    else if (event->matches(QKeySequence::Copy))
        copyKeys();
    else if (event->matches(QKeySequence::Paste))
        pasteKeys();
    else if (event->key() == Qt::Key_D && event->modifiers() & Qt::ControlModifier)
        duplicateKeys();
    else if (event->matches(QKeySequence::SelectAll)) {
        std::vector<std::string> all;
        for (const Keyframe& key : clip()->keyframes)
            all.push_back(key.id);
        m_document->selectKeys(all);
    } else
        QWidget::keyPressEvent(event);
}

bool TimelineView::event(QEvent* event)
{
    if (event->type() == QEvent::ShortcutOverride) {
        // with the focus here, these keys act on the keys, not on the window's tasks or poses
        auto* key = static_cast<QKeyEvent*>(event);
        if (key->matches(QKeySequence::Delete) || key->key() == Qt::Key_Backspace || key->matches(QKeySequence::Copy) ||
            key->matches(QKeySequence::Paste) || key->matches(QKeySequence::SelectAll) ||
            (key->key() == Qt::Key_D && key->modifiers() == Qt::ControlModifier)) {
            event->accept();
            return true;
        }
    }
    if (event->type() == QEvent::ToolTip && m_analysis && clip()) {
        auto* help = static_cast<QHelpEvent*>(event);
        const auto latest = m_analysis->latest();
        const int bandTop = keyTrackY() + 14;
        QStringList lines;
        if (latest && latest->clipId == clip()->id && help->pos().y() >= bandTop - 2 && help->pos().y() <= bandTop + 12) {
            const double time = timeOfX(help->pos().x()) / latest->baked.speed; // playback time
            for (const Violation& v : latest->report.violations)
                if (time >= v.startTime - 1.0 / latest->baked.rate && time <= v.endTime + 1.0 / latest->baked.rate)
                    lines << violationText(v, &m_document->authoredStack(), &m_document->model());
            if (lines.isEmpty())
                lines << (latest->error.empty() ? tr("Feasible here") : QString::fromStdString(latest->error));
        } else if (const std::string key = keyAt(help->pos()); !key.empty()) {
            const Keyframe* k = clip()->findKeyframe(key);
            lines << tr("Key %1 at %2: %3, %4 space toward the next key")
                         .arg(QString::fromStdString(k->id), seconds(k->time), interpolationLabel(k->interpolation),
                              k->space == InterpolationSpace::Task ? tr("task") : tr("joint"));
        }
        if (lines.isEmpty())
            QToolTip::hideText();
        else
            QToolTip::showText(help->globalPos(), lines.join(QLatin1Char('\n')), this);
        return true;
    }
    return QWidget::event(event);
}

} // namespace marionette::editor
