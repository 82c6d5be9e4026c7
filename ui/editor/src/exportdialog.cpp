#include "marionette/editor/exportdialog.hpp"

#include "marionette/editor/document.hpp"
#include "marionette/editor/samples.hpp"

#include <marionette/trajectory_io.hpp>

#include <QCheckBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include <cmath>
#include <limits>

namespace marionette::editor {

ExportDialog::ExportDialog(Document& document, QWidget* parent)
    : QDialog(parent)
    , m_document(document)
    , m_cancelFlag(std::make_shared<std::atomic<bool>>(false))
    , m_done(std::make_shared<std::atomic<int>>(0))
    , m_total(std::make_shared<std::atomic<int>>(0))
{
    setObjectName(QStringLiteral("exportDialog"));
    setWindowTitle(tr("Export trajectory"));
    auto* layout = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    layout->addLayout(form);

    m_format = new QComboBox(this);
    m_format->addItem(tr("CSV with JSON sidecar (.csv)"), QStringLiteral(".csv"));
    m_format->addItem(tr("ROS 2 JointTrajectory YAML (.yaml)"), QStringLiteral(".yaml"));
    m_format->addItem(tr("glTF 2.0 (.gltf + .bin)"), QStringLiteral(".gltf"));
    m_format->addItem(tr("glTF 2.0 binary (.glb)"), QStringLiteral(".glb"));
    m_format->addItem(tr("Marionette JSON trajectory (.json)"), QStringLiteral(".json"));
    form->addRow(tr("Format:"), m_format);

    m_clip = new QComboBox(this);
    for (const Clip& clip : document.clips())
        m_clip->addItem(QString::fromStdString(clip.name), QString::fromStdString(clip.id));
    if (const Clip* current = document.currentClip())
        m_clip->setCurrentIndex(m_clip->findData(QString::fromStdString(current->id)));
    form->addRow(tr("Clip:"), m_clip);

    m_rate = new QDoubleSpinBox(this);
    m_rate->setRange(1, 10000);
    m_rate->setDecimals(2);
    m_rate->setSuffix(QStringLiteral(" Hz"));
    m_rate->setValue(document.project().exports.rate);
    m_rate->setToolTip(tr("Samples per second of playback"));
    form->addRow(tr("Rate:"), m_rate);

    auto* range = new QHBoxLayout;
    m_wholeClip = new QCheckBox(tr("Whole clip"), this);
    m_wholeClip->setChecked(true);
    m_from = new QDoubleSpinBox(this);
    m_to = new QDoubleSpinBox(this);
    for (QDoubleSpinBox* box : {m_from, m_to}) {
        box->setRange(0, 1e6);
        box->setDecimals(3);
        box->setSuffix(QStringLiteral(" s"));
        box->setEnabled(false);
    }
    m_from->setToolTip(tr("First playback time kept; the kept frames are timed from 0"));
    m_to->setToolTip(tr("Last playback time kept"));
    range->addWidget(m_wholeClip);
    range->addWidget(new QLabel(tr("from"), this));
    range->addWidget(m_from);
    range->addWidget(new QLabel(tr("to"), this));
    range->addWidget(m_to);
    form->addRow(tr("Range:"), range);
    connect(m_wholeClip, &QCheckBox::toggled, this, [this](bool whole) {
        m_from->setEnabled(!whole);
        m_to->setEnabled(!whole);
    });
    const auto clipChanged = [this] {
        if (const Clip* clip = m_document.findClip(m_clip->currentData().toString().toStdString())) {
            m_to->setValue(clip->playbackDuration());
            m_from->setValue(0.0);
        }
    };
    connect(m_clip, &QComboBox::currentIndexChanged, this, clipChanged);
    clipChanged();

    auto* file = new QHBoxLayout;
    m_path = new QLineEdit(this);
    m_path->setObjectName(QStringLiteral("exportPath"));
    auto* browse = new QPushButton(tr("Browse…"), this);
    file->addWidget(m_path, 1);
    file->addWidget(browse);
    form->addRow(tr("File:"), file);
    const QString folder = writableFolderFor(document.filePath()); // never the install or the source tree
    const QString stem = m_clip->currentText().isEmpty() ? QStringLiteral("trajectory") : m_clip->currentText();
    m_path->setText(folder.isEmpty() ? stem + QStringLiteral(".csv") : folder + QLatin1Char('/') + stem + QStringLiteral(".csv"));
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export to"), m_path->text(), tr("Trajectories (*%1)").arg(format()));
        if (!path.isEmpty())
            setOutputPath(path);
    });
    connect(m_format, &QComboBox::currentIndexChanged, this, &ExportDialog::updateExtension);

    m_progress = new QProgressBar(this);
    m_progress->setRange(0, 100);
    m_progress->setValue(0);
    m_progress->setFormat(tr("%v of %m frames"));
    layout->addWidget(m_progress);
    m_summary = new QLabel(this);
    m_summary->setObjectName(QStringLiteral("exportSummary"));
    m_summary->setWordWrap(true);
    m_summary->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(m_summary);

    auto* buttons = new QDialogButtonBox(this);
    m_export = buttons->addButton(tr("Export"), QDialogButtonBox::AcceptRole);
    m_cancel = buttons->addButton(QDialogButtonBox::Close);
    layout->addWidget(buttons);
    connect(m_export, &QPushButton::clicked, this, [this] { startExport(); });
    connect(m_cancel, &QPushButton::clicked, this, [this] {
        if (isRunning())
            cancelExport();
        else
            reject();
    });

    m_poll.setInterval(50);
    connect(&m_poll, &QTimer::timeout, this, [this] {
        m_progress->setMaximum(std::max(1, m_total->load()));
        m_progress->setValue(m_done->load());
    });
    connect(&m_watcher, &QFutureWatcher<Outcome>::finished, this, &ExportDialog::finish);
    resize(560, 320);
}

ExportDialog::~ExportDialog()
{
    *m_cancelFlag = true;
    m_watcher.waitForFinished();
}

void ExportDialog::setFormat(const QString& extension)
{
    const int index = m_format->findData(extension);
    if (index >= 0)
        m_format->setCurrentIndex(index);
}

QString ExportDialog::format() const
{
    return m_format->currentData().toString();
}

void ExportDialog::setClip(const std::string& clipId)
{
    const int index = m_clip->findData(QString::fromStdString(clipId));
    if (index >= 0)
        m_clip->setCurrentIndex(index);
}

void ExportDialog::setRate(double hertz)
{
    m_rate->setValue(hertz);
}

void ExportDialog::setRange(std::optional<std::pair<double, double>> range)
{
    m_wholeClip->setChecked(!range);
    if (range) {
        m_from->setValue(range->first);
        m_to->setValue(range->second);
    }
}

void ExportDialog::setOutputPath(const QString& path)
{
    m_path->setText(path);
    // the file's extension picks the format when it names one
    const QString suffix = QLatin1Char('.') + QFileInfo(path).suffix().toLower();
    if (m_format->findData(suffix) >= 0)
        setFormat(suffix);
}

QString ExportDialog::outputPath() const
{
    return m_path->text();
}

void ExportDialog::updateExtension()
{
    QString path = m_path->text();
    if (path.isEmpty())
        return;
    const QFileInfo info(path);
    const QString wanted = format();
    if (QLatin1Char('.') + info.suffix().toLower() == wanted)
        return;
    const QString base = info.suffix().isEmpty() ? path : path.left(path.size() - info.suffix().size() - 1);
    m_path->setText(base + wanted);
}

bool ExportDialog::startExport()
{
    if (isRunning())
        return false;
    m_succeeded = false;
    const Clip* clip = m_document.findClip(m_clip->currentData().toString().toStdString());
    QString path = m_path->text().trimmed();
    if (!clip) {
        m_summary->setText(tr("Choose a clip to export."));
        return false;
    }
    if (path.isEmpty()) {
        m_summary->setText(tr("Choose the file to write."));
        return false;
    }
    if (!writerForPath(path.toStdString())) {
        m_summary->setText(tr("%1: unknown trajectory format: use .csv, .yaml, .gltf, .glb or .json").arg(path));
        return false;
    }
    BakeOptions options;
    options.rate = m_rate->value();
    if (!m_wholeClip->isChecked()) {
        options.startTime = m_from->value();
        options.endTime = m_to->value();
    }
    *m_cancelFlag = false;
    *m_done = 0;
    *m_total = frameCountOf(*clip, options.rate);
    auto cancel = m_cancelFlag;
    auto done = m_done;
    auto total = m_total;
    options.progress = [done, total](int frames, int all) {
        *done = frames;
        *total = all;
    };
    options.cancelled = [cancel] { return cancel->load(); };
    const Project project = m_document.project();
    auto model = m_document.modelPointer();
    const Clip copy = *clip;
    const std::string file = path.toStdString();
    m_export->setEnabled(false);
    m_cancel->setText(tr("Cancel"));
    m_summary->setText(tr("Baking '%1' at %2 Hz…").arg(QString::fromStdString(clip->name)).arg(options.rate));
    m_poll.start();
    m_watcher.setFuture(QtConcurrent::run([project, model, copy, file, options]() -> Outcome {
        Outcome outcome;
        auto exported = exportClip(project, model, copy, file, options);
        if (exported)
            outcome.summary = std::move(exported.value());
        else
            outcome.error = exported.error().message();
        return outcome;
    }));
    return true;
}

void ExportDialog::cancelExport()
{
    *m_cancelFlag = true;
}

void ExportDialog::finish()
{
    m_poll.stop();
    m_export->setEnabled(true);
    m_cancel->setText(tr("Close"));
    const Outcome outcome = m_watcher.result();
    if (!outcome.summary) {
        m_progress->setValue(0);
        m_summary->setText(*m_cancelFlag ? tr("Export cancelled; nothing was written.") : tr("Export failed: %1").arg(QString::fromStdString(outcome.error)));
        return;
    }
    const ExportSummary& s = *outcome.summary;
    m_progress->setMaximum(std::max(1, m_total->load()));
    m_progress->setValue(m_progress->maximum());
    m_succeeded = true;
    QStringList files;
    for (const std::string& f : s.files)
        files << QString::fromStdString(f);
    const QString verdict = s.report.feasible() ? tr("feasible")
                                                : tr("NOT feasible: %n violation(s) (see the timeline or 'marionette-cli check')", nullptr, int(s.report.violations.size()));
    m_summary->setText(tr("Wrote %1.\n%2 frames, %3 s at %4 Hz, %5 whole-body solves, in %6 s.\nWorst task residual %7 (m or rad)%8; %9.")
                           .arg(files.join(QStringLiteral(", ")))
                           .arg(s.baked.frameCount())
                           .arg(s.baked.duration(), 0, 'g', 6)
                           .arg(s.baked.rate, 0, 'g', 6)
                           .arg(s.baked.solves)
                           .arg(s.seconds, 0, 'f', 2)
                           .arg(s.worstResidual, 0, 'g', 3)
                           .arg(s.worstTask.empty() ? QString() : QStringLiteral(" (%1)").arg(QString::fromStdString(s.worstTask)))
                           .arg(verdict));
}

bool ExportDialog::waitForFinished(int timeoutMs)
{
    QElapsedTimer clock;
    clock.start();
    while ((isRunning() || m_poll.isActive()) && clock.elapsed() < timeoutMs)
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    return !isRunning() && !m_poll.isActive();
}

QString ExportDialog::summary() const
{
    return m_summary->text();
}

} // namespace marionette::editor
