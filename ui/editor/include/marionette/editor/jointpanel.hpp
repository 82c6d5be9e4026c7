#pragma once
// The joint panel: values, soft limits, locks and weights of every degree of freedom.

#include <QWidget>

class QCheckBox;
class QComboBox;
class QTableWidget;

namespace marionette::editor {

class Document;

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
};

} // namespace marionette::editor
