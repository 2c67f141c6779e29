// SPDX-License-Identifier: GPL-3.0-or-later
#include "record/MotionCheck.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rimu::record {

MotionReport checkMotion(const std::vector<double>& y, double rate_hz, double t0_s) {
  MotionReport r;
  if (!(rate_hz > 0)) return r;
  const size_t per = std::max<size_t>(2, static_cast<size_t>(std::llround(rate_hz)));
  std::vector<double> mean, sd;
  for (size_t a = 0; a + per <= y.size(); a += per) {
    double s = 0, s2 = 0;
    int n = 0;
    for (size_t i = a; i < a + per; ++i)
      if (std::isfinite(y[i])) {
        s += y[i];
        ++n;
      }
    if (n < 2) {
      mean.push_back(std::nan(""));
      sd.push_back(std::nan(""));
      continue;
    }
    const double m = s / n;
    for (size_t i = a; i < a + per; ++i)
      if (std::isfinite(y[i])) s2 += (y[i] - m) * (y[i] - m);
    mean.push_back(m);
    sd.push_back(std::sqrt(s2 / (n - 1)));
  }
  r.windows = static_cast<int>(mean.size());
  std::vector<double> finite;
  for (double v : sd)
    if (std::isfinite(v)) finite.push_back(v);
  if (finite.size() < 10) return r;
  const size_t q = finite.size() / 10;
  std::nth_element(finite.begin(), finite.begin() + static_cast<long>(q), finite.end());
  r.floor = finite[q];
  if (!(r.floor > 0)) return r;  // a constant channel (quantised to one LSB): nothing to judge
  for (size_t w = 0; w < mean.size(); ++w) {
    if (!std::isfinite(sd[w])) continue;
    double ratio = sd[w] / r.floor / kMotionStd;
    if (w > 0 && std::isfinite(mean[w - 1]))
      ratio = std::max(ratio, std::abs(mean[w] - mean[w - 1]) / r.floor / kMotionStep);
    if (ratio > 1) {
      ++r.moving;
      const double t = t0_s + static_cast<double>(w * per) / rate_hz;
      if (!std::isfinite(r.first_t_s)) r.first_t_s = t;
      const double raw = std::max(sd[w] / r.floor,
                                  w > 0 && std::isfinite(mean[w - 1])
                                      ? std::abs(mean[w] - mean[w - 1]) / r.floor
                                      : 0.0);
      if (raw > r.worst_ratio) {
        r.worst_ratio = raw;
        r.worst_t_s = t;
      }
    }
  }
  judgeMotion(r);
  return r;
}

void judgeMotion(MotionReport& r) {
  const double frac = r.windows > 0 ? static_cast<double>(r.moving) / r.windows : 0;
  r.is_static = !(frac > kMaxMovingFraction || r.worst_ratio > kMotionBump);
  r.text.clear();
  if (!r.is_static) {
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "not static: %d of %d 1 s windows move (%.1f %%), from t = %.0f s, up to %.0f x "
                  "the noise floor at t = %.0f s: the Allan curve holds the motion, its parameters "
                  "are not the sensor's noise",
                  r.moving, r.windows, 100.0 * frac, r.first_t_s, r.worst_ratio, r.worst_t_s);
    r.text = buf;
  }
}

}  // namespace rimu::record
