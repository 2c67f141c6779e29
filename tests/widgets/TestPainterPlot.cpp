// SPDX-License-Identifier: GPL-3.0-or-later
// PainterPlot draws bucket envelopes where the viewport says: one pixel
// column per bucket, the min..max span filled, gaps left empty; nice ticks.
#include <QApplication>
#include <QFile>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "plot/PainterPlot.h"

using namespace rimu::widgets;

namespace {
bool isRed(QRgb c) { return qRed(c) > 200 && qGreen(c) < 60 && qBlue(c) < 60; }
int redInColumn(const QImage& img, int x, int y0, int y1) {
  int n = 0;
  for (int y = y0; y <= y1; ++y) n += isRed(img.pixel(x, y));
  return n;
}
}  // namespace

class TestPainterPlot : public QObject {
  Q_OBJECT
 private slots:
  void niceTicks() {
    QCOMPARE(rimu::widgets::niceTicks(0, 10, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
    QCOMPARE(rimu::widgets::niceTicks(-0.3, 0.3, 3), (std::vector<double>{-0.2, 0, 0.2}));
    // 610 / 6 = 102 per tick at most: steps of 200, not 100.
    QCOMPARE(rimu::widgets::niceTicks(595, 1205, 6), (std::vector<double>{600, 800, 1000, 1200}));
    QVERIFY(rimu::widgets::niceTicks(1, 1, 5).empty());
    QVERIFY(rimu::widgets::niceTicks(0, std::nan(""), 5).empty());
  }

  void drawsEnvelopeColumnsAndGaps() {
    PainterPlot plot;
    plot.resize(300, 160);
    const QRect r = plot.plotRect();
    const int n = plot.bucketsWanted();
    QCOMPARE(n, r.width());  // devicePixelRatio 1 offscreen
    Envelope e;
    e.reset(10.0, 0.5, size_t(n));
    for (int i = 0; i < n / 2; ++i) e.lo[size_t(i)] = e.hi[size_t(i)] = 0.0f;
    e.lo[20] = -0.5f;  // one bucket spanning -0.5 .. 0.5
    e.hi[20] = 0.5f;
    plot.setSeries({{"s", QColor(255, 0, 0), e}});
    plot.setViewport({10.0, 10.0 + 0.5 * n, -1.0, 1.0});
    const uint64_t before = plot.paintCount();
    const QImage img = plot.grab().toImage();
    QCOMPARE(plot.paintCount(), before + 1);

    const int yZero = r.bottom() - int(std::lround(1.0 * r.height() / 2));
    // Constant part: a red pixel at y(0) within one pixel, in column 5.
    QVERIFY(redInColumn(img, r.left() + 5, yZero - 1, yZero + 1) >= 1);
    QCOMPARE(redInColumn(img, r.left() + 5, r.top(), r.bottom()), 1);
    // The min/max bucket: a vertical span of about half the plot height.
    const int span = redInColumn(img, r.left() + 20, r.top(), r.bottom());
    QVERIFY2(std::abs(span - r.height() / 2) <= 3, qPrintable(QString::number(span)));
    // The NaN half stays empty.
    QCOMPARE(redInColumn(img, r.left() + 3 * n / 4, r.top(), r.bottom()), 0);
  }

  void wheelZoomsTimeAboutTheCursorAndCtrlWheelTheValues() {
    PainterPlot plot;
    plot.resize(400, 200);
    plot.setViewport({0, 100, -1, 1});
    QSignalSpy spy(&plot, &PlotView::viewportEdited);
    const QRect r = plot.plotRect();
    const QPointF at(r.left() + r.width() * 0.25, r.center().y());  // x = 25 s
    QWheelEvent in(at, plot.mapToGlobal(at), {}, {0, 120}, Qt::NoButton, Qt::NoModifier,
                   Qt::NoScrollPhase, false);
    QApplication::sendEvent(&plot, &in);
    QCOMPARE(spy.count(), 1);
    PlotView::Viewport v = plot.viewport();
    QVERIFY(std::abs((v.x1 - v.x0) - 80) < 1e-9);     // one notch: 0.8x
    QVERIFY(std::abs(plot.xAt(at.x()) - 25) < 1e-9);  // the cursor stays on 25 s
    QCOMPARE(v.y0, -1.0);                             // values untouched
    QCOMPARE(spy.at(0).at(1).toBool(), true);
    QCOMPARE(spy.at(0).at(2).toBool(), false);
    QWheelEvent ctrl(at, plot.mapToGlobal(at), {}, {0, -120}, Qt::NoButton, Qt::ControlModifier,
                     Qt::NoScrollPhase, false);
    QApplication::sendEvent(&plot, &ctrl);
    v = plot.viewport();
    QVERIFY(std::abs((v.y1 - v.y0) - 2.5) < 1e-9);  // zoomed out 1/0.8 in value
    QVERIFY(std::abs((v.x1 - v.x0) - 80) < 1e-9);
    QCOMPARE(spy.at(1).at(2).toBool(), true);
    // Never below the smallest time span.
    for (int i = 0; i < 60; ++i) plot.zoomBy(0.5, true, false, 10, 0);
    QVERIFY(plot.viewport().x1 - plot.viewport().x0 >= PainterPlot::kMinSpan_s - 1e-12);
  }

  void dragPansAndShiftDragZoomsToTheBand() {
    PainterPlot plot;
    plot.resize(400, 200);
    plot.show();
    QVERIFY(QTest::qWaitForWindowExposed(&plot));
    plot.setViewport({0, 100, -1, 1});
    const QRect r = plot.plotRect();
    const QPoint a = r.center();
    QTest::mousePress(&plot, Qt::LeftButton, {}, a);
    QTest::mouseMove(&plot, a + QPoint(r.width() / 10, 0));
    QTest::mouseRelease(&plot, Qt::LeftButton, {}, a + QPoint(r.width() / 10, 0));
    PlotView::Viewport v = plot.viewport();
    QVERIFY2(std::abs(v.x0 + 10) < 0.6,
             qPrintable(QString::number(v.x0)));  // dragged right: earlier
    QVERIFY(std::abs(v.x1 - v.x0 - 100) < 1e-9);

    plot.setViewport({0, 100, -1, 1});
    const QPoint b0(r.left() + r.width() / 4, r.top() + r.height() / 4);
    const QPoint b1(r.left() + r.width() / 2, r.top() + r.height() / 2);
    QTest::mousePress(&plot, Qt::LeftButton, Qt::ShiftModifier, b0);
    QTest::mouseMove(&plot, b1);
    QTest::mouseRelease(&plot, Qt::LeftButton, Qt::ShiftModifier, b1);
    v = plot.viewport();
    QVERIFY2(std::abs(v.x0 - 25) < 1 && std::abs(v.x1 - 50) < 1, qPrintable(QString::number(v.x1)));
    QVERIFY2(std::abs(v.y1 - 0.5) < 0.05 && std::abs(v.y0 - 0.0) < 0.05,
             qPrintable(QString::number(v.y0)));

    QSignalSpy reset(&plot, &PlotView::resetRequested);
    QTest::mouseDClick(&plot, Qt::LeftButton, {}, a);
    QCOMPARE(reset.count(), 1);
  }

  void readoutGivesEachSeriesAtTheCursor() {
    PainterPlot plot;
    plot.resize(300, 200);
    Envelope e, f;
    e.reset(0, 1, 100);
    f.reset(0, 1, 100);
    for (size_t i = 0; i < 100; ++i) {
      e.lo[i] = e.hi[i] = float(i);
      if (i % 10 == 0) f.lo[i] = f.hi[i] = -float(i);  // sparse: one sample in ten buckets
    }
    e.lo[42] = 41.5f;
    plot.setSeries({{"a", Qt::red, e}, {"b", Qt::blue, f}});
    plot.setViewport({0, 100, -100, 100});
    const auto r = plot.readoutAt(42.5);
    QCOMPARE(int(r.size()), 2);
    QCOMPARE(r[0].name, QString("a"));
    QCOMPARE(r[0].lo, 41.5);
    QCOMPARE(r[0].hi, 42.0);
    QCOMPARE(r[1].lo, -40.0);  // nearest filled bucket of the sparse series
    QVERIFY(std::isnan(plot.readoutAt(-5)[0].lo));
    QVERIFY(std::isnan(plot.readoutAt(500)[0].lo));
    // The cursor draws its line and box: pixels change.
    const QImage before = plot.grab().toImage();
    plot.setCursorX(42.5);
    QCOMPARE(plot.cursorX(), 42.5);
    QVERIFY(plot.grab().toImage() != before);
  }

  void sparseSamplesJoinButRealGapsStay() {
    Envelope dense;
    dense.reset(0, 1, 100);
    for (size_t i = 0; i < 100; ++i) dense.lo[i] = dense.hi[i] = 0;
    QCOMPARE(bridgeFor(dense), 0);
    Envelope sparse;
    sparse.reset(0, 1, 100);
    for (size_t i = 0; i < 100; i += 5) sparse.lo[i] = sparse.hi[i] = 0;
    QCOMPARE(bridgeFor(sparse), 10);  // 20 filled of 100: twice the mean spacing of 5

    PainterPlot plot;
    plot.resize(300, 160);
    const QRect r = plot.plotRect();
    const int n = plot.bucketsWanted();
    Envelope e;
    e.reset(0, 1, size_t(n));
    for (int i = 0; i < n / 2; i += 8) e.lo[size_t(i)] = e.hi[size_t(i)] = 0;  // zoomed in
    plot.setSeries({{"s", QColor(255, 0, 0), e}});
    plot.setViewport({0, double(n), -1, 1});
    const QImage img = plot.grab().toImage();
    const int yZero = r.bottom() - int(std::lround(1.0 * r.height() / 2));
    QVERIFY(redInColumn(img, r.left() + 4, yZero - 1, yZero + 1) >= 1);  // between two samples
    QCOMPARE(redInColumn(img, r.left() + 3 * n / 4, r.top(), r.bottom()), 0);  // the gap
  }

  void timeLabelsFromSecondsToHours() {
    QCOMPARE(timeLabel(12.5, 0.5), QString("12.5 s"));
    QCOMPARE(timeLabel(750, 60), QString("12:30"));
    QCOMPARE(timeLabel(3750, 600), QString("1:02:30"));
    QCOMPARE(timeTicks(0, 3600, 6), (std::vector<double>{0, 600, 1200, 1800, 2400, 3000, 3600}));
    QCOMPARE(timeTicks(0, 10, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  }

  void timeAxisIsRelativeToTheNewestSample() {
    // 7.6 s into a run with a one-minute window: the axis reads -60 … 0 with
    // 0 at the newest sample, not the device clock's -50 … 0 with 0 in the middle.
    PainterPlot plot;
    plot.resize(1000, 160);
    plot.setViewport({7.6 - 60, 7.6, -1, 1});
    double step = 0;
    QString caption;
    auto ticks = plot.xTicks(&step, &caption);  // absolute (no origin yet)
    QCOMPARE(step, 10.0);
    QCOMPARE(ticks.front().label, QString("-50"));
    QCOMPARE(ticks.back().t_s, 0.0);
    QCOMPARE(caption, QString("device time [s]"));
    plot.setTimeOrigin(7.6);
    ticks = plot.xTicks(&step, &caption);
    QCOMPARE(ticks.size(), size_t(7));
    QCOMPARE(ticks.front().label, QString("-60"));
    QCOMPARE(ticks.back().label, QString("0"));
    QVERIFY(std::abs(ticks.back().t_s - 7.6) < 1e-12);  // "0" at the newest sample
    QVERIFY(std::abs(ticks[5].t_s - (7.6 - 10)) < 1e-12);
    QCOMPARE(ticks[5].label, QString("-10"));
    QCOMPARE(caption, QString("time to the newest sample [s]"));
    // Ten minutes: m:ss throughout.
    plot.setViewport({5000 - 600, 5000, -1, 1});
    plot.setTimeOrigin(5000);
    ticks = plot.xTicks(&step, &caption);
    QCOMPARE(step, 120.0);
    QCOMPARE(ticks.front().label, QString("-10:00"));
    QCOMPARE(ticks[1].label, QString("-8:00"));
    QCOMPARE(ticks.back().label, QString("0"));
    QCOMPARE(caption, QString("time to the newest sample [min:s]"));
    // An hour: one format for every label, h:mm:ss.
    plot.setViewport({5000 - 3600, 5000, -1, 1});
    ticks = plot.xTicks(&step, &caption);
    QCOMPARE(step, 600.0);
    QCOMPARE(ticks.front().label, QString("-1:00:00"));
    QCOMPARE(ticks[1].label, QString("-0:50:00"));
    QCOMPARE(caption, QString("time to the newest sample [h:min:s]"));
  }

  void exportsPngAndSvg() {
    PainterPlot plot;
    plot.resize(320, 180);
    Envelope e;
    e.reset(0, 1, 10);
    for (size_t i = 0; i < 10; ++i) e.lo[i] = e.hi[i] = float(i) / 10;
    plot.setSeries({{"s", QColor(255, 0, 0), e}});
    plot.setViewport({0, 10, 0, 1});
    plot.setTitle("Angular rate [deg/s]");
    QTemporaryDir dir;
    QString error;
    QVERIFY2(plot.exportTo(dir.filePath("p.png"), &error), qPrintable(error));
    QImage png(dir.filePath("p.png"));
    QCOMPARE(png.size(), QSize(320, 180));
    QVERIFY2(plot.exportTo(dir.filePath("p.svg"), &error), qPrintable(error));
    QFile svg(dir.filePath("p.svg"));
    QVERIFY(svg.open(QIODevice::ReadOnly));
    const QByteArray text = svg.readAll();
    QVERIFY(text.contains("<svg"));
    QVERIFY(text.contains("polyline") || text.contains("path"));
    QVERIFY(text.contains("Angular rate"));
    QVERIFY(!plot.exportTo(dir.filePath("p.bmpx"), &error));
    QVERIFY2(error.contains("p.bmpx") && error.contains(".png or .svg"), qPrintable(error));
    QVERIFY(!plot.exportTo("/nonexistent-dir/p.png", &error));
    QVERIFY(error.contains("/nonexistent-dir/p.png"));
  }

  void emptySeriesPaintsOnlyAxes() {
    PainterPlot plot;
    plot.resize(200, 120);
    plot.setSeries({});
    const QImage img = plot.grab().toImage();
    int red = 0;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) red += isRed(img.pixel(x, y));
    QCOMPARE(red, 0);
  }
};

QTEST_MAIN(TestPainterPlot)
#include "TestPainterPlot.moc"
