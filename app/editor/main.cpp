// marionette: the editor. With --screenshot it opens a project, grabs the main window into an
// image file and exits (headless under QT_QPA_PLATFORM=offscreen), which the docs' pictures use.

#include <marionette/editor/analysis.hpp>
#include <marionette/editor/document.hpp>
#include <marionette/editor/mainwindow.hpp>
#include <marionette/editor/robotsetupdialog.hpp>
#include <marionette/editor/viewport.hpp>

#include <QApplication>
#include <QCommandLineParser>
#include <QDialog>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QIcon>
#include <QImageWriter>
#include <QMessageBox>
#include <QPixmap>
#include <QRegularExpression>
#include <QSaveFile>
#include <QSettings>
#include <QTemporaryDir>
#include <QTimer>

#include <cstdio>
#include <exception>
#include <new>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

namespace {

constexpr int ExitFailure = 1;
constexpr int ExitBadInput = 2;

// Qt aborts when it cannot reach a display; say what to do instead before it tries.
bool haveDisplay()
{
    if (qEnvironmentVariableIsSet("QT_QPA_PLATFORM"))
        return true;
    return qEnvironmentVariableIsSet("DISPLAY") || qEnvironmentVariableIsSet("WAYLAND_DISPLAY");
}

bool hasArgument(int argc, char** argv, const char* name)
{
    for (int i = 1; i < argc; ++i)
        if (std::string(argv[i]) == name || std::string(argv[i]).rfind(std::string(name) + "=", 0) == 0)
            return true;
    return false;
}

void fail(const QString& text)
{
    std::fprintf(stderr, "marionette: %s\n", qPrintable(text));
}

// "WxH" in pixels, each side in [64, 8192]
std::optional<QSize> parseSize(const QString& text)
{
    const QRegularExpressionMatch match = QRegularExpression(QStringLiteral("^(\\d{1,5})[xX](\\d{1,5})$")).match(text);
    if (!match.hasMatch())
        return std::nullopt;
    const QSize size(match.captured(1).toInt(), match.captured(2).toInt());
    if (size.width() < 64 || size.height() < 64 || size.width() > 8192 || size.height() > 8192)
        return std::nullopt;
    return size;
}

// While a screenshot is taken nobody can answer a dialog: each one is dismissed (as Esc would)
// and its text kept, so a failed open can name its reason.
class DialogDismisser : public QObject {
public:
    explicit DialogDismisser(QObject* parent) : QObject(parent)
    {
        m_timer.setInterval(20);
        connect(&m_timer, &QTimer::timeout, this, [this] {
            QWidget* modal = QApplication::activeModalWidget();
            if (!modal)
                return;
            const auto* box = qobject_cast<QMessageBox*>(modal);
            QString text = box ? box->text() : modal->windowTitle();
            text.replace(QRegularExpression(QStringLiteral("<[^>]*>")), QString());
            m_texts << text;
            if (auto* dialog = qobject_cast<QDialog*>(modal))
                dialog->reject();
            else
                modal->close();
        });
        m_timer.start();
    }
    const QStringList& texts() const { return m_texts; }

private:
    QTimer m_timer;
    QStringList m_texts;
};

// Writes the window as it looks once the project's meshes are in, the first frame is drawn and
// the background feasibility check of the current clip is done.
int takeScreenshot(marionette::editor::MainWindow& window, const QString& project, const QString& output, const QSize& size, bool robotSetup)
{
    auto* dismisser = new DialogDismisser(&window);
    window.resize(size);
    window.show();
    QCoreApplication::processEvents();

    if (!window.openFile(project)) {
        const QString reason = dismisser->texts().isEmpty() ? QStringLiteral("it cannot be opened") : dismisser->texts().last();
        fail(QStringLiteral("cannot take a screenshot of %1: %2").arg(project, reason));
        return ExitFailure;
    }
    for (const QString& text : dismisser->texts())
        fail(QStringLiteral("dismissed a dialog while opening %1: %2").arg(project, text));
    window.viewport()->waitForMeshes();
    // the timeline shows the background feasibility check's verdict: wait for it too
    const bool hasClip = window.document() && window.document()->currentClip();
    for (auto* analysis : window.findChildren<marionette::editor::ClipAnalysis*>())
        if (hasClip && !analysis->waitForCurrent(60000))
            fail(QStringLiteral("the feasibility check of %1 did not finish within 60 s; the screenshot shows it running").arg(project));
    // let queued work (layout, the first solve's signals, repaints) run before the grab
    QElapsedTimer settle;
    settle.start();
    while (settle.elapsed() < 300)
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);

    if (window.size() != size)
        std::fprintf(stderr, "marionette: the window cannot be %dx%d (its docks need at least %dx%d); the screenshot is %dx%d\n",
                     size.width(), size.height(), window.minimumSizeHint().width(), window.minimumSizeHint().height(),
                     window.width(), window.height());
    // --robot-setup: the Robot setup dialog over the window instead of the window
    std::unique_ptr<marionette::editor::RobotSetupDialog> setupDialog;
    if (robotSetup && window.document()) {
        setupDialog = std::make_unique<marionette::editor::RobotSetupDialog>(*window.document(), &window);
        setupDialog->show();
        for (int i = 0; i < 10; ++i)
            QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    }
    const QImage image = setupDialog ? setupDialog->grab().toImage() : window.grab().toImage();
    if (image.isNull()) {
        fail(QStringLiteral("cannot write %1: the window could not be grabbed").arg(output));
        return ExitFailure;
    }
    // atomically, so a failed write never leaves half an image behind
    QSaveFile file(output);
    if (!file.open(QIODevice::WriteOnly)) {
        fail(QStringLiteral("cannot write %1: %2").arg(output, file.errorString()));
        return ExitFailure;
    }
    QImageWriter writer(&file, QFileInfo(output).suffix().isEmpty() ? QByteArray("png") : QFileInfo(output).suffix().toLower().toLatin1());
    if (!writer.write(image)) {
        file.cancelWriting();
        fail(QStringLiteral("cannot write %1: %2").arg(output, writer.errorString()));
        return ExitFailure;
    }
    if (!file.commit()) {
        fail(QStringLiteral("cannot write %1: %2").arg(output, file.errorString()));
        return ExitFailure;
    }
    std::printf("marionette: wrote %s (%dx%d) of %s\n", qPrintable(output), image.width(), image.height(), qPrintable(project));
    window.close();
    return 0;
}

} // namespace

static int runEditor(int argc, char** argv)
{
    if (hasArgument(argc, argv, "--version")) {
        std::printf("marionette %s\n", MARIONETTE_VERSION);
        return 0;
    }
    const bool screenshot = hasArgument(argc, argv, "--screenshot");
    if (screenshot && !haveDisplay()) {
        // a screenshot needs no screen: draw into memory, the viewport through OSMesa
        qputenv("QT_QPA_PLATFORM", "offscreen");
    }
    if (!haveDisplay() && !hasArgument(argc, argv, "--help") && !hasArgument(argc, argv, "-h")) {
        std::fprintf(stderr,
                     "marionette: no display found (DISPLAY and WAYLAND_DISPLAY are unset), so the editor cannot open a window.\n"
                     "Run it on a desktop, or under xvfb-run, or use the command-line tool instead:\n"
                     "  marionette-cli --help\n"
                     "  marionette-cli info robots/kid/kid.urdf\n"
                     "marionette --screenshot FILE.png draws the editor without a display.\n");
        return 1;
    }
    if (!haveDisplay())
        qputenv("QT_QPA_PLATFORM", "offscreen"); // --help only prints

    // a screenshot neither reads nor changes the user's settings (layout, recent files)
    std::optional<QTemporaryDir> screenshotSettings;
    if (screenshot) {
        screenshotSettings.emplace();
        QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, screenshotSettings->path());
        QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, screenshotSettings->path());
    }

    QApplication application(argc, argv);
    QCoreApplication::setOrganizationName(QStringLiteral("Marionette"));
    QCoreApplication::setApplicationName(QStringLiteral("marionette"));
    QCoreApplication::setApplicationVersion(QStringLiteral(MARIONETTE_VERSION));
    QGuiApplication::setApplicationDisplayName(QStringLiteral("Marionette"));
    QGuiApplication::setDesktopFileName(QStringLiteral("io.github.marionette"));
    // the installed icon, found from the program's own folder like the rest of its data
    const QString installedIcon =
        QCoreApplication::applicationDirPath() + QStringLiteral("/../share/icons/hicolor/256x256/apps/io.github.marionette.png");
    QApplication::setWindowIcon(QFileInfo::exists(installedIcon) ? QIcon(installedIcon) : QIcon::fromTheme(QStringLiteral("io.github.marionette")));

    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Pose and animate robots with whole-body inverse kinematics.\n\n"
        "Without FILE it reopens the last project, or the bundled sample the first time.\n"
        "--screenshot opens FILE (or the bundled sample), waits until its meshes are loaded, the\n"
        "first frame is drawn and the timeline's feasibility check is done, saves the whole window\n"
        "and exits: status 0 when written, 1 when the file cannot be opened or the image cannot be\n"
        "written, 2 for bad arguments.\n"
        "It needs no display (without one it uses QT_QPA_PLATFORM=offscreen) and leaves the\n"
        "settings alone."));
    parser.addHelpOption();
    parser.addVersionOption();
    const QCommandLineOption packagePath(QStringList{QStringLiteral("package-path")},
                                         QStringLiteral("A package root for package:// mesh URIs (repeatable)."), QStringLiteral("DIR"));
    const QCommandLineOption screenshotOption(QStringList{QStringLiteral("screenshot")},
                                              QStringLiteral("Save the editor window to FILE.png and exit."), QStringLiteral("FILE.png"));
    const QCommandLineOption sizeOption(QStringList{QStringLiteral("size")},
                                        QStringLiteral("Window size in pixels for --screenshot (default 1280x800)."), QStringLiteral("WxH"),
                                        QStringLiteral("1280x800"));
    parser.addOption(packagePath);
    parser.addOption(screenshotOption);
    const QCommandLineOption robotSetupOption(QStringList{QStringLiteral("robot-setup")},
                                              QStringLiteral("With --screenshot: save the Robot setup dialog of FILE instead of the window."));
    parser.addOption(sizeOption);
    parser.addOption(robotSetupOption);
    parser.addPositionalArgument(QStringLiteral("file"), QStringLiteral("A project (.marionette) or a robot (.urdf) to open."), QStringLiteral("[FILE]"));
    // not QCommandLineParser::process(), which exits with 1 on a bad option: bad arguments are status 2
    if (!parser.parse(QCoreApplication::arguments())) {
        fail(parser.errorText() + QStringLiteral(" (see marionette --help)"));
        return ExitBadInput;
    }
    if (parser.isSet(QStringLiteral("help"))) {
        std::printf("%s", qPrintable(parser.helpText()));
        return 0;
    }

    if (screenshot && parser.positionalArguments().size() > 1) {
        fail(QStringLiteral("--screenshot takes one file, got %1").arg(parser.positionalArguments().size()));
        return ExitBadInput;
    }
    const std::optional<QSize> size = parseSize(parser.value(sizeOption));
    if (!size) {
        fail(QStringLiteral("--size %1: expected WxH in pixels, each between 64 and 8192, e.g. 1280x800").arg(parser.value(sizeOption)));
        return ExitBadInput;
    }
    if (parser.isSet(sizeOption) && !parser.isSet(screenshotOption)) {
        fail(QStringLiteral("--size only applies to --screenshot"));
        return ExitBadInput;
    }
    const QString output = parser.value(screenshotOption);
    if (parser.isSet(screenshotOption) && output.isEmpty()) {
        fail(QStringLiteral("--screenshot needs the image file to write"));
        return ExitBadInput;
    }

    marionette::editor::MainWindow window;
    if (!parser.values(packagePath).isEmpty()) {
        QStringList paths = window.packagePaths();
        for (const QString& path : parser.values(packagePath))
            paths << QFileInfo(path).absoluteFilePath();
        paths.removeDuplicates();
        window.setPackagePaths(paths);
    }

    QString file = parser.positionalArguments().value(0);
    if (screenshot) {
        if (file.isEmpty())
            file = marionette::editor::MainWindow::sampleProject();
        if (file.isEmpty()) {
            fail(QStringLiteral("cannot take a screenshot: no file given and the bundled sample project is not installed "
                                "(looked in %1/../share/marionette/projects)").arg(QCoreApplication::applicationDirPath()));
            return ExitFailure;
        }
        if (!QFileInfo(file).isFile()) {
            fail(QStringLiteral("cannot take a screenshot of %1: no such file").arg(file));
            return ExitFailure;
        }
        return takeScreenshot(window, QFileInfo(file).canonicalFilePath(), output, *size, parser.isSet(robotSetupOption));
    }

    window.show();
    // work a crash left unsaved comes first: recovered, it is the open document
    if (window.offerRecovery())
        return application.exec();
    if (file.isEmpty()) {
        // the last project, or on the first start the bundled sample
        const QStringList recent = QSettings().value(QStringLiteral("recentFiles")).toStringList();
        file = !recent.isEmpty() && QFileInfo::exists(recent.first()) ? recent.first() : marionette::editor::MainWindow::sampleProject();
    }
    if (!file.isEmpty())
        window.openFile(file);
    return application.exec();
}

// One guard for the whole program: an exception no reader caught becomes status 2 with its reason.
int main(int argc, char** argv)
{
    try {
        return runEditor(argc, argv);
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "marionette: unexpected error: out of memory\n");
    } catch (const std::exception& exception) {
        std::fprintf(stderr, "marionette: unexpected error: %s\n", exception.what());
    } catch (...) {
        std::fprintf(stderr, "marionette: unexpected error: unknown exception\n");
    }
    return ExitBadInput;
}
