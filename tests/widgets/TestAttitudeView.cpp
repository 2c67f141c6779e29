// SPDX-License-Identifier: GPL-3.0-or-later
// The attitude view offscreen: the artificial horizon moves with pitch and
// turns with roll, the compass needles point at their headings, the tables
// show the snapshot's numbers under headers with units, the status line
// says when the stream has no AHRS, the distribution names the best board.
#include <QComboBox>
#include <QImage>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <algorithm>
#include <cmath>

#include "attitude/AttitudeIndicator.h"
#include "attitude/AttitudeView.h"
#include "attitude/Compass.h"
#include "plot/ChartsCurvePlot.h"
#include "plot/CurvePlot.h"

using namespace rimu::widgets;

namespace {
QImage render(QWidget& w) {
  QImage img(w.size(), QImage::Format_ARGB32);
  img.fill(Qt::black);
  w.render(&img);
  return img;
}
bool isSky(const QImage& img, QPointF p) {
  const QColor c = img.pixelColor(p.toPoint());
  return c.blue() > 150 && c.red() < 100;
}
bool isGround(const QImage& img, QPointF p) {
  const QColor c = img.pixelColor(p.toPoint());
  return c.red() > 100 && c.blue() < 80;
}
bool isColor(const QImage& img, QPointF p, const QColor& want) {
  const QColor c = img.pixelColor(p.toPoint());
  return std::abs(c.red() - want.red()) < 40 && std::abs(c.green() - want.green()) < 40 &&
         std::abs(c.blue() - want.blue()) < 40;
}

AttitudeSnapshot sample() {
  AttitudeSnapshot s;
  s.version = 7;
  s.source = "fused";
  s.sources = {"fused", "b1", "b2", "stim"};
  s.have_data = s.have_ahrs = s.initialised = true;
  s.est_deg = {45, 2, -3};
  s.ref_deg = {44.5, 2.1, -3.1};
  s.stats[0] = {500, 0.321, -0.25, 0.2, 0.9};
  s.stats[1] = {500, 0.123, 0.01, 0.12, 0.4};
  s.stats[2] = {500, 0.234, -0.02, 0.23, 0.7};
  s.trend_est_mdegps = {1.5, 0.2, -0.3};
  s.trend_ref_mdegps = {1.25, 0.1, -0.2};
  s.heading_offset_deg = -0.25;
  s.kept_s = 10;
  for (int i = 0; i < 500; ++i) {
    s.plot_t_s.push_back(i * 0.02);
    for (size_t k = 0; k < 3; ++k) {
      s.plot_est_deg[k].push_back(s.est_deg[k]);
      s.plot_ref_deg[k].push_back(s.ref_deg[k]);
      s.plot_diff_deg[k].push_back(s.est_deg[k] - s.ref_deg[k]);
    }
  }
  rimu::attitude::WindowStats w;
  w.t0_s = 0;
  w.t1_s = 10;
  w.d = {500, 0.3, -0.256, 0.111, 0.9};
  for (auto& v : s.windows) v = {w};
  for (auto kind : {AttitudeSnapshot::Distribution::Weighted, AttitudeSnapshot::Distribution::Mean,
                    AttitudeSnapshot::Distribution::BestBoard}) {
    AttitudeSnapshot::Distribution d;
    d.kind = kind;
    d.stats = s.stats;
    d.stats[0].rmse = kind == AttitudeSnapshot::Distribution::BestBoard ? 0.777 : 0.321;
    for (auto& v : d.density_pct) v.assign(41, 100.0 / 41);
    s.distributions.push_back(d);
  }
  for (auto& c : s.bin_center_deg)
    for (int i = 0; i < 41; ++i) c.push_back(-1 + (i + 0.5) * 2 / 41.0);
  s.best_board = "b2";
  s.best_by_noise = true;
  s.best_arw_deg_rth = 0.152;
  return s;
}
}  // namespace

class TestAttitudeView : public QObject {
  Q_OBJECT

 private slots:
  void horizonMovesWithPitchAndRoll() {
    AttitudeIndicator ind;
    ind.resize(200, 200);
    const QPointF c(100, 100);
    const double ppd = ind.pixelsPerDegree();
    QVERIFY(ppd > 3);
    ind.setAttitude(0, 0);
    QImage img = render(ind);
    // 7.5 deg: between the ladder's 5 and 10 deg lines.
    const QPointF below = c + QPointF(0, 7.5 * ppd), above = c - QPointF(0, 7.5 * ppd);
    QVERIFY(isGround(img, below));
    QVERIFY(isSky(img, above));
    // Nose up 10 deg: the horizon goes down by 10 deg of pixels.
    ind.setAttitude(10, 0);
    img = render(ind);
    QVERIFY(isSky(img, below));
    QVERIFY(isGround(img, c + QPointF(0, 17.5 * ppd)));
    // Nose down: the point above the centre is ground now.
    ind.setAttitude(-10, 0);
    img = render(ind);
    QVERIFY(isGround(img, above));
    // Right wing down 30 deg: the horizon rises on the right, falls on the left.
    const QPointF right = c + QPointF(50, -10), left = c + QPointF(-50, 10);
    ind.setAttitude(0, 0);
    img = render(ind);
    QVERIFY(isSky(img, right));
    QVERIFY(isGround(img, left));
    ind.setAttitude(0, 30);
    img = render(ind);
    QVERIFY(isGround(img, right));
    QVERIFY(isSky(img, left));
    // No attitude: neither sky nor ground.
    ind.setAttitude(kNoAngle, kNoAngle);
    img = render(ind);
    QVERIFY(!isSky(img, above) && !isGround(img, below));
  }

  void compassNeedlesPointAtTheirHeadings() {
    Compass c;
    c.resize(220, 238);
    c.setHeading(90, 200);
    QImage img = render(c);
    QVERIFY(isColor(img, c.pointAt(90, 0.6), Compass::needleColor()));
    QVERIFY(!isColor(img, c.pointAt(0, 0.6), Compass::needleColor()));
    QVERIFY(isColor(img, c.pointAt(200, 0.62), Compass::referenceColor()) ||
            isColor(img, c.pointAt(200, 0.55), Compass::referenceColor()));
    c.setHeading(-90);  // west, and no reference
    img = render(c);
    QVERIFY(isColor(img, c.pointAt(270, 0.6), Compass::needleColor()));
    QVERIFY(!isColor(img, c.pointAt(90, 0.6), Compass::needleColor()));
    QVERIFY(!isColor(img, c.pointAt(200, 0.6), Compass::referenceColor()));
  }

  void tablesShowTheNumbersWithUnits() {
    AttitudeView v;
    v.resize(1400, 900);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.showSnapshot(sample());
    QTableWidget* t = v.statsTable();
    QCOMPARE(t->horizontalHeaderItem(1)->text(), QString("RMSE [deg]"));
    QCOMPARE(t->horizontalHeaderItem(5)->text(), QString("trend ESKF [mdeg/s]"));
    QCOMPARE(t->verticalHeaderItem(0)->text(), QString("Heading"));
    QCOMPARE(t->item(0, 0)->text(), QString("500"));
    QCOMPARE(t->item(0, 1)->text(), QString("0.321"));
    QCOMPARE(t->item(1, 1)->text(), QString("0.123"));
    QCOMPARE(t->item(2, 3)->text(), QString("0.230"));
    QCOMPARE(t->item(0, 5)->text(), QString("1.50"));
    QCOMPARE(t->item(0, 6)->text(), QString("1.25"));
    QVERIFY2(v.offsetText().contains("-0.250 deg"), qPrintable(v.offsetText()));
    QCOMPARE(v.windowsTable()->rowCount(), 1);
    QCOMPARE(v.windowsTable()->item(0, 1)->text(), QString("-0.256"));
    QCOMPARE(v.windowsTable()->horizontalHeaderItem(2)->text(), QString("heading STD [deg]"));
    QCOMPARE(v.distributionTable()->rowCount(), 3);
    QCOMPARE(v.distributionTable()->verticalHeaderItem(2)->text(), QString("b2 (best board)"));
    QCOMPARE(v.distributionTable()->item(2, 1)->text(), QString("0.777"));
    QVERIFY2(v.bestBoardText().contains("b2") && v.bestBoardText().contains("0.152"),
             qPrintable(v.bestBoardText()));
    QCOMPARE(v.distributionPlot()->curveCount(), 3);
    for (int k = 0; k < 3; ++k) QCOMPARE(v.anglePlot(k)->curveCount(), 2);
    QCOMPARE(v.differencePlot()->curveCount(), 3);
    QVERIFY2(v.statusText().startsWith("fused against the AHRS: 500 samples"),
             qPrintable(v.statusText()));
    // The instruments got the estimate.
    QCOMPARE(v.indicator()->pitch(), 2.0);
    QCOMPARE(v.indicator()->roll(), -3.0);
    QCOMPARE(v.compass()->heading(), 45.0);
    QCOMPARE(v.compass()->referenceHeading(), 44.5);
    // The source selector offers what the stream has.
    auto* src = v.findChild<QComboBox*>("source");
    QCOMPARE(src->count(), 4);
    QCOMPARE(src->itemData(3).toString(), QString("stim"));

    // Export of a plot (PNG and SVG) as in every view.
    QTemporaryDir dir;
    QString err;
    QVERIFY2(v.differencePlot()->exportTo(dir.filePath("d.png"), &err), qPrintable(err));
    QVERIFY2(v.anglePlot(0)->exportTo(dir.filePath("h.svg"), &err), qPrintable(err));
    QVERIFY(QImage(dir.filePath("d.png")).width() > 100);
  }

  // The heading plot shows one turn of the compass, the same window for both
  // traces: a turn past the window's edge leaves the plot at one edge and
  // comes back at the other, never a line across the plot.
  void headingWrapBreaksTheCurveAtTheEdges() {
    AttitudeView v;
    AttitudeSnapshot s = sample();
    s.version = 9;
    const double n = double(s.plot_t_s.size() - 1);
    for (size_t i = 0; i < s.plot_t_s.size(); ++i) {
      // est: 90° → 400° (= 40°), rising through north; ref 1° behind it.
      s.plot_est_deg[0][i] = 90 + 310.0 * double(i) / n;
      s.plot_ref_deg[0][i] = s.plot_est_deg[0][i] - 1;
    }
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.showSnapshot(s);
    QCOMPARE(v.headingWindowStart(), 0.0);  // mostly the southern half: 0..360
    auto* plot = qobject_cast<rimu::widgets::ChartsCurvePlot*>(v.anglePlot(0));
    QVERIFY(plot);
    const auto lines = plot->drawnLines();
    QCOMPARE(lines.size(), size_t(4));  // two runs for each of the two curves
    for (const auto& run : lines)
      for (size_t i = 0; i < run.size(); ++i) {
        QVERIFY(run[i].y() >= 0 && run[i].y() <= 360);
        if (i > 0) QVERIFY2(std::abs(run[i].y() - run[i - 1].y()) < 1, "a jump inside a run");
      }
    // The runs end and start on the edges, at the instant of the crossing.
    QCOMPARE(lines[0].back().y(), 360.0);
    QCOMPARE(lines[1].front().y(), 0.0);
    QCOMPARE(lines[0].back().x(), lines[1].front().x());
    QVERIFY(std::abs(lines[0].back().x() - 270.0 / 310 * 9.98) < 0.03);
    QCOMPARE(lines[2].back().y(), 360.0);
    QCOMPARE(lines[3].front().y(), 0.0);
    QCOMPARE(plot->legendEntries().size(), 2);
    double x0, x1, y0, y1;
    plot->range(x0, x1, y0, y1);
    QCOMPARE(y0, 0.0);  // the whole rose
    QCOMPARE(y1, 360.0);
  }

  // Issue 17 item 4: near north the ESKF reads -0.2° and the AHRS +0.1°; on
  // a 0..360 axis one was drawn at 359.8 and the other at 0.1. Both are
  // wrapped into the same window, centred on north: side by side around 0.
  void nearNorthBothTracesMeetAroundZero() {
    AttitudeView v;
    AttitudeSnapshot s = sample();
    s.version = 10;
    for (size_t i = 0; i < s.plot_t_s.size(); ++i) {
      s.plot_est_deg[0][i] = -0.2 + 0.05 * std::sin(double(i) * 0.1);
      s.plot_ref_deg[0][i] = 0.1 + 0.05 * std::cos(double(i) * 0.1);
    }
    s.est_deg[0] = -0.2;
    s.ref_deg[0] = 0.1;
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.showSnapshot(s);
    QCOMPARE(v.headingWindowStart(), -180.0);
    auto* plot = qobject_cast<rimu::widgets::ChartsCurvePlot*>(v.anglePlot(0));
    const auto lines = plot->drawnLines();
    QCOMPARE(lines.size(), size_t(2));  // no wrap: one run per trace
    for (const auto& run : lines)
      for (const QPointF& p : run)
        QVERIFY2(std::abs(p.y()) < 1, qPrintable(QString::number(p.y())));
    double x0, x1, y0, y1;
    plot->range(x0, x1, y0, y1);
    QCOMPARE(y0, -180.0);
    QCOMPARE(y1, 180.0);
  }

  // Issue 17 item 4: the pitch and roll plots fitted the ESKF only (the
  // dashed AHRS trace counted as a guide), leaving the AHRS off the plot.
  void pitchAndRollFitBothTraces() {
    AttitudeView v;
    AttitudeSnapshot s = sample();
    s.version = 11;
    for (size_t i = 0; i < s.plot_t_s.size(); ++i) {
      s.plot_est_deg[1][i] = 2 + 0.01 * double(i % 7);
      s.plot_ref_deg[1][i] = 6 + 0.01 * double(i % 5);  // 4° above the estimate
      s.plot_est_deg[2][i] = -3 + 0.01 * double(i % 3);
      s.plot_ref_deg[2][i] = -9;
    }
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.showSnapshot(s);
    for (int k : {1, 2}) {
      double x0, x1, y0, y1;
      v.anglePlot(k)->range(x0, x1, y0, y1);
      const auto [lo, hi] =
          std::minmax_element(s.plot_ref_deg[size_t(k)].begin(), s.plot_ref_deg[size_t(k)].end());
      const auto [elo, ehi] =
          std::minmax_element(s.plot_est_deg[size_t(k)].begin(), s.plot_est_deg[size_t(k)].end());
      QVERIFY2(y0 <= std::min(*lo, *elo) && y1 >= std::max(*hi, *ehi),
               qPrintable(QString("plot %1: %2..%3").arg(k).arg(y0).arg(y1)));
    }
  }

  // Issue 17 item 4: the status line says the weights the fused filter uses,
  // in the words of the device panel, translated when equal.
  void statusSaysWhichWeights() {
    AttitudeView v;
    AttitudeSnapshot s = sample();
    s.fused = true;
    s.version = 12;
    v.showSnapshot(s);
    QVERIFY2(v.statusText().endsWith("Fused with equal weights (no weight table yet)."),
             qPrintable(v.statusText()));
    s.weights = "weights view table (inverse-variance)";
    s.version = 13;
    v.showSnapshot(s);
    QVERIFY2(v.statusText().endsWith("Fused with weights view table (inverse-variance)."),
             qPrintable(v.statusText()));
  }

  // Issue 17 item 4: opening the tab widened the window: the delay note and a
  // long calibration name made the view's minimum width grow with the text.
  void longTextsDoNotWidenTheView() {
    AttitudeView v;
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.showSnapshot(AttitudeSnapshot{});
    const int before = v.minimumSizeHint().width();
    AttitudeSnapshot s = sample();
    s.align_time = true;
    s.ref_delay_s = 0.0803;
    s.align_note =
        "cross-correlation of the angle rates over the last 120 s, a note long enough to be a "
        "whole sentence about how the delay was found and what it means for the comparison";
    s.mag_cal = "cube7-bench-2026-12-23-magnetometer-calibration-after-the-long-flight.json";
    s.est_deg = {359.99, -12.345, -123.456};
    s.ref_deg = {0.01, -12.3, -123.4};
    s.bias_dps = {-0.1234, 0.5678, -0.9012};
    v.showSnapshot(s);
    QCoreApplication::processEvents();
    QVERIFY2(v.minimumSizeHint().width() <= before,
             qPrintable(QString("%1 -> %2").arg(before).arg(v.minimumSizeHint().width())));
  }

  // A zoom the user made survives the next snapshots (the plots do not jump
  // back once a second); fitting again follows the data again.
  void aZoomSurvivesNewSnapshots() {
    AttitudeView v;
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    AttitudeSnapshot s = sample();
    v.showSnapshot(s);
    CurvePlot* pitch = v.anglePlot(1);
    pitch->setRange(2, 4, 1.5, 2.5);  // as a rubber-band zoom does
    for (double& t : s.plot_t_s) t += 100;
    s.version = 8;
    v.showSnapshot(s);
    double x0, x1, y0, y1;
    pitch->range(x0, x1, y0, y1);
    QCOMPARE(x0, 2.0);
    QCOMPARE(x1, 4.0);
    pitch->fitRange();
    s.version = 9;
    v.showSnapshot(s);
    pitch->range(x0, x1, y0, y1);
    QVERIFY2(x0 >= 90 && x1 >= 109, qPrintable(QString("%1 %2").arg(x0).arg(x1)));
  }

  void smoothingIsOfferedForAReplay() {
    AttitudeView v;
    v.resize(1200, 800);
    auto* button = v.findChild<QPushButton*>("smooth");
    QVERIFY(button);
    QSignalSpy spy(&v, &AttitudeView::smoothRequested);
    AttitudeSnapshot s;
    s.version = 1;
    v.showSnapshot(s);  // a live source: nothing to smooth
    QVERIFY(!button->isEnabled());
    QVERIFY(v.smoothedText().isEmpty());
    s.version = 2;
    s.replay = true;
    v.showSnapshot(s);
    QVERIFY(button->isEnabled());
    QTest::mouseClick(button, Qt::LeftButton);
    QCOMPARE(spy.count(), 1);
    s.version = 3;
    s.smoothed.state = SmoothedReplay::Running;
    s.smoothed.file = "/data/run 3/flight.rimu";
    v.showSnapshot(s);
    QVERIFY(!button->isEnabled());  // one job at a time
    QCOMPARE(v.smoothedText(), QStringLiteral("Smoothing flight.rimu…"));
    s.version = 4;
    s.smoothed.state = SmoothedReplay::Done;
    s.smoothed.pairs = 6789;
    s.smoothed.smoothed = {
        {{.n = 6789, .rmse = 1.593}, {.n = 6789, .rmse = 0.548}, {.n = 6789, .rmse = 0.786}}};
    s.smoothed.online = {
        {{.n = 6789, .rmse = 1.687}, {.n = 6789, .rmse = 0.585}, {.n = 6789, .rmse = 0.789}}};
    v.showSnapshot(s);
    QVERIFY(button->isEnabled());
    const QString done = v.smoothedText();
    QVERIFY2(done.contains("flight.rimu") && done.contains("6789") &&
                 done.contains("smoothed heading 1.593°, pitch 0.548°, roll 0.786°") &&
                 done.contains("online heading 1.687°, pitch 0.585°, roll 0.789°"),
             qPrintable(done));
    s.version = 5;
    s.smoothed.state = SmoothedReplay::Failed;
    s.smoothed.message = "the recording has no AHRS reference to compare with";
    v.showSnapshot(s);
    QVERIFY(v.smoothedText().contains("failed: the recording has no AHRS"));
    QVERIFY(v.findChild<QLabel*>("smoothed")->styleSheet().contains("#b00000"));
  }

  void statusSaysWhenThereIsNoAhrs() {
    AttitudeView v;
    AttitudeSnapshot s;
    s.version = 1;
    v.showSnapshot(s);
    QVERIFY2(v.statusText().startsWith("Waiting for data"), qPrintable(v.statusText()));
    s.version = 2;
    s.source = "b3";
    s.have_data = s.initialised = true;
    s.have_ahrs = false;
    v.showSnapshot(s);
    QVERIFY2(v.statusText().startsWith("No AHRS in the stream: the b3 estimate runs"),
             qPrintable(v.statusText()));
    QCOMPARE(v.statsTable()->item(0, 1)->text(), QString("–"));
    QCOMPARE(v.differencePlot()->curveCount(), 0);
    s.version = 3;
    s.source_missing = true;
    v.showSnapshot(s);
    QVERIFY(v.statusText().startsWith("Source b3 is not in the stream"));
  }

  void requestsFollowTheControls() {
    AttitudeView v;
    AttitudeSnapshot s;
    s.version = 1;
    s.sources = {"fused", "b1", "b2"};
    v.showSnapshot(s);
    QSignalSpy spy(&v, &AttitudeView::requestChanged);
    auto* src = v.findChild<QComboBox*>("source");
    src->setCurrentIndex(2);
    emit src->activated(2);
    QCOMPARE(spy.count(), 1);
    const auto r = spy.at(0).at(0).value<AttitudeRequest>();
    QCOMPARE(r.source, std::string("b2"));
    QVERIFY(std::isnan(r.latitude_deg));  // "unknown" by default
    QCOMPARE(v.request().source, std::string("b2"));
    QSignalSpy reset(&v, &AttitudeView::resetRequested);
    QTest::mouseClick(v.findChild<QWidget*>("reset"), Qt::LeftButton);
    QCOMPARE(reset.count(), 1);
  }
};

QTEST_MAIN(TestAttitudeView)
#include "TestAttitudeView.moc"
