// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Option values that are lists of numbers ("--noise 0.2,9.9,24.7").
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/Result.h"

namespace rimu::cli {

// "a,b,c" -> exactly n finite numbers; the Error names the option and what
// was expected ("<what>").
inline Result<std::vector<double>> parseNumberList(const std::string& option, const std::string& s,
                                                   size_t n, const std::string& what) {
  std::vector<double> v;
  size_t i = 0;
  while (i <= s.size()) {
    const size_t j = std::min(s.find(',', i), s.size());
    const std::string item = s.substr(i, j - i);
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(x)) break;
    v.push_back(x);
    i = j + 1;
  }
  if (v.size() != n || i <= s.size())
    return Error{option + " \"" + s + "\": expected " + what + " (" + std::to_string(n) +
                 " numbers separated by commas)"};
  return v;
}

}  // namespace rimu::cli
