// SPDX-License-Identifier: GPL-3.0-or-later
// The long static check of the noise model: hours of one gyro channel at
// 125 Hz through NoiseChannel, with a simple overlapping Allan deviation
// written here (the Allan engine of a later issue is not used).
#include <QTest>
#include <cmath>
#include <numbers>
#include <vector>

#include "sim/Noise.h"

using namespace rimu::sim;

namespace {

constexpr double kRate = 125.0;
constexpr double kDegPerHourToRadPerS = std::numbers::pi / 180 / 3600;

// Overlapping Allan variance of rate samples y at tau = m / rate
// (IEEE Std 952-1997, with the phase x = cumulative sum of y dt).
double oavar(const std::vector<double>& x, size_t m) {
  const size_t n = x.size() - 1;  // x has n + 1 points
  double s = 0;
  for (size_t i = 0; i + 2 * m <= n; ++i) {
    const double d = x[i + 2 * m] - 2 * x[i + m] + x[i];
    s += d * d;
  }
  const double tau = double(m) / kRate;
  return s / (2.0 * tau * tau * double(n - 2 * m + 1));
}

std::vector<double> phase(NoiseChannel& c, size_t n, double lsb) {
  std::vector<double> x(n + 1);
  double acc = 0;
  x[0] = 0;
  for (size_t i = 0; i < n; ++i) {
    double y = c.next().total();
    if (lsb > 0) y = std::round(y / lsb) * lsb;
    acc += y / kRate;
    x[i + 1] = acc;
  }
  return x;
}

}  // namespace

class TestNoiseAllan : public QObject {
  Q_OBJECT
 private slots:
  void whiteLevelAtOneSecond() {
    // ARW 0.3 deg/sqrt(h) with a small BI (2 deg/h: floor 1.3 deg/h, 0.3 % of
    // the white variance at 1 s). 2 h of data, averaged over 3 axes.
    const double N = 0.3 * std::numbers::pi / 180 / 60;
    const double B = 2 * kDegPerHourToRadPerS;
    const size_t n = static_cast<size_t>(2 * 3600 * kRate);
    // gyro LSB at +-250 dps: 8.75 mdps (LSM6DSM)
    const double lsb = 8.75e-3 * std::numbers::pi / 180;
    double av1 = 0, av1q = 0;
    for (uint32_t axis = 0; axis < 3; ++axis) {
      NoiseChannel c({N, B, 0}, kRate, 2024, 0, 0, axis);
      av1 += oavar(phase(c, n, 0), 125) / 3;
      NoiseChannel cq({N, B, 0}, kRate, 2024, 0, 0, axis);  // the same numbers, quantised
      av1q += oavar(phase(cq, n, lsb), 125) / 3;
    }
    const double sigma1 = std::sqrt(av1), sigma1q = std::sqrt(av1q);
    qInfo("sigma(1 s) = %.4f deg/h (white %.4f), quantised %.4f", sigma1 / kDegPerHourToRadPerS,
          N / kDegPerHourToRadPerS, sigma1q / kDegPerHourToRadPerS);
    QVERIFY2(std::abs(sigma1 / N - 1) < 0.05, qPrintable(QString::number(sigma1 / N)));
    // Quantisation at the LSB leaves the white level unchanged within 10 %.
    QVERIFY2(std::abs(sigma1q / sigma1 - 1) < 0.10, qPrintable(QString::number(sigma1q / sigma1)));
    QVERIFY(sigma1q != sigma1);
  }

  void flatFloorAtBiasInstability() {
    // BI 10 deg/h (floor 6.64 deg/h) with ARW 0.1 deg/sqrt(h) (6 deg/h at 1 s,
    // 1.9 deg/h at 10 s): 4 h per channel, Allan variance averaged over 6
    // independent channels; no RRW, no quantisation. The white part N^2/tau
    // is removed before comparing with the floor.
    const double N = 0.1 * std::numbers::pi / 180 / 60;
    const double B = 10 * kDegPerHourToRadPerS;
    const size_t n = static_cast<size_t>(4 * 3600 * kRate);
    const std::vector<double> taus = {10, 20, 50, 100, 200, 500, 1000};
    std::vector<double> avar(taus.size(), 0.0);
    const int chans = 6;
    for (int ch = 0; ch < chans; ++ch) {
      NoiseChannel c({N, B, 0}, kRate, 99, static_cast<uint32_t>(ch / 3), 0,
                     static_cast<uint32_t>(ch % 3));
      const auto x = phase(c, n, 0);
      for (size_t i = 0; i < taus.size(); ++i)
        avar[i] += oavar(x, static_cast<size_t>(taus[i] * kRate)) / chans;
    }
    const double floor = kAllanFloorFactor * B;
    for (size_t i = 0; i < taus.size(); ++i) {
      const double flicker = std::sqrt(std::max(0.0, avar[i] - N * N / taus[i]));
      qInfo("tau %6.0f s: sigma %.3f deg/h, flicker part %.3f deg/h, floor %.3f", taus[i],
            std::sqrt(avar[i]) / kDegPerHourToRadPerS, flicker / kDegPerHourToRadPerS,
            floor / kDegPerHourToRadPerS);
      QVERIFY2(std::abs(flicker / floor - 1) < 0.15,
               qPrintable(QString("tau %1: %2").arg(taus[i]).arg(flicker / floor)));
    }
  }
};

QTEST_APPLESS_MAIN(TestNoiseAllan)
#include "TestNoiseAllan.moc"
