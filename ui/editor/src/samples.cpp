#include "marionette/editor/samples.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QStandardPaths>

namespace marionette::editor {

QStringList sampleFolders()
{
    QStringList folders;
    const QStringList candidates = {QCoreApplication::applicationDirPath() + QStringLiteral("/../share/marionette"),
                                    QStringLiteral(MARIONETTE_SOURCE_DIR "/resources")};
    for (const QString& folder : candidates) {
        const QFileInfo info(folder);
        if (info.isDir())
            folders << info.canonicalFilePath();
    }
    return folders;
}

bool isInSampleFolder(const QString& path)
{
    if (path.isEmpty())
        return false;
    const QFileInfo info(path);
    const QString file = info.exists() ? info.canonicalFilePath() : info.absoluteFilePath();
    for (const QString& folder : sampleFolders())
        if (file.startsWith(folder + QLatin1Char('/')))
            return true;
    return false;
}

QString writableFolderFor(const QString& projectPath)
{
    if (!projectPath.isEmpty() && !isInSampleFolder(projectPath))
        return QFileInfo(projectPath).absolutePath();
    // the documents folder may not exist yet (a fresh account, a container): it is made on first
    // use, else the home folder is proposed, so that a save or an export never starts in a folder
    // that is not there
    const QString documents = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
    if (!documents.isEmpty() && QDir().mkpath(documents))
        return documents;
    return QDir::homePath();
}

} // namespace marionette::editor
