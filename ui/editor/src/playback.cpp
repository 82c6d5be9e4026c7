// Playback of the current clip: the document's time moved by a timer, once, looped or ping-pong.
#include "marionette/editor/timeline.hpp"

#include "marionette/editor/document.hpp"

#include <algorithm>
#include <cmath>

namespace marionette::editor {

// ---- playback -------------------------------------------------------------------------------

Playback::Playback(QObject* parent) : QObject(parent)
{
    m_timer.setInterval(15);
    m_timer.setTimerType(Qt::PreciseTimer);
    connect(&m_timer, &QTimer::timeout, this, &Playback::tick);
}

void Playback::setDocument(Document* document)
{
    pause();
    m_document = document;
    m_range.reset();
    emit stateChanged();
}

void Playback::setSpeed(double speed)
{
    m_speed = std::clamp(speed, 0.1, 2.0);
    emit stateChanged();
}

void Playback::setRange(std::optional<std::pair<double, double>> range)
{
    if (range && range->second < range->first)
        std::swap(range->first, range->second);
    if (range && range->second - range->first < 1e-6)
        range.reset();
    m_range = range;
    emit stateChanged();
}

double Playback::rangeStart() const
{
    return m_range ? m_range->first : 0.0;
}

double Playback::rangeEnd() const
{
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    const double end = clip ? clip->duration : 0.0;
    return m_range ? std::min(m_range->second, end) : end;
}

void Playback::play()
{
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    if (!clip || clip->keyframes.empty())
        return;
    m_time = m_document->currentTime();
    if (m_time < rangeStart() || m_time >= rangeEnd() - 1e-9)
        m_time = rangeStart();
    m_direction = 1;
    m_clock.start();
    m_timer.start();
    emit stateChanged();
}

void Playback::pause()
{
    if (!m_timer.isActive())
        return;
    m_timer.stop();
    emit stateChanged();
}

void Playback::stop()
{
    m_timer.stop();
    if (m_document)
        m_document->setCurrentTime(rangeStart());
    emit stateChanged();
}

void Playback::tick()
{
    const double elapsed = m_clock.nsecsElapsed() * 1e-9;
    m_clock.restart();
    advance(elapsed);
}

void Playback::advance(double wallSeconds)
{
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    if (!clip)
        return;
    const double start = rangeStart(), end = rangeEnd();
    m_time += m_direction * wallSeconds * clip->speed * m_speed;
    bool finished = false;
    if (m_time > end || m_time < start) {
        switch (m_mode) {
        case Mode::Once:
            m_time = std::clamp(m_time, start, end);
            finished = true;
            break;
        case Mode::Loop:
            m_time = end > start ? start + std::fmod(m_time - start, end - start) : start;
            break;
        case Mode::PingPong:
            m_direction = -m_direction;
            m_time = m_time > end ? 2 * end - m_time : 2 * start - m_time;
            m_time = std::clamp(m_time, start, end);
            break;
        }
    }
    // frames of the clip's grid are what an animator sees
    const double frame = std::round(m_time * clip->frameRate) / clip->frameRate;
    m_document->setCurrentTime(finished ? m_time : std::clamp(frame, start, end));
    if (finished)
        pause();
}

void Playback::stepFrame(int frames)
{
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    if (!clip)
        return;
    pause();
    const double frame = std::round(m_document->currentTime() * clip->frameRate) + frames;
    m_document->setCurrentTime(std::clamp(frame / clip->frameRate, 0.0, clip->duration));
}

void Playback::stepKey(int direction)
{
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    if (!clip || clip->keyframes.empty())
        return;
    pause();
    const double now = m_document->currentTime();
    const Keyframe* target = nullptr;
    if (direction > 0) {
        for (const Keyframe& key : clip->keyframes)
            if (key.time > now + 1e-9) {
                target = &key;
                break;
            }
    } else {
        for (auto it = clip->keyframes.rbegin(); it != clip->keyframes.rend(); ++it)
            if (it->time < now - 1e-9) {
                target = &*it;
                break;
            }
    }
    if (target) {
        m_document->selectKeys({target->id});
        m_document->setCurrentTime(target->time);
    }
}

} // namespace marionette::editor
