// The joint panel: values, sliders, soft limits, locks and weights per degree of freedom.
#include "marionette/editor/jointpanel.hpp"

#include "marionette/editor/document.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QDropEvent>
#include <QFont>
#include <QFontMetrics>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QMenu>
#include <QMimeData>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QTableWidget>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace marionette::editor {

// ---- joint panel -----------------------------------------------------------------------------

JointPanel::JointPanel(QWidget* parent)
    : QWidget(parent), m_table(new QTableWidget(this)), m_keepTasks(new QCheckBox(tr("Keep tasks (re-solve)"), this)),
      m_valueMode(new QComboBox(this))
{
    m_keepTasks->setChecked(true);
    m_keepTasks->setToolTip(tr("When on, changing a joint re-solves the stack so that pinned tasks hold"));
    m_valueMode->addItem(tr("A value set here becomes the joint's rest target"), int(JointValueMode::RestTarget));
    m_valueMode->addItem(tr("A value set here locks the joint"), int(JointValueMode::Lock));
    m_valueMode->setToolTip(tr("A rest target is held by the rest pose wherever the tasks above leave the joint free, so the "
                               "next drag does not pull it back; a locked joint does not move at all until you unlock it"));
    connect(m_valueMode, &QComboBox::currentIndexChanged, this, [this] {
        if (m_document)
            m_document->setJointValueMode(JointValueMode(m_valueMode->currentData().toInt()));
    });
    auto* options = new QHBoxLayout;
    options->addWidget(m_keepTasks);
    options->addWidget(m_valueMode, 1);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addLayout(options);
    layout->addWidget(m_table);
    m_table->setColumnCount(ColumnCount);
    m_table->setHorizontalHeaderLabels(
        {tr("Joint"), tr("Value"), QString(), tr("Rest"), tr("Soft min"), tr("Soft max"), tr("URDF limits"), tr("Lock"), tr("Weight")});
    m_table->horizontalHeaderItem(Rest)->setToolTip(tr("The rest target: where the rest pose holds the joint when the tasks above leave it free"));
    m_table->verticalHeader()->hide();
    m_table->horizontalHeader()->setSectionResizeMode(Slider, QHeaderView::Stretch);
}

double JointPanel::displayFactor(int dof) const
{
    const Joint& joint = m_document->model().joints[m_document->model().dofJoints[dof]];
    return joint.type == JointType::Prismatic ? 1000.0 : 180.0 / M_PI;
}

void JointPanel::setDocument(Document* document)
{
    if (m_document)
        disconnect(m_document, nullptr, this, nullptr);
    m_document = document;
    rebuild();
    if (m_document) {
        m_document->setJointValueMode(JointValueMode(m_valueMode->currentData().toInt()));
        connect(m_document, &Document::configurationChanged, this, &JointPanel::refreshValues);
        connect(m_document, &Document::stackChanged, this, &JointPanel::refreshValues);
        connect(m_document, &Document::limitsChanged, this, &JointPanel::refreshLimits);
    }
}

void JointPanel::rebuild()
{
    m_updating = true;
    m_table->setRowCount(0);
    if (!m_document) {
        m_updating = false;
        return;
    }
    const Model& model = m_document->model();
    m_table->setRowCount(model.dofCount());
    for (int d = 0; d < model.dofCount(); ++d) {
        const Joint& joint = model.joints[model.dofJoints[d]];
        const double factor = displayFactor(d);
        const QString unit = joint.type == JointType::Prismatic ? tr(" mm") : tr(" °");
        const double urdfLower = std::isfinite(joint.limits.lower) ? joint.limits.lower * factor : -36000.0;
        const double urdfUpper = std::isfinite(joint.limits.upper) ? joint.limits.upper * factor : 36000.0;
        auto* name = new QTableWidgetItem(QString::fromStdString(joint.name));
        name->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
        m_table->setItem(d, Name, name);

        auto* value = new QDoubleSpinBox;
        value->setDecimals(joint.type == JointType::Prismatic ? 2 : 1);
        value->setRange(urdfLower, urdfUpper);
        value->setSuffix(unit);
        value->setKeyboardTracking(false);
        connect(value, &QDoubleSpinBox::valueChanged, this, [this, d](double shown) {
            if (!m_updating)
                m_document->setJointValue(d, shown / displayFactor(d), m_keepTasks->isChecked());
        });
        m_table->setCellWidget(d, Value, value);

        auto* slider = new QSlider(Qt::Horizontal);
        slider->setRange(0, 1000);
        // one drag of the slider, one undo entry
        connect(slider, &QSlider::sliderPressed, this, [this] {
            if (m_document)
                m_document->beginGesture();
        });
        connect(slider, &QSlider::sliderReleased, this, [this] {
            if (m_document)
                m_document->endGesture();
        });
        connect(slider, &QSlider::valueChanged, this, [this, d](int position) {
            if (m_updating)
                return;
            const double lower = m_document->lowerLimits()[d];
            const double upper = m_document->upperLimits()[d];
            const double lo = std::isfinite(lower) ? lower : -M_PI;
            const double hi = std::isfinite(upper) ? upper : M_PI;
            m_document->setJointValue(d, lo + (hi - lo) * position / 1000.0, m_keepTasks->isChecked());
        });
        m_table->setCellWidget(d, Slider, slider);

        auto* rest = new QTableWidgetItem;
        rest->setFlags(Qt::ItemIsEnabled);
        rest->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        m_table->setItem(d, Rest, rest);

        for (const int column : {int(SoftLower), int(SoftUpper)}) {
            auto* bound = new QDoubleSpinBox;
            bound->setDecimals(value->decimals());
            bound->setRange(urdfLower, urdfUpper);
            bound->setSuffix(unit);
            bound->setKeyboardTracking(false);
            connect(bound, &QDoubleSpinBox::valueChanged, this, [this, d] {
                if (m_updating)
                    return;
                const auto* lower = static_cast<QDoubleSpinBox*>(m_table->cellWidget(d, SoftLower));
                const auto* upper = static_cast<QDoubleSpinBox*>(m_table->cellWidget(d, SoftUpper));
                m_document->setSoftLimits(d, lower->value() / displayFactor(d), upper->value() / displayFactor(d));
            });
            m_table->setCellWidget(d, column, bound);
        }
        auto* range = new QTableWidgetItem(std::isfinite(joint.limits.lower)
                                               ? QStringLiteral("%1 … %2%3").arg(urdfLower, 0, 'f', 1).arg(urdfUpper, 0, 'f', 1).arg(unit)
                                               : tr("unbounded"));
        range->setFlags(Qt::ItemIsEnabled);
        m_table->setItem(d, Range, range);

        auto* lock = new QCheckBox;
        connect(lock, &QCheckBox::toggled, this, [this, d](bool on) {
            if (!m_updating)
                m_document->setJointLocked(d, on);
        });
        m_table->setCellWidget(d, Lock, lock);

        auto* weight = new QDoubleSpinBox;
        weight->setRange(0.01, 100.0);
        weight->setDecimals(2);
        weight->setKeyboardTracking(false);
        connect(weight, &QDoubleSpinBox::valueChanged, this, [this, d](double w) {
            if (!m_updating)
                m_document->setJointWeight(d, w);
        });
        m_table->setCellWidget(d, Weight, weight);
    }
    m_updating = false;
    refreshLimits();
    refreshValues();
    // the rest targets' column as wide as the widest value a rest target can take
    m_table->resizeColumnsToContents();
    int widest = m_table->columnWidth(Rest);
    const QFontMetrics metrics(m_table->font());
    for (int d = 0; d < model.dofCount(); ++d) {
        const auto* value = static_cast<QDoubleSpinBox*>(m_table->cellWidget(d, Value));
        for (const double bound : {value->minimum(), value->maximum()})
            widest = std::max(widest, metrics.horizontalAdvance(QString::number(bound, 'f', value->decimals()) + value->suffix()) + 12);
    }
    m_table->setColumnWidth(Rest, widest);
}

void JointPanel::refreshValues()
{
    if (!m_document || m_table->rowCount() != m_document->model().dofCount())
        return;
    m_updating = true;
    const Eigen::VectorXd& q = m_document->configuration();
    const Eigen::VectorXd lower = m_document->lowerLimits();
    const Eigen::VectorXd upper = m_document->upperLimits();
    for (int d = 0; d < q.size(); ++d) {
        static_cast<QDoubleSpinBox*>(m_table->cellWidget(d, Value))->setValue(q[d] * displayFactor(d));
        const double lo = std::isfinite(lower[d]) ? lower[d] : -M_PI;
        const double hi = std::isfinite(upper[d]) ? upper[d] : M_PI;
        auto* slider = static_cast<QSlider*>(m_table->cellWidget(d, Slider));
        if (!slider->isSliderDown())
            slider->setValue(hi > lo ? int(std::lround(1000.0 * (q[d] - lo) / (hi - lo))) : 0);
        // the rest target, and whether the joint sits on it (a joint the tasks above moved away
        // from its rest target is shown in italics)
        const double rest = m_document->restTarget(d);
        QTableWidgetItem* item = m_table->item(d, Rest);
        const int decimals = static_cast<QDoubleSpinBox*>(m_table->cellWidget(d, Value))->decimals();
        const QString unit = m_document->model().joints[m_document->model().dofJoints[d]].type == JointType::Prismatic ? tr(" mm") : tr(" °");
        item->setText(std::isfinite(rest) ? QString::number(rest * displayFactor(d), 'f', decimals) + unit : tr("none"));
        const bool away = std::isfinite(rest) && std::abs(rest - q[d]) * displayFactor(d) >= std::pow(10.0, -decimals);
        QFont font = item->font();
        font.setItalic(away);
        item->setFont(font);
        item->setToolTip(!std::isfinite(rest) ? tr("The stack has no rest-pose task: a value set here locks the joint")
                         : away            ? tr("The rest target; the tasks above hold the joint away from it now")
                                           : tr("The rest target; the joint is on it"));
    }
    m_updating = false;
}

void JointPanel::refreshLimits()
{
    if (!m_document || m_table->rowCount() != m_document->model().dofCount())
        return;
    m_updating = true;
    const Eigen::VectorXd lower = m_document->lowerLimits();
    const Eigen::VectorXd upper = m_document->upperLimits();
    const SolverOptions& options = m_document->solverOptions();
    for (int d = 0; d < lower.size(); ++d) {
        const double factor = displayFactor(d);
        auto* low = static_cast<QDoubleSpinBox*>(m_table->cellWidget(d, SoftLower));
        auto* high = static_cast<QDoubleSpinBox*>(m_table->cellWidget(d, SoftUpper));
        low->setValue(std::isfinite(lower[d]) ? lower[d] * factor : low->minimum());
        high->setValue(std::isfinite(upper[d]) ? upper[d] * factor : high->maximum());
        static_cast<QCheckBox*>(m_table->cellWidget(d, Lock))->setChecked(d < int(options.locked.size()) && options.locked[d]);
        static_cast<QDoubleSpinBox*>(m_table->cellWidget(d, Weight))
            ->setValue(options.jointWeights.size() == lower.size() ? options.jointWeights[d] : 1.0);
    }
    m_updating = false;
}

} // namespace marionette::editor
