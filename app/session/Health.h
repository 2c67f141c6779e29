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
  // Host Unix time [s] of the newest frame in which the board answered (NaN:
  // none yet): the health panel's "no data since" when the link goes quiet
  // (the device clock stands still then, so rates on device time cannot tell).
  double last_sample_host_s = kNaN;
  // Fault detection (fusion/FaultDetector): sensor axes isolated now (of 9),
  // isolations so far and the latest ("acc.z spike").
  int isolated_axes = 0;
  uint64_t isolations = 0;
  QString last_isolation;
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
  double last_frame_host_s = kNaN;  // host Unix time [s] of the newest sensor frame
  int n_boards = 0;
  std::array<BoardHealth, kMaxBoards> boards{};
  uint64_t stim_samples = 0, ahrs_samples = 0, events = 0;
  QString last_event;
  // Fusion on the pipeline thread: which weights, fused samples, isolations.
  QString weights;       // the table's name; empty: equal weights (no table yet)
  QString fusion_error;  // why the table is not used (empty: it is)
  uint64_t fused_samples = 0, isolation_events = 0;
  // Board calibration (calib::Applier before everything else); empty: none.
  QString calibration;
  int calibrated_boards = 0;  // boards of the device the calibration corrects
  // How far everything after the calibration (live view, fuser, taps) lags
  // the device: the largest board latency the calibration shifts by (0: none
  // or latencies not applied).
  double calibration_delay_s = 0;
  // Recording (app/session/Recorder): host Unix start time, bytes written.
  bool recording = false;
  QString record_dir, record_error;
  double record_start_s = 0;
  uint64_t record_bytes = 0;
  // Replay: position is device_t_s; start and end of the file (device s).
  bool replay = false, replay_paused = false;
  double replay_speed = 1, replay_start_s = kNaN, replay_end_s = kNaN;
};

const char* stateName(HealthSnapshot::State s);

// A flight tester's note: device time (NaN before the first frame), host
// Unix time, text; from_recording when it was read from a replayed session.
struct Annotation {
  double device_t_s = kNaN;
  double host_s = 0;
  QString text;
  bool from_recording = false;
  uint64_t id = 0;     // stable within the session: what edit/delete name
  int64_t event = -1;  // its index in the open recording's events[]; -1: in no open recording
  bool edited = false;
};

}  // namespace rimu::session
