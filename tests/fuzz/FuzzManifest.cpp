// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzzes the session manifest parser (record/Manifest.h): any input gives a
// manifest or one Error line, never a crash; an accepted manifest written
// again reads back to the same JSON.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "record/Manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto m = rimu::record::parseManifest(text, "manifest.json");
  if (m) {
    const std::string j = rimu::record::toJson(*m);
    auto back = rimu::record::parseManifest(j, "manifest.json");
    if (!back || rimu::record::toJson(*back) != j) std::abort();
  } else if (m.error().message.empty() || m.error().message.find('\n') != std::string::npos) {
    std::abort();
  }
  return 0;
}
