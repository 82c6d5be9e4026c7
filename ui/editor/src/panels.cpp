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

namespace {

constexpr int TaskIdRole = Qt::UserRole + 1;
constexpr int LevelRole = Qt::UserRole + 2;
constexpr int LoopLevel = -1000000; // the group of loop closures, above every level

int displayLevel(const Task& task) { return task.kind == TaskKind::LoopClosure ? LoopLevel : task.level; }

QString taskLabel(const Task& task) { return QString::fromStdString(task.name.empty() ? task.id : task.name); }

QString residualText(const Document& document, const std::string& id)
{
    if (!document.lastSolve())
        return {};
    for (const TaskReport& report : document.lastSolve()->tasks)
        if (report.id == id)
            return QString::number(report.residual, 'g', 3);
    return {};
}

} // namespace

// ---- task tree -------------------------------------------------------------------------------

TaskTree::TaskTree(QWidget* parent) : QTreeWidget(parent)
{
    setColumnCount(4);
    setHeaderLabels({tr("Task"), tr("Kind"), tr("Weight"), tr("Residual")});
    header()->setSectionResizeMode(0, QHeaderView::Stretch);
    for (int column = 1; column < 4; ++column)
        header()->setSectionResizeMode(column, QHeaderView::ResizeToContents);
    // DragDrop rather than InternalMove: the drop is ours to interpret (dropEvent), and drops
    // from elsewhere are refused there
    setDragDropMode(QAbstractItemView::DragDrop);
    setSelectionMode(QAbstractItemView::SingleSelection);
    setDefaultDropAction(Qt::MoveAction);
    viewport()->setAcceptDrops(true);
    connect(this, &QTreeWidget::itemChanged, this, [this](QTreeWidgetItem* item, int column) {
        if (m_rebuilding || !m_document || column != 0)
            return;
        const std::string id = taskId(item);
        if (!id.empty())
            m_document->setTaskEnabled(id, item->checkState(0) == Qt::Checked);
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
        connect(m_document, &Document::stackChanged, this, &TaskTree::rebuild);
        connect(m_document, &Document::targetsChanged, this, &TaskTree::rebuild);
        connect(m_document, &Document::solved, this, &TaskTree::rebuild);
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
    for (const int level : levels) {
        auto* group = new QTreeWidgetItem(this);
        QString text = level == LoopLevel ? tr("Loop closures") : tr("Level %1").arg(level);
        const bool empty = std::none_of(document.stack().tasks.begin(), document.stack().tasks.end(),
                                        [&](const Task& task) { return displayLevel(task) == level; });
        if (empty)
            text += tr(" (drop a task here)");
        if (const auto report = reports.find(level); report != reports.end() && !empty) {
            text += tr(" · rank %1 of %2 · defect %3").arg(report->second->rank).arg(report->second->rows).arg(report->second->rankDefect, 0, 'f', 2);
            if (report->second->rankDefect > 0.5 && level != LoopLevel) {
                group->setForeground(0, QColor(230, 140, 40));
                group->setToolTip(0, tr("This level is near singular: its tasks cannot all be met at once."));
            }
        }
        group->setText(0, text);
        group->setData(0, LevelRole, level);
        group->setFlags(Qt::ItemIsEnabled | Qt::ItemIsDropEnabled);
        group->setFirstColumnSpanned(true);
    }
    for (const Task& task : document.stack().tasks) {
        QTreeWidgetItem* group = levelItem(displayLevel(task));
        auto* item = new QTreeWidgetItem(group);
        item->setText(0, taskLabel(task));
        item->setText(1, QString::fromStdString(std::string(toString(task.kind))));
        item->setText(2, QString::number(task.weight, 'g', 3));
        item->setText(3, residualText(document, task.id));
        item->setData(0, TaskIdRole, QString::fromStdString(task.id));
        item->setData(0, LevelRole, displayLevel(task));
        Qt::ItemFlags flags = Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsUserCheckable;
        if (task.kind != TaskKind::LoopClosure)
            flags |= Qt::ItemIsDragEnabled;
        item->setFlags(flags);
        item->setCheckState(0, task.enabled ? Qt::Checked : Qt::Unchecked);
        const QString residual = item->text(3);
        if (!residual.isEmpty() && residual.toDouble() > 1e-3 && task.enabled) {
            item->setForeground(3, QColor(230, 80, 60));
            item->setToolTip(3, tr("The target is not reached: out of reach, or held back by a more important task or a joint limit."));
        }
        if (task.id == current)
            setCurrentItem(item);
    }
    expandAll();
    m_rebuilding = false;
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
    if (level == LoopLevel) {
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
    const std::vector<std::pair<QString, TaskKind>> kinds = {
        {tr("Position"), TaskKind::Position},       {tr("Orientation"), TaskKind::Orientation},
        {tr("Pose"), TaskKind::Pose},               {tr("Axis alignment"), TaskKind::AxisAlignment},
        {tr("Centre of mass"), TaskKind::CenterOfMass}, {tr("Joint value"), TaskKind::JointValue},
        {tr("Rest pose"), TaskKind::Posture},       {tr("Loop closure"), TaskKind::LoopClosure}};
    for (const auto& [label, kind] : kinds) {
        const int value = static_cast<int>(kind);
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
    switch (kind) {
    case TaskKind::Position:
    case TaskKind::Orientation:
    case TaskKind::Pose:
    case TaskKind::AxisAlignment:
        task.level = 3;
        task.id = std::string(toString(kind)) + "_" + model.links[link].name;
        task.name = QStringLiteral("%1 %2").arg(QString::fromStdString(std::string(toString(kind))), linkName).toStdString();
        break;
    case TaskKind::CenterOfMass:
        task.level = 2;
        task.link = -1;
        task.id = "center_of_mass";
        task.name = "centre of mass";
        task.linearAxes = AxisSelection::plane(2); // x/y over the support, height free
        task.linearAxes = AxisSelection{};
        task.linearAxes.axes = {true, true, false};
        task.targetPosition = centerOfMass(model, kinematics, anchor);
        break;
    case TaskKind::JointValue: {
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
    case TaskKind::Posture:
        task.link = -1;
        task.level = 9;
        task.weight = 0.1;
        task.restPose = document.configuration();
        task.id = "rest_pose";
        task.name = "rest pose";
        break;
    case TaskKind::LoopClosure: {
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

// ---- joint panel -----------------------------------------------------------------------------

JointPanel::JointPanel(QWidget* parent) : QWidget(parent), m_table(new QTableWidget(this)), m_keepTasks(new QCheckBox(tr("Keep tasks (re-solve)"), this))
{
    m_keepTasks->setChecked(true);
    m_keepTasks->setToolTip(tr("When on, changing a joint re-solves the stack so that pinned tasks hold"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(m_keepTasks);
    layout->addWidget(m_table);
    m_table->setColumnCount(ColumnCount);
    m_table->setHorizontalHeaderLabels({tr("Joint"), tr("Value"), QString(), tr("Soft min"), tr("Soft max"), tr("URDF limits"), tr("Lock"), tr("Weight")});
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
        connect(m_document, &Document::configurationChanged, this, &JointPanel::refreshValues);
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
        connect(slider, &QSlider::sliderPressed, this, [this] { m_sliderDrag = 1 + (m_sliderDrag + 1) % 100000; });
        connect(slider, &QSlider::sliderReleased, this, [this] { m_sliderDrag = 0; });
        connect(slider, &QSlider::valueChanged, this, [this, d](int position) {
            if (m_updating)
                return;
            const double lower = m_document->lowerLimits()[d];
            const double upper = m_document->upperLimits()[d];
            const double lo = std::isfinite(lower) ? lower : -M_PI;
            const double hi = std::isfinite(upper) ? upper : M_PI;
            m_document->setJointValue(d, lo + (hi - lo) * position / 1000.0, m_keepTasks->isChecked(), m_sliderDrag ? 50000 + m_sliderDrag : 0);
        });
        m_table->setCellWidget(d, Slider, slider);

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
    m_table->resizeColumnsToContents();
    m_updating = false;
    refreshLimits();
    refreshValues();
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

// ---- robot tree ------------------------------------------------------------------------------

RobotTreePanel::RobotTreePanel(QWidget* parent) : QTreeWidget(parent)
{
    setHeaderLabels({tr("Link / joint"), tr("Type")});
    setContextMenuPolicy(Qt::CustomContextMenu);
    connect(this, &QTreeWidget::customContextMenuRequested, this, &RobotTreePanel::showMenu);
    connect(this, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem* item) {
        if (!m_updating && m_document && item)
            m_document->selectLink(item->data(0, Qt::UserRole).toInt());
    });
}

void RobotTreePanel::setDocument(Document* document)
{
    if (m_document)
        disconnect(m_document, nullptr, this, nullptr);
    m_document = document;
    rebuild();
    if (m_document) {
        connect(m_document, &Document::stackChanged, this, &RobotTreePanel::rebuild);
        connect(m_document, &Document::selectionChanged, this, [this] {
            m_updating = true;
            const int link = m_document->selectedLink();
            for (QTreeWidgetItemIterator it(this); *it; ++it)
                if ((*it)->data(0, Qt::UserRole).toInt() == link && (*it)->data(1, Qt::UserRole).toBool())
                    setCurrentItem(*it);
            m_updating = false;
        });
    }
}

void RobotTreePanel::rebuild()
{
    m_updating = true;
    clear();
    if (m_document) {
        // links and the joints between them, as the URDF nests them: link → joint → child link
        const Model& model = m_document->model();
        std::vector<QTreeWidgetItem*> items(model.linkCount(), nullptr);
        QFont jointFont = font();
        jointFont.setItalic(true);
        for (int i = 0; i < model.linkCount(); ++i) {
            const Link& link = model.links[i];
            QTreeWidgetItem* parent = link.parentLink < 0 ? nullptr : items[link.parentLink];
            if (link.parentJoint >= 0 && parent) {
                const Joint& joint = model.joints[link.parentJoint];
                auto* jointItem = new QTreeWidgetItem(parent);
                jointItem->setText(0, QString::fromStdString(joint.name));
                jointItem->setFont(0, jointFont);
                QString detail = QString::fromStdString(std::string(toString(joint.type)));
                if (joint.type == JointType::Revolute)
                    detail += tr(", %1° … %2°").arg(joint.limits.lower * 180.0 / M_PI, 0, 'f', 0).arg(joint.limits.upper * 180.0 / M_PI, 0, 'f', 0);
                else if (joint.type == JointType::Prismatic)
                    detail += tr(", %1 … %2 mm").arg(joint.limits.lower * 1000.0, 0, 'f', 0).arg(joint.limits.upper * 1000.0, 0, 'f', 0);
                jointItem->setText(1, detail);
                jointItem->setToolTip(0, tr("joint %1: axis %2, %3, %4 (in its frame)")
                                             .arg(QString::fromStdString(joint.name))
                                             .arg(joint.axis.x(), 0, 'g', 3)
                                             .arg(joint.axis.y(), 0, 'g', 3)
                                             .arg(joint.axis.z(), 0, 'g', 3));
                jointItem->setForeground(0, palette().color(QPalette::PlaceholderText));
                jointItem->setData(0, Qt::UserRole, i); // choosing a joint selects the link it moves
                parent = jointItem;
            }
            auto* item = parent ? new QTreeWidgetItem(parent) : new QTreeWidgetItem(this);
            QString label = QString::fromStdString(link.name);
            if (i == m_document->anchorLink())
                label += tr("  ⚓");
            if (!m_document->pinOf(i).empty())
                label += tr("  📌");
            item->setText(0, label);
            item->setText(1, link.mass > 0.0 ? tr("%1 kg").arg(link.mass, 0, 'g', 3) : QString());
            item->setData(0, Qt::UserRole, i);
            item->setData(1, Qt::UserRole, true); // a link row
            items[i] = item;
        }
        expandAll();
        resizeColumnToContents(0);
    }
    m_updating = false;
}

void RobotTreePanel::showMenu(const QPoint& position)
{
    QTreeWidgetItem* item = itemAt(position);
    if (!item || !m_document)
        return;
    const int link = item->data(0, Qt::UserRole).toInt();
    QMenu menu(this);
    menu.addAction(tr("Pin pose"), this, [this, link] { m_document->pinLink(link, PinMode::Pose); });
    menu.addAction(tr("Pin position"), this, [this, link] { m_document->pinLink(link, PinMode::Position); });
    menu.addAction(tr("Pin orientation"), this, [this, link] { m_document->pinLink(link, PinMode::Orientation); });
    if (!m_document->pinOf(link).empty())
        menu.addAction(tr("Unpin"), this, [this, link] { m_document->unpinLink(link); });
    menu.addSeparator();
    menu.addAction(tr("Make anchor (fixed in the world)"), this, [this, link] { m_document->setAnchor(link); });
    menu.exec(viewport()->mapToGlobal(position));
}

// ---- properties ------------------------------------------------------------------------------

PropertiesPanel::PropertiesPanel(QWidget* parent)
    : QWidget(parent), m_link(new QLabel(this)), m_task(new QLabel(this)), m_weight(new QDoubleSpinBox(this)), m_axes(new QComboBox(this))
{
    auto* form = new QFormLayout(this);
    m_link->setWordWrap(true);
    m_task->setWordWrap(true);
    m_link->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_task->setTextInteractionFlags(Qt::TextSelectableByMouse);
    form->addRow(tr("Link"), m_link);
    form->addRow(tr("Task"), m_task);
    m_weight->setRange(0.001, 1000.0);
    m_weight->setDecimals(3);
    m_weight->setKeyboardTracking(false);
    form->addRow(tr("Weight"), m_weight);
    m_axes->addItems({tr("all axes"), tr("x only"), tr("y only"), tr("z only"), tr("x and y"), tr("x and z"), tr("y and z")});
    m_axes->setToolTip(tr("The controlled axes (the task-space selection M), in the base link's frame"));
    form->addRow(tr("Controlled axes"), m_axes);
    connect(m_weight, &QDoubleSpinBox::valueChanged, this, [this](double weight) {
        if (m_updating || !m_document)
            return;
        if (const Task* task = m_document->stack().find(m_document->selectedTask())) {
            Task edited = *task;
            edited.weight = weight;
            m_document->editTask(edited, tr("Weight of %1").arg(QString::fromStdString(task->id)));
        }
    });
    connect(m_axes, &QComboBox::currentIndexChanged, this, [this](int index) {
        if (m_updating || !m_document)
            return;
        const Task* task = m_document->stack().find(m_document->selectedTask());
        if (!task)
            return;
        static const std::array<std::array<bool, 3>, 7> choices{{{true, true, true}, {true, false, false}, {false, true, false},
                                                                  {false, false, true}, {true, true, false}, {true, false, true},
                                                                  {false, true, true}}};
        Task edited = *task;
        AxisSelection& selection = task->kind == TaskKind::Orientation || task->kind == TaskKind::AxisAlignment ? edited.angularAxes : edited.linearAxes;
        selection.axes = choices[std::size_t(index)];
        m_document->editTask(edited, tr("Axes of %1").arg(QString::fromStdString(task->id)));
    });

    m_key = new QLabel(this);
    m_key->setWordWrap(true);
    form->addRow(tr("Key"), m_key);
    m_keyTime = new QDoubleSpinBox(this);
    m_keyTime->setRange(0.0, 3600.0);
    m_keyTime->setDecimals(3);
    m_keyTime->setSuffix(QStringLiteral(" s"));
    m_keyTime->setKeyboardTracking(false);
    m_keyTime->setToolTip(tr("The key's time, seconds of clip time"));
    form->addRow(tr("Key time"), m_keyTime);
    m_keyInterpolation = new QComboBox(this);
    m_keyInterpolation->setObjectName(QStringLiteral("keyInterpolation"));
    for (const Interpolation kind : {Interpolation::Step, Interpolation::Linear, Interpolation::Smooth, Interpolation::MinimumJerk}) {
        const std::string_view name = toString(kind);
        m_keyInterpolation->addItem(QString::fromUtf8(name.data(), int(name.size())).replace(QLatin1Char('_'), QLatin1Char(' ')), int(kind));
    }
    m_keyInterpolation->setToolTip(tr("How the values move on to the next key"));
    form->addRow(tr("Interpolation"), m_keyInterpolation);
    m_keySpace = new QComboBox(this);
    m_keySpace->setObjectName(QStringLiteral("keySpace"));
    m_keySpace->addItem(tr("joint space"), int(InterpolationSpace::Joint));
    m_keySpace->addItem(tr("task space"), int(InterpolationSpace::Task));
    m_keySpace->setToolTip(tr("Joint space interpolates the joint values; task space interpolates the targets and solves the whole body every frame"));
    form->addRow(tr("Segment"), m_keySpace);
    connect(m_keyTime, &QDoubleSpinBox::valueChanged, this, [this](double time) {
        if (!m_updating && m_document && m_document->selectedKeys().size() == 1)
            m_document->setKeyTime(m_document->selectedKeys().front(), time);
    });
    connect(m_keyInterpolation, &QComboBox::activated, this, [this](int index) {
        if (!m_updating && m_document)
            m_document->setKeyInterpolation(m_document->selectedKeys(), Interpolation(m_keyInterpolation->itemData(index).toInt()));
    });
    connect(m_keySpace, &QComboBox::activated, this, [this](int index) {
        if (!m_updating && m_document)
            m_document->setKeySpace(m_document->selectedKeys(), InterpolationSpace(m_keySpace->itemData(index).toInt()));
    });
}

void PropertiesPanel::setDocument(Document* document)
{
    if (m_document)
        disconnect(m_document, nullptr, this, nullptr);
    m_document = document;
    if (m_document) {
        connect(m_document, &Document::selectionChanged, this, &PropertiesPanel::refresh);
        connect(m_document, &Document::configurationChanged, this, &PropertiesPanel::refresh);
        connect(m_document, &Document::stackChanged, this, &PropertiesPanel::refresh);
        connect(m_document, &Document::targetsChanged, this, &PropertiesPanel::refresh);
        connect(m_document, &Document::keySelectionChanged, this, &PropertiesPanel::refreshKeys);
        connect(m_document, &Document::clipsChanged, this, &PropertiesPanel::refreshKeys);
    }
    refresh();
    refreshKeys();
}

void PropertiesPanel::refreshKeys()
{
    m_updating = true;
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    std::vector<const Keyframe*> keys;
    if (clip)
        for (const std::string& id : m_document->selectedKeys())
            if (const Keyframe* key = clip->findKeyframe(id))
                keys.push_back(key);
    m_keyTime->setEnabled(keys.size() == 1);
    m_keyInterpolation->setEnabled(!keys.empty());
    m_keySpace->setEnabled(!keys.empty());
    if (keys.empty()) {
        m_key->setText(clip ? tr("none selected (click a key on the timeline)") : tr("no clip"));
    } else {
        m_key->setText(keys.size() == 1 ? tr("%1 of clip '%2'").arg(QString::fromStdString(keys.front()->id), QString::fromStdString(clip->name))
                                        : tr("%1 keys selected").arg(keys.size()));
        m_keyTime->setMaximum(clip->duration);
        m_keyTime->setValue(keys.front()->time);
        m_keyInterpolation->setCurrentIndex(m_keyInterpolation->findData(int(keys.front()->interpolation)));
        m_keySpace->setCurrentIndex(m_keySpace->findData(int(keys.front()->space)));
    }
    m_updating = false;
}

void PropertiesPanel::refresh()
{
    m_updating = true;
    m_link->clear();
    m_task->clear();
    m_weight->setEnabled(false);
    m_axes->setEnabled(false);
    if (m_document) {
        const Model& model = m_document->model();
        if (const int link = m_document->selectedLink(); link >= 0) {
            const Eigen::Vector3d p = m_document->linkInWorld(link).translation();
            m_link->setText(tr("%1\nmass %2 kg\nworld position %3, %4, %5 m%6%7")
                                .arg(QString::fromStdString(model.links[link].name))
                                .arg(model.links[link].mass, 0, 'g', 4)
                                .arg(p.x(), 0, 'f', 4)
                                .arg(p.y(), 0, 'f', 4)
                                .arg(p.z(), 0, 'f', 4)
                                .arg(link == m_document->anchorLink() ? tr("\nanchor: fixed in the world") : QString())
                                .arg(m_document->pinOf(link).empty() ? QString() : tr("\npinned")));
        }
        if (const Task* task = m_document->stack().find(m_document->selectedTask())) {
            QString text = tr("%1 (%2), level %3\nseen from %4")
                               .arg(QString::fromStdString(task->id), QString::fromStdString(std::string(toString(task->kind))))
                               .arg(task->level)
                               .arg(QString::fromStdString(model.links[task->base].name));
            if (task->kind == TaskKind::Position || task->kind == TaskKind::Pose || task->kind == TaskKind::CenterOfMass)
                text += tr("\ntarget %1, %2, %3 m (base frame)")
                            .arg(task->targetPosition.x(), 0, 'f', 4)
                            .arg(task->targetPosition.y(), 0, 'f', 4)
                            .arg(task->targetPosition.z(), 0, 'f', 4);
            m_task->setText(text);
            m_weight->setEnabled(true);
            m_weight->setValue(task->weight);
            const AxisSelection& selection = task->kind == TaskKind::Orientation || task->kind == TaskKind::AxisAlignment ? task->angularAxes : task->linearAxes;
            static const std::array<std::array<bool, 3>, 7> choices{{{true, true, true}, {true, false, false}, {false, true, false},
                                                                      {false, false, true}, {true, true, false}, {true, false, true},
                                                                      {false, true, true}}};
            const auto found = std::find(choices.begin(), choices.end(), selection.axes);
            m_axes->setCurrentIndex(found == choices.end() ? 0 : int(found - choices.begin()));
            m_axes->setEnabled(task->kind != TaskKind::JointValue && task->kind != TaskKind::Posture);
        }
    }
    m_updating = false;
}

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
