// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzzes the two parsers of core/attitude: the numeric CSV table of
// `rimu compare` (ColumnTable) and the magnetometer calibration JSON
// (MagCalibration::fromJson). Any input gives a value or one Error line,
// never a crash; an accepted table is rectangular, an accepted calibration
// round-trips through toJson().
#include <cstdint>
#include <cstdlib>
#include <string>

#include "attitude/ColumnTable.h"
#include "attitude/MagCalibration.h"

namespace {
template <class T>
void checkError(const rimu::Result<T>& r) {
  if (!r && (r.error().message.empty() || r.error().message.find('\n') != std::string::npos))
    std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rimu::attitude;
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto t = parseColumnTable(text, "fuzz.csv");
  checkError(t);
  if (t) {
    for (const auto& c : t->columns)
      if (c.size() != t->rows()) std::abort();
    if (t->columns.size() != t->names.size()) std::abort();
  }
  auto c = MagCalibration::fromJson(text);
  checkError(c);
  if (c) {
    auto back = MagCalibration::fromJson(c->toJson());
    if (!back ||
        (back->hard_iron_uT - c->hard_iron_uT).norm() > 1e-9 * (1 + c->hard_iron_uT.norm()))
      std::abort();
  }
  return 0;
}
