// SPDX-License-Identifier: GPL-3.0-or-later
// The Italian translation: the .ts has no unfinished or obsolete entry, the
// compiled .qm loads for an Italian locale (and not for English), and the
// views' strings come out in Italian.
#include <QDir>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QSettings>
#include <QLabel>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QToolButton>
#include <QTest>
#include <QTranslator>

#include "attitude/AttitudeView.h"
#include "live/LiveView.h"
#include "station/DevicePanel.h"
#include "station/MainWindow.h"
#include "station/Translations.h"
#include "weights/WeightsView.h"

class TestTranslations : public QObject {
  Q_OBJECT
 private slots:
  void tsFileIsComplete() {
    QFile ts(QStringLiteral(RIMU_TS_FILE));
    QVERIFY(ts.open(QIODevice::ReadOnly));
    const QString text = QString::fromUtf8(ts.readAll());
    QVERIFY(text.contains("language=\"it_IT\""));
    const int messages = int(text.count("<message>"));
    QVERIFY2(messages > 150, qPrintable(QString::number(messages)));
    QCOMPARE(int(text.count("type=\"unfinished\"")), 0);
    QCOMPARE(int(text.count("type=\"vanished\"")) + int(text.count("type=\"obsolete\"")), 0);
    QVERIFY(!text.contains(QRegularExpression("<translation>\\s*</translation>")));
  }

  // Issue 16: the .ts is what lupdate makes of today's sources. A string
  // added, changed or removed without refreshing the .ts (target
  // update_translations) fails here, before it reaches a user in English.
  void tsFileIsInSyncWithTheSources() {
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    const QString copy = tmp.filePath("rimu_it.ts");
    QVERIFY(QFile::copy(QStringLiteral(RIMU_TS_FILE), copy));
    QFile::setPermissions(copy, QFileDevice::ReadOwner | QFileDevice::WriteOwner);
    QProcess lupdate;
    lupdate.setWorkingDirectory(QStringLiteral(RIMU_SOURCE_DIR));
    QStringList args = QStringLiteral(RIMU_LUPDATE_ARGS).split('|', Qt::SkipEmptyParts);
    args << "-ts" << copy;
    lupdate.start(QStringLiteral(RIMU_LUPDATE), args);
    QVERIFY(lupdate.waitForFinished(120000));
    QVERIFY2(lupdate.exitStatus() == QProcess::NormalExit && lupdate.exitCode() == 0,
             lupdate.readAllStandardError().constData());
    QFile a(QStringLiteral(RIMU_TS_FILE)), b(copy);
    QVERIFY(a.open(QIODevice::ReadOnly) && b.open(QIODevice::ReadOnly));
    const QByteArray before = a.readAll(), after = b.readAll();
    if (before != after) {
      // Name the first message that differs.
      const QList<QByteArray> x = before.split('\n'), y = after.split('\n');
      int i = 0;
      while (i < x.size() && i < y.size() && x[i] == y[i]) ++i;
      QFAIL(qPrintable(QString("translations/rimu_it.ts is out of date (line %1: '%2' would "
                               "become '%3'): run the update_translations target and translate")
                           .arg(i + 1)
                           .arg(QString::fromUtf8(x.value(i)).trimmed(),
                                QString::fromUtf8(y.value(i)).trimmed())));
    }
  }

  void italianLoadsAndTranslatesTheViews() {
    QVERIFY(!rimu::station::installTranslators(*QCoreApplication::instance(),
                                               QLocale(QLocale::English), RIMU_QM_DIR));
    QTranslator* t = rimu::station::installTranslators(*QCoreApplication::instance(),
                                                       QLocale(QLocale::Italian), RIMU_QM_DIR);
    QVERIFY(t);
    QCOMPARE(t->language(), QString("it_IT"));
    QCOMPARE(t->translate("rimu::widgets::LiveView", "Follow live"), QString("Segui dal vivo"));
    QCOMPARE(t->translate("rimu::station::MainWindow", "&Characterization"),
             QString("&Caratterizzazione"));
    rimu::widgets::LiveView live;
    QVERIFY(live.findChild<QWidget*>("follow")->property("text").toString() == "Segui dal vivo");
    rimu::widgets::WeightsView w;
    QCOMPARE(w.findChild<QWidget*>("upload")->property("text").toString(),
             QString("Carica sul dispositivo"));
    QCoreApplication::removeTranslator(t);
  }

  // Issue 17 item 12: in Italian the device panel said "streaming: demo
  // device" (the state and the link's description were not translated), the
  // attitude view "Fusione con equal weights"; and the live view's source
  // toggles were cut ("se", "tin", "hr"). On the demo device, in Italian,
  // every toggle shows its whole text and the panels speak Italian.
  void italianPanelsAndTogglesOnTheDemo() {
    QTranslator* t = rimu::station::installTranslators(*QCoreApplication::instance(),
                                                       QLocale(QLocale::Italian), RIMU_QM_DIR);
    QVERIFY(t);
    QSettings settings(QDir::temp().filePath("rimu-test-translations-demo.ini"),
                       QSettings::IniFormat);
    settings.clear();
    rimu::station::MainWindow w(settings);
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    rimu::link::SourceSpec spec;
    spec.kind = rimu::link::SourceSpec::Demo;
    spec.speed = 20;
    w.connectTo(spec);
    auto* state = w.devicePanel()->findChild<QLabel*>("state");
    QTRY_VERIFY_WITH_TIMEOUT(state->text().startsWith("in trasmissione: dispositivo demo"), 30000);
    QVERIFY2(!w.statusText().contains("demo device"), qPrintable(w.statusText()));
    QTRY_VERIFY_WITH_TIMEOUT(w.liveView()->findChild<QToolButton*>("source_fused") != nullptr,
                             10000);
    // The layout settles in deferred passes: wait until every shown toggle
    // has its whole text, then check each one (with its numbers on failure).
    auto allFit = [&] {
      for (QToolButton* b : w.liveView()->findChildren<QToolButton*>())
        if (b->isVisible() && b->width() < b->fontMetrics().horizontalAdvance(b->text()) + 4)
          return false;
      return true;
    };
    for (const int width : {1400, 1100}) {
      w.resize(width, 900);
      QTRY_VERIFY_WITH_TIMEOUT(allFit(), 10000);
      int n = 0;
      for (QToolButton* b : w.liveView()->findChildren<QToolButton*>()) {
        if (!b->isVisible()) continue;
        ++n;
        const int text = b->fontMetrics().horizontalAdvance(b->text());
        QVERIFY2(b->width() >= text + 4, qPrintable(QString("%1 px: \"%2\" needs %3 px, has %4")
                                                        .arg(width)
                                                        .arg(b->text())
                                                        .arg(text)
                                                        .arg(b->width())));
      }
      QVERIFY(n >= 9 + 5 + 3 + 3);
    }
    QVERIFY(w.showView("attitude"));
    QTRY_VERIFY_WITH_TIMEOUT(w.attitudeView()->statusText().contains("Fusione con pesi uguali"),
                             20000);
    QVERIFY(!w.attitudeView()->statusText().contains("equal weights"));
    w.disconnectSource();
    QCoreApplication::removeTranslator(t);
  }

  // The window fits a 1600 px wide screen in either language (the longer
  // Italian labels once pushed it past the screen's edge), with every view:
  // its minimum width is the widest view's plus the docks'.
  void windowFitsTheScreenInItalian() {
    for (const bool italian : {false, true}) {
      QTranslator* t = italian ? rimu::station::installTranslators(
                                     *QCoreApplication::instance(), QLocale(QLocale::Italian),
                                     RIMU_QM_DIR)
                               : nullptr;
      QSettings settings(QDir::temp().filePath("rimu-test-translations-size.ini"),
                         QSettings::IniFormat);
      settings.clear();
      rimu::station::MainWindow w(settings);
      int widest = 0;
      QString which;
      for (int i = 0; i < w.tabs()->count(); ++i) {
        const int mw = w.tabs()->widget(i)->minimumSizeHint().width();
        qInfo("%s %s: minimum width %d", italian ? "it" : "en",
              qPrintable(w.tabs()->widget(i)->objectName()), mw);
        if (mw > widest) widest = mw, which = w.tabs()->widget(i)->objectName();
      }
      const int win = w.minimumSizeHint().width();
      qInfo("%s window minimum width %d (widest view %s %d)", italian ? "it" : "en", win,
            qPrintable(which), widest);
      QVERIFY2(win <= 1580, qPrintable(QString("%1 px, widest view %2").arg(win).arg(which)));
      if (t) QCoreApplication::removeTranslator(t);
    }
  }
};

QTEST_MAIN(TestTranslations)
#include "TestTranslations.moc"
