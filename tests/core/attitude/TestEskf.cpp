// SPDX-License-Identifier: GPL-3.0-or-later
// The ESKF on synthetic, noise-controlled motion (core/attitude/Eskf.h).
#include <Eigen/Eigenvalues>
#include <QtTest>
#include <cmath>
#include <random>

#include "attitude/Eskf.h"

using namespace rimu::attitude;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;
const double kG = 9.80665;
const double kNan = std::nan("");
const Vector3d kNone(kNan, kNan, kNan);
// Field in NED: 48 uT, dip 60 deg, magnetic north.
const Vector3d kMagN(48 * std::cos(60 * kDeg), 0, 48 * std::sin(60 * kDeg));

Quaterniond hpr(double h, double p, double r) {
  return Quaterniond(Eigen::AngleAxisd(h * kDeg, Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(p * kDeg, Vector3d::UnitY()) *
                     Eigen::AngleAxisd(r * kDeg, Vector3d::UnitX()));
}

struct Synth {
  std::mt19937_64 rng{42};
  std::normal_distribution<double> n01{0, 1};
  double gyrNoise = 0, accNoise = 0, magNoise = 0;  // per-sample sigma
  Vector3d bias = Vector3d::Zero();
  Vector3d noise(double s) {
    if (!(s > 0)) return Vector3d::Zero();
    return Vector3d(n01(rng), n01(rng), n01(rng)) * s;
  }
  // Sensor values for attitude q (body->NED), body rate w, NED acceleration a_n.
  void sample(const Quaterniond& q, const Vector3d& w, const Vector3d& a_n, const Vector3d& m_n,
              Vector3d& gyr, Vector3d& acc, Vector3d& mag) {
    gyr = w + bias + noise(gyrNoise);
    acc = q.conjugate() * (a_n - Vector3d(0, 0, kG)) + noise(accNoise);
    mag = q.conjugate() * m_n + noise(magNoise);
  }
};

double tiltDeg(const Quaterniond& est, const Quaterniond& truth) {
  Quaterniond e = est * truth.conjugate();
  return 2 * std::acos(std::min(1.0, std::sqrt(e.w() * e.w() + e.z() * e.z()))) / kDeg;
}
double headingErrDeg(const Quaterniond& est, const Quaterniond& truth) {
  Quaterniond e = est * truth.conjugate();
  if (e.w() < 0) e.coeffs() = -e.coeffs();
  return 2 * std::atan2(e.z(), e.w()) / kDeg;
}

EskfParams quiet() {
  EskfParams p;
  p.gravity_mps2 = kG;
  return p;
}

}  // namespace

class TestEskf : public QObject {
  Q_OBJECT
 private slots:
  void initialisesFromAccAndMag() {
    Eskf f(quiet());
    const Quaterniond q = hpr(30, 10, -20);
    Synth s;
    Vector3d g, a, m;
    s.sample(q, Vector3d::Zero(), Vector3d::Zero(), kMagN, g, a, m);
    QVERIFY(f.init(a, m));
    const Vector3d e = headingPitchRoll(f.q_nb()) / kDeg;
    QVERIFY(std::abs(e[0] - 30) < 1e-6 && std::abs(e[1] - 10) < 1e-6 && std::abs(e[2] + 20) < 1e-6);
    // Declination: true heading = magnetic + declination.
    EskfParams p = quiet();
    p.declination_rad = 5 * kDeg;
    Eskf f2(p);
    QVERIFY(f2.init(a, m));
    QVERIFY(std::abs(headingPitchRoll(f2.q_nb())[0] / kDeg - 35) < 1e-6);
    QVERIFY(!f2.init(Vector3d(kNan, 0, 0), m));
  }

  void restSharpensTheBias() {
    Eskf f(quiet());
    Synth s;
    s.bias = Vector3d(0.01, -0.02, 0.005);
    s.gyrNoise = 1e-3;
    s.accNoise = 0.02;
    s.magNoise = 0.2;
    const Quaterniond q = hpr(100, 5, 3);
    Vector3d g, a, m;
    for (int i = 0; i < 6000; ++i) {  // 60 s at 100 Hz
      s.sample(q, Vector3d::Zero(), Vector3d::Zero(), kMagN, g, a, m);
      f.step(0.01, g, a, m);
    }
    QVERIFY(f.rest());
    QVERIFY(f.counters().rest_updates > 5000);
    QVERIFY2((f.gyroBias() - s.bias).norm() < 2e-4,
             qPrintable(QString::number((f.gyroBias() - s.bias).norm())));
    QVERIFY(f.covariance()(3, 3) < 1e-8);  // from (8.7e-3)^2 = 7.6e-5
    QVERIFY(tiltDeg(f.q_nb(), q) < 0.3);
  }

  void magnetometerNeverTilts() {
    Eskf f(quiet());
    const Quaterniond q = hpr(0, 0, 0);
    Synth s;
    Vector3d g, a, m;
    for (int i = 0; i < 2000; ++i) {
      s.sample(q, Vector3d::Zero(), Vector3d::Zero(), kMagN, g, a, m);
      f.step(0.01, g, a, m);
    }
    const Quaterniond before = f.q_nb();
    // A field turned 8 deg about north (dip changes by 8 deg, within the
    // 10 deg tolerance) and 30 deg about down: only the heading may move.
    const Vector3d mTurned = Eigen::AngleAxisd(30 * kDeg, Vector3d::UnitZ()) *
                             (Eigen::AngleAxisd(8 * kDeg, Vector3d::UnitX()) * kMagN);
    for (int i = 0; i < 3000; ++i) {
      // Accelerometer absent: nothing but the magnetometer can act on tilt.
      s.sample(q, Vector3d::Zero(), Vector3d::Zero(), mTurned, g, a, m);
      f.step(0.01, g, kNone, m);
    }
    QVERIFY(f.counters().mag_updates > 4000);
    QVERIFY2(tiltDeg(f.q_nb(), before) < 1e-6,
             qPrintable(QString::number(tiltDeg(f.q_nb(), before))));
    QVERIFY(std::abs(headingErrDeg(f.q_nb(), before)) > 0.1);  // the heading did follow
  }

  void disturbedFieldIsRejected() {
    Eskf f(quiet());
    const Quaterniond q = hpr(45, 0, 0);
    Synth s;
    Vector3d g, a, m;
    for (int i = 0; i < 2000; ++i) {
      s.sample(q, Vector3d::Zero(), Vector3d::Zero(), kMagN, g, a, m);
      f.step(0.01, g, a, m);
    }
    const double h0 = headingPitchRoll(f.q_nb())[0];
    // A magnet: 40 % stronger and turned 60 deg, for 5 s.
    const Vector3d mDist = 1.4 * (Eigen::AngleAxisd(60 * kDeg, Vector3d::UnitZ()) * kMagN);
    const auto rejected0 = f.counters().mag_rejected;
    for (int i = 0; i < 500; ++i) {
      s.sample(q, Vector3d::Zero(), Vector3d::Zero(), mDist, g, a, m);
      f.step(0.01, g, a, m);
      QVERIFY(f.magDisturbed());
    }
    QCOMPARE(f.counters().mag_rejected - rejected0, uint64_t(500));
    QVERIFY(std::abs(headingPitchRoll(f.q_nb())[0] - h0) < 1e-4);
    // A disturbance that persists (a new homogeneous field) is adopted after mag_new_field_s.
    EskfParams p = quiet();
    for (int i = 0; i < int(p.mag_new_field_s * 100) + 200; ++i) {
      s.sample(q, Vector3d::Zero(), Vector3d::Zero(), mDist, g, a, m);
      f.step(0.01, g, a, m);
    }
    QVERIFY(!f.magDisturbed());
    QVERIFY(std::abs(f.magRefNorm() / (1.4 * 48) - 1) < 0.05);
  }

  void accelerationDoesNotTilt() {
    // Level, heading fixed; a lateral acceleration of 4 m/s^2 for 1 s and
    // -4 m/s^2 for 1 s (the velocity comes back to zero), five times.
    auto run = [](EskfParams p) {
      Eskf f(p);
      Synth s;
      const Quaterniond q = hpr(0, 0, 0);
      Vector3d g, a, m;
      double worst = 0;
      for (int i = 0; i < 3000; ++i) {
        const double t = i * 0.01;
        Vector3d an = Vector3d::Zero();
        if (t > 10 && t < 20) an.y() = std::fmod(t - 10, 2.0) < 1 ? 4 : -4;
        s.sample(q, Vector3d::Zero(), an, kMagN, g, a, m);
        f.step(0.01, g, a, m);
        worst = std::max(worst, tiltDeg(f.q_nb(), q));
      }
      return worst;
    };
    EskfParams plain = quiet();
    plain.acc_lp_tau_s = 0;
    plain.acc_norm_gain = 0;
    plain.acc_gate_chi2 = 0;
    const double adaptive = run(quiet()), naive = run(plain);
    qInfo("worst tilt: adaptive %.3f deg, plain update %.3f deg", adaptive, naive);
    QVERIFY(adaptive < 0.8);
    QVERIFY(adaptive < 0.5 * naive);
  }

  void earthRateIsCompensated() {
    // A bias-free gyro that measures only the Earth's rotation at 45 deg N;
    // no rest detection, no magnetometer: the heading may drift only if the
    // Earth rate is not removed (Omega sin(lat) = 2.95 mdeg/s).
    auto drift = [](bool on) {
      EskfParams p = quiet();
      p.latitude_rad = 45 * kDeg;
      p.earth_rate = on;
      p.rest_time_s = 1e9;
      p.bias_init_sigma_radps = 1e-9;
      p.gyr_bi_radps = 0;
      p.gyr_rrw_radps2_rthz = 0;
      Eskf f(p);
      const Quaterniond q = hpr(20, 0, 0);
      const Vector3d wie(7.292115e-5 * std::cos(45 * kDeg), 0, -7.292115e-5 * std::sin(45 * kDeg));
      const Vector3d gyr = q.conjugate() * wie;
      const Vector3d acc = q.conjugate() * Vector3d(0, 0, -f.gravity());
      f.init(acc, q.conjugate() * kMagN);
      for (int i = 0; i < 30000; ++i) f.step(0.01, gyr, acc, kNone);
      return headingErrDeg(f.q_nb(), q);
    };
    const double on = drift(true), off = drift(false);
    qInfo("heading after 300 s: compensated %.5f deg, not compensated %.5f deg", on, off);
    QVERIFY(std::abs(on) < 1e-3);
    QVERIFY(std::abs(std::abs(off) - 0.885) < 0.02);  // 2.95 mdeg/s x 300 s
  }

  void anyRateGivesTheSameAttitude() {
    // 90 deg about a tilted axis in 3 s, then rest; 50 Hz and 400 Hz.
    auto run = [](double rate) {
      Eskf f(quiet());
      Synth s;
      Vector3d g, a, m;
      const Vector3d axis = Vector3d(1, 2, 3).normalized();
      const double dt = 1 / rate;
      Quaterniond q = hpr(10, 0, 0);
      for (int i = 0; i < int(6 * rate); ++i) {
        const double t = i * dt;
        const Vector3d w = t < 3 ? Vector3d(axis * (30 * kDeg)) : Vector3d::Zero();
        // A gyro sample is the rate over the interval that ends at its time.
        q = (q * Quaterniond(Eigen::AngleAxisd(w.norm() * dt,
                                               w.norm() > 0 ? w.normalized() : Vector3d::UnitX())))
                .normalized();
        s.sample(q, w, Vector3d::Zero(), kMagN, g, a, m);
        f.step(dt, g, a, m);
      }
      return std::make_pair(f.q_nb(), q);
    };
    const auto [q50, t50] = run(50);
    const auto [q400, t400] = run(400);
    qInfo("50 Hz: tilt %.4f heading %.4f deg; 400 Hz: tilt %.4f heading %.4f deg",
          tiltDeg(q50, t50), headingErrDeg(q50, t50), tiltDeg(q400, t400),
          headingErrDeg(q400, t400));
    QVERIFY(tiltDeg(q50, t50) < 0.05 && std::abs(headingErrDeg(q50, t50)) < 0.05);
    QVERIFY(tiltDeg(q400, t400) < 0.05 && std::abs(headingErrDeg(q400, t400)) < 0.05);
  }

  void covarianceStaysPositiveDefinite() {
    // Fast tumbling with noisy sensors: P must stay symmetric and positive
    // definite through thousands of updates and resets.
    Eskf f(quiet());
    Synth s;
    s.gyrNoise = 2e-3;
    s.accNoise = 0.05;
    s.magNoise = 0.3;
    Vector3d g, a, m;
    Quaterniond q = hpr(0, 0, 0);
    for (int i = 0; i < 20000; ++i) {
      const double t = i * 0.005;
      const Vector3d w(3 * std::sin(t), 2 * std::cos(0.7 * t), 4 * std::sin(1.3 * t));
      q = (q * Quaterniond(Eigen::AngleAxisd(w.norm() * 0.005, w.normalized()))).normalized();
      s.sample(q, w, Vector3d::Zero(), kMagN, g, a, m);
      f.step(0.005, g, a, m);
    }
    const auto& P = f.covariance();
    QVERIFY((P - P.transpose()).cwiseAbs().maxCoeff() < 1e-15);
    Eigen::SelfAdjointEigenSolver<Eskf::Mat6> es(P);
    QVERIFY(es.eigenvalues().minCoeff() > 0);
    QVERIFY(tiltDeg(f.q_nb(), q) < 2 && std::abs(headingErrDeg(f.q_nb(), q)) < 3);
  }

  void biasInMotionFollowsTheField() {
    // A gyro whose bias about the vertical shifts when it moves (BROAD's myon
    // IMU: -0.03 to -0.08 deg/s between rest and motion): 20 s at rest, then
    // 120 s turning back and forth about the vertical with the vertical bias
    // 0.05 deg/s off. With the bias noise in motion the field corrects the
    // bias and the heading stays closer than with the rest model throughout
    // (measured: 1.28 deg against 1.83 deg, bias error 0.012 against 0.037 deg/s).
    auto run = [](double motionSigma, double& biasErrDps) {
      EskfParams p = quiet();
      p.bias_motion_sigma_radps = motionSigma;
      Eskf f(p);
      Synth s;
      s.gyrNoise = 1e-3;
      s.accNoise = 0.02;
      s.magNoise = 0.5;
      s.bias = Vector3d(0.004, -0.003, 0.002);
      Quaterniond q = hpr(40, 3, -2);
      const double dt = 0.005;
      double se = 0;
      int n = 0;
      for (int i = 0; i < 28000; ++i) {
        const double t = i * dt;
        Vector3d w = Vector3d::Zero();
        if (t >= 20) {
          w = q.conjugate() * Vector3d(0, 0, 0.6 * std::sin(0.5 * (t - 20)));
          s.bias.z() = 0.002 + 0.05 * kDeg;
          q = (q * Quaterniond(Eigen::AngleAxisd(w.norm() * dt, w.normalized()))).normalized();
        }
        Vector3d g, a, m;
        s.sample(q, w, Vector3d::Zero(), kMagN, g, a, m);
        f.step(dt, g, a, m);
        if (t > 60) {
          const double e = headingErrDeg(f.q_nb(), q);
          se += e * e;
          ++n;
        }
      }
      biasErrDps = std::abs(f.gyroBias().z() - s.bias.z()) / kDeg;
      return std::sqrt(se / n);
    };
    double bMotion = 0, bRest = 0;
    const double withMotion = run(EskfParams{}.bias_motion_sigma_radps, bMotion);
    const double restOnly = run(0, bRest);
    qInfo(
        "heading RMSE after 40 s of motion: bias noise in motion %.3f deg (bias error %.4f "
        "deg/s), rest model %.3f deg (%.4f deg/s)",
        withMotion, bMotion, restOnly, bRest);
    QVERIFY(EskfParams{}.bias_motion_sigma_radps > 0);
    QVERIFY2(withMotion < 0.8 * restOnly, qPrintable(QString::number(withMotion)));
    QVERIFY(bMotion < 0.5 * bRest);
  }

  void oneResetPerSampleEqualsAResetPerUpdate() {
    // step() processes a sample's updates on one error state and resets once;
    // the public update*() calls reset after each update (the textbook
    // sequence). Both linearise at states that differ by a second-order
    // amount, so they must agree closely: a tumble, then rest. The bias noise
    // in motion is off: it follows the rest detection of step(), which the
    // separate calls do not run.
    EskfParams p = quiet();
    p.bias_motion_sigma_radps = 0;
    Eskf one(p), each(p);
    Synth s;
    s.bias = Vector3d(0.01, -0.02, 0.005);
    s.gyrNoise = 2e-3;
    s.accNoise = 0.05;
    s.magNoise = 0.3;
    Vector3d g, a, m;
    Quaterniond q = hpr(20, 0, 0);
    const double dt = 0.005;
    double maxTilt = 0, maxHeading = 0;
    for (int i = 0; i < 8000; ++i) {  // 20 s moving, 20 s still
      const double t = i * dt;
      const Vector3d w =
          t < 20 ? Vector3d(1.5 * std::sin(t), std::cos(0.7 * t), 0.8 * std::sin(1.3 * t))
                 : Vector3d::Zero();
      if (w.norm() > 0)
        q = (q * Quaterniond(Eigen::AngleAxisd(w.norm() * dt, w.normalized()))).normalized();
      s.sample(q, w, Vector3d::Zero(), kMagN, g, a, m);
      one.step(dt, g, a, m);
      if (i == 0) {
        each.step(dt, g, a, m);  // initialisation
        continue;
      }
      each.predict(g, dt);
      if (one.rest()) each.updateRest(g, dt);
      each.updateGravity(a, dt);
      each.updateMagHeading(m, dt);
      maxTilt = std::max(maxTilt, tiltDeg(one.q_nb(), each.q_nb()));
      maxHeading = std::max(maxHeading, std::abs(headingErrDeg(one.q_nb(), each.q_nb())));
    }
    QVERIFY(one.counters().rest_updates > 3000);
    QCOMPARE(one.counters().rest_updates, each.counters().rest_updates);
    QCOMPARE(one.counters().gravity_updates, each.counters().gravity_updates);
    QCOMPARE(one.counters().mag_updates, each.counters().mag_updates);
    // Measured: tilt 2e-5 deg, heading 8.6e-4 deg (the weakly observed heading
    // integrates the second-order differences while tumbling at 2 rad/s). A
    // sign error in the dx terms of the innovations gives 1.5e-3 deg of tilt.
    qInfo("largest difference: tilt %.2g deg, heading %.2g deg; final |dP|/|P| %.2g", maxTilt,
          maxHeading,
          (one.covariance() - each.covariance()).cwiseAbs().maxCoeff() /
              one.covariance().cwiseAbs().maxCoeff());
    QVERIFY2(maxTilt < 2e-4, qPrintable(QString::number(maxTilt)));
    QVERIFY2(maxHeading < 3e-3, qPrintable(QString::number(maxHeading)));
    QVERIFY2((one.gyroBias() - each.gyroBias()).norm() < 1e-8,
             qPrintable(QString::number((one.gyroBias() - each.gyroBias()).norm())));
    const double dP = (one.covariance() - each.covariance()).cwiseAbs().maxCoeff() /
                      one.covariance().cwiseAbs().maxCoeff();
    QVERIFY2(dP < 1e-4, qPrintable(QString::number(dP)));
  }

  void parametersAreChecked() {
    EskfParams p = EskfParams::fromNoise(1e-4, 2e-5, 1e-6);
    QCOMPARE(p.gyr_arw_radps_rthz, 1e-4);
    QCOMPARE(p.gyr_bi_radps, 2e-5);
    QVERIFY(p.validate().ok());
    p.acc_noise_mps2_rthz = -1;
    const auto st = p.validate();
    QVERIFY(!st.ok());
    QVERIFY(st.error().message.find("acc_noise_mps2_rthz") != std::string::npos);
  }
};

QTEST_GUILESS_MAIN(TestEskf)
#include "TestEskf.moc"
