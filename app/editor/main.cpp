// marionette: the editor.

#include <marionette/editor/mainwindow.hpp>

#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QSettings>

#include <cstdio>
#include <cstdlib>

namespace {

// Qt aborts when it cannot reach a display; say what to do instead before it tries.
bool haveDisplay()
{
    if (qEnvironmentVariableIsSet("QT_QPA_PLATFORM"))
        return true;
    return qEnvironmentVariableIsSet("DISPLAY") || qEnvironmentVariableIsSet("WAYLAND_DISPLAY");
}

} // namespace

int main(int argc, char** argv)
{
    for (int i = 1; i < argc; ++i) {
        const std::string argument = argv[i];
        if (argument == "--version") {
            std::printf("marionette %s\n", MARIONETTE_VERSION);
            return 0;
        }
    }
    if (!haveDisplay()) {
        std::fprintf(stderr,
                     "marionette: no display found (DISPLAY and WAYLAND_DISPLAY are unset), so the editor cannot open a window.\n"
                     "Run it on a desktop, or under xvfb-run, or use the command-line tool instead:\n"
                     "  marionette-cli --help\n"
                     "  marionette-cli info robots/kid/kid.urdf\n");
        return 1;
    }

    QApplication application(argc, argv);
    QCoreApplication::setOrganizationName(QStringLiteral("Marionette"));
    QCoreApplication::setApplicationName(QStringLiteral("marionette"));
    QCoreApplication::setApplicationVersion(QStringLiteral(MARIONETTE_VERSION));
    QGuiApplication::setApplicationDisplayName(QStringLiteral("Marionette"));
    QGuiApplication::setDesktopFileName(QStringLiteral("io.github.marionette"));

    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral("Pose and animate robots with whole-body inverse kinematics."));
    parser.addHelpOption();
    parser.addVersionOption();
    const QCommandLineOption packagePath(QStringList{QStringLiteral("package-path")},
                                         QStringLiteral("A package root for package:// mesh URIs (repeatable)."), QStringLiteral("DIR"));
    parser.addOption(packagePath);
    parser.addPositionalArgument(QStringLiteral("file"), QStringLiteral("A project (.marionette) or a robot (.urdf) to open."), QStringLiteral("[FILE]"));
    parser.process(application);

    marionette::editor::MainWindow window;
    if (!parser.values(packagePath).isEmpty()) {
        QStringList paths = window.packagePaths();
        for (const QString& path : parser.values(packagePath))
            paths << QFileInfo(path).absoluteFilePath();
        paths.removeDuplicates();
        window.setPackagePaths(paths);
    }
    window.show();

    QString file = parser.positionalArguments().value(0);
    if (file.isEmpty()) {
        // the last project, or on the first start the bundled sample
        const QStringList recent = QSettings().value(QStringLiteral("recentFiles")).toStringList();
        file = !recent.isEmpty() && QFileInfo::exists(recent.first()) ? recent.first() : marionette::editor::MainWindow::sampleProject();
    }
    if (!file.isEmpty())
        window.openFile(file);
    return application.exec();
}
