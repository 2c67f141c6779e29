// SPDX-License-Identifier: GPL-3.0-or-later
// The PSD view over a fake sample source (Welch's estimate itself:
// tests/core/allan/TestWelch.cpp).
#include <QApplication>
#include <QGraphicsView>
#include <QPushButton>
#include <QTest>
#include <QWheelEvent>
#include <cmath>
#include <numbers>
#include <random>

#include "plot/CurvePlot.h"
#include "psd/PsdView.h"
#include "allan/Welch.h"

using namespace rimu::widgets;

namespace {
class FakeSamples : public SampleSource {
 public:
  std::vector<double> x;
  std::vector<std::string> sampleChannels() const override { return {"b1.gyr.x", "b2.acc.z"}; }
  bool samples(const std::string& ch, std::vector<double>& out, double& rate) const override {
    if (ch != "b1.gyr.x" || x.empty()) return false;
    out = x;
    rate = 125;
    return true;
  }
};
}  // namespace

class TestPsdView : public QObject {
  Q_OBJECT
 private slots:
  void viewShowsTheChannelsSpectrum() {
    FakeSamples s;
    PsdView v;
    v.setAutoRefresh(false);
    v.resize(900, 600);
    v.show();
    v.setSource(&s);
    QVERIFY(!v.refresh());  // no samples yet
    QVERIFY(v.statusText().contains("No samples"));
    for (int i = 0; i < 8192; ++i) s.x.push_back(std::sin(2 * std::numbers::pi * 5.0 * i / 125));
    v.setChannel("b1.gyr.x");
    v.setSegment(512);
    QVERIFY(v.refresh());
    QCOMPARE(v.psd().f_hz.size(), size_t(257));
    QCOMPARE(v.plot()->curveCount(), 1);
    QVERIFY2(v.statusText().contains("8192 samples"), qPrintable(v.statusText()));
    v.setChannel("b2.acc.z");
    QVERIFY(!v.refresh());
  }

  void aZoomSurvivesTheRefreshesUntilReset() {
    FakeSamples s;
    for (int i = 0; i < 8192; ++i)
      s.x.push_back(std::sin(2 * std::numbers::pi * 5.0 * i / 125) + 1e-3 * std::cos(i * 1.7));
    PsdView v;
    v.setAutoRefresh(false);
    v.resize(900, 600);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.setSource(&s);
    v.setChannel("b1.gyr.x");
    QVERIFY(v.refresh());
    double a0, a1, b0, b1;
    v.plot()->range(a0, a1, b0, b1);
    // Two wheel notches over the plot, as a user zooms in.
    auto* view = v.plot()->findChild<QGraphicsView*>();
    QVERIFY(view);
    QWidget* vp = view->viewport();
    const QPointF at = vp->rect().center();
    QWheelEvent wheel(at, vp->mapToGlobal(at), QPoint(), QPoint(0, 240), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(vp, &wheel);
    double z0, z1, w0, w1;
    v.plot()->range(z0, z1, w0, w1);
    QVERIFY2(z1 / z0 < a1 / a0 * 0.9, qPrintable(QString("%1..%2 vs %3..%4").arg(z0).arg(z1).arg(a0).arg(a1)));
    // The two-second refreshes (new spectrum, new axis titles) keep it.
    for (int i = 0; i < 3; ++i) {
      s.x.push_back(0.5);
      QVERIFY(v.refresh());
      double r0, r1, q0, q1;
      v.plot()->range(r0, r1, q0, q1);
      QCOMPARE(r0, z0);
      QCOMPARE(r1, z1);
      QCOMPARE(q0, w0);
      QCOMPARE(q1, w1);
    }
    // "Reset zoom" fits the spectrum again.
    auto* reset = v.findChild<QPushButton*>("resetZoom");
    QVERIFY(reset);
    QTest::mouseClick(reset, Qt::LeftButton);
    double f0, f1, g0, g1;
    v.plot()->range(f0, f1, g0, g1);
    QCOMPARE(f0, a0);
    QCOMPARE(f1, a1);
  }
};

QTEST_MAIN(TestPsdView)
#include "TestPsdView.moc"
