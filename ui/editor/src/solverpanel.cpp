// The solver status: the last solve's verdict, levels and residuals.
#include "marionette/editor/solverpanel.hpp"

#include "marionette/editor/document.hpp"
#include "marionette/editor/wording.hpp"

#include <QLabel>
#include <QVBoxLayout>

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
    const TaskStack& stack = m_document->stack();
    const Model& model = m_document->model();
    QString text = tr("<b>%1</b><br>%n iteration(s), %2 ms", nullptr, result.iterations)
                       .arg(solveSummary(result, stack, model).toHtmlEscaped())
                       .arg(result.timeMs, 0, 'f', 2);
    // a level's rank defect is news only where it keeps one of its tasks from its target
    for (const LevelReport& level : result.levels) {
        text += tr("<br>level %1: rank %2 of %3").arg(level.level).arg(level.rank).arg(level.rows);
        if (defectMatters(level, result, stack))
            text += tr(" <span style='color:#e68c28'>too few free directions for its tasks</span>");
    }
    for (const TaskReport& report : result.tasks) {
        const Task* task = stack.find(report.id);
        if (!task)
            continue;
        const QString name = QString::fromStdString(task->name.empty() ? task->id : task->name).toHtmlEscaped();
        if (task->kind == TaskKind::Posture)
            text += tr("<br>%1: gives way where the tasks above need it").arg(name);
        else if (taskMissed(*task, report))
            text += tr("<br><span style='color:#e6503c'>%1: %2 short of its target</span>").arg(name, residualText(*task, model, report.residual));
        else
            text += tr("<br>%1: met").arg(name);
    }
    m_label->setText(text);
}

} // namespace marionette::editor
