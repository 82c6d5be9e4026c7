#pragma once
// Opening a file in the editor's main window as a user would, for the editor's tests.

#include "dialogs.hpp"

#include <marionette/editor/mainwindow.hpp>
#include <marionette/editor/viewport.hpp>

#include <QAction>
#include <QMenu>
#include <QTest>

namespace marionette::test {

// Shows `window` and opens `path` in it, answering the recovery question ("No") and any notice
// ("OK"); returns whether it opened, with its meshes loaded.
inline bool showAndOpen(editor::MainWindow& window, const QString& path)
{
    window.show();
    if (!QTest::qWaitForWindowExposed(&window))
        qWarning("the window was not exposed");
    if (path.isEmpty())
        return false;
    const QPointer<QTimer> answer = answerNextDialog({QStringLiteral("No"), QStringLiteral("OK")});
    const bool opened = window.openFile(path);
    if (answer)
        answer->deleteLater();
    if (opened)
        window.viewport()->waitForMeshes();
    return opened;
}

// The action whose text (without its & mnemonic) starts with `text`, searched through submenus.
inline QAction* findAction(const QList<QAction*>& actions, const QString& text)
{
    for (QAction* action : actions) {
        if (action->text().remove(QLatin1Char('&')).startsWith(text))
            return action;
        if (action->menu())
            if (QAction* inner = findAction(action->menu()->actions(), text))
                return inner;
    }
    return nullptr;
}

} // namespace marionette::test
