// SPDX-License-Identifier: GPL-3.0-or-later
// Welch's PSD against known signals (a sine's peak and power, white noise's
// level sigma^2 / (fs / 2)), and the PSD view over a fake sample source.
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
#include "psd/Welch.h"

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
  void fftOfAnImpulseIsFlat() {
    std::vector<double> re(16, 0.0), im(16, 0.0);
    re[0] = 1;
    fft(re, im);
    for (size_t k = 0; k < 16; ++k) QVERIFY(std::abs(re[k] - 1) < 1e-12 && std::abs(im[k]) < 1e-12);
    std::vector<double> r2(8), i2(8, 0.0);
    for (size_t n = 0; n < 8; ++n) r2[n] = std::cos(2 * std::numbers::pi * double(n) / 8);
    fft(r2, i2);
    QVERIFY(std::abs(r2[1] - 4) < 1e-12 && std::abs(r2[7] - 4) < 1e-12 && std::abs(r2[2]) < 1e-12);
  }

  void whiteNoiseLevelAndSinePeak() {
    const double fs = 125, sigma = 0.01;
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n(0, sigma);
    std::vector<double> x(1 << 16);
    for (size_t i = 0; i < x.size(); ++i)
      x[i] = n(rng) + 0.1 * std::sin(2 * std::numbers::pi * 10.0 * double(i) / fs);
    const Psd p = welch(x, fs, 1024);
    QVERIFY(p.error.empty());
    QCOMPARE(p.segments, 127);
    QCOMPARE(p.f_hz.size(), size_t(513));
    QCOMPARE(p.f_hz.back(), 62.5);
    // Peak at 10 Hz; its power (sum over the peak's bins x df) = A^2 / 2.
    size_t peak = 0;
    for (size_t k = 0; k < p.psd.size(); ++k)
      if (p.psd[k] > p.psd[peak]) peak = k;
    QVERIFY(std::abs(p.f_hz[peak] - 10) < fs / 1024);
    double power = 0;
    for (size_t k = peak - 3; k <= peak + 3; ++k) power += p.psd[k] * fs / 1024;
    QVERIFY2(std::abs(power / 0.005 - 1) < 0.05, qPrintable(QString::number(power)));
    // White noise floor: one-sided sigma^2 / (fs / 2), the mean of the high bins.
    double level = 0;
    for (size_t k = 400; k < 512; ++k) level += p.psd[k] / 112;
    QVERIFY2(std::abs(level / (sigma * sigma / (fs / 2)) - 1) < 0.05,
             qPrintable(QString::number(level / (sigma * sigma / (fs / 2)))));
    // Bad input is refused with a reason.
    QVERIFY(!welch(x, fs, 1000).error.empty());
    QVERIFY(welch(std::vector<double>(100, 0.0), fs, 256).error.find("need at least 256") == 0);
  }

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
