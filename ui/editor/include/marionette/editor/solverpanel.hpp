#pragma once
// The solver panel: the last solve.

#include <QString>
#include <QWidget>

class QLabel;

namespace marionette::editor {

class Document;

// The last solve: status, iterations, time, residuals, unreachable targets and near-singular
// levels.
class SolverPanel : public QWidget {
    Q_OBJECT
public:
    explicit SolverPanel(QWidget* parent = nullptr);
    void setDocument(Document* document);
    QString text() const;

private:
    void refresh();
    Document* m_document = nullptr;
    QLabel* m_label = nullptr;
};

} // namespace marionette::editor
