#pragma once
// The robot panel: the tree of links and joints.

#include <QTreeWidget>

namespace marionette::editor {

class Document;

// The robot's tree of links and joints; a click selects a link; the context menu pins it or
// makes it the anchor.
class RobotTreePanel : public QTreeWidget {
    Q_OBJECT
public:
    explicit RobotTreePanel(QWidget* parent = nullptr);
    void setDocument(Document* document);
    // Scrolls rows into view vertically only: a selection never shifts the tree sideways.
    void scrollTo(const QModelIndex& index, ScrollHint hint = EnsureVisible) override;

private:
    void rebuild();
    void showMenu(const QPoint& position);
    Document* m_document = nullptr;
    bool m_updating = false;
};

} // namespace marionette::editor
