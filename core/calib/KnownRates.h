// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Known turntable rates for the gyro calibration without a reference
// (fitGyroRates, `rimu calibrate gyro INPUT --rates FILE`): one constant-rate
// plateau per entry, body axes, in the order the procedure turns.
//
// The rates file (docs/file-formats.md "Known rates"): UTF-8/ASCII text, a
// '#' starts a comment (to the end of the line), blank lines are skipped,
// LF or CRLF. The first other line is the header, exactly
//   wx_dps,wy_dps,wz_dps            or   wx_dps,wy_dps,wz_dps,duration_s
// then one row per plateau with as many comma-separated numbers (spaces
// around a number are allowed): the body rate in deg/s (each component in
// [-2000, 2000], the largest gyro range of the LSM6DSM, not all zero) and
// optionally the plateau's nominal length in seconds, (0, 86400].
// Errors say the line and column, what was found and what was expected.

#include <string>
#include <vector>

#include "common/Result.h"
#include "protocol/Frames.h"

namespace rimu::calib {

struct KnownRate {
  Vec3 w_dps{};              // body axes, deg/s
  double duration_s = kNaN;  // nominal plateau length (NaN: not given)
  bool operator==(const KnownRate& o) const {
    return w_dps == o.w_dps &&
           (duration_s == o.duration_s || (duration_s != duration_s && o.duration_s != o.duration_s));
  }
};

inline constexpr double kMaxKnownRate_dps = 2000;
inline constexpr double kMaxPlateau_s = 86400;
inline constexpr size_t kMaxKnownRates = 10000;

// The file's text -> the plateaus (at least one). Error: "line L, column C:
// ..." (or "line L: ..." for a whole line), one line.
Result<std::vector<KnownRate>> parseKnownRates(const std::string& text);
// The file again: with the duration_s column when every rate has a
// duration, else without (numbers exact, %.17g), so that
// parseKnownRates(formatKnownRates(x)) == x for whatever parseKnownRates gave.
std::string formatKnownRates(const std::vector<KnownRate>& rates);

}  // namespace rimu::calib
