// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The channel objects and the document of the `rimu allan --json` output
// (docs/allan-json.md, docs/allan.schema.json), so that a characterization
// session stores its final noise parameters in exactly the format `rimu allan`
// writes and every reader of one reads the other.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "allan/NoiseParams.h"
#include "allan/Types.h"
#include "record/MotionCheck.h"

namespace rimu::record {

struct AllanChannel {
  std::string name;  // b1.gyr.x
  std::string unit;  // the deviation's unit: rad/s, m/s^2
  allan::InputKind kind = allan::InputKind::Rate;
  double rate_hz = 0, t0_s = 0;
  uint64_t samples = 0;
  allan::DevResult dev;
  bool haveParams = false;
  allan::SensorKind sensor = allan::SensorKind::Gyro;
  allan::NoiseParams params;
  std::string paramsError;  // why there are no parameters at all
  std::optional<MotionReport> motion;  // the static check, when it was run
};
// Records the static check; a record that is not static puts its text first
// in the parameters' warning and marks every determined term inconsistent.
void applyMotion(AllanChannel& c, const MotionReport& m);

// The sensor of a channel's sensor part: "gyr"/"dang" -> Gyro,
// "acc"/"dvel"/"incl" -> Accel; false for others (mag, temp, ...).
bool sensorKindOf(const std::string& sensor, allan::SensorKind* kind);
// The same from a whole channel name (b1.gyr.x, stim.dang.z).
enum class ChannelSensor { Gyro, Accel, Other };
ChannelSensor channelSensor(const std::string& name);
const char* inputKindName(allan::InputKind k);  // rate, integrated, increments
std::string devTypeName(allan::DevType t);      // oadev, adev, mdev, hdev

// Fills haveParams / params / paramsError from dev (IEEE 952 fit) by the name's sensor.
void estimateParams(AllanChannel& c);

// {"params", "readout", "not_determined"} of one channel.
nlohmann::json paramsJson(const AllanChannel& c);
// The fit's range, the output filter's region, the goodness-of-fit result
// (docs/allan-json.md "fit"): {"tau_min", "tau_max", "points", "chi2_per_dof",
// "consistent", "warning", "misfits": [...], "filter": {...} or null}.
nlohmann::json fitJson(const allan::NoiseParams& p);
// One entry of "channels".
nlohmann::json channelJson(const AllanChannel& c);
// The whole document.
nlohmann::json allanDocument(const std::string& input, const std::string& format,
                             allan::DevType dev, double confidence, double skip_s,
                             const std::vector<AllanChannel>& channels);

}  // namespace rimu::record
