#pragma once
// The curve view: joint values of the current clip over clip time, one curve per chosen joint
// (degrees for revolute joints, millimetres for prismatic ones), optionally their velocity; the
// URDF limits and the soft limits as bands, samples outside them in red, the current time as a
// cursor and the keys as ticks. Joint-space segments are drawn from the interpolation itself,
// task-space segments from the background bake (dashed while it is stale). Clicking a curve
// selects its joint.

#include <QWidget>

#include <optional>
#include <vector>

class QCheckBox;
class QListWidget;

namespace marionette::editor {

class ClipAnalysis;
class Document;

class CurveView : public QWidget {
    Q_OBJECT
public:
    explicit CurveView(QWidget* parent = nullptr);
    void setDocument(Document* document);
    void setAnalysis(ClipAnalysis* analysis);

    // Degrees of freedom drawn, in order; the highlighted one is drawn on top.
    const std::vector<int>& joints() const { return m_joints; }
    void setJoints(std::vector<int> dofs);
    int highlightedJoint() const { return m_highlight; }
    void setShowVelocity(bool on);
    bool showVelocity() const { return m_velocity; }

    // What a curve shows at clip time `time`: the joint's value (rad or m) or, with `velocity`,
    // its rate (rad/s or m/s of playback time, as the robot sees it). Nullopt when the clip cannot say (no keys, or a
    // task-space segment not baked yet).
    std::optional<double> valueAt(int dof, double time, bool velocity = false) const;
    // Widget geometry, for drawing and tests: clip time → x, displayed value → y for a joint.
    double xOfTime(double time) const;
    double yOfValue(int dof, double value) const;
    // The joint whose curve passes nearest a point (within 6 px), −1 when none.
    int jointAt(const QPointF& position) const;

    QSize sizeHint() const override { return {800, 220}; }

signals:
    void jointClicked(int dof);

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;

private:
    struct Range {
        double low = -1.0, high = 1.0; // displayed units
    };
    Range displayRange() const;
    double factor(int dof) const; // display units per SI unit
    Document* m_document = nullptr;
    ClipAnalysis* m_analysis = nullptr;
    std::vector<int> m_joints;
    int m_highlight = -1;
    bool m_velocity = false;
};

// The curve view with its list of joints to draw and the velocity toggle.
class CurvePanel : public QWidget {
    Q_OBJECT
public:
    explicit CurvePanel(QWidget* parent = nullptr);
    void setDocument(Document* document);
    void setAnalysis(ClipAnalysis* analysis);
    CurveView* view() const { return m_view; }
    QListWidget* jointList() const { return m_list; }

private:
    void rebuild();
    void followSelection();
    Document* m_document = nullptr;
    CurveView* m_view = nullptr;
    QListWidget* m_list = nullptr;
    QCheckBox* m_velocity = nullptr;
    bool m_updating = false;
};

} // namespace marionette::editor
