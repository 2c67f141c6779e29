// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzzes the simulator's configuration parser and, line by line, the fault
// and disturbance spec parsers: any input gives a configuration or one Error
// line, never a crash; an accepted configuration round-trips exactly; an
// accepted disturbance can be applied at any time without a NaN.
#include <cstdint>
#include <cstdlib>
#include <string>

#include <Eigen/Core>
#include <cmath>

#include "sim/Disturbances.h"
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
    auto d = rimu::sim::parseDisturbance(text.substr(start, nl - start));
    if (!d && (d.error().message.empty() || d.error().message.find('\n') != std::string::npos))
      std::abort();
    if (d) {
      const rimu::sim::Disturbances dist({*d});
      for (double t : {0.0, d->t_s, d->t_s + 0.003, d->t_s + d->duration_s / 2, 1e7}) {
        Eigen::Vector3d force = Eigen::Vector3d::Zero(), m = Eigen::Vector3d::Zero();
        dist.apply(t, Eigen::Matrix3d::Identity(), force, m);
        const Eigen::Vector3d mf = dist.driftedField(t, Eigen::Vector3d(20, 0, 40));
        if (!force.allFinite() || !m.allFinite() || !mf.allFinite()) std::abort();
      }
    }
    start = nl + 1;
  }
  return 0;
}
