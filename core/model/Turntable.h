// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The turntable calibration procedure as data (docs/calibration.md "Known
// turntable rates"): the simulator's turntable profile scripts it, and the
// gyro calibration without a reference (rimu calibrate gyro --turntable)
// expects it. For body x, then y, then z: 5 s rest before the first ramp, then
// each plateau with a 1 s ramp up, 10 s at the rate, 1 s ramp down, 5 s rest.
#include <vector>

namespace rimu::model {

struct TurntablePlateau {
  int axis = 0;  // 0 = body x, 1 = y, 2 = z
  double rate_dps = 0;
};
// 18 entries, in script order: x, y, z, each at +10, -10, +50, -50, +150,
// -150 deg/s (each +/- pair returns the table to its start pose).
std::vector<TurntablePlateau> turntablePlateaus();
inline constexpr double kTurntableLead_s = 5.0;  // rest before the first ramp
inline constexpr double kTurntableRamp_s = 1.0;
inline constexpr double kTurntablePlateau_s = 10.0;
inline constexpr double kTurntableRest_s = 5.0;

}  // namespace rimu::model
