// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The virtual cube: N boards on a cube, a STIM300 and an AHRS beside it, a
// motion profile, physics and faults, emitting exactly the bytes the firmware
// would (through rimu_protocol.h). Deterministic: same config, options and
// seed give the same bytes.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/Result.h"
#include "sim/Motion.h"
#include "sim/SimConfig.h"

namespace rimu::sim {

struct SimOptions {
  std::string profile = "static";
  double duration_s = 0;       // simulated seconds; <= 0: the profile's natural length (static: 120 s)
  double rate_hz = 125;        // frame rate
  double latitude_deg = kNaN;  // NaN: from the configuration
  uint64_t seed = 1;
  std::vector<std::string> faults;  // e.g. "b3.gyr.z:stuck@600"
  std::vector<std::string> disturbances;  // e.g. "magnet@50+20:30" (sim/Disturbances.h)
};

class Simulator {
 public:
  static Result<std::unique_ptr<Simulator>> create(const SimConfig& cfg, const SimOptions& opt);
  virtual ~Simulator() = default;

  // Appends the wire bytes of everything the device sends with a device time
  // below t_end_s (clamped to the duration). Returns false once the whole
  // duration has been produced.
  virtual bool run(double t_end_s, std::vector<uint8_t>& out) = 0;
  virtual double time_s() const = 0;      // device time of the next frame
  virtual double duration_s() const = 0;
  virtual double rate_hz() const = 0;

  // What the firmware does on commands (used by the virtual device):
  virtual void setStreaming(bool on) = 0;  // off: only DEVICE_INFO once per second
  virtual bool streaming() const = 0;
  virtual Status setRate(double hz) = 0;   // refuses rates the boards cannot run
  virtual void appendDeviceInfo(std::vector<uint8_t>& out) = 0;
  virtual void appendAck(uint8_t cmd_type, uint32_t cmd_seq, uint8_t status, const uint8_t* data,
                         size_t n, std::vector<uint8_t>& out) = 0;

  // Called once per frame with the true kinematics (for --truth).
  virtual void setTruthCallback(std::function<void(double t_s, const Kinematics&)> cb) = 0;
  virtual const SimConfig& config() const = 0;
};

}  // namespace rimu::sim
