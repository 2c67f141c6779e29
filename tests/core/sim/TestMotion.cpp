// SPDX-License-Identifier: GPL-3.0-or-later
// Motion profiles: attitude, rate, angular acceleration and linear
// acceleration are mutually consistent (integration and differentiation at
// 1 kHz), smooth, and follow the documented scripts; Euler angles; the
// --truth writer.
#include <QTemporaryDir>
#include <QTest>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "model/Earth.h"
#include "model/Turntable.h"
#include "sim/Motion.h"
#include "sim/Truth.h"

using namespace rimu::sim;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDt_s = 1e-3;    // 1 kHz integration and sampling
constexpr double kFd_s = 1e-5;    // central-difference step for dw
constexpr double kAfter_s = 3.0;  // checked beyond the natural duration

double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double s = (a.conjugate() * b).vec().norm();
  return 2.0 * std::asin(std::min(1.0, s));
}

// Plain arrays in the 1 kHz loops: the tests run unoptimised under
// sanitizers, where Eigen temporaries dominate the run time.
using A3 = std::array<double, 3>;
using A4 = std::array<double, 4>;  // w, x, y, z
struct K {
  A4 q;
  A3 w, dw, a;
};
K plain(const Kinematics& k) {
  return {{k.q_nb.w(), k.q_nb.x(), k.q_nb.y(), k.q_nb.z()},
          {k.w_b_radps.x(), k.w_b_radps.y(), k.w_b_radps.z()},
          {k.dw_b_radps2.x(), k.dw_b_radps2.y(), k.dw_b_radps2.z()},
          {k.a_n_mps2.x(), k.a_n_mps2.y(), k.a_n_mps2.z()}};
}
double norm3(const A3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
// q (x) (0, w) / 2
A4 qdot(const A4& q, const A3& w) {
  return {0.5 * (-q[1] * w[0] - q[2] * w[1] - q[3] * w[2]),
          0.5 * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]),
          0.5 * (q[0] * w[1] - q[1] * w[2] + q[3] * w[0]),
          0.5 * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0])};
}
A4 axpy(const A4& q, double h, const A4& d) {
  return {q[0] + h * d[0], q[1] + h * d[1], q[2] + h * d[2], q[3] + h * d[3]};
}
// Rotation angle between unit quaternions a and b.
double angle4(const A4& a, const A4& b) {
  const double dot = std::abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
  // 2 acos(dot) is ill-conditioned near 1; use the vector part of a* b.
  const double x = a[0] * b[1] - a[1] * b[0] - a[2] * b[3] + a[3] * b[2];
  const double y = a[0] * b[2] + a[1] * b[3] - a[2] * b[0] - a[3] * b[1];
  const double z = a[0] * b[3] - a[1] * b[2] + a[2] * b[1] - a[3] * b[0];
  return 2.0 * std::atan2(std::sqrt(x * x + y * y + z * z), dot);
}
// Vector v rotated by the inverse of q (NED -> body).
A3 toBody(const A4& q, const A3& v) {
  const Eigen::Quaterniond e(q[0], q[1], q[2], q[3]);
  const Eigen::Vector3d r = e.conjugate() * Eigen::Vector3d(v[0], v[1], v[2]);
  return {r.x(), r.y(), r.z()};
}

std::unique_ptr<MotionProfile> make(const std::string& name, double heading = 0) {
  auto r = makeMotionProfile(name, heading);
  if (!r.ok()) qFatal("%s", r.error().message.c_str());
  return std::move(r).value();
}

// One pass over a profile at 1 kHz collecting everything the slots assert.
struct Sweep {
  double duration_s = 0;
  double maxAttitudeErr_rad = 0;   // RK4 of w_b vs q(t)
  double maxDwErr_radps2 = 0;      // dw_b vs central difference of w_b
  double maxStepRate_radps2 = 0;   // max |w(t+dt) - w(t)| / dt
  double maxDw_radps2 = 0;         // max |dw_b| at the samples
  double maxSimpsonErr_radps = 0;  // |dw - Simpson of dw over the step|
  double maxRate_radps = 0;
  double maxSpecificForce_g = 0;
  double maxTiltOfForce_deg = 0;  // angle of the body specific force from -z
  double maxSpeed_mps = 0;
  double minZ_m = 0;
  double lowRateTime_s = 0;  // time with 5 <= |w| <= 15 deg/s
  Eigen::Vector3d finalV_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d finalP_m = Eigen::Vector3d::Zero();
  bool holdsFinalPose = true;
  QString holdFailure;
};

Sweep sweep(const MotionProfile& p, double duration_s) {
  Sweep s;
  s.duration_s = duration_s;
  const long n = std::lround((duration_s + kAfter_s) / kDt_s);
  K k0 = plain(p.at(0.0));
  A4 q = k0.q;
  A3 v{}, pos{};
  const K kEnd = plain(p.at(duration_s));
  for (long i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kDt_s;
    const K km = plain(p.at(t + 0.5 * kDt_s));
    const K k1 = plain(p.at(t + kDt_s));
    // Attitude: RK4 of qdot = q (x) (0, w) / 2 from q(0).
    const A4 a1 = qdot(q, k0.w);
    const A4 a2 = qdot(axpy(q, 0.5 * kDt_s, a1), km.w);
    const A4 a3 = qdot(axpy(q, 0.5 * kDt_s, a2), km.w);
    const A4 a4 = qdot(axpy(q, kDt_s, a3), k1.w);
    double qn = 0;
    for (size_t c = 0; c < 4; ++c) {
      q[c] += kDt_s / 6.0 * (a1[c] + 2.0 * a2[c] + 2.0 * a3[c] + a4[c]);
      qn += q[c] * q[c];
    }
    for (double& c : q) c /= std::sqrt(qn);
    s.maxAttitudeErr_rad = std::max(s.maxAttitudeErr_rad, angle4(q, k1.q));
    // Angular acceleration against the central difference of the rate
    // (every 10 ms).
    if (i > 0 && i % 10 == 0) {
      const K kp = plain(p.at(t + kFd_s)), kmn = plain(p.at(t - kFd_s));
      A3 e;
      for (size_t c = 0; c < 3; ++c) e[c] = (kp.w[c] - kmn.w[c]) / (2 * kFd_s) - k0.dw[c];
      s.maxDwErr_radps2 = std::max(s.maxDwErr_radps2, norm3(e));
    }
    // Continuity of the rate: the step, and the step minus Simpson of dw.
    A3 step, simpsonErr, f_n;
    for (size_t c = 0; c < 3; ++c) {
      step[c] = k1.w[c] - k0.w[c];
      simpsonErr[c] = step[c] - kDt_s / 6.0 * (k0.dw[c] + 4.0 * km.dw[c] + k1.dw[c]);
      // Linear motion: Simpson for velocity, exact-for-quadratic for position.
      pos[c] += kDt_s * v[c] + kDt_s * kDt_s / 6.0 * (k0.a[c] + 2.0 * km.a[c]);
      v[c] += kDt_s / 6.0 * (k0.a[c] + 4.0 * km.a[c] + k1.a[c]);
      f_n[c] = k0.a[c] - (c == 2 ? rimu::model::kStandardGravity_mps2 : 0.0);
    }
    s.maxStepRate_radps2 = std::max(s.maxStepRate_radps2, norm3(step) / kDt_s);
    s.maxDw_radps2 = std::max({s.maxDw_radps2, norm3(k0.dw), norm3(km.dw)});
    s.maxSimpsonErr_radps = std::max(s.maxSimpsonErr_radps, norm3(simpsonErr));
    const double rate = norm3(k0.w);
    s.maxRate_radps = std::max(s.maxRate_radps, rate);
    if (rate >= 5 * kDeg && rate <= 15 * kDeg) s.lowRateTime_s += kDt_s;
    s.maxSpeed_mps = std::max(s.maxSpeed_mps, norm3(v));
    s.minZ_m = std::min(s.minZ_m, pos[2]);
    s.maxSpecificForce_g = std::max(s.maxSpecificForce_g, norm3(f_n) / rimu::model::kStandardGravity_mps2);
    if (i % 10 == 0) {
      const A3 f_b = toBody(k0.q, f_n);
      const double tilt = std::acos(std::clamp(-f_b[2] / norm3(f_b), -1.0, 1.0)) / kDeg;
      s.maxTiltOfForce_deg = std::max(s.maxTiltOfForce_deg, tilt);
    }
    // After the script: at rest in the final pose.
    if (t >= duration_s && s.holdsFinalPose) {
      if (k0.w != A3{} || k0.dw != A3{} || k0.a != A3{} || angle4(k0.q, kEnd.q) > 1e-12) {
        s.holdsFinalPose = false;
        s.holdFailure = QString("not at rest at t = %1 s").arg(t);
      }
    }
    k0 = k1;
  }
  s.finalV_mps = Eigen::Vector3d(v[0], v[1], v[2]);
  s.finalP_m = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  return s;
}

const char* kSweptProfiles[] = {"static", "turntable", "tumble", "flight"};

// Maximal runs of samples (1 ms) satisfying pred, as [start, end] times.
template <class Pred>
std::vector<std::pair<double, double>> runs(const MotionProfile& p, double end_s, Pred pred) {
  std::vector<std::pair<double, double>> out;
  const long n = std::lround(end_s / kDt_s);
  long start = -1;
  for (long i = 0; i <= n; ++i) {
    const bool in = i < n && pred(p.at(static_cast<double>(i) * kDt_s));
    if (in && start < 0) start = i;
    if (!in && start >= 0) {
      out.emplace_back(static_cast<double>(start) * kDt_s, static_cast<double>(i - 1) * kDt_s);
      start = -1;
    }
  }
  return out;
}

}  // namespace

class TestMotion : public QObject {
  Q_OBJECT
  std::map<std::string, Sweep> sweeps_;

 private slots:
  void initTestCase() {
    for (const char* name : kSweptProfiles) {
      auto p = make(name, 0.0);
      const double d = p->naturalDuration_s() > 0 ? p->naturalDuration_s() : 10.0;
      const Sweep& s = sweeps_[name] = sweep(*p, d);
      qInfo(
          "%s: %.0f s, attitude err %.2e rad, dw err %.2e rad/s^2, Simpson err %.2e rad/s, "
          "max rate %.1f deg/s, max dw %.1f rad/s^2, max |f| %.3f g, force tilt %.2f deg, "
          "final v %.2e m/s, final p %.2e m, max speed %.2f m/s, min z %.3f m",
          name, d, s.maxAttitudeErr_rad, s.maxDwErr_radps2, s.maxSimpsonErr_radps,
          s.maxRate_radps / kDeg, s.maxDw_radps2, s.maxSpecificForce_g, s.maxTiltOfForce_deg,
          s.finalV_mps.norm(), s.finalP_m.norm(), s.maxSpeed_mps, s.minZ_m);
    }
  }

  void names() {
    QCOMPARE(motionProfileNames(),
             (std::vector<std::string>{"static", "turntable", "tumble", "flight"}));
    for (const std::string& n : motionProfileNames()) QCOMPARE(make(n)->name(), n);
  }
  void unknownProfileIsAnError() {
    auto r = makeMotionProfile("loop");
    QVERIFY(!r.ok());
    QCOMPARE(
        r.error().message,
        std::string(
            "unknown motion profile 'loop' (expected one of: static, turntable, tumble, flight)"));
    auto h = makeMotionProfile("static", std::nan(""));
    QVERIFY(!h.ok());
    QVERIFY(h.error().message.find("initial heading") != std::string::npos);
  }
  void naturalDurations() {
    QCOMPARE(make("static")->naturalDuration_s(), 0.0);
    // 5 s lead + 18 x (1 + 10 + 1 + 5 s)
    QVERIFY(std::abs(make("turntable")->naturalDuration_s() - 311.0) < 1e-9);
    const double tumble = make("tumble")->naturalDuration_s();
    QVERIFY2(tumble > 16 * 10.0 + 15 * 3.0 - 1e-9 && tumble < 300.0,
             qPrintable(QString::number(tumble)));
    const double flight = make("flight")->naturalDuration_s();
    QVERIFY2(flight > 100.0 && flight < 200.0, qPrintable(QString::number(flight)));
  }

  void staticIsLevelAndStill() {
    auto p = make("static", 37.5);
    for (double t : {0.0, 1.0, 100.0, 1e5}) {
      const Kinematics k = p->at(t);
      const Eigen::Vector3d hpr = headingPitchRoll_deg(k.q_nb);
      QVERIFY(std::abs(hpr.x() - 37.5) < 1e-12);
      QVERIFY(std::abs(hpr.y()) < 1e-12 && std::abs(hpr.z()) < 1e-12);
      QVERIFY(k.w_b_radps == Eigen::Vector3d::Zero());
      QVERIFY(k.dw_b_radps2 == Eigen::Vector3d::Zero());
      QVERIFY(k.a_n_mps2 == Eigen::Vector3d::Zero());
    }
  }

  void rateIntegratesToAttitude() {
    for (const char* name : kSweptProfiles) {
      const Sweep& s = sweeps_.at(name);
      QVERIFY2(s.maxAttitudeErr_rad < 1e-6,
               qPrintable(QString("%1: %2 rad").arg(name).arg(s.maxAttitudeErr_rad)));
    }
    QVERIFY(sweeps_.at("turntable").maxRate_radps > 149.9 * kDeg);  // it did move
  }
  void angularAccelerationIsDerivativeOfRate() {
    for (const char* name : kSweptProfiles) {
      const Sweep& s = sweeps_.at(name);
      QVERIFY2(s.maxDwErr_radps2 < 1e-5,
               qPrintable(QString("%1: %2 rad/s^2").arg(name).arg(s.maxDwErr_radps2)));
    }
  }
  void rateIsContinuous() {
    for (const char* name : kSweptProfiles) {
      const Sweep& s = sweeps_.at(name);
      // No step larger than the peak angular acceleration allows...
      QVERIFY2(s.maxStepRate_radps2 <= s.maxDw_radps2 * (1 + 1e-3) + 1e-12,
               qPrintable(QString("%1: step %2 > max dw %3")
                              .arg(name)
                              .arg(s.maxStepRate_radps2)
                              .arg(s.maxDw_radps2)));
      // ...and each step is the integral of dw over it (a jump would show).
      QVERIFY2(s.maxSimpsonErr_radps < 1e-6,
               qPrintable(QString("%1: %2 rad/s").arg(name).arg(s.maxSimpsonErr_radps)));
    }
  }
  void accelerationEndsAtRest() {
    for (const char* name : kSweptProfiles) {
      const Sweep& s = sweeps_.at(name);
      QVERIFY2(s.finalV_mps.norm() < 1e-6,
               qPrintable(QString("%1: %2 m/s").arg(name).arg(s.finalV_mps.norm())));
      QVERIFY2(s.finalP_m.norm() < 1e-4,
               qPrintable(QString("%1: %2 m").arg(name).arg(s.finalP_m.norm())));
    }
  }
  void holdsFinalPoseAfterScript() {
    for (const char* name : kSweptProfiles) {
      const Sweep& s = sweeps_.at(name);
      QVERIFY2(s.holdsFinalPose, qPrintable(QString("%1: %2").arg(name, s.holdFailure)));
    }
    auto p = make("tumble");
    const Kinematics k = p->at(p->naturalDuration_s() + 1e6);
    QVERIFY(angleBetween(k.q_nb, Eigen::Quaterniond::Identity()) < 1e-9);  // tumble ends level
  }
  void badTimesGiveTheStart() {
    auto p = make("flight", 10.0);
    const Kinematics k0 = p->at(0.0);
    for (double t : {-5.0, std::nan(""), -std::numeric_limits<double>::infinity()}) {
      const Kinematics k = p->at(t);
      QVERIFY(k.q_nb.coeffs() == k0.q_nb.coeffs());
      QVERIFY(k.w_b_radps == Eigen::Vector3d::Zero());
    }
    const Kinematics kInf = p->at(std::numeric_limits<double>::infinity());
    QVERIFY(kInf.w_b_radps == Eigen::Vector3d::Zero());
    QVERIFY(std::isfinite(kInf.q_nb.w()));
  }

  void turntablePlateausAreExact() {
    const std::vector<rimu::model::TurntablePlateau> doc = rimu::model::turntablePlateaus();
    QCOMPARE(doc.size(), size_t{18});
    auto p = make("turntable", 20.0);
    // Runs of a constant non-zero rate.
    std::vector<std::pair<double, double>> plateaus;
    std::vector<Eigen::Vector3d> rates;
    Eigen::Vector3d cur = Eigen::Vector3d::Zero();
    double start = 0;
    const long n = std::lround((p->naturalDuration_s() + 1) / kDt_s);
    for (long i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) * kDt_s;
      const Eigen::Vector3d w = p->at(t).w_b_radps;
      if (w != cur) {
        if (cur != Eigen::Vector3d::Zero() && t - start > 1.0) {
          plateaus.emplace_back(start, t);
          rates.push_back(cur);
        }
        cur = w;
        start = t;
      }
    }
    QCOMPARE(rates.size(), doc.size());
    double maxRate = 0;
    for (size_t i = 0; i < doc.size(); ++i) {
      Eigen::Vector3d want = Eigen::Vector3d::Zero();
      want[doc[i].axis] = doc[i].rate_dps * (std::numbers::pi / 180.0);
      QVERIFY2(rates[i] == want, qPrintable(QString("plateau %1: %2 %3 %4")
                                                .arg(i)
                                                .arg(rates[i].x())
                                                .arg(rates[i].y())
                                                .arg(rates[i].z())));
      // 10 s long, starting after the lead, ramps and rests of the script.
      const double t0 = rimu::model::kTurntableLead_s + static_cast<double>(i) * 17.0 + rimu::model::kTurntableRamp_s;
      QVERIFY2(std::abs(plateaus[i].first - t0) <= 1.5 * kDt_s,
               qPrintable(QString::number(plateaus[i].first)));
      QVERIFY(std::abs(plateaus[i].second - plateaus[i].first - rimu::model::kTurntablePlateau_s) <= 2 * kDt_s);
      maxRate = std::max(maxRate, std::abs(doc[i].rate_dps));
    }
    QCOMPARE(maxRate, 150.0);
    QCOMPARE(doc[0].axis, 0);
    QCOMPARE(doc[6].axis, 1);
    QCOMPARE(doc[12].axis, 2);
    QCOMPARE(doc[4].rate_dps, 150.0);
    QCOMPARE(doc[5].rate_dps, -150.0);
    QVERIFY(sweeps_.at("turntable").maxRate_radps < 250 * kDeg);
    // Every +/- pair brings the table back: at each rest between pairs the pose is the start.
    for (size_t i = 1; i < doc.size(); i += 2) {
      const double tRest = rimu::model::kTurntableLead_s + static_cast<double>(i + 1) * 17.0 - 2.5;
      QVERIFY(angleBetween(p->at(tRest).q_nb, p->at(0).q_nb) < 1e-9);
    }
  }

  void tumbleVisitsItsPoses() {
    const std::vector<Eigen::Vector3d> poses = tumblePoses_hpr_deg();
    QVERIFY(poses.size() >= 12);
    const double h0 = 25.0;
    auto p = make("tumble", h0);
    const auto rests = runs(*p, p->naturalDuration_s() + 1.0, [](const Kinematics& k) {
      return k.w_b_radps == Eigen::Vector3d::Zero() && k.dw_b_radps2 == Eigen::Vector3d::Zero();
    });
    QCOMPARE(rests.size(), poses.size() + 1);  // and back to the first
    const Eigen::Quaterniond head(Eigen::AngleAxisd(h0 * kDeg, Eigen::Vector3d::UnitZ()));
    for (size_t i = 0; i < rests.size(); ++i) {
      QVERIFY2(
          rests[i].second - rests[i].first >= kTumbleRest_s - 2 * kDt_s || i + 1 == rests.size(),
          qPrintable(QString("rest %1: %2 s").arg(i).arg(rests[i].second - rests[i].first)));
      const Eigen::Vector3d& hpr = poses[i % poses.size()];
      const Eigen::Quaterniond want = head * quaternionFromHpr_deg(hpr.x(), hpr.y(), hpr.z());
      const Kinematics k = p->at(0.5 * (rests[i].first + rests[i].second));
      QVERIFY2(angleBetween(k.q_nb, want) < 1e-9, qPrintable(QString("pose %1").arg(i)));
      QVERIFY(k.a_n_mps2 == Eigen::Vector3d::Zero());
    }
    // Distinct orientations (at least 30 deg apart).
    for (size_t i = 0; i < poses.size(); ++i) {
      for (size_t j = i + 1; j < poses.size(); ++j) {
        const double a =
            angleBetween(quaternionFromHpr_deg(poses[i].x(), poses[i].y(), poses[i].z()),
                         quaternionFromHpr_deg(poses[j].x(), poses[j].y(), poses[j].z()));
        QVERIFY2(a > 30 * kDeg,
                 qPrintable(QString("poses %1 and %2: %3 deg").arg(i).arg(j).arg(a / kDeg)));
      }
    }
    // Every body axis points down and up once (gravity along +-axis in body).
    for (int axis = 0; axis < 3; ++axis) {
      for (double sign : {1.0, -1.0}) {
        bool found = false;
        for (const Eigen::Vector3d& hpr : poses) {
          const Eigen::Vector3d down_b =
              quaternionFromHpr_deg(hpr.x(), hpr.y(), hpr.z()).conjugate() *
              Eigen::Vector3d::UnitZ();
          found = found || sign * down_b[axis] > 1 - 1e-12;
        }
        QVERIFY2(found, qPrintable(QString("axis %1 sign %2").arg(axis).arg(sign)));
      }
    }
    // 45-deg tilts and corner poses: some pose has gravity off every axis.
    int oblique = 0;
    for (const Eigen::Vector3d& hpr : poses) {
      const Eigen::Vector3d d =
          quaternionFromHpr_deg(hpr.x(), hpr.y(), hpr.z()).conjugate() * Eigen::Vector3d::UnitZ();
      if (d.cwiseAbs().maxCoeff() < 0.99) ++oblique;
    }
    QVERIFY(oblique >= 6);
    const double maxRate = sweeps_.at("tumble").maxRate_radps;
    QVERIFY2(maxRate < 100 * kDeg && maxRate > 50 * kDeg,
             qPrintable(QString::number(maxRate / kDeg)));
  }

  void flightEnvelope() {
    const Sweep& s = sweeps_.at("flight");
    QVERIFY2(s.maxRate_radps <= 250 * kDeg, qPrintable(QString::number(s.maxRate_radps / kDeg)));
    QVERIFY2(s.maxRate_radps >= 170 * kDeg,
             qPrintable(QString::number(s.maxRate_radps / kDeg)));                   // fast turns
    QVERIFY2(s.lowRateTime_s > 10.0, qPrintable(QString::number(s.lowRateTime_s)));  // slow turns
    QVERIFY2(s.maxSpecificForce_g <= 4.0, qPrintable(QString::number(s.maxSpecificForce_g)));
    QVERIFY2(s.maxSpecificForce_g >= 1.15, qPrintable(QString::number(s.maxSpecificForce_g)));
    // Thrust along body -z: the specific force only leaves -z by the wobble.
    QVERIFY2(s.maxTiltOfForce_deg < 5.0, qPrintable(QString::number(s.maxTiltOfForce_deg)));
    // Climbs 7.5 m (NED z negative up), flies, lands where it took off.
    QVERIFY2(std::abs(s.minZ_m - -7.5) < 1e-3, qPrintable(QString::number(s.minZ_m)));
    QVERIFY2(s.maxSpeed_mps > 2.0 && s.maxSpeed_mps < 20.0,
             qPrintable(QString::number(s.maxSpeed_mps)));
    // Rests on the ground at both ends; wobbles (a few degrees) in the hover.
    auto p = make("flight");
    QVERIFY(p->at(5.0).w_b_radps == Eigen::Vector3d::Zero());
    QVERIFY(p->at(p->naturalDuration_s() - 1.0).w_b_radps == Eigen::Vector3d::Zero());
    double maxTilt = 0;
    for (double t = 13.0; t < 17.0; t += 0.01) {
      const Eigen::Vector3d hpr = headingPitchRoll_deg(p->at(t).q_nb);
      maxTilt = std::max({maxTilt, std::abs(hpr.y()), std::abs(hpr.z())});
    }
    QVERIFY2(maxTilt > 0.5 && maxTilt < 3.0, qPrintable(QString::number(maxTilt)));
  }

  void initialHeadingTurnsEverything() {
    for (const char* name : {"flight", "tumble", "turntable"}) {
      auto p0 = make(name, 0.0);
      auto p1 = make(name, 123.0);
      const Eigen::Quaterniond head(Eigen::AngleAxisd(123.0 * kDeg, Eigen::Vector3d::UnitZ()));
      for (double t = 0; t < p0->naturalDuration_s(); t += 0.37) {
        const Kinematics a = p0->at(t), b = p1->at(t);
        QVERIFY(angleBetween(head * a.q_nb, b.q_nb) < 1e-12);
        QVERIFY((a.w_b_radps - b.w_b_radps).norm() < 1e-15);
        QVERIFY((a.dw_b_radps2 - b.dw_b_radps2).norm() < 1e-15);
        QVERIFY((head * a.a_n_mps2 - b.a_n_mps2).norm() < 1e-12);
      }
    }
    QVERIFY(std::abs(headingPitchRoll_deg(make("flight", 123.0)->at(0).q_nb).x() - 123.0) < 1e-9);
  }
  void deterministic() {
    auto a = make("flight", 5.0), b = make("flight", 5.0);
    for (double t = 0; t < 150; t += 0.123) {
      QVERIFY(a->at(t).q_nb.coeffs() == b->at(t).q_nb.coeffs());
      QVERIFY(a->at(t).dw_b_radps2 == b->at(t).dw_b_radps2);
    }
  }

  void headingPitchRollRoundTrip() {
    for (double h = 0; h < 360; h += 25) {
      for (double pitch = -85; pitch <= 85; pitch += 17) {
        for (double roll = -175; roll <= 175; roll += 35) {
          const Eigen::Vector3d hpr = headingPitchRoll_deg(quaternionFromHpr_deg(h, pitch, roll));
          const double dh = std::abs(hpr.x() - h);
          QVERIFY(hpr.x() >= 0.0 && hpr.x() < 360.0);
          QVERIFY2(std::min(dh, 360.0 - dh) < 1e-9 && std::abs(hpr.y() - pitch) < 1e-9 &&
                       std::abs(hpr.z() - roll) < 1e-9,
                   qPrintable(QString("%1 %2 %3 -> %4 %5 %6")
                                  .arg(h)
                                  .arg(pitch)
                                  .arg(roll)
                                  .arg(hpr.x())
                                  .arg(hpr.y())
                                  .arg(hpr.z())));
        }
      }
    }
  }
  void headingPitchRollConventions() {
    // Heading in [0, 360): -10 deg is 350.
    QVERIFY(std::abs(headingPitchRoll_deg(quaternionFromHpr_deg(-10, 0, 0)).x() - 350) < 1e-9);
    QCOMPARE(headingPitchRoll_deg(Eigen::Quaterniond::Identity()), Eigen::Vector3d(0, 0, 0));
    const Eigen::Vector3d tiny = headingPitchRoll_deg(quaternionFromHpr_deg(-1e-14, 0, 0));
    QVERIFY(tiny.x() >= 0.0 && tiny.x() < 360.0);
    // Nose up is positive pitch: body x points above the horizon (NED z < 0).
    const Eigen::Quaterniond up = quaternionFromHpr_deg(0, 10, 0);
    QVERIFY((up * Eigen::Vector3d::UnitX()).z() < 0);
    // Right wing down is positive roll: body y points below the horizon.
    const Eigen::Quaterniond right = quaternionFromHpr_deg(0, 0, 10);
    QVERIFY((right * Eigen::Vector3d::UnitY()).z() > 0);
    // Heading 90: nose east.
    QVERIFY(
        ((quaternionFromHpr_deg(90, 0, 0) * Eigen::Vector3d::UnitX()) - Eigen::Vector3d::UnitY())
            .norm() < 1e-15);
    // q and -q are the same attitude; unnormalised input is fine.
    Eigen::Quaterniond q = quaternionFromHpr_deg(200, -30, 60);
    Eigen::Quaterniond m(-2 * q.w(), -2 * q.x(), -2 * q.y(), -2 * q.z());
    QVERIFY((headingPitchRoll_deg(m) - Eigen::Vector3d(200, -30, 60)).norm() < 1e-9);
  }

  void truthWriterRoundTrip() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const std::string path = dir.filePath("truth.csv").toStdString();
    auto w = TruthWriter::open(path);
    QVERIFY2(w.ok(), w.ok() ? "" : w.error().message.c_str());
    auto p = make("flight", 30.0);
    std::vector<std::pair<double, Eigen::Quaterniond>> written;
    for (int i = 0; i < 500; ++i) {
      const double t = 0.3 * i;
      Kinematics k = p->at(t);
      if (i % 2 == 1) k.q_nb.coeffs() *= -3.0;  // same attitude, negative w, not unit
      w.value()->write(t, k);
      written.emplace_back(t, p->at(t).q_nb);
    }
    QVERIFY(w.value()->close().ok());
    QVERIFY(w.value()->close().ok());     // idempotent
    w.value()->write(1.0, Kinematics{});  // ignored after close

    std::ifstream in(path);
    std::string line;
    QVERIFY(std::getline(in, line));
    QCOMPARE(line, std::string("t_s,qw,qx,qy,qz,heading,pitch,roll"));
    size_t rows = 0;
    while (std::getline(in, line)) {
      std::stringstream ss(line);
      std::string cell;
      std::vector<double> v;
      while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
      QCOMPARE(v.size(), size_t{8});
      QVERIFY(rows < written.size());
      const auto& [t, qTrue] = written[rows];
      QVERIFY(std::abs(v[0] - t) < 1e-6);
      const Eigen::Quaterniond q(v[1], v[2], v[3], v[4]);
      QVERIFY(q.w() >= 0);
      QVERIFY(std::abs(q.norm() - 1.0) < 3e-9);
      QVERIFY(angleBetween(q.normalized(), qTrue) < 5e-9);
      const Eigen::Vector3d hpr = headingPitchRoll_deg(qTrue);
      QVERIFY(std::abs(v[5] - hpr.x()) <= 1e-6 || std::abs(std::abs(v[5] - hpr.x()) - 360) <= 1e-6);
      QVERIFY(std::abs(v[6] - hpr.y()) <= 1e-6 && std::abs(v[7] - hpr.z()) <= 1e-6);
      QVERIFY(v[5] >= 0 && v[5] < 360);
      ++rows;
    }
    QCOMPARE(rows, written.size());
    // One row exactly as documented.
    std::ifstream in2(path);
    std::getline(in2, line);
    std::getline(in2, line);
    QCOMPARE(QString::fromStdString(line), QString("0.000000,0.965925826,0.000000000,0.000000000,0."
                                                   "258819045,30.000000,0.000000,0.000000"));
  }
  void truthWriterOpenErrorNamesPath() {
    const std::string path = "/nonexistent-rimu-dir/sub/truth.csv";
    auto w = TruthWriter::open(path);
    QVERIFY(!w.ok());
    QCOMPARE(w.error().message,
             std::string("cannot open truth file '/nonexistent-rimu-dir/sub/truth.csv' for "
                         "writing: No such file or directory"));
  }
  void truthWriterDiskFullSurfacesInClose() {
    if (!QFile::exists("/dev/full")) QSKIP("no /dev/full on this system");
    auto w = TruthWriter::open("/dev/full");
    QVERIFY(w.ok());
    for (int i = 0; i < 10000; ++i) w.value()->write(i * 0.01, Kinematics{});
    const auto st = w.value()->close();
    QVERIFY(!st.ok());
    QCOMPARE(st.error().message,
             std::string("error writing truth file '/dev/full': No space left on device"));
  }
};

QTEST_APPLESS_MAIN(TestMotion)
#include "TestMotion.moc"
