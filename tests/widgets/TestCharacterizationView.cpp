// SPDX-License-Identifier: GPL-3.0-or-later
// The characterization view over synthetic snapshots: curves per board and
// axis with bands (the slope fit itself: tests/core/allan/TestSlopeFit), a drag
// of a marker moves its fit region and updates the read-out table, the
// parameter table is in display units, progress/ETA and the warm-up
// indicator say what the snapshot says, start/stop are requested.
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "allan/CharacterizationView.h"
#include "ModelCurve.h"
#include "allan/SlopeFit.h"
#include "plot/CurvePlot.h"

using namespace rimu;
using namespace rimu::widgets;

namespace {
using test::modelCurve;

CharacterizationSnapshot snapshot() {
  CharacterizationSnapshot s;
  s.phase = CharacterizationSnapshot::Phase::Measuring;
  s.duration_s = 7200;
  s.measured_s = 1800;
  s.fraction = 0.25;
  s.remaining_s = 5400;
  s.speed = 60;  // ETA 90 s
  s.warmup_s = 900;
  for (int b = 1; b <= 2; ++b)
    for (const char* sensor : {"gyr", "acc"})
      for (const char* axis : {"x", "y", "z"}) {
        s.channels.push_back("b" + std::to_string(b) + "." + sensor + "." + axis);
        s.curves.push_back(modelCurve(1e-4 * b, 1e-5, 1e-7));
        auto p = allan::estimateNoiseParams(s.curves.back(), std::string(sensor) == "acc"
                                                                 ? allan::SensorKind::Accel
                                                                 : allan::SensorKind::Gyro);
        s.params.emplace_back(p ? std::optional(*p) : std::nullopt);
      }
  s.temp_t_s = {0, 10, 20};
  s.temp_degC = {{30, 31, 31.1}, {29, 30, 30.2}};
  s.drift_degC_per_min = {0.01, 0.2};
  s.settled_degC = {31, std::nan("")};
  s.version = 1;
  return s;
}
}  // namespace

class TestCharacterizationView : public QObject {
  Q_OBJECT
 private slots:
  void showsCurvesMarkersAndTables() {
    CharacterizationView v;
    v.resize(1400, 900);
    v.show();
    v.showSnapshot(snapshot());
    // gyr x of two boards, with the four marker lines of the marker channel.
    QCOMPARE(v.allanPlot()->curveCount(), 2 + 4);
    QCOMPARE(v.markerChannel(), QString("b1.gyr.x"));
    // The N read-out at its default region is close to the model's N (1e-4
    // rad/s/sqrt(Hz) = 0.344 deg/sqrt(h)), in display units.
    const allan::SlopeFitResult n = v.markerFit(allan::Term::N);
    QVERIFY(n.ok);
    const QString shown = v.markerTable()->item(1, 3)->text();
    QCOMPARE(v.markerTable()->item(1, 5)->text(), QString("deg/sqrt(h)"));
    QVERIFY2(std::abs(shown.toDouble() - n.value_si * 60 * 180 / M_PI) < 0.01, qPrintable(shown));
    // Parameter table: the gyro channels of both boards, N in deg/sqrt(h).
    QTableWidget* t = v.parameterTable();
    QCOMPARE(t->rowCount(), 6);
    QVERIFY(t->horizontalHeaderItem(1)->text().contains("deg/sqrt(h)"));
    const double n1 = t->item(0, 1)->text().toDouble();
    QVERIFY2(std::abs(n1 / (1e-4 * 60 * 180 / M_PI) - 1) < 0.05, qPrintable(t->item(0, 1)->text()));
    QVERIFY(t->item(0, 2)->text().startsWith('['));
    v.setSensor("acc");
    QVERIFY(t->horizontalHeaderItem(1)->text().contains("m/s/sqrt(h)"));
    QCOMPARE(v.markerChannel(), QString("b1.acc.x"));
    // Progress, ETA at the measured speed, warm-up indicator.
    QVERIFY2(v.progressText().contains("25.0") && v.progressText().contains("90 s"),
             qPrintable(v.progressText()));
    QVERIFY(v.warmupText().contains("Settled"));
    QVERIFY(v.warmupText().contains("green") && v.warmupText().contains("#c06000"));
    QCOMPARE(v.temperaturePlot()->curveCount(), 2 + 2);  // two boards, b1's band
    QTemporaryDir dir;
    QVERIFY(v.allanPlot()->exportTo(dir.filePath("allan.svg")));
    QVERIFY(v.temperaturePlot()->exportTo(dir.filePath("temp.png")));
  }

  void misfitIsShownAboveTheTableAndReadoutsAreMarked() {
    // Issue 18: where the fitted model leaves the data's band the result
    // says so first, and a term taken from the read-out is marked as such.
    CharacterizationSnapshot s = snapshot();
    auto& p = *s.params[0];  // b1.gyr.x
    p.warning = "model does not fit: it leaves the data's 68.3 % band at tau = 41 .. 164 s";
    p.misfits.push_back({41, 164, 2.5, 82, "B"});
    allan::FittedParam& b = p.fit[2];
    b.source = allan::ParamSource::Readout;
    b.inconsistent = true;
    b.note = "B from the flat read-out at tau = 82 s";
    CharacterizationView v;
    v.resize(1400, 900);
    v.show();
    v.showSnapshot(s);
    QVERIFY2(v.fitWarningText().startsWith("b1.gyr.x: model does not fit"),
             qPrintable(v.fitWarningText()));
    QTableWidget* t = v.parameterTable();
    QVERIFY2(t->item(0, 3)->text().endsWith("(read-out)"), qPrintable(t->item(0, 3)->text()));
    QCOMPARE(t->item(0, 3)->toolTip(), QString("B from the flat read-out at tau = 82 s"));
    QVERIFY(!t->item(0, 1)->text().contains("read-out"));  // N still from the fit
    // The accelerometer channels fit: no warning there.
    v.setSensor("acc");
    QVERIFY(v.fitWarningText().isEmpty());
    // Warm-up that was skipped is not "settled"; no temperatures, no "no warnings".
    s.warmup_note = "warm-up skipped";
    s.temp_degC = {{std::nan(""), std::nan(""), std::nan("")}};
    s.version = 2;
    v.showSnapshot(s);
    QVERIFY2(v.warmupText().contains("Warm-up skipped"), qPrintable(v.warmupText()));
    QVERIFY(!v.warmupText().contains("Settled"));
    QVERIFY(v.temperatureWarningText().startsWith("No temperatures"));
    s.warmup_note = "not settled after 300 s: measuring anyway";
    s.version = 3;
    v.showSnapshot(s);
    QVERIFY(v.warmupText().contains("Not settled"));
    QVERIFY(v.warmupText().contains("not settled after 300 s"));
  }

  void draggingAMarkerMovesItsRegionAndTheReadout() {
    CharacterizationView v;
    v.resize(1400, 900);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    CharacterizationSnapshot s = snapshot();
    s.curves[0] = modelCurve(1e-4, 1e-5, 0);
    v.showSnapshot(s);
    CurvePlot* plot = v.allanPlot();
    v.setMarkerRegion(allan::regionAround(allan::Term::N, 20.0));  // where the floor biases N
    const allan::SlopeRegion r0 = v.markerRegion(allan::Term::N);
    const allan::SlopeFitResult f0 = v.markerFit(allan::Term::N);
    const QString before = v.markerTable()->item(1, 3)->text();
    // Drag the N read-out point from its place to tau = 0.05 s.
    // The chart lays itself out in posted events: deliver them all.
    for (int i = 0; i < 3; ++i) {
      QCoreApplication::sendPostedEvents();
      QCoreApplication::processEvents();
    }
    const QPointF from = plot->toWidget(r0.center_s(), allan::lineAt(f0, r0.center_s()));
    const QPointF to = plot->toWidget(0.05, allan::lineAt(f0, 0.05));
    QWidget* vp = plot->childAt(from.toPoint());
    QVERIFY2(vp, qPrintable(QStringLiteral("%1,%2").arg(from.x()).arg(from.y())));
    const QPoint a = vp->mapFrom(plot, from.toPoint()), b = vp->mapFrom(plot, to.toPoint());
    QTest::mousePress(vp, Qt::LeftButton, {}, a);
    QTest::mouseMove(vp, b);
    QTest::mouseRelease(vp, Qt::LeftButton, {}, b);
    const allan::SlopeRegion r1 = v.markerRegion(allan::Term::N);
    QVERIFY2(std::abs(std::log(r1.center_s() / 0.05)) < 0.2,
             qPrintable(QString::number(r1.center_s())));
    // Far from the flicker floor the N read-out is closer to the model's N.
    const allan::SlopeFitResult f1 = v.markerFit(allan::Term::N);
    QVERIFY(std::abs(f1.value_si - 1e-4) < std::abs(f0.value_si - 1e-4));
    QVERIFY(v.markerTable()->item(1, 3)->text() != before);
    QVERIFY2(v.markerTable()->item(1, 2)->text().startsWith("0.02"),
             qPrintable(v.markerTable()->item(1, 2)->text()));
    // Another channel keeps its own default region.
    v.setMarkerChannel("b2.gyr.x");
    QVERIFY(std::abs(v.markerRegion(allan::Term::N).center_s() - 0.05) > 0.01);
  }

  // Issue 17 item 1: during the warm-up the runner's snapshot names every
  // channel (from DEVICE_INFO) but holds no curve and no fit yet; the marker
  // channel box lists the names at once, and the view indexed the empty
  // curves with the chosen channel (SIGSEGV in refreshCurves() from
  // MainWindow::tick with "Skip warm-up" off). Then the first curves arrive.
  void warmUpSnapshotWithChannelsButNoCurves() {
    CharacterizationView v;
    v.resize(1400, 900);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    CharacterizationSnapshot warm = snapshot();
    warm.phase = CharacterizationSnapshot::Phase::WarmingUp;
    warm.measured_s = 0;
    warm.fraction = 0;
    warm.curves.clear();
    warm.params.clear();
    warm.settled_degC = {std::nan(""), std::nan("")};
    v.showSnapshot(warm);
    QCOMPARE(v.markerChannel(), QString("b1.gyr.x"));  // the names are there
    QCOMPARE(v.allanPlot()->curveCount(), 0);
    QVERIFY(!v.markerFit(allan::Term::N).ok);
    QCOMPARE(v.markerTable()->item(1, 3)->text(), QString("no points"));
    QCOMPARE(v.parameterTable()->rowCount(), 6);
    QCOMPARE(v.parameterTable()->item(0, 1)->text(), QString("n/d"));
    QCOMPARE(v.parameterTable()->item(0, 2)->text(), QString("no fit yet"));
    QVERIFY(v.progressText().startsWith("Warming up"));
    // The user looks at another axis and sensor meanwhile.
    v.setAxis("y");
    v.setSensor("acc");
    v.setSensor("gyr");
    v.setAxis("x");
    // Curves for part of the channels only (a snapshot between two fits).
    CharacterizationSnapshot part = snapshot();
    part.curves.resize(2);
    part.params.clear();
    part.version = 2;
    v.showSnapshot(part);
    QCOMPARE(v.allanPlot()->curveCount(), 1 + 4);  // b1.gyr.x and its markers
    v.setMarkerChannel("b2.gyr.x");                // listed, no curve yet
    QVERIFY(!v.markerFit(allan::Term::N).ok);
    // Then the measurement: every curve.
    CharacterizationSnapshot full = snapshot();
    full.version = 3;
    v.showSnapshot(full);
    QCOMPARE(v.allanPlot()->curveCount(), 2 + 4);
    QVERIFY(v.markerFit(allan::Term::N).ok);
  }

  void startAndStopAreRequested() {
    CharacterizationView v;
    QSignalSpy start(&v, &CharacterizationView::startRequested);
    QSignalSpy stop(&v, &CharacterizationView::stopRequested);
    auto* startBtn = v.findChild<QPushButton*>("start");
    auto* stopBtn = v.findChild<QPushButton*>("stop");
    QVERIFY(startBtn->isEnabled() && !stopBtn->isEnabled());
    startBtn->click();
    QCOMPARE(start.count(), 1);
    QCOMPARE(start.at(0).at(0).value<CharacterizationRequest>().duration_s, 48 * 3600.0);
    v.showSnapshot(snapshot());  // measuring
    QVERIFY(!startBtn->isEnabled() && stopBtn->isEnabled());
    stopBtn->click();
    QCOMPARE(stop.count(), 1);
    CharacterizationSnapshot failed;
    failed.phase = CharacterizationSnapshot::Phase::Failed;
    failed.error = "the board count changed";
    failed.version = 2;
    v.showSnapshot(failed);
    QVERIFY(v.progressText().contains("board count"));
    QVERIFY(startBtn->isEnabled());
  }
};

QTEST_MAIN(TestCharacterizationView)
#include "TestCharacterizationView.moc"
