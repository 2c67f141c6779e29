// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Injected sensor faults (`rimu simulate --fault SPEC`).
//
// Grammar:   BOARD[.SENSOR[.AXIS]]:KIND@T_S[+DURATION_S][:VALUE]
//   BOARD     a board id of the configuration (b1, b2, ...)
//   SENSOR    gyr | acc | mag          (absent: all three; not allowed for dropout)
//   AXIS      x | y | z                (absent: all three; board sensor axes)
//   KIND      stuck      the axis repeats the raw value it had at T_S
//             bias-step  VALUE is added from T_S on (deg/s for gyr, mg for acc,
//                        uT for mag: the configuration's display units);
//                        needs SENSOR
//             spike      VALUE is added for one frame at T_S, or for
//                        DURATION_S when given; needs SENSOR
//             noise      the white noise is multiplied by VALUE (>= 0)
//             dropout    the board stops answering: status RIMU_ST_ERROR,
//                        values 0, no fresh bits; BOARD only
//   T_S       seconds of simulated time (0 = simulation start), >= 0
//   DURATION_S  > 0; without it the fault lasts to the end (spike: one frame)
//   VALUE     required for bias-step, spike and noise; refused for stuck and
//             dropout
// Examples: b3.gyr.z:stuck@600  b2.acc.x:bias-step@300:0.2  b1.gyr.y:spike@10:50
//           b1.gyr.y:spike@10+0.5:50  b4:dropout@100+5  b5.acc.z:noise@60:10
//
// Faults act after all noise has been drawn, so the random streams of every
// sensor (including the faulty one) are the same as in a fault-free run.

#include <limits>
#include <string>
#include <vector>

#include "common/Result.h"

namespace rimu::sim {

enum class FaultKind { Stuck, BiasStep, Spike, Noise, Dropout };

struct FaultSpec {
  std::string text;   // the spec as given
  std::string board;  // board id
  int sensor = -1;    // 0 gyr, 1 acc, 2 mag; -1 all
  int axis = -1;      // 0..2; -1 all
  FaultKind kind = FaultKind::Stuck;
  double t_s = 0;
  double duration_s = std::numeric_limits<double>::infinity();  // spike default: one frame
  bool has_duration = false;
  double value = 0;  // display units (deg/s, mg, uT) or the noise factor
};

// Syntax only; the board id is checked by resolveFaults.
Result<FaultSpec> parseFault(const std::string& spec);
// Parses every spec and checks its board id against `board_ids`.
Result<std::vector<FaultSpec>> parseFaults(const std::vector<std::string>& specs,
                                           const std::vector<std::string>& board_ids);

// Value of a fault in SI (rad/s, m/s^2, uT); the noise factor as is.
double faultValueSI(const FaultSpec& f);
const char* faultKindName(FaultKind k);

}  // namespace rimu::sim
