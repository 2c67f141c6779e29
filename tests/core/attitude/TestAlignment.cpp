// SPDX-License-Identifier: GPL-3.0-or-later
// core/attitude/Alignment: the constant mounting rotation between two
// quaternion series, and the STIM300 timing from its counter and latency.
#include <QtTest>
#include <cmath>
#include <random>

#include "attitude/Alignment.h"
#include "attitude/AttitudeCompare.h"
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
  void mountingAndHeadingOffsetJointly() {
    // A reference B that rolls and pitches by up to ~25 deg while it turns
    // (a hand-held or vehicle motion, not a full tumble), and an estimate
    // A = q_h (x) B (x) q_m (x) noise: a 4 deg heading offset of the earth
    // frames and a (2, -1.5, 3) deg mounting, 0.2 deg of noise per axis.
    const Quaterniond qm = rotvec(Vector3d(2.0, -1.5, 3.0) * kDeg);
    const double psi = 4.0;
    const Quaterniond qh(Eigen::AngleAxisd(psi * kDeg, Vector3d::UnitZ()));
    std::mt19937 rng(11);
    std::normal_distribution<double> n(0, 0.2 * kDeg);
    std::vector<Quaterniond> a, b;
    for (int i = 0; i < 6000; ++i) {
      const double t = i * 0.01;
      const Quaterniond qb(Eigen::AngleAxisd(0.3 * t, Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(0.35 * std::sin(0.9 * t), Vector3d::UnitY()) *
                           Eigen::AngleAxisd(0.4 * std::cos(0.55 * t), Vector3d::UnitX()));
      Quaterniond qa = qh * qb * qm * rotvec(Vector3d(n(rng), n(rng), n(rng)));
      if (i % 3 == 0) qa.coeffs() = -qa.coeffs();
      a.push_back(qa);
      b.push_back(qb);
    }
    auto j = estimateMountingAndHeading(a, b);
    QVERIFY(j.ok());
    QCOMPARE(j->n, size_t(6000));
    QVERIFY(j->separable);
    QVERIFY2(j->vertical_spread_deg > 10, qPrintable(QString::number(j->vertical_spread_deg)));
    const double errM = 2 * std::acos(std::min(1.0, std::abs(j->q_m.dot(qm)))) / kDeg;
    const double errH = std::abs(j->heading_offset_deg - psi);
    qInfo("joint: mounting error %.4f deg, heading offset %.4f deg (error %.4f), residual %.3f deg",
          errM, j->heading_offset_deg, errH, j->residual_rms_deg);
    QVERIFY2(errM < 0.05, qPrintable(QString::number(errM)));
    QVERIFY2(errH < 0.05, qPrintable(QString::number(errH)));
    QVERIFY((j->rotvec_deg - Vector3d(2.0, -1.5, 3.0)).norm() < 0.05);
    QVERIFY2(std::abs(j->residual_rms_deg - 0.2 * std::sqrt(3.0)) < 0.03,
             qPrintable(QString::number(j->residual_rms_deg)));

    // One after the other (what rimu compare did): the mounting by the
    // Markley average of q_B^-1 (x) q_A, then the heading offset as the
    // circular mean of the heading errors left. The vertical stays near B's
    // z axis, so the mounting takes most of the heading offset as a turn
    // about that axis: both come out wrong, and the residual is far above
    // the noise.
    auto m = estimateMounting(a, b);
    QVERIFY(m.ok());
    std::vector<double> hs;
    for (size_t i = 0; i < a.size(); ++i)
      hs.push_back(errorAngles(a[i], b[i] * m->q_m).heading_signed_deg);
    const double seqH = circularMeanDeg(hs);
    const double seqErrM = 2 * std::acos(std::min(1.0, std::abs(m->q_m.dot(qm)))) / kDeg;
    qInfo("sequential: mounting error %.3f deg, heading offset %.3f deg, residual %.3f deg",
          seqErrM, seqH, m->residual_rms_deg);
    QVERIFY2(seqErrM > 1.0, qPrintable(QString::number(seqErrM)));
    QVERIFY2(std::abs(seqH - psi) > 1.0, qPrintable(QString::number(seqH)));
    QVERIFY(m->residual_rms_deg > 3 * j->residual_rms_deg);
  }

  void headingOffsetNotSeparableWithoutTilt() {
    // B only turns about the vertical: a heading offset and a mounting turn
    // about B's z axis are the same rotation. The estimate says so, keeps
    // psi = 0 and puts everything in q_m, which still fits exactly.
    const Quaterniond qm = rotvec(Vector3d(1.0, 0.5, 3.0) * kDeg);
    const Quaterniond qh(Eigen::AngleAxisd(4 * kDeg, Vector3d::UnitZ()));
    std::vector<Quaterniond> a, b;
    for (int i = 0; i < 1000; ++i) {
      const Quaterniond qb(Eigen::AngleAxisd(0.01 * i, Vector3d::UnitZ()));
      a.push_back(qh * qb * qm);
      b.push_back(qb);
    }
    auto j = estimateMountingAndHeading(a, b);
    QVERIFY(j.ok());
    QVERIFY(!j->separable);
    QVERIFY(j->vertical_spread_deg < 1e-6);
    QCOMPARE(j->heading_offset_deg, 0.0);
    QVERIFY2(j->residual_rms_deg < 1e-6, qPrintable(QString::number(j->residual_rms_deg)));
    QVERIFY(std::abs(j->rotvec_deg.z() - 7.0) < 0.01);  // 3 + 4 deg about z
    std::vector<Quaterniond> shorter(3, Quaterniond::Identity());
    QVERIFY(!estimateMountingAndHeading(shorter, b).ok());
    std::vector<Quaterniond> nan(b.size(), Quaterniond(std::nan(""), 0, 0, 0));
    QVERIFY(!estimateMountingAndHeading(nan, b).ok());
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
