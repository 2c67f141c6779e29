// SPDX-License-Identifier: GPL-3.0-or-later
// ChartsCurvePlot: log axes read 10⁻², 10⁻¹, 1, 10 … in full even in a
// narrow plot (the labels drawn in the chart's scene are the whole text);
// linear axes land on round numbers; a user's zoom survives new curves and
// new axis titles until "fit".
#include <algorithm>
#include <QGraphicsTextItem>
#include <QGraphicsView>
#include <QTest>
#include <cmath>
#include <limits>

#include "plot/ChartsCurvePlot.h"

using namespace rimu::widgets;

namespace {
// An Allan-like curve: slope -1/2 from tau 0.01 s to 1000 s.
CurvePlot::Curve allanCurve() {
  CurvePlot::Curve c;
  c.name = "b1.gyr.x";
  c.color = Qt::red;
  for (double tau = 0.01; tau <= 1000.0 * 1.0001; tau *= 2) {
    c.x.push_back(tau);
    c.y.push_back(1e-4 / std::sqrt(tau));
  }
  return c;
}

// Every text the chart's scene draws (axis labels among them).
QStringList sceneTexts(const QWidget& plot) {
  QStringList out;
  auto* view = plot.findChild<QGraphicsView*>();
  if (!view || !view->scene()) return out;
  for (QGraphicsItem* it : view->scene()->items())
    if (auto* t = dynamic_cast<QGraphicsTextItem*>(it); t && t->isVisible())
      out << t->toPlainText();
  return out;
}
}  // namespace

class TestChartsCurvePlot : public QObject {
  Q_OBJECT
 private slots:
  void logTickLabelsAreWholeNumbersWithSuperscripts() {
    QCOMPARE(logTickLabel(1, -2), QString("10⁻²"));
    QCOMPARE(logTickLabel(1, -1), QString("10⁻¹"));
    QCOMPARE(logTickLabel(1, 0), QString("1"));
    QCOMPARE(logTickLabel(1, 1), QString("10"));
    QCOMPARE(logTickLabel(1, 2), QString("10²"));
    QCOMPARE(logTickLabel(1, -12), QString("10⁻¹²"));
    QCOMPARE(logTickLabel(2, -3), QString("2·10⁻³"));
    QCOMPARE(logTickLabel(5, 0), QString("5"));
    QCOMPARE(logTickLabel(2, 1), QString("20"));
  }

  void aNarrowLogPlotShowsFullDecadeLabels() {
    ChartsCurvePlot plot;
    plot.resize(420, 320);  // the characterization view's narrowest Allan plot
    plot.setAxes("τ [s]", CurvePlot::Scale::Log, "Allan deviation", CurvePlot::Scale::Log);
    plot.setCurves({allanCurve()});
    plot.show();
    QVERIFY(QTest::qWaitForWindowExposed(&plot));
    double x0, x1, y0, y1;
    plot.range(x0, x1, y0, y1);
    QCOMPARE(x0, 0.01);  // whole decades around the data
    QVERIFY(std::abs(x1 / 1000 - 1) < 1e-9 || std::abs(x1 / 10000 - 1) < 1e-9);
    const QStringList x = plot.tickLabels(Qt::Horizontal);
    QVERIFY2(x.size() >= 3, qPrintable(x.join(' ')));
    // Every label is a decade, in order (every other one if crowded).
    const QStringList decades = {"10⁻²", "10⁻¹", "1", "10", "10²", "10³", "10⁴"};
    int last = -1;
    for (const QString& l : x) {
      const int i = int(decades.indexOf(l));
      QVERIFY2(i > last, qPrintable(x.join(' ')));
      last = i;
    }
    QVERIFY(x.contains("1"));
    const QStringList y = plot.tickLabels(Qt::Vertical);
    QVERIFY2(y.contains("10⁻⁴") || y.contains("10⁻⁵"), qPrintable(y.join(' ')));
    // What the scene draws is the whole label, never an elided one.
    // The scene lays the labels out in posted events: wait until it has.
    auto allDrawn = [&] {
      const QStringList d = sceneTexts(plot);
      return std::all_of(x.begin(), x.end(), [&](const QString& l) { return d.contains(l); });
    };
    QTRY_VERIFY_WITH_TIMEOUT(allDrawn(), 10000);
    const QStringList drawn = sceneTexts(plot);
    for (const QString& t : drawn) QVERIFY2(!t.contains(u'…') && !t.contains("..."), qPrintable(t));
  }

  void zoomedIntoADecadeTheTicksAre125() {
    ChartsCurvePlot plot;
    plot.resize(700, 400);
    plot.setAxes("f [Hz]", CurvePlot::Scale::Log, "ASD", CurvePlot::Scale::Log);
    plot.setCurves({allanCurve()});
    plot.show();
    QVERIFY(QTest::qWaitForWindowExposed(&plot));
    plot.setRange(1, 10, 1e-5, 1e-4);
    const QStringList x = plot.tickLabels(Qt::Horizontal);
    QCOMPARE(x, (QStringList{"1", "2", "5", "10"}));
    // A point maps to the widget and back through the log axis.
    const QPointF p = plot.toWidget(3.0, 3e-5);
    const QPointF d = plot.toData(p);
    QVERIFY2(std::abs(d.x() / 3.0 - 1) < 0.02 && std::abs(d.y() / 3e-5 - 1) < 0.02,
             qPrintable(QString("%1 %2").arg(d.x()).arg(d.y())));
  }

  void linearAxesLandOnRoundNumbers() {
    ChartsCurvePlot plot;
    plot.resize(600, 300);
    plot.setAxes("device time [s]", CurvePlot::Scale::Linear, "temperature [°C]",
                 CurvePlot::Scale::Linear);
    CurvePlot::Curve c;
    c.name = "b1";
    c.color = Qt::blue;
    c.x = {3.1, 400.7, 1253.9};
    c.y = {30.27, 35.5, 40.22};
    plot.setCurves({c});
    double x0, x1, y0, y1;
    plot.range(x0, x1, y0, y1);
    QVERIFY2(x0 <= 3.1 && x1 >= 1253.9, qPrintable(QString("%1 %2").arg(x0).arg(x1)));
    QVERIFY2(y0 <= 30.27 && y1 >= 40.22, qPrintable(QString("%1 %2").arg(y0).arg(y1)));
    // Not -56.38 … 1308: round ends.
    for (double v : {x0, x1}) QVERIFY2(std::fmod(std::abs(v), 50.0) < 1e-9, qPrintable(QString::number(v)));
    for (double v : {y0, y1}) QVERIFY2(std::fmod(std::abs(v), 1.0) < 1e-9, qPrintable(QString::number(v)));
  }

  // Found driving the station (issue 17): the attitude view's pitch axis
  // read "-2.776e-17" where it crosses 0 (ticks summed from the minimum).
  void aZeroTickReadsZero() {
    ChartsCurvePlot plot;
    plot.resize(400, 230);
    plot.setAxes("t [s]", CurvePlot::Scale::Linear, "angle [deg]", CurvePlot::Scale::Linear);
    plot.show();
    QVERIFY(QTest::qWaitForWindowExposed(&plot));
    int zeros = 0, ranges = 0;
    for (double lo : {-0.14, -0.2, -0.3, -0.06, -0.11})
      for (double hi : {0.81, 1.0, 0.6, 0.4, 0.9}) {
        CurvePlot::Curve a, b;
        a.name = "ESKF";
        a.color = Qt::blue;
        a.x = {1900, 2200};
        a.y = {hi, hi};
        b.name = "AHRS";
        b.color = Qt::red;
        b.dashed = true;
        b.x = {1900, 2200};
        b.y = {lo, lo + 0.05};
        plot.setCurves({a, b});
        QCoreApplication::processEvents();
        const QStringList texts = sceneTexts(plot);
        ++ranges;
        for (const QString& t : texts) {
          QVERIFY2(!t.contains("e-"), qPrintable(QString("%1..%2: %3").arg(lo).arg(hi).arg(texts.join(" | "))));
          zeros += t == "0";
        }
      }
    QCOMPARE(zeros, ranges);  // every range crosses 0, and the tick there reads 0
  }

  void aZoomSurvivesNewCurvesAndTitlesUntilFit() {
    ChartsCurvePlot plot;
    plot.resize(600, 400);
    plot.setAxes("f [Hz]", CurvePlot::Scale::Log, "ASD [deg/s/√Hz]", CurvePlot::Scale::Log);
    plot.setCurves({allanCurve()});
    plot.setRange(0.5, 20, 2e-5, 2e-4);  // as the wheel or the rubber band does
    for (int i = 0; i < 3; ++i) {  // the PSD view's refreshes
      plot.setAxes("f [Hz]", CurvePlot::Scale::Log, "ASD [mg/√Hz]", CurvePlot::Scale::Log);
      plot.setCurves({allanCurve()});
    }
    double x0, x1, y0, y1;
    plot.range(x0, x1, y0, y1);
    QVERIFY2(std::abs(x0 / 0.5 - 1) < 1e-9 && std::abs(x1 / 20 - 1) < 1e-9,
             qPrintable(QString("%1 %2").arg(x0).arg(x1)));
    QVERIFY(std::abs(y0 / 2e-5 - 1) < 1e-9 && std::abs(y1 / 2e-4 - 1) < 1e-9);
    plot.fitRange();
    plot.range(x0, x1, y0, y1);
    QCOMPARE(x0, 0.01);
    // Changing a scale is a new plot: fitted again.
    plot.setRange(0.5, 20, 2e-5, 2e-4);
    plot.setAxes("f [Hz]", CurvePlot::Scale::Linear, "ASD", CurvePlot::Scale::Log);
    plot.setCurves({allanCurve()});
    plot.range(x0, x1, y0, y1);
    QVERIFY2(x0 <= 0.01 && x1 >= 655, qPrintable(QString("%1 %2").arg(x0).arg(x1)));
  }


  // A NaN breaks a curve into runs: no line is drawn across the gap, and the
  // curve keeps one legend entry.
  void aNanBreaksTheCurveWithOneLegendEntry() {
    ChartsCurvePlot plot;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CurvePlot::Curve c{"heading", Qt::red, {0, 1, 2, 2, 3, 4}, {10, 20, 30, nan, 5, 6}, {}, {}};
    CurvePlot::Curve d{"reference", Qt::blue, {0, 4}, {1, 2}, {}, {}};
    plot.setCurves({c, d});
    plot.show();  // the legend lays its markers out once shown
    QVERIFY(QTest::qWaitForWindowExposed(&plot));
    const auto lines = plot.drawnLines();
    QCOMPARE(lines.size(), size_t(3));
    QCOMPARE(lines[0].size(), size_t(3));
    QCOMPARE(lines[0].back(), QPointF(2, 30));
    QCOMPARE(lines[1].size(), size_t(2));
    QCOMPARE(lines[1].front(), QPointF(3, 5));
    QCOMPARE(lines[2].size(), size_t(2));
    QCOMPARE(plot.legendEntries(), QStringList({"heading", "reference"}));
    QCOMPARE(plot.curveCount(), 2);
    // Leading, trailing and repeated NaNs make no empty runs.
    CurvePlot::Curve e{"e", Qt::red, {0, 1, 2, 3, 4}, {nan, 1, nan, nan, 2}, {}, {}};
    plot.setCurves({e});
    QCOMPARE(plot.drawnLines().size(), size_t(2));
    QTRY_COMPARE(plot.legendEntries(), QStringList({"e"}));
  }
};

QTEST_MAIN(TestChartsCurvePlot)
#include "TestChartsCurvePlot.moc"
