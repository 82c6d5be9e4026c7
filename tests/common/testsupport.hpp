#pragma once
// Shared helpers for Marionette's Qt tests.

#include <QDir>
#include <QRegularExpression>
#include <QString>
#include <QTest>

namespace marionette::test {

// Folder of the bundled robots (robots/ in the source tree).
inline QString robotsDir() { return QStringLiteral(MARIONETTE_ROBOTS_DIR); }
inline std::string robotPath(const char* relative)
{
    return (QStringLiteral(MARIONETTE_ROBOTS_DIR "/") + QString::fromUtf8(relative)).toStdString();
}
// Folder of third-party robots (../shared/robots), which may be absent.
inline QString sharedRobotsDir() { return QStringLiteral(MARIONETTE_SHARED_ROBOTS_DIR); }
inline bool haveSharedRobots() { return QDir(sharedRobotsDir()).exists(); }
inline std::string sharedRobotPath(const QString& relative)
{
    return (sharedRobotsDir() + QLatin1Char('/') + relative).toStdString();
}
inline std::string testDataPath(const char* relative)
{
    return (QStringLiteral(MARIONETTE_TEST_DATA_DIR "/") + QString::fromUtf8(relative)).toStdString();
}

// Call in init(): any Qt warning the test did not announce with QTest::ignoreMessage fails it.
inline void failOnUnexpectedWarnings() { QTest::failOnWarning(QRegularExpression(QStringLiteral(".*"))); }

} // namespace marionette::test
