// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzzes the calibration file reader (core/calib/Calibration.h): any input
// gives a calibration or one Error line, never a crash; an accepted file
// round-trips exactly through toJson, and its Applier and firmware header
// work on it.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "calib/Calibration.h"
#include "fusion/Mounting.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rimu;
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto c = calib::parseCalibration(text);
  if (!c) {
    const std::string& m = c.error().message;
    if (m.empty() || m.find('\n') != std::string::npos) std::abort();
    return 0;
  }
  const std::string j = calib::toJson(*c);
  auto back = calib::parseCalibration(j);
  // (Compared as text: unknown temperatures and latitude are NaN, and NaN != NaN.)
  if (!back || calib::toJson(*back) != j) std::abort();
  if (calib::toCHeader(*c).empty()) std::abort();
  struct Null : FrameSink {
  } null;
  calib::Applier ap(*c, fusion::Mounting::defaultCube(kMaxBoards), &null);
  SensorFrame f;
  f.n_boards = kMaxBoards;
  for (auto& b : f.boards) {
    b.acc_mps2 = {0.1, -9.8, 0.3};
    b.gyr_radps = {0.01, 0.02, -0.03};
    b.temp_degC = 40;
  }
  // A few frames and the end: the latency shift holds and releases them.
  for (int i = 0; i < 4; ++i) {
    f.t_s = 0.008 * i;
    ap.onSensorFrame(f);
    ap.onStimSample(StimSample{});
  }
  ap.finish();
  return 0;
}
