// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The simulated firmware: a Simulator plus the command side of the protocol
// (docs/protocol.md section 6) — start/stop, rate, weight upload with
// read-back, a virtual microSD card with one log, clock sync. Used by
// `rimu simulate --pty`, by the in-process demo device and by tests. Not
// thread-safe: one thread calls receive() and produce().

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "protocol/RimuDecoder.h"
#include "sim/Simulator.h"

namespace rimu::sim {

class VirtualDevice {
 public:
  VirtualDevice(std::unique_ptr<Simulator> sim, SimConfig cfg, SimOptions opt);

  // Bytes from the host; commands are answered in the next produce().
  void receive(const uint8_t* p, size_t n);
  // Everything the device sends with a device time below t_end_s (answers to
  // commands first). Returns false when the simulated duration is over.
  bool produce(double t_end_s, std::vector<uint8_t>& out);
  double time_s() const { return sim_->time_s(); }
  Simulator& simulator() { return *sim_; }

  const std::vector<uint8_t>& storedWeights() const { return weights_; }
  uint64_t commandsAnswered() const { return answered_; }
  uint64_t commandErrors() const {
    return decoder_.stats().crc_errors + decoder_.stats().malformed;
  }

  // The virtual microSD card holds one log: the first kLogSeconds of a static
  // run of the same cube (seed + 1000), as the firmware would have written it.
  static constexpr double kLogSeconds = 10.0;
  static constexpr const char* kLogName = "RIMU0001.BIN";

 private:
  void handle(const Command& c, std::vector<uint8_t>& out);
  const std::vector<uint8_t>& log();

  std::unique_ptr<Simulator> sim_;
  SimConfig cfg_;
  SimOptions opt_;
  RimuDecoder decoder_;
  std::vector<Command> pending_;
  std::vector<uint8_t> weights_;
  std::vector<uint8_t> log_;
  bool logBuilt_ = false;
  uint64_t answered_ = 0;
};

}  // namespace rimu::sim
