// SPDX-License-Identifier: GPL-3.0-or-later
// The station's log (issue 8 item 8): the default path under the XDG state
// directory, every category's messages in the file with time, level and
// category, the size limit, and File > Open log (Ctrl+L) in the main window.
#include <QAction>
#include <QFile>
#include <QFileInfo>
#include <QRegularExpression>
#include <QSettings>
#include <QTemporaryDir>
#include <QTest>

#include "catalog/Catalog.h"
#include "station/Log.h"
#include "station/MainWindow.h"

using namespace rimu;

namespace {
QString readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
}
}  // namespace

class TestStationLog : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private slots:
  void defaultPathIsUnderTheStateDirectory() {
    const QByteArray old = qgetenv("XDG_STATE_HOME");
    qputenv("XDG_STATE_HOME", "/srv/state");
    QCOMPARE(station::defaultLogPath(), QString("/srv/state/rimu/rimu-station.log"));
    qputenv("XDG_STATE_HOME", "relative/state");  // invalid by the spec: ignored
    QVERIFY(station::defaultLogPath().endsWith("/.local/state/rimu/rimu-station.log"));
    QVERIFY(station::defaultLogPath().startsWith('/'));
    qunsetenv("XDG_STATE_HOME");
    QVERIFY(station::defaultLogPath().endsWith("/.local/state/rimu/rimu-station.log"));
    if (!old.isEmpty()) qputenv("XDG_STATE_HOME", old);
  }

  void messagesOfEveryCategoryReachTheFile() {
    const QString path = dir_.filePath("state/rimu/rimu-station.log");  // directory made
    QString error;
    QVERIFY2(station::installLogFile(path, &error), qPrintable(error));
    QCOMPARE(station::logFilePath(), path);
    qCInfo(lcStation, "hello from the station");
    qCWarning(lcCharacterization, "a warning, %d", 42);
    qCInfo(lcCommands, "uploading");
    qCDebug(lcStation, "debug is off by default");
    const QString text = readAll(path);
    QVERIFY2(text.contains(" info rimu.station: hello from the station\n"), qPrintable(text));
    QVERIFY(text.contains(" warning rimu.station.characterization: a warning, 42\n"));
    QVERIFY(text.contains(" info rimu.station.commands: uploading\n"));
    QVERIFY(!text.contains("debug is off"));
    // The libraries' quiet categories speak in the station: a catalog opened
    // (and migrated) and a report written leave their lines.
    {
      auto c = catalog::Catalog::open(dir_.filePath("log-catalog.sqlite"));
      QVERIFY2(c, c ? "" : c.error().message.c_str());
    }
    const QString withCatalog = readAll(path);
    QVERIFY2(withCatalog.contains(" info rimu.catalog: ") &&
                 withCatalog.contains(": migrated to schema version 1 ") &&
                 withCatalog.contains(": open, schema version "),
             qPrintable(withCatalog));
    // Each line starts with the UTC time.
    QVERIFY2(QRegularExpression("^\\d{4}-\\d\\d-\\d\\dT\\d\\d:\\d\\d:\\d\\d\\.\\d{3}Z info ")
                 .match(text)
                 .hasMatch(),
             qPrintable(text.left(80)));
    station::uninstallLogFile();
    qCInfo(lcStation, "not in the file");
    QVERIFY(!readAll(path).contains("not in the file"));
    QVERIFY(station::logFilePath().isEmpty());
    // A file that cannot be opened is refused with the reason.
    QVERIFY(!station::installLogFile("/proc/rimu-no/such.log", &error));
    QVERIFY2(error.startsWith("cannot create the directory /proc/rimu-no"), qPrintable(error));
  }

  void aFullLogIsMovedAside() {
    const QString path = dir_.filePath("big.log");
    {
      QFile f(path);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(QByteArray(int(station::kMaxLogBytes) + 10, 'x'));
    }
    QVERIFY(station::installLogFile(path));
    qCInfo(lcStation, "fresh");
    QCOMPARE(QFileInfo(path + ".1").size(), station::kMaxLogBytes + 10);
    QVERIFY(QFileInfo(path).size() < 200);
    station::uninstallLogFile();
  }

  void openLogIsInTheFileMenuWithItsShortcut() {
    QSettings settings(dir_.filePath("log.ini"), QSettings::IniFormat);
    station::MainWindow w(settings);
    auto* action = w.findChild<QAction*>("actionOpenLog");
    QVERIFY(action);
    QCOMPARE(action->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_L));
    // Without a log file the status bar says so.
    action->trigger();
    QCOMPARE(w.statusText(), QString("No log file: messages go to standard error only."));
    // With one, and no desktop program to show it (no xdg-open, no browser on
    // PATH), the status bar names the file.
    const QString path = dir_.filePath("open.log");
    QVERIFY(station::installLogFile(path));
    const QByteArray oldPath = qgetenv("PATH");
    qputenv("PATH", dir_.filePath("no-programs-here").toUtf8());
    qunsetenv("BROWSER");
    qunsetenv("DEFAULT_BROWSER");
    action->trigger();
    qputenv("PATH", oldPath);
    QVERIFY2(w.statusText() == "Log: " + path ||
                 w.statusText() == "Cannot open the log with a desktop program; it is " + path,
             qPrintable(w.statusText()));
    // The error went to the log too.
    QTRY_VERIFY(readAll(path).contains("rimu.station: Cannot open the log") ||
                w.statusText().startsWith("Log: "));
    station::uninstallLogFile();
  }
};

QTEST_MAIN(TestStationLog)
#include "TestStationLog.moc"
