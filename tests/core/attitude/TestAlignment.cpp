// SPDX-License-Identifier: GPL-3.0-or-later
// core/attitude/Alignment: the constant mounting rotation between two
// quaternion series, and the STIM300 timing from its counter and latency.
#include <QtTest>
#include <cmath>
#include <random>

#include "attitude/Alignment.h"
#include "protocol/Stim300.h"

using namespace rimu::attitude;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180;

Quaterniond rotvec(const Vector3d& v) {
  const double a = v.norm();
  return a > 0 ? Quaterniond(Eigen::AngleAxisd(a, v / a)) : Quaterniond::Identity();
}
}  // namespace

class TestAlignment : public QObject {
  Q_OBJECT
 private slots:
  void mountingRecoversAKnownRotation() {
    // B tumbles; A = B (x) q_m with 0.2 deg of noise on every sample, half of
    // them with the opposite quaternion sign.
    const Quaterniond qm = rotvec(Vector3d(2.0, -1.5, 3.0) * kDeg);
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0, 0.2 * kDeg);
    std::vector<Quaterniond> a, b;
    for (int i = 0; i < 2000; ++i) {
      const double t = i * 0.01;
      const Quaterniond qb = rotvec(Vector3d(std::sin(t), 0.5 * std::cos(0.7 * t), 2 * t));
      Quaterniond qa = qb * qm * rotvec(Vector3d(n(rng), n(rng), n(rng)));
      if (i % 2) qa.coeffs() = -qa.coeffs();
      a.push_back(qa);
      b.push_back(qb);
    }
    a[5].coeffs().setConstant(std::nan(""));  // skipped
    auto e = estimateMounting(a, b);
    QVERIFY(e.ok());
    QCOMPARE(e->n, size_t(1999));
    const double err = 2 * std::acos(std::min(1.0, std::abs(e->q_m.dot(qm)))) / kDeg;
    QVERIFY2(err < 0.02, qPrintable(QString::number(err)));
    QVERIFY(std::abs(e->angle_deg - std::sqrt(4 + 2.25 + 9)) < 0.02);
    QVERIFY((e->rotvec_deg - Vector3d(2.0, -1.5, 3.0)).norm() < 0.03);
    // The residual is the noise: 0.2 deg per axis -> 0.2 sqrt(3) deg RMS angle.
    QVERIFY2(std::abs(e->residual_rms_deg - 0.2 * std::sqrt(3.0)) < 0.03,
             qPrintable(QString::number(e->residual_rms_deg)));
  }
  void mountingRefusesBadInput() {
    std::vector<Quaterniond> a(3, Quaterniond::Identity()), b(2, Quaterniond::Identity());
    auto e = estimateMounting(a, b);
    QVERIFY(!e.ok());
    QVERIFY(QString::fromStdString(e.error().message).contains("length"));
    std::vector<Quaterniond> nan(2, Quaterniond(std::nan(""), 0, 0, 0));
    QVERIFY(!estimateMounting(nan, b).ok());
    // Identical series: no rotation.
    auto z = estimateMounting(b, b);
    QVERIFY(z.ok());
    QVERIFY(z->angle_deg < 1e-6);
  }
  void stimTimingFromCounterAndLatency() {
    // 125 Hz datagrams: counter step 16 of the 2 kHz samples, wrapping at 256;
    // the device clock runs 50 ppm fast with 0.1 ms of stamping jitter; one
    // datagram of 40 lost (a gap of 32 counts), one stretch of 3 s lost
    // (750 datagrams: more than a counter wrap); latency 1.25 ms +- 0.05.
    std::mt19937 rng(3);
    std::normal_distribution<double> jit(0, 1e-4), lat(0, 5e-5);
    std::vector<StimTimingSample> s;
    uint64_t counts = 37;
    for (int i = 0; i < 5000; ++i) {
      counts += (i % 40 == 39) ? 32 : 16;
      if (i == 2500) counts += 16 * 750;
      const double t_stim = double(counts) / rimu::stim300::kCounterHz;
      s.push_back({10 + t_stim * (1 + 50e-6) + jit(rng), uint8_t(counts & 0xFF), 1.25e-3 + lat(rng)});
    }
    auto r = stimTiming(s);
    QVERIFY2(r.ok(), r.ok() ? "" : r.error().message.c_str());
    QCOMPARE(r->n, size_t(5000));
    QCOMPARE(r->counter_step, 16);
    QCOMPARE(r->gaps, uint64_t(126));  // 125 single losses and the long one
    QVERIFY2(std::abs(r->drift_ppm - 50) < 2, qPrintable(QString::number(r->drift_ppm)));
    QVERIFY2(std::abs(r->jitter_rms_s - 1e-4) < 1e-5, qPrintable(QString::number(r->jitter_rms_s)));
    QVERIFY(std::abs(r->latency_mean_s - 1.25e-3) < 5e-6);
    QVERIFY(std::abs(r->latency_std_s - 5e-5) < 5e-6);
    QCOMPARE(r->offset_s, -r->latency_mean_s);
  }
  void stimTimingRefusesBadInput() {
    std::vector<StimTimingSample> s{{0, 0, 0}, {0.008, 16, 0}};
    QVERIFY(!stimTiming(s).ok());  // too few
    s.push_back({0.008, 32, 0});
    auto r = stimTiming(s);
    QVERIFY(!r.ok());
    QVERIFY(QString::fromStdString(r.error().message).contains("does not increase"));
    std::vector<StimTimingSample> still{{0, 5, 0}, {0.008, 5, 0}, {0.016, 5, 0}};
    auto st = stimTiming(still);
    QVERIFY(!st.ok());
    QVERIFY(QString::fromStdString(st.error().message).contains("does not move"));
  }
};

QTEST_GUILESS_MAIN(TestAlignment)
#include "TestAlignment.moc"
