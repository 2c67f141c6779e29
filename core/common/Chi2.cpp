// SPDX-License-Identifier: GPL-3.0-or-later
// The incomplete gamma function and the chi-squared distribution: one
// implementation for the Allan confidence intervals and the fault detector's
// window test. Sources are listed in Chi2.h.
#include "common/Chi2.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rimu {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Power series of P(a, x), valid (fast) for x < a + 1:
// P = x^a e^-x / Gamma(a + 1) * sum_n x^n / ((a+1)...(a+n)).
double gammaPSeries(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  double ap = a;
  for (int n = 0; n < 1000000; ++n) {
    ap += 1.0;
    term *= x / ap;
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-17) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction of Q(a, x) = 1 - P(a, x) for x >= a + 1, modified Lentz:
// Q = x^a e^-x / Gamma(a) * 1/(x+1-a- 1(1-a)/(x+3-a- 2(2-a)/(x+5-a- ...))).
double gammaQContinuedFraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double dd = 1.0 / b;
  double h = dd;
  for (int i = 1; i < 1000000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    dd = an * dd + b;
    if (std::abs(dd) < kTiny) dd = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    dd = 1.0 / dd;
    const double del = dd * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-17) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

// Density of chi-squared with dof degrees of freedom at q > 0.
double chi2Pdf(double q, double dof) {
  const double a = 0.5 * dof;
  return std::exp((a - 1.0) * std::log(0.5 * q) - 0.5 * q - std::lgamma(a)) * 0.5;
}

// Standard normal quantile: start from a logistic-type approximation, then
// Newton steps on Phi(z) = erfc(-z/sqrt 2)/2.
double normalQuantile(double p) {
  const double t = std::sqrt(-2.0 * std::log(std::min(p, 1.0 - p)));
  // Abramowitz & Stegun 26.2.23 (|error| < 4.5e-4) as the start.
  double z = t - (2.515517 + 0.802853 * t + 0.010328 * t * t) /
                     (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t);
  if (p < 0.5) z = -z;
  for (int i = 0; i < 8; ++i) {
    const double cdf = 0.5 * std::erfc(-z / std::sqrt(2.0));
    const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2.0 * 3.14159265358979323846);
    if (pdf <= 0) break;
    const double step = (cdf - p) / pdf;
    z -= step;
    if (std::abs(step) < 1e-15 * (1.0 + std::abs(z))) break;
  }
  return z;
}

}  // namespace

double regularizedGammaP(double a, double x) {
  if (!(a > 0) || !(x >= 0) || std::isinf(a)) return kNaN;
  if (x == 0) return 0.0;
  if (std::isinf(x)) return 1.0;
  if (x < a + 1.0) return std::min(1.0, gammaPSeries(a, x));
  return std::max(0.0, 1.0 - gammaQContinuedFraction(a, x));
}

double chi2Cdf(double q, double dof) {
  if (!(dof > 0)) return kNaN;
  if (!(q > 0)) return q == q ? 0.0 : kNaN;
  return regularizedGammaP(0.5 * dof, 0.5 * q);
}

double chi2Quantile(double p, double dof) {
  if (!(p > 0 && p < 1) || !(dof > 0) || std::isinf(dof)) return kNaN;
  // Wilson-Hilferty: (q/dof)^(1/3) ~ Normal(1 - 2/(9 dof), 2/(9 dof)).
  const double z = normalQuantile(p);
  const double h = 2.0 / (9.0 * dof);
  double q = dof * std::pow(std::max(1e-6, 1.0 - h + z * std::sqrt(h)), 3);
  if (!(q > 0) || !std::isfinite(q)) q = dof;
  // Bracket [lo, hi] with F(lo) < p <= F(hi).
  double lo = 0.0, hi = q;
  while (chi2Cdf(hi, dof) < p) {
    lo = hi;
    hi *= 2.0;
    if (!std::isfinite(hi)) return kNaN;
  }
  for (int i = 0; i < 400; ++i) {
    const double f = chi2Cdf(q, dof) - p;
    if (f == 0) return q;
    if (f < 0)
      lo = std::max(lo, q);
    else
      hi = std::min(hi, q);
    const double pdf = chi2Pdf(q, dof);
    double next = (pdf > 0 && std::isfinite(pdf)) ? q - f / pdf : kNaN;
    if (!(next > lo && next < hi)) {
      // Outside the bracket: bisect (geometrically when lo > 0, for tiny
      // quantiles of small dof).
      next = lo > 0 ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
    }
    if (std::abs(next - q) <= 1e-14 * q || hi - lo <= 1e-15 * hi) return next;
    q = next;
  }
  return q;
}

double regularizedGammaQ(double a, double x) {
  if (!(a > 0) || !(x >= 0) || std::isinf(a)) return kNaN;
  if (x == 0) return 1.0;
  if (std::isinf(x)) return 0.0;
  // Q directly from its continued fraction where it converges; 1 - P from the
  // series elsewhere, where Q is not small and the subtraction loses nothing.
  if (x < a + 1.0) return std::max(0.0, 1.0 - gammaPSeries(a, x));
  return std::min(1.0, gammaQContinuedFraction(a, x));
}

double chi2Survival(double q, double dof) {
  if (!(dof > 0)) return kNaN;
  if (!(q > 0)) return q == q ? 1.0 : kNaN;
  return regularizedGammaQ(0.5 * dof, 0.5 * q);
}

double chi2UpperQuantile(double alpha, double dof) {
  if (!(alpha > 0 && alpha < 1) || !(dof > 0) || std::isinf(dof)) return kNaN;
  // Bisection on the survival function itself: 1 - alpha would round away a
  // tail probability like 1e-9, so chi2Quantile(1 - alpha) cannot serve.
  double lo = 0, hi = dof + 10 * std::sqrt(2 * dof) + 10;
  while (chi2Survival(hi, dof) > alpha) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi2Survival(mid, dof) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace rimu
