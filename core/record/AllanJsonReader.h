// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The reader of the Allan JSON that record/AllanJson.h writes (`rimu allan
// --json`, `rimu characterize`; docs/allan-json.md), for the catalog, the
// reports and the station: every term's value and interval in SI, the slope
// read-outs, the fit warning and the curve points. Fuzzed
// (tests/fuzz/FuzzAllanJsonReader.cpp).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "allan/NoiseParams.h"
#include "common/Result.h"

namespace rimu::record {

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


}  // namespace rimu::record
