// The properties of the selected link, task or keys.
#include "marionette/editor/propertiespanel.hpp"

#include "marionette/editor/document.hpp"
#include "marionette/editor/wording.hpp"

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
                               .arg(QString::fromStdString(task->name.empty() ? task->id : task->name), taskKindName(task->kind))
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

} // namespace marionette::editor
