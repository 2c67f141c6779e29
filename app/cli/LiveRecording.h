// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The live side of `rimu record` and `rimu characterize --port`: a Qt event
// loop (its QCoreApplication is created here, so commands that need no Qt never
// start one) with a SerialSource on the port, the Recorder writing the session
// directory and the Commander sending GET_INFO, SET_RATE, START and a weight
// upload with read-back on every (re)connection. SIGINT/SIGTERM, the
// duration (host wall-clock seconds) or the caller's tick end it cleanly.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "protocol/Frames.h"

namespace rimu::cli {

struct LiveOptions {
  std::string command;  // "record": messages start "rimu record: "
  std::string port;
  int baud = 115200;
  std::string dir;
  bool resume = false;
  double duration_s = 0;  // host wall-clock seconds; 0: until stopped
  double silence_s = 3;   // data-silence watchdog
  std::optional<double> rate_hz;
  bool start = true;
  std::optional<std::vector<uint8_t>> weights;  // uploaded and read back
  bool quiet = false;
  nlohmann::json configuration = nlohmann::json::object();
  FrameSink* frames = nullptr;             // every decoded frame, resumed ones first
  std::function<bool(double now_s)> tick;  // every 100 ms; true: stop now
  std::string tickStopReason = "done";
};

// The process exit code: 0 after a clean stop, 1 when the port cannot be
// opened or the recording fails (disk full), with one line on stderr.
int runLive(const LiveOptions& opt);

}  // namespace rimu::cli
