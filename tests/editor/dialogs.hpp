#pragma once
// Answers the next modal dialog the way a user would, so editor tests never block on one.

#include <QAbstractButton>
#include <QApplication>
#include <QMessageBox>
#include <QPointer>
#include <QStringList>
#include <QTimer>

namespace marionette::test {

// Clicks the first button, in the order of `buttons`, whose text contains one of them on the next
// modal message box (rejects it when none fits; closes any other modal widget); `seen` receives
// the box's text. The returned timer may be deleted when no dialog came.
inline QPointer<QTimer> answerNextDialog(const QStringList& buttons, QString* seen = nullptr)
{
    auto* timer = new QTimer;
    timer->setInterval(20);
    QObject::connect(timer, &QTimer::timeout, [timer, buttons, seen] {
        QWidget* modal = QApplication::activeModalWidget();
        if (!modal)
            return;
        if (auto* box = qobject_cast<QMessageBox*>(modal)) {
            if (seen)
                *seen = box->text();
            QAbstractButton* chosen = nullptr;
            for (const QString& button : buttons)
                for (QAbstractButton* candidate : box->buttons())
                    if (!chosen && candidate->text().remove(QLatin1Char('&')).contains(button, Qt::CaseInsensitive))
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
