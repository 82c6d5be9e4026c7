// The document's clips, keys and time: the timeline's view of it.
#include "marionette/editor/document.hpp"

#include "documentinternal.hpp"

#include <marionette/bake.hpp>

#include <QTimer>
#include <QUndoCommand>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace marionette::editor {

// ---- clips and time -------------------------------------------------------------------------

Keyframe keyOf(const TaskStack& stack, const Eigen::VectorXd& q)
{
    Keyframe key;
    key.q = q;
    for (const Task& task : stack.tasks) {
        if (task.kind == TaskKind::LoopClosure)
            continue;
        key.targets[task.id] = targetOf(task);
        if (task.enabled)
            key.activeTasks.push_back(task.id);
    }
    std::sort(key.activeTasks.begin(), key.activeTasks.end());
    return key;
}

const Clip* Document::currentClip() const
{
    return m_project.findClip(m_currentClip);
}

Clip* Document::currentClip(DocumentState& state) const
{
    for (Clip& clip : state.clips)
        if (clip.id == m_currentClip)
            return &clip;
    return nullptr;
}

void Document::setCurrentClip(const std::string& id)
{
    if (id == m_currentClip || !m_project.findClip(id))
        return;
    m_currentClip = id;
    m_selectedKeys.clear();
    emit keySelectionChanged();
    setCurrentTime(0.0);
}

void Document::setAutoKey(bool on)
{
    m_autoKey = on;
}

void Document::selectKeys(std::vector<std::string> ids)
{
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    if (ids == m_selectedKeys)
        return;
    m_selectedKeys = std::move(ids);
    emit keySelectionChanged();
}

void Document::setCurrentTime(double time)
{
    const Clip* clip = currentClip();
    if (!clip || !std::isfinite(time))
        return;
    if (m_drag)
        cancelDrag();
    m_time = std::clamp(time, 0.0, clip->duration);
    if (!clip->keyframes.empty()) {
        // the clip's frame, from the authored project only; an unkeyed change goes with the time
        EvaluateOptions options;
        options.timeBudgetMs = frameBudgetMs;
        if (auto error = evaluateClip(m_project, *m_model, *clip, m_time, solveFunction(), m_eval, options)) {
            m_warnings.push_back(*error);
        } else {
            const bool wasUnkeyed = std::exchange(m_unkeyed, false);
            m_shown = m_eval.stack;
            m_q = m_eval.q;
            if (m_eval.solve) {
                m_lastSolve = m_eval.solve;
                emit solved();
            }
            updateKinematics();
            emit targetsChanged();
            emit configurationChanged();
            if (wasUnkeyed)
                emit unkeyedChanged();
            emit evaluationFinishedChanged();
            if (!m_eval.finished) // the frame budget cut the solve short: finish it when idle
                QTimer::singleShot(0, this, [this, clipId = clip->id, at = m_time] {
                    if (clipId == m_currentClip && at == m_time && !m_eval.finished && !m_unkeyed && !m_drag)
                        finishEvaluation();
                });
        }
    }
    emit timeChanged();
}

void Document::finishEvaluation()
{
    const Clip* clip = currentClip();
    if (!clip || clip->keyframes.empty() || m_eval.finished || m_unkeyed)
        return;
    if (auto error = evaluateClip(m_project, *m_model, *clip, m_time, solveFunction(), m_eval)) {
        m_warnings.push_back(*error);
        return;
    }
    m_shown = m_eval.stack;
    m_q = m_eval.q;
    if (m_eval.solve)
        m_lastSolve = m_eval.solve;
    updateKinematics();
    emit configurationChanged();
    emit solved();
    emit evaluationFinishedChanged();
}

std::string Document::addClip(const std::string& name)
{
    DocumentState next = state();
    Clip clip;
    clip.id = m_project.freshClipId();
    clip.name = name.empty() ? clip.id : name;
    Keyframe key = keyOf(stack(), m_q);
    key.id = clip.freshKeyframeId();
    clip.keyframes.push_back(std::move(key));
    next.clips.push_back(clip);
    pushState(tr("Add clip %1").arg(QString::fromStdString(clip.name)), std::move(next));
    setCurrentClip(clip.id);
    return clip.id;
}

void Document::renameClip(const std::string& id, const std::string& name)
{
    DocumentState next = state();
    for (Clip& clip : next.clips) {
        if (clip.id == id && !name.empty() && clip.name != name) {
            clip.name = name;
            pushState(tr("Rename clip %1").arg(QString::fromStdString(name)), std::move(next));
            return;
        }
    }
}

std::string Document::duplicateClip(const std::string& id)
{
    const Clip* original = m_project.findClip(id);
    if (!original)
        return {};
    DocumentState next = state();
    Clip copy = *original;
    copy.id = m_project.freshClipId();
    copy.name = original->name + " copy";
    next.clips.push_back(copy);
    pushState(tr("Duplicate clip %1").arg(QString::fromStdString(original->name)), std::move(next));
    setCurrentClip(copy.id);
    return copy.id;
}

void Document::removeClip(const std::string& id)
{
    DocumentState next = state();
    const auto it = std::find_if(next.clips.begin(), next.clips.end(), [&](const Clip& c) { return c.id == id; });
    if (it == next.clips.end())
        return;
    const QString text = tr("Delete clip %1").arg(QString::fromStdString(it->name));
    next.clips.erase(it);
    pushState(text, std::move(next));
    emit timeChanged();
}

void Document::setClipTiming(const std::string& id, double duration, double frameRate, double speed, bool loop, const QString& text)
{
    if (!(duration > 0.0) || !(frameRate > 0.0) || !(speed > 0.0) || !std::isfinite(duration) || !std::isfinite(frameRate) || !std::isfinite(speed))
        return;
    DocumentState next = state();
    for (Clip& clip : next.clips) {
        if (clip.id != id)
            continue;
        if (clip.duration == duration && clip.frameRate == frameRate && clip.speed == speed && clip.loop == loop)
            return;
        // keys past a shortened end move onto it (the last one wins)
        const double latest = clip.keyframes.empty() ? 0.0 : clip.keyframes.back().time;
        if (duration < latest)
            duration = latest;
        clip.duration = duration;
        clip.frameRate = frameRate;
        clip.speed = speed;
        clip.loop = loop;
        pushState(text.isEmpty() ? tr("Clip timing") : text, std::move(next));
        return;
    }
}

void Document::setClipSpeed(const std::string& id, double speed, const QString& text)
{
    if (const Clip* clip = m_project.findClip(id))
        setClipTiming(id, clip->duration, clip->frameRate, speed, clip->loop, text);
}

std::string Document::addKey(double time)
{
    DocumentState next = state();
    Clip* clip = currentClip(next);
    if (!clip || !std::isfinite(time))
        return {};
    time = std::clamp(time, 0.0, clip->duration);
    Keyframe recorded = keyOf(next.shown, next.q);
    next.unkeyed = false; // keyed: the change is part of the clip now
    Keyframe* key = clip->keyframeAt(time);
    if (!key) {
        // a new key takes the interpolation of the segment it splits (setKeyframe: of the key
        // before it; the first key: of the one after it)
        key = &clip->setKeyframe(time, next.q);
        if (key == &clip->keyframes.front() && clip->keyframes.size() > 1) {
            key->interpolation = clip->keyframes[1].interpolation;
            key->space = clip->keyframes[1].space;
        }
    }
    key->q = recorded.q;
    key->targets = std::move(recorded.targets);
    key->activeTasks = std::move(recorded.activeTasks);
    const std::string id = key->id;
    pushState(tr("Key at %1 s").arg(time, 0, 'f', 3), std::move(next));
    selectKeys({id});
    return id;
}

void Document::removeKeys(const std::vector<std::string>& ids)
{
    DocumentState next = state();
    Clip* clip = currentClip(next);
    if (!clip || ids.empty())
        return;
    const auto before = clip->keyframes.size();
    std::erase_if(clip->keyframes, [&](const Keyframe& key) { return std::find(ids.begin(), ids.end(), key.id) != ids.end(); });
    if (clip->keyframes.size() == before)
        return;
    const int removed = int(before - clip->keyframes.size());
    pushState(removed == 1 ? tr("Delete key") : tr("Delete %1 keys").arg(removed), std::move(next));
    selectKeys({});
}

// Keys moved in time (a drag of the markers): the command keeps the moved keys' times and
// nothing else of the clip. Moves of one clip with one non-zero drag id merge.
class KeyTimesCommand final : public QUndoCommand {
public:
    using Times = std::vector<std::pair<std::string, double>>; // key id → s
    KeyTimesCommand(Document& document, const QString& text, std::string clip, Times before, Times after, int dragId)
        : QUndoCommand(text), m_document(document), m_clip(std::move(clip)), m_before(std::move(before)), m_after(std::move(after)), m_dragId(dragId)
    {
    }

    void undo() override { m_document.applyKeyTimes(m_clip, m_before); }
    void redo() override { m_document.applyKeyTimes(m_clip, m_after); }
    int id() const override { return m_dragId != 0 ? MoveKeysKind : -1; }
    bool mergeWith(const QUndoCommand* other) override
    {
        const auto* next = static_cast<const KeyTimesCommand*>(other);
        if (next->m_dragId != m_dragId || next->m_clip != m_clip)
            return false;
        // a key only the later move touched was, before this one, where the later move found it
        for (const auto& entry : next->m_before)
            if (!contains(m_before, entry.first))
                m_before.push_back(entry);
        Times after = next->m_after;
        for (const auto& entry : m_after)
            if (!contains(after, entry.first))
                after.push_back(entry);
        m_after = std::move(after);
        return true;
    }

private:
    static bool contains(const Times& times, const std::string& id)
    {
        return std::any_of(times.begin(), times.end(), [&](const auto& entry) { return entry.first == id; });
    }

    Document& m_document;
    std::string m_clip;
    Times m_before;
    Times m_after;
    int m_dragId;
};

void Document::moveKeys(const std::vector<std::string>& ids, double delta)
{
    const Clip* clip = currentClip();
    if (!clip || ids.empty() || !std::isfinite(delta))
        return;
    const auto moving = [&](const Keyframe& key) { return std::find(ids.begin(), ids.end(), key.id) != ids.end(); };
    // the whole selection moves together and stops at the clip's ends
    double earliest = clip->duration, latest = 0.0;
    for (const Keyframe& key : clip->keyframes) {
        if (moving(key)) {
            earliest = std::min(earliest, key.time);
            latest = std::max(latest, key.time);
        }
    }
    if (earliest > latest)
        return;
    delta = std::clamp(delta, -earliest, clip->duration - latest);
    KeyTimesCommand::Times before, after;
    std::vector<double> times;
    for (const Keyframe& key : clip->keyframes) {
        times.push_back(moving(key) ? key.time + delta : key.time);
        if (moving(key)) {
            before.emplace_back(key.id, key.time);
            after.emplace_back(key.id, key.time + delta);
        }
    }
    std::sort(times.begin(), times.end());
    for (std::size_t i = 1; i < times.size(); ++i)
        if (times[i] - times[i - 1] < 1e-9)
            return; // two keys would share a time: the move stops short of it
    m_undo.push(new KeyTimesCommand(*this, before.size() == 1 ? tr("Move key") : tr("Move %1 keys").arg(before.size()), clip->id,
                                    std::move(before), std::move(after), m_gesture));
}

void Document::applyKeyTimes(const std::string& clipId, const std::vector<std::pair<std::string, double>>& times)
{
    Clip* clip = m_project.findClip(clipId);
    if (!clip)
        return;
    for (const auto& [id, time] : times)
        if (Keyframe* key = clip->findKeyframe(id))
            key->time = time;
    std::stable_sort(clip->keyframes.begin(), clip->keyframes.end(), [](const Keyframe& a, const Keyframe& b) { return a.time < b.time; });
    ++m_revision;
    if (!m_unkeyed)
        reevaluateTargets(); // the clip's targets at the current time, from the moved keys
    restoreSolve(std::nullopt);
    emit clipChanged(clipId);
    emit clipsChanged();
    emit targetsChanged();
    emit solved();
}

void Document::setKeyTime(const std::string& id, double time)
{
    const Clip* clip = currentClip();
    const Keyframe* key = clip ? clip->findKeyframe(id) : nullptr;
    if (key)
        moveKeys({id}, time - key->time);
}

void Document::editKeys(const std::vector<std::string>& ids, const QString& text, const std::function<bool(Keyframe&)>& edit)
{
    DocumentState next = state();
    Clip* clip = currentClip(next);
    if (!clip)
        return;
    bool changed = false;
    for (Keyframe& key : clip->keyframes)
        if (std::find(ids.begin(), ids.end(), key.id) != ids.end())
            changed = edit(key) || changed;
    if (changed)
        pushState(text, std::move(next));
}

void Document::setKeyInterpolation(const std::vector<std::string>& ids, Interpolation interpolation)
{
    const std::string_view name = toString(interpolation);
    editKeys(ids, tr("Interpolation %1").arg(QString::fromUtf8(name.data(), int(name.size()))), [interpolation](Keyframe& key) {
        return std::exchange(key.interpolation, interpolation) != interpolation;
    });
}

void Document::setKeySpace(const std::vector<std::string>& ids, InterpolationSpace space)
{
    editKeys(ids, space == InterpolationSpace::Task ? tr("Interpolate in task space") : tr("Interpolate in joint space"),
             [space](Keyframe& key) { return std::exchange(key.space, space) != space; });
}

std::vector<std::string> Document::pasteKeys(const std::vector<Keyframe>& keys, double time, const QString& text)
{
    DocumentState next = state();
    Clip* clip = currentClip(next);
    std::vector<std::string> ids;
    if (!clip || keys.empty() || !std::isfinite(time))
        return ids;
    const double first = keys.front().time;
    for (const Keyframe& source : keys) {
        if (source.q.size() != m_model->dofCount())
            continue;
        const double at = time + (source.time - first);
        if (at < -1e-9 || at > clip->duration + 1e-9)
            continue;
        Keyframe copy = source;
        copy.time = std::clamp(at, 0.0, clip->duration);
        std::erase_if(clip->keyframes, [&](const Keyframe& key) { return std::abs(key.time - copy.time) < 1e-9; });
        copy.id = clip->freshKeyframeId();
        const auto position = std::upper_bound(clip->keyframes.begin(), clip->keyframes.end(), copy.time,
                                               [](double t, const Keyframe& key) { return t < key.time; });
        ids.push_back(copy.id);
        clip->keyframes.insert(position, std::move(copy));
    }
    if (ids.empty())
        return ids;
    pushState(text.isEmpty() ? tr("Paste %1 key(s)").arg(ids.size()) : text, std::move(next));
    selectKeys(ids);
    return ids;
}

} // namespace marionette::editor
