// SPDX-License-Identifier: GPL-3.0-or-later
// PainterPlot draws bucket envelopes where the viewport says: one pixel
// column per bucket, the min..max span filled, gaps left empty; nice ticks.
#include <QApplication>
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
