#pragma once
// The task stack panel: levels and tasks, reordered by drag and drop, with live residuals.

#include <QTreeWidget>
#include <QWidget>

#include <string>

class QMenu;

namespace marionette::editor {

class Document;

// The stack of tasks: priority levels as groups with their tasks. Tasks are dragged between
// levels and reordered by drag and drop; the checkbox enables a task; the columns show the
// weight and the live residual, and each level its rank and rank defect.
class TaskTree : public QTreeWidget {
    Q_OBJECT
public:
    explicit TaskTree(QWidget* parent = nullptr);
    void setDocument(Document* document);
    void rebuild();    // the structure: levels and tasks
    void updateRows(); // the texts of the rows as they are (residuals, ranks, unkeyed marks)
    // The level item of `level`, or null.
    QTreeWidgetItem* levelItem(int level) const;
    QTreeWidgetItem* taskItem(const std::string& id) const;
    static std::string taskId(const QTreeWidgetItem* item);
    static int levelOf(const QTreeWidgetItem* item); // the level a level item stands for

protected:
    void dropEvent(QDropEvent* event) override;
    void dragMoveEvent(QDragMoveEvent* event) override;

private:
    void updateAvoidanceRow(QTreeWidgetItem* row);
    Document* m_document = nullptr;
    bool m_rebuilding = false;
};

class TaskPanel : public QWidget {
    Q_OBJECT
public:
    explicit TaskPanel(QWidget* parent = nullptr);
    void setDocument(Document* document);
    TaskTree* tree() const { return m_tree; }
    // The Add button's menu: one action per task kind, on the selected link.
    QMenu* addMenu() const { return m_addMenu; }

    // Adds a task of `kind` on the selected link (or the robot), seen from the anchor, through
    // a small form; with `interactive` false the defaults are used without asking.
    void addTask(int kind, bool interactive = true);
    void removeSelected();
    void changeSelectedLevel(int delta);

private:
    Document* m_document = nullptr;
    TaskTree* m_tree = nullptr;
    QMenu* m_addMenu = nullptr;
};

} // namespace marionette::editor
