// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzzes the Allan JSON reader of the catalog, the reports and the station
// (core/record/AllanJsonReader.h): any input gives a value or one Error line, never a crash; accepted values are finite and an
// accepted parameter's interval is in SI like its value.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "record/AllanJsonReader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto r = rimu::record::parseAllanResult(text, "fuzz.json");
  if (!r) {
    const std::string& m = r.error().message;
    if (m.empty() || m.find('\n') != std::string::npos || m.rfind("fuzz.json", 0) != 0)
      std::abort();
    return 0;
  }
  for (const auto& c : r->channels) {
    if (c.source.empty() || c.sensor.empty() || c.axis.empty()) std::abort();
    for (const auto& p : c.points)
      if (!(p.tau_s > 0) || !std::isfinite(p.dev)) std::abort();
    for (const auto& p : c.params)
      if (p.determined && (!std::isfinite(p.lo_si) || !std::isfinite(p.hi_si))) std::abort();
  }
  return 0;
}
