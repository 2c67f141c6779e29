// SPDX-License-Identifier: GPL-3.0-or-later
#include "allan/NoiseParams.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "allan/Confidence.h"

namespace rimu::allan {
namespace {

constexpr double kLn2 = 0.69314718055994530942;
constexpr double kPi = 3.14159265358979323846;
constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kSqrt3 = 1.73205080756887729353;

// Basis of the model sigma^2 = sum_j c_j f_j(tau), c = {Q^2, N^2, B^2, K^2, R^2}
// (IEEE Std 952-1997 annex C, allan-variance.md 5.1).
double basis(int j, double tau) {
  switch (j) {
    case 0:
      return 3.0 / (tau * tau);
    case 1:
      return 1.0 / tau;
    case 2:
      return 2.0 * kLn2 / kPi;
    case 3:
      return tau / 3.0;
    default:
      return tau * tau / 2.0;
  }
}
// The slope line of term j: sigma_line = C * g_j(tau); C is the term's value.
double lineShape(int j, double tau) {
  switch (j) {
    case 0:
      return kSqrt3 / tau;
    case 1:
      return 1.0 / std::sqrt(tau);
    case 2:
      return kFlickerFloor;
    case 3:
      return std::sqrt(tau / 3.0);
    default:
      return tau / kSqrt2;
  }
}
constexpr double kSlope[kTerms] = {-1.0, -0.5, 0.0, 0.5, 1.0};
const char* const kSlopeName[kTerms] = {"-1", "-1/2", "flat", "+1/2", "+1"};

struct Pt {
  double tau, s2, edf;
};

// z such that P(|Z| < z) = p for a standard normal Z (bisection on erf).
double twoSidedZ(double p) {
  double lo = 0, hi = 40;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (std::erf(mid / kSqrt2) < p)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

// White FM edf of the overlapping Allan variance, NIST SP 1065 table 5
// (N phase points, averaging factor m).
double whiteFmEdf(double N, double m) {
  const double e =
      (3.0 * (N - 1.0) / (2.0 * m) - 2.0 * (N - 2.0) / N) * 4.0 * m * m / (4.0 * m * m + 5.0);
  return std::max(1.0, e);
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

struct Fit {
  bool ok = false;
  unsigned mask = 0;
  std::array<double, kTerms> c{};
  Eigen::MatrixXd cov;  // over the free terms, in order
  double chi2 = 0;
};

// Weighted LS of the terms in `mask` (no constraint); weights 1/s.
Fit solveSubset(const std::vector<Pt>& pts, const std::vector<double>& s, unsigned mask) {
  Fit f;
  f.mask = mask;
  std::vector<int> cols;
  for (int j = 0; j < kTerms; ++j)
    if (mask & (1u << j)) cols.push_back(j);
  const int n = static_cast<int>(pts.size()), k = static_cast<int>(cols.size());
  if (n < k) return f;
  Eigen::MatrixXd A(n, k);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    for (int q = 0; q < k; ++q) A(i, q) = basis(cols[q], pts[i].tau) / s[i];
    b(i) = pts[i].s2 / s[i];
  }
  Eigen::VectorXd scale(k);
  for (int q = 0; q < k; ++q) {
    scale(q) = A.col(q).norm();
    if (!(scale(q) > 0) || !std::isfinite(scale(q))) return f;
    A.col(q) /= scale(q);
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < k) return f;
  const Eigen::VectorXd x = qr.solve(b);
  for (int q = 0; q < k; ++q) {
    const double c = x(q) / scale(q);
    if (!(c > 0) || !std::isfinite(c)) return f;  // infeasible for NNLS
    f.c[cols[q]] = c;
  }
  f.chi2 = (A * x - b).squaredNorm();
  const Eigen::MatrixXd M = A.transpose() * A;
  Eigen::MatrixXd inv = M.fullPivLu().inverse();
  for (int p = 0; p < k; ++p)
    for (int q = 0; q < k; ++q) inv(p, q) /= scale(p) * scale(q);
  f.cov = inv;
  f.ok = true;
  return f;
}

// NNLS over the five terms: the best feasible subset solution.
Fit nnls(const std::vector<Pt>& pts, const std::vector<double>& s,
         unsigned allowed = (1u << kTerms) - 1) {
  Fit best;
  for (unsigned mask = 1; mask < (1u << kTerms); ++mask) {
    if (mask & ~allowed) continue;
    Fit f = solveSubset(pts, s, mask);
    if (f.ok && (!best.ok || f.chi2 < best.chi2)) best = std::move(f);
  }
  return best;
}

double model(const std::array<double, kTerms>& c, double tau) {
  double v = 0;
  for (int j = 0; j < kTerms; ++j) v += c[j] * basis(j, tau);
  return v;
}

// Least-squares slope of log sigma vs log tau over points [a, b].
double localSlope(const DevResult& r, const std::vector<int>& idx, int a, int b) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const int n = b - a + 1;
  for (int i = a; i <= b; ++i) {
    const double x = std::log(r.points[idx[i]].tau_s), y = std::log(r.points[idx[i]].dev);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

const char* termName(Term t) {
  static const char* const names[kTerms] = {"Q", "N", "B", "K", "R"};
  return names[static_cast<int>(t)];
}

const TermUnit& termUnit(SensorKind kind, Term t) {
  return kind == SensorKind::Gyro ? kGyroUnits[static_cast<int>(t)]
                                  : kAccelUnits[static_cast<int>(t)];
}

double modelAllanVariance(const std::array<double, kTerms>& coeff, double tau_s) {
  std::array<double, kTerms> c;
  for (int j = 0; j < kTerms; ++j) c[j] = coeff[j] * coeff[j];
  return model(c, tau_s);
}

Result<double> NoiseParams::require(Term t) const {
  const FittedParam& p = (*this)[t];
  if (p.determined) return p.value;
  return Error{std::string(termName(t)) + " not determined: " + p.reason};
}

Result<NoiseParams> estimateNoiseParams(const DevResult& curve, SensorKind kind,
                                        const ParamOptions& opt) {
  if (curve.type != DevType::OADEV && curve.type != DevType::ADEV)
    return Error{
        "noise parameters need an Allan deviation (oadev or adev): the IEEE 952 model's "
        "coefficients do not apply to the modified or Hadamard deviation"};
  std::vector<int> idx;  // usable points, ascending tau
  for (size_t i = 0; i < curve.points.size(); ++i) {
    const DevPoint& p = curve.points[i];
    if (!(std::isfinite(p.tau_s) && p.tau_s > 0))
      return Error{"noise parameters: point " + std::to_string(i) +
                   " has a tau that is not a positive number"};
    if (std::isfinite(p.dev) && p.dev > 0) idx.push_back(static_cast<int>(i));
  }
  std::sort(idx.begin(), idx.end(),
            [&](int a, int b) { return curve.points[a].tau_s < curve.points[b].tau_s; });
  if (idx.size() < 3)
    return Error{"noise parameters need at least 3 points with a positive deviation, got " +
                 std::to_string(idx.size())};

  std::vector<Pt> pts;
  for (int i : idx) {
    const DevPoint& p = curve.points[i];
    // The white FM edf is the largest any FM noise type (alpha <= 0) gives;
    // rate data have no phase noise at the taus that matter, so a larger edf
    // (a point identified as white / flicker PM from a handful of clusters)
    // is capped there instead of dominating the fit.
    const double wfm =
        whiteFmEdf(static_cast<double>(curve.samples) + 1.0, static_cast<double>(p.m));
    double edf = p.edf;
    if (!(edf > 0) || !std::isfinite(edf) || edf > wfm) edf = wfm;
    pts.push_back({p.tau_s, p.dev * p.dev, edf});
  }
  const int n = static_cast<int>(pts.size());

  NoiseParams out;
  out.kind = kind;
  out.fit_points = n;

  // Iteratively reweighted NNLS: s_i = sigma_model^2 sqrt(2 / edf).
  std::vector<double> s(n);
  for (int i = 0; i < n; ++i) s[i] = pts[i].s2 * std::sqrt(2.0 / pts[i].edf);
  Fit fit;
  for (int iter = 0; iter < 50; ++iter) {
    Fit f = nnls(pts, s);
    if (!f.ok) break;
    bool converged = fit.ok && f.mask == fit.mask;
    for (int j = 0; converged && j < kTerms; ++j)
      converged = std::abs(f.c[j] - fit.c[j]) <= 1e-12 * std::max(f.c[j], 1e-300);
    fit = std::move(f);
    if (converged) break;
    for (int i = 0; i < n; ++i) s[i] = model(fit.c, pts[i].tau) * std::sqrt(2.0 / pts[i].edf);
  }
  if (!fit.ok) return Error{"noise parameters: the five-term fit failed (degenerate curve)"};

  int k = 0;
  for (int j = 0; j < kTerms; ++j) k += (fit.mask >> j) & 1u;
  const int dof = n - k;
  out.chi2_per_dof = dof > 0 ? fit.chi2 / dof : 0.0;
  const double inflate = dof > 0 ? std::max(1.0, std::sqrt(out.chi2_per_dof)) : 1.0;
  const double z =
      twoSidedZ(curve.confidence > 0 && curve.confidence < 1 ? curve.confidence : 0.683);
  const double tauLo = pts.front().tau, tauHi = pts.back().tau;
  const std::string range = "tau = " + fmt(tauLo) + " .. " + fmt(tauHi) + " s";

  std::array<double, kTerms> share{};
  for (int j = 0, q = 0; j < kTerms; ++j) {
    FittedParam& p = out.fit[j];
    const Term t = kAllTerms[j];
    const TermUnit& u = termUnit(kind, t);
    const std::string name = termName(t);
    if (!(fit.mask & (1u << j))) {
      p.reason = "the data do not support it (the non-negative fit sets " + name +
                 " to zero over " + range + ")";
      continue;
    }
    const double c = fit.c[j];
    const double var_c = fit.cov(q, q) * inflate * inflate;
    ++q;
    const double sc = std::sqrt(std::max(0.0, var_c));
    // Share of the variance, and significance: a nested-model test. Refit
    // without this term (the other terms free to take its place); the term
    // is needed when, at some point where it carries at least `dominance` of
    // the variance, the one-sided lower bound of the point (chi-squared with
    // its edf, SP1065 eq. 45) lies above that refit. The bound's level is
    // 95 % Bonferroni-corrected for the number of points, so that one
    // high-lying long-tau point out of twenty (which a 95 % bound lets through
    // once per curve) does not invent a random walk.
    Fit without = nnls(pts, s, ((1u << kTerms) - 1) & ~(1u << j));
    const double level = 1.0 - 0.05 / static_cast<double>(n);
    bool significant = false;
    double closest_tau = 0, closest = -std::numeric_limits<double>::infinity();
    for (const Pt& pt : pts) {
      const double mod = model(fit.c, pt.tau), part = c * basis(j, pt.tau);
      share[j] = std::max(share[j], part / mod);
      const double rest = without.ok ? model(without.c, pt.tau) : mod - part;
      const double lo = pt.s2 * pt.edf / chi2Quantile(level, pt.edf);
      const double excess = (lo - rest) / part;
      if (part >= opt.dominance * mod && excess > closest) {
        closest = excess;
        closest_tau = pt.tau;
      }
      significant = significant || (part >= opt.dominance * mod && lo > rest);
    }
    const double v = std::sqrt(c);
    p.value = v;
    p.sigma = sc / (2.0 * v);
    p.lo = std::sqrt(std::max(0.0, c - z * sc));
    p.hi = std::sqrt(c + z * sc);
    if (share[j] < opt.dominance) {
      p.reason = std::string("its ") + kSlopeName[j] +
                 " slope region is not reached: it carries at most " + fmt(100.0 * share[j]) +
                 " % of the Allan variance over " + range;
    } else if (!significant) {
      p.reason = "the data do not require it: at no tau with its share above " +
                 fmt(100.0 * opt.dominance) +
                 " % does the curve's lower bound (95 %, Bonferroni) rise above the refit "
                 "without " + name +
                 " (closest at tau = " + fmt(closest_tau) + " s)";
    } else if (sc >= c) {
      p.reason = "its fit uncertainty exceeds its value (" + name +
                 "^2 = " + fmt(c * u.display_per_si * u.display_per_si) + " +- " +
                 fmt(sc * u.display_per_si * u.display_per_si) + " (" + u.display + ")^2)";
    } else {
      p.determined = true;
    }
    if (!p.determined) p.value = p.lo = p.hi = p.sigma = 0;
  }

  // Slope read-outs.
  for (int j = 0; j < kTerms; ++j) {
    SlopeReadout& r = out.readout[j];
    r.slope = kSlope[j];
    int best = 0;
    double bestC = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const DevPoint& p = curve.points[idx[i]];
      const double C = p.dev / lineShape(j, p.tau_s);
      if (C < bestC) {
        bestC = C;
        best = i;
      }
    }
    r.tau_s = pts[best].tau;
    r.value = bestC;
    std::string why;
    if (best == 0 || best == n - 1) {
      const int a = best == 0 ? 0 : std::max(0, n - 3), b = best == 0 ? std::min(2, n - 1) : n - 1;
      const double sl = localSlope(curve, idx, a, b);
      if (std::abs(sl - kSlope[j]) > opt.slope_tolerance)
        why = std::string("the ") + kSlopeName[j] + " line touches the curve only at its " +
              (best == 0 ? "shortest" : "longest") + " tau (" + fmt(r.tau_s) +
              " s) where the slope is " + fmt(sl) + ": the region is not reached";
    }
    if (why.empty() && !out.fit[j].determined && !(fit.mask & (1u << j)))
      why = out.fit[j].reason;
    else if (why.empty() && !out.fit[j].determined && share[j] < opt.dominance)
      why = out.fit[j].reason;
    if (why.empty()) {
      r.determined = true;
    } else {
      r.reason = why;
      r.value = 0;
    }
  }
  return out;
}

}  // namespace rimu::allan
