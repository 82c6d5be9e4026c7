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
// CI has ../shared beside its clone: there a missing folder is a failure, elsewhere a skip.
inline bool sharedRobotsRequired() { return qEnvironmentVariable("CI") == QLatin1String("true"); }
// Whether _data() functions add their shared-robot rows (always in CI, so a missing folder fails).
inline bool useSharedRobots() { return haveSharedRobots() || sharedRobotsRequired(); }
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

// First line of a test that needs ../shared/robots: skips without it, fails without it in CI.
#define MARIONETTE_REQUIRE_SHARED_ROBOTS()                                                         \
    do {                                                                                           \
        if (!marionette::test::haveSharedRobots()) {                                               \
            if (marionette::test::sharedRobotsRequired())                                          \
                QFAIL(qPrintable(QStringLiteral("CI=true but %1 is absent")                        \
                                     .arg(marionette::test::sharedRobotsDir())));                  \
            QSKIP("../shared/robots is absent");                                                   \
        }                                                                                          \
    } while (false)
