// SPDX-License-Identifier: GPL-3.0-or-later
// The calibration fits against the simulator's truth (issue #10 "done
// means"): accelerometer bias / scale / non-orthogonality from a tumble run,
// board alignment, gyro bias and scale and board latency from a turntable
// run, the thermal coefficient from a warm-up, and the refusals when a
// recording lacks poses, motion or temperature change.
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "CalibSim.h"
#include "calib/Calibrate.h"
#include "calib/Fits.h"
#include "calib/KnownRates.h"
#include "model/Turntable.h"

using namespace rimu;

namespace {

constexpr double kG0 = 9.80665;

// Calibration is done after the warm-up: the default cube, settled.
sim::SimConfig settledCube() {
  sim::SimConfig c = sim::defaultConfig();
  c.temperature.warmup_amplitude_degC = 0;
  const double no[6][3] = {{0.8, -1.2, 0.5},  {-0.6, 0.9, 1.4}, {1.1, 0.3, -0.7},
                           {-1.5, -0.4, 0.6}, {0.2, 1.6, -1.0}, {0.7, -0.8, -0.3}};
  for (size_t b = 0; b < c.boards.size(); ++b)
    for (size_t k = 0; k < 3; ++k) c.boards[b].acc.nonorth_mrad[k] = no[b][k];
  // Magnetometer hard iron and a symmetric soft iron (they must not tilt the
  // magnetometer alignment).
  for (size_t b = 0; b < c.boards.size(); ++b) {
    const double e = 0.01 * double(b + 1);
    c.boards[b].mag.hard_iron_uT = {3.0 * double(b) - 7, 12 - 2.0 * double(b), 5};
    c.boards[b].mag.soft_iron = {{{1 + e, 0.5 * e, 0}, {0.5 * e, 1 - e, 0.3 * e}, {0, 0.3 * e, 1}}};
  }
  return c;
}

// The thermal fit of a static run of `cfg` against the simulator's truth:
// the worst relative error of the linear coefficient (accelerometer, gyro)
// over 6 boards x 3 axes, and the worst gyro |error| / reported sigma.
struct ThermalScore {
  bool failed = true;
  double acc = 0, gyr = 0, gyrZ = 0;
};
ThermalScore thermalScore(const sim::SimConfig& c, double duration_s) {
  ThermalScore out;
  const calib::Recording r = test::record(c, "static", duration_s, 3);
  auto poses = calib::detectPoses(r, calib::StaticParams{});
  if (!poses.ok() || poses->size() != 1) return out;
  calib::Calibration cal;
  auto rep = calib::fitThermal(r, *poses, calib::FitOptions{}, cal);
  if (!rep.ok()) {
    qWarning("%s", rep.error().message.c_str());
    return out;
  }
  qInfo("%s", rep->c_str());
  // Level, at rest: specific force -g along body z (z down), in sensor axes.
  const double g = calib::localGravity(c.earth.latitude_deg, 0);
  for (size_t b = 0; b < c.boards.size(); ++b) {
    const auto& bd = c.boards[b];
    const auto* bc = cal.find(bd.id);
    if (!bc || !bc->thermal) return out;
    const calib::ThermalCal& t = *bc->thermal;
    for (size_t k = 0; k < 3; ++k) {
      // Sensor axis k's share of the specific force: R_bs column k . (0, 0, -g).
      const double fk = -g * bd.rotation[2][k];
      const double wantA =
          bd.acc.bias_per_degC[k] + bd.acc.scale_ppm_per_degC[k] * 1e-6 * fk / (1e-3 * kG0);
      const double wantG = bd.gyr.bias_per_degC[k];
      out.acc = std::max(out.acc, std::abs(t.acc_mg[k][0] / wantA - 1));
      out.gyr = std::max(out.gyr, std::abs(t.gyr_dps[k][0] / wantG - 1));
      if (!(t.gyr_sigma_dps[k] > 0 && t.acc_sigma_mg[k] > 0)) return out;
      out.gyrZ = std::max(out.gyrZ, std::abs(t.gyr_dps[k][0] - wantG) / t.gyr_sigma_dps[k]);
      qInfo("%s %c acc %.4f +- %.4f (true %.4f) gyr %.5f +- %.5f (true %.5f)", bd.id.c_str(),
            "xyz"[k], t.acc_mg[k][0], t.acc_sigma_mg[k], wantA, t.gyr_dps[k][0],
            t.gyr_sigma_dps[k], wantG);
    }
  }
  out.failed = false;
  return out;
}

// The first `frames` frames of a recording (the STIM300 timing samples up to
// the same time): a run cut short.
calib::Recording firstFrames(const calib::Recording& r, size_t frames) {
  calib::Recording c = r;
  c.t_s.resize(frames);
  for (auto* v : {&c.gyr, &c.acc, &c.mag})
    for (auto& b : *v) b.resize(frames);
  for (auto& b : c.temp) b.resize(frames);
  c.ahrs_mag.resize(frames);
  c.ref_gyr.resize(frames);
  c.ref_acc.resize(frames);
  return c;
}

// The simulator's gyro truth of board b at its steady temperature.
struct GyroTruth {
  Eigen::Vector3d scale_ppm, nonorth_mrad, alignment_mrad;
};
GyroTruth gyroTruth(const sim::SimConfig& c, size_t b) {
  const auto& t = c.boards[b].gyr;
  const double dT = test::steadyTemp(c, b) - 25;
  GyroTruth g;
  for (size_t k = 0; k < 3; ++k) {
    g.scale_ppm[Eigen::Index(k)] = t.scale_ppm[k] + t.scale_ppm_per_degC[k] * dT;
    g.nonorth_mrad[Eigen::Index(k)] = t.nonorth_mrad[k];
    g.alignment_mrad[Eigen::Index(k)] = c.boards[b].misalignment_mrad[k];
  }
  return g;
}

// The settled cube with a non-orthogonal gyro triad on every board.
sim::SimConfig nonorthGyroCube() {
  sim::SimConfig c = settledCube();
  const double no[6][3] = {{0.6, -0.9, 0.4},  {-0.5, 0.7, 1.1}, {0.9, 0.2, -0.6},
                           {-1.2, -0.3, 0.5}, {0.3, 1.3, -0.8}, {0.5, -0.6, -0.2}};
  for (size_t b = 0; b < c.boards.size(); ++b)
    for (size_t k = 0; k < 3; ++k) c.boards[b].gyr.nonorth_mrad[k] = no[b][k];
  return c;
}

}  // namespace

class TestCalibFits : public QObject {
  Q_OBJECT
  sim::SimConfig tumbleCfg_ = settledCube();
  calib::Recording tumble_;
  std::vector<calib::Pose> poses_;

 private slots:
  void initTestCase() {
    tumble_ = test::record(tumbleCfg_, "tumble", 0, 11);
    auto p = calib::detectPoses(tumble_, calib::StaticParams{});
    QVERIFY2(p.ok(), p.ok() ? "" : p.error().message.c_str());
    poses_ = *p;
  }

  void detectsTheTumblePoses() {
    // 15 documented poses plus the final return to level.
    QCOMPARE(int(poses_.size()), int(sim::tumblePoses_hpr_deg().size()) + 1);
    for (const auto& p : poses_) QVERIFY(p.t1_s - p.t0_s > 5.0);
    QVERIFY(tumble_.has_ref);
  }

  void accelWithinTolerances() {
    calib::Calibration cal;
    auto rep = calib::fitAccel(tumble_, poses_, calib::FitOptions{}, cal);
    QVERIFY2(rep.ok(), rep.ok() ? "" : rep.error().message.c_str());
    qInfo("%s", rep->c_str());
    double worstB = 0, worstS = 0, worstN = 0;
    for (size_t b = 0; b < tumbleCfg_.boards.size(); ++b) {
      const auto& t = tumbleCfg_.boards[b].acc;
      const auto* bc = cal.find(tumbleCfg_.boards[b].id);
      QVERIFY(bc && bc->acc);
      const double dT = test::steadyTemp(tumbleCfg_, b) - 25;
      QVERIFY(std::abs(bc->acc->temp_degC - 25 - dT) < 0.1);
      for (size_t k = 0; k < 3; ++k) {
        const double bias = t.bias[k] + t.bias_per_degC[k] * dT;
        const double scale = t.scale_ppm[k] + t.scale_ppm_per_degC[k] * dT;
        worstB = std::max(worstB, std::abs(bc->acc->bias_mg[k] - bias));
        worstS = std::max(worstS, std::abs(bc->acc->scale_ppm[k] - scale));
        worstN = std::max(worstN, std::abs(bc->acc->nonorth_mrad[k] - t.nonorth_mrad[k]));
        QVERIFY(bc->acc->bias_sigma_mg[k] > 0 && bc->acc->bias_sigma_mg[k] < 0.5);
      }
      QVERIFY(bc->acc->residual_mg < 0.5);
    }
    qInfo("worst errors: bias %.4f mg, scale %.1f ppm, nonorth %.4f mrad", worstB, worstS, worstN);
    QVERIFY(worstB < 0.5);
    QVERIFY(worstS < 300);
    QVERIFY(worstN < 0.3);
  }

  void alignmentWithinHalfMrad() {
    calib::Calibration cal;
    QVERIFY(calib::fitAccel(tumble_, poses_, calib::FitOptions{}, cal).ok());
    auto rep = calib::fitAlign(tumble_, poses_, calib::FitOptions{}, cal);
    QVERIFY2(rep.ok(), rep.ok() ? "" : rep.error().message.c_str());
    qInfo("%s", rep->c_str());
    double worst = 0;
    for (const auto& b : tumbleCfg_.boards) {
      const auto* bc = cal.find(b.id);
      QVERIFY(bc && bc->alignment_mrad);
      const Eigen::Vector3d d =
          Eigen::Vector3d((*bc->alignment_mrad)[0], (*bc->alignment_mrad)[1],
                          (*bc->alignment_mrad)[2]) -
          Eigen::Vector3d(b.misalignment_mrad[0], b.misalignment_mrad[1], b.misalignment_mrad[2]);
      worst = std::max(worst, d.norm());
      QVERIFY(bc->alignment_residual_mrad < 0.5);
    }
    qInfo("worst alignment error %.4f mrad", worst);
    QVERIFY(worst < 0.5);
    // Against a master board instead: relative alignment b2 vs b1.
    calib::FitOptions o;
    o.reference = "b1";
    calib::Calibration rel;
    QVERIFY(calib::fitAccel(tumble_, poses_, o, rel).ok());
    QVERIFY(calib::fitAlign(tumble_, poses_, o, rel).ok());
    const auto& m1 = tumbleCfg_.boards[0].misalignment_mrad;
    const auto& m2 = tumbleCfg_.boards[1].misalignment_mrad;
    const Eigen::Matrix3d Rrel =
        calib::expRotation(Eigen::Vector3d(m2[0], m2[1], m2[2]) * 1e-3) *
        calib::expRotation(Eigen::Vector3d(m1[0], m1[1], m1[2]) * 1e-3).transpose();
    // b1 defines the body: b2's fitted rotation is Exp(m1)^T Exp(m2) to first order.
    const Vec3 f = *rel.find("b2")->alignment_mrad;
    const Eigen::Vector3d want = calib::logRotation(Rrel) * 1e3;
    QVERIFY((Eigen::Vector3d(f[0], f[1], f[2]) - want).norm() < 0.7);
    QCOMPARE((*rel.find("b1")->alignment_mrad)[0], 0.0);
  }

  void magnetometerAlignment() {
    calib::Calibration cal;
    calib::FitOptions o;
    o.mounting = fusion::Mounting::defaultCube(6);
    auto rep = calib::fitMagAlign(tumble_, poses_, o, cal);
    QVERIFY2(rep.ok(), rep.ok() ? "" : rep.error().message.c_str());
    qInfo("%s", rep->c_str());
    double worst = 0;
    for (const auto& b : tumbleCfg_.boards) {
      const auto* bc = cal.find(b.id);
      QVERIFY(bc && bc->mag_alignment_mrad);
      const Vec3& m = *bc->mag_alignment_mrad;
      const Eigen::Vector3d d = Eigen::Vector3d(m[0], m[1], m[2]) -
                                Eigen::Vector3d(b.misalignment_mrad[0], b.misalignment_mrad[1],
                                                b.misalignment_mrad[2]);
      worst = std::max(worst, d.norm());
      QVERIFY(bc->mag_alignment_residual_mrad < 2);
      QCOMPARE(bc->mag_alignment_poses, int(poses_.size()));
    }
    qInfo("worst magnetometer alignment error %.4f mrad", worst);
    QVERIFY(worst < 0.5);
    // Too few poses: refused with what is missing.
    std::vector<calib::Pose> two(poses_.begin(), poses_.begin() + 2);
    auto bad = calib::fitMagAlign(tumble_, two, o, cal);
    QVERIFY(!bad.ok());
    QVERIFY2(bad.error().message.find("2 static poses with a field, need at least 6") !=
                 std::string::npos,
             bad.error().message.c_str());
  }

  void gyroAndLatencyFromTurntable() {
    sim::SimConfig c = settledCube();
    c.stim300.latency_us = 1234;  // the STIM300's own latency field (default 250)
    c.boards[0].latency_ms = 3;
    c.boards[1].latency_ms = 11;
    c.boards[3].latency_ms = 20;
    const calib::Recording r = test::record(c, "turntable", 0, 5);
    auto poses = calib::detectPoses(r, calib::StaticParams{});
    QVERIFY(poses.ok());
    QVERIFY(poses->size() >= 10);
    calib::Calibration cal;
    auto rep = calib::fitGyro(r, *poses, calib::FitOptions{}, cal);
    QVERIFY2(rep.ok(), rep.ok() ? "" : rep.error().message.c_str());
    qInfo("%s", rep->c_str());
    double worstB = 0, worstS = 0;
    for (size_t b = 0; b < c.boards.size(); ++b) {
      const auto& t = c.boards[b].gyr;
      const auto* bc = cal.find(c.boards[b].id);
      QVERIFY(bc && bc->gyr && bc->gyr->has_scale);
      const double dT = test::steadyTemp(c, b) - 25;
      for (size_t k = 0; k < 3; ++k) {
        worstB = std::max(worstB,
                          std::abs(bc->gyr->bias_dps[k] - (t.bias[k] + t.bias_per_degC[k] * dT)));
        worstS = std::max(worstS, std::abs(bc->gyr->scale_ppm[k] -
                                           (t.scale_ppm[k] + t.scale_ppm_per_degC[k] * dT)));
      }
    }
    qInfo("worst gyro errors: bias %.5f deg/s, scale %.1f ppm", worstB, worstS);
    QVERIFY(worstB < 0.005);  // 18 deg/h: well below the 0.1-0.5 deg/s turn-on biases
    QVERIFY(worstS < 300);

    auto lrep = calib::fitLatency(r, calib::FitOptions{}, cal);
    QVERIFY2(lrep.ok(), lrep.ok() ? "" : lrep.error().message.c_str());
    qInfo("%s", lrep->c_str());
    const double period_ms = 1000.0 / 125;
    for (size_t b = 0; b < c.boards.size(); ++b) {
      const auto* bc = cal.find(c.boards[b].id);
      QVERIFY(bc->latency_ms);
      QVERIFY2(std::abs(*bc->latency_ms - c.boards[b].latency_ms) < period_ms,
               c.boards[b].id.c_str());
      // Much better than the requirement in practice.
      QVERIFY(std::abs(*bc->latency_ms - c.boards[b].latency_ms) < 1.0);
    }
    // The reference's own latency against the device clock: the datagrams'
    // latency field (the simulator writes latency_us into every datagram),
    // and its counter runs with the device clock (no drift in simulation).
    QVERIFY(cal.stim300.has_value());
    QCOMPARE(cal.stim300->latency_ms, 1.234);
    QVERIFY(cal.stim300->latency_std_ms < 1e-9);  // the same field in every datagram
    QVERIFY(std::abs(cal.stim300->drift_ppm) < 0.01);
    QVERIFY(cal.stim300->jitter_rms_ms < 0.01);
    QCOMPARE(cal.stim300->gaps, 0);
    QVERIFY(std::abs(cal.stim300->datagrams - int(r.frames())) <= 1);
    QVERIFY2(lrep->find("stim300 (reference) latency_ms 1.234") != std::string::npos,
             lrep->c_str());
  }

  // Scale, non-orthogonality and the gyro's own alignment against the
  // STIM300 during the tumble's rotations (no turntable, no known rates).
  // Tolerance from the noise: the boards' ARW (0.11..0.2 deg/sqrt(h)) is
  // 0.02..0.04 deg/s per 125 Hz sample, which over the tumble's ~1600
  // near-constant-rate samples gives an entry of A a white-noise sigma of
  // 25..90 ppm (0.03..0.08 mrad); the bias wander between the rotations
  // (bias instability 2.6..5 deg/h: a few mdps, the rest poses' scatter)
  // over the 10..40 deg/s RMS rates adds as much again. The fit reports both
  // in its sigmas; the errors are held to 4 of them (the worst of 54 is 2.6
  // sigma, seed 13) and to the 300 ppm and 0.3 mrad.
  void gyroFullMatrixAgainstStim() {
    const sim::SimConfig c = nonorthGyroCube();
    const calib::Recording r = test::record(c, "tumble", 0, 13);
    auto poses = calib::detectPoses(r, calib::StaticParams{});
    QVERIFY(poses.ok());
    calib::Calibration cal;
    auto rep = calib::fitGyro(r, *poses, calib::FitOptions{}, cal);
    QVERIFY2(rep.ok(), rep.ok() ? "" : rep.error().message.c_str());
    qInfo("%s", rep->c_str());
    double worstS = 0, worstN = 0, worstM = 0, worstZ = 0;
    for (size_t b = 0; b < c.boards.size(); ++b) {
      const auto* bc = cal.find(c.boards[b].id);
      QVERIFY(bc && bc->gyr && bc->gyr->has_scale && bc->gyr->nonorth_mrad &&
              bc->gyr->alignment_mrad);
      const calib::GyrCal& g = *bc->gyr;
      const GyroTruth t = gyroTruth(c, b);
      for (size_t k = 0; k < 3; ++k) {
        const Eigen::Index i = Eigen::Index(k);
        const double eS = std::abs(g.scale_ppm[k] - t.scale_ppm[i]);
        const double eN = std::abs((*g.nonorth_mrad)[k] - t.nonorth_mrad[i]);
        const double eM = std::abs((*g.alignment_mrad)[k] - t.alignment_mrad[i]);
        worstS = std::max(worstS, eS);
        worstN = std::max(worstN, eN);
        worstM = std::max(worstM, eM);
        QVERIFY(g.scale_sigma_ppm[k] > 0 && g.nonorth_sigma_mrad[k] > 0);
        worstZ = std::max({worstZ, eS / g.scale_sigma_ppm[k], eN / g.nonorth_sigma_mrad[k],
                           eM / g.alignment_sigma_mrad[k]});
        qInfo("%s %c: scale %.1f +- %.1f ppm, nonorth %.4f +- %.4f, alignment %.4f +- %.4f mrad "
              "(errors)",
              c.boards[b].id.c_str(), "xyz"[k], g.scale_ppm[k] - t.scale_ppm[i],
              g.scale_sigma_ppm[k], (*g.nonorth_mrad)[k] - t.nonorth_mrad[i],
              g.nonorth_sigma_mrad[k], (*g.alignment_mrad)[k] - t.alignment_mrad[i],
              g.alignment_sigma_mrad[k]);
      }
      // The residual is the boards' white noise: 0.02..0.04 deg/s.
      QVERIFY2(g.residual_dps > 0.01 && g.residual_dps < 0.08, c.boards[b].id.c_str());
    }
    qInfo("worst gyro errors against the STIM300: scale %.1f ppm, nonorth %.4f mrad, alignment "
          "%.4f mrad; worst |error|/sigma %.2f",
          worstS, worstN, worstM, worstZ);
    QVERIFY(worstZ < 4);
    QVERIFY(worstS < 300);
    QVERIFY(worstN < 0.3);
    QVERIFY(worstM < 0.3);
    // (The Applier's inversion of this model is
    // TestCalibApply::gyroNonorthAndOwnAlignmentInverted.)
  }

  // A run that turns about x and y only (the turntable cut before its z
  // plateaus) is refused, naming the missing axis.
  void gyroAgainstStimRefusesAMissingAxis() {
    const calib::Recording full = test::record(settledCube(), "turntable", 0, 5);
    // 5 s lead + 12 plateaus of 17 s, less 2 s: x and y done, z not started.
    const size_t n = size_t((rimu::model::kTurntableLead_s + 12 * 17.0 - 2) * full.rate_hz);
    QVERIFY(n < full.frames());
    const calib::Recording xy = firstFrames(full, n);
    auto poses = calib::detectPoses(xy, calib::StaticParams{});
    QVERIFY(poses.ok() && !poses->empty());
    calib::Calibration cal;
    auto rep = calib::fitGyro(xy, *poses, calib::FitOptions{}, cal);
    QVERIFY(!rep.ok());
    qInfo("%s", rep.error().message.c_str());
    QVERIFY2(rep.error().message.find("gyro: b1: no rotation about body z") != std::string::npos,
             rep.error().message.c_str());
    QVERIFY(rep.error().message.find("rotations about all three axes") != std::string::npos);
    QVERIFY(cal.boards.empty());  // nothing written on a refusal
    // The same from known rates (the first 12 of the turntable's, x and y only).
    auto plateaus = calib::detectPlateaus(xy, calib::PlateauParams{});
    QVERIFY(plateaus.ok());
    QCOMPARE(plateaus->size(), size_t(12));
    auto rates = calib::turntableRates();
    rates.resize(12);
    calib::FitOptions none;
    none.reference = "none";
    auto known = calib::fitGyroRates(xy, *poses, *plateaus, rates, none, cal);
    QVERIFY(!known.ok());
    QVERIFY2(known.error().message.find("the known rates do not turn about body z") !=
                 std::string::npos,
             known.error().message.c_str());
  }

  // Scale, non-orthogonality and alignment of the gyro triad from the known
  // turntable rates, without the STIM300 or a master board.
  void gyroFromKnownTurntableRates() {
    sim::SimConfig c = settledCube();
    const double no[6][3] = {{0.6, -0.9, 0.4}, {-0.5, 0.7, 1.1}, {0.9, 0.2, -0.6},
                             {-1.2, -0.3, 0.5}, {0.3, 1.3, -0.8}, {0.5, -0.6, -0.2}};
    for (size_t b = 0; b < c.boards.size(); ++b)
      for (size_t k = 0; k < 3; ++k) c.boards[b].gyr.nonorth_mrad[k] = no[b][k];
    const calib::Recording r = test::record(c, "turntable", 0, 7);
    auto poses = calib::detectPoses(r, calib::StaticParams{});
    QVERIFY(poses.ok());
    auto plateaus = calib::detectPlateaus(r, calib::PlateauParams{});
    QVERIFY(plateaus.ok());
    QCOMPARE(plateaus->size(), size_t(18));
    calib::Calibration cal;
    calib::FitOptions o;
    o.reference = "none";
    auto rep = calib::fitGyroRates(r, *poses, *plateaus, calib::turntableRates(), o, cal);
    QVERIFY2(rep.ok(), rep.ok() ? "" : rep.error().message.c_str());
    qInfo("%s", rep->c_str());
    double worstS = 0, worstN = 0, worstM = 0;
    for (size_t b = 0; b < c.boards.size(); ++b) {
      const auto& t = c.boards[b].gyr;
      const auto* bc = cal.find(c.boards[b].id);
      QVERIFY(bc && bc->gyr && bc->gyr->nonorth_mrad && bc->gyr->alignment_mrad);
      const double dT = test::steadyTemp(c, b) - 25;
      const auto& m = c.boards[b].misalignment_mrad;
      for (size_t k = 0; k < 3; ++k) {
        worstS = std::max(worstS, std::abs(bc->gyr->scale_ppm[k] -
                                           (t.scale_ppm[k] + t.scale_ppm_per_degC[k] * dT)));
        worstN = std::max(worstN, std::abs((*bc->gyr->nonorth_mrad)[k] - t.nonorth_mrad[k]));
        worstM = std::max(worstM, std::abs((*bc->gyr->alignment_mrad)[k] - m[k]));
        QVERIFY(bc->gyr->scale_sigma_ppm[k] > 0);
      }
    }
    qInfo("worst turntable gyro errors: scale %.1f ppm, nonorth %.4f mrad, alignment %.4f mrad",
          worstS, worstN, worstM);
    QVERIFY(worstS < 100);
    QVERIFY(worstN < 0.1);
    QVERIFY(worstM < 0.1);
    // The plateaus must match the list: a shorter list is refused.
    auto few = calib::turntableRates();
    few.pop_back();
    calib::Calibration cal2;
    auto bad = calib::fitGyroRates(r, *poses, *plateaus, few, o, cal2);
    QVERIFY(!bad.ok());
    QVERIFY2(bad.error().message.find("18 constant-rate plateaus found, the known rates list 17") !=
                 std::string::npos,
             bad.error().message.c_str());
    // The same procedure from a rates file (as rimu calibrate --rates reads
    // it): the same calibration, exactly.
    auto fromFile = calib::parseKnownRates(calib::formatKnownRates(calib::turntableRates()));
    QVERIFY(fromFile.ok());
    QVERIFY(*fromFile == calib::turntableRates());
    calib::Calibration cal3;
    QVERIFY(calib::fitGyroRates(r, *poses, *plateaus, *fromFile, o, cal3).ok());
    QCOMPARE(calib::toJson(cal3), calib::toJson(cal));
    // A wrong rate or a wrong duration names the plateau.
    auto wrong = calib::turntableRates();
    wrong[3].w_dps = {0, 50, 0};
    auto w1 = calib::fitGyroRates(r, *poses, *plateaus, wrong, o, cal3);
    QVERIFY(!w1.ok());
    QVERIFY2(w1.error().message.find("known rate 4 says [0.00 50.00 0.00] deg/s") !=
                 std::string::npos,
             w1.error().message.c_str());
    auto longer = calib::turntableRates();
    longer[5].duration_s = 30;
    auto w2 = calib::fitGyroRates(r, *poses, *plateaus, longer, o, cal3);
    QVERIFY(!w2.ok());
    QVERIFY2(w2.error().message.find("known rate 6 says 30.00 s") != std::string::npos,
             w2.error().message.c_str());
  }

  // A climate-chamber sweep (three sinusoidal cycles of +-10 degC): the
  // temperature is no longer monotonic in time, so the slow bias drift
  // (flicker) stops masquerading as a thermal coefficient.
  void thermalCoefficientFromSweep() {
    sim::SimConfig c = sim::defaultConfig();
    c.temperature.warmup_amplitude_degC = 0;
    c.temperature.sweep_amplitude_degC = 10;
    c.temperature.sweep_period_s = 200;
    const ThermalScore e = thermalScore(c, 600);
    QVERIFY(!e.failed);
    qInfo("sweep: worst relative thermal error: acc %.3f, gyr %.3f; worst gyro |error|/sigma %.2f",
          e.acc, e.gyr, e.gyrZ);
    QVERIFY(e.acc < 0.10);
    QVERIFY(e.gyr < 0.10);
    // The reported sigma: the worst of 18 gyro errors is 3.9 sigma (seed 3),
    // so the AR(1) sigma is optimistic by ~1.5x (flicker remembers longer;
    // docs/calibration.md). Asserted loosely; on the warm-up it is 6.8.
    QVERIFY(e.gyrZ < 5);
  }

  void thermalCoefficientFromWarmup() {
    sim::SimConfig c = sim::defaultConfig();
    // A cold start (the cube brought in from a 5 degC store): 20 degC of warm-up.
    c.temperature.warmup_amplitude_degC = 20;
    c.temperature.warmup_tau_s = 120;
    const ThermalScore e = thermalScore(c, 480);
    QVERIFY(!e.failed);
    qInfo("warm-up: worst relative thermal error: acc %.3f, gyr %.3f; worst gyro |error|/sigma "
          "%.2f",
          e.acc, e.gyr, e.gyrZ);
    QVERIFY(e.acc < 0.10);
    // The gyro coefficient of one warm-up is limited by the bias instability
    // (2..10 deg/h flicker drifts ~3e-4 deg/s/degC over 20 degC on the worst
    // board, docs/calibration.md): 25 %, not 10 %. The sweep above reaches 10 %.
    QVERIFY(e.gyr < 0.25);
  }

  void refusesWhatIsMissing() {
    // A static run: one pose.
    sim::SimConfig c = settledCube();
    const calib::Recording st = test::record(c, "static", 20, 2);
    auto poses = calib::detectPoses(st, calib::StaticParams{});
    QVERIFY(poses.ok());
    calib::Calibration cal;
    auto a = calib::fitAccel(st, *poses, calib::FitOptions{}, cal);
    QVERIFY(!a.ok());
    QVERIFY2(a.error().message.find("1 static poses found, need at least 9") != std::string::npos,
             a.error().message.c_str());
    auto l = calib::fitLatency(st, calib::FitOptions{}, cal);
    QVERIFY(!l.ok());
    QVERIFY(l.error().message.find("not enough motion") != std::string::npos);
    auto t = calib::fitThermal(st, *poses, calib::FitOptions{}, cal);
    QVERIFY(!t.ok());
    QVERIFY2(t.error().message.find("spans only") != std::string::npos, t.error().message.c_str());
    auto al = calib::fitAlign(st, *poses, calib::FitOptions{}, cal);
    QVERIFY(!al.ok());
    QVERIFY(al.error().message.find("no accelerometer calibration") != std::string::npos);
    auto gs = calib::fitGyro(tumble_, poses_, calib::FitOptions{}, cal);
    // The tumble turns about all axes: scale is possible there; a static run has no motion.
    QVERIFY(gs.ok());
    calib::FitOptions none;
    none.reference = "stim";
    auto g2 = calib::fitGyro(st, *poses, none, cal);
    QVERIFY(!g2.ok());
    QVERIFY(g2.error().message.find("rotations about all three axes") != std::string::npos);

    // The first 9 tumble poses only (roll about x): 9 poses, but axis x never
    // pointed up or down on the boards whose x is the body x.
    std::vector<calib::Pose> rollOnly(poses_.begin(), poses_.begin() + 9);
    auto r2 = calib::fitAccel(tumble_, rollOnly, calib::FitOptions{}, cal);
    QVERIFY(!r2.ok());
    QVERIFY2(r2.error().message.find("never pointed") != std::string::npos,
             r2.error().message.c_str());
    // No STIM300 in the recording.
    calib::Recording noRef = tumble_;
    noRef.has_ref = false;
    auto g3 = calib::fitAlign(noRef, poses_, calib::FitOptions{}, cal);
    QVERIFY(!g3.ok());
    QVERIFY(g3.error().message.find("no STIM300") != std::string::npos);
  }

  // calib::runCalibration, the run `rimu calibrate` and rimu.calibrate share:
  // the kinds in their fixed order whatever order they are given in, each on
  // the items of the ones before, the report as it goes, the source appended.
  void runCalibrationRunsTheKindsInOrder() {
    auto kinds = calib::parseKinds("align,accel");
    QVERIFY(kinds.ok());
    calib::CalibrateOptions o;
    o.kinds = *kinds;
    o.start.source = "earlier.rimu";
    std::string report;
    auto run = calib::runCalibration(tumble_, "t.rimu", o,
                                     [&report](const std::string& text) { report += text; });
    QVERIFY2(run.ok(), run.ok() ? "" : run.error().message.c_str());
    QCOMPARE(run->fits.size(), size_t(2));
    QCOMPARE(run->fits[0].first, std::string("accel"));
    QCOMPARE(run->fits[1].first, std::string("align"));
    QCOMPARE(run->poses.size(), poses_.size());
    QVERIFY(!run->plateaus);
    QCOMPARE(run->cal.source, std::string("earlier.rimu; t.rimu"));
    // The same items as the fits called one after the other.
    calib::Calibration direct;
    QVERIFY(calib::fitAccel(tumble_, poses_, calib::FitOptions{}, direct).ok());
    QVERIFY(calib::fitAlign(tumble_, poses_, calib::FitOptions{}, direct).ok());
    direct.source = run->cal.source;
    QVERIFY(run->cal == direct);
    // The summary line, one line per pose, then each fit's report.
    QVERIFY2(report.rfind("t.rimu: " + std::to_string(tumble_.frames()) + " frames at ", 0) == 0,
             report.c_str());
    auto lines = [](const std::string& t) { return size_t(std::count(t.begin(), t.end(), '\n')); };
    QCOMPARE(lines(report),
             1 + poses_.size() + lines(run->fits[0].second) + lines(run->fits[1].second));
    QVERIFY(report.find("  pose  1  t ") != std::string::npos);
    QVERIFY(report.size() > run->fits[1].second.size() &&
            report.compare(report.size() - run->fits[1].second.size(), std::string::npos,
                           run->fits[1].second) == 0);

    // Known rates: the plateau count is reported; a refusal names the recording.
    o.kinds = {"gyro"};
    o.known_rates = true;
    report.clear();
    auto tt = calib::runCalibration(tumble_, "t.rimu", o,
                                    [&report](const std::string& text) { report += text; });
    QVERIFY(!tt.ok());
    QVERIFY2(tt.error().message.rfind("t.rimu: gyro: 0 constant-rate plateaus found", 0) == 0,
             tt.error().message.c_str());
    QVERIFY(report.find("\n0 constant-rate plateaus\n") != std::string::npos);
    auto empty = calib::runCalibration(calib::Recording{}, "e.rimu", o, [](const std::string&) {});
    QVERIFY(!empty.ok());
    QCOMPARE(empty.error().message,
             std::string("e.rimu: no sensor frames (is it a cube recording?)"));
  }

  void calibrateOptionChecks() {
    QCOMPARE(calib::parseKinds("gyro,gyro,thermal")->size(), size_t(2));
    auto bad = calib::parseKinds("accel,,gyro");
    QVERIFY(!bad.ok());
    QVERIFY2(bad.error().message.rfind("unknown kind '' (expected accel, gyro", 0) == 0,
             bad.error().message.c_str());
    QVERIFY(calib::checkReference("stim").ok() && calib::checkReference("none").ok() &&
            calib::checkReference("b12").ok());
    QVERIFY(!calib::checkReference("b").ok() && !calib::checkReference("b1x").ok() &&
            !calib::checkReference("STIM").ok());
    const std::set<std::string> gyro = {"gyro"}, accel = {"accel"};
    QVERIFY(calib::checkKnownRateOptions(gyro, true, false).ok());
    QVERIFY(calib::checkKnownRateOptions(accel, false, false).ok());
    QVERIFY(!calib::checkKnownRateOptions(gyro, true, true).ok());
    QVERIFY(!calib::checkKnownRateOptions(accel, false, true).ok());
    QVERIFY(calib::latitudeNote({"align", "mag", "latency"}, false).empty());
    QVERIFY(calib::latitudeNote(accel, true).empty());
    for (const char* k : {"accel", "gyro", "thermal"})
      QVERIFY(calib::latitudeNote({k}, false).rfind("note: --latitude not given", 0) == 0);
  }
};

QTEST_GUILESS_MAIN(TestCalibFits)
#include "TestCalibFits.moc"
