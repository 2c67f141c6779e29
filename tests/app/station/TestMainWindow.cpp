// SPDX-License-Identifier: GPL-3.0-or-later
// The main window on the demo device: it connects, the live view draws
// data, the panels show the device and its health, the shortcuts work, and
// the layout comes back from QSettings.
#include <QCheckBox>
#include <QFile>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QMenuBar>
#include <QTabWidget>
#include <QLabel>
#include <QProgressDialog>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "catalog/Catalog.h"
#include "fusion/EqualWeights.h"
#include "fusion/Mounting.h"
#include "fusion/WeightFiles.h"
#include "attitude/AttitudeView.h"
#include "live/LiveView.h"
#include "session/Session.h"
#include "allan/CharacterizationView.h"
#include "station/CharacterizationRunner.h"
#include "station/DevicePanel.h"
#include "station/HealthPanel.h"
#include "station/MainWindow.h"
#include "weights/WeightsView.h"

using namespace rimu;
using station::MainWindow;

namespace {
// Pixels in a series colour: saturated (grid, axes and background are grey or white).
int colouredPixels(const QImage& img) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QColor c(img.pixel(x, y));
      n += c.hsvSaturation() > 120 && c.value() > 60;
    }
  return n;
}

link::SourceSpec demo() {
  link::SourceSpec s;
  s.kind = link::SourceSpec::Demo;
  s.speed = 20;
  return s;
}
}  // namespace

class TestMainWindow : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private slots:
  void opensOnTheDemoDeviceAndPlots() {
    QSettings settings(dir_.filePath("a.ini"), QSettings::IniFormat);
    // Visiting the catalog view opens its database: a temporary one, never the user's.
    settings.setValue("catalog/location", dir_.filePath("catalog.sqlite"));
    MainWindow w(settings);
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QCOMPARE(w.statusText(), QString("Not connected. Choose a source in the device panel."));
    w.connectTo(demo());
    QTRY_VERIFY_WITH_TIMEOUT(w.session().health().stats.frames > 400, 30000);
    QTRY_VERIFY2(w.statusText().startsWith("connected to demo device"), qPrintable(w.statusText()));
    widgets::PlotView* gyr = w.liveView()->plotFor("gyr");
    QVERIFY(gyr->isVisible());
    // The UI's own ticks draw it (panels refresh at ~4 Hz): wait for them.
    QTRY_VERIFY_WITH_TIMEOUT(gyr->paintCount() > 0, 20000);
    QTRY_VERIFY_WITH_TIMEOUT(colouredPixels(gyr->grab().toImage()) > 300, 20000);
    // boards, STIM300, AHRS, fused
    QTRY_COMPARE_WITH_TIMEOUT(w.liveView()->visibleSeries(), 6 * 10 + 7 + 6 + 9, 20000);

    // The device panel refreshes on the UI's own ticks too.
    auto* fw = w.devicePanel()->findChild<QLabel*>("firmware");
    QVERIFY(fw);
    QTRY_VERIFY_WITH_TIMEOUT(fw->text().startsWith("1.0.0"), 20000);
    auto* boards = w.devicePanel()->findChild<QLabel*>("boards");
    QVERIFY(boards);
    QTRY_VERIFY_WITH_TIMEOUT(boards->text().startsWith("6: b1 +X"), 20000);
    station::HealthPanel* h = w.healthPanel();
    QTRY_COMPARE(h->cell(0, 0), QString("125.0"));  // frames per device second
    QVERIFY(h->cell(5, 1).toULongLong() > 100);
    QCOMPARE(h->counter("crc_errors"), QString("0"));
    QCOMPARE(h->cell(2, 4), QString("ok"));

    // Shortcuts: Space pauses, Ctrl+K disconnects.
    QTest::keyClick(&w, Qt::Key_Space);
    QVERIFY(w.liveView()->paused());
    QTest::keyClick(&w, Qt::Key_Space);
    QVERIFY(!w.liveView()->paused());
    QTest::keyClick(&w, Qt::Key_K, Qt::ControlModifier);
    QTRY_COMPARE(w.session().health().state, session::HealthSnapshot::Idle);
    QTRY_VERIFY(w.statusText().startsWith("disconnected from demo device"));
    QTRY_VERIFY(!w.devicePanel()->connected());

    // Every tab opens by its name (test_station_views checks the names are
    // the view table's; last: opening the catalog view says so in the status line).
    for (const QString& v : w.viewNames()) QVERIFY(w.showView(v));
    QVERIFY(!w.showView("nonsense"));
    QTRY_VERIFY2(w.statusText().startsWith("Catalog "), qPrintable(w.statusText()));
  }

  // Issue 17 item 1, as the user guide (section 4) does it: static demo at
  // 50x, Ctrl+2, Duration 0.05 h, "Skip warm-up" left off, Start session.
  // During the warm-up the runner's snapshot names the channels but has no
  // curve yet: the view indexed the empty curves (SIGSEGV in refreshCurves()
  // from MainWindow::tick within seconds). The session runs into the
  // warm-up and the window survives its ticks.
  void characterizationWithWarmUpDoesNotCrash() {
    QSettings settings(dir_.filePath("warm.ini"), QSettings::IniFormat);
    MainWindow w(settings);
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    link::SourceSpec s = demo();
    s.profile = "static";
    s.speed = 50;
    w.devicePanel()->setSpec(s);
    QTest::keyClick(&w, Qt::Key_2, Qt::ControlModifier);
    QCOMPARE(w.tabs()->currentWidget(), static_cast<QWidget*>(w.characterizationView()));
    auto* hours = w.characterizationView()->findChild<QDoubleSpinBox*>("hours");
    auto* skip = w.characterizationView()->findChild<QCheckBox*>("skipWarmup");
    QVERIFY(hours && skip && !skip->isChecked());
    hours->selectAll();
    QTest::keyClicks(hours, "0.05");
    QTest::keyClick(hours, Qt::Key_Tab);
    QCOMPARE(hours->value(), 0.05);
    QTest::mouseClick(w.characterizationView()->findChild<QPushButton*>("start"), Qt::LeftButton);
    // The warm-up: channels known, no curves; many ticks redraw the view.
    QTRY_VERIFY_WITH_TIMEOUT(!w.characterization().snapshot().channels.empty(), 30000);
    QTRY_VERIFY_WITH_TIMEOUT(w.characterizationView()->progressText().startsWith("Warming up"),
                             30000);
    const double t0 = w.session().health().device_t_s;
    QTRY_VERIFY_WITH_TIMEOUT(w.session().health().device_t_s > t0 + 150, 60000);
    QVERIFY(w.characterizationView()->progressText().startsWith("Warming up"));
    QVERIFY(w.isVisible());
    w.disconnectSource();
  }

  // Found driving the station (issue 17): "Compute weights →" crashed the
  // station now and then (SIGSEGV in QProgressBar::maximum() from
  // QProgressDialog::setValue() in onAllanJsonProgress). A window-modal
  // progress dialog runs the event loop inside setValue(); when the answer
  // arrived just then, onAllanJson() closed the dialog (delete on close) and
  // it was deleted under setValue(). Here the answer is queued and a
  // progress report delivered: exactly that order.
  void weightsAnswerDuringAProgressReport() {
    QSettings settings(dir_.filePath("prog.ini"), QSettings::IniFormat);
    MainWindow w(settings);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    station::CharacterizationRunner& r = w.characterization();
    for (int round = 0; round < 2; ++round) {
      w.computeWeights();
      QTRY_VERIFY(!w.computingWeights());  // no session: the answer comes at once
      // Now a request whose answer is waiting in the queue while progress comes.
      w.computeWeights();
      QVERIFY(w.computingWeights() || round > 0);
      // As the worker sends them: a report per channel, then the answer, all
      // queued; each setValue() of the modal dialog runs the event loop,
      // which delivers the next report, … and the answer deep inside.
      for (int i = 1; i <= 36; ++i)
        QMetaObject::invokeMethod(
            &r, [&r, i] { emit r.allanJsonProgress(i, 36); }, Qt::QueuedConnection);
      QMetaObject::invokeMethod(
          &r, [&r] { emit r.allanJsonReady(false, QStringLiteral("a test answer")); },
          Qt::QueuedConnection);
      QTRY_VERIFY(!w.computingWeights());
      QTRY_VERIFY(!w.findChild<QProgressDialog*>("weightsProgress"));
      QVERIFY(w.isVisible());
    }
  }

  // Issue 17 item 4: the attitude view said "Fused with equal weights" while
  // the device panel said the weights view's table was in use. Open a weight
  // file in the weights view (as --weights or Open… do): both name the same
  // table.
  void attitudeAndDevicePanelNameTheSameWeights() {
    QSettings settings(dir_.filePath("att.ini"), QSettings::IniFormat);
    MainWindow w(settings);
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.connectTo(demo());
    QTRY_VERIFY_WITH_TIMEOUT(w.session().health().have_info, 30000);
    QVERIFY(w.showView("attitude"));
    QTRY_VERIFY_WITH_TIMEOUT(w.attitudeView()->statusText().contains("Fused with equal weights"),
                             20000);
    fusion::WeightTable t =
        fusion::equalWeightTable(fusion::Mounting::defaultCube(6), "test");
    t.method = fusion::Method::InverseVariance;
    for (size_t b = 0; b < 6; ++b)  // not equal: a table of its own (each axis sums to 1)
      t.weights[0][b] = b == 0 ? std::array<double, 3>{0.5, 0.5, 0.5}
                               : std::array<double, 3>{0.1, 0.1, 0.1};
    QFile f(dir_.filePath("w.json"));
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(QByteArray::fromStdString(fusion::toJson(t)));
    f.close();
    QString why;
    QVERIFY2(w.weightsView()->openTable(f.fileName(), &why), qPrintable(why));
    auto* fusionRow = w.devicePanel()->findChild<QLabel*>("fusion");
    QTRY_VERIFY_WITH_TIMEOUT(fusionRow->text().startsWith("weights view table"), 10000);
    const QString name = fusionRow->text();
    QTRY_VERIFY_WITH_TIMEOUT(w.attitudeView()->statusText().contains("Fused with " + name + "."),
                             20000);
    QVERIFY(!w.attitudeView()->statusText().contains("equal weights"));
    w.disconnectSource();
  }

  // Issue 17 item 12: rimu-station --characterize H starts the session
  // without the Start button; the Duration box said 48.00 h meanwhile.
  void characterizeOptionShowsItsDuration() {
    QSettings settings(dir_.filePath("char.ini"), QSettings::IniFormat);
    MainWindow w(settings);
    widgets::CharacterizationRequest r;
    r.duration_s = 0.05 * 3600;
    r.skip_warmup = true;
    w.startCharacterization(r);
    auto* hours = w.characterizationView()->findChild<QDoubleSpinBox*>("hours");
    QCOMPARE(hours->value(), 0.05);
    QVERIFY(w.characterizationView()->findChild<QCheckBox*>("skipWarmup")->isChecked());
    w.characterization().stop();
    w.disconnectSource();
  }

  // Issue 17 item 12: a closed Annotations dock comes back from the View menu.
  void annotationsDockReopensFromTheViewMenu() {
    QSettings settings(dir_.filePath("dock.ini"), QSettings::IniFormat);
    MainWindow w(settings);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* dock = w.findChild<QDockWidget*>("annotationsDock");
    QVERIFY(dock && dock->isVisible());
    dock->close();  // its title bar's close button
    QVERIFY(!dock->isVisible());
    QAction* a = w.findChild<QAction*>("actionAnnotationsDock");
    QVERIFY(a);
    bool inViewMenu = false;
    for (QAction* m : w.menuBar()->actions())
      if (m->menu() && m->text().remove('&') == "View")
        inViewMenu = m->menu()->actions().contains(a);
    QVERIFY(inViewMenu);
    a->trigger();
    QTRY_VERIFY(dock->isVisible());
  }

  void layoutComesBackFromSettings() {
    const QString ini = dir_.filePath("b.ini");
    {
      QSettings settings(ini, QSettings::IniFormat);
      MainWindow w(settings);
      w.show();
      QVERIFY(QTest::qWaitForWindowExposed(&w));
      w.findChild<QDockWidget*>("healthDock")->hide();
      w.liveView()->setWindow_s(300);
      w.liveView()->setEnabled("source", "stim", false);
      link::SourceSpec s;
      s.kind = link::SourceSpec::Serial;
      s.path = "/tmp/cube";
      s.speed = 3;
      w.devicePanel()->setSpec(s);
      w.close();
    }
    QSettings settings(ini, QSettings::IniFormat);
    MainWindow w(settings);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.findChild<QDockWidget*>("healthDock")->isHidden());
    QVERIFY(!w.findChild<QDockWidget*>("deviceDock")->isHidden());
    QCOMPARE(w.liveView()->window_s(), 300.0);
    QVERIFY(!w.liveView()->isEnabled("source", "stim"));
    const link::SourceSpec s = w.devicePanel()->spec();
    QCOMPARE(int(s.kind), int(link::SourceSpec::Serial));
    QCOMPARE(s.path, QString("/tmp/cube"));
    QCOMPARE(s.speed, 3.0);
  }

  void aFailedConnectionIsOneStatusLine() {
    QSettings settings(dir_.filePath("c.ini"), QSettings::IniFormat);
    MainWindow w(settings);
    w.show();
    link::SourceSpec s;
    s.kind = link::SourceSpec::Replay;
    s.path = dir_.filePath("missing.bin");
    w.connectTo(s);
    QTRY_VERIFY(w.statusText().startsWith("replay " + s.path + ": cannot open"));
    QVERIFY(!w.devicePanel()->connected());
    QVERIFY(QApplication::topLevelWidgets().size() >= 1);
    for (QWidget* t : QApplication::topLevelWidgets())  // no dialog popped up
      QVERIFY(!t->isVisible() || t == &w || !t->isWindow() || t->windowType() != Qt::Dialog);
  }

  // "Compute weights" shows a progress dialog with Cancel; cancelled, the
  // worker's answer (whatever it is) is dropped: no error line, no table, and
  // the weights view says it was cancelled. (test_characterization_runner
  // cancels one with real curves and checks the table is unchanged.)
  void computeWeightsCanBeCancelled() {
    QSettings settings(dir_.filePath("w.ini"), QSettings::IniFormat);
    MainWindow w(settings);
    w.show();
    QSignalSpy ready(&w.characterization(), &station::CharacterizationRunner::allanJsonReady);
    QSignalSpy cancelled(&w.characterization(),
                         &station::CharacterizationRunner::allanJsonCancelled);
    w.computeWeights();
    QVERIFY(w.computingWeights());
    auto* dialog = w.findChild<QProgressDialog*>("weightsProgress");
    QVERIFY(dialog && dialog->isVisible());
    dialog->findChild<QPushButton*>()->click();  // its Cancel button
    QVERIFY(!w.computingWeights());
    QTRY_COMPARE_WITH_TIMEOUT(ready.count() + cancelled.count(), 1, 60000);
    // The spy counts in the worker's thread; the window's queued slot was
    // posted before it: deliver it.
    QCoreApplication::sendPostedEvents();
    QVERIFY2(w.statusText().contains("cancelled"), qPrintable(w.statusText()));
    QVERIFY(w.weightsView()->noteText().contains("cancelled"));
    QVERIFY(!w.weightsView()->hasTable());
    QTRY_VERIFY(!w.findChild<QProgressDialog*>("weightsProgress"));

    // Not cancelled: the answer is shown (no session here: the reason, in red).
    w.computeWeights();
    QTRY_VERIFY(!w.computingWeights());
    QVERIFY2(w.statusText().contains("no Allan curves"), qPrintable(w.statusText()));
  }

  // The weights view against the catalog's tables (the newest of a batch) and
  // against a device that is not connected: one clear line each.
  void weightsCompareWithCatalogAndDevice() {
    const QString db = dir_.filePath("weights-catalog.sqlite");
    const fusion::WeightTable eq =
        fusion::equalWeightTable(fusion::Mounting::defaultCube(6), "test");
    {
      auto c = catalog::Catalog::open(db);
      QVERIFY2(c, c ? "" : c.error().message.c_str());
      QVERIFY(c->importWeights(eq, "B1", 0, "eq.json"));
      fusion::WeightTable second = eq;
      second.weights[0][0][0] += 0.05;  // b1 gyr x weighted more in the newer table
      second.weights[0][1][0] -= 0.05;
      QVERIFY(c->importWeights(eq, "B2", 0, "eq.json"));
      QVERIFY(c->importWeights(second, "B2", 0, "second.json"));
    }
    QSettings settings(dir_.filePath("weights-compare.ini"), QSettings::IniFormat);
    settings.setValue("catalog/location", db);
    MainWindow w(settings);
    widgets::WeightsView* wv = w.weightsView();
    wv->setTable(eq);
    // Not connected: said so, nothing compared.
    wv->findChild<QPushButton*>("compareDevice")->click();
    QVERIFY2(wv->compareText().contains("not connected"), qPrintable(wv->compareText()));
    QVERIFY(std::isnan(wv->maxDifference()));
    // Two batches have tables: this one is chosen; its newest version.
    w.compareWithCatalog("B2");
    QTRY_VERIFY_WITH_TIMEOUT(wv->compareText().contains("catalog batch B2, weight table v2"), 10000);
    QVERIFY(std::abs(wv->maxDifference() - 0.05) < 1e-6);
    w.compareWithCatalog("B1");
    QTRY_VERIFY_WITH_TIMEOUT(wv->compareText().contains("catalog batch B1, weight table v1"), 10000);
    QCOMPARE(wv->maxDifference(), 0.0);
    w.compareWithCatalog("B9");
    QTRY_VERIFY_WITH_TIMEOUT(wv->compareText().contains("batch B9 has no weight table"), 10000);
  }
};

QTEST_MAIN(TestMainWindow)
#include "TestMainWindow.moc"
