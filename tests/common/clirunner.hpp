#pragma once
// Runs the built marionette-cli (MARIONETTE_CLI, set by the CLI tests' CMake) as a user would.

#include <QByteArray>
#include <QProcess>
#include <QStringList>

namespace marionette::test {

struct CliRun {
    int exitCode = -1; // −1 when the process crashed or timed out
    QByteArray out;
    QByteArray err;
};

inline CliRun runCli(const QStringList& arguments, const QByteArray& input = {}, int timeoutMs = 120000)
{
    QProcess process;
    process.start(QStringLiteral(MARIONETTE_CLI), arguments);
    if (!input.isEmpty())
        process.write(input);
    process.closeWriteChannel();
    process.waitForFinished(timeoutMs);
    return CliRun{process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1, process.readAllStandardOutput(),
                  process.readAllStandardError()};
}

} // namespace marionette::test
