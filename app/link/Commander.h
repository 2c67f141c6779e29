// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The host side of the protocol's commands (docs/protocol.md section 6):
// builds each command packet with the firmware header (rimu_build_command,
// COBS framing), numbers it with the host's own seq, matches the device's ACK
// by (type, seq), and times out commands that get no answer. Weight upload is
// checked twice: the CRC-32 in UPLOAD_WEIGHTS' ACK must be that of the blob,
// and READ_WEIGHTS must return the blob byte for byte.
//
// No Qt: the caller writes the bytes (Source::write) and feeds ACKs from its
// decoder (FrameSink::onAck) and the host time to poll().
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "protocol/Frames.h"

namespace rimu::link {

struct CommandResult {
  uint8_t type = 0;
  uint32_t seq = 0;
  bool ok = false;  // ACK with status OK (and, for weights, verified)
  bool timed_out = false;
  uint8_t status = 0;  // RIMU_ACK_*
  std::vector<uint8_t> data;
  std::string message;  // one line for the user
};

const char* commandName(uint8_t type);  // "GET_INFO", ...
const char* ackStatusName(uint8_t status);

class Commander {
 public:
  using Writer = std::function<void(const std::vector<uint8_t>&)>;
  using Done = std::function<void(const CommandResult&)>;
  explicit Commander(Writer w, double timeout_s = 2.0)
      : write_(std::move(w)), timeout_s_(timeout_s) {}

  // The wire bytes of one command.
  static std::vector<uint8_t> encode(uint8_t type, uint32_t seq, const std::vector<uint8_t>& args);

  uint32_t send(uint8_t type, const std::vector<uint8_t>& args, double now_s, Done done = {});
  void getInfo(double now_s, Done done = {}) {
    send(RIMU_CMD_GET_INFO, {}, now_s, std::move(done));
  }
  void start(double now_s, Done done = {}) { send(RIMU_CMD_START, {}, now_s, std::move(done)); }
  void stop(double now_s, Done done = {}) { send(RIMU_CMD_STOP, {}, now_s, std::move(done)); }
  // Refuses (done with ok = false) a rate outside (0, 4294967] Hz.
  void setRate(double rate_hz, double now_s, Done done = {});
  // UPLOAD_WEIGHTS, CRC check, READ_WEIGHTS, byte comparison; one done at the end.
  void uploadWeights(const std::vector<uint8_t>& blob, double now_s, Done done);

  void onAck(const Ack& a);
  void poll(double now_s);                 // answers "timed out" to commands older than the timeout
  void cancelAll(const std::string& why);  // the link went away
  size_t pending() const { return pending_.size(); }

 private:
  struct Pending {
    uint8_t type;
    uint32_t seq;
    double sent_s;
    Done done;
  };
  Writer write_;
  double timeout_s_;
  uint32_t seq_ = 1;
  std::vector<Pending> pending_;
  double now_s_ = 0;
};

}  // namespace rimu::link
