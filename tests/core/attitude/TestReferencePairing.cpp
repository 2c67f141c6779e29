// SPDX-License-Identifier: GPL-3.0-or-later
// Live estimate - reference pairing (core/attitude/ReferencePairing.h): the
// interpolation at the reference's time, across the heading wrap, references
// that arrive before and after the estimates of their instant, the bounds,
// the lag and the delay search that finds it.
#include <QtTest>
#include <cmath>
#include <numbers>

#include "attitude/ReferencePairing.h"

using namespace rimu::attitude;

namespace {
constexpr double kDeg = std::numbers::pi / 180;
AttitudeEstimate estimate(double t, double heading_deg, double pitch_deg = 0) {
  AttitudeEstimate e;
  e.t_s = t;
  e.valid = true;
  e.q_nb = Eigen::AngleAxisd(heading_deg * kDeg, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY());
  return e;
}
double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? std::nan("") : std::sqrt(s / double(v.size()));
}
}  // namespace

class TestReferencePairing : public QObject {
  Q_OBJECT
 private slots:
  // Heading 10 deg/s, estimates every 0.1 s; a reference newer than the
  // newest estimate waits for it, an older one is interpolated from the
  // history, both at their own time stamp.
  void interpolatesAtTheReferenceTime() {
    ReferencePairing p(true);
    p.addEstimate(estimate(0.0, 0.0));
    p.addEstimate(estimate(0.1, 1.0));
    p.addReference(0.15, {0.0, 0.0, 0.0});  // newer: waits
    QCOMPARE(p.compared(), size_t(0));
    QCOMPARE(p.pending(), size_t(1));
    p.addEstimate(estimate(0.2, 2.0));
    QCOMPARE(p.compared(), size_t(1));
    QCOMPARE(p.pending(), size_t(0));
    p.addReference(0.05, {0.0, 0.0, 0.0});  // older: from the history
    QCOMPARE(p.compared(), size_t(2));
    QCOMPARE(p.pairs()[0].t_s, 0.15);
    QVERIFY(std::abs(p.pairs()[0].est_deg[0] - 1.5) < 1e-9);
    QVERIFY(std::abs(p.pairs()[1].est_deg[0] - 0.5) < 1e-9);
    const auto d = p.differences();
    QVERIFY(std::abs(d[0][0] - 1.5) < 1e-9 && std::abs(d[0][1] - 0.5) < 1e-9);
  }

  void headingAcrossTheWrap() {
    ReferencePairing p(true);
    p.addEstimate(estimate(0.0, 179.0));
    p.addEstimate(estimate(0.1, -179.0));
    p.addReference(0.05, {-180.0, 0.0, 0.0});
    QCOMPARE(p.compared(), size_t(1));
    QVERIFY2(std::abs(std::abs(p.pairs()[0].est_deg[0]) - 180.0) < 1e-9,
             qPrintable(QString::number(p.pairs()[0].est_deg[0])));
    QVERIFY(std::abs(p.differences()[0][0]) < 1e-9);  // not 360
  }

  // Older than the history, or while the filter (re)initialises: not compared.
  void invalidEstimatesAndOldReferencesAreNotCompared() {
    ReferencePairing p(true, {.max_pairs = 100, .max_pending = 10, .history_s = 1.0});
    for (int i = 0; i <= 30; ++i) p.addEstimate(estimate(0.1 * i, 0.0));
    p.addReference(0.5, {0, 0, 0});  // 2.5 s before the newest, history 1 s
    QCOMPARE(p.compared(), size_t(0));
    AttitudeEstimate bad = estimate(3.1, 0.0);
    bad.valid = false;
    p.addEstimate(bad);
    p.addReference(3.0, {0, 0, 0});  // waits: no history
    QCOMPARE(p.compared(), size_t(0));
    p.addEstimate(estimate(3.2, 0.0));  // the reference is older than the new history
    QCOMPARE(p.compared(), size_t(0));
    QCOMPARE(p.pending(), size_t(0));
    QVERIFY(!p.last().valid || p.last().t_s == 3.2);
  }

  void boundedAndDifferencesOnly() {
    ReferencePairing p(false, {.max_pairs = 10, .max_pending = 5, .history_s = 5.0});
    for (int i = 0; i < 20; ++i) p.addReference(0.1 * i, {1.0, 2.0, 3.0});
    QCOMPARE(p.pending(), size_t(5));  // the oldest dropped
    p.addEstimate(estimate(0.0, 0.0));
    p.addEstimate(estimate(2.0, 0.0));
    QCOMPARE(p.compared(), size_t(5));
    for (int i = 0; i < 40; ++i) {
      p.addEstimate(estimate(2.0 + 0.1 * (i + 1), 0.0));
      p.addReference(2.0 + 0.1 * i, {1.0, 2.0, 3.0});
    }
    QCOMPARE(p.compared(), size_t(10));
    QVERIFY(p.pairs().empty());
    const auto d = p.differences();
    QCOMPARE(d[0].size(), size_t(10));
    QVERIFY(std::abs(d[0][9] + 1.0) < 1e-6 && std::abs(d[2][9] + 3.0) < 1e-6);
  }

  // Heading at 10 deg/s: a lag of +0.2 s compares every reference with the
  // estimate 0.2 s later, 2 deg more, for the pairs kept before the change too.
  void lagMovesTheKeptPairs() {
    ReferencePairing p(true);
    for (int i = 0; i <= 100; ++i) {
      p.addEstimate(estimate(0.01 * i, 0.1 * i));
      if (i % 2 == 0) p.addReference(0.01 * i, {0.1 * i, 0.0, 0.0});
    }
    QVERIFY(rms(p.differences()[0]) < 1e-9);
    p.setLag(0.2);
    const auto& pairs = p.pairs();
    QVERIFY(std::abs(pairs[10].est_deg[0] - (pairs[10].ref_deg[0] + 2.0)) < 1e-6);
    QVERIFY(std::abs(pairs.back().est_deg[0] - 10.0) < 1e-9);  // held at the end
    for (int i = 101; i <= 140; ++i) {
      p.addEstimate(estimate(0.01 * i, 0.1 * i));
      if (i % 2 == 0) p.addReference(0.01 * i - 0.2, {0.1 * i - 2.0, 0.0, 0.0});
    }
    QVERIFY(std::abs(p.differences()[0].back() - 2.0) < 1e-6);
  }

  // The reference shows the motion 0.3 s late: the search returns the offset
  // that, applied as the lag, makes the pairs agree.
  void delaySearchFindsTheReferenceDelay() {
    ReferencePairing p(true);
    auto heading = [](double t) { return 30 * std::sin(2 * std::numbers::pi * 0.2 * t); };
    auto pitch = [](double t) { return 10 * std::sin(2 * std::numbers::pi * 0.13 * t); };
    const double delay = 0.3;
    for (int i = 0; i < 100 * 60; ++i) {
      const double t = 0.01 * i;
      p.addEstimate(estimate(t, heading(t), pitch(t)));
      if (i % 2 == 0) p.addReference(t, {heading(t - delay), pitch(t - delay), 0.0});
    }
    const double before = rms(p.differences()[0]);
    QVERIFY(before > 5);
    const auto o = searchReferenceDelay(p.pairs(), {});
    QVERIFY2(o.ok(), o.ok() ? "" : o.error().message.c_str());
    QVERIFY2(std::abs(o->offset_s + delay) < 0.01, qPrintable(QString::number(o->offset_s)));
    QVERIFY(o->span_s > 59 && o->span_s < 61);
    p.setLag(o->offset_s);
    const std::vector<double> h = p.differences()[0];
    const std::vector<double> inner(h.begin() + 100, h.end() - 100);
    QVERIFY2(rms(inner) < 0.1, qPrintable(QString::number(rms(inner))));
  }

  void delaySearchNeedsMotion() {
    ReferencePairing p(true);
    for (int i = 0; i < 1000; ++i) {
      p.addEstimate(estimate(0.02 * i, 5.0 + 0.01 * i * 0.02));
      p.addReference(0.02 * i, {5.0, 0.0, 0.0});
    }
    const auto o = searchReferenceDelay(p.pairs(), {});
    QVERIFY(!o.ok());
    QVERIFY2(o.error().message.starts_with("needs motion: the estimate turned at 0.01 deg/s RMS"),
             o.error().message.c_str());
    QVERIFY(!searchReferenceDelay({}, {}).ok());
  }

  void angleRateUnwrapsHeading() {
    const std::vector<double> t{0, 1, 2, 3, 4, 5}, h{170, 175, 180, -175, -170, -165}, z(6, 0.0);
    const auto r = angleRateDeg(t, h, z, z);
    QVERIFY(std::isnan(r[0]) && std::isnan(r[1]) && std::isnan(r[4]));
    QVERIFY(std::abs(r[2] - 5.0) < 1e-9 && std::abs(r[3] - 5.0) < 1e-9);
  }

  void histogramSharesPerBin() {
    const auto h = centredHistogram({-1.0, 0.0, 0.5, 2.0, std::nan("")}, 1.0, 4);
    QCOMPARE(h.size(), size_t(4));
    QCOMPARE(h[0], 25.0);
    QCOMPARE(h[1], 0.0);
    QCOMPARE(h[2], 25.0);
    QCOMPARE(h[3], 25.0);  // 2.0 lies outside but counts in the total
    QCOMPARE(centredHistogram({}, 1.0, 3), std::vector<double>(3, 0.0));
  }
};

QTEST_GUILESS_MAIN(TestReferencePairing)
#include "TestReferencePairing.moc"
