// SPDX-License-Identifier: GPL-3.0-or-later
// Fault detection and isolation: chi-squared thresholds against hardware.md
// 4.2, synthetic boards with large turn-on biases (never isolated), a spike
// kept out of the very frame it happens in, dropout and return, too few
// boards, hard faults, the stuck counter. The long simulator runs are in
// TestFdiLongRuns.cpp.
#include <QTest>
#include <cmath>
#include <random>

#include "common/Chi2.h"
#include "fusion/FaultDetector.h"

using namespace rimu;
using namespace rimu::fusion;

namespace {
std::array<std::vector<std::array<double, 3>>, kSensors> equalWeights(int n) {
  std::array<std::vector<std::array<double, 3>>, kSensors> w;
  for (auto& s : w) s.assign(size_t(n), {1.0 / n, 1.0 / n, 1.0 / n});
  return w;
}
using Hard = std::array<std::array<FaultReason, 3>, kMaxBoards>;

// n boards measuring truth(t) + bias_b + N(0, sigma) on three axes.
struct Synth {
  int n = 6;
  double sigma = 1e-3;
  std::array<double, kMaxBoards> bias{};
  std::mt19937_64 rng{3};
  std::normal_distribution<double> g{0, 1};
  std::array<Vec3, kMaxBoards> frame(double truth) {
    std::array<Vec3, kMaxBoards> y{};
    for (int b = 0; b < kMaxBoards; ++b)
      for (int k = 0; k < 3; ++k)
        y[size_t(b)][size_t(k)] = b < n ? truth + bias[size_t(b)] + sigma * g(rng) : kNaN;
    return y;
  }
};
}  // namespace

class TestFaultDetector : public QObject {
  Q_OBJECT

 private slots:
  void thresholdsAreTheChiSquaredUpperQuantiles() {
    FaultDetector d(equalWeights(6), 125, FdiParams{});
    QCOMPARE(d.window(), 31);  // 0.25 s at 125 Hz
    QVERIFY(std::abs(d.threshold(31) - rimu::chi2UpperQuantile(1e-9, 31)) < 1e-9);
  }

  // Turn-on biases of 0.5-3 deg/s on a static cube: learned, never tripped;
  // the fused value is the weighted mean of the raw values (the relative
  // biases sum to zero) and the biases are recovered relative to the mean.
  void turnOnBiasesNeverTrip() {
    Synth s;
    s.bias = {0.5 * 0.01745, -3 * 0.01745, 1.2 * 0.01745, 2.9 * 0.01745, -0.7 * 0.01745, 0};
    FaultDetector d(equalWeights(6), 125, FdiParams{});
    Hard hard{};
    Vec3 fused;
    std::array<uint32_t, 3> used{};
    double meanBias = 0;
    for (int b = 0; b < 6; ++b) meanBias += s.bias[size_t(b)] / 6;
    for (int i = 0; i < 125 * 120; ++i) {
      const auto y = s.frame(0.1);
      d.process(Sensor::Gyr, i / 125.0, y, hard, fused, used);
      double m = 0;
      for (int b = 0; b < 6; ++b) m += y[size_t(b)][0] / 6;
      QVERIFY(std::abs(fused[0] - m) < 1e-12);
      QCOMPARE(used[0], 0x3fu);
    }
    QVERIFY(d.events().empty());
    for (int b = 0; b < 6; ++b)
      QVERIFY(std::abs(d.relativeBias(Sensor::Gyr, b, 0) - (s.bias[size_t(b)] - meanBias)) < 2e-4);
    // The residual variance of board 0 against the mean of the others: sigma^2 (1 + 1/5).
    QVERIFY(std::abs(d.residualVariance(Sensor::Gyr, 0, 0) / (1.2e-6) - 1) < 0.15);
  }

  // Issue 17 item 3: the device powers on again with new turn-on biases. The
  // relative biases learned before would take healthy boards out; restart()
  // learns them again (no test for learn_s), an axis isolated at the restart
  // is restored with reason "restart", and nothing is isolated afterwards.
  void restartForgetsTheOldPowerOn() {
    constexpr double dps = 0.01745329;
    const std::array<double, kMaxBoards> before{0.5 * dps, -3 * dps, 1.2 * dps, 2.9 * dps,
                                                -0.7 * dps, 0};
    const std::array<double, kMaxBoards> after{-2 * dps, 1 * dps, 2.5 * dps, -1.5 * dps,
                                               0.3 * dps, 1.8 * dps};
    for (const bool restart : {false, true}) {
      Synth s;
      s.bias = before;
      FaultDetector d(equalWeights(6), 125, FdiParams{});
      Hard hard{};
      Vec3 fused;
      std::array<uint32_t, 3> used{};
      int i = 0;
      for (; i < 125 * 20; ++i) d.process(Sensor::Gyr, i / 125.0, s.frame(0), hard, fused, used);
      // A spike on b3 z just before the link drops: isolated at the restart.
      auto y = s.frame(0);
      y[2][2] += 0.5;
      d.process(Sensor::Gyr, i++ / 125.0, y, hard, fused, used);
      QCOMPARE(d.events().size(), size_t(1));
      QVERIFY(d.isolated(Sensor::Gyr, 2, 2));
      if (restart) d.restart(i / 125.0);
      s.bias = after;
      for (int j = 0; j < 125 * 60; ++j)
        d.process(Sensor::Gyr, j / 125.0, s.frame(0), hard, fused, used);
      size_t isolations = 0;
      for (const FdiEvent& e : d.events()) isolations += e.isolated;
      if (!restart) {
        QVERIFY2(isolations > 1, qPrintable(QString::number(isolations)));  // the stale biases
        continue;
      }
      QCOMPARE(d.restarts(), uint64_t(1));
      QCOMPARE(isolations, size_t(1));  // only the spike before the restart
      QCOMPARE(d.events().size(), size_t(2));
      const FdiEvent& back = d.events()[1];
      QVERIFY(!back.isolated);
      QCOMPARE(back.board, 2);
      QCOMPARE(back.axis, 2);
      QCOMPARE(back.reason, FaultReason::Restart);
      QCOMPARE(QString(faultReasonName(back.reason)), QString("restart"));
      for (int b = 0; b < 6; ++b)
        for (int k = 0; k < 3; ++k) QVERIFY(!d.isolated(Sensor::Gyr, b, k));
      QCOMPARE(used[0], 0x3fu);
      // The new power-on's biases, relative to their mean.
      double mean = 0;
      for (int b = 0; b < 6; ++b) mean += after[size_t(b)] / 6;
      for (int b = 0; b < 6; ++b)
        QVERIFY(std::abs(d.relativeBias(Sensor::Gyr, b, 0) - (after[size_t(b)] - mean)) < 2e-4);
    }
  }

  // A 20-sigma spike on one board: isolated in the frame it happens, the
  // fused value is the mean of the other five (bias-corrected), restored
  // after restore_s, all as events.
  void spikeIsIsolatedInItsFrame() {
    Synth s;
    s.bias = {0.02, -0.03, 0.01, 0, 0.04, -0.01};
    FdiParams cfg;
    cfg.restore_s = 2;
    FaultDetector d(equalWeights(6), 100, cfg);
    Hard hard{};
    Vec3 fused;
    std::array<uint32_t, 3> used{};
    for (int i = 0; i < 1000; ++i) {
      auto y = s.frame(0);
      if (i == 500) y[3][1] += 0.02;
      d.process(Sensor::Acc, i / 100.0, y, hard, fused, used);
      if (i == 500) {
        QCOMPARE(used[1], 0x37u);
        // The mean bias stays in the output; the spike would add 3.3e-3.
        QVERIFY(std::abs(fused[1] - 0.005) < 2e-3);
        QCOMPARE(used[0], 0x3fu);
      }
    }
    const auto& ev = d.events();
    QCOMPARE(ev.size(), size_t(2));
    QCOMPARE(ev[0].board, 3);
    QCOMPARE(ev[0].sensor, Sensor::Acc);
    QCOMPARE(ev[0].axis, 1);
    QCOMPARE(ev[0].reason, FaultReason::Spike);
    QCOMPARE(ev[0].t_s, 5.0);
    QVERIFY(ev[0].isolated);
    QVERIFY(!ev[1].isolated);
    QCOMPARE(ev[1].reason, FaultReason::Behaved);
    QVERIFY(ev[1].t_s >= 7.0 && ev[1].t_s < 7.3);
  }

  // A board that drops out (NaN) is excluded at once without a step; when it
  // comes back with a new bias, the bias is learned again and the board
  // restored after learn_s + restore_s.
  void dropoutAndReturnWithANewBias() {
    Synth s;
    FaultDetector d(equalWeights(6), 100, FdiParams{});
    Hard hard{};
    Vec3 fused;
    std::array<uint32_t, 3> used{};
    double before = 0, after = 0;
    for (int i = 0; i < 3000; ++i) {
      auto y = s.frame(0);
      if (i >= 1000 && i < 1200) y[2] = kNaN3;
      if (i >= 1200) y[2][0] += 0.05;  // restarted with another turn-on bias
      d.process(Sensor::Gyr, i / 100.0, y, hard, fused, used);
      if (i >= 900 && i < 1000) before += fused[0] / 100;
      if (i >= 1000 && i < 1100) after += fused[0] / 100;
      if (i >= 1000 && i < 1200) QCOMPARE(used[0], 0x3bu);
    }
    QVERIFY(std::abs(after - before) < 3 * 1e-3 / std::sqrt(5 * 100));
    const auto& ev = d.events();
    QCOMPARE(ev.size(), size_t(6));  // three axes isolated, three restored
    for (int k = 0; k < 3; ++k) {
      QCOMPARE(ev[size_t(k)].reason, FaultReason::Dropout);
      QCOMPARE(ev[size_t(k)].t_s, 10.0);
      QCOMPARE(ev[size_t(3 + k)].reason, FaultReason::Behaved);
      QVERIFY(ev[size_t(3 + k)].t_s >= 12 + 1 + 5 && ev[size_t(3 + k)].t_s < 18.5);
    }
    QVERIFY(std::abs(d.relativeBias(Sensor::Gyr, 2, 0) - 0.05) < 1e-3);
  }

  // Hard faults are excluded whatever the count; the statistical test needs
  // three boards: with two, a disagreement is not isolated.
  void hardFaultsAndTooFewBoards() {
    Synth s;
    s.n = 2;
    FaultDetector d(equalWeights(2), 100, FdiParams{});
    Hard hard{};
    Vec3 fused;
    std::array<uint32_t, 3> used{};
    for (int i = 0; i < 500; ++i) {
      auto y = s.frame(0);
      if (i >= 300) y[1][2] += 1.0;
      if (i == 400) hard[0][1] = FaultReason::Clipping;
      d.process(Sensor::Mag, i / 100.0, y, hard, fused, used);
    }
    QCOMPARE(d.events().size(), size_t(1));
    QCOMPARE(d.events()[0].reason, FaultReason::Clipping);
    QCOMPARE(d.events()[0].board, 0);
    QCOMPARE(d.events()[0].axis, 1);
    QCOMPARE(used[1], 0x2u);
    QCOMPARE(used[2], 0x3u);
  }

  void stuckCounterCountsFreshSamplesOnly() {
    StuckCounter c;
    uint8_t m = 0;
    for (int i = 0; i < 39; ++i) m = c.update({1, 2, double(i)}, true, 40);
    QCOMPARE(m, uint8_t(0));
    for (int i = 0; i < 100; ++i) m = c.update({1, 2, 3}, false, 40);  // not fresh: no count
    QCOMPARE(m, uint8_t(0));
    m = c.update({1, 2, 3}, true, 40);
    QCOMPARE(m, uint8_t(3));  // x and y: 40 identical fresh samples
  }
};

QTEST_APPLESS_MAIN(TestFaultDetector)
#include "TestFaultDetector.moc"
