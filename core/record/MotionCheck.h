// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Is a "static" record static? (issue 17 item 5). An Allan characterization
// assumes the sensor is at rest; motion or a bump adds to the curve and the
// IEEE 952 fit turns it into K and R with tight intervals. Per channel, the
// record is cut into 1 s windows; the noise floor is the 10th percentile of
// the windows' sample standard deviations (the quiet windows); a window
// moves when its standard deviation exceeds kStd x the floor, or its mean
// differs from the previous window's by more than kStep x the floor (at rest
// the means of two 1 s windows differ by about floor x sqrt(2/n), far below
// one floor). The same idea as the calibration's rest detector (core/calib
// Recording.h: window standard deviation against a limit), with the limit
// taken from the channel's own noise floor instead of a fixed value.
// Rule (docs/recording.md "Static check"): more than kMaxMovingFraction of the
// windows moving, or any window above kBump x the floor, and the record is
// not static: the result says when and how much, and every parameter of the
// channel is marked inconsistent (rimu weights then refuses it).
#include <limits>
#include <string>
#include <vector>

namespace rimu::record {

struct MotionReport {
  int windows = 0, moving = 0;
  double floor = 0;  // 10th-percentile window standard deviation (channel unit)
  double first_t_s = std::numeric_limits<double>::quiet_NaN();  // first moving window
  double worst_t_s = std::numeric_limits<double>::quiet_NaN();
  double worst_ratio = 0;  // largest (std or step) / floor
  bool is_static = true;
  std::string text;  // "" when static; else one line for the user
};

inline constexpr double kMotionStd = 4.0, kMotionStep = 5.0, kMotionBump = 20.0;
inline constexpr double kMaxMovingFraction = 0.01;

// `y` sampled at rate_hz from t0_s (NaN = missing). Fewer than 10 windows:
// not judged (static, windows = what there is).
MotionReport checkMotion(const std::vector<double>& y, double rate_hz, double t0_s);
// The rule on counted windows: sets is_static and text from windows, moving,
// first_t_s and the worst ratio (checkMotion and the streaming
// characterization both judge by it).
void judgeMotion(MotionReport& r);

}  // namespace rimu::record
