// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// One pass over a recording (any format `rimu decode` reads) for the catalog
// and the reports: duration, DEVICE_INFO, temperature statistics per board
// and a thinned temperature history.
#include <cstdint>
#include <string>
#include <vector>

#include "common/Result.h"
#include "protocol/Frames.h"

namespace rimu::record {

struct TempStats {
  uint64_t n = 0;
  double min_degC = 0, max_degC = 0, mean_degC = 0, std_degC = 0;
};
struct TempPoint {
  double t_s = 0, degC = 0;
};
struct RecordingScan {
  std::string path, format;
  bool have_info = false;
  DeviceInfo info;
  uint64_t frames = 0;
  double t_first_s = 0, t_last_s = 0;
  TempStats all;                                // every board
  std::vector<TempStats> board;                 // per board index (b1 = 0)
  std::vector<std::vector<TempPoint>> history;  // per board, at most ~kHistoryPoints
  DecodeStats stats;
  double duration_s() const { return t_last_s - t_first_s; }
};
inline constexpr size_t kHistoryPoints = 1000;
// Decodes a recording (any format `rimu decode` reads) once. Errors: cannot
// open, unknown format, a decoder that cannot go on, no frames.
Result<RecordingScan> scanRecording(const std::string& path);

}  // namespace rimu::record
