// SPDX-License-Identifier: GPL-3.0-or-later
// The station's one view table (station/Views.h): every entry makes its
// widget, the names are unique, and the main window's tabs and the names
// --view accepts are exactly the table's entries, in its order.
#include <QSet>
#include <QSettings>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTest>
#include <memory>

#include "station/MainWindow.h"
#include "station/StationOptions.h"
#include "station/Views.h"

using namespace rimu::station;

class TestStationViews : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

  static QStringList tableNames() {
    QStringList names;
    for (const StationView& v : stationViews()) names << QString::fromLatin1(v.name);
    return names;
  }

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    // Nothing here should open a catalog; if something does, never the user's.
    qputenv("RIMU_CATALOG", dir_.filePath("catalog.sqlite").toUtf8());
  }

  void everyEntryMakesItsWidget() {
    QVERIFY(!stationViews().empty());
    QSettings settings(dir_.filePath("views.ini"), QSettings::IniFormat);
    QSet<QString> names, objects;
    for (const StationView& v : stationViews()) {
      const QString name = QString::fromLatin1(v.name);
      QVERIFY2(!name.isEmpty() && v.title && *v.title, v.name);
      QVERIFY2(!names.contains(name), qPrintable("two views named " + name));
      names.insert(name);
      std::unique_ptr<QWidget> w(v.create(&settings));
      QVERIFY2(w && !w->parent(), v.name);
      QVERIFY2(!w->objectName().isEmpty() && !objects.contains(w->objectName()),
               qPrintable(name + ": object name '" + w->objectName() + "' empty or taken"));
      objects.insert(w->objectName());
    }
  }

  void optionsAcceptExactlyTheTable() {
    const QStringList names = tableNames();
    QCOMPARE(stationViewNames(), names);
    for (const QString& n : names) {
      auto r = parseStationOptions({"--view", n});
      QVERIFY2(r && r->view == n, qPrintable(n));
    }
    QVERIFY(!parseStationOptions({"--view", "nonsense"}));
    QVERIFY(stationUsage().contains(names.join(", ")));
  }

  void mainWindowShowsExactlyTheTable() {
    QSettings settings(dir_.filePath("window.ini"), QSettings::IniFormat);
    MainWindow w(settings);
    const auto& views = stationViews();
    QCOMPARE(w.viewNames(), tableNames());
    QCOMPARE(w.tabs()->count(), int(views.size()));
    for (int i = 0; i < int(views.size()); ++i) {
      const StationView& v = views[size_t(i)];
      QCOMPARE(w.tabs()->tabText(i), MainWindow::tr(v.title));
      QVERIFY2(w.showView(QString::fromLatin1(v.name)), v.name);
      QCOMPARE(w.tabs()->currentIndex(), i);
    }
    QVERIFY(!w.showView("nonsense"));
  }
};

QTEST_MAIN(TestStationViews)
#include "TestStationViews.moc"
