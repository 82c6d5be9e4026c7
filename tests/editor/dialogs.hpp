#pragma once
// Answers the next modal dialog the way a user would, so editor tests never block on one.

#include <QAbstractButton>
#include <QApplication>
#include <QMessageBox>
#include <QPointer>
#include <QTimer>

namespace marionette::test {

// Clicks the button whose text contains `button` on the next modal message box (or closes any
// other modal widget); `seen` receives the box's text. The returned timer may be deleted when
// no dialog came.
inline QPointer<QTimer> answerNextDialog(const QString& button, QString* seen = nullptr)
{
    auto* timer = new QTimer;
    timer->setInterval(20);
    QObject::connect(timer, &QTimer::timeout, [timer, button, seen] {
        QWidget* modal = QApplication::activeModalWidget();
        if (!modal)
            return;
        if (auto* box = qobject_cast<QMessageBox*>(modal)) {
            if (seen)
                *seen = box->text();
            QAbstractButton* chosen = nullptr;
            for (QAbstractButton* candidate : box->buttons())
                if (candidate->text().remove(QLatin1Char('&')).contains(button, Qt::CaseInsensitive))
                    chosen = candidate;
            if (chosen)
                chosen->click();
            else
                box->reject();
        } else {
            modal->close();
        }
        timer->stop();
        timer->deleteLater();
    });
    timer->start();
    return timer;
}

} // namespace marionette::test
