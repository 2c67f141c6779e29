// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the magnetometer calibration view shows: one snapshot of every
// magnetometer's collected points, its coverage cells and its latest fit
// (core/attitude/MagCalibration), taken by the station off the UI thread.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "attitude/MagCalibration.h"

namespace rimu::widgets {

struct MagSourceSnapshot {
  std::string name;   // "b1".. (body axes through the board's R_bm) or "ahrs" (its own axes)
  size_t samples = 0;  // points kept for the fit
  // A display subset of the kept points [uT], and the same points corrected
  // with the fit (empty without one).
  std::vector<Eigen::Vector3d> raw_uT, corrected_uT;
  // Hits per coverage cell (attitude::sphereCell: 8 bands equal in z x 16
  // sectors) of the directions from the fit's centre (the points' mean
  // before a fit), and the share of cells hit [%].
  std::array<uint32_t, attitude::kSphereBands * attitude::kSphereSectors> cells{};
  double live_coverage_pct = 0;
  bool have_fit = false;
  attitude::MagCalibration cal;  // valid when have_fit
  std::string error;             // why there is no fit (too few points, degenerate)
};

struct MagCalSnapshot {
  uint64_t version = 0;  // changes with every new snapshot
  std::vector<MagSourceSnapshot> sources;
  attitude::MagCalThresholds thresholds;
};

}  // namespace rimu::widgets
