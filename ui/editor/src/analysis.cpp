#include "marionette/editor/analysis.hpp"

#include "marionette/editor/document.hpp"

#include <marionette/avoidance.hpp>
#include <marionette/collision.hpp>
#include <marionette/render/meshpoints.hpp>
#include <marionette/solver.hpp>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QtConcurrent/QtConcurrentRun>

#include <chrono>
#include <mutex>
#include <optional>

namespace marionette::editor {

// The self-collision model of the checks, built in the first worker that needs it and kept while
// the robot and the project's collision settings stay the same (building samples a few thousand
// configurations: about 60 ms on the bundled humanoid, more on a large robot).
struct ClipAnalysis::Collisions {
    std::mutex mutex;
    std::string key;
    std::shared_ptr<const CollisionModel> model; // null when the robot has no geometry to check
    std::string error;

    std::shared_ptr<const CollisionModel> get(const std::shared_ptr<const Model>& model, const Project& project, const std::string& path)
    {
        const std::string wanted = collisionModelKey(project, path);
        const std::lock_guard<std::mutex> lock(mutex);
        if (wanted != key) {
            key = wanted;
            CollisionBuildOptions options;
            options.readMesh = render::meshPointsReader();
            std::vector<Warning> warnings; // the same warnings showed when the robot was opened
            auto built = projectCollisionModel(project, *model, path, options, warnings);
            this->model = built ? std::make_shared<const CollisionModel>(std::move(built.value())) : nullptr;
            error = built ? std::string() : built.error().message();
        }
        return this->model;
    }
};

ClipAnalysis::ClipAnalysis(QObject* parent) : QObject(parent), m_collisions(std::make_shared<Collisions>())
{
    m_delay.setSingleShot(true);
    m_delay.setInterval(400);
    connect(&m_delay, &QTimer::timeout, this, &ClipAnalysis::runNow);
    connect(&m_watcher, &QFutureWatcher<std::shared_ptr<ClipAnalysisResult>>::finished, this, &ClipAnalysis::collect);
}

ClipAnalysis::~ClipAnalysis()
{
    if (m_cancel)
        *m_cancel = true;
    m_watcher.waitForFinished();
}

void ClipAnalysis::setDocument(Document* document)
{
    if (m_document)
        disconnect(m_document, nullptr, this, nullptr);
    if (m_cancel)
        *m_cancel = true;
    m_watcher.waitForFinished();
    m_document = document;
    m_collisions = std::make_shared<Collisions>(); // another robot: built anew by the next check
    m_latest.reset();
    m_pending = false;
    emit finished();
    if (!m_document)
        return;
    connect(m_document, &Document::clipsChanged, this, &ClipAnalysis::schedule);
    connect(m_document, &Document::timeChanged, this, [this] {
        if (m_latest && m_document->currentClip() && m_latest->clipId != m_document->currentClip()->id)
            schedule();
    });
    schedule();
}

bool ClipAnalysis::isCurrent() const
{
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    return clip && m_latest && m_latest->clipId == clip->id && m_latest->revision == m_document->revision();
}

void ClipAnalysis::schedule()
{
    m_delay.start();
}

void ClipAnalysis::runNow()
{
    m_delay.stop();
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    if (!clip)
        return;
    if (m_watcher.isRunning()) {
        // the running check is stale: stop it, and start again once it has let go
        *m_cancel = true;
        m_pending = true;
        return;
    }
    m_cancel = std::make_shared<std::atomic<bool>>(false);
    auto cancel = m_cancel;
    auto model = m_document->modelPointer();
    const Project project = m_document->project();
    const Clip copy = *clip;
    const int revision = m_document->revision();
    const std::string path = m_document->filePath().toStdString();
    auto collisions = m_collisions;
    m_watcher.setFuture(QtConcurrent::run([project, model, copy, revision, cancel, path, collisions] {
        const auto start = std::chrono::steady_clock::now();
        auto result = std::make_shared<ClipAnalysisResult>();
        result->clipId = copy.id;
        result->revision = revision;
        // as marionette-cli check: the project's collision model, and avoidance when it asks
        const std::shared_ptr<const CollisionModel> collision = collisions->get(model, project, path);
        Solver solver(model);
        std::optional<AvoidingSolver> avoiding;
        if (collision && project.collision.avoid)
            avoiding.emplace(model, collision, avoidanceSettingsOf(project, *model));
        BakeOptions options;
        options.cancelled = [cancel] { return cancel->load(); };
        auto baked = bakeClip(project, *model, copy, avoiding ? avoidingSolverFunction(*avoiding) : solverFunction(solver), options);
        if (!baked) {
            result->error = baked.error().message();
        } else {
            result->report = checkFeasibility(project, *model, baked.value(), collision.get());
            result->baked = std::move(baked.value());
        }
        result->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return result;
    }));
    emit started();
}

void ClipAnalysis::collect()
{
    auto result = m_watcher.result();
    const bool cancelled = m_cancel && *m_cancel;
    if (!cancelled && result) {
        m_latest = std::move(result);
        emit finished();
    }
    if (m_pending || cancelled) {
        m_pending = false;
        runNow();
    }
}

bool ClipAnalysis::waitForCurrent(int timeoutMs)
{
    QElapsedTimer clock;
    clock.start();
    if (!isCurrent() && !m_watcher.isRunning() && !m_delay.isActive())
        runNow();
    while (!isCurrent() && clock.elapsed() < timeoutMs)
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    return isCurrent();
}

} // namespace marionette::editor
