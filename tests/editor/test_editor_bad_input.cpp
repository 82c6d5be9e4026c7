// The editor over the bad-input table (docs/limits.md): opening each bad robot or project shows
// the error dialog, naming the file and the place, and keeps the document that was open.
// Only the public MainWindow and Document API is used.

#include "badinputs.hpp"
#include "dialogs.hpp"
#include "testsupport.hpp"

#include <marionette/editor/document.hpp>
#include <marionette/editor/mainwindow.hpp>

#include <QFile>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <sys/stat.h>

namespace test = marionette::test;
using marionette::editor::MainWindow;

class TestEditorBadInput : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void badFileKeepsTheOpenDocument_data();
    void badFileKeepsTheOpenDocument();
};

void TestEditorBadInput::initTestCase()
{
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("MarionetteTests"));
    QCoreApplication::setApplicationName(QStringLiteral("test_editor_bad_input"));
}

void TestEditorBadInput::badFileKeepsTheOpenDocument_data()
{
    QTest::addColumn<QString>("fileName");
    QTest::addColumn<QByteArray>("content");
    QTest::addColumn<QStringList>("mentions");
    // the files the editor opens: robots and projects (stacks live inside projects there)
    for (const test::BadFile& bad : test::badFiles())
        if (!bad.fileName.endsWith(QLatin1String(".json")))
            QTest::newRow(bad.name) << bad.fileName << bad.content << bad.mentions;
    QTest::newRow("not regular: a pipe as a project") << QStringLiteral("pipe.marionette") << QByteArray("fifo") << QStringList{"not a regular file"};
}

void TestEditorBadInput::badFileKeepsTheOpenDocument()
{
    QFETCH(QString, fileName);
    QFETCH(QByteArray, content);
    QFETCH(QStringList, mentions);

    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString path = dir.filePath(fileName);
    if (content == "fifo") {
        QCOMPARE(::mkfifo(QFile::encodeName(path).constData(), 0600), 0);
    } else {
        QFile file(path);
        QVERIFY(file.open(QIODevice::WriteOnly));
        QCOMPARE(file.write(content), content.size());
    }

    MainWindow window;
    window.resize(1000, 700);
    const QString sample = MainWindow::sampleProject();
    QVERIFY(window.openFile(sample));
    const auto* before = window.document();
    const QString beforePath = before->filePath();

    QString seen;
    const QPointer<QTimer> answer = test::answerNextDialog({QStringLiteral("OK")}, &seen);
    QVERIFY(!window.openFile(path));
    delete answer.data();

    QVERIFY2(!seen.isEmpty(), "no error dialog");
    QVERIFY2(seen.contains(path), qPrintable(QStringLiteral("the dialog does not name %1: %2").arg(path, seen)));
    for (const QString& mention : mentions)
        QVERIFY2(seen.contains(mention), qPrintable(QStringLiteral("'%1' not in the dialog: %2").arg(mention, seen)));
    QCOMPARE(window.document(), before);
    QCOMPARE(window.document()->filePath(), beforePath);
}

QTEST_MAIN(TestEditorBadInput)
#include "test_editor_bad_input.moc"
