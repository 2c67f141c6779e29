// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/Statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rimu {

double medianPositiveStep(const std::vector<double>& t) {
  std::vector<double> steps;
  steps.reserve(t.size());
  for (size_t i = 1; i < t.size(); ++i)
    if (t[i] > t[i - 1]) steps.push_back(t[i] - t[i - 1]);
  if (steps.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
  return steps[steps.size() / 2];
}

std::pair<double, double> medianAndRobustSigma(std::vector<double> v) {
  if (v.empty()) return {0, 0};
  auto med = [](std::vector<double>& x) {
    std::sort(x.begin(), x.end());
    const size_t n = x.size();
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
  };
  const double m = med(v);
  for (double& x : v) x = std::fabs(x - m);
  return {m, kMadToSigma * med(v)};
}

}  // namespace rimu
