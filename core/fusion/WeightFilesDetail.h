// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal to the weight-file codecs (WeightFiles*.cpp): the number and text
// helpers more than one format needs. Not part of the fusion API.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "fusion/WeightTable.h"

namespace rimu::fusion::detail {

inline constexpr const char* kAxisNames[3] = {"x", "y", "z"};

inline std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

inline std::string hex32(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", static_cast<unsigned>(v));
  return buf;
}

inline bool finitePositive(double v) { return std::isfinite(v) && v > 0; }

// A weight table that holds only weights (blob, C header).
inline WeightTable weightsOnly(size_t n, const std::string& source) {
  WeightTable t;
  t.source = source;
  t.created_utc.clear();
  t.tool_version.clear();
  for (size_t i = 0; i < n; ++i) t.board_ids.push_back("b" + std::to_string(i + 1));
  for (int s = 0; s < kSensors; ++s) t.weights[static_cast<size_t>(s)].assign(n, {});
  return t;
}

// The blob and the C header carry no list: a board whose weights are all 0
// is an excluded one.
inline void excludedFromZeros(WeightTable& t) {
  t.excluded.clear();
  for (size_t i = 0; i < t.boards(); ++i) {
    bool zero = true;
    for (const auto& w : t.weights)
      for (double v : w[i]) zero = zero && v == 0;
    if (zero) t.excluded.push_back(t.board_ids[i]);
  }
}

}  // namespace rimu::fusion::detail
