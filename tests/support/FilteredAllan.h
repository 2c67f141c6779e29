// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An exact Allan deviation curve of a sensor whose white noise passes a
// digital low-pass filter before the output (issue 18: the ADIS16405 curve
// whose IEEE 952 fit put B 2.4x above the flat floor). White rate noise of
// density N sampled every dt, filtered by `stages` cascaded first-order
// sections y_k = a y_{k-1} + (1 - a) x_k (unit DC gain), plus the IEEE flicker
// floor (2 ln2 / pi) B^2 and rate random walk K^2 tau / 3. The filtered white
// part is computed exactly from its autocovariance r_d:
//   sigma^2(m) = [m r_0 + 2 sum_{d<m} (m - d) r_d - sum_{d<2m} min(d, 2m - d) r_d] / m^2
// (Allan variance of m-sample averages = Var(mean) - Cov(adjacent means)).
// Octave taus, edf of white FM (NIST SP 1065 table 5) for `samples` samples,
// 68.3 % chi-squared intervals.
#include <algorithm>
#include <cmath>
#include <vector>

#include "allan/Confidence.h"
#include "common/Chi2.h"
#include "allan/NoiseParams.h"

namespace rimu::test {

struct FilteredCurveSpec {
  double dt_s = 0.01;
  double N = 0, B = 0, K = 0;  // SI
  double pole = 0.3;            // a of each first-order section
  int stages = 2;
  uint64_t samples = 1000000;
  int64_t max_m = 65536;
};

inline allan::DevResult filteredKneeCurve(const FilteredCurveSpec& c) {
  // Impulse response of the cascade, until it has decayed to 1e-15.
  std::vector<double> h{1.0};
  for (int s = 0; s < c.stages; ++s) {
    std::vector<double> g;
    double y = 0;
    for (size_t k = 0; k < h.size() + 4000; ++k) {
      y = c.pole * y + (1.0 - c.pole) * (k < h.size() ? h[k] : 0.0);
      g.push_back(y);
      if (k >= h.size() && std::abs(y) < 1e-15) break;
    }
    h = g;
  }
  const double var_w = c.N * c.N / c.dt_s;  // white rate noise per sample
  const size_t L = h.size();
  std::vector<double> r(L, 0.0);
  for (size_t d = 0; d < L; ++d)
    for (size_t j = 0; j + d < L; ++j) r[d] += var_w * h[j] * h[j + d];
  allan::DevResult out;
  out.type = allan::DevType::OADEV;
  out.tau0_s = c.dt_s;
  out.samples = c.samples;
  out.confidence = 0.683;
  for (int64_t m = 1; m <= c.max_m; m *= 2) {
    const double M = static_cast<double>(m);
    double a = M * r[0], b = 0;
    for (size_t d = 1; d < L; ++d) {
      const double D = static_cast<double>(d);
      if (D < M) a += 2.0 * (M - D) * r[d];
      if (D < 2.0 * M) b += std::min(D, 2.0 * M - D) * r[d];
    }
    const double tau = M * c.dt_s;
    const double var = (a - b) / (M * M) + 2.0 * std::log(2.0) / M_PI * c.B * c.B +
                       c.K * c.K * tau / 3.0;
    allan::DevPoint p;
    p.tau_s = tau;
    p.m = m;
    p.dev = std::sqrt(var);
    const double Np = static_cast<double>(c.samples) + 1.0;
    p.edf = std::max(1.0, (3.0 * (Np - 1.0) / (2.0 * M) - 2.0 * (Np - 2.0) / Np) * 4.0 * M * M /
                              (4.0 * M * M + 5.0));
    p.n = c.samples + 1 - 2 * static_cast<uint64_t>(m);
    p.lo = p.dev * std::sqrt(p.edf / rimu::chi2Quantile(0.5 + 0.683 / 2, p.edf));
    p.hi = p.dev * std::sqrt(p.edf / rimu::chi2Quantile(0.5 - 0.683 / 2, p.edf));
    out.points.push_back(p);
  }
  return out;
}

}  // namespace rimu::test
