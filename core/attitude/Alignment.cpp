// SPDX-License-Identifier: GPL-3.0-or-later
#include "attitude/Alignment.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "protocol/Stim300.h"

namespace rimu::attitude {

namespace {
constexpr double kRad2Deg = 180 / std::numbers::pi;

double angleOf(const Eigen::Quaterniond& q) {
  return 2 * std::atan2(q.vec().norm(), std::abs(q.w()));
}
}  // namespace

Result<MountingEstimate> estimateMounting(const std::vector<Eigen::Quaterniond>& q_a,
                                          const std::vector<Eigen::Quaterniond>& q_b) {
  if (q_a.size() != q_b.size())
    return Error{"mounting: the two quaternion series differ in length (" +
                 std::to_string(q_a.size()) + " and " + std::to_string(q_b.size()) + ")"};
  // Markley et al. 2007 eq. 12-13: argmax_q q^T M q over unit q, M = sum q_i q_i^T.
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  MountingEstimate e;
  for (size_t i = 0; i < q_a.size(); ++i) {
    if (!q_a[i].coeffs().allFinite() || !q_b[i].coeffs().allFinite()) continue;
    const Eigen::Quaterniond d = q_b[i].normalized().conjugate() * q_a[i].normalized();
    const Eigen::Vector4d v(d.w(), d.x(), d.y(), d.z());
    M.noalias() += v * v.transpose();
    ++e.n;
  }
  if (e.n == 0) return Error{"mounting: no pair of finite quaternions to average"};
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(M);
  const Eigen::Vector4d v = es.eigenvectors().col(3);  // eigenvalues ascending
  e.q_m = Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized();
  if (e.q_m.w() < 0) e.q_m.coeffs() = -e.q_m.coeffs();
  e.angle_deg = angleOf(e.q_m) * kRad2Deg;
  const double s = e.q_m.vec().norm();
  if (s > 1e-15) e.rotvec_deg = e.q_m.vec() / s * e.angle_deg;
  double sum2 = 0;
  for (size_t i = 0; i < q_a.size(); ++i) {
    if (!q_a[i].coeffs().allFinite() || !q_b[i].coeffs().allFinite()) continue;
    const double a =
        angleOf((q_b[i].normalized() * e.q_m).conjugate() * q_a[i].normalized()) * kRad2Deg;
    sum2 += a * a;
  }
  e.residual_rms_deg = std::sqrt(sum2 / double(e.n));
  return e;
}

Result<JointAlignment> estimateMountingAndHeading(const std::vector<Eigen::Quaterniond>& q_a,
                                                  const std::vector<Eigen::Quaterniond>& q_b,
                                                  double min_spread_deg) {
  if (q_a.size() != q_b.size())
    return Error{"mounting and heading: the two quaternion series differ in length (" +
                 std::to_string(q_a.size()) + " and " + std::to_string(q_b.size()) + ")"};
  // v_i(psi) = c a_i + s b_i, (c, s) = (cos psi/2, sin psi/2), with
  // a_i = q_B^-1 q_A and b_i = -q_B^-1 e_z q_A (q_h^-1 = c - s e_z):
  // M(psi) = sum v v^T = c^2 Maa + c s (Mab + Mab^T) + s^2 Mbb.
  using M4 = Eigen::Matrix4d;
  using V4 = Eigen::Vector4d;
  M4 Maa = M4::Zero(), Mab = M4::Zero(), Mbb = M4::Zero();
  Eigen::Matrix3d U = Eigen::Matrix3d::Zero();
  const Eigen::Quaterniond ez(0, 0, 0, 1);
  JointAlignment e;
  auto vec4 = [](const Eigen::Quaterniond& q) { return V4(q.w(), q.x(), q.y(), q.z()); };
  for (size_t i = 0; i < q_a.size(); ++i) {
    if (!q_a[i].coeffs().allFinite() || !q_b[i].coeffs().allFinite()) continue;
    const Eigen::Quaterniond qa = q_a[i].normalized(), qbc = q_b[i].normalized().conjugate();
    const V4 a = vec4(qbc * qa), b = -vec4(qbc * ez * qa);
    Maa.noalias() += a * a.transpose();
    Mab.noalias() += a * b.transpose();
    Mbb.noalias() += b * b.transpose();
    const Eigen::Vector3d u = qbc * Eigen::Vector3d::UnitZ();  // the vertical in B's body axes
    U.noalias() += u * u.transpose();
    ++e.n;
  }
  if (e.n == 0) return Error{"mounting and heading: no pair of finite quaternions"};
  const M4 Mx = Mab + Mab.transpose();
  auto M = [&](double psi) {
    const double c = std::cos(psi / 2), s = std::sin(psi / 2);
    return M4(c * c * Maa + c * s * Mx + s * s * Mbb);
  };
  auto top = [](const M4& m) {
    Eigen::SelfAdjointEigenSolver<M4> es(m);
    return std::make_pair(es.eigenvalues()[3], V4(es.eigenvectors().col(3)));
  };
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eu(U / double(e.n));
  e.vertical_spread_deg =
      std::acos(std::clamp(std::sqrt(std::max(eu.eigenvalues()[2], 0.0)), 0.0, 1.0)) * kRad2Deg;
  e.separable = e.vertical_spread_deg >= min_spread_deg;
  double psi = 0;
  if (e.separable) {
    // The profile J*(psi) = top eigenvalue of M(psi): a 1-degree grid, then
    // golden-section search on the best cell's neighbourhood.
    const double step = std::numbers::pi / 180;
    double best = -1;
    for (int k = -179; k <= 180; ++k) {
      const double l = top(M(k * step)).first;
      if (l > best) best = l, psi = k * step;
    }
    const double g = (std::sqrt(5.0) - 1) / 2;
    double lo = psi - step, hi = psi + step;
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = top(M(x1)).first, f2 = top(M(x2)).first;
    for (int it = 0; it < 80 && hi - lo > 1e-13; ++it) {
      if (f1 < f2) {
        lo = x1, x1 = x2, f1 = f2;
        x2 = lo + g * (hi - lo), f2 = top(M(x2)).first;
      } else {
        hi = x2, x2 = x1, f2 = f1;
        x1 = hi - g * (hi - lo), f1 = top(M(x1)).first;
      }
    }
    psi = std::remainder(0.5 * (lo + hi), 2 * std::numbers::pi);
  }
  const V4 v = top(M(psi)).second;
  e.q_m = Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized();
  if (e.q_m.w() < 0) e.q_m.coeffs() = -e.q_m.coeffs();
  e.q_h = Eigen::Quaterniond(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()));
  e.heading_offset_deg = psi * kRad2Deg;
  e.angle_deg = angleOf(e.q_m) * kRad2Deg;
  const double sv = e.q_m.vec().norm();
  if (sv > 1e-15) e.rotvec_deg = e.q_m.vec() / sv * e.angle_deg;
  double sum2 = 0;
  for (size_t i = 0; i < q_a.size(); ++i) {
    if (!q_a[i].coeffs().allFinite() || !q_b[i].coeffs().allFinite()) continue;
    const double a =
        angleOf((e.q_h * q_b[i].normalized() * e.q_m).conjugate() * q_a[i].normalized()) * kRad2Deg;
    sum2 += a * a;
  }
  e.residual_rms_deg = std::sqrt(sum2 / double(e.n));
  return e;
}

Result<StimTiming> stimTiming(const std::vector<StimTimingSample>& s) {
  if (s.size() < 3)
    return Error{"STIM300 timing: " + std::to_string(s.size()) +
                 " datagrams, expected at least 3"};
  // The usual counter step: the most frequent modulo-256 step.
  std::vector<int> steps;
  steps.reserve(s.size() - 1);
  for (size_t i = 1; i < s.size(); ++i) {
    if (!(s[i].t_s > s[i - 1].t_s))
      return Error{"STIM300 timing: datagram " + std::to_string(i) +
                   ": time stamp does not increase (" + std::to_string(s[i - 1].t_s) + " s, then " +
                   std::to_string(s[i].t_s) + " s)"};
    steps.push_back((s[i].counter - s[i - 1].counter) & 0xFF);
  }
  std::vector<int> hist(256, 0);
  for (int d : steps) ++hist[size_t(d)];
  const int step = int(std::max_element(hist.begin(), hist.end()) - hist.begin());
  if (step == 0) return Error{"STIM300 timing: the sample counter does not move"};
  StimTiming r;
  r.n = s.size();
  r.counter_step = step;
  // Unwrap: a step of d counts modulo 256 is d + 256 k, k from the device time.
  std::vector<double> tc(s.size(), 0);  // counter time [s] from the first datagram
  double counts = 0;
  for (size_t i = 1; i < s.size(); ++i) {
    const int d = steps[i - 1];
    const double expect = (s[i].t_s - s[i - 1].t_s) * stim300::kCounterHz;
    const double k = std::max(0.0, std::round((expect - d) / 256.0));
    const double inc = d + 256.0 * k;
    if (inc != step) ++r.gaps;
    counts += inc;
    tc[i] = counts / stim300::kCounterHz;
  }
  // Least squares t_device = a + b t_counter (centred).
  double mx = 0, my = 0;
  for (size_t i = 0; i < s.size(); ++i) mx += tc[i], my += s[i].t_s - s[0].t_s;
  mx /= double(s.size());
  my /= double(s.size());
  double sxx = 0, sxy = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const double x = tc[i] - mx, y = s[i].t_s - s[0].t_s - my;
    sxx += x * x;
    sxy += x * y;
  }
  const double b = sxx > 0 ? sxy / sxx : 1;
  r.drift_ppm = (b - 1) * 1e6;
  double j2 = 0, lsum = 0;
  r.latency_min_s = s[0].latency_s;
  r.latency_max_s = s[0].latency_s;
  for (size_t i = 0; i < s.size(); ++i) {
    const double res = (s[i].t_s - s[0].t_s - my) - b * (tc[i] - mx);
    j2 += res * res;
    r.jitter_max_s = std::max(r.jitter_max_s, std::abs(res));
    lsum += s[i].latency_s;
    r.latency_min_s = std::min(r.latency_min_s, s[i].latency_s);
    r.latency_max_s = std::max(r.latency_max_s, s[i].latency_s);
  }
  r.jitter_rms_s = std::sqrt(j2 / double(s.size()));
  r.latency_mean_s = lsum / double(s.size());
  double l2 = 0;
  for (const auto& x : s) l2 += (x.latency_s - r.latency_mean_s) * (x.latency_s - r.latency_mean_s);
  r.latency_std_s = std::sqrt(l2 / double(s.size()));
  r.offset_s = -r.latency_mean_s;
  return r;
}

}  // namespace rimu::attitude
