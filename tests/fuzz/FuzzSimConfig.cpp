// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzzes the simulator's configuration parser and, line by line, the fault
// spec parser: any input gives a configuration or one Error line, never a
// crash; an accepted configuration round-trips exactly.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "sim/Faults.h"
#include "sim/SimConfig.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto cfg = rimu::sim::parseConfig(text);
  if (cfg) {
    const std::string j = rimu::sim::toJson(*cfg);
    auto back = rimu::sim::parseConfig(j);
    if (!back || !(*back == *cfg) || rimu::sim::toJson(*back) != j) std::abort();
  } else if (cfg.error().message.empty() || cfg.error().message.find('\n') != std::string::npos) {
    std::abort();
  }
  size_t start = 0;
  while (start <= text.size()) {
    size_t nl = text.find('\n', start);
    if (nl == std::string::npos) nl = text.size();
    auto f = rimu::sim::parseFault(text.substr(start, nl - start));
    if (!f && f.error().message.empty()) std::abort();
    start = nl + 1;
  }
  return 0;
}
