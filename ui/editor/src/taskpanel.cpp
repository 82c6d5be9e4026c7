// The task stack panel: the tree of priority levels and tasks, and its buttons.
#include "marionette/editor/taskpanel.hpp"

#include "marionette/editor/document.hpp"
#include "marionette/editor/wording.hpp"

#include <marionette/task_kind.hpp>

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

namespace {

constexpr int TaskIdRole = Qt::UserRole + 1;
constexpr int LevelRole = Qt::UserRole + 2;
constexpr int LoopLevel = -1000000; // the group of loop closures, above every level
constexpr int AvoidanceLevel = -2000000; // the self-collision row, above everything

int displayLevel(const Task& task) { return task.kind == TaskKind::LoopClosure ? LoopLevel : task.level; }

QString taskLabel(const Task& task) { return QString::fromStdString(task.name.empty() ? task.id : task.name); }

const TaskReport* reportOf(const Document& document, const std::string& id)
{
    if (!document.lastSolve())
        return nullptr;
    for (const TaskReport& report : document.lastSolve()->tasks)
        if (report.id == id)
            return &report;
    return nullptr;
}

} // namespace


// ---- task tree -------------------------------------------------------------------------------

TaskTree::TaskTree(QWidget* parent) : QTreeWidget(parent)
{
    setColumnCount(4);
    setHeaderLabels({tr("Task"), tr("Kind"), tr("Weight"), tr("Residual")});
    // the names are what tells l_hand from r_hand: their column fits them, the others take the rest
    // (a narrow dock scrolls sideways rather than cut a name)
    for (int column = 0; column < 4; ++column)
        header()->setSectionResizeMode(column, QHeaderView::ResizeToContents);
    header()->setStretchLastSection(true);
    setTextElideMode(Qt::ElideMiddle);
    // DragDrop rather than InternalMove: the drop is ours to interpret (dropEvent), and drops
    // from elsewhere are refused there
    setDragDropMode(QAbstractItemView::DragDrop);
    setSelectionMode(QAbstractItemView::SingleSelection);
    setDefaultDropAction(Qt::MoveAction);
    viewport()->setAcceptDrops(true);
    connect(this, &QTreeWidget::itemChanged, this, [this](QTreeWidgetItem* item, int column) {
        if (m_rebuilding || !m_document || column != 0)
            return;
        // the edit rebuilds the tree: it runs after the item's signal is done with the item
        const bool checked = item->checkState(0) == Qt::Checked;
        if (!item->parent() && levelOf(item) == AvoidanceLevel) {
            QMetaObject::invokeMethod(this, [this, checked] {
                if (m_document)
                    m_document->setCollisionAvoidance(checked, m_document->collisionMargin());
            }, Qt::QueuedConnection);
            return;
        }
        const std::string id = taskId(item);
        if (!id.empty())
            QMetaObject::invokeMethod(this, [this, id, checked] {
                if (m_document)
                    m_document->setTaskEnabled(id, checked);
            }, Qt::QueuedConnection);
    });
    // a double click on the self-collision row asks for its margin
    connect(this, &QTreeWidget::itemDoubleClicked, this, [this](QTreeWidgetItem* item) {
        if (!m_document || item->parent() || levelOf(item) != AvoidanceLevel)
            return;
        bool ok = false;
        const double millimetres = QInputDialog::getDouble(this, tr("Self-collision margin"), tr("Keep link pairs apart by at least (mm):"),
                                                           m_document->collisionMargin() * 1000.0, 0.0, 200.0, 1, &ok);
        if (ok)
            m_document->setCollisionAvoidance(m_document->avoidsCollisions(), millimetres / 1000.0);
    });
    connect(this, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem* item) {
        if (!m_rebuilding && m_document && item)
            m_document->selectTask(taskId(item));
    });
}

void TaskTree::setDocument(Document* document)
{
    if (m_document)
        disconnect(m_document, nullptr, this, nullptr);
    m_document = document;
    if (m_document) {
        // the structure rebuilds the tree; targets, solves and unkeyed changes update its rows
        connect(m_document, &Document::stackChanged, this, &TaskTree::rebuild);
        connect(m_document, &Document::targetsChanged, this, &TaskTree::updateRows);
        connect(m_document, &Document::solved, this, &TaskTree::updateRows);
        connect(m_document, &Document::unkeyedChanged, this, &TaskTree::updateRows);
        connect(m_document, &Document::selectionChanged, this, [this] {
            if (QTreeWidgetItem* item = taskItem(m_document->selectedTask()); item && item != currentItem()) {
                const QSignalBlocker blocker(this);
                setCurrentItem(item);
            }
        });
    }
    rebuild();
}

std::string TaskTree::taskId(const QTreeWidgetItem* item)
{
    return item ? item->data(0, TaskIdRole).toString().toStdString() : std::string();
}

int TaskTree::levelOf(const QTreeWidgetItem* item)
{
    return item ? item->data(0, LevelRole).toInt() : 0;
}

QTreeWidgetItem* TaskTree::levelItem(int level) const
{
    for (int i = 0; i < topLevelItemCount(); ++i)
        if (levelOf(topLevelItem(i)) == level)
            return topLevelItem(i);
    return nullptr;
}

QTreeWidgetItem* TaskTree::taskItem(const std::string& id) const
{
    if (id.empty())
        return nullptr;
    for (int i = 0; i < topLevelItemCount(); ++i)
        for (int j = 0; j < topLevelItem(i)->childCount(); ++j)
            if (taskId(topLevelItem(i)->child(j)) == id)
                return topLevelItem(i)->child(j);
    return nullptr;
}

void TaskTree::rebuild()
{
    m_rebuilding = true;
    const std::string current = m_document ? m_document->selectedTask() : std::string();
    clear();
    if (!m_document) {
        m_rebuilding = false;
        return;
    }
    const Document& document = *m_document;
    std::set<int> levels;
    for (const Task& task : document.stack().tasks)
        levels.insert(displayLevel(task));
    int next = 1;
    for (const int level : levels)
        if (level != LoopLevel)
            next = std::max(next, level + 1);
    levels.insert(next); // an empty level to drop tasks into
    std::map<int, const LevelReport*> reports;
    if (document.lastSolve())
        for (const LevelReport& report : document.lastSolve()->levels)
            reports[report.level] = &report;
    // self-collision avoidance: an inequality above every task, on or off, with its margin
    auto* avoidance = new QTreeWidgetItem(this);
    avoidance->setData(0, LevelRole, AvoidanceLevel);
    avoidance->setFlags(Qt::ItemIsEnabled | Qt::ItemIsUserCheckable);
    for (const int level : levels) {
        auto* group = new QTreeWidgetItem(this);
        group->setData(0, LevelRole, level);
        group->setFlags(Qt::ItemIsEnabled | Qt::ItemIsDropEnabled);
        group->setFirstColumnSpanned(true);
    }
    for (const Task& task : document.stack().tasks) {
        QTreeWidgetItem* group = levelItem(displayLevel(task));
        auto* item = new QTreeWidgetItem(group);
        item->setData(0, TaskIdRole, QString::fromStdString(task.id));
        item->setData(0, LevelRole, displayLevel(task));
        Qt::ItemFlags flags = Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsUserCheckable;
        if (task.kind != TaskKind::LoopClosure)
            flags |= Qt::ItemIsDragEnabled;
        item->setFlags(flags);
        if (task.id == current)
            setCurrentItem(item);
    }
    m_rebuilding = false;
    updateRows();
    expandAll();
}

void TaskTree::updateRows()
{
    if (!m_document)
        return;
    const Document& document = *m_document;
    // rows stand for the tasks as they are: a change of the structure rebuilds instead
    int rows = 0;
    for (int i = 0; i < topLevelItemCount(); ++i)
        rows += topLevelItem(i)->childCount();
    if (rows != int(document.stack().tasks.size())) {
        rebuild();
        return;
    }
    for (const Task& task : document.stack().tasks) {
        const QTreeWidgetItem* row = taskItem(task.id);
        if (!row || levelOf(row) != displayLevel(task)) {
            rebuild();
            return;
        }
    }
    m_rebuilding = true;
    std::map<int, const LevelReport*> reports;
    if (document.lastSolve())
        for (const LevelReport& report : document.lastSolve()->levels)
            reports[report.level] = &report;
    for (int i = 0; i < topLevelItemCount(); ++i) {
        QTreeWidgetItem* group = topLevelItem(i);
        const int level = levelOf(group);
        if (level == AvoidanceLevel) {
            updateAvoidanceRow(group);
            continue;
        }
        QString text = level == LoopLevel ? tr("Loop closures") : tr("Level %1").arg(level);
        const bool empty = group->childCount() == 0;
        if (empty)
            text += tr(" (drop a task here)");
        group->setForeground(0, palette().color(QPalette::Text));
        group->setToolTip(0, QString());
        if (const auto report = reports.find(level); report != reports.end() && !empty) {
            const LevelReport& levelReport = *report->second;
            // a balance inside its region asks nothing: its rank is 0 by design, not a defect
            bool regions = true;
            for (const Task& task : document.stack().tasks)
                if (task.enabled && task.level == level && task.kind != TaskKind::LoopClosure)
                    regions = regions && !task.region.empty();
            if (regions && levelReport.rank == 0 && level != LoopLevel) {
                group->setText(0, text + tr(" · inside its region"));
                group->setToolTip(0, tr("The centre of mass is inside the region its task allows, so the task leaves the body free; "
                                        "near the region's edge it holds the centre of mass again."));
                continue;
            }
            text += tr(" · rank %1 of %2").arg(levelReport.rank).arg(levelReport.rows);
            // a rank below the rows is news only where it keeps a task of the level from its target
            if (level != LoopLevel && defectMatters(levelReport, *document.lastSolve(), document.stack())) {
                group->setForeground(0, QColor(230, 140, 40));
                group->setToolTip(0, tr("The levels above leave this level too few free directions: its tasks cannot all be met at once."));
            } else if (levelReport.rank < levelReport.rows) {
                group->setToolTip(0, tr("This level works in the directions the levels above leave free; its tasks are met as far as they need."));
            }
        }
        group->setText(0, text);
    }
    const std::vector<std::string> unkeyed = document.unkeyedTasks();
    for (const Task& task : document.stack().tasks) {
        QTreeWidgetItem* item = taskItem(task.id);
        const bool changed = std::find(unkeyed.begin(), unkeyed.end(), task.id) != unkeyed.end();
        item->setText(0, changed ? tr("%1 ◇ unkeyed").arg(taskLabel(task)) : taskLabel(task));
        item->setForeground(0, changed ? QColor(230, 140, 40) : palette().color(QPalette::Text));
        const QString full = tr("%1 (%2 on level %3)").arg(taskLabel(task), taskKindName(task.kind)).arg(task.level);
        item->setToolTip(0, changed ? tr("%1: changed but not keyed; K keys it, it goes when the time changes").arg(full) : full);
        item->setText(1, taskKindName(task.kind));
        item->setText(2, QString::number(task.weight, 'g', 3));
        const TaskReport* report = reportOf(document, task.id);
        const Model& model = document.model();
        const bool missed = report && taskMissed(task, *report);
        item->setText(3, !report ? QString() : task.kind == TaskKind::Posture ? tr("gives way") : missed ? residualText(task, model, report->residual) : tr("met"));
        item->setCheckState(0, task.enabled ? Qt::Checked : Qt::Unchecked);
        item->setForeground(3, missed ? QColor(230, 80, 60) : palette().color(QPalette::Text));
        item->setToolTip(3, missed ? tr("%1 short of its target: out of reach, or held back by a more important task or a joint limit.")
                                         .arg(residualText(task, model, report->residual))
                                   : QString());
    }
    m_rebuilding = false;
}

void TaskTree::updateAvoidanceRow(QTreeWidgetItem* row)
{
    const Document& document = *m_document;
    const bool on = document.avoidsCollisions();
    const QString margin = tr("%1 mm").arg(document.collisionMargin() * 1000.0, 0, 'g', 3);
    row->setCheckState(0, on ? Qt::Checked : Qt::Unchecked);
    row->setText(0, tr("Self-collision: pairs ≥ %1 apart").arg(margin));
    row->setText(1, tr("avoidance"));
    row->setToolTip(0, on ? tr("Every solve keeps the robot's checked link pairs at least %1 apart, above every task. "
                               "Double-click to change the margin.").arg(margin)
                          : tr("Off: the solver lets links pass through each other (check and the timeline still report it). "
                               "Tick to keep the pairs %1 apart; double-click to change the margin.").arg(margin));
    const ClosestPair& pair = document.closestPair();
    QString closest;
    if (on && pair.first >= 0 && std::isfinite(pair.distance))
        closest = tr("%1 %2 mm").arg(document.closestPairName()).arg(pair.distance * 1000.0, 0, 'f', 1);
    row->setText(3, closest);
    const bool holding = on && pair.constraints > 0;
    row->setForeground(3, holding ? QColor(230, 140, 40) : palette().color(QPalette::Text));
    row->setToolTip(3, holding ? tr("The closest pair is held at the margin: the tasks below give way there.") : QString());
}

void TaskTree::dragMoveEvent(QDragMoveEvent* event)
{
    QTreeWidget::dragMoveEvent(event);
    if (!event->source() || event->source() == this)
        event->acceptProposedAction();
}

void TaskTree::dropEvent(QDropEvent* event)
{
    if (!m_document || (event->source() && event->source() != this)) {
        event->ignore();
        return;
    }
    const QList<QTreeWidgetItem*> selected = selectedItems();
    const std::string moved = taskId(selected.isEmpty() ? currentItem() : selected.first());
    const Task* task = m_document->stack().find(moved);
    if (!task || task->kind == TaskKind::LoopClosure) {
        event->ignore();
        return;
    }
    // where it lands: a level, and before which of that level's other tasks
    QTreeWidgetItem* target = itemAt(event->position().toPoint());
    int level = 0;
    std::string before; // the task it goes in front of; empty: the end of the level
    if (!target) {
        level = levelOf(topLevelItem(topLevelItemCount() - 1)); // the empty level at the bottom
    } else if (!target->parent()) {
        level = levelOf(target);
    } else {
        level = levelOf(target->parent());
        if (taskId(target) == moved) {
            event->ignore();
            return;
        }
        const int row = target->parent()->indexOfChild(target);
        const bool after = dropIndicatorPosition() != QAbstractItemView::AboveItem;
        for (int r = after ? row + 1 : row; r < target->parent()->childCount(); ++r) {
            if (taskId(target->parent()->child(r)) != moved) {
                before = taskId(target->parent()->child(r));
                break;
            }
        }
    }
    if (level == LoopLevel || level == AvoidanceLevel) {
        event->ignore();
        return;
    }
    // that place as an index into the stack without the moved task
    std::vector<std::string> order;
    for (const Task& t : m_document->stack().tasks)
        if (t.id != moved)
            order.push_back(t.id);
    int index = int(order.size());
    int lastOfLevel = -1;
    for (int i = 0; i < int(order.size()); ++i) {
        if (order[i] == before) {
            index = i;
            lastOfLevel = -1;
            break;
        }
        if (displayLevel(*m_document->stack().find(order[i])) == level)
            lastOfLevel = i;
    }
    if (before.empty() && lastOfLevel >= 0)
        index = lastOfLevel + 1;
    event->setDropAction(Qt::IgnoreAction);
    event->accept();
    // rebuild after the drag machinery is done with the items
    QMetaObject::invokeMethod(this, [this, moved, level, index] { m_document->moveTask(moved, level, index); }, Qt::QueuedConnection);
}

// ---- task panel ------------------------------------------------------------------------------

TaskPanel::TaskPanel(QWidget* parent) : QWidget(parent), m_tree(new TaskTree(this))
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    auto* buttons = new QHBoxLayout;
    auto* add = new QToolButton(this);
    add->setText(tr("Add"));
    add->setToolTip(tr("Add a task on the selected link"));
    add->setPopupMode(QToolButton::InstantPopup);
    auto* menu = new QMenu(add);
    m_addMenu = menu;
    // the tasks on a link first, the pose after the position and orientation it combines
    const TaskKind kinds[] = {TaskKind::Position,     TaskKind::Orientation, TaskKind::Pose,    TaskKind::AxisAlignment,
                              TaskKind::CenterOfMass, TaskKind::JointValue,  TaskKind::Posture, TaskKind::LoopClosure};
    for (const TaskKind kind : kinds) {
        const int value = static_cast<int>(kind);
        QString label = taskKindName(kind);
        label[0] = label[0].toUpper();
        menu->addAction(label, this, [this, value] { addTask(value); });
    }
    add->setMenu(menu);
    auto* remove = new QPushButton(tr("Remove"), this);
    auto* up = new QPushButton(tr("Raise"), this);
    up->setToolTip(tr("Move the task one level up (more important)"));
    auto* down = new QPushButton(tr("Lower"), this);
    down->setToolTip(tr("Move the task one level down (less important)"));
    connect(remove, &QPushButton::clicked, this, &TaskPanel::removeSelected);
    connect(up, &QPushButton::clicked, this, [this] { changeSelectedLevel(-1); });
    connect(down, &QPushButton::clicked, this, [this] { changeSelectedLevel(1); });
    buttons->addWidget(add);
    buttons->addWidget(remove);
    buttons->addWidget(up);
    buttons->addWidget(down);
    buttons->addStretch();
    layout->addLayout(buttons);
    layout->addWidget(m_tree);
}

void TaskPanel::setDocument(Document* document)
{
    m_document = document;
    m_tree->setDocument(document);
}

void TaskPanel::addTask(int kindValue, bool interactive)
{
    if (!m_document)
        return;
    Document& document = *m_document;
    const Model& model = document.model();
    const auto kind = static_cast<TaskKind>(kindValue);
    const int anchor = document.anchorLink();
    int link = document.selectedLink() >= 0 ? document.selectedLink() : model.linkCount() - 1;
    Task task;
    task.kind = kind;
    task.base = anchor;
    task.link = link;
    const KinematicsData& kinematics = document.kinematics();
    const Eigen::Isometry3d placement = relativeTransform(model, kinematics, anchor, link);
    task.targetPosition = placement.translation();
    task.targetOrientation = Eigen::Quaterniond(placement.linear());
    task.targetDirection = placement.linear() * task.axisInLink;
    const QString linkName = QString::fromStdString(model.links[link].name);
    // what a new task of the kind starts as depends on what it moves
    const TaskSubject subject = behaviourOf(kind).subject;
    switch (subject) {
    case TaskSubject::Link:
        task.level = 3;
        task.id = std::string(toString(kind)) + "_" + model.links[link].name;
        task.name = QStringLiteral("%1 %2").arg(taskKindName(kind), linkName).toStdString();
        break;
    case TaskSubject::CenterOfMass:
        task.level = 2;
        task.link = -1;
        task.id = "center_of_mass";
        task.name = "centre of mass";
        task.linearAxes = AxisSelection::plane(2); // x/y over the support, height free
        task.linearAxes = AxisSelection{};
        task.linearAxes.axes = {true, true, false};
        task.targetPosition = centerOfMass(model, kinematics, anchor);
        break;
    case TaskSubject::Joint: {
        int dof = 0;
        if (interactive) {
            QStringList names;
            for (int d = 0; d < model.dofCount(); ++d)
                names << QString::fromStdString(model.joints[model.dofJoints[d]].name);
            bool ok = false;
            const QString chosen = QInputDialog::getItem(this, tr("Joint value task"), tr("Joint:"), names, 0, false, &ok);
            if (!ok)
                return;
            dof = int(names.indexOf(chosen));
        }
        task.link = -1;
        task.level = 4;
        task.dof = dof;
        task.targetValue = document.configuration()[dof];
        task.id = "joint_" + model.joints[model.dofJoints[dof]].name;
        task.name = "joint " + model.joints[model.dofJoints[dof]].name;
        break;
    }
    case TaskSubject::AllJoints:
        task.link = -1;
        task.level = 9;
        task.weight = 0.1;
        task.restPose = document.configuration();
        task.id = "rest_pose";
        task.name = "rest pose";
        break;
    case TaskSubject::LinkPair: {
        int other = 0;
        if (interactive) {
            QStringList names;
            for (const Link& l : model.links)
                names << QString::fromStdString(l.name);
            bool ok = false;
            const QString chosen = QInputDialog::getItem(this, tr("Loop closure"), tr("Close %1 with:").arg(linkName), names, 0, false, &ok);
            if (!ok)
                return;
            other = int(names.indexOf(chosen));
        }
        task.base = link;
        task.otherLink = other;
        task.closureOffset = relativeTransform(model, kinematics, link, other);
        task.level = 1; // loop closures are always solved first, whatever their level
        task.id = "loop_" + model.links[link].name;
        task.name = "loop " + model.links[link].name + " – " + model.links[other].name;
        break;
    }
    }
    document.addTask(task);
}

void TaskPanel::removeSelected()
{
    if (m_document && !m_document->selectedTask().empty())
        m_document->removeTask(m_document->selectedTask());
}

void TaskPanel::changeSelectedLevel(int delta)
{
    if (!m_document)
        return;
    const Task* task = m_document->stack().find(m_document->selectedTask());
    if (!task || task->kind == TaskKind::LoopClosure)
        return;
    const int level = std::max(1, task->level + delta);
    const auto& tasks = m_document->stack().tasks;
    const int index = int(std::find_if(tasks.begin(), tasks.end(), [&](const Task& t) { return t.id == task->id; }) - tasks.begin());
    m_document->moveTask(task->id, level, index);
}

} // namespace marionette::editor
