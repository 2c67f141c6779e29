// SPDX-License-Identifier: GPL-3.0-or-later
// Welch's PSD against known signals: an impulse's flat FFT, a sine's peak and
// power, white noise's level sigma^2 / (fs / 2), bad input refused.
#include <QTest>
#include <cmath>
#include <numbers>
#include <random>

#include "allan/Welch.h"

using namespace rimu;

class TestWelch : public QObject {
  Q_OBJECT
 private slots:
  void fftOfAnImpulseIsFlat() {
    std::vector<double> re(16, 0.0), im(16, 0.0);
    re[0] = 1;
    allan::fft(re, im);
    for (size_t k = 0; k < 16; ++k) QVERIFY(std::abs(re[k] - 1) < 1e-12 && std::abs(im[k]) < 1e-12);
    std::vector<double> r2(8), i2(8, 0.0);
    for (size_t n = 0; n < 8; ++n) r2[n] = std::cos(2 * std::numbers::pi * double(n) / 8);
    allan::fft(r2, i2);
    QVERIFY(std::abs(r2[1] - 4) < 1e-12 && std::abs(r2[7] - 4) < 1e-12 && std::abs(r2[2]) < 1e-12);
  }

  void whiteNoiseLevelAndSinePeak() {
    const double fs = 125, sigma = 0.01;
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n(0, sigma);
    std::vector<double> x(1 << 16);
    for (size_t i = 0; i < x.size(); ++i)
      x[i] = n(rng) + 0.1 * std::sin(2 * std::numbers::pi * 10.0 * double(i) / fs);
    const allan::Psd p = allan::welch(x, fs, 1024);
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
    QVERIFY(!allan::welch(x, fs, 1000).error.empty());
    QVERIFY(allan::welch(std::vector<double>(100, 0.0), fs, 256).error.find("need at least 256") == 0);
  }
};

QTEST_APPLESS_MAIN(TestWelch)
#include "TestWelch.moc"
