// SPDX-License-Identifier: GPL-3.0-or-later
// The noise building blocks: RNG streams, normals, the flicker bank's design.
#include <QTest>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "sim/Noise.h"

using namespace rimu::sim;

class TestNoise : public QObject {
  Q_OBJECT
 private slots:
  void splitmixReferenceValues() {
    // splitmix64 from state 0: published first outputs (Vigna's splitmix64.c).
    uint64_t x = 0;
    QCOMPARE(splitmix64(x), uint64_t{0xE220A8397B1DCDAFull});
    QCOMPARE(splitmix64(x), uint64_t{0x6E789E6AA1B965F4ull});
    QCOMPARE(splitmix64(x), uint64_t{0x06C45D188009454Full});
  }

  void sameSeedAndStreamSameNumbers() {
    Rng a(42, 7), b(42, 7);
    for (int i = 0; i < 1000; ++i) QCOMPARE(a.next(), b.next());
    Rng c(42, 7), d(42, 7);
    for (int i = 0; i < 1000; ++i) QCOMPARE(c.normal(), d.normal());
  }

  void differentStreamsAndSeedsDiffer() {
    Rng a(42, 7), b(42, 8), c(43, 7);
    int same_ab = 0, same_ac = 0;
    for (int i = 0; i < 1000; ++i) {
      const uint64_t x = a.next();
      same_ab += x == b.next();
      same_ac += x == c.next();
    }
    QCOMPARE(same_ab, 0);
    QCOMPARE(same_ac, 0);
    // Neighbouring streams are uncorrelated.
    Rng p(1, streamId(0, 0, 0, NoiseComponent::White)),
        q(1, streamId(0, 0, 1, NoiseComponent::White));
    double sxy = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) sxy += p.normal() * q.normal();
    QVERIFY2(std::abs(sxy / n) < 5.0 / std::sqrt(double(n)), "streams are correlated");
  }

  void uniformInUnitInterval() {
    Rng r(5, 5);
    double lo = 1, hi = 0, sum = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      const double u = r.uniform();
      QVERIFY(u >= 0.0 && u < 1.0);
      lo = std::min(lo, u);
      hi = std::max(hi, u);
      sum += u;
    }
    QVERIFY(lo < 1e-4 && hi > 1 - 1e-4);
    QVERIFY(std::abs(sum / n - 0.5) < 0.005);
  }

  void normalMoments() {
    Rng r(123, 456);
    const int n = 1000000;
    double s1 = 0, s2 = 0, s4 = 0;
    int beyond3 = 0;
    for (int i = 0; i < n; ++i) {
      const double x = r.normal();
      s1 += x;
      s2 += x * x;
      s4 += x * x * x * x;
      beyond3 += std::abs(x) > 3;
    }
    const double mean = s1 / n, var = s2 / n - mean * mean, kurt = (s4 / n) / (var * var);
    QVERIFY2(std::abs(mean) < 0.005, qPrintable(QString::number(mean)));
    QVERIFY2(std::abs(var - 1) < 0.005, qPrintable(QString::number(var)));
    QVERIFY2(std::abs(kurt - 3) < 0.05, qPrintable(QString::number(kurt)));
    // P(|x| > 3) = 0.0027: 2700 expected, sd ~52.
    QVERIFY2(beyond3 > 2450 && beyond3 < 2950, qPrintable(QString::number(beyond3)));
  }

  void gaussMarkovClosedFormLimits() {
    // tau >> T: 2 s^2 T / tau (white-like); tau << T: s^2 tau / (3 T)... the
    // random-walk limit q tau / 3 with q = 2 s^2 / T gives 2 s^2 tau / (3 T).
    const double s2 = 4.0, T = 10.0;
    QVERIFY(std::abs(gaussMarkovAllanVariance(s2, T, 1e5) / (2 * s2 * T / 1e5) - 1) < 1e-3);
    QVERIFY(std::abs(gaussMarkovAllanVariance(s2, T, 1e-3) / (2 * s2 * 1e-3 / (3 * T)) - 1) < 1e-3);
  }

  void flickerBankIsFlatOverTheBand() {
    const double B = 7.0;
    double worst = 0;
    for (int i = 0; i <= 500; ++i) {
      const double tau = std::pow(10.0, i / 100.0 - 1.0);  // 0.1 .. 1e4 s
      const double r = std::sqrt(flickerAllanVariance(B, tau)) / (kAllanFloorFactor * B) - 1;
      worst = std::max(worst, std::abs(r));
    }
    QVERIFY2(worst <= kFlickerRipple, qPrintable(QString::number(worst)));
    // Outside the band it rolls off: well below the floor at 2 ms and 1e6 s.
    QVERIFY(std::sqrt(flickerAllanVariance(B, 0.002)) < 0.5 * kAllanFloorFactor * B);
    QVERIFY(std::sqrt(flickerAllanVariance(B, 1e6)) < 0.5 * kAllanFloorFactor * B);
    for (double v : flickerUnitVariances()) QVERIFY(v >= 0);
  }

  void outputFilterHasUnitDcGainAndButterworthCorner() {
    // 33 Hz at 125 Hz (the LSM6DSM gyro's chain at ODR 104 Hz): DC gain 1,
    // -3 dB at the corner (|H|^2 = 1/2), and the output of white noise has
    // the same long-tau level (sum of the impulse response = 1).
    const double fs = 125, fc = 33;
    OutputFilter f(fc, fs);
    QVERIFY(f.active());
    double y = 0;
    for (int i = 0; i < 2000; ++i) y = f.step(1.0);
    QVERIFY(std::abs(y - 1.0) < 1e-12);
    // Gain at fc from a long sine, after the transient.
    OutputFilter g(fc, fs);
    double peak = 0;
    for (int i = 0; i < 20000; ++i) {
      const double out = g.step(std::sin(2 * std::numbers::pi * fc * i / fs));
      if (i > 10000) peak = std::max(peak, std::abs(out));
    }
    QVERIFY2(std::abs(peak - std::sqrt(0.5)) < 0.01, qPrintable(QString::number(peak)));
    // Per-sample variance of filtered white noise is below the input's
    // (the noise is correlated over a few samples), the mean of many samples is not.
    Rng r(3, 4);
    OutputFilter h(fc, fs);
    double s2 = 0, sum = 0;
    const int n = 400000;
    for (int i = 0; i < n; ++i) {
      const double v = h.step(r.normal());
      s2 += v * v;
      sum += v;
    }
    QVERIFY(s2 / n < 0.8);
    QVERIFY(std::abs(sum / n) < 5.0 / std::sqrt(static_cast<double>(n)));
  }

  void outputFilterAboveTheBandIsAPassThrough() {
    OutputFilter f(262, 125);  // the STIM300's 262 Hz at a 125 Hz trigger
    QVERIFY(!f.active());
    QCOMPARE(f.step(0.25), 0.25);
    f.setRate(1000);  // SET_RATE 1000 Hz: now inside the band
    QVERIFY(f.active());
    OutputFilter off(0, 125);
    QVERIFY(!off.active());
  }

  void whiteNoiseSigmaPerSample() {
    // N = 0.2 deg/sqrt(h) at 125 Hz: sigma = N sqrt(125).
    const double N = 0.2 * std::numbers::pi / 180 / 60;
    NoiseChannel c({N, 0, 0}, 125, 9, 0, 0, 0);
    QCOMPARE(c.whiteSigmaPerSample(), N * std::sqrt(125.0));
    double s2 = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      const auto s = c.next();
      QCOMPARE(s.colored, 0.0);
      s2 += s.white * s.white;
    }
    QVERIFY(std::abs(std::sqrt(s2 / n) / (N * std::sqrt(125.0)) - 1) < 0.01);
  }

  void componentsHaveTheirOwnStreams() {
    // Adding a bias instability or a rate random walk to a channel leaves its
    // white noise sequence unchanged.
    NoiseChannel a({1e-3, 0, 0}, 125, 3, 2, 1, 0), b({1e-3, 1e-4, 1e-5}, 125, 3, 2, 1, 0);
    for (int i = 0; i < 5000; ++i) {
      const auto x = a.next(), y = b.next();
      QCOMPARE(x.white, y.white);
      if (i > 10) QVERIFY(y.colored != 0.0);
    }
  }

  void rateRandomWalkGrowsLikeSqrtTime() {
    // Variance of the walk after n steps: K^2 n dt. Average over channels.
    const double K = 1e-3, rate = 100;
    const int steps = 10000, chans = 200;
    double s2 = 0;
    for (int c = 0; c < chans; ++c) {
      NoiseChannel ch({0, 0, K}, rate, 77, 1, 0, static_cast<uint32_t>(c));
      double last = 0;
      for (int i = 0; i < steps; ++i) last = ch.next().colored;
      s2 += last * last;
    }
    const double expect = K * K * steps / rate;
    QVERIFY2(std::abs(s2 / chans / expect - 1) < 0.25,
             qPrintable(QString::number(s2 / chans / expect)));
  }
};

QTEST_APPLESS_MAIN(TestNoise)
#include "TestNoise.moc"
