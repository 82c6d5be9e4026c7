// The main window's posing commands (mirror, copy, paste, reset, the mirror mapping) and the
// viewport's context menu.
#include "marionette/editor/mainwindow.hpp"

#include "marionette/editor/document.hpp"
#include "marionette/editor/panels.hpp"
#include "marionette/editor/viewport.hpp"

#include <marionette/kinematics.hpp>

#include <QApplication>
#include <QClipboard>
#include <QDialog>
#include <QDialogButtonBox>
#include <QHeaderView>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QMenu>
#include <QStatusBar>
#include <QTableWidget>
#include <QVBoxLayout>

namespace marionette::editor {

// ---- posing helpers -------------------------------------------------------------------------

void MainWindow::mirrorPose()
{
    if (m_document)
        m_document->setPose(marionette::mirrorPose(m_document->model(), m_document->mirrorMap(), m_document->configuration()), tr("Mirror pose"));
}

void MainWindow::copyPose()
{
    if (!m_document)
        return;
    QJsonObject pose;
    const Model& model = m_document->model();
    for (int d = 0; d < model.dofCount(); ++d)
        pose.insert(QString::fromStdString(model.joints[model.dofJoints[d]].name), m_document->configuration()[d]);
    QApplication::clipboard()->setText(QString::fromUtf8(QJsonDocument(pose).toJson(QJsonDocument::Compact)));
    statusBar()->showMessage(tr("Pose copied (joint values in rad or m)"), 3000);
}

void MainWindow::pastePose()
{
    if (!m_document)
        return;
    const QJsonObject pose = QJsonDocument::fromJson(QApplication::clipboard()->text().toUtf8()).object();
    if (pose.isEmpty()) {
        statusBar()->showMessage(tr("The clipboard holds no pose"), 3000);
        return;
    }
    Eigen::VectorXd q = m_document->configuration();
    int matched = 0;
    for (auto it = pose.begin(); it != pose.end(); ++it) {
        const int dof = m_document->model().findDof(it.key().toStdString());
        if (dof >= 0 && it.value().isDouble()) {
            q[dof] = it.value().toDouble();
            ++matched;
        }
    }
    if (matched == 0) {
        statusBar()->showMessage(tr("No joint of the clipboard's pose belongs to this robot"), 3000);
        return;
    }
    m_document->setPose(q, tr("Paste pose"));
}

void MainWindow::resetPose(bool restPose)
{
    if (!m_document)
        return;
    const Model& model = m_document->model();
    Eigen::VectorXd q = model.clamp(Eigen::VectorXd::Zero(model.dofCount()));
    if (restPose)
        if (const Task* rest = m_document->stack().restPoseTask(model.dofCount()))
            q = rest->restPose;
    m_document->setPose(q, restPose ? tr("Reset to rest pose") : tr("Reset to zero pose"));
}

void MainWindow::editMirrorMapping()
{
    if (!m_document)
        return;
    const Model& model = m_document->model();
    QDialog dialog(this);
    dialog.setWindowTitle(tr("Mirror mapping"));
    auto* layout = new QVBoxLayout(&dialog);
    layout->addWidget(new QLabel(tr("Pairs of joints that mirror each other (left ↔ right). Edit a name to change a pair."), &dialog));
    auto* table = new QTableWidget(&dialog);
    const auto pairs = mirrorPairs(model, m_document->mirrorMap());
    table->setColumnCount(2);
    table->setHorizontalHeaderLabels({tr("Joint"), tr("Mirrors")});
    table->setRowCount(int(pairs.size()) + 4);
    for (int row = 0; row < int(pairs.size()); ++row) {
        table->setItem(row, 0, new QTableWidgetItem(QString::fromStdString(pairs[row].first)));
        table->setItem(row, 1, new QTableWidgetItem(QString::fromStdString(pairs[row].second)));
    }
    table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    layout->addWidget(table);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
    connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    layout->addWidget(buttons);
    dialog.resize(480, 420);
    if (dialog.exec() != QDialog::Accepted)
        return;
    std::vector<std::pair<std::string, std::string>> edited;
    for (int row = 0; row < table->rowCount(); ++row) {
        const QTableWidgetItem* a = table->item(row, 0);
        const QTableWidgetItem* b = table->item(row, 1);
        if (a && b && !a->text().isEmpty() && !b->text().isEmpty())
            edited.emplace_back(a->text().toStdString(), b->text().toStdString());
    }
    m_document->setMirrorMap(mirrorMapFromPairs(model, edited));
}

QMenu* MainWindow::viewportMenu(int link)
{
    auto* menu = new QMenu(this);
    menu->setObjectName(QStringLiteral("viewportMenu"));
    Document* document = m_document.get();
    if (!document)
        return menu;
    const Model& model = document->model();
    if (link >= 0 && link < model.linkCount()) {
        // the menu acts on the link under the mouse: it becomes the selection
        document->selectLink(link);
        const QString name = QString::fromStdString(model.links[link].name);
        menu->addAction(tr("Pin %1").arg(name), this, [document, link] { document->pinLink(link, PinMode::Pose); });
        menu->addAction(tr("Pin %1, Position Only").arg(name), this, [document, link] { document->pinLink(link, PinMode::Position); });
        QAction* unpin = menu->addAction(tr("Unpin %1").arg(name), this, [document, link] { document->unpinLink(link); });
        unpin->setEnabled(!document->pinOf(link).empty());
        menu->addSeparator();
        menu->addAction(tr("Frame %1").arg(name), this, [this] { m_viewport->frameSelection(); });
        const int parent = model.links[link].parentLink;
        QAction* selectParent = menu->addAction(parent >= 0 ? tr("Select Parent (%1)").arg(QString::fromStdString(model.links[parent].name)) : tr("Select Parent"),
                                                this, [document, parent] { document->selectLink(parent); });
        selectParent->setEnabled(parent >= 0);
        QMenu* add = menu->addMenu(tr("Add Task on %1").arg(name));
        for (QAction* kind : m_taskPanel->addMenu()->actions())
            add->addAction(kind);
    } else {
        menu->addAction(tr("Frame All"), this, [this] { m_viewport->frameRobot(); });
    }
    menu->addSeparator();
    const bool unkeyed = document->hasUnkeyedChange();
    QAction* key = menu->addAction(tr("Key the Unkeyed Change"), this, [this, document] {
        if (document->currentClip())
            document->addKey(document->currentTime());
    });
    key->setEnabled(unkeyed && document->currentClip());
    menu->addAction(tr("Discard the Unkeyed Change"), this, [document] { document->discardUnkeyedChange(); })->setEnabled(unkeyed);
    return menu;
}

} // namespace marionette::editor
