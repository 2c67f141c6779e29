// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the catalog and the reports read: the Allan JSON of `rimu allan
// --json` / `rimu characterize` (docs/allan-json.md) with every term's value
// and interval in SI, the slope read-outs and the curve points; and a scan of
// a recording (duration, DEVICE_INFO, temperature statistics and a thinned
// temperature history). No Qt: plain C++ over core, so the parser is fuzzed
// like every other (tests/fuzz/FuzzAllanImport.cpp).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "allan/NoiseParams.h"
#include "common/Result.h"
#include "protocol/Frames.h"

namespace rimu::catalog {

struct TermValue {
  bool determined = false;
  double value_si = 0, lo_si = 0, hi_si = 0;  // interval at the file's confidence level
  std::string reason;                         // why not determined
  // Allan JSON "source" / "inconsistent" / "note" (issue 18): the value is the
  // slope read-out because the fitted model leaves the data's band there.
  bool from_readout = false, inconsistent = false;
  std::string note;
};
struct TermReadout {
  bool determined = false;
  double value_si = 0, tau_s = 0;  // the slope line's read-out and where it touches
};
struct CurvePoint {
  double tau_s = 0, dev = 0, lo = 0, hi = 0;  // dev in the rate's SI unit
};

struct ChannelResult {
  std::string name;                  // "b1.gyr.x"
  std::string source, sensor, axis;  // "b1", "gyr", "x"
  bool has_params = false;           // a gyroscope or accelerometer channel
  allan::SensorKind kind = allan::SensorKind::Gyro;
  std::string unit;  // of dev: rad/s, m/s^2
  double rate_hz = 0;
  uint64_t samples = 0;
  std::vector<CurvePoint> points;
  std::array<TermValue, allan::kTerms> params{};
  std::array<TermReadout, allan::kTerms> readout{};
  std::string fit_warning;  // Allan JSON "fit.warning": "" when the model holds
  bool isBoard() const;     // source is b<N>
};

struct AllanResult {
  std::string input, format, dev;
  double confidence = 0.683, skip_s = 0;
  std::vector<ChannelResult> channels;
};

// Parses an Allan JSON. Values are taken from "value_si", or from "value" in
// "unit" (the display unit or the SI unit of NoiseParams.h); bounds are
// scaled the same way. Errors name `source`, the JSON path and what was
// expected; nothing is thrown.
Result<AllanResult> parseAllanResult(const std::string& text, const std::string& source);

// "gyr"/"dang" -> Gyro, "acc"/"dvel"/"incl" -> Accel; false for others.
bool sensorKindOf(const std::string& sensor, allan::SensorKind* kind);

// --- Recordings ---------------------------------------------------------------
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

}  // namespace rimu::catalog
