// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the health panel shows: the link's state, the decoder's counters,
// per-board sample and error counts and temperatures. A copy, taken by the
// UI on its tick (Session::health()).
#include <QString>
#include <array>
#include <cmath>
#include <cstdint>

#include "protocol/Frames.h"

namespace rimu::session {

struct BoardHealth {
  uint64_t samples = 0;  // frames in which the board answered
  uint64_t errors = 0;   // frames in which it reported an error (RIMU_ST_ERROR)
  bool error_now = false;
  double temp_degC = kNaN;
};

struct HealthSnapshot {
  enum State { Idle, Connecting, Streaming, Finished, Failed };
  State state = Idle;
  QString source;   // what we are connected to
  QString message;  // the latest state message (one line)
  uint64_t bytes = 0;
  bool have_info = false;
  DeviceInfo info;
  DecodeStats stats;  // the decoder's, as of the last chunk
  double device_t_s = kNaN;
  int n_boards = 0;
  std::array<BoardHealth, kMaxBoards> boards{};
  uint64_t stim_samples = 0, ahrs_samples = 0, events = 0;
  QString last_event;
};

const char* stateName(HealthSnapshot::State s);

}  // namespace rimu::session
