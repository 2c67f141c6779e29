// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the attitude view shows and what it asks for: a snapshot of the
// station's attitude engine (app/station/AttitudeRunner: the ESKF of
// core/attitude on the chosen source against the AHRS of the stream) and
// the request that configures it. Angles in degrees here (display units:
// the runner converts at its edge), times in device seconds.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "attitude/AttitudeCompare.h"

namespace rimu::widgets {

inline constexpr double kNoAngle = std::numeric_limits<double>::quiet_NaN();

struct AttitudeRequest {
  // "fused" (the weights view's table, else equal weights), "bN", "stim".
  std::string source = "fused";
  double latitude_deg = kNoAngle;  // NaN: unknown (no Earth rate)
  double declination_deg = 0;      // east positive
  double window_s = 60;            // the windowed statistics (Table 6 of the paper)
  double plot_span_s = 300;        // time the plots show (newest), 0 = all kept
  // Align the reference's time to the estimate's before comparing: its
  // delay estimated by cross-correlation of the angle rates (as
  // `rimu compare --align`), re-estimated every few seconds while moving.
  bool align_time = true;
};

// The replayed recording smoothed offline (AttitudeRunner::smoothReplay): the
// primary source's filter online and the RTS smoother (rimu attitude
// --smooth) over the whole file, each against the file's AHRS at the same lag.
struct SmoothedReplay {
  enum State { None, Running, Done, Failed } state = None;
  std::string file;                                         // the recording
  std::string message;                                      // Failed: why
  size_t pairs = 0;                                         // AHRS samples compared
  std::array<attitude::DiffStats, 3> online{}, smoothed{};  // heading, pitch, roll
};

struct AttitudeSnapshot {
  uint64_t version = 0;
  bool replay = false;  // the session replays a file: smoothing it is offered
  SmoothedReplay smoothed;
  std::string source;                // the primary estimate's source
  std::vector<std::string> sources;  // what the source selector offers
  bool fused = false;                // the primary source is the fused cube
  // fused: the weight table's name as the device panel shows it (e.g.
  // "weights view table (inverse-variance)"); empty: equal weights.
  std::string weights;
  std::string mag_cal;  // the loaded magnetometer calibration, empty = none
  std::string error;    // filters that could not be made, empty = none
  bool have_data = false, have_ahrs = false, initialised = false;
  bool source_missing = false;  // the chosen source is not in the stream
  double t_s = kNoAngle;        // newest device time
  // The newest estimate and reference: heading, pitch, roll [deg]; NaN = none.
  std::array<double, 3> est_deg{kNoAngle, kNoAngle, kNoAngle},
      ref_deg{kNoAngle, kNoAngle, kNoAngle};
  std::array<double, 3> bias_dps{kNoAngle, kNoAngle, kNoAngle};
  // Time series over the plot span (decimated): the estimate and the
  // reference at the reference's time stamps, and their difference (heading
  // wrapped to +-180 deg).
  std::vector<double> plot_t_s;
  std::array<std::vector<double>, 3> plot_est_deg, plot_ref_deg, plot_diff_deg;
  // Statistics of estimate - reference over everything kept.
  double kept_s = 0;  // the time span the statistics cover
  std::array<attitude::DiffStats, 3> stats{};
  std::array<double, 3> trend_est_mdegps{kNoAngle, kNoAngle, kNoAngle},
      trend_ref_mdegps{kNoAngle, kNoAngle, kNoAngle};
  double heading_offset_deg =
      kNoAngle;  // constant heading offset (circular mean of the difference)
  // Time alignment: the reference's delay behind the estimate [s] applied
  // to the comparison (NaN: none), and how it was found or why not.
  bool align_time = true;
  double ref_delay_s = kNoAngle;
  std::string align_note;
  double window_s = 60;
  std::array<std::vector<attitude::WindowStats>, 3> windows;
  // Distribution comparison: the same reference against the weighted-fused
  // ESKF, the simple-mean fused ESKF and the best single board's ESKF.
  struct Distribution {
    enum Kind { Weighted, Mean, BestBoard } kind = Mean;
    std::array<attitude::DiffStats, 3> stats{};
    std::array<std::vector<double>, 3> density_pct;  // share of samples per bin [%]
  };
  std::array<std::vector<double>, 3> bin_center_deg;
  std::vector<Distribution> distributions;
  // The best single board and why: by the weights table's gyro white noise
  // N (best_arw_deg_rth, a priori) or, without a table, by the lowest heading
  // RMSE against the reference so far (a posteriori).
  std::string best_board;
  bool best_by_noise = false;
  double best_arw_deg_rth = kNoAngle;
};

}  // namespace rimu::widgets
