#pragma once
// A layout that places its items left to right and wraps them onto the next row when the width
// runs out (Qt's flow layout example, trimmed): the timeline's controls stay on screen in a
// narrow dock instead of hiding behind a tool bar's extension button. The widget it lays out keeps
// the rows' height as its minimum height.

#include <QLayout>
#include <QList>

namespace marionette::editor {

class FlowLayout : public QLayout {
public:
    explicit FlowLayout(QWidget* parent = nullptr, int spacing = 4);
    ~FlowLayout() override;

    void addItem(QLayoutItem* item) override;
    int count() const override { return int(m_items.size()); }
    QLayoutItem* itemAt(int index) const override { return m_items.value(index); }
    QLayoutItem* takeAt(int index) override;
    Qt::Orientations expandingDirections() const override { return {}; }
    bool hasHeightForWidth() const override { return true; }
    int heightForWidth(int width) const override { return arrange(QRect(0, 0, width, 0), false); }
    QSize minimumSize() const override;
    QSize sizeHint() const override;
    void setGeometry(const QRect& rect) override;

private:
    int arrange(const QRect& rect, bool place) const; // the height the items take at rect's width
    QList<QLayoutItem*> m_items;
};

} // namespace marionette::editor
