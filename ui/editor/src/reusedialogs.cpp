// Import Motion and Retarget to Robot: file choice, background work with progress and cancel, save.

#include "marionette/editor/reusedialogs.hpp"

#include "marionette/editor/document.hpp"

#include <marionette/bvh.hpp>
#include <marionette/import.hpp>
#include <marionette/mocap.hpp>
#include <marionette/render/meshpoints.hpp>
#include <marionette/retarget.hpp>
#include <marionette/setup.hpp>
#include <marionette/srdf.hpp>
#include <marionette/urdf.hpp>

#include <QApplication>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QMessageBox>
#include <QProgressDialog>
#include <QtConcurrent/QtConcurrentRun>

#include <atomic>
#include <functional>
#include <memory>
#include <optional>

namespace marionette::editor {

namespace {

struct Outcome {
    std::optional<Error> error;
    QString report;
};

// Runs `work(progress)` on a worker thread behind a modal progress dialog; `progress(done, total)`
// answers false once the user cancelled.
Outcome runWithProgress(QWidget* parent, const QString& title, const std::function<Outcome(const ReuseProgress&)>& work)
{
    QProgressDialog dialog(title, QObject::tr("Cancel"), 0, 0, parent);
    dialog.setWindowModality(Qt::WindowModal);
    dialog.setMinimumDuration(0);
    auto cancelled = std::make_shared<std::atomic_bool>(false);
    auto done = std::make_shared<std::atomic_int>(0);
    auto total = std::make_shared<std::atomic_int>(0);
    QObject::connect(&dialog, &QProgressDialog::canceled, [cancelled] { *cancelled = true; });
    QFutureWatcher<Outcome> watcher;
    QObject::connect(&watcher, &QFutureWatcher<Outcome>::finished, &dialog, &QProgressDialog::reset);
    watcher.setFuture(QtConcurrent::run([work, cancelled, done, total] {
        return work([cancelled, done, total](int d, int t) {
            *done = d;
            *total = t;
            return !*cancelled;
        });
    }));
    while (!watcher.isFinished()) {
        dialog.setMaximum(*total);
        dialog.setValue(*done);
        QApplication::processEvents(QEventLoop::WaitForMoreEvents, 50);
    }
    return watcher.result();
}

QString askOutput(QWidget* parent, const QString& suggestion)
{
    return QFileDialog::getSaveFileName(parent, QObject::tr("Save the new project"), suggestion, QObject::tr("Marionette projects (*.marionette)"));
}

UrdfOptions urdfOptions(const QStringList& packagePaths)
{
    UrdfOptions options;
    for (const QString& path : packagePaths)
        options.packagePaths.push_back(path.toStdString());
    return options;
}

} // namespace

QString importMotionInteractively(QWidget* parent, const Document* current, const QStringList& packagePaths)
{
    const QString input = QFileDialog::getOpenFileName(parent, QObject::tr("Import motion"), QString(),
                                                       QObject::tr("Motions (*.csv *.yaml *.yml *.json *.bvh)"));
    if (input.isEmpty())
        return {};
    QString robot = current ? QString::fromStdString(current->model().sourcePath) : QString();
    if (robot.isEmpty() || QMessageBox::question(parent, QObject::tr("Import motion"),
                                                 QObject::tr("Import the motion for %1?").arg(QFileInfo(robot).fileName()),
                                                 QMessageBox::Yes | QMessageBox::No) != QMessageBox::Yes)
        robot = QFileDialog::getOpenFileName(parent, QObject::tr("The robot the motion is for"), QString(), QObject::tr("URDF (*.urdf *.xml)"));
    if (robot.isEmpty())
        return {};
    const QFileInfo info(input);
    const QString output = askOutput(parent, info.absolutePath() + "/" + info.completeBaseName() + ".marionette");
    if (output.isEmpty())
        return {};

    const std::string in = input.toStdString(), urdf = robot.toStdString(), out = output.toStdString();
    const UrdfOptions options = urdfOptions(packagePaths);
    const bool bvh = input.endsWith(".bvh", Qt::CaseInsensitive);
    const Outcome outcome = runWithProgress(parent, QObject::tr("Importing %1…").arg(info.fileName()), [=](const ReuseProgress& progress) -> Outcome {
        auto loaded = loadUrdfFile(urdf, options);
        if (!loaded)
            return {loaded.error(), {}};
        Result<Project> project = Error{};
        std::string report;
        if (bvh) {
            auto motion = readBvhFile(in);
            if (!motion)
                return {motion.error(), {}};
            MocapOptions mocap;
            mocap.progress = progress;
            MocapReport mocapReport;
            project = importBvhProject(motion.value(), loaded->model, urdf, out, mocap, &mocapReport);
            report = mocapReportText(mocapReport);
        } else {
            auto samples = readJointSamples(in);
            if (!samples)
                return {samples.error(), {}};
            ImportReport importReport;
            project = importTrajectoryProject(samples.value(), *loaded->model, urdf, out, ImportOptions{}, &importReport);
            report = importReportText(importReport);
        }
        if (!project)
            return {project.error(), {}};
        if (auto error = saveProject(out, *loaded->model, project.value()))
            return {error, {}};
        return {std::nullopt, QString::fromStdString(report)};
    });
    if (outcome.error) {
        QMessageBox::warning(parent, QObject::tr("Cannot import %1").arg(info.fileName()), QString::fromStdString(outcome.error->message()));
        return {};
    }
    QMessageBox box(QMessageBox::Information, QObject::tr("Motion imported"), QObject::tr("Imported %1 into %2.").arg(info.fileName(), output),
                    QMessageBox::Ok, parent);
    box.setDetailedText(outcome.report);
    box.exec();
    return output;
}

QString retargetInteractively(QWidget* parent, const Document& current, const QStringList& packagePaths)
{
    const QString robot = QFileDialog::getOpenFileName(parent, QObject::tr("Retarget to robot"), QString(), QObject::tr("URDF (*.urdf *.xml)"));
    if (robot.isEmpty())
        return {};
    const QString base = current.filePath().isEmpty() ? QFileInfo(robot).absolutePath() + "/retargeted" : current.filePath().chopped(11);
    const QString output = askOutput(parent, base + "_" + QFileInfo(robot).completeBaseName() + ".marionette");
    if (output.isEmpty())
        return {};
    const Project source = current.project();
    const std::shared_ptr<const Model> sourceModel = current.modelPointer();
    const std::string urdf = robot.toStdString(), out = output.toStdString();
    const UrdfOptions options = urdfOptions(packagePaths);
    const Outcome outcome = runWithProgress(parent, QObject::tr("Re-solving every key and the segments between them on %1…").arg(QFileInfo(robot).fileName()),
                                            [=](const ReuseProgress& progress) -> Outcome {
                                                auto loaded = loadUrdfFile(urdf, options);
                                                if (!loaded)
                                                    return {loaded.error(), {}};
                                                // the target's roles as its setup finds them, with the SRDF beside its URDF
                                                RobotRoles roles = detectRoles(*loaded->model);
                                                if (const std::string srdfPath = findSrdfBeside(urdf); !srdfPath.empty()) {
                                                    auto srdf = readSrdfFile(srdfPath);
                                                    if (!srdf)
                                                        return {srdf.error(), {}};
                                                    applySrdfRoles(*loaded->model, srdf.value(), roles);
                                                }
                                                RetargetReport report;
                                                auto project = retargetProject(source, *sourceModel, loaded->model, urdf, out, &report, 1e-3, progress, &roles,
                                                                               render::meshPointsReader());
                                                if (!project)
                                                    return {project.error(), {}};
                                                if (auto error = saveProject(out, *loaded->model, project.value()))
                                                    return {error, {}};
                                                return {std::nullopt, QString::fromStdString(retargetReportText(report))};
                                            });
    if (outcome.error) {
        QMessageBox::warning(parent, QObject::tr("Cannot retarget"), QString::fromStdString(outcome.error->message()));
        return {};
    }
    QMessageBox box(QMessageBox::Information, QObject::tr("Motion retargeted"), QObject::tr("Saved %1.").arg(output), QMessageBox::Ok, parent);
    box.setDetailedText(outcome.report);
    box.exec();
    return output;
}

} // namespace marionette::editor
