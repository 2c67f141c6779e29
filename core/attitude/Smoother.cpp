// SPDX-License-Identifier: GPL-3.0-or-later
#include "attitude/Smoother.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace rimu::attitude {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Log of a unit quaternion as a rotation vector (the inverse of Exp, Sola eq. 105).
Vec3 logq(Eigen::Quaterniond q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double n = v.norm();
  if (n < 1e-12) return 2 * v;
  return 2 * std::atan2(n, q.w()) / n * v;
}

Eigen::Quaterniond expq(const Vec3& th) {
  const double a = th.norm();
  if (a < 1e-12)
    return Eigen::Quaterniond(1, 0.5 * th.x(), 0.5 * th.y(), 0.5 * th.z()).normalized();
  const double s = std::sin(0.5 * a) / a;
  return Eigen::Quaterniond(std::cos(0.5 * a), s * th.x(), s * th.y(), s * th.z());
}

}  // namespace

void RtsSmoother::record(double t_s, const Eskf& f) {
  Step s;
  s.t_s = t_s;
  s.valid = f.initialised();
  s.q = f.q_nb();
  s.b = f.gyroBias();
  s.P = f.covariance();
  const EskfStepTrace& tr = f.lastStep();
  s.propagated = s.valid && tr.propagated && !steps_.empty() && steps_.back().valid;
  if (s.propagated) {
    s.dt_s = tr.dt_s;
    s.dq = tr.dq;
    s.P_pred = tr.P_pred;
  } else {
    s.dq = Eigen::Quaterniond::Identity();
  }
  steps_.push_back(s);
  out_.clear();
}

void RtsSmoother::dropFront(size_t n) {
  n = std::min(n, steps_.size());
  steps_.erase(steps_.begin(), steps_.begin() + std::ptrdiff_t(n));
  out_.clear();
}

double RtsSmoother::angleSigma_rad(size_t i) const {
  if (!out_.empty()) return out_[i].sigma_rad;
  return std::sqrt(std::max(0.0, steps_[i].P.topLeftCorner<3, 3>().trace()));
}

void RtsSmoother::smooth() {
  out_.assign(steps_.size(), Out{});
  if (steps_.empty()) return;
  auto sigma = [](const Mat6& P) {
    return std::sqrt(std::max(0.0, P.topLeftCorner<3, 3>().trace()));
  };
  // The last sample's smoothed state is its filtered one.
  Mat6 Ps = steps_.back().P;
  out_.back() = {steps_.back().q, steps_.back().b, sigma(Ps)};
  for (size_t k = steps_.size() - 1; k-- > 0;) {
    const Step& cur = steps_[k];
    const Step& next = steps_[k + 1];
    const Out& nextS = out_[k + 1];  // already smoothed
    Out& o = out_[k];
    o = {cur.q, cur.b, sigma(cur.P)};
    if (!cur.valid) continue;
    if (!next.propagated || !next.valid) {
      // No prediction between them: the same state (or nothing to smooth with).
      if (next.valid) o = nextS;
      Ps = next.valid ? Ps : cur.P;
      continue;
    }
    // F = [[A, -I dt], [0, I]], A = R{dq}^T.
    Mat6 F = Mat6::Identity();
    F.topLeftCorner<3, 3>() = next.dq.conjugate().toRotationMatrix();
    F.topRightCorner<3, 3>() = -next.dt_s * Mat3::Identity();
    // C = P F^T P_pred^-1 = (P_pred^-1 F P)^T (P, P_pred symmetric).
    const Eigen::LDLT<Mat6> ldlt(next.P_pred);
    if (ldlt.info() != Eigen::Success) {
      Ps = cur.P;
      continue;
    }
    const Mat6 C = ldlt.solve(F * cur.P).transpose();
    // x_pred = (q_k (x) dq, b_k); d = x_s,k+1 (-) x_pred.
    const Eigen::Quaterniond qPred = (cur.q * next.dq).normalized();
    Eigen::Matrix<double, 6, 1> d;
    d.head<3>() = logq(qPred.conjugate() * nextS.q);
    d.tail<3>() = nextS.b - cur.b;
    const Eigen::Matrix<double, 6, 1> dx = C * d;
    const Mat6 PsK = cur.P + C * (Ps - next.P_pred) * C.transpose();
    Ps = 0.5 * (PsK + PsK.transpose());
    o.q = (cur.q * expq(dx.head<3>())).normalized();
    o.b = cur.b + dx.tail<3>();
    o.sigma_rad = sigma(Ps);
  }
}

}  // namespace rimu::attitude
