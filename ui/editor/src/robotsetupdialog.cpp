// The Robot setup dialog (roles edited, the robot drawn with them) and the notice after opening.

#include "marionette/editor/robotsetupdialog.hpp"

#include "marionette/editor/document.hpp"

#include <marionette/srdf.hpp>

#include <marionette/render/camera.hpp>
#include <marionette/render/meshcache.hpp>
#include <marionette/render/offscreen.hpp>
#include <marionette/render/robotvisuals.hpp>
#include <marionette/render/scene.hpp>

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QVBoxLayout>

namespace marionette::editor {

namespace {

const QString kNone = QStringLiteral("—");
const QString kZeroPose = QStringLiteral("Ready pose (URDF zero)");

// the role colours of the preview (RGBA)
const Eigen::Vector4f kFootColor(0.2f, 0.85f, 0.35f, 1.0f);
const Eigen::Vector4f kHandColor(1.0f, 0.6f, 0.1f, 1.0f);
const Eigen::Vector4f kHeadColor(0.25f, 0.55f, 1.0f, 1.0f);
const Eigen::Vector4f kTrunkColor(0.7f, 0.35f, 0.95f, 1.0f);

QString linkText(const Model& model, int link) { return link >= 0 ? QString::fromStdString(model.links[link].name) : kNone; }

QString joinLinks(const Model& model, const std::vector<int>& links)
{
    QStringList names;
    for (const int link : links)
        names << linkText(model, link);
    return names.join(QStringLiteral(", "));
}

} // namespace

RobotSetupDialog::RobotSetupDialog(Document& document, QWidget* parent)
    : QDialog(parent), m_document(document), m_setupOptions(Document::setupOptions()), m_cache(std::make_unique<render::MeshCache>())
{
    setWindowTitle(tr("Robot setup"));
    setObjectName(QStringLiteral("RobotSetupDialog"));
    const Model& model = document.model();
    auto* layout = new QHBoxLayout(this);
    auto* form = new QFormLayout;
    auto addCombo = [&](const QString& role, const QString& label, const QStringList& items) {
        auto* box = new QComboBox(this);
        box->setObjectName(role);
        box->addItems(items);
        form->addRow(label, box);
        m_combos.emplace_back(role, box);
        connect(box, &QComboBox::currentIndexChanged, this, [this] { redraw(); });
    };
    QStringList kinds;
    for (const RobotKind kind : {RobotKind::Humanoid, RobotKind::Quadruped, RobotKind::MultiLegged, RobotKind::Wheeled, RobotKind::Arm, RobotKind::Other})
        kinds << QString::fromUtf8(toString(kind).data());
    QStringList links{kNone};
    for (const Link& link : model.links)
        links << QString::fromStdString(link.name);
    addCombo(QStringLiteral("kind"), tr("Kind"), kinds);
    addCombo(QStringLiteral("trunk"), tr("Trunk"), links);
    addCombo(QStringLiteral("head"), tr("Head"), links);
    addCombo(QStringLiteral("left_foot"), tr("Left foot"), links);
    addCombo(QStringLiteral("right_foot"), tr("Right foot"), links);
    addCombo(QStringLiteral("left_hand"), tr("Left hand"), links);
    addCombo(QStringLiteral("right_hand"), tr("Right hand"), links);
    addCombo(QStringLiteral("anchor"), tr("Anchor foot"), links);
    // the rest pose: the ready pose (the zero pose, the hands' and head's joints off their limits),
    // or a named pose of the SRDF (saved with the project, else
    // read from the SRDF beside the URDF)
    m_namedPoses = projectNamedPoses(document.project());
    if (m_namedPoses.empty() && !model.sourcePath.empty()) {
        if (const std::string srdfPath = findSrdfBeside(model.sourcePath); !srdfPath.empty())
            if (const auto srdf = readSrdfFile(srdfPath))
                for (const auto& state : srdf->groupStates)
                    m_namedPoses.push_back(NamedPose{state.name, state.joints});
    }
    QStringList restPoses{kZeroPose};
    for (const NamedPose& pose : m_namedPoses)
        restPoses << QString::fromStdString(pose.name);
    addCombo(QStringLiteral("rest"), tr("Rest pose"), restPoses);
    combo(QStringLiteral("rest"))->setToolTip(tr("The posture the rest task pulls toward: the URDF's zero pose with the arms' and head's joints moved off their limits (ready to drag), or a named pose of the SRDF"));
    if (const QString saved = QString::fromStdString(projectRestPoseName(document.project())); restPoses.contains(saved)) {
        const QSignalBlocker quiet(combo(QStringLiteral("rest"))); // nothing to redraw yet
        combo(QStringLiteral("rest"))->setCurrentText(saved);
    }
    m_feet = new QLineEdit(this);
    m_feet->setObjectName(QStringLiteral("feet"));
    m_feet->setToolTip(tr("Every link that stands on the ground, comma-separated"));
    form->addRow(tr("Feet"), m_feet);
    m_tools = new QLineEdit(this);
    m_tools->setObjectName(QStringLiteral("tools"));
    m_tools->setToolTip(tr("Hands and tools ready for dragging, comma-separated"));
    form->addRow(tr("Hands and tools"), m_tools);
    connect(m_feet, &QLineEdit::editingFinished, this, [this] { redraw(); });
    connect(m_tools, &QLineEdit::editingFinished, this, [this] { redraw(); });
    m_status = new QLabel(this);
    m_status->setWordWrap(true);
    form->addRow(m_status);

    auto* left = new QVBoxLayout;
    left->addLayout(form);
    auto* detect = new QPushButton(tr("Detect Again"), this);
    connect(detect, &QPushButton::clicked, this, [this] { setRoles(detectRoles(m_document.model(), m_setupOptions)); });
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Apply | QDialogButtonBox::Cancel, this);
    buttons->addButton(detect, QDialogButtonBox::ResetRole);
    connect(buttons->button(QDialogButtonBox::Apply), &QPushButton::clicked, this, [this] {
        if (apply())
            accept();
    });
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    left->addStretch(1);
    left->addWidget(buttons);
    layout->addLayout(left);
    m_picture = new QLabel(this);
    m_picture->setFixedSize(420, 420);
    m_picture->setToolTip(tr("Feet green with the support polygon, hands orange, head blue, trunk violet"));
    layout->addWidget(m_picture);

    // the saved roles, else a fresh detection
    auto saved = projectRoles(model, document.project());
    setRoles(saved ? saved.value() : detectRoles(model, m_setupOptions));
}

RobotSetupDialog::~RobotSetupDialog() = default;

QComboBox* RobotSetupDialog::combo(const QString& role) const
{
    for (const auto& [name, box] : m_combos)
        if (name == role)
            return box;
    return nullptr;
}

QLineEdit* RobotSetupDialog::list(const QString& role) const
{
    return role == QLatin1String("feet") ? m_feet : role == QLatin1String("tools") ? m_tools : nullptr;
}

QImage RobotSetupDialog::preview() const { return m_preview; }

void RobotSetupDialog::setRoles(const RobotRoles& roles)
{
    const Model& model = m_document.model();
    const QSignalBlocker blockFeet(m_feet);
    std::vector<std::unique_ptr<QSignalBlocker>> blockers;
    for (const auto& [name, box] : m_combos)
        blockers.push_back(std::make_unique<QSignalBlocker>(box));
    combo(QStringLiteral("kind"))->setCurrentText(QString::fromUtf8(toString(roles.kind).data()));
    combo(QStringLiteral("trunk"))->setCurrentText(linkText(model, roles.trunk));
    combo(QStringLiteral("head"))->setCurrentText(linkText(model, roles.head));
    auto footLink = [&](int index) { return index >= 0 && index < int(roles.feet.size()) ? roles.feet[index].link : -1; };
    combo(QStringLiteral("left_foot"))->setCurrentText(linkText(model, footLink(roles.leftFoot)));
    combo(QStringLiteral("right_foot"))->setCurrentText(linkText(model, footLink(roles.rightFoot)));
    combo(QStringLiteral("left_hand"))->setCurrentText(linkText(model, roles.leftHand));
    combo(QStringLiteral("right_hand"))->setCurrentText(linkText(model, roles.rightHand));
    combo(QStringLiteral("anchor"))->setCurrentText(linkText(model, footLink(roles.anchorFoot)));
    std::vector<int> feet;
    for (const Foot& foot : roles.feet)
        feet.push_back(foot.link);
    m_feet->setText(joinLinks(model, feet));
    m_tools->setText(joinLinks(model, roles.tools));
    blockers.clear();
    redraw();
}

Result<RobotRoles> RobotSetupDialog::roles() const
{
    const Model& model = m_document.model();
    RobotRoles roles;
    robotKindFromString(combo(QStringLiteral("kind"))->currentText().toStdString(), roles.kind);
    auto linkOf = [&](const QString& role) { return model.findLink(combo(role)->currentText().toStdString()); };
    roles.trunk = linkOf(QStringLiteral("trunk"));
    roles.head = linkOf(QStringLiteral("head"));
    roles.leftHand = linkOf(QStringLiteral("left_hand"));
    roles.rightHand = linkOf(QStringLiteral("right_hand"));
    roles.base = roles.trunk >= 0 ? roles.trunk : 0;
    auto names = [&](QLineEdit* edit, const QString& field) -> Result<std::vector<int>> {
        std::vector<int> links;
        for (const QString& part : edit->text().split(QLatin1Char(','), Qt::SkipEmptyParts)) {
            const int link = model.findLink(part.trimmed().toStdString());
            if (link < 0)
                return Error{"", field.toStdString(), "the robot has no link '" + part.trimmed().toStdString() + "'"};
            links.push_back(link);
        }
        return links;
    };
    const auto feet = names(m_feet, tr("Feet"));
    if (!feet)
        return feet.error();
    const auto tools = names(m_tools, tr("Hands and tools"));
    if (!tools)
        return tools.error();
    roles.tools = tools.value();
    for (const int hand : {roles.leftHand, roles.rightHand})
        if (hand >= 0 && std::find(roles.tools.begin(), roles.tools.end(), hand) == roles.tools.end())
            roles.tools.push_back(hand);
    std::vector<int> footLinks = feet.value();
    for (const QString& role : {QStringLiteral("left_foot"), QStringLiteral("right_foot")})
        if (const int link = linkOf(role); link >= 0 && std::find(footLinks.begin(), footLinks.end(), link) == footLinks.end())
            footLinks.push_back(link);
    for (const int link : footLinks)
        roles.feet.push_back(footOfLink(model, link, m_setupOptions));
    auto indexOf = [&](int link) {
        for (int i = 0; i < int(roles.feet.size()); ++i)
            if (roles.feet[i].link == link)
                return i;
        return -1;
    };
    roles.leftFoot = indexOf(linkOf(QStringLiteral("left_foot")));
    roles.rightFoot = indexOf(linkOf(QStringLiteral("right_foot")));
    roles.anchorFoot = std::max(0, indexOf(linkOf(QStringLiteral("anchor"))));
    if (!roles.feet.empty() && roles.kind != RobotKind::Humanoid && roles.kind != RobotKind::Quadruped && roles.kind != RobotKind::MultiLegged)
        return Error{"", tr("Kind").toStdString(), "a " + std::string(toString(roles.kind)) + " has no feet: clear the feet or pick a legged kind"};
    if (roles.feet.empty() && (roles.kind == RobotKind::Humanoid || roles.kind == RobotKind::Quadruped || roles.kind == RobotKind::MultiLegged))
        return Error{"", tr("Feet").toStdString(), "a legged robot needs at least one foot"};
    return roles;
}

bool RobotSetupDialog::apply()
{
    const auto edited = roles();
    if (!edited) {
        m_status->setText(QString::fromStdString(edited.error().message()));
        return false;
    }
    m_document.applyRobotSetup(setupOf(edited.value()));
    return true;
}

RobotSetup RobotSetupDialog::setupOf(const RobotRoles& roles) const
{
    const Model& model = m_document.model();
    const int chosen = combo(QStringLiteral("rest"))->currentIndex() - 1; // the first entry is the ready pose
    const bool named = chosen >= 0 && chosen < int(m_namedPoses.size());
    RobotSetup setup = buildSetup(model, roles, named ? namedPoseConfiguration(model, m_namedPoses[chosen]) : Eigen::VectorXd(), m_setupOptions);
    setup.namedPoses = m_namedPoses;
    if (named)
        setup.restPoseName = m_namedPoses[chosen].name;
    return setup;
}

void RobotSetupDialog::redraw()
{
    const auto edited = roles();
    m_status->setText(edited ? QString() : QString::fromStdString(edited.error().message()));
    if (!edited)
        return;
    const Model& model = m_document.model();
    const RobotSetup setup = setupOf(edited.value());
    KinematicsData data(model);
    forwardKinematics(model, data, setup.restPose);
    placeInWorld(model, data, setup.anchor);
    if (!m_visuals)
        m_visuals = render::buildRobotVisuals(m_document.modelPointer(), *m_cache);
    if (!m_renderer)
        m_renderer = std::make_unique<render::OffscreenRenderer>();

    render::Scene scene;
    render::RobotInstance robot;
    robot.visuals = m_visuals;
    robot.linkInWorld = data.linkInWorld;
    robot.tint = Eigen::Vector4f(1, 1, 1, 0.55f); // see-through, so the markers inside show
    robot.pickable = false;
    scene.robots.push_back(robot);
    const Eigen::AlignedBox3d bounds = render::robotBounds(*m_visuals, data.linkInWorld);
    const double size = bounds.isEmpty() ? 1.0 : bounds.diagonal().norm();
    auto mark = [&](int link, const Eigen::Vector3d& point, const Eigen::Vector4f& color) {
        if (link >= 0)
            scene.overlays.points.push_back({data.linkInWorld[link] * point, 0.025 * size, color});
    };
    for (const Foot& foot : setup.roles.feet)
        mark(foot.link, foot.soleInLink, kFootColor);
    for (const int tool : setup.roles.tools)
        mark(tool, Eigen::Vector3d::Zero(), kHandColor);
    mark(setup.roles.head, Eigen::Vector3d::Zero(), kHeadColor);
    mark(setup.roles.trunk, Eigen::Vector3d::Zero(), kTrunkColor);
    for (const auto& p : setup.supportPolygon)
        scene.overlays.supportPolygon.emplace_back(p.x(), p.y(), 0.0);
    scene.camera = *render::cameraPreset("iso");
    if (!bounds.isEmpty())
        render::frameBounds(scene.camera, bounds, 1.0);
    scene.options.samples = 1;
    m_preview = m_renderer->render(scene, m_picture->width(), m_picture->height());
    m_picture->setPixmap(QPixmap::fromImage(m_preview));
}

// ---------------------------------------------------------------------------------------------

RobotNotice::RobotNotice(const QString& robotName, const std::vector<Warning>& warnings, QWidget* parent) : QDialog(parent)
{
    setWindowTitle(tr("%1: %n warning(s)", nullptr, int(warnings.size())).arg(robotName));
    setObjectName(QStringLiteral("RobotNotice"));
    setModal(false);
    setAttribute(Qt::WA_DeleteOnClose);
    auto* layout = new QVBoxLayout(this);
    int meshes = 0;
    bool packageMissing = false;
    QStringList lines, others;
    for (const Warning& warning : warnings) {
        const QString line = QString::fromStdString(warning.where.empty() ? warning.reason : warning.where + ": " + warning.reason);
        if (warning.reason.find("does not resolve to a file") != std::string::npos) {
            ++meshes;
            packageMissing = packageMissing || warning.reason.find("not found") != std::string::npos;
            lines << line;
        } else {
            others << line;
        }
    }
    auto* summary = new QLabel(this);
    summary->setWordWrap(true);
    summary->setText(meshes > 0 ? tr("The robot is drawn; %n mesh(es) could not be found and are shown as placeholders.", nullptr, meshes)
                                : tr("The robot loaded with the remarks below."));
    layout->addWidget(summary);
    m_text = new QPlainTextEdit(this);
    m_text->setReadOnly(true);
    m_text->setPlainText((lines + others).join(QLatin1Char('\n')));
    m_text->setMinimumSize(640, 200);
    layout->addWidget(m_text);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
    if (packageMissing) {
        QPushButton* add = buttons->addButton(tr("Add Package Path…"), QDialogButtonBox::ActionRole);
        add->setObjectName(QStringLiteral("addPackagePath"));
        connect(add, &QPushButton::clicked, this, [this] {
            const QString folder = QFileDialog::getExistingDirectory(this, tr("A folder that holds the missing packages"));
            if (!folder.isEmpty()) {
                emit packagePathChosen(folder);
                close();
            }
        });
    }
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::close);
    layout->addWidget(buttons);
}

QString RobotNotice::text() const { return m_text->toPlainText(); }

} // namespace marionette::editor
