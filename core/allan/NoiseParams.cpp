// SPDX-License-Identifier: GPL-3.0-or-later
#include "allan/NoiseParams.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "allan/Confidence.h"
#include "common/Chi2.h"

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
  std::array<double, kTerms> f{};  // the basis at tau (N band-limited when T > 0)
};

// White noise through a first-order low-pass of time constant T: the Allan
// variance of a Gauss-Markov process of the same low-frequency density
// (N^2 = 2 s^2 T), divided by N^2 (allan-variance.md 5.1; sim/Noise.h).
double bandLimitedWhite(double tau, double T) {
  if (!(T > 0)) return 1.0 / tau;
  const double x = tau / T;
  return (1.0 / tau) * (1.0 - (3.0 - 4.0 * std::exp(-x) + std::exp(-2.0 * x)) / (2.0 * x));
}

void setBasis(Pt& p, double T) {
  for (int j = 0; j < kTerms; ++j) p.f[j] = basis(j, p.tau);
  p.f[1] = bandLimitedWhite(p.tau, T);
}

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
    for (int q = 0; q < k; ++q) A(i, q) = pts[i].f[cols[q]] / s[i];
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
double model(const std::array<double, kTerms>& c, const Pt& p) {
  double v = 0;
  for (int j = 0; j < kTerms; ++j) v += c[j] * p.f[j];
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

double NoiseParams::modelDeviation(double tau_s) const {
  Pt p{tau_s, 0, 0, {}};
  setBasis(p, filter_time_constant_s);
  double v = 0;
  for (int j = 0; j < kTerms; ++j) v += model_coeff[j] * model_coeff[j] * p.f[j];
  return std::sqrt(v);
}

Result<double> NoiseParams::require(Term t) const {
  const FittedParam& p = (*this)[t];
  if (p.determined) return p.value;
  return Error{std::string(termName(t)) + " not determined: " + p.reason};
}

const char* paramSourceName(ParamSource s) { return s == ParamSource::Fit ? "fit" : "readout"; }

namespace {

// Slopes of log sigma over log tau, each from point i to the first point at
// least twice its tau (one octave: precise where the edf is large).
std::vector<std::pair<int, double>> octaveSlopes(const std::vector<Pt>& pts) {
  std::vector<std::pair<int, double>> out;
  const int n = static_cast<int>(pts.size());
  for (int i = 0, j = 0; i < n; ++i) {
    j = std::max(j, i + 1);
    while (j < n && pts[j].tau < 1.99 * pts[i].tau) ++j;
    if (j >= n) break;
    out.push_back({i, 0.5 * std::log(pts[j].s2 / pts[i].s2) / std::log(pts[j].tau / pts[i].tau)});
  }
  return out;
}

// IRLS NNLS over `allowed` terms: s_i = sigma_model^2 sqrt(2 / edf_i) * spread_i.
Fit irls(const std::vector<Pt>& pts, const std::vector<double>& edf_w,
         const std::vector<double>& spread, unsigned allowed, std::vector<double>& s) {
  const int n = static_cast<int>(pts.size());
  s.assign(n, 0);
  for (int i = 0; i < n; ++i) s[i] = pts[i].s2 * std::sqrt(2.0 / edf_w[i]) * spread[i];
  Fit fit;
  for (int iter = 0; iter < 50; ++iter) {
    Fit f = nnls(pts, s, allowed);
    if (!f.ok) break;
    bool converged = fit.ok && f.mask == fit.mask;
    for (int j = 0; converged && j < kTerms; ++j)
      converged = std::abs(f.c[j] - fit.c[j]) <= 1e-12 * std::max(f.c[j], 1e-300);
    fit = std::move(f);
    if (converged) break;
    for (int i = 0; i < n; ++i)
      s[i] = model(fit.c, pts[i]) * std::sqrt(2.0 / edf_w[i]) * spread[i];
  }
  return fit;
}

}  // namespace

Result<NoiseParams> estimateNoiseParams(const DevResult& curve, SensorKind kind,
                                        const NoiseFitParams& opt) {
  if (curve.type != DevType::OADEV && curve.type != DevType::ADEV)
    return Error{
        "noise parameters need an Allan deviation (oadev or adev): the IEEE 952 model's "
        "coefficients do not apply to the modified or Hadamard deviation"};
  std::vector<int> all;  // usable points, ascending tau
  for (size_t i = 0; i < curve.points.size(); ++i) {
    const DevPoint& p = curve.points[i];
    if (!(std::isfinite(p.tau_s) && p.tau_s > 0))
      return Error{"noise parameters: point " + std::to_string(i) +
                   " has a tau that is not a positive number"};
    if (std::isfinite(p.dev) && p.dev > 0) all.push_back(static_cast<int>(i));
  }
  std::sort(all.begin(), all.end(),
            [&](int a, int b) { return curve.points[a].tau_s < curve.points[b].tau_s; });
  if (all.size() < 3)
    return Error{"noise parameters need at least 3 points with a positive deviation, got " +
                 std::to_string(all.size())};

  std::vector<Pt> allPts;
  for (int i : all) {
    const DevPoint& p = curve.points[i];
    // The white FM edf is the largest any FM noise type (alpha <= 0) gives;
    // rate data have no phase noise at the taus that matter, so a larger edf
    // (a point identified as white / flicker PM from a handful of clusters)
    // is capped there instead of dominating the fit.
    const double wfm =
        whiteFmEdf(static_cast<double>(curve.samples) + 1.0, static_cast<double>(p.m));
    double edf = p.edf;
    if (!(edf > 0) || !std::isfinite(edf) || edf > wfm) edf = wfm;
    Pt q{p.tau_s, p.dev * p.dev, edf, {}};
    setBasis(q, 0);
    allPts.push_back(q);
  }

  NoiseParams out;
  out.kind = kind;

  // --- The output filter's region (see NoiseParams.h) ----------------------
  int first = 0;
  if (opt.detect_filter) {
    const auto sl = octaveSlopes(allPts);
    constexpr double kShallow = -0.45, kWhiteLike = -0.40, kStep = 0.01;
    if (sl.size() >= 2 && sl[0].second > kShallow && sl[1].second < sl[0].second - kStep) {
      size_t k = 0;
      while (k + 1 < sl.size() && sl[k].second > kWhiteLike &&
             sl[k + 1].second < sl[k].second - kStep)
        ++k;
      // Window k reached the white-noise slope, or has the steepest slope
      // before the curve turns flatter again: the model holds from its start.
      const int cut = sl[k].first;
      if (static_cast<int>(allPts.size()) - cut >= 3) {
        first = cut;
        out.filter_tau_s = allPts[cut].tau;
        out.filter_slope = sl[0].second;
      }
    }
  }
  std::vector<Pt> pts(allPts.begin() + first, allPts.end());
  std::vector<int> idx(all.begin() + first, all.end());
  const int n = static_cast<int>(pts.size());
  out.fit_points = n;
  out.fit_tau_min_s = pts.front().tau;
  out.fit_tau_max_s = pts.back().tau;

  // --- Weights: edf capped, dense decades share their weight ----------------
  std::vector<double> edf_w(n), spread(n, 1.0);
  for (int i = 0; i < n; ++i) {
    edf_w[i] = opt.max_edf > 0 ? std::min(pts[i].edf, opt.max_edf) : pts[i].edf;
    if (opt.points_per_decade > 0) {
      int inDecade = 0;
      for (int j = 0; j < n; ++j)
        if (std::abs(std::log10(pts[j].tau / pts[i].tau)) <= 0.5) ++inDecade;
      const double share = static_cast<double>(inDecade) / opt.points_per_decade;
      if (share > 1) spread[i] = std::sqrt(share);
    }
  }

  // --- The fit: plain, or with band-limited white noise above the filter ----
  const unsigned allTerms = (1u << kTerms) - 1;
  const unsigned allowed = out.filter_tau_s > 0 ? allTerms & ~1u : allTerms;  // no Q in the filter
  std::vector<double> s;
  Fit fit = irls(pts, edf_w, spread, allowed, s);
  if (out.filter_tau_s > 0) {
    // T on a log grid from tau0 / 20 to half the region's edge.
    const double tlo = std::max(1e-9, allPts.front().tau / 20.0), thi = out.filter_tau_s / 2.0;
    double bestT = 0;
    for (int g = 0; g <= 30 && thi > tlo; ++g) {
      const double T = tlo * std::pow(thi / tlo, g / 30.0);
      std::vector<Pt> q = pts;
      for (Pt& p : q) setBasis(p, T);
      std::vector<double> sT;
      Fit f = irls(q, edf_w, spread, allowed, sT);
      if (f.ok && (!fit.ok || f.chi2 < fit.chi2)) {
        fit = std::move(f);
        bestT = T;
        s = std::move(sT);
      }
    }
    for (Pt& p : pts) setBasis(p, bestT);
    out.filter_time_constant_s = bestT;
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "tau < %s s left out: the curve starts with slope %.2f, shallower than -1/2 "
                  "and steepening, which no IEEE 952 term does (the output filter); white noise "
                  "fitted as band-limited (T = %s s, corner %s Hz)",
                  fmt(out.filter_tau_s).c_str(), out.filter_slope, fmt(bestT).c_str(),
                  bestT > 0 ? fmt(1.0 / (2.0 * kPi * bestT)).c_str() : "-");
    out.filter_note = buf;
  }
  if (!fit.ok) return Error{"noise parameters: the five-term fit failed (degenerate curve)"};

  for (int j = 0; j < kTerms; ++j) out.model_coeff[j] = std::sqrt(fit.c[j]);
  int k = 0;
  for (int j = 0; j < kTerms; ++j) k += (fit.mask >> j) & 1u;
  const int dof = n - k;
  out.chi2_per_dof = dof > 0 ? fit.chi2 / dof : 0.0;
  const double inflate = dof > 0 ? std::max(1.0, std::sqrt(out.chi2_per_dof)) : 1.0;
  const double conf = curve.confidence > 0 && curve.confidence < 1 ? curve.confidence : 0.683;
  const double z = twoSidedZ(conf);
  const double tauLo = pts.front().tau, tauHi = pts.back().tau;
  const std::string range = "tau = " + fmt(tauLo) + " .. " + fmt(tauHi) + " s";

  std::array<double, kTerms> share{};
  for (int j = 0, q = 0; j < kTerms; ++j) {
    FittedParam& p = out.fit[j];
    const Term t = kAllTerms[j];
    const TermUnit& u = termUnit(kind, t);
    const std::string name = termName(t);
    if (!(fit.mask & (1u << j))) {
      if (!(allowed & (1u << j)))
        p.reason = "its -1 slope region lies inside the output filter's (tau < " +
                   fmt(out.filter_tau_s) + " s, left out of the fit)";
      else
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
    Fit without = nnls(pts, s, allowed & ~(1u << j));
    const double level = 1.0 - 0.05 / static_cast<double>(n);
    bool significant = false;
    double closest_tau = 0, closest = -std::numeric_limits<double>::infinity();
    for (const Pt& pt : pts) {
      const double mod = model(fit.c, pt), part = c * pt.f[j];
      share[j] = std::max(share[j], part / mod);
      const double rest = without.ok ? model(without.c, pt) : mod - part;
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

  // --- Slope read-outs (over the fitted range: the filter's region is not
  // the sensor's white noise) ----------------------------------------------
  std::array<int, kTerms> touch{};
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
    touch[j] = best;
    r.tau_s = pts[best].tau;
    r.value = bestC;
    std::string why;
    if (j == 0 && out.filter_tau_s > 0) why = out.fit[0].reason;
    if (why.empty() && (best == 0 || best == n - 1)) {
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

  // --- Goodness of fit: the model against each point's band ---------------
  if (opt.check_fit) {
    const double edfBand = opt.max_edf > 0 ? opt.max_edf : std::numeric_limits<double>::infinity();
    auto band = [&](const Pt& pt, const DevPoint& dp, double level, double& lo, double& hi) {
      const double e = std::min(pt.edf, edfBand);
      const double d = std::sqrt(pt.s2);
      lo = d * std::sqrt(e / chi2Quantile(0.5 + 0.5 * level, e));
      hi = d * std::sqrt(e / chi2Quantile(0.5 - 0.5 * level, e));
      // The curve's own interval (Greenhall edf) when it is the wider one.
      if (std::abs(level - conf) < 1e-9 && dp.lo > 0 && dp.hi > dp.lo) {
        lo = std::min(lo, dp.lo);
        hi = std::max(hi, dp.hi);
      }
    };
    // "Far": outside the 95 % interval Bonferroni-corrected for the number of
    // points (as the significance test above), so that the chance excursion
    // of two neighbouring long-tau points (overlapping estimates of flicker
    // noise are strongly correlated) is not called a misfit.
    const double farLevel = 1.0 - 0.05 / static_cast<double>(n);
    std::vector<int> side(n, 0);  // -1 model below the band, +1 above, 0 inside
    std::vector<bool> far(n, false);
    std::vector<double> ratio(n, 1.0);
    for (int i = 0; i < n; ++i) {
      const DevPoint& dp = curve.points[idx[i]];
      const double m = std::sqrt(model(fit.c, pts[i]));
      double lo, hi, loFar, hiFar;
      band(pts[i], dp, conf, lo, hi);
      band(pts[i], dp, farLevel, loFar, hiFar);
      ratio[i] = m / std::sqrt(pts[i].s2);
      side[i] = m > hi ? 1 : m < lo ? -1 : 0;
      far[i] = m > hiFar || m < loFar;
    }
    for (int i = 0; i < n;) {
      if (side[i] == 0) {
        ++i;
        continue;
      }
      int e = i;
      bool anyFar = far[i];
      while (e + 1 < n && side[e + 1] == side[i]) {
        ++e;
        anyFar = anyFar || far[e];
      }
      if (e > i && anyFar) {
        Misfit mf;
        mf.tau_lo_s = pts[i].tau;
        mf.tau_hi_s = pts[e].tau;
        int w = i;
        for (int q = i; q <= e; ++q)
          if (std::abs(std::log(ratio[q])) > std::abs(std::log(ratio[w]))) w = q;
        mf.ratio = ratio[w];
        mf.tau_worst_s = pts[w].tau;
        std::array<bool, kTerms> hit{};
        for (int q = i; q <= e; ++q) {
          const double mod = model(fit.c, pts[q]);
          for (int j = 0; j < kTerms; ++j)
            if (fit.mask & (1u << j))
              hit[j] = hit[j] || fit.c[j] * pts[q].f[j] >= opt.dominance * mod;
        }
        for (int j = 0; j < kTerms; ++j)
          if (hit[j]) mf.terms += std::string(mf.terms.empty() ? "" : ", ") + termName(kAllTerms[j]);
        const std::string where = "the fitted model leaves the data's " + fmt(100.0 * conf) +
                                  " % band at tau = " + fmt(mf.tau_lo_s) + " .. " +
                                  fmt(mf.tau_hi_s) + " s (model " + fmt(mf.ratio) +
                                  " x the data at " + fmt(mf.tau_worst_s) + " s)";
        for (int j = 0; j < kTerms; ++j) {
          if (!hit[j]) continue;
          FittedParam& p = out.fit[j];
          const SlopeReadout& r = out.readout[j];
          if (p.inconsistent) continue;  // the first (shortest-tau) range says it
          p.inconsistent = true;
          p.sigma = 0;
          if (r.determined) {
            const DevPoint& dp = curve.points[idx[touch[j]]];
            const double g = lineShape(j, dp.tau_s);
            p.determined = true;
            p.source = ParamSource::Readout;
            p.value = r.value;
            p.lo = dp.lo > 0 ? dp.lo / g : r.value;
            p.hi = dp.hi > 0 ? dp.hi / g : r.value;
            p.reason.clear();
            p.note = where + "; " + termName(kAllTerms[j]) + " from the " + kSlopeName[j] +
                     " read-out at tau = " + fmt(r.tau_s) + " s";
          } else {
            p.determined = false;
            p.value = p.lo = p.hi = 0;
            p.reason = where + ", and its " + std::string(kSlopeName[j]) +
                       " read-out is not determined either";
            p.note = p.reason;
          }
        }
        out.misfits.push_back(mf);
      }
      i = e + 1;
    }
    if (!out.misfits.empty()) {
      const Misfit& mf = out.misfits.front();
      out.warning = "model does not fit: it leaves the data's " + fmt(100.0 * conf) +
                    " % band at tau = " + fmt(mf.tau_lo_s) + " .. " + fmt(mf.tau_hi_s) +
                    " s (model " + fmt(mf.ratio) + " x the data at " + fmt(mf.tau_worst_s) +
                    " s)";
      if (out.misfits.size() > 1)
        out.warning += " and in " + std::to_string(out.misfits.size() - 1) + " more range(s)";
      std::string fromRo, none;
      for (int j = 0; j < kTerms; ++j) {
        const FittedParam& p = out.fit[j];
        if (!p.inconsistent) continue;
        std::string& list = p.determined ? fromRo : none;
        list += std::string(list.empty() ? "" : ", ") + termName(kAllTerms[j]);
      }
      if (!fromRo.empty()) out.warning += "; " + fromRo + " from the slope read-out";
      if (!none.empty()) out.warning += "; " + none + " not determined";
    }
  }
  return out;
}

}  // namespace rimu::allan
