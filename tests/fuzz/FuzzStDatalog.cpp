// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzzes StDatalogDecoder and checks its chunking invariance: the input fed
// whole and fed in chunks (sizes taken from the first byte) must give the same
// frames, counters and error.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "formats/StDatalogDecoder.h"

namespace {

struct Sink : rimu::FrameSink {
  std::vector<rimu::SensorFrame> frames;
  void onSensorFrame(const rimu::SensorFrame& f) override { frames.push_back(f); }
};

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

bool sameFrames(const std::vector<rimu::SensorFrame>& a, const std::vector<rimu::SensorFrame>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const auto &x = a[i], &y = b[i];
    if (!same(x.t_s, y.t_s) || x.t_us != y.t_us || x.seq != y.seq || x.n_boards != y.n_boards) {
      return false;
    }
    const auto &p = x.boards[0], &q = y.boards[0];
    for (size_t k = 0; k < 3; ++k) {
      if (!same(p.gyr_radps[k], q.gyr_radps[k]) || !same(p.acc_mps2[k], q.acc_mps2[k]) ||
          !same(p.mag_uT[k], q.mag_uT[k])) {
        return false;
      }
    }
    if (!same(p.temp_degC, q.temp_degC) || p.status != q.status) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const size_t chunk = 1 + data[0] % 23;
  data += 1;
  size -= 1;

  rimu::StDatalogDecoder whole, parts;
  Sink a, b;
  whole.feed(data, size, a);
  whole.finish(a);
  for (size_t i = 0; i < size; i += chunk) parts.feed(data + i, std::min(chunk, size - i), b);
  parts.finish(b);

  const auto &s = whole.stats(), &t = parts.stats();
  if (!sameFrames(a.frames, b.frames) || s.frames != t.frames || s.malformed != t.malformed ||
      s.gaps != t.gaps || s.truncated != t.truncated || s.first_problem != t.first_problem ||
      whole.error() != parts.error() || s.frames != a.frames.size()) {
    __builtin_trap();
  }
  // An error means nothing was emitted.
  // Fatal errors emit nothing, except the two judged on the rows (issue #17 item 7): time
  // going backwards and more than 1 % bad rows, which come after the rows before them.
  const std::string& e = whole.error();
  const bool late = e.find("must not go backwards") != std::string::npos ||
                    e.find("data rows are malformed") != std::string::npos;
  if (!e.empty() && !a.frames.empty() && !late) __builtin_trap();
  return 0;
}
