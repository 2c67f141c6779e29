// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzzes CsvDecoder and checks its chunking invariance. The first byte picks
// the options (rate, units, column map) and the chunk size; the rest is the
// file. Fed whole and in chunks, the samples, counters and error must match.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/CsvDecoder.h"

namespace {

struct Sink : rimu::FrameSink {
  std::vector<rimu::ImuSample> samples;
  void onImuSample(const rimu::ImuSample& s) override { samples.push_back(s); }
};

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

bool sameSamples(const std::vector<rimu::ImuSample>& a, const std::vector<rimu::ImuSample>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const auto &x = a[i], &y = b[i];
    if (!same(x.t_s, y.t_s) || x.index != y.index || !same(x.temp_degC, y.temp_degC)) return false;
    for (size_t k = 0; k < 3; ++k) {
      if (!same(x.gyr_radps[k], y.gyr_radps[k]) || !same(x.acc_mps2[k], y.acc_mps2[k]) ||
          !same(x.mag_uT[k], y.mag_uT[k])) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const uint8_t sel = data[0];
  data += 1;
  size -= 1;

  rimu::CsvOptions o;
  if (sel & 1) o.rate_hz = 100;
  if (sel & 2) {
    o.units.time = "ms";
    o.units.gyr = "deg/s";
  }
  if (sel & 4) o.columns = {{"t_s", "time"}, {"gyr_x", "wx"}};
  if (sel & 8) o.single_column_field = "acc_z";
  const size_t chunk = 1 + (sel >> 4);

  rimu::CsvDecoder whole(o), parts(o);
  Sink a, b;
  whole.feed(data, size, a);
  whole.finish(a);
  for (size_t i = 0; i < size; i += chunk) parts.feed(data + i, std::min(chunk, size - i), b);
  parts.finish(b);

  const auto &s = whole.stats(), &t = parts.stats();
  if (!sameSamples(a.samples, b.samples) || s.frames != t.frames || s.malformed != t.malformed ||
      s.gaps != t.gaps || s.truncated != t.truncated || s.first_problem != t.first_problem ||
      whole.error() != parts.error() || whole.ignoredColumns() != parts.ignoredColumns() ||
      s.frames != a.samples.size()) {
    __builtin_trap();
  }
  // Fatal errors emit nothing, except the two judged on the rows (issue #17 item 7): time
  // going backwards and more than 1 % bad rows, which come after the rows before them.
  const std::string& e = whole.error();
  const bool late = e.find("must not go backwards") != std::string::npos ||
                    e.find("data rows are malformed") != std::string::npos;
  if (!e.empty() && !a.samples.empty() && !late) __builtin_trap();
  return 0;
}
