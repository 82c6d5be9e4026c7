#pragma once
// The Robot setup dialog and the notice shown after opening a robot.
//
// RobotSetupDialog shows what the automatic setup found (engine/setup.hpp): the kind, each role as
// a link that can be changed, the feet and tools, the rest pose (the zero pose or a named pose of
// the SRDF) and the robot drawn at it with the roles marked (feet green with the support polygon,
// hands orange, head blue, trunk violet). Apply rebuilds the anchor and the default stack from the
// edited roles and rest pose as one undo entry (Document::applyRobotSetup), roles included.
//
// RobotNotice lists every warning of the robot (unresolved meshes with the reason, ignored mimics,
// limits without bounds, missing inertials...) without blocking: the robot is already drawn, with
// placeholders for missing meshes; "Add Package Path…" asks for a folder and reports it.

#include <marionette/setup.hpp>

#include <QDialog>
#include <QImage>

#include <memory>
#include <vector>

class QComboBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;

namespace marionette::render {
class OffscreenRenderer;
class MeshCache;
struct RobotVisuals;
} // namespace marionette::render

namespace marionette::editor {

class Document;

class RobotSetupDialog : public QDialog {
    Q_OBJECT
public:
    // Starts from the roles saved in the document's project, else from a fresh detection.
    explicit RobotSetupDialog(Document& document, QWidget* parent = nullptr);
    ~RobotSetupDialog() override;

    // The roles as the widgets hold them; an error names the field and the link it does not know.
    Result<RobotRoles> roles() const;
    // Puts roles into the widgets (tests set them the way a user would).
    void setRoles(const RobotRoles& roles);
    // The combo of a role: "kind", "trunk", "head", "left_foot", "right_foot", "left_hand",
    // "right_hand", "anchor", "rest" (the rest pose: "Ready pose (URDF zero)" or a named pose of the
    // SRDF); the line edits "feet" and "tools" hold comma-separated link names.
    QComboBox* combo(const QString& role) const;
    QLineEdit* list(const QString& role) const;
    // The picture of the robot with its roles, as last drawn.
    QImage preview() const;

    // Builds the setup from the roles and applies it to the document; false (and the reason shown)
    // when a role names no link.
    bool apply();

private:
    void redraw();
    // The setup the roles and the chosen rest pose give.
    RobotSetup setupOf(const RobotRoles& roles) const;

    Document& m_document;
    SetupOptions m_setupOptions; // the robot's meshes, read once for every redraw
    std::vector<std::pair<QString, QComboBox*>> m_combos;
    std::vector<NamedPose> m_namedPoses; // offered as rest poses, in the SRDF's order
    QLineEdit* m_feet = nullptr;
    QLineEdit* m_tools = nullptr;
    QLabel* m_picture = nullptr;
    QLabel* m_status = nullptr;
    std::unique_ptr<render::MeshCache> m_cache;
    std::shared_ptr<const render::RobotVisuals> m_visuals;
    std::unique_ptr<render::OffscreenRenderer> m_renderer;
    QImage m_preview;
};

class RobotNotice : public QDialog {
    Q_OBJECT
public:
    // `warnings` of the URDF and the setup, the unresolved meshes first.
    RobotNotice(const QString& robotName, const std::vector<Warning>& warnings, QWidget* parent = nullptr);
    QString text() const; // what it lists, as shown

signals:
    void packagePathChosen(const QString& folder);

private:
    QPlainTextEdit* m_text = nullptr;
};

} // namespace marionette::editor
