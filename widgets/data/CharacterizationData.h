// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the characterization view shows: one snapshot of an Allan session,
// pulled by the owner from whatever engine runs it (the station's runner over
// core/record/Characterization) and handed to the view. The view never
// computes deviations itself.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "allan/NoiseParams.h"
#include "allan/Types.h"

namespace rimu::widgets {

struct CharacterizationSnapshot {
  enum class Phase { Idle, WaitingForDevice, WarmingUp, Measuring, Done, Failed };
  Phase phase = Phase::Idle;
  std::string error;  // Failed: why
  double data_s = 0, warmup_s = 0, measured_s = 0, duration_s = 0;
  double fraction = 0;     // measured / duration
  double remaining_s = 0;  // device seconds still wanted
  double speed = 1;        // device seconds per wall second lately (ETA = remaining / speed)
  uint64_t frames = 0, missing_frames = 0;
  // Curves, one per channel ("b1.gyr.x"), with their noise parameters (fit).
  // The channels are known before the first curve: during the warm-up (and
  // before the first measured frame) curves and params are empty while
  // channels is not, so a consumer indexes them only below their own size.
  std::vector<std::string> channels;
  std::vector<allan::DevResult> curves;
  std::vector<std::optional<allan::NoiseParams>> params;
  // Temperatures: one sample per recorded step, per board.
  std::vector<double> temp_t_s;
  std::vector<std::vector<double>> temp_degC;  // [board][step]
  std::vector<double> drift_degC_per_min;      // per board, NaN until known
  std::vector<double> settled_degC;            // per board, NaN until settled
  double drift_threshold_degC_per_min = 0.05;
  double band_degC = 1.0;
  std::vector<std::string> warnings;
  // How the warm-up ended: "every board drifts less than ...", "warm-up
  // skipped", "not settled after ... s: measuring anyway", "warm-up detection
  // could not run: ..." (core/record/Characterization.h); "" while warming up.
  std::string warmup_note;
  uint64_t version = 0;  // changes with every new snapshot
};

struct CharacterizationRequest {
  double duration_s = 48 * 3600.0;
  bool skip_warmup = false;
};

}  // namespace rimu::widgets
