// SPDX-License-Identifier: GPL-3.0-or-later
#include "allan/SlopeFit.h"

#include <algorithm>
#include <cmath>

namespace rimu::allan {

double SlopeRegion::center_s() const { return std::sqrt(tau_lo_s * tau_hi_s); }

double termSlope(Term t) {
  switch (t) {
    case Term::Q:
      return -1;
    case Term::N:
      return -0.5;
    case Term::B:
      return 0;
    case Term::K:
      return 0.5;
    case Term::R:
      return 1;
  }
  return 0;
}

double lineCoeffPerValue(Term t) {
  switch (t) {
    case Term::Q:
      return std::sqrt(3.0);  // sigma(sqrt 3) = Q
    case Term::N:
      return 1.0;  // sigma(1 s) = N
    case Term::B:
      return kFlickerFloor;  // floor = sqrt(2 ln2 / pi) B
    case Term::K:
      return 1.0 / std::sqrt(3.0);  // sigma(3 s) = K
    case Term::R:
      return 1.0 / std::sqrt(2.0);  // sigma(sqrt 2) = R
  }
  return 1.0;
}

double readoutTau(Term t) {
  switch (t) {
    case Term::Q:
      return std::sqrt(3.0);
    case Term::N:
      return 1.0;
    case Term::K:
      return 3.0;
    case Term::R:
      return std::sqrt(2.0);
    case Term::B:
      return 0;
  }
  return 0;
}

namespace {
// IEEE 952 annex C: the term from the line sigma = C tau^p.
double termFromCoeff(Term t, double c) {
  switch (t) {
    case Term::Q:
      return c / std::sqrt(3.0);
    case Term::N:
      return c;
    case Term::B:
      return c / kFlickerFloor;
    case Term::K:
      return c * std::sqrt(3.0);
    case Term::R:
      return c * std::sqrt(2.0);
  }
  return c;
}
}  // namespace

double lineAt(const SlopeFitResult& f, double tau_s) { return f.coeff * std::pow(tau_s, f.slope); }

SlopeFitResult fitSlope(const DevResult& curve, const SlopeRegion& region) {
  SlopeFitResult r;
  r.slope = termSlope(region.term);
  double sum = 0, sumLo = 0, sumHi = 0;
  int nb = 0;
  for (const DevPoint& p : curve.points) {
    if (p.tau_s < region.tau_lo_s * (1 - 1e-9) || p.tau_s > region.tau_hi_s * (1 + 1e-9)) continue;
    if (!(p.dev > 0) || !std::isfinite(p.dev)) continue;
    const double lt = r.slope * std::log(p.tau_s);
    sum += std::log(p.dev) - lt;
    if (p.lo > 0 && p.hi >= p.lo && std::isfinite(p.hi)) {
      sumLo += std::log(p.lo) - lt;
      sumHi += std::log(p.hi) - lt;
      ++nb;
    }
    ++r.points;
  }
  if (r.points == 0) {
    r.why = "no curve point in the region";
    return r;
  }
  r.ok = true;
  r.coeff = std::exp(sum / r.points);
  r.value_si = termFromCoeff(region.term, r.coeff);
  if (nb == r.points) {
    r.lo_si = termFromCoeff(region.term, std::exp(sumLo / nb));
    r.hi_si = termFromCoeff(region.term, std::exp(sumHi / nb));
  } else {
    r.lo_si = r.hi_si = r.value_si;
  }
  return r;
}

SlopeRegion regionAround(Term t, double center_s) { return {t, center_s / 2, center_s * 2}; }

SlopeRegion defaultRegion(const DevResult& curve, const NoiseParams* params, Term t) {
  if (curve.points.empty()) return regionAround(t, 1.0);
  const double first = curve.points.front().tau_s, last = curve.points.back().tau_s;
  double c = 1.0;
  if (params && params->line(t).determined && params->line(t).tau_s > 0) {
    c = params->line(t).tau_s;
  } else if (t == Term::Q) {
    c = first * 2;
  } else if (t == Term::B) {
    const auto it = std::min_element(curve.points.begin(), curve.points.end(),
                                     [](const auto& a, const auto& b) { return a.dev < b.dev; });
    c = it->tau_s;
  } else if (t == Term::K || t == Term::R) {
    c = last / 2;
  }
  c = std::clamp(c, first * 2, std::max(first * 2, last / 2));
  return regionAround(t, c);
}

}  // namespace rimu::allan
