// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Order statistics shared by the domains: the sample period of a time column
// (decoders, characterization, attitude comparison) and the batch statistics
// of the catalog.
#include <utility>
#include <vector>

namespace rimu {

// The median of the positive steps t[i] - t[i-1] (the upper median for an even
// count: the element std::nth_element puts at n/2), i.e. the sample period of
// a time column with gaps, repeats and a few late stamps. NaN when no step is
// positive.
double medianPositiveStep(const std::vector<double>& t);

// The median and a robust sigma = kMadToSigma * MAD (median absolute
// deviation; the factor makes it the standard deviation for normal data) of
// values, the middle pair averaged for an even count; (0, 0) when empty.
inline constexpr double kMadToSigma = 1.4826;
std::pair<double, double> medianAndRobustSigma(std::vector<double> v);

}  // namespace rimu
