#include "marionette/editor/autosave.hpp"

#include "marionette/editor/document.hpp"

#include <QCoreApplication>
#include <QCryptographicHash>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QLockFile>
#include <QSettings>
#include <QStandardPaths>

#include <nlohmann/json.hpp>

#include <fstream>

namespace marionette::editor {

namespace {
const QString ListKey = QStringLiteral("recovery/files");
}

namespace {

// The editor state of a recovery file ("editor.recovery"), or null.
nlohmann::json recoveryInfo(const QString& recoveryFile)
{
    std::ifstream in(recoveryFile.toStdString());
    const nlohmann::json json = nlohmann::json::parse(in, nullptr, false);
    if (json.is_discarded() || !json.is_object())
        return nullptr;
    const auto editor = json.find("editor");
    if (editor == json.end() || !editor->is_object())
        return nullptr;
    const auto recovery = editor->find("recovery");
    if (recovery == editor->end() || !recovery->is_object())
        return nullptr;
    return *recovery;
}

} // namespace

AutoSave::AutoSave(QObject* parent) : QObject(parent)
{
    // this window's lock: while it is held, its recovery files are live work, not a crash's
    static int windows = 0;
    QDir().mkpath(recoveryFolder());
    m_lockPath = recoveryFolder() + QStringLiteral("/window-%1-%2.lock").arg(QCoreApplication::applicationPid()).arg(++windows);
    m_lock = std::make_unique<QLockFile>(m_lockPath);
    m_lock->setStaleLockTime(0); // only a dead process's lock is stale, however old
    if (!m_lock->tryLock(0))
        m_lockPath.clear(); // without a lock the files still recover; they only look crashed

    m_intervalSeconds = QSettings().value(QStringLiteral("autosave/interval_s"), 60).toInt();
    m_timer.setInterval(std::max(1, m_intervalSeconds) * 1000);
    connect(&m_timer, &QTimer::timeout, this, [this] { writeNow(); });
    m_quiet.setSingleShot(true);
    m_quiet.setInterval(3000);
    connect(&m_quiet, &QTimer::timeout, this, [this] {
        if (m_editsSinceWrite > 0)
            writeNow();
    });
}

AutoSave::~AutoSave() = default; // unlocks

void AutoSave::setDocument(Document* document)
{
    if (m_document)
        disconnect(m_document->undoStack(), nullptr, this, nullptr);
    m_document = document;
    m_written.clear();
    m_editsSinceWrite = 0;
    m_quiet.stop();
    if (m_document) {
        connect(m_document->undoStack(), &QUndoStack::indexChanged, this, &AutoSave::edited);
        if (m_intervalSeconds > 0)
            m_timer.start();
    } else {
        m_timer.stop();
    }
}

void AutoSave::setInterval(int seconds)
{
    m_intervalSeconds = std::max(0, seconds);
    QSettings().setValue(QStringLiteral("autosave/interval_s"), m_intervalSeconds);
    if (m_intervalSeconds == 0) {
        m_timer.stop();
        return;
    }
    m_timer.setInterval(m_intervalSeconds * 1000);
    if (m_document)
        m_timer.start();
}

void AutoSave::setBurst(int edits, int quietMs)
{
    m_burstEdits = std::max(1, edits);
    m_quiet.setInterval(std::max(0, quietMs));
}

void AutoSave::edited()
{
    ++m_editsSinceWrite;
    if (m_editsSinceWrite >= m_burstEdits)
        writeNow();
    else
        m_quiet.start();
}

QString AutoSave::recoveryFolder()
{
    return QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + QStringLiteral("/recovery");
}

QString AutoSave::recoveryPath() const
{
    if (!m_document)
        return {};
    const QString project = m_document->filePath();
    if (!project.isEmpty()) {
        const QFileInfo info(project);
        return info.absolutePath() + QStringLiteral("/.") + info.fileName() + QStringLiteral(".recovery");
    }
    // untitled: one file per robot and document in the application's data folder
    const QString key = QString::fromStdString(m_document->project().robot.path) + QString::number(quintptr(m_document));
    const QString hash = QString::fromLatin1(QCryptographicHash::hash(key.toUtf8(), QCryptographicHash::Sha1).toHex().left(10));
    return recoveryFolder() + QStringLiteral("/untitled-%1-%2.marionette").arg(QString::fromStdString(m_document->model().name), hash);
}

std::optional<Error> AutoSave::writeNow()
{
    m_quiet.stop();
    if (!m_document || !m_document->isModified())
        return std::nullopt;
    const QString path = recoveryPath();
    if (!m_written.isEmpty() && m_written != path)
        forget(m_written); // the project was saved under another name
    QDir().mkpath(QFileInfo(path).absolutePath()); // the application data folder may not exist yet
    const nlohmann::json info = {{"recovery",
                                  {{"of", m_document->filePath().toStdString()},
                                   {"written", QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString()},
                                   {"lock", m_lockPath.toStdString()}}}};
    if (auto error = m_document->saveCopy(path, info)) {
        emit failed(QString::fromStdString(error->message()));
        return error;
    }
    m_written = path;
    m_editsSinceWrite = 0;
    remember(path, true);
    emit written(path);
    return std::nullopt;
}

void AutoSave::discard()
{
    if (!m_written.isEmpty())
        forget(m_written);
    if (m_document)
        forget(recoveryPath());
    m_written.clear();
    m_editsSinceWrite = 0;
}

void AutoSave::remember(const QString& path, bool live)
{
    QSettings settings;
    QStringList files = settings.value(ListKey).toStringList();
    files.removeAll(path);
    if (live)
        files.prepend(path);
    settings.setValue(ListKey, files);
}

void AutoSave::forget(const QString& recoveryFile)
{
    QFile::remove(recoveryFile);
    QSettings settings;
    QStringList files = settings.value(ListKey).toStringList();
    files.removeAll(recoveryFile);
    settings.setValue(ListKey, files);
}

QStringList AutoSave::pendingRecoveries()
{
    QStringList pending;
    for (const QString& file : QSettings().value(ListKey).toStringList())
        if (QFileInfo::exists(file))
            pending << file;
    // untitled work whose listing was lost still counts
    const QDir folder(recoveryFolder());
    for (const QFileInfo& info : folder.entryInfoList({QStringLiteral("*.marionette")}, QDir::Files, QDir::Time))
        if (!pending.contains(info.absoluteFilePath()))
            pending << info.absoluteFilePath();
    // a window still open holds its lock: its files are its live work, not a crash's
    pending.removeIf([](const QString& file) { return ownerIsAlive(file); });
    return pending;
}

QString AutoSave::originalOf(const QString& recoveryFile)
{
    const nlohmann::json recovery = recoveryInfo(recoveryFile);
    if (!recovery.is_object() || !recovery.contains("of") || !recovery["of"].is_string())
        return {};
    return QString::fromStdString(recovery["of"].get<std::string>());
}

bool AutoSave::ownerIsAlive(const QString& recoveryFile)
{
    const nlohmann::json recovery = recoveryInfo(recoveryFile);
    if (!recovery.is_object() || !recovery.contains("lock") || !recovery["lock"].is_string())
        return false; // written before windows held locks: treat as left behind
    const QString lockPath = QString::fromStdString(recovery["lock"].get<std::string>());
    if (lockPath.isEmpty() || !QFileInfo::exists(lockPath))
        return false;
    // a lock we can take is a dead window's (QLockFile removes a dead process's stale lock)
    QLockFile probe(lockPath);
    probe.setStaleLockTime(0);
    if (probe.tryLock(0)) {
        probe.unlock();
        return false;
    }
    return probe.error() == QLockFile::LockFailedError;
}

} // namespace marionette::editor
