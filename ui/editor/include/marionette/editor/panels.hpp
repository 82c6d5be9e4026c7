#pragma once
// The editor's dock panels. Each shows the document and edits it through the document's edit
// functions; none keeps state of its own beyond what is on screen.

#include <QTreeWidget>
#include <QWidget>

#include <string>

class QCheckBox;
class QLabel;
class QTableWidget;
class QFormLayout;
class QDoubleSpinBox;
class QComboBox;
class QMenu;

namespace marionette {
struct Task;
}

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

// The joints: value with slider (degrees or millimetres, unit shown), soft limits inside the
// URDF's (shown), lock and weight. Typing a value is forward kinematics; "keep tasks" re-solves.
class JointPanel : public QWidget {
    Q_OBJECT
public:
    explicit JointPanel(QWidget* parent = nullptr);
    void setDocument(Document* document);
    QTableWidget* table() const { return m_table; }
    QCheckBox* keepTasks() const { return m_keepTasks; }
    // What a value set here becomes: the joint's rest target, or a locked value.
    QComboBox* valueMode() const { return m_valueMode; }

    // Rest: the rest target the rest-pose task holds the joint at (what a set value becomes).
    enum Column { Name, Value, Slider, Rest, SoftLower, SoftUpper, Range, Lock, Weight, ColumnCount };
    // Display unit factor of a degree of freedom: degrees per radian, millimetres per metre.
    double displayFactor(int dof) const;

private:
    void rebuild();
    void refreshValues();
    void refreshLimits();

    Document* m_document = nullptr;
    QTableWidget* m_table = nullptr;
    QCheckBox* m_keepTasks = nullptr;
    QComboBox* m_valueMode = nullptr;
    bool m_updating = false;
    int m_sliderDrag = 0;
};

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

// What is selected: the link (mass, world position, pin), the task (kind, base, weight,
// controlled axes, target), with the task's weight and axes editable, and the selected keys
// (time, interpolation toward the next key, space of that segment), editable.
class PropertiesPanel : public QWidget {
    Q_OBJECT
public:
    explicit PropertiesPanel(QWidget* parent = nullptr);
    void setDocument(Document* document);
    QComboBox* keyInterpolation() const { return m_keyInterpolation; }
    QComboBox* keySpace() const { return m_keySpace; }

private:
    void refresh();
    void refreshKeys();
    Document* m_document = nullptr;
    QLabel* m_link = nullptr;
    QLabel* m_task = nullptr;
    QDoubleSpinBox* m_weight = nullptr;
    QComboBox* m_axes = nullptr;
    QLabel* m_key = nullptr;
    QDoubleSpinBox* m_keyTime = nullptr;
    QComboBox* m_keyInterpolation = nullptr;
    QComboBox* m_keySpace = nullptr;
    bool m_updating = false;
};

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
