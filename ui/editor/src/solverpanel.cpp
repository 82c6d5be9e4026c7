// The solver status: the last solve's verdict, levels and residuals.
#include "marionette/editor/panels.hpp"

#include "marionette/editor/document.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QDropEvent>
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

// ---- solver status ---------------------------------------------------------------------------

SolverPanel::SolverPanel(QWidget* parent) : QWidget(parent), m_label(new QLabel(this))
{
    auto* layout = new QVBoxLayout(this);
    m_label->setWordWrap(true);
    m_label->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    m_label->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(m_label);
    layout->addStretch();
}

void SolverPanel::setDocument(Document* document)
{
    if (m_document)
        disconnect(m_document, nullptr, this, nullptr);
    m_document = document;
    if (m_document)
        connect(m_document, &Document::solved, this, &SolverPanel::refresh);
    refresh();
}

QString SolverPanel::text() const { return m_label->text(); }

void SolverPanel::refresh()
{
    if (!m_document || !m_document->lastSolve()) {
        m_label->setText(tr("No solve yet: drag a link in the view."));
        return;
    }
    const SolveResult& result = *m_document->lastSolve();
    QString text = tr("<b>%1</b><br>%2 iterations, %3 ms")
                       .arg(QString::fromStdString(std::string(toString(result.status))))
                       .arg(result.iterations)
                       .arg(result.timeMs, 0, 'f', 2);
    for (const LevelReport& level : result.levels) {
        text += tr("<br>level %1: rank %2 of %3, defect %4").arg(level.level).arg(level.rank).arg(level.rows).arg(level.rankDefect, 0, 'f', 2);
        if (level.rankDefect > 0.5)
            text += tr(" <span style='color:#e68c28'>near singular</span>");
    }
    for (const TaskReport& task : result.tasks) {
        const bool reached = task.residual < 1e-3;
        text += tr("<br>%1%2: %3%4")
                    .arg(reached ? QString() : QStringLiteral("<span style='color:#e6503c'>"))
                    .arg(QString::fromStdString(task.id))
                    .arg(task.residual, 0, 'g', 3)
                    .arg(reached ? QString() : tr(" (not reached)</span>"));
    }
    m_label->setText(text);
}

} // namespace marionette::editor
