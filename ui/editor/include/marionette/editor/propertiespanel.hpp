#pragma once
// The properties panel: what is selected, and its editable members.

#include <QWidget>

class QComboBox;
class QDoubleSpinBox;
class QLabel;

namespace marionette::editor {

class Document;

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

} // namespace marionette::editor
