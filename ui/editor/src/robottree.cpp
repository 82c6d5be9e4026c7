// The robot tree: links and joints, with pins and the anchor.
#include "marionette/editor/robottree.hpp"

#include "marionette/editor/document.hpp"

#include <QHeaderView>
#include <QIcon>
#include <QPainter>
#include <QPixmap>
#include <QScrollBar>
#include <QMenu>

#include <cmath>

namespace marionette::editor {

namespace {

// Drawn, not a font glyph: the pin and anchor marks show whatever fonts the system has.
QIcon drawnIcon(bool pin)
{
    QPixmap pixmap(16, 16);
    pixmap.fill(Qt::transparent);
    QPainter painter(&pixmap);
    painter.setRenderHint(QPainter::Antialiasing);
    if (pin) {
        // a push pin: a red head on a grey needle
        painter.setPen(QPen(QColor(90, 90, 90), 1.6));
        painter.drawLine(QPointF(8, 8), QPointF(3, 14.5));
        painter.setPen(QPen(QColor(120, 20, 20), 1));
        painter.setBrush(QColor(225, 50, 45));
        painter.drawEllipse(QPointF(10, 6), 4.5, 4.5);
    } else {
        // an anchor: ring, shank and arms
        painter.setPen(QPen(QColor(60, 120, 200), 1.8, Qt::SolidLine, Qt::RoundCap));
        painter.setBrush(Qt::NoBrush);
        painter.drawEllipse(QPointF(8, 3.5), 2, 2);
        painter.drawLine(QPointF(8, 5.5), QPointF(8, 14));
        painter.drawLine(QPointF(5, 8), QPointF(11, 8));
        painter.drawArc(QRectF(3, 7, 10, 7), 180 * 16, 180 * 16);
    }
    return QIcon(pixmap);
}

} // namespace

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
            item->setText(0, QString::fromStdString(link.name));
            const bool pinned = !m_document->pinOf(i).empty();
            const bool anchor = i == m_document->anchorLink();
            if (pinned || anchor)
                item->setIcon(0, drawnIcon(pinned));
            QStringList marks;
            if (anchor)
                marks << tr("the anchor: fixed in the world");
            if (pinned)
                marks << tr("pinned: it holds its place while the rest moves");
            item->setToolTip(0, marks.isEmpty() ? QString() : QStringLiteral("%1: %2").arg(QString::fromStdString(link.name), marks.join(tr("; "))));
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

void RobotTreePanel::scrollTo(const QModelIndex& index, ScrollHint hint)
{
    const int sideways = horizontalScrollBar()->value();
    QTreeWidget::scrollTo(index, hint);
    horizontalScrollBar()->setValue(sideways);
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

} // namespace marionette::editor
