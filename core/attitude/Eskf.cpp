// SPDX-License-Identifier: GPL-3.0-or-later
#include "attitude/Eskf.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "model/Earth.h"

namespace rimu::attitude {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
constexpr double kPi = std::numbers::pi;

// Exp of a rotation vector as a unit quaternion (Sola eq. 101):
// (cos(a/2), sin(a/2)/a th), a = |th|. Below 0.05 rad (every update and most
// propagation steps) by the Taylor series to a^6: the first term left out is
// a^8 / 10321920 < 4e-18, under the double rounding of the result, and no
// sin/cos is called (the at-rest path of docs/performance.md).
Eigen::Quaterniond expq(const Vec3& th) {
  const double a2 = th.squaredNorm();
  if (a2 < 0.0025) {
    const double c = 1 - a2 * (1.0 / 8 - a2 * (1.0 / 384 - a2 * (1.0 / 46080)));
    const double s = 0.5 - a2 * (1.0 / 48 - a2 * (1.0 / 3840 - a2 * (1.0 / 645120)));
    return Eigen::Quaterniond(c, s * th.x(), s * th.y(), s * th.z());
  }
  const double a = std::sqrt(a2);
  const double s = std::sin(0.5 * a) / a;
  return Eigen::Quaterniond(std::cos(0.5 * a), s * th.x(), s * th.y(), s * th.z());
}

// atan2(y, x) for x > 0 and |y| < 0.05 x (the heading innovation, almost
// always) by the series of atan(t), t = y/x, to t^11: the first term left out,
// t^13/13, is < 1e-18 of t, under the double rounding; else std::atan2.
double atan2Small(double y, double x) {
  if (x > 0 && std::abs(y) < 0.05 * x) {
    const double t = y / x, t2 = t * t;
    return t * (1 - t2 * (1.0 / 3 - t2 * (1.0 / 5 - t2 * (1.0 / 7 - t2 * (1.0 / 9 - t2 / 11)))));
  }
  return std::atan2(y, x);
}

bool finite3(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

}  // namespace

EskfParams EskfParams::fromNoise(double arw, double bi, double rrw) {
  EskfParams p;
  p.gyr_arw_radps_rthz = arw;
  p.gyr_bi_radps = bi;
  p.gyr_rrw_radps2_rthz = rrw;
  return p;
}

namespace {

// Every numeric field with its accepted range: validate() and set() read it.
struct ParamField {
  const char* name;
  double EskfParams::*field;
  double lo, hi;
};

const std::vector<ParamField>& paramFields() {
  static const std::vector<ParamField> fields = {
      {"gyr_arw_radps_rthz", &EskfParams::gyr_arw_radps_rthz, 1e-9, 1},
      {"gyr_bi_radps", &EskfParams::gyr_bi_radps, 0, 1},
      {"gyr_rrw_radps2_rthz", &EskfParams::gyr_rrw_radps2_rthz, 0, 1},
      {"gyr_motion_noise_rthz", &EskfParams::gyr_motion_noise_rthz, 0, 10},
      {"bias_correlation_s", &EskfParams::bias_correlation_s, 1e-3, 1e9},
      {"bias_init_sigma_radps", &EskfParams::bias_init_sigma_radps, 0, 10},
      {"bias_clip_radps", &EskfParams::bias_clip_radps, 0, 10},
      {"bias_motion_sigma_radps", &EskfParams::bias_motion_sigma_radps, 0, 10},
      {"bias_motion_time_s", &EskfParams::bias_motion_time_s, 1e-3, 1e9},
      {"acc_noise_mps2_rthz", &EskfParams::acc_noise_mps2_rthz, 1e-9, 1e3},
      {"acc_lp_tau_s", &EskfParams::acc_lp_tau_s, 0, 1e3},
      {"acc_norm_gain", &EskfParams::acc_norm_gain, 0, 1e6},
      {"acc_gate_chi2", &EskfParams::acc_gate_chi2, 0, 1e12},
      {"acc_reject_max_s", &EskfParams::acc_reject_max_s, 0, 1e9},
      {"mag_noise_rad_rthz", &EskfParams::mag_noise_rad_rthz, 1e-9, 1e3},
      {"mag_norm_tol", &EskfParams::mag_norm_tol, 0, 10},
      {"mag_dip_tol_rad", &EskfParams::mag_dip_tol_rad, 0, kPi},
      {"mag_ref_tau_s", &EskfParams::mag_ref_tau_s, 1e-3, 1e9},
      {"mag_new_field_s", &EskfParams::mag_new_field_s, 0, 1e9},
      {"mag_init_s", &EskfParams::mag_init_s, 0, 1e6},
      {"mag_gate_chi2", &EskfParams::mag_gate_chi2, 0, 1e12},
      {"mag_gate_floor_rad", &EskfParams::mag_gate_floor_rad, 0, kPi},
      {"mag_reject_max_s", &EskfParams::mag_reject_max_s, 0, 1e9},
      {"mag_bias_gain", &EskfParams::mag_bias_gain, 0, 1},
      {"mag_min_horizontal", &EskfParams::mag_min_horizontal, 0, 1},
      {"declination_rad", &EskfParams::declination_rad, -kPi, kPi},
      {"rest_gyr_radps", &EskfParams::rest_gyr_radps, 0, 100},
      {"rest_acc_mps2", &EskfParams::rest_acc_mps2, 0, 1e3},
      {"rest_time_s", &EskfParams::rest_time_s, 0, 1e9},
      {"rest_lp_tau_s", &EskfParams::rest_lp_tau_s, 0, 1e3},
      {"rest_noise_floor_radps_rthz", &EskfParams::rest_noise_floor_radps_rthz, 0, 1},
      {"latitude_rad", &EskfParams::latitude_rad, -kPi / 2, kPi / 2},
      {"gravity_mps2", &EskfParams::gravity_mps2, 0, 100},
      {"height_m", &EskfParams::height_m, -1e4, 1e5},
      {"init_tilt_sigma_rad", &EskfParams::init_tilt_sigma_rad, 1e-6, kPi},
      {"init_heading_sigma_rad", &EskfParams::init_heading_sigma_rad, 1e-6, 2 * kPi},
  };
  return fields;
}

Error rangeError(const ParamField& f, double v) {
  return Error{std::string("ESKF parameter ") + f.name + " = " + std::to_string(v) + ": expected " +
               std::to_string(f.lo) + " .. " + std::to_string(f.hi)};
}

}  // namespace

Status EskfParams::validate() const {
  for (const auto& f : paramFields())
    if (!(this->*f.field >= f.lo && this->*f.field <= f.hi)) return rangeError(f, this->*f.field);
  return okStatus();
}

Status EskfParams::set(const std::string& name, double v) {
  for (const auto& f : paramFields()) {
    if (name != f.name) continue;
    if (!(v >= f.lo && v <= f.hi)) return rangeError(f, v);
    this->*f.field = v;
    return okStatus();
  }
  return Error{"ESKF parameter \"" + name + "\": unknown (rimu attitude --help lists the names)"};
}

std::vector<std::string> EskfParams::names() {
  std::vector<std::string> out;
  for (const auto& f : paramFields()) out.emplace_back(f.name);
  return out;
}

Eskf::Eskf(const EskfParams& p) : p_(p) {
  model::EarthModel earth;
  earth.latitude_deg = p.latitude_rad * 180 / kPi;
  earth.height_m = p.height_m;
  // WGS-84 Somigliana normal gravity (core/model/Earth, NIMA TR8350.2 eq. 4-1).
  // Without a latitude (earth_rate off): standard gravity 9.80665 (CGPM 1901).
  g_ = p.gravity_mps2 > 0 ? p.gravity_mps2
       : p.earth_rate     ? earth.gravity_mps2()
                          : model::kStandardGravity_mps2;
  if (p.earth_rate) wie_n_ = earth.earthRate_n();
  qTheta_ = p.gyr_arw_radps_rthz * p.gyr_arw_radps_rthz;
  // Bias instability as a first-order Gauss-Markov of std BI over the
  // correlation time T: driving density^2 = 2 BI^2 / T; plus the RRW.
  qBias_ = p.gyr_rrw_radps2_rthz * p.gyr_rrw_radps2_rthz +
           2 * p.gyr_bi_radps * p.gyr_bi_radps / p.bias_correlation_s;
  qBiasMotion_ = p.bias_motion_sigma_radps * p.bias_motion_sigma_radps / p.bias_motion_time_s;
  sinDecl_ = std::sin(p.declination_rad);
  cosDecl_ = std::cos(p.declination_rad);
}

void Eskf::setState(const Eigen::Quaterniond& q, const Vec3& bias) {
  q_ = q.normalized();
  qg_ = q_;
  b_ = bias;
  accLpInit_ = false;
  if (!init_) {
    P_.setZero();
    P_.topLeftCorner<3, 3>() = Mat3::Identity() * p_.init_tilt_sigma_rad * p_.init_tilt_sigma_rad;
    P_.bottomRightCorner<3, 3>() =
        Mat3::Identity() * p_.bias_init_sigma_radps * p_.bias_init_sigma_radps;
  }
  init_ = true;
}

bool Eskf::init(const Vec3& acc, const Vec3& mag) {
  if (!finite3(acc) || acc.norm() < 1e-6) return false;
  const Vec3 d = -acc.normalized();  // down, body axes
  Vec3 n;
  bool haveMag = false;
  if (finite3(mag)) {
    const Vec3 mh = mag - mag.dot(d) * d;
    if (mh.norm() > p_.mag_min_horizontal * mag.norm() && mh.norm() > 1e-9) {
      // True north = magnetic north turned by -declination about down.
      n = Eigen::AngleAxisd(-p_.declination_rad, d) * mh.normalized();
      haveMag = true;
    }
  }
  if (!haveMag) {
    // No heading information: the body x axis projected on the horizontal.
    Vec3 x = Vec3::UnitX() - d.x() * d;
    if (x.norm() < 0.1) x = Vec3::UnitY() - d.y() * d;
    n = x.normalized();
  }
  const Vec3 e = d.cross(n);
  Mat3 R_nb;
  R_nb.row(0) = n.transpose();
  R_nb.row(1) = e.transpose();
  R_nb.row(2) = d.transpose();
  q_ = Eigen::Quaterniond(R_nb).normalized();
  qg_ = q_;
  P_.setZero();
  const double st = p_.init_tilt_sigma_rad, sh = p_.init_heading_sigma_rad;
  // Tilt about the NED x, y axes, heading about z; in body axes R^T D R.
  const Mat3 Dn = Vec3(st * st, st * st, sh * sh).asDiagonal();
  P_.topLeftCorner<3, 3>() = R_nb.transpose() * Dn * R_nb;
  P_.bottomRightCorner<3, 3>() =
      Mat3::Identity() * p_.bias_init_sigma_radps * p_.bias_init_sigma_radps;
  init_ = true;
  magInitT_ = 0;
  magInitN_ = 0;
  accLpInit_ = false;
  return true;
}

void Eskf::step(double dt, const Vec3& gyr, const Vec3& acc, const Vec3& mag) {
  if (traceOn_) trace_.propagated = false;
  if (!init_) {
    if (!init(acc, mag)) ++c_.nan_samples;
    return;
  }
  if (!finite3(gyr) || !(dt > 0) || dt > 1.0) {
    ++c_.nan_samples;
    return;
  }
  propagate(gyr, dt);
  if (traceOn_) {
    trace_.propagated = true;
    trace_.dt_s = dt;
    trace_.P_pred = P_;  // upper triangle valid
    for (int j = 1; j < 6; ++j)
      for (int i = 0; i < j; ++i) trace_.P_pred(j, i) = trace_.P_pred(i, j);
  }
  // Slower sensors: the noise of an update scales with the time since the last one.
  accDt_ = std::min(accDt_ + dt, 1.0);
  magDt_ = std::min(magDt_ + dt, 1.0);
  // The updates of this sample, processed one after the other on one error
  // state, then one reset (sequential Kalman filtering, Simon 2006 sec. 6.1;
  // docs/attitude.md "One reset per sample").
  beginUpdates();
  if (finite3(acc)) {
    detectRest(gyr, acc, accDt_);
    if (rest_) fuseRest(gyr, dt);
    fuseGravity(acc, accDt_);
    accDt_ = 0;
  }
  if (finite3(mag)) {
    fuseMagHeading(mag, magDt_);
    magDt_ = 0;
  }
  reset();
}

void Eskf::predict(const Vec3& gyr, double dt) {
  propagate(gyr, dt);
  mirrorP();
}

void Eskf::updateGravity(const Vec3& acc, double dt) {
  beginUpdates();
  fuseGravity(acc, dt);
  reset();
}

void Eskf::updateMagHeading(const Vec3& mag, double dt) {
  beginUpdates();
  fuseMagHeading(mag, dt);
  reset();
}

void Eskf::updateRest(const Vec3& gyr, double dt) {
  beginUpdates();
  fuseRest(gyr, dt);
  reset();
}

void Eskf::propagate(const Vec3& gyr, double dt) {
  ++c_.predictions;
  Vec3 w = gyr - b_;
  if (p_.earth_rate) w -= q_.conjugate() * wie_n_;  // R^T w_ie
  const Vec3 th = w * dt;
  const Eigen::Quaterniond dq = expq(th);
  if (traceOn_) trace_.dq = dq;
  q_ = (q_ * dq).normalized();
  qg_ = (qg_ * dq).normalized();
  // F = [[A, -I dt], [0, I]] with A = R{th}^T = R{-th} (Sola eq. 269).
  const Mat3 A = dq.conjugate().toRotationMatrix();
  // P' = F P F^T, by blocks; only the upper triangle is meaningful after this
  // (mirrorP() copies it down once per sample).
  Mat3 X;  // rows of F_theta times P (theta cols)
  X.noalias() = A * P_.topLeftCorner<3, 3>();
  X.noalias() -= dt * P_.bottomLeftCorner<3, 3>();
  Mat3 Y;  // rows of F_theta times P (bias cols)
  Y.noalias() = A * P_.topRightCorner<3, 3>();
  Y.noalias() -= dt * P_.bottomRightCorner<3, 3>();
  Mat3 nTT;
  nTT.noalias() = X * A.transpose();
  nTT.noalias() -= dt * Y;
  const double qm = p_.gyr_motion_noise_rthz * w.norm();
  nTT.diagonal().array() += (qTheta_ + qm * qm) * dt;
  P_.topLeftCorner<3, 3>() = nTT;
  P_.topRightCorner<3, 3>() = Y;
  P_.bottomRightCorner<3, 3>().diagonal().array() += qBias_ * dt;
  if (!rest_ && qBiasMotion_ > 0) {
    // The bias in motion, about the vertical only: the component the field
    // alone observes (the gravity update keeps the horizontal ones).
    const Vec3 u = q_.conjugate() * Vec3::UnitZ();
    P_.bottomRightCorner<3, 3>().noalias() += (qBiasMotion_ * dt) * (u * u.transpose());
  }
}

void Eskf::mirrorP() {
  // P is symmetric by definition; every update writes the upper triangle, and
  // this copy (instead of averaging P and P^T) keeps it exactly symmetric.
  for (int j = 1; j < 6; ++j)
    for (int i = 0; i < j; ++i) P_(j, i) = P_(i, j);
}

void Eskf::beginUpdates() {
  R_ = q_.toRotationMatrix();
  dx_.setZero();
}

void Eskf::reset() {
  // Inject the error state of this sample's updates (Sola sec. 7.1-7.2):
  // q <- q (x) Exp(dth), b <- b + db; P <- G P G^T, G = blockdiag(I - [dth/2]x, I)
  // (eq. 287), then P's lower triangle from the upper.
  if (!dx_.isZero(0)) {
    const Vec3 dth = dx_.head<3>();
    q_ = (q_ * expq(dth)).normalized();
    b_ += dx_.tail<3>();
    for (int i = 0; i < 3; ++i) b_[i] = std::clamp(b_[i], -p_.bias_clip_radps, p_.bias_clip_radps);
    // With S = [v]x, v = dth/2 (S^T = -S, S M = v x each column of M):
    //   G Ptt G^T = Ptt - S Ptt - (S Ptt)^T + S (S Ptt)^T,  G Ptb = Ptb - S Ptb.
    const Vec3 v = 0.5 * dth;
    const Mat3 Ptt = P_.topLeftCorner<3, 3>().selfadjointView<Eigen::Upper>();
    Mat3 SP, SPS;
    for (int j = 0; j < 3; ++j) SP.col(j) = v.cross(Ptt.col(j));
    for (int j = 0; j < 3; ++j) SPS.col(j) = v.cross(SP.row(j).transpose());
    P_.topLeftCorner<3, 3>() = Ptt - SP - SP.transpose() + SPS;
    for (int j = 3; j < 6; ++j) {
      const Vec3 c = P_.block<3, 1>(0, j);
      P_.block<3, 1>(0, j) = c - v.cross(c);
    }
    dx_.setZero();
  }
  mirrorP();
}

void Eskf::setDipAnchor(double dip) {
  dipAnchor_ = dip;
  dipAnchorCos_ = std::cos(dip);
  dipAnchorSin_ = std::sin(dip);
}

void Eskf::detectRest(const Vec3& gyr, const Vec3& acc, double dt) {
  if (!restLpInit_) {
    restGyrLp_ = gyr;
    restAccLp_ = acc;
    restLpInit_ = true;
  }
  const double a = p_.rest_lp_tau_s > 0 ? dt / (p_.rest_lp_tau_s + dt) : 1.0;
  restGyrLp_ += a * (gyr - restGyrLp_);
  restAccLp_ += a * (acc - restAccLp_);
  const bool still = (gyr - restGyrLp_).norm() < p_.rest_gyr_radps &&
                     (acc - restAccLp_).norm() < p_.rest_acc_mps2 &&
                     (gyr - b_).norm() < p_.rest_gyr_radps;
  restFor_ = still ? restFor_ + dt : 0;
  rest_ = restFor_ >= p_.rest_time_s;
  if (rest_ && !restSeen_) {
    restSeen_ = true;
    // The first rest inside the initial heading averaging: the turn-on bias
    // has just been learned, and the headings averaged so far carry its
    // drift (up to 0.4 deg/s x rest_time_s on the simulated cube). Average
    // afresh from here (docs/attitude.md "Static heading trend").
    if (magInitT_ < p_.mag_init_s) {
      magInitT_ = 0;
      magInitN_ = 0;
    }
  }
}

// In the fuse* updates P is read and written in its upper triangle only (the
// lower is stale between beginUpdates() and reset()), the error state dx_ of
// the earlier updates of the sample enters each innovation (y - h(x) - H dx),
// and nothing is injected: reset() does it once.

void Eskf::fuseRest(const Vec3& gyr, double dt) {
  ++c_.rest_updates;
  Vec3 y = gyr;
  if (p_.earth_rate) y.noalias() -= R_.transpose() * wie_n_;  // R^T w_ie
  const double d = p_.gyr_arw_radps_rthz + p_.rest_noise_floor_radps_rthz;
  const double r = d * d / dt;
  // H = [0 I]: S = P_bb + r I, K = P H^T S^-1 = P_.b S^-1, P <- P - K P_b.
  // (P_.b = the bias columns), by blocks: the theta-theta, theta-bias and
  // bias-bias blocks of the upper triangle.
  const Mat3 Ptb = P_.topRightCorner<3, 3>();
  const Mat3 Pbb = P_.bottomRightCorner<3, 3>().selfadjointView<Eigen::Upper>();
  Mat3 S = Pbb;
  S.diagonal().array() += r;
  const Mat3 Si = S.inverse();
  Mat3 Kt, Kb;
  Kt.noalias() = Ptb * Si;
  Kb.noalias() = Pbb * Si;
  const Vec3 nu = y - b_ - dx_.tail<3>();
  dx_.head<3>().noalias() += Kt * nu;
  dx_.tail<3>().noalias() += Kb * nu;
  P_.topLeftCorner<3, 3>().noalias() -= Kt * Ptb.transpose();
  P_.topRightCorner<3, 3>().noalias() -= Kt * Pbb;
  P_.bottomRightCorner<3, 3>().noalias() -= Kb * Pbb;
}

void Eskf::fuseGravity(const Vec3& acc, double dt) {
  // Low-pass in the gyro-propagated frame, then back to body axes.
  const Mat3 Rg = qg_.toRotationMatrix();
  const Vec3 aI = Rg * acc;
  if (!accLpInit_) {
    accLpI_ = aI;
    accLpInit_ = true;
  }
  const double a = p_.acc_lp_tau_s > 0 ? dt / (p_.acc_lp_tau_s + dt) : 1.0;
  accLpI_ += a * (aI - accLpI_);
  const Vec3 yb = Rg.transpose() * accLpI_;
  const double n = yb.norm();
  if (!(n > 1e-6)) return;
  const double dev = std::abs(n - g_) * p_.acc_norm_gain;
  const double dens2 = p_.acc_noise_mps2_rthz * p_.acc_noise_mps2_rthz + dev * dev;
  const double r = dens2 / dt;
  // Measurement y = g yb/|yb| against h = R^T (0, 0, -g) = -g u, u = R^T e_z:
  // y - h = [h]x dth + n, H = [ [h]x 0 ] of rank 2 (H^T u = 0). In the body
  // basis (r1, r2, u) of R's rows, S = H P H^T + r I is blockdiag(S_2, r), so
  // the 3-D update is exactly the 2-D one of the two horizontal components
  //   z = (r1.(y - h), r2.(y - h)) / g,  H_2 = [ [r2^T; -r1^T]  0 ],  noise r/g^2,
  // and the u component only adds (u.(y - h))^2 / r to the Mahalanobis distance.
  const Vec3 r1 = R_.row(0).transpose(), r2 = R_.row(1).transpose(), u = R_.row(2).transpose();
  const Vec3 dth = dx_.head<3>();
  const double yu = u.dot(yb) * (g_ / n) + g_;  // u.(y - h)
  const double in = 1 / n;
  Eigen::Vector2d z(r1.dot(yb) * in - r2.dot(dth), r2.dot(yb) * in + r1.dot(dth));
  const double r2n = r / (g_ * g_);
  // P H_2^T (6x2), from the upper triangle.
  const Mat3 Ptt = P_.topLeftCorner<3, 3>().selfadjointView<Eigen::Upper>();
  Eigen::Matrix<double, 6, 2> PHt;
  PHt.block<3, 1>(0, 0).noalias() = Ptt * r2;
  PHt.block<3, 1>(0, 1).noalias() = -(Ptt * r1);
  PHt.block<3, 1>(3, 0).noalias() = P_.topRightCorner<3, 3>().transpose() * r2;
  PHt.block<3, 1>(3, 1).noalias() = -(P_.topRightCorner<3, 3>().transpose() * r1);
  const double s00 = r2.dot(PHt.block<3, 1>(0, 0)) + r2n, s01 = r2.dot(PHt.block<3, 1>(0, 1)),
               s11 = -r1.dot(PHt.block<3, 1>(0, 1)) + r2n;
  const double det = s00 * s11 - s01 * s01;
  Eigen::Matrix2d Si;
  Si << s11 / det, -s01 / det, -s01 / det, s00 / det;
  if (p_.acc_gate_chi2 > 0) {
    const double d2 = z.dot(Si * z) + yu * yu / r;
    if (d2 > p_.acc_gate_chi2 && accRejectedFor_ < p_.acc_reject_max_s) {
      accRejectedFor_ += dt;
      accRejected_ = true;
      ++c_.gravity_rejected;
      return;
    }
  }
  accRejectedFor_ = 0;
  accRejected_ = false;
  ++c_.gravity_updates;
  Eigen::Matrix<double, 6, 2> K;
  K.noalias() = PHt * Si;
  dx_.noalias() += K * z;
  // P <- P - K H P = P - K (P H^T)^T, the upper blocks.
  P_.topLeftCorner<3, 3>().noalias() -= K.topRows<3>() * PHt.topRows<3>().transpose();
  P_.topRightCorner<3, 3>().noalias() -= K.topRows<3>() * PHt.bottomRows<3>().transpose();
  P_.bottomRightCorner<3, 3>().noalias() -= K.bottomRows<3>() * PHt.bottomRows<3>().transpose();
}

void Eskf::fuseMagHeading(const Vec3& mag, double dt) {
  const double mn = mag.norm();
  if (!(mn > 1e-9)) return;
  if (magInitT_ < p_.mag_init_s) {
    // The initial averaging below sets q directly: first inject what the
    // earlier updates of this sample found (as before one reset per sample).
    reset();
    R_ = q_.toRotationMatrix();
  }
  const Mat3& R = R_;
  const Vec3 m_n = R * mag;
  const double horiz = std::sqrt(m_n.x() * m_n.x() + m_n.y() * m_n.y());
  // dip = atan2(m_n,z, horiz), as the anchor dip_0 (near the reference) plus
  // the small angle atan2 of the field turned by -dip_0 (no libm call at rest).
  double dip;
  if (!magRef_) {
    dip = std::atan2(m_n.z(), horiz);
    setDipAnchor(dip);
    magRefNorm_ = magCandNorm_ = mn;
    magRefDip_ = magCandDip_ = dip;
    magRef_ = true;
  } else {
    dip = dipAnchor_ + atan2Small(m_n.z() * dipAnchorCos_ - horiz * dipAnchorSin_,
                                  horiz * dipAnchorCos_ + m_n.z() * dipAnchorSin_);
  }
  const bool off = std::abs(mn / magRefNorm_ - 1) > p_.mag_norm_tol ||
                   std::abs(dip - magRefDip_) > p_.mag_dip_tol_rad;
  if (off) {
    // Is the new field steady? Track a candidate reference.
    const bool nearCand = std::abs(mn / magCandNorm_ - 1) < p_.mag_norm_tol &&
                          std::abs(dip - magCandDip_) < p_.mag_dip_tol_rad;
    if (!nearCand) {
      magCandNorm_ = mn;
      magCandDip_ = dip;
      magCandFor_ = 0;
    } else {
      const double a = dt / (p_.mag_ref_tau_s * 0.1 + dt);
      magCandNorm_ += a * (mn - magCandNorm_);
      magCandDip_ += a * (dip - magCandDip_);
      magCandFor_ += dt;
    }
    if (magCandFor_ >= p_.mag_new_field_s) {
      magRefNorm_ = magCandNorm_;
      magRefDip_ = magCandDip_;
    } else {
      magDist_ = true;
      ++c_.mag_rejected;
      return;
    }
  }
  magDist_ = false;
  magCandNorm_ = mn;
  magCandDip_ = dip;
  magCandFor_ = 0;
  const double a = dt / (p_.mag_ref_tau_s + dt);
  magRefNorm_ += a * (mn - magRefNorm_);
  magRefDip_ += a * (dip - magRefDip_);
  if (std::abs(magRefDip_ - dipAnchor_) > 0.01) setDipAnchor(magRefDip_);
  if (horiz < p_.mag_min_horizontal * mn) return;
  // wrap(declination - atan2(m_n,y, m_n,x)) as one atan2 of the rotated field
  // (sin and cos of the difference), in (-pi, pi].
  const double innov0 =
      atan2Small(sinDecl_ * m_n.x() - cosDecl_ * m_n.y(), cosDecl_ * m_n.x() + sinDecl_ * m_n.y());
  if (magInitT_ < p_.mag_init_s) {
    // Initial heading: the running mean of the first samples' headings (gain
    // 1/k, as VQF's kMagInit), so one noisy first sample does not linger.
    magInitT_ += dt;
    ++magInitN_;
    q_ = (Eigen::Quaterniond(Eigen::AngleAxisd(innov0 / double(magInitN_), Vec3::UnitZ())) * q_)
             .normalized();
    R_ = q_.toRotationMatrix();
    // The heading is now set from the field, not integrated from the gyro:
    // its error no longer depends on the bias error, so the heading row of
    // the theta-bias covariance goes (u = the vertical in body axes). Left
    // in, the first rest update would "correct" through it the drift this
    // averaging has already taken out.
    const Vec3 u = R.row(2).transpose();
    const Mat3 Pr = Mat3::Identity() - u * u.transpose();
    P_.topRightCorner<3, 3>() = (Pr * P_.topRightCorner<3, 3>()).eval();
    return;
  }
  // H = [u^T 0], u = R^T e_z (the vertical in body axes).
  const Vec3 u = R.row(2).transpose();
  const double innov = innov0 - u.dot(dx_.head<3>());
  const double r = p_.mag_noise_rad_rthz * p_.mag_noise_rad_rthz / dt;
  Eigen::Matrix<double, 6, 1> PHt;  // P H^T, from the upper triangle
  PHt.head<3>().noalias() = P_.topLeftCorner<3, 3>().selfadjointView<Eigen::Upper>() * u;
  PHt.tail<3>().noalias() = P_.topRightCorner<3, 3>().transpose() * u;
  const double hph = u.dot(PHt.head<3>());
  const double s = hph + r;
  if (p_.mag_gate_chi2 > 0 &&
      innov * innov > p_.mag_gate_chi2 * (hph + p_.mag_gate_floor_rad * p_.mag_gate_floor_rad) &&
      magGatedFor_ < p_.mag_reject_max_s) {
    magGatedFor_ += dt;
    ++c_.mag_rejected;
    return;
  }
  magGatedFor_ = 0;
  // K = P H^T / s, then heading only: the attitude and bias gains projected on
  // the vertical (K_th <- u u^T K_th, K_b <- g_b u u^T K_b), so a disturbed field
  // never tilts the estimate. u.K_th = hph / s.
  Eigen::Matrix<double, 6, 1> K;
  K.head<3>() = u * (hph / s);
  K.tail<3>() = u * (u.dot(PHt.tail<3>()) / s * p_.mag_bias_gain);
  ++c_.mag_updates;
  dx_.noalias() += K * innov;
  // Joseph form, valid for any gain: P <- (I - K H) P (I - K H)^T + K r K^T
  //   = P - K a^T - a K^T + s K K^T = P - K v^T - v K^T, v = a - (s/2) K, a = P H^T.
  const Eigen::Matrix<double, 6, 1> v = PHt - (0.5 * s) * K;
  P_.topLeftCorner<3, 3>().noalias() -=
      K.head<3>() * v.head<3>().transpose() + v.head<3>() * K.head<3>().transpose();
  P_.topRightCorner<3, 3>().noalias() -=
      K.head<3>() * v.tail<3>().transpose() + v.head<3>() * K.tail<3>().transpose();
  P_.bottomRightCorner<3, 3>().noalias() -=
      K.tail<3>() * v.tail<3>().transpose() + v.tail<3>() * K.tail<3>().transpose();
}

Eigen::Vector3d headingPitchRoll(const Eigen::Quaterniond& q) {
  const Mat3 R = q.normalized().toRotationMatrix();
  return {std::atan2(R(1, 0), R(0, 0)), -std::asin(std::clamp(R(2, 0), -1.0, 1.0)),
          std::atan2(R(2, 1), R(2, 2))};
}

namespace {
// NED -> ENU: x_e = y_n, y_e = x_n, z_e = -z_n; 180 deg about (1, 1, 0)/sqrt(2).
const Eigen::Quaterniond kEnuFromNed(0, std::sqrt(0.5), std::sqrt(0.5), 0);
}  // namespace

Eigen::Quaterniond nedToEnu(const Eigen::Quaterniond& q_nb) { return kEnuFromNed * q_nb; }
Eigen::Quaterniond enuToNed(const Eigen::Quaterniond& q_eb) {
  return kEnuFromNed.conjugate() * q_eb;
}

}  // namespace rimu::attitude
