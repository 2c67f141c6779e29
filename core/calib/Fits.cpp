// SPDX-License-Identifier: GPL-3.0-or-later
#include "calib/Fits.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>

#include "attitude/Alignment.h"
#include "model/Earth.h"
#include "model/Turntable.h"

namespace rimu::calib {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kG0 = 9.80665;  // mg <-> m/s^2 (CGPM 1901)
const char* const kAxis = "xyz";

Eigen::Vector3d ev(const Vec3& v) { return {v[0], v[1], v[2]}; }
bool finite3(const Vec3& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// " label [x y z]" with `prec` decimals.
std::string fmtv(const char* label, const Vec3& v, int prec) {
  char buf[160];
  std::snprintf(buf, sizeof buf, " %s [%.*f %.*f %.*f]", label, prec, v[0], prec, v[1], prec, v[2]);
  return buf;
}

int boardIndex(const Recording& r, const std::string& id) {
  for (size_t b = 0; b < r.ids.size(); ++b)
    if (r.ids[b] == id) return int(b);
  return -1;
}

Status checkMounting(const Recording& r, const FitOptions& o) {
  if (int(o.mounting.boards.size()) < r.n_boards)
    return Error{"the mounting has " + std::to_string(o.mounting.boards.size()) +
                 " boards, the recording " + std::to_string(r.n_boards)};
  return okStatus();
}

Eigen::Matrix3d nominal(const FitOptions& o, int b) { return o.mounting.boards[size_t(b)].R_bs; }

// The board's rotation sensor -> body with its calibrated alignment, if any.
Eigen::Matrix3d aligned(const FitOptions& o, const Calibration& cal, const Recording& r, int b) {
  const BoardCal* bc = cal.find(r.ids[size_t(b)]);
  Eigen::Matrix3d R = nominal(o, b);
  if (bc && bc->alignment_mrad) R = expRotation(ev(*bc->alignment_mrad) * 1e-3) * R;
  return R;
}

// Accelerometer model: f = T(alpha) diag(1/(1+s)) (y - b); theta = (b, s, alpha).
Eigen::Vector3d accModel(const Eigen::Matrix<double, 9, 1>& th, const Eigen::Vector3d& y) {
  Eigen::Matrix3d T;
  T << 1, -th[6], th[7], 0, 1, -th[8], 0, 0, 1;
  Eigen::Vector3d u;
  for (int i = 0; i < 3; ++i) u[i] = (y[i] - th[i]) / (1.0 + th[3 + i]);
  return T * u;
}

// Corrected sensor-axes vectors of a board (no alignment).
struct Corr {
  BoardCorrection acc;  // acc and gyro, built with R_nom = I: stays in sensor axes
};
Corr sensorCorrection(const BoardCal* bc) {
  Corr c;
  if (!bc) return c;
  BoardCal noAlign = *bc;
  noAlign.alignment_mrad.reset();
  noAlign.thermal.reset();
  noAlign.latency_ms.reset();
  noAlign.mag_alignment_mrad.reset();
  if (noAlign.gyr) noAlign.gyr->alignment_mrad.reset();
  c.acc = correctionFor(noAlign, Eigen::Matrix3d::Identity());
  return c;
}
Eigen::Vector3d corrAcc(const Corr& c, const Vec3& y) {
  BoardSample s;
  s.acc_mps2 = y;
  apply(c.acc, s);
  return ev(s.acc_mps2);
}
Eigen::Vector3d corrGyr(const Corr& c, const Vec3& y) {
  BoardSample s;
  s.gyr_radps = y;
  apply(c.acc, s);
  return ev(s.gyr_radps);
}

// Reference vectors in body axes: the STIM300 or the master board.
struct Ref {
  int master = -1;  // board index when a board is the reference
  bool stim = false;
};
Result<Ref> reference(const Recording& r, const FitOptions& o, const char* what) {
  Ref ref;
  if (o.reference == "stim") {
    if (!r.has_ref)
      return Error{std::string(what) +
                   " against the STIM300: the recording has no STIM300 samples (use "
                   "--reference bN for a master board)"};
    ref.stim = true;
    return ref;
  }
  if (o.reference == "none") return ref;
  const int m = boardIndex(r, o.reference);
  if (m < 0)
    return Error{std::string(what) + ": reference '" + o.reference +
                 "' is neither stim, none nor a board of the recording (b1..b" +
                 std::to_string(r.n_boards) + ")"};
  ref.master = m;
  return ref;
}

// Mean board temperature over the poses (NaN without a temperature channel).
double meanPoseTemp(const std::vector<Pose>& poses, int b) {
  double sum = 0;
  int n = 0;
  for (const auto& p : poses)
    if (std::isfinite(p.temp[size_t(b)])) {
      sum += p.temp[size_t(b)];
      ++n;
    }
  return n ? sum / n : kNaN;
}

}  // namespace

double localGravity(double latitude_deg, double height_m) {
  model::EarthModel e;
  e.latitude_deg = latitude_deg;
  e.height_m = height_m;
  return e.gravity_mps2();
}

Result<Eigen::Matrix3d> solveWahba(const std::vector<Eigen::Vector3d>& ref,
                                   const std::vector<Eigen::Vector3d>& obs,
                                   const std::vector<double>& w) {
  // Markley (1988): B = sum w r o^T = U S V^T, R = U diag(1, 1, det U det V) V^T.
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < ref.size() && k < obs.size() && k < w.size(); ++k)
    B += w[k] * ref[k] * obs[k].transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  if (!(s[0] > 0) || s[1] < 1e-3 * s[0])
    return Error{
        "the vectors are (nearly) parallel: Wahba's problem needs at least two "
        "directions"};
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU().determinant() * svd.matrixV().determinant()) < 0 ? -1 : 1;
  return Eigen::Matrix3d(svd.matrixU() * D * svd.matrixV().transpose());
}

// ---------------------------------------------------------------------------

Result<std::string> fitAccel(const Recording& r, const std::vector<Pose>& poses,
                             const FitOptions& o, Calibration& cal) {
  const double g = localGravity(o.latitude_deg, o.height_m);
  const int n = int(poses.size());
  if (n < o.min_poses)
    return Error{"accel: " + std::to_string(n) + " static poses found, need at least " +
                 std::to_string(o.min_poses) +
                 " (12-24 recommended) with every axis of every board pointing up and down; "
                 "hold each pose >= 4 s (rimu simulate --profile tumble shows a procedure)"};
  std::string rep;
  char buf[400];
  std::snprintf(buf, sizeof buf, "accel: %d poses, g = %.7f m/s^2 (WGS-84 at %.4f deg, %.0f m)\n",
                n, g, o.latitude_deg, o.height_m);
  rep += buf;
  std::vector<BoardCal> out;
  for (int b = 0; b < r.n_boards; ++b) {
    const std::string& id = r.ids[size_t(b)];
    // Coverage: every sensor axis up and down.
    for (int k = 0; k < 3; ++k) {
      double mx = -1e9, mn = 1e9;
      for (const auto& p : poses) {
        mx = std::max(mx, p.acc[size_t(b)][size_t(k)] / g);
        mn = std::min(mn, p.acc[size_t(b)][size_t(k)] / g);
      }
      if (mx < o.min_axis_g || mn > -o.min_axis_g) {
        std::snprintf(buf, sizeof buf,
                      "accel: %s axis %c never pointed %s (its specific force spans %.2f..%.2f "
                      "g over the %d poses; need beyond -%.1f and +%.1f g): add poses with that "
                      "axis up and down",
                      id.c_str(), kAxis[k], mx < o.min_axis_g ? "up" : "down", mn, mx, n,
                      o.min_axis_g, o.min_axis_g);
        return Error{buf};
      }
    }
    Eigen::Matrix<double, 9, 1> th = Eigen::Matrix<double, 9, 1>::Zero();
    auto resid = [&](const Eigen::Matrix<double, 9, 1>& t, Eigen::VectorXd& res) {
      res.resize(n);
      for (int k = 0; k < n; ++k)
        res[k] = accModel(t, ev(poses[size_t(k)].acc[size_t(b)])).norm() - g;
    };
    Eigen::VectorXd res, res2;
    Eigen::MatrixXd J(n, 9);
    const double steps[9] = {1e-5, 1e-5, 1e-5, 1e-7, 1e-7, 1e-7, 1e-7, 1e-7, 1e-7};
    double lambda = 1e-3;
    resid(th, res);
    double cost = res.squaredNorm();
    for (int it = 0; it < 100; ++it) {
      for (int j = 0; j < 9; ++j) {
        Eigen::Matrix<double, 9, 1> t2 = th;
        t2[j] += steps[j];
        resid(t2, res2);
        J.col(j) = (res2 - res) / steps[j];
      }
      const Eigen::MatrixXd A = J.transpose() * J;
      const Eigen::VectorXd gr = J.transpose() * res;
      bool improved = false;
      for (int tries = 0; tries < 20 && !improved; ++tries) {
        Eigen::MatrixXd Ad = A;
        for (int j = 0; j < 9; ++j) Ad(j, j) += lambda * std::max(A(j, j), 1e-12);
        const Eigen::Matrix<double, 9, 1> d = Ad.ldlt().solve(-gr);
        const Eigen::Matrix<double, 9, 1> t2 = th + d;
        resid(t2, res2);
        const double c2 = res2.squaredNorm();
        if (std::isfinite(c2) && c2 <= cost) {
          th = t2;
          res = res2;
          improved = cost - c2 > 1e-18 * (1 + cost) || d.norm() > 1e-12;
          cost = c2;
          lambda = std::max(lambda / 10, 1e-12);
          if (!improved) break;
        } else {
          lambda *= 10;
        }
      }
      if (!improved) break;
    }
    // Observability: the normalised information matrix must be well conditioned.
    for (int j = 0; j < 9; ++j) {
      Eigen::Matrix<double, 9, 1> t2 = th;
      t2[j] += steps[j];
      resid(t2, res2);
      J.col(j) = (res2 - res) / steps[j];
    }
    Eigen::MatrixXd A = J.transpose() * J;
    Eigen::VectorXd sc(9);
    for (int j = 0; j < 9; ++j) sc[j] = A(j, j) > 0 ? 1 / std::sqrt(A(j, j)) : 0;
    const Eigen::MatrixXd An = sc.asDiagonal() * A * sc.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(An);
    const double rcond = es.eigenvalues()[0] / std::max(es.eigenvalues()[8], 1e-300);
    if (!(rcond > 1e-6)) {
      const char* names[9] = {"bias x",  "bias y",     "bias z",     "scale x",   "scale y",
                              "scale z", "nonorth yz", "nonorth zy", "nonorth zx"};
      int worst = 0;
      for (int j = 0; j < 9; ++j)
        if (std::abs(es.eigenvectors()(j, 0)) > std::abs(es.eigenvectors()(worst, 0))) worst = j;
      std::snprintf(buf, sizeof buf,
                    "accel: %s: the %d poses do not constrain all 9 parameters (mostly %s; "
                    "condition 1/%.3g): add poses with the board tilted between the faces",
                    id.c_str(), n, names[worst], 1 / std::max(rcond, 1e-300));
      return Error{buf};
    }
    const double dof = std::max(1, n - 9);
    const double s2 = n > 9 ? cost / dof : 0;
    double noise2 = 0;  // the poses' own noise, a floor for tiny residuals
    for (const auto& p : poses) noise2 += ev(p.acc_std[size_t(b)]).squaredNorm() / 3;
    noise2 /= n;
    const Eigen::MatrixXd C = A.inverse() * std::max(s2, noise2);
    AccCal a;
    a.temp_degC = meanPoseTemp(poses, b);
    for (int k = 0; k < 3; ++k) {
      a.bias_mg[size_t(k)] = th[k] / (1e-3 * kG0);
      a.scale_ppm[size_t(k)] = th[3 + k] * 1e6;
      a.nonorth_mrad[size_t(k)] = th[6 + k] * 1e3;
      a.bias_sigma_mg[size_t(k)] = std::sqrt(C(k, k)) / (1e-3 * kG0);
      a.scale_sigma_ppm[size_t(k)] = std::sqrt(C(3 + k, 3 + k)) * 1e6;
      a.nonorth_sigma_mrad[size_t(k)] = std::sqrt(C(6 + k, 6 + k)) * 1e3;
    }
    a.poses = n;
    a.residual_mg = std::sqrt(cost / n) / (1e-3 * kG0);
    double worst = 0;
    for (int k = 0; k < n; ++k) worst = std::max(worst, std::abs(res[k]));
    BoardCal bc;
    bc.id = id;
    bc.acc = a;
    out.push_back(bc);
    rep += "  " + id + fmtv("bias_mg", a.bias_mg, 3) + fmtv("scale_ppm", a.scale_ppm, 0) +
           fmtv("nonorth_mrad", a.nonorth_mrad, 3);
    std::snprintf(buf, sizeof buf, " residual rms %.4f max %.4f mg\n", a.residual_mg,
                  worst / (1e-3 * kG0));
    rep += buf;
    rep += "    per pose (mg):";
    for (int k = 0; k < n; ++k) {
      std::snprintf(buf, sizeof buf, " %.3f", res[k] / (1e-3 * kG0));
      rep += buf;
    }
    rep += "\n";
  }
  for (const auto& bc : out) cal.board(bc.id).acc = bc.acc;
  cal.latitude_deg = o.latitude_deg;
  cal.gravity_mps2 = g;
  return rep;
}

// ---------------------------------------------------------------------------

namespace {

// Samples of near-constant rotation: reference rate above the threshold and
// its derivative below the limit. Reference rates in body axes.
struct Motion {
  std::vector<size_t> idx;
  std::vector<Eigen::Vector3d> w_ref;  // body axes, per frame (NaN if none)
};

// Frames of near-constant rotation where board b has data: reference rate
// above motion_min_dps, its central-difference derivative below the limit.
std::vector<size_t> rotationFrames(const Recording& r, const std::vector<Eigen::Vector3d>& wref,
                                   const FitOptions& o, int b) {
  const double dt = 1.0 / (r.rate_hz > 0 ? r.rate_hz : 125.0);
  std::vector<size_t> idx;
  for (size_t i = 1; i + 1 < r.frames(); ++i) {
    const Eigen::Vector3d& x = wref[i];
    if (!x.allFinite() || !wref[i - 1].allFinite() || !wref[i + 1].allFinite()) continue;
    if (x.norm() < o.motion_min_dps * kDeg) continue;
    if ((wref[i + 1] - wref[i - 1]).norm() / (2 * dt) > o.max_ang_acc_radps2) continue;
    if (!finite3(r.gyr[size_t(b)][i])) continue;
    idx.push_back(i);
  }
  return idx;
}

std::vector<Eigen::Vector3d> refRates(const Recording& r, const FitOptions& o, const Ref& ref,
                                      const Calibration& cal) {
  std::vector<Eigen::Vector3d> w(r.frames(), Eigen::Vector3d::Constant(kNaN));
  if (ref.stim) {
    for (size_t i = 0; i < r.frames(); ++i)
      if (finite3(r.ref_gyr[i])) w[i] = o.R_b_stim * ev(r.ref_gyr[i]);
  } else if (ref.master >= 0) {
    const Corr c = sensorCorrection(cal.find(r.ids[size_t(ref.master)]));
    const Eigen::Matrix3d R = nominal(o, ref.master);
    for (size_t i = 0; i < r.frames(); ++i) {
      const Vec3& y = r.gyr[size_t(ref.master)][i];
      if (finite3(y)) w[i] = R * corrGyr(c, y);
    }
  }
  return w;
}

// The fitted gyro matrix of  y - b = A R_nom^T w  (sensor axes) split as the
// simulator's model y = diag(1+s) T^-1 R_true^T w with R_true = Exp(m) R_nom:
// A = U Q (RQ decomposition: QR of A^-1 = Q^T U^-1, signs so that U has a
// positive diagonal), U = diag(1+s) T^-1 upper triangular with unit-diagonal
// T, Q = R_nom^T Exp(m)^T R_nom a rotation. Sigmas from the per-row residual
// sums of squares rssk over dof degrees of freedom and (X^T X)^-1 (white
// noise), plus, when given, a slow bias wander: drift[k] (rad/s, the rest
// poses' bias scatter of row k) over the RMS reference rate x_rms[j] of
// column j (rad/s), taken as fully correlated over the fit, so that
// sigma(a_kj)^2 += (drift_k / x_rms_j)^2.
void splitGyroMatrix(const Eigen::Matrix3d& A, const Eigen::Matrix3d& Rn,
                     const Eigen::Matrix3d& XXi, const Eigen::Vector3d& rssk, double dof,
                     GyrCal& gc, const Eigen::Vector3d& drift = Eigen::Vector3d::Zero(),
                     const Eigen::Vector3d& x_rms = Eigen::Vector3d::Ones()) {
  Eigen::HouseholderQR<Eigen::Matrix3d> qr(A.inverse());
  Eigen::Matrix3d Qf = qr.householderQ();
  Eigen::Matrix3d Rf = qr.matrixQR().triangularView<Eigen::Upper>();
  for (int k = 0; k < 3; ++k)
    if (Rf(k, k) < 0) {
      Rf.row(k) *= -1;
      Qf.col(k) *= -1;
    }
  const Eigen::Matrix3d Q = Qf.transpose();
  const Eigen::Vector3d sc = Rf.inverse().diagonal();
  const Eigen::Matrix3d T = Rf * sc.asDiagonal();  // U^-1 diag(1+s): unit diagonal
  const Eigen::Vector3d m = logRotation(Rn * Q.transpose() * Rn.transpose());
  for (int k = 0; k < 3; ++k) {
    double d2 = 0;  // drift share of the off-diagonal entries of row k
    for (int j = 0; j < 3; ++j)
      if (j != k) d2 += std::pow(drift[k] / x_rms[j], 2) / 2;
    gc.scale_ppm[size_t(k)] = (sc[k] - 1) * 1e6;
    gc.scale_sigma_ppm[size_t(k)] =
        std::sqrt(rssk[k] / dof * XXi(k, k) + std::pow(drift[k] / x_rms[k], 2)) * 1e6;
    // Off-diagonal entries of A: their standard errors stand for the angles'.
    gc.nonorth_sigma_mrad[size_t(k)] =
        std::sqrt(rssk[k] / dof * (XXi.trace() - XXi(k, k)) / 2 + d2) * 1e3;
  }
  gc.alignment_sigma_mrad = gc.nonorth_sigma_mrad;
  gc.has_scale = true;
  gc.nonorth_mrad = Vec3{-T(0, 1) * 1e3, T(0, 2) * 1e3, -T(1, 2) * 1e3};
  gc.alignment_mrad = Vec3{m[0] * 1e3, m[1] * 1e3, m[2] * 1e3};
}

}  // namespace

Result<std::string> fitGyro(const Recording& r, const std::vector<Pose>& poses, const FitOptions& o,
                            Calibration& cal) {
  if (auto st = checkMounting(r, o); !st) return st.error();
  auto ref = reference(r, o, "gyro");
  if (!ref) return ref.error();
  if (poses.empty())
    return Error{"gyro: no static pose found (the bias needs the cube at rest for >= 4 s)"};
  const double we = model::kEarthRate_radps;
  const double sl = std::sin(o.latitude_deg * kDeg);
  std::string rep;
  char buf[400];
  std::snprintf(buf, sizeof buf, "gyro: %zu rest poses, reference %s\n", poses.size(),
                o.reference.c_str());
  rep += buf;
  const std::vector<Eigen::Vector3d> wref = refRates(r, o, *ref, cal);
  std::vector<GyrCal> out(size_t(r.n_boards));
  for (int b = 0; b < r.n_boards; ++b) {
    const std::string& id = r.ids[size_t(b)];
    const Eigen::Matrix3d R = aligned(o, cal, r, b);
    GyrCal& gc = out[size_t(b)];
    // Bias: per pose y - (what the board should see of the reference or Earth rate).
    std::vector<Eigen::Vector3d> pb;
    for (const auto& p : poses) {
      Eigen::Vector3d expect = Eigen::Vector3d::Zero();
      if (ref->stim && finite3(p.ref_gyr)) {
        expect = R.transpose() * (o.R_b_stim * ev(p.ref_gyr));
      } else {
        const Eigen::Vector3d f = ev(p.acc[size_t(b)]);
        if (f.norm() > 0) expect = we * sl * f.normalized();  // vertical Earth rate (up)
      }
      pb.push_back(ev(p.gyr[size_t(b)]) - expect);
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& v : pb) mean += v;
    mean /= double(pb.size());
    Eigen::Vector3d var = Eigen::Vector3d::Zero();
    for (const auto& v : pb) var += (v - mean).cwiseAbs2();
    const double np = double(pb.size());
    for (int k = 0; k < 3; ++k) {
      gc.bias_dps[size_t(k)] = mean[k] / kDeg;
      gc.bias_sigma_dps[size_t(k)] = np > 1 ? std::sqrt(var[k] / (np - 1) / np) / kDeg : 0;
    }
    gc.residual_dps = np > 1 ? std::sqrt(var.sum() / 3 / (np - 1)) / kDeg : 0;
    gc.temp_degC = meanPoseTemp(poses, b);
    rep += "  " + id + fmtv("bias_dps", gc.bias_dps, 5);
    // Scale, non-orthogonality and the gyro's own alignment: y = A x + c over
    // near-constant rotations, x = R_nom^T w_ref the reference in nominal
    // sensor axes. The offset c is fitted with A (and dropped: the bias is
    // the rest poses'), so that the bias drift between the rest poses and the
    // rotations (flicker, ~0.005 deg/s) does not leak into A through
    // rotations that are not symmetric in sign (a tumble's: ~100 ppm).
    if ((ref->stim || ref->master >= 0) && ref->master != b) {
      const Eigen::Matrix3d Rn = nominal(o, b);
      Eigen::Matrix4d ZZ = Eigen::Matrix4d::Zero();
      Eigen::Matrix<double, 3, 4> YZ = Eigen::Matrix<double, 3, 4>::Zero();
      const std::vector<size_t> rot = rotationFrames(r, wref, o, b);
      const size_t used = rot.size();
      for (size_t i : rot) {
        Eigen::Vector4d z;
        z << Rn.transpose() * wref[i], 1.0;
        ZZ += z * z.transpose();
        YZ += ev(r.gyr[size_t(b)][i]) * z.transpose();
      }
      const Eigen::Matrix3d XX = ZZ.topLeftCorner<3, 3>();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(XX);
      const double minEig = used ? es.eigenvalues()[0] / double(used) : 0;
      // Rotations about all three axes: the smallest eigenvalue of the mean
      // x x^T must correspond to at least 1 deg/s RMS.
      if (used < 100 || !(std::sqrt(std::max(0.0, minEig)) > 1.0 * kDeg)) {
        if (used < 100) {
          std::snprintf(buf, sizeof buf,
                        "gyro: %s: scale, non-orthogonality and alignment need rotations about "
                        "all three axes at near-constant rates above %.0f deg/s (found %zu "
                        "samples, need 100; a turntable run: rimu simulate --profile turntable)",
                        id.c_str(), o.motion_min_dps, used);
          return Error{buf};
        }
        // The weakest direction in body axes names the missing axis.
        const Eigen::Vector3d v = Rn * es.eigenvectors().col(0);
        int ax = 0;
        for (int k = 1; k < 3; ++k)
          if (std::abs(v[k]) > std::abs(v[ax])) ax = k;
        const double sgn = v[ax] < 0 ? -1 : 1;
        std::snprintf(buf, sizeof buf,
                      "gyro: %s: no rotation about body %c (weakest direction [%.2f %.2f %.2f] "
                      "in body axes, %.2f deg/s RMS over %zu near-constant-rate samples; scale, "
                      "non-orthogonality and alignment need rotations about all three axes, "
                      ">= 1 deg/s RMS each: add turns about body %c, e.g. rimu simulate "
                      "--profile turntable or tumble)",
                      id.c_str(), kAxis[ax], sgn * v[0], sgn * v[1], sgn * v[2],
                      std::sqrt(std::max(0.0, minEig)) / kDeg, used, kAxis[ax]);
        return Error{buf};
      }
      const Eigen::Matrix4d ZZi = ZZ.inverse();
      const Eigen::Matrix<double, 3, 4> Ac = YZ * ZZi;
      const Eigen::Matrix3d A = Ac.leftCols<3>();
      const Eigen::Vector3d c = Ac.col(3);
      double rss = 0;
      Eigen::Vector3d rssk = Eigen::Vector3d::Zero();
      for (size_t i : rot) {
        const Eigen::Vector3d e = ev(r.gyr[size_t(b)][i]) - c - A * (Rn.transpose() * wref[i]);
        rss += e.squaredNorm();
        rssk += e.cwiseAbs2();
      }
      // The bias wander between the rest poses, for the sigmas.
      const Eigen::Vector3d drift =
          np > 1 ? Eigen::Vector3d((var / (np - 1)).cwiseSqrt()) : Eigen::Vector3d::Zero();
      const Eigen::Vector3d x_rms = (XX.diagonal() / double(used)).cwiseSqrt();
      splitGyroMatrix(A, Rn, ZZi.topLeftCorner<3, 3>(), rssk, std::max(1.0, double(used) - 4),
                      gc, drift, x_rms);
      gc.residual_dps = std::sqrt(rss / 3 / std::max(1.0, double(used))) / kDeg;
      std::snprintf(buf, sizeof buf, " rate residual rms %.4f deg/s over %zu samples",
                    gc.residual_dps, used);
      rep += fmtv("scale_ppm", gc.scale_ppm, 0) + fmtv("nonorth_mrad", *gc.nonorth_mrad, 3) +
             fmtv("alignment_mrad", *gc.alignment_mrad, 3) + buf;
    } else {
      std::snprintf(buf, sizeof buf, " pose-to-pose rms %.5f deg/s", gc.residual_dps);
      rep += buf;
      if (!ref->stim && ref->master < 0)
        rep +=
            " (no reference: scale not fitted; the horizontal Earth rate, up to 15 deg/h "
            "cos(lat), stays in the bias)";
    }
    rep += "\n";
  }
  for (int b = 0; b < r.n_boards; ++b) cal.board(r.ids[size_t(b)]).gyr = out[size_t(b)];
  if (cal.reference.empty()) cal.reference = o.reference;
  return rep;
}

// ---------------------------------------------------------------------------

std::vector<KnownRate> turntableRates() {
  std::vector<KnownRate> out;
  for (const auto& p : model::turntablePlateaus()) {
    KnownRate k;
    k.w_dps[size_t(p.axis)] = p.rate_dps;
    k.duration_s = model::kTurntablePlateau_s;
    out.push_back(k);
  }
  return out;
}

Result<std::string> fitGyroRates(const Recording& r, const std::vector<Pose>& poses,
                                 const std::vector<Pose>& plateaus,
                                 const std::vector<KnownRate>& rates, const FitOptions& o,
                                 Calibration& cal) {
  if (auto st = checkMounting(r, o); !st) return st.error();
  char buf[400];
  if (plateaus.size() != rates.size()) {
    std::snprintf(buf, sizeof buf,
                  "gyro: %zu constant-rate plateaus found, the known rates list %zu (rotations "
                  "about all three axes, each plateau held >= 4 s; rimu simulate --profile "
                  "turntable shows the procedure)",
                  plateaus.size(), rates.size());
    return Error{buf};
  }
  // Bias from rest: fitGyro without a reference (vertical Earth rate removed).
  FitOptions bo = o;
  bo.reference = "none";
  Calibration biasCal = cal;
  auto brep = fitGyro(r, poses, bo, biasCal);
  if (!brep) return brep.error();
  const size_t P = plateaus.size();
  std::vector<Eigen::Vector3d> wb(P);
  Eigen::Matrix3d span = Eigen::Matrix3d::Zero();
  for (size_t p = 0; p < P; ++p) {
    wb[p] = ev(rates[p].w_dps) * kDeg;
    span += wb[p] * wb[p].transpose() / double(P);
    // The plateau must be the one the list says: board 1's nominal body rate.
    const Eigen::Vector3d meas = nominal(o, 0) * ev(plateaus[p].gyr[0]);
    if (!meas.allFinite() || (meas - wb[p]).norm() > 0.1 * wb[p].norm() + 0.5 * kDeg) {
      std::snprintf(buf, sizeof buf,
                    "gyro: plateau %zu (%.2f..%.2f s) turns at [%.2f %.2f %.2f] deg/s (b1, "
                    "body axes), known rate %zu says [%.2f %.2f %.2f] deg/s",
                    p + 1, plateaus[p].t0_s, plateaus[p].t1_s, meas[0] / kDeg, meas[1] / kDeg,
                    meas[2] / kDeg, p + 1, rates[p].w_dps[0], rates[p].w_dps[1],
                    rates[p].w_dps[2]);
      return Error{buf};
    }
    // Its length, when the list gives one: detection trims the ramps, so a
    // detected plateau is a little shorter than the nominal one.
    const double len = plateaus[p].t1_s - plateaus[p].t0_s;
    const double d = rates[p].duration_s;
    if (std::isfinite(d) && (len < 0.5 * d || len > d + 2.0)) {
      std::snprintf(buf, sizeof buf,
                    "gyro: plateau %zu (%.2f..%.2f s) lasts %.2f s, known rate %zu says %.2f s "
                    "(expected between %.2f and %.2f s: is a plateau missing or split?)",
                    p + 1, plateaus[p].t0_s, plateaus[p].t1_s, len, p + 1, d, 0.5 * d, d + 2.0);
      return Error{buf};
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(span);
  if (!(es.eigenvalues()[0] > std::pow(1.0 * kDeg, 2))) {
    const Eigen::Vector3d v = es.eigenvectors().col(0);
    int ax = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(v[k]) > std::abs(v[ax])) ax = k;
    std::snprintf(buf, sizeof buf,
                  "gyro: the known rates do not turn about body %c (%.2f deg/s RMS in the "
                  "weakest direction, need 1): scale, non-orthogonality and alignment need "
                  "rotations about x, y and z",
                  kAxis[ax], std::sqrt(std::max(0.0, es.eigenvalues()[0])) / kDeg);
    return Error{buf};
  }
  std::string rep = *brep;
  std::snprintf(buf, sizeof buf, "gyro: %zu known-rate plateaus (no reference)\n", P);
  rep += buf;
  for (int b = 0; b < r.n_boards; ++b) {
    const std::string& id = r.ids[size_t(b)];
    GyrCal gc = *biasCal.find(id)->gyr;
    const Eigen::Vector3d bias = ev(gc.bias_dps) * kDeg;
    const Eigen::Matrix3d Rn = nominal(o, b);
    Eigen::Matrix3d YX = Eigen::Matrix3d::Zero(), XX = Eigen::Matrix3d::Zero();
    for (size_t p = 0; p < P; ++p) {
      const Eigen::Vector3d x = Rn.transpose() * wb[p];
      YX += (ev(plateaus[p].gyr[size_t(b)]) - bias) * x.transpose();
      XX += x * x.transpose();
    }
    const Eigen::Matrix3d A = YX * XX.inverse();
    double rss = 0;
    Eigen::Vector3d rssk = Eigen::Vector3d::Zero();
    for (size_t p = 0; p < P; ++p) {
      const Eigen::Vector3d e =
          ev(plateaus[p].gyr[size_t(b)]) - bias - A * (Rn.transpose() * wb[p]);
      rss += e.squaredNorm();
      rssk += e.cwiseAbs2();
    }
    splitGyroMatrix(A, Rn, XX.inverse(), rssk, std::max(1.0, double(P) - 3), gc);
    gc.plateaus = int(P);
    gc.residual_dps = std::sqrt(rss / 3 / double(P)) / kDeg;
    cal.board(id).gyr = gc;
    std::snprintf(buf, sizeof buf, " plateau residual rms %.5f deg/s\n", gc.residual_dps);
    rep += "  " + id + fmtv("scale_ppm", gc.scale_ppm, 0) + fmtv("nonorth_mrad", *gc.nonorth_mrad, 3) +
           fmtv("alignment_mrad", *gc.alignment_mrad, 3) + buf;
  }
  if (cal.reference.empty()) cal.reference = "none";
  return rep;
}

// ---------------------------------------------------------------------------

Result<std::string> fitAlign(const Recording& r, const std::vector<Pose>& poses,
                             const FitOptions& o, Calibration& cal) {
  if (auto st = checkMounting(r, o); !st) return st.error();
  auto ref = reference(r, o, "align");
  if (!ref) return ref.error();
  if (!ref->stim && ref->master < 0)
    return Error{"align: needs a reference: --reference stim or --reference bN (a master board)"};
  for (int b = 0; b < r.n_boards; ++b) {
    const BoardCal* bc = cal.find(r.ids[size_t(b)]);
    if (!bc || !bc->acc)
      return Error{"align: " + r.ids[size_t(b)] +
                   " has no accelerometer calibration; its bias would tilt the fit (run "
                   "'accel' on the same recording first, e.g. rimu calibrate accel,align, or "
                   "give --in CAL.json)"};
  }
  if (poses.size() < 2)
    return Error{"align: " + std::to_string(poses.size()) +
                 " static poses found, need at least 2 with different tilts (the more the "
                 "better)"};
  std::string rep;
  char buf[300];
  std::snprintf(buf, sizeof buf, "align: %zu poses, reference %s\n", poses.size(),
                o.reference.c_str());
  rep += buf;
  // Reference vectors in body axes per pose.
  std::vector<Eigen::Vector3d> fref(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    const Pose& p = poses[k];
    if (ref->stim) {
      fref[k] = finite3(p.ref_acc) ? Eigen::Vector3d(o.R_b_stim * ev(p.ref_acc))
                                   : Eigen::Vector3d::Constant(kNaN);
    } else {
      const Corr c = sensorCorrection(cal.find(r.ids[size_t(ref->master)]));
      fref[k] = nominal(o, ref->master) * corrAcc(c, p.acc[size_t(ref->master)]);
    }
  }
  const std::vector<Eigen::Vector3d> wref = refRates(r, o, *ref, cal);
  std::vector<std::pair<std::string, std::pair<Vec3, std::pair<double, int>>>> out;
  for (int b = 0; b < r.n_boards; ++b) {
    const std::string& id = r.ids[size_t(b)];
    if (b == ref->master) {
      out.push_back({id, {Vec3{}, {0.0, 0}}});
      rep += "  " + id + " is the reference: alignment 0\n";
      continue;
    }
    const BoardCal* bc = cal.find(id);
    const Corr c = sensorCorrection(bc);
    std::vector<Eigen::Vector3d> rv, ov;
    std::vector<double> w;
    for (size_t k = 0; k < poses.size(); ++k) {
      if (!fref[k].allFinite()) continue;
      rv.push_back(fref[k].normalized());
      ov.push_back(corrAcc(c, poses[k].acc[size_t(b)]).normalized());
      w.push_back(1.0);
    }
    const size_t nStatic = rv.size();
    // Rotation vectors (calibrated gyro) during near-constant rotations.
    if (bc->gyr && bc->gyr->has_scale) {
      const std::vector<size_t> idx = rotationFrames(r, wref, o, b);
      // As much weight in the rotations as in the poses, spread by |w|^2.
      double sw = 0;
      for (size_t i : idx) sw += wref[i].squaredNorm();
      for (size_t i : idx) {
        rv.push_back(wref[i].normalized());
        ov.push_back(corrGyr(c, r.gyr[size_t(b)][i]).normalized());
        w.push_back(double(std::max<size_t>(nStatic, 1)) * wref[i].squaredNorm() / sw);
      }
    }
    auto R = solveWahba(rv, ov, w);
    if (!R) return Error{"align: " + id + ": " + R.error().message};
    double ss = 0, sw = 0;
    for (size_t k = 0; k < rv.size(); ++k) {
      const double ang = std::asin(std::min(1.0, (*R * ov[k]).cross(rv[k]).norm()));
      ss += w[k] * ang * ang;
      sw += w[k];
    }
    const Eigen::Vector3d m = logRotation(*R * nominal(o, b).transpose());
    const double res = sw > 0 ? std::sqrt(ss / sw) * 1e3 : 0;
    out.push_back({id, {Vec3{m[0] * 1e3, m[1] * 1e3, m[2] * 1e3}, {res, int(rv.size())}}});
    std::snprintf(buf, sizeof buf,
                  " (|m| %.3f mrad) residual rms %.4f mrad over %zu vectors (%zu poses)\n",
                  m.norm() * 1e3, res, rv.size(), nStatic);
    rep += "  " + id + fmtv("alignment_mrad", out.back().second.first, 3) + buf;
  }
  for (const auto& [id, v] : out) {
    BoardCal& bc = cal.board(id);
    bc.alignment_mrad = v.first;
    bc.alignment_residual_mrad = v.second.first;
    bc.alignment_vectors = v.second.second;
  }
  cal.reference = o.reference;
  return rep;
}

// ---------------------------------------------------------------------------

Result<std::string> fitMagAlign(const Recording& r, const std::vector<Pose>& poses,
                                const FitOptions& o, Calibration& cal) {
  if (auto st = checkMounting(r, o); !st) return st.error();
  int master = -1;
  if (o.reference != "stim" && o.reference != "none") {
    master = boardIndex(r, o.reference);
    if (master < 0)
      return Error{"mag: reference '" + o.reference + "' is neither stim, none nor a board (b1..b" +
                   std::to_string(r.n_boards) + ")"};
  } else if (!r.has_ahrs_mag) {
    return Error{"mag: the recording has no AHRS field (use --reference bN for a master "
                 "board's magnetometer)"};
  }
  // Reference field per pose, body axes.
  std::vector<Eigen::Vector3d> ref;
  std::vector<size_t> used;
  for (size_t k = 0; k < poses.size(); ++k) {
    const Vec3& v = master >= 0 ? poses[k].mag[size_t(master)] : poses[k].ahrs_mag;
    if (!finite3(v)) continue;
    ref.push_back(master >= 0 ? Eigen::Vector3d(o.mounting.boards[size_t(master)].R_bm * ev(v))
                              : ev(v));
    used.push_back(k);
  }
  char buf[400];
  // The affine fit needs the field to point in 3 directions (not coplanar).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : ref) mean += v;
  if (!ref.empty()) mean /= double(ref.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& v : ref) C += (v - mean) * (v - mean).transpose();
  if (!ref.empty()) C /= double(ref.size());
  const double spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvalues()[0];
  const double f2 = mean.squaredNorm() + C.trace();
  if (ref.size() < 6 || !(spread > 0.01 * f2)) {
    std::snprintf(buf, sizeof buf,
                  "mag: %zu static poses with a field, need at least 6 with the field pointing "
                  "in three directions (smallest spread %.3g of %.3g uT^2): tilt the cube about "
                  "two axes (rimu simulate --profile tumble)",
                  ref.size(), std::max(0.0, spread), f2);
    return Error{buf};
  }
  std::string rep;
  std::snprintf(buf, sizeof buf, "mag: %zu poses, reference %s\n", ref.size(),
                master >= 0 ? o.reference.c_str() : "AHRS field");
  rep += buf;
  std::vector<std::pair<Vec3, double>> out(size_t(r.n_boards));
  for (int b = 0; b < r.n_boards; ++b) {
    const std::string& id = r.ids[size_t(b)];
    if (b == master) {
      rep += "  " + id + " is the reference: magnetometer alignment 0\n";
      continue;
    }
    // Least squares [M h] from m_k = M r_k + h.
    Eigen::MatrixXd X(Eigen::Index(ref.size()), 4), Y(Eigen::Index(ref.size()), 3);
    for (size_t k = 0; k < ref.size(); ++k) {
      X.row(Eigen::Index(k)) << ref[k].transpose(), 1.0;
      const Eigen::Vector3d m = ev(poses[used[k]].mag[size_t(b)]);
      if (!m.allFinite()) return Error{"mag: " + id + " has no magnetometer data in a pose"};
      Y.row(Eigen::Index(k)) = m.transpose();
    }
    const Eigen::MatrixXd B = (X.transpose() * X).ldlt().solve(X.transpose() * Y);  // 4 x 3
    const Eigen::Matrix3d M = B.topRows(3).transpose();
    const Eigen::Vector3d h = B.row(3).transpose();
    const Eigen::Matrix3d& Rbm = o.mounting.boards[size_t(b)].R_bm;
    // R_bm M = (R_bm S R_bm^T) Exp(m)^T: its nearest proper rotation is Exp(m)^T.
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(Rbm * M, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixU().determinant() * svd.matrixV().determinant()) < 0 ? -1 : 1;
    const Eigen::Matrix3d Et = svd.matrixU() * D * svd.matrixV().transpose();
    const Eigen::Vector3d mis = logRotation(Et.transpose());
    double ss = 0;
    for (size_t k = 0; k < ref.size(); ++k) {
      const Eigen::Vector3d a = ev(poses[used[k]].mag[size_t(b)]) - h, c = M * ref[k];
      const double ang = std::atan2(a.cross(c).norm(), a.dot(c));
      ss += ang * ang;
    }
    const double res = std::sqrt(ss / double(ref.size())) * 1e3;
    out[size_t(b)] = {Vec3{mis[0] * 1e3, mis[1] * 1e3, mis[2] * 1e3}, res};
    std::snprintf(buf, sizeof buf, " residual rms %.4f mrad; offset [%.2f %.2f %.2f] uT\n", res,
                  h[0], h[1], h[2]);
    rep += "  " + id + fmtv("mag_alignment_mrad", out[size_t(b)].first, 3) + buf;
  }
  for (int b = 0; b < r.n_boards; ++b) {
    BoardCal& bc = cal.board(r.ids[size_t(b)]);
    bc.mag_alignment_mrad = out[size_t(b)].first;
    bc.mag_alignment_residual_mrad = out[size_t(b)].second;
    bc.mag_alignment_poses = int(ref.size());
  }
  return rep;
}

// ---------------------------------------------------------------------------

Result<std::string> fitLatency(const Recording& r, const FitOptions& o, Calibration& cal) {
  if (auto st = checkMounting(r, o); !st) return st.error();
  auto ref = reference(r, o, "latency");
  if (!ref) return ref.error();
  if (!ref->stim && ref->master < 0)
    return Error{"latency: needs a reference: --reference stim or --reference bN"};
  const std::vector<Eigen::Vector3d> wref = refRates(r, o, *ref, cal);
  const double rate = r.rate_hz > 0 ? r.rate_hz : 125.0;
  const double dt = 1.0 / rate;
  const size_t n = r.frames();
  const int K = std::max(1, int(std::lround(o.max_latency_s * rate)));
  // Reference derivative (central difference) and motion mask.
  std::vector<Eigen::Vector3d> dref(n, Eigen::Vector3d::Constant(kNaN));
  double sumD2 = 0;
  size_t moving = 0;
  for (size_t i = 1; i + 1 < n; ++i) {
    if (!wref[i - 1].allFinite() || !wref[i + 1].allFinite()) continue;
    dref[i] = (wref[i + 1] - wref[i - 1]) / (2 * dt);
    if (wref[i].norm() > o.motion_min_dps * kDeg) ++moving;
    sumD2 += dref[i].squaredNorm();
  }
  // Enough change of rate: sqrt(sum |dw|^2 dt) of at least 1 rad/s/sqrt(s)
  // gives a latency sigma of (noise / that) ~ 0.1 ms for MEMS noise.
  const double excitation = std::sqrt(sumD2 * dt);
  if (moving < size_t(2 * rate) || excitation < 1.0) {
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "latency: not enough motion (%.1f s above %.0f deg/s, rate-change excitation "
                  "%.2f rad/s/sqrt(s), need 2 s and 1.0): record rotations that start and stop "
                  "(rimu simulate --profile turntable or tumble)",
                  double(moving) * dt, o.motion_min_dps, excitation);
    return Error{buf};
  }
  std::string rep;
  char buf[300];
  std::snprintf(buf, sizeof buf, "latency: reference %s, %.1f s of motion", o.reference.c_str(),
                double(moving) * dt);
  rep += buf;
  rep += "\n";
  // The STIM300's own latency against the device clock, from its datagrams.
  std::optional<ReferenceTiming> stimT;
  if (r.stim_timing.size() >= 3) {
    auto tm = attitude::stimTiming(r.stim_timing);
    if (tm) {
      ReferenceTiming t;
      t.latency_ms = tm->latency_mean_s * 1e3;
      t.latency_std_ms = tm->latency_std_s * 1e3;
      t.latency_min_ms = tm->latency_min_s * 1e3;
      t.latency_max_ms = tm->latency_max_s * 1e3;
      t.drift_ppm = tm->drift_ppm;
      t.jitter_rms_ms = tm->jitter_rms_s * 1e3;
      t.datagrams = int(std::min<size_t>(tm->n, 2000000000));
      t.gaps = int(std::min<uint64_t>(tm->gaps, 2000000000));
      stimT = t;
      std::snprintf(buf, sizeof buf,
                    "  stim300 (reference) latency_ms %.3f (datagram latency field, std %.3f, "
                    "%.3f..%.3f) against the device clock; counter drift %.2f ppm, time-stamp "
                    "jitter rms %.3f ms, %d datagrams, %d counter gaps%s\n",
                    t.latency_ms, t.latency_std_ms, t.latency_min_ms, t.latency_max_ms,
                    t.drift_ppm, t.jitter_rms_ms, t.datagrams, t.gaps,
                    ref->stim ? "; board latencies below are relative to its samples (add it "
                                "for the device clock)"
                              : "");
      rep += buf;
    } else {
      rep += "  stim300 timing not measured: " + tm.error().message + "\n";
    }
  }
  std::vector<std::pair<double, double>> out(size_t(r.n_boards), {0.0, 0.0});
  for (int b = 0; b < r.n_boards; ++b) {
    const std::string& id = r.ids[size_t(b)];
    if (b == ref->master) {
      rep += "  " + id + " is the reference: latency 0\n";
      continue;
    }
    const Eigen::Matrix3d R = aligned(o, cal, r, b);
    const Corr c = sensorCorrection(cal.find(id));
    std::vector<Eigen::Vector3d> wb(n, Eigen::Vector3d::Constant(kNaN));
    for (size_t i = 0; i < n; ++i)
      if (finite3(r.gyr[size_t(b)][i])) wb[i] = R * corrGyr(c, r.gyr[size_t(b)][i]);
    // Coarse: integer lag maximising sum w_b(i + lag) . w_ref(i).
    int best = 0;
    double bestC = -1e300;
    for (int lag = -K; lag <= K; ++lag) {
      double s = 0;
      for (size_t i = size_t(std::max(0, -lag)); i < n && int(i) + lag < int(n); ++i) {
        const Eigen::Vector3d& x = wref[i];
        const Eigen::Vector3d& y = wb[size_t(int(i) + lag)];
        if (x.allFinite() && y.allFinite()) s += x.dot(y);
      }
      if (s > bestC) {
        bestC = s;
        best = lag;
      }
    }
    // Fine: w_b(i + lag) - w_ref(i) ~ delta dw_ref(i), delta = lag dt - latency.
    double num = 0, den = 0, ee = 0;
    size_t m = 0;
    for (size_t i = 1; i + 1 < n; ++i) {
      const int j = int(i) + best;
      if (j < 0 || j >= int(n) || !dref[i].allFinite() || !wb[size_t(j)].allFinite() ||
          !wref[i].allFinite())
        continue;
      const Eigen::Vector3d e = wb[size_t(j)] - wref[i];
      num += e.dot(dref[i]);
      den += dref[i].squaredNorm();
      ee += e.squaredNorm();
      ++m;
    }
    const double delta = den > 0 ? num / den : 0;
    const double lat = best * dt - delta;
    const double s2 = m > 1 ? std::max(0.0, ee - delta * num) / double(3 * m - 1) : 0;
    const double sigma = den > 0 ? std::sqrt(s2 / den) : 0;
    out[size_t(b)] = {lat * 1e3, sigma * 1e3};
    std::snprintf(buf, sizeof buf,
                  "  %s latency_ms %.3f +- %.3f (integer lag %d frames, correlation peak)\n",
                  id.c_str(), lat * 1e3, sigma * 1e3, best);
    rep += buf;
  }
  for (int b = 0; b < r.n_boards; ++b) {
    BoardCal& bc = cal.board(r.ids[size_t(b)]);
    bc.latency_ms = out[size_t(b)].first;
    bc.latency_sigma_ms = out[size_t(b)].second;
  }
  if (stimT) cal.stim300 = stimT;
  return rep;
}

// ---------------------------------------------------------------------------

Result<std::string> fitThermal(const Recording& r, const std::vector<Pose>& poses,
                               const FitOptions& o, Calibration& cal) {
  if (poses.empty())
    return Error{
        "thermal: no static pose found (the thermal fit uses the rest frames of a "
        "warm-up from power-on or of a temperature sweep)"};
  const int order = o.thermal_order;
  if (order < 1 || order > 3) return Error{"thermal: order must be 1, 2 or 3"};
  const double rate = r.rate_hz > 0 ? r.rate_hz : 125.0;
  const size_t bin = std::max<size_t>(1, size_t(std::lround(rate)));  // 1 s bins
  std::string rep;
  char buf[400];
  std::vector<ThermalCal> out(size_t(r.n_boards));
  for (int b = 0; b < r.n_boards; ++b) {
    const std::string& id = r.ids[size_t(b)];
    // 1 s means of temperature, acc, gyr inside each pose.
    struct Bin {
      int pose;
      double T;
      Eigen::Vector3d a, g;
    };
    std::vector<Bin> bins;
    for (size_t p = 0; p < poses.size(); ++p)
      for (size_t s = poses[p].first; s + bin <= poses[p].last; s += bin) {
        Bin x{int(p), 0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
        size_t nt = 0;
        for (size_t i = s; i < s + bin; ++i) {
          x.a += ev(r.acc[size_t(b)][i]);
          x.g += ev(r.gyr[size_t(b)][i]);
          if (std::isfinite(r.temp[size_t(b)][i])) {
            x.T += r.temp[size_t(b)][i];
            ++nt;
          }
        }
        if (nt == 0) continue;
        x.T /= double(nt);
        x.a /= double(bin);
        x.g /= double(bin);
        bins.push_back(x);
      }
    if (bins.size() < size_t(3 * (order + 1)))
      return Error{"thermal: " + id + ": " + std::to_string(bins.size()) +
                   " one-second rest bins with a temperature, need at least " +
                   std::to_string(3 * (order + 1)) + " (is the temperature channel recorded?)"};
    double tmin = 1e9, tmax = -1e9, tsum = 0;
    for (const auto& x : bins) {
      tmin = std::min(tmin, x.T);
      tmax = std::max(tmax, x.T);
      tsum += x.T;
    }
    if (tmax - tmin < o.min_thermal_span_degC) {
      std::snprintf(buf, sizeof buf,
                    "thermal: %s: the board temperature spans only %.2f degC (%.2f..%.2f) at "
                    "rest, need at least %.1f degC: record the warm-up from power-on or a "
                    "temperature sweep",
                    id.c_str(), tmax - tmin, tmin, tmax, o.min_thermal_span_degC);
      return Error{buf};
    }
    ThermalCal& t = out[size_t(b)];
    t.ref_degC = tsum / double(bins.size());
    t.order = order;
    t.span_degC = tmax - tmin;
    // Columns: one offset per pose, then (T - ref)^1..order.
    const int np = int(poses.size());
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(Eigen::Index(bins.size()), np + order);
    for (size_t i = 0; i < bins.size(); ++i) {
      X(Eigen::Index(i), bins[i].pose) = 1;
      double p = 1;
      for (int k = 0; k < order; ++k) {
        p *= bins[i].T - t.ref_degC;
        X(Eigen::Index(i), np + k) = p;
      }
    }
    // Poses without bins leave zero columns: drop them by a tiny ridge.
    Eigen::MatrixXd XtX = X.transpose() * X;
    for (int k = 0; k < np; ++k)
      if (XtX(k, k) == 0) XtX(k, k) = 1;
    const auto ldlt = XtX.ldlt();
    // (X^T X)^-1 of the linear coefficient, for its sigma.
    const Eigen::VectorXd e1 = ldlt.solve(Eigen::VectorXd::Unit(np + order, np));
    const double nb = double(bins.size());
    for (int s = 0; s < 2; ++s)
      for (int k = 0; k < 3; ++k) {
        Eigen::VectorXd y(Eigen::Index(bins.size()));
        for (size_t i = 0; i < bins.size(); ++i)
          y[Eigen::Index(i)] = s == 0 ? bins[i].a[k] / (1e-3 * kG0) : bins[i].g[k] / kDeg;
        const Eigen::VectorXd c = ldlt.solve(X.transpose() * y);
        const Eigen::VectorXd e = y - X * c;
        const double rms = std::sqrt(e.squaredNorm() / nb);
        // sigma^2 (X^T X)^-1 with the residuals' lag-1 autocorrelation rho
        // (flicker and random walk make neighbouring bins alike): the
        // variance grows by (1 + rho) / (1 - rho), the AR(1) effective
        // sample size (Bretherton et al., J. Climate 12, 1999, eq. 31).
        double c0 = 0, c1 = 0;
        for (Eigen::Index i = 0; i < e.size(); ++i) {
          c0 += e[i] * e[i];
          if (i > 0) c1 += e[i] * e[i - 1];
        }
        const double rho = c0 > 0 ? std::clamp(c1 / c0, 0.0, 0.99) : 0;
        const double s2 = e.squaredNorm() / std::max(1.0, nb - double(np + order));
        const double sig = std::sqrt(s2 * e1[np] * (1 + rho) / (1 - rho));
        (s == 0 ? t.acc_sigma_mg : t.gyr_sigma_dps)[size_t(k)] = sig;
        auto& dst = s == 0 ? t.acc_mg[size_t(k)] : t.gyr_dps[size_t(k)];
        dst.clear();
        for (int q = 0; q < order; ++q) dst.push_back(c[np + q]);
        (s == 0 ? t.acc_residual_mg : t.gyr_residual_dps)[size_t(k)] = rms;
      }
    if (b == 0) {
      std::snprintf(buf, sizeof buf, "thermal: order %d, %zu one-second rest bins per board\n",
                    order, bins.size());
      rep += buf;
    }
    Vec3 a1{t.acc_mg[0][0], t.acc_mg[1][0], t.acc_mg[2][0]};
    Vec3 g1{t.gyr_dps[0][0], t.gyr_dps[1][0], t.gyr_dps[2][0]};
    std::snprintf(buf, sizeof buf, " over %.2f..%.2f degC (ref %.2f)", tmin, tmax, t.ref_degC);
    rep += "  " + id + fmtv("acc_mg/degC", a1, 4) + fmtv("+-", t.acc_sigma_mg, 4) +
           fmtv("gyr_dps/degC", g1, 5) + fmtv("+-", t.gyr_sigma_dps, 5) + buf +
           " residual" + fmtv("acc_mg", t.acc_residual_mg, 4) +
           fmtv("gyr_dps", t.gyr_residual_dps, 5) + "\n";
  }
  for (int b = 0; b < r.n_boards; ++b) cal.board(r.ids[size_t(b)]).thermal = out[size_t(b)];
  return rep;
}

}  // namespace rimu::calib
