// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzzes the known-rates reader of `rimu calibrate gyro --rates`
// (core/calib/KnownRates.h): any input gives rates or one Error line that
// says where ("line N"), never a crash; accepted rates are in range and
// round-trip exactly through formatKnownRates.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "calib/KnownRates.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rimu;
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto r = calib::parseKnownRates(text);
  if (!r) {
    const std::string& m = r.error().message;
    if (m.rfind("line ", 0) != 0 || m.find('\n') != std::string::npos) std::abort();
    return 0;
  }
  if (r->empty() || r->size() > calib::kMaxKnownRates) std::abort();
  for (const auto& k : *r) {
    bool turning = false;
    for (double w : k.w_dps) {
      if (!std::isfinite(w) || std::abs(w) > calib::kMaxKnownRate_dps) std::abort();
      turning = turning || w != 0;
    }
    if (!turning) std::abort();
    if (!std::isnan(k.duration_s) && !(k.duration_s > 0 && k.duration_s <= calib::kMaxPlateau_s))
      std::abort();
  }
  auto back = calib::parseKnownRates(calib::formatKnownRates(*r));
  if (!back || !(*back == *r)) std::abort();
  return 0;
}
