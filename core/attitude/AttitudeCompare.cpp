// SPDX-License-Identifier: GPL-3.0-or-later
#include "attitude/AttitudeCompare.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "common/Statistics.h"

namespace rimu::attitude {

namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kRad2Deg = 180 / std::numbers::pi;

// The interval [ts[k], ts[k1]] holding x and the fraction f of the way; k is
// kept between calls (x usually increases). False outside the series.
bool bracket(const std::vector<double>& ts, double x, size_t& k, size_t& k1, double& f) {
  if (ts.size() < 2 || !(x >= ts.front()) || !(x <= ts.back())) return false;
  while (k + 1 < ts.size() && ts[k + 1] < x) ++k;
  if (k > 0 && ts[k] > x) k = size_t(std::upper_bound(ts.begin(), ts.end(), x) - ts.begin()) - 1;
  k1 = std::min(k + 1, ts.size() - 1);
  const double dt = ts[k1] - ts[k];
  f = dt > 0 ? (x - ts[k]) / dt : 0;
  return true;
}
}  // namespace

DiffStats diffStats(const std::vector<double>& d) {
  DiffStats s;
  double sum = 0, sum2 = 0;
  for (double v : d) {
    if (!std::isfinite(v)) continue;
    ++s.n;
    sum += v;
    sum2 += v * v;
    s.max_abs = std::max(s.max_abs, std::abs(v));
  }
  if (s.n == 0) {
    s.rmse = s.mean = s.std = kNan;
    return s;
  }
  const double n = double(s.n);
  s.mean = sum / n;
  s.rmse = std::sqrt(sum2 / n);
  // Population STD about the mean (RMSE^2 = mean^2 + STD^2, as the paper's tables).
  double acc = 0;
  for (double v : d)
    if (std::isfinite(v)) acc += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(acc / n);
  return s;
}

double wrap180(double deg) {
  double a = std::fmod(deg + 180.0, 360.0);
  if (a <= 0) a += 360.0;
  return a - 180.0;
}

std::vector<double> unwrapDeg(const std::vector<double>& deg) {
  std::vector<double> out(deg.size(), kNan);
  double prev = kNan, off = 0;
  for (size_t i = 0; i < deg.size(); ++i) {
    if (!std::isfinite(deg[i])) continue;
    if (std::isfinite(prev)) off += wrap180(deg[i] - prev) - (deg[i] - prev);
    out[i] = deg[i] + off;
    prev = deg[i];
  }
  return out;
}

double linearTrend(const std::vector<double>& t, const std::vector<double>& v) {
  double st = 0, sv = 0, n = 0;
  for (size_t i = 0; i < t.size() && i < v.size(); ++i)
    if (std::isfinite(t[i]) && std::isfinite(v[i])) {
      st += t[i];
      sv += v[i];
      ++n;
    }
  if (n < 2) return kNan;
  const double mt = st / n, mv = sv / n;
  double num = 0, den = 0;
  for (size_t i = 0; i < t.size() && i < v.size(); ++i)
    if (std::isfinite(t[i]) && std::isfinite(v[i])) {
      num += (t[i] - mt) * (v[i] - mv);
      den += (t[i] - mt) * (t[i] - mt);
    }
  return den > 0 ? num / den : kNan;
}

std::vector<WindowStats> windowStats(const std::vector<double>& t, const std::vector<double>& a,
                                     const std::vector<double>& b, const std::vector<double>& d,
                                     double window_s) {
  std::vector<WindowStats> out;
  if (!(window_s > 0) || t.empty()) return out;
  size_t i = 0;
  while (i < t.size()) {
    const double t0 = t[i];
    std::vector<double> wa, wb, wd;
    size_t j = i;
    while (j < t.size() && t[j] < t0 + window_s) {
      wa.push_back(a[j]);
      wb.push_back(b[j]);
      wd.push_back(d[j]);
      ++j;
    }
    const double len = (j < t.size() ? t0 + window_s : t.back()) - t0;
    if (j < t.size() || len >= 0.5 * window_s) {
      WindowStats w;
      w.t0_s = t0;
      w.t1_s = t0 + window_s;
      w.a = diffStats(wa);
      w.b = diffStats(wb);
      w.d = diffStats(wd);
      out.push_back(w);
    }
    i = j;
  }
  return out;
}

std::vector<double> interpolate(const std::vector<double>& ts, const std::vector<double>& vs,
                                const std::vector<double>& t) {
  std::vector<double> out(t.size(), kNan);
  size_t k = 0, k1 = 0;
  double f = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (!bracket(ts, t[i], k, k1, f)) continue;
    out[i] = vs[k] + f * (vs[k1] - vs[k]);
  }
  return out;
}

std::vector<Eigen::Quaterniond> interpolateQuat(const std::vector<double>& ts,
                                                const std::vector<Eigen::Quaterniond>& qs,
                                                const std::vector<double>& t) {
  const Eigen::Quaterniond nanq(kNan, kNan, kNan, kNan);
  std::vector<Eigen::Quaterniond> out(t.size(), nanq);
  size_t k = 0, k1 = 0;
  double f = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (!bracket(ts, t[i], k, k1, f)) continue;
    Eigen::Vector4d a = qs[k].coeffs(), b = qs[k1].coeffs();
    if (a.dot(b) < 0) b = -b;
    const Eigen::Vector4d c = (1 - f) * a + f * b;
    Eigen::Quaterniond q;
    q.coeffs() = c;
    out[i] = c.allFinite() && c.norm() > 0 ? q.normalized() : nanq;
  }
  return out;
}

ErrorAngles errorAngles(const Eigen::Quaterniond& qa, const Eigen::Quaterniond& qb) {
  ErrorAngles e;
  Eigen::Quaterniond q = qa.normalized() * qb.normalized().conjugate();
  q.normalize();
  const double w = std::abs(q.w());
  e.total_deg = 2 * std::acos(std::clamp(w, 0.0, 1.0)) * kRad2Deg;
  e.heading_deg = q.w() == 0 ? 180.0 : 2 * std::atan(std::abs(q.z() / q.w())) * kRad2Deg;
  e.inclination_deg =
      2 * std::acos(std::clamp(std::sqrt(q.w() * q.w() + q.z() * q.z()), 0.0, 1.0)) * kRad2Deg;
  const double sgn = q.w() < 0 ? -1 : 1;
  e.heading_signed_deg = wrap180(2 * std::atan2(sgn * q.z(), sgn * q.w()) * kRad2Deg);
  return e;
}

Result<double> estimateTimeOffset(const std::vector<double>& ta, const std::vector<double>& a,
                                  const std::vector<double>& tb, const std::vector<double>& b,
                                  double max_lag_s, double dt_s) {
  if (ta.size() < 4 || tb.size() < 4) return Error{"time offset: too few samples"};
  if (!(dt_s > 0)) {
    dt_s = medianPositiveStep(ta);
    if (std::isnan(dt_s)) return Error{"time offset: A's time does not increase"};
  }
  const double t0 = std::max(ta.front(), tb.front()), t1 = std::min(ta.back(), tb.back());
  if (!(t1 - t0 > 4 * dt_s)) return Error{"time offset: the two recordings do not overlap"};
  const size_t n = std::min<size_t>(size_t((t1 - t0) / dt_s) + 1, 4000000);
  std::vector<double> g(n);
  for (size_t i = 0; i < n; ++i) g[i] = t0 + double(i) * dt_s;
  auto prep = [](std::vector<double> v) {
    double s = 0, c = 0;
    for (double x : v)
      if (std::isfinite(x)) s += x, ++c;
    const double m = c > 0 ? s / c : 0;
    for (double& x : v) x = std::isfinite(x) ? x - m : 0;
    return v;
  };
  const std::vector<double> A = prep(interpolate(ta, a, g)), B = prep(interpolate(tb, b, g));
  const long L = std::max(1L, long(max_lag_s / dt_s));
  std::vector<double> cc(size_t(2 * L + 1), 0);
  double best = -1e300;
  long bestK = 0;
  for (long k = -L; k <= L; ++k) {
    // b shifted by k samples: compare A[i] with B[i + k].
    // Pearson correlation over the overlap, so that the overlap's length
    // (which shrinks with |k|) does not bias the peak towards k = 0.
    double sab = 0, saa = 0, sbb = 0;
    for (long i = std::max(0L, -k); i < long(n) && i + k < long(n); ++i) {
      const double x = A[size_t(i)], y = B[size_t(i + k)];
      sab += x * y;
      saa += x * x;
      sbb += y * y;
    }
    const double s = saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0;
    cc[size_t(k + L)] = s;
    if (s > best) best = s, bestK = k;
  }
  if (!(best > 0)) return Error{"time offset: the signals do not correlate (flat or unrelated)"};
  double frac = 0;
  if (bestK > -L && bestK < L) {
    const double y0 = cc[size_t(bestK + L - 1)], y1 = cc[size_t(bestK + L)],
                 y2 = cc[size_t(bestK + L + 1)];
    const double den = y0 - 2 * y1 + y2;
    if (den < 0) frac = 0.5 * (y0 - y2) / den;
  }
  // B[i + k] matches A[i]: B's event at t + k dt is A's at t, so B's times
  // must be reduced by k dt.
  return -(double(bestK) + frac) * dt_s;
}

double circularMeanDeg(const std::vector<double>& deg) {
  double s = 0, c = 0;
  for (double d : deg)
    if (std::isfinite(d)) {
      s += std::sin(d / kRad2Deg);
      c += std::cos(d / kRad2Deg);
    }
  if (s == 0 && c == 0) return kNan;
  return std::atan2(s, c) * kRad2Deg;
}

std::vector<double> rateMagnitude(const std::vector<double>& t,
                                  const std::vector<Eigen::Quaterniond>& q) {
  std::vector<double> out(t.size(), kNan);
  for (size_t i = 1; i + 1 < t.size() && i + 1 < q.size(); ++i) {
    const double dt = t[i + 1] - t[i - 1];
    if (!(dt > 0) || !q[i - 1].coeffs().allFinite() || !q[i + 1].coeffs().allFinite()) continue;
    Eigen::Quaterniond d = q[i - 1].conjugate() * q[i + 1];
    const double ang = 2 * std::acos(std::clamp(std::abs(d.w()), 0.0, 1.0));
    out[i] = ang / dt * kRad2Deg;
  }
  return out;
}

Result<std::vector<Eigen::Quaterniond>> quaternionsOf(const ColumnTable& t) {
  const char* names[4] = {"qw", "qx", "qy", "qz"};
  const std::vector<double>* c[4];
  for (int i = 0; i < 4; ++i) {
    c[i] = t.column(names[i]);
    if (!c[i]) return Error{std::string("no column ") + names[i]};
  }
  std::vector<Eigen::Quaterniond> q(t.rows());
  for (size_t r = 0; r < t.rows(); ++r) {
    q[r] = Eigen::Quaterniond((*c[0])[r], (*c[1])[r], (*c[2])[r], (*c[3])[r]);
    if (q[r].coeffs().allFinite() && q[r].norm() > 0) q[r].normalize();
  }
  return q;
}

}  // namespace rimu::attitude
