// SPDX-License-Identifier: GPL-3.0-or-later
// The accuracy anchors of issue #6 on the simulated cube (fused, six boards):
// static heading trend < 0.1 mdeg/s with the latitude given; the flight
// profile against the simulator's truth: heading < 0.5 deg and inclination
// < 0.3 deg RMSE (BROAD decomposition of the error quaternion).
#include <QtTest>
#include <cmath>

#include "AttitudeSim.h"

using namespace rimu;
using namespace rimu::attitude;

namespace {

EskfParams simParams() {
  // The fused gyro of the default cube: ARW ~0.07 deg/sqrt(h), BI ~2 deg/h.
  EskfParams p = EskfParams::fromNoise(0.07 / 60 * test::kDeg, 2.0 / 3600 * test::kDeg, 0);
  // Scale-factor / misalignment class of the fused cube (the boards' scale
  // errors are 600-3100 ppm, misalignments 1-4 mrad): 0.2 % instead of the
  // default 0.5 % of a single consumer IMU.
  p.gyr_motion_noise_rthz = 0.002;
  // A homogeneous lab field: the fused magnetometer's heading noise is
  // ~4e-4 rad/sqrt(Hz) (0.12 uT over 25.7 uT horizontal at 125 Hz); 0.1
  // leaves room for residual inhomogeneity (the default 0.5 is BROAD's).
  p.mag_noise_rad_rthz = 0.1;
  p.latitude_rad = 40.85 * test::kDeg;  // the simulator's default latitude
  p.earth_rate = true;
  return p;
}

struct Errs {
  double heading_rmse = 0, incl_rmse = 0, total_rmse = 0;
  std::vector<double> t, heading_deg;
};

Errs errors(const test::AttitudeRun& r, double skip_s) {
  Errs e;
  std::vector<double> h, i, tot;
  for (size_t k = 0; k < r.t.size(); ++k) {
    if (r.t[k] < skip_s || !r.truth[k].coeffs().allFinite()) continue;
    const ErrorAngles a = errorAngles(r.est[k], r.truth[k]);
    h.push_back(a.heading_deg);
    i.push_back(a.inclination_deg);
    tot.push_back(a.total_deg);
    e.t.push_back(r.t[k]);
    e.heading_deg.push_back(headingPitchRoll(r.est[k])[0] / test::kDeg);
  }
  e.heading_rmse = diffStats(h).rmse;
  e.incl_rmse = diffStats(i).rmse;
  e.total_rmse = diffStats(tot).rmse;
  return e;
}

}  // namespace

class TestAttitudeSim : public QObject {
  Q_OBJECT
 private slots:
  void flightAgainstTruth() {
    auto r = test::runAttitude("flight", 0, simParams());
    QVERIFY2(r.ok(), r.ok() ? "" : r.error().message.c_str());
    QVERIFY(r->t.size() > 15000);
    const Errs e = errors(*r, 1.0);
    qInfo("flight: heading RMSE %.3f deg, inclination RMSE %.3f deg, total %.3f deg",
          e.heading_rmse, e.incl_rmse, e.total_rmse);
    QVERIFY2(e.heading_rmse < 0.5, qPrintable(QString::number(e.heading_rmse)));
    QVERIFY2(e.incl_rmse < 0.3, qPrintable(QString::number(e.incl_rmse)));
  }
  // The disturbed cases of BROAD, simulated (sim/Disturbances.h) on the
  // fused flight with the default parameters: each mechanism of the filter
  // against the disturbance it is there for, and the same run with the
  // mechanism switched off, which must be clearly worse.
  void disturbancesAreRejected() {
    EskfParams p;
    applyGyroNoise(p, test::fusedAllanNoise());
    struct Case {
      const char* name;
      const char* spec;
      bool heading;  // which error the mechanism protects
      void (*off)(EskfParams&);
      double ratio;  // on / off must stay below this (0: not compared)
    } cases[] = {
        {"stationary magnet 30 uT, 20 s", "magnet@40+20:30", true,
         [](EskfParams& q) {
           q.mag_norm_tol = 10;
           q.mag_dip_tol_rad = 3.14;
         },
         0.5},
        {"attached magnet 15 uT, 80 s", "attached-magnet@30+80:15", true,
         [](EskfParams& q) {
           q.mag_norm_tol = 10;
           q.mag_dip_tol_rad = 3.14;
         },
         0.5},
        {"taps 10 g, 1/s for 100 s", "tap@20+100:10,1", false,
         // A knock leaves no net velocity: the ring averages out even in a
         // plain gravity update (measured 0.16 deg against 0.14 deg); only
         // the bound below applies.
         [](EskfParams& q) {
           q.acc_lp_tau_s = 0;
           q.acc_gate_chi2 = 0;
         },
         0},
    };
    for (const auto& c : cases) {
      EskfParams off = p;
      c.off(off);
      auto on = test::runAttitude("flight", 0, p, 3, true, {c.spec});
      auto no = test::runAttitude("flight", 0, off, 3, true, {c.spec});
      QVERIFY2(on.ok() && no.ok(), c.name);
      const Errs a = errors(*on, 1.0), b = errors(*no, 1.0);
      const double ea = c.heading ? a.heading_rmse : a.incl_rmse;
      const double eb = c.heading ? b.heading_rmse : b.incl_rmse;
      qInfo("%s: %s RMSE %.3f deg (total %.3f), without the mechanism %.3f deg", c.name,
            c.heading ? "heading" : "inclination", ea, a.total_rmse, eb);
      if (c.ratio > 0) QVERIFY2(ea < c.ratio * eb, c.name);
      QVERIFY2(a.total_rmse < 1.0, c.name);
    }
  }

  // Issue #6 with the DEFAULT parameters: only the gyro process noise comes
  // from the fused source's Allan parameters (as `rimu attitude --weights`
  // takes them); heading noise, scale noise and every other field keep their
  // defaults. Seeds 1-3.
  void staticHeadingTrendDefaultsFromAllan() {
    EskfParams p;
    applyGyroNoise(p, test::fusedAllanNoise());
    p.latitude_rad = 40.85 * test::kDeg;
    p.earth_rate = true;
    for (uint64_t seed : {1, 2, 3}) {
      auto r = test::runAttitude("static", 300, p, seed);
      QVERIFY2(r.ok(), r.ok() ? "" : r.error().message.c_str());
      const Errs e = errors(*r, 20.0);
      const double trend_mdps = linearTrend(e.t, unwrapDeg(e.heading_deg)) * 1000;
      qInfo(
          "static, defaults from Allan, seed %d: heading trend %.4f mdeg/s, heading RMSE %.3f deg",
          int(seed), trend_mdps, e.heading_rmse);
      QVERIFY2(std::abs(trend_mdps) < 0.1, qPrintable(QString::number(trend_mdps)));
      QVERIFY(e.heading_rmse < 0.5);
    }
  }
  void staticHeadingTrend() {
    auto r = test::runAttitude("static", 300, simParams());
    QVERIFY2(r.ok(), r.ok() ? "" : r.error().message.c_str());
    const Errs e = errors(*r, 20.0);
    const double trend_mdps = linearTrend(e.t, unwrapDeg(e.heading_deg)) * 1000;
    qInfo("static: heading trend %.4f mdeg/s, heading RMSE %.3f deg", trend_mdps, e.heading_rmse);
    QVERIFY2(std::abs(trend_mdps) < 0.1, qPrintable(QString::number(trend_mdps)));
    QVERIFY(e.heading_rmse < 0.5);
  }
};

QTEST_GUILESS_MAIN(TestAttitudeSim)
#include "TestAttitudeSim.moc"
