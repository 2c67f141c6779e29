// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Comparison of an attitude (or any channel) against a reference
// (docs/attitude.md): the paper's Tables 6-7 (RMSE, mean, STD of the
// differences; mean and STD per window), Figure 15a (linear trend of each
// system), BROAD's error-quaternion decomposition (Laidig et al. 2021,
// broad_utils.py: total 2 acos|w|, heading 2 atan|z/w|, inclination
// 2 acos sqrt(w^2 + z^2) of q_e = q_a (x) q_b^-1, the earth frame's vertical
// being z in NED and ENU alike), and the alignment before any comparison:
// time offset by cross-correlation, a constant heading offset (reported,
// optionally removed) and a constant mounting rotation.
//
// Conventions: a difference is A - B; angles in degrees at this API (the
// tables print degrees); heading differences wrapped to (-180, 180].

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "attitude/ColumnTable.h"
#include "common/Result.h"

namespace rimu::attitude {

struct DiffStats {
  size_t n = 0;
  double rmse = 0, mean = 0, std = 0, max_abs = 0;
};
// Statistics of the finite values.
DiffStats diffStats(const std::vector<double>& d);

// Wraps degrees to (-180, 180].
double wrap180(double deg);
// Removes 360-degree jumps (consecutive differences wrapped).
std::vector<double> unwrapDeg(const std::vector<double>& deg);

// Least-squares slope of v over t [v units per s] over the finite values; NaN
// with fewer than 2 points.
double linearTrend(const std::vector<double>& t, const std::vector<double>& v);

struct WindowStats {
  double t0_s = 0, t1_s = 0;
  DiffStats a, b, d;  // A's values, B's values, A - B (mean and std are what Table 6 prints)
};
// Consecutive windows of window_s seconds from the first time; a last
// partial window is kept if it has at least half the length.
std::vector<WindowStats> windowStats(const std::vector<double>& t, const std::vector<double>& a,
                                     const std::vector<double>& b, const std::vector<double>& d,
                                     double window_s);

// Linear interpolation of (ts, vs) at t (NaN outside [ts.front(), ts.back()]
// or next to a NaN); ts increasing. For angles pass unwrapped values.
std::vector<double> interpolate(const std::vector<double>& ts, const std::vector<double>& vs,
                                const std::vector<double>& t);
// Normalised linear interpolation of quaternions (sign aligned) at t.
std::vector<Eigen::Quaterniond> interpolateQuat(const std::vector<double>& ts,
                                                const std::vector<Eigen::Quaterniond>& qs,
                                                const std::vector<double>& t);

struct ErrorAngles {
  double total_deg = 0, heading_deg = 0, inclination_deg = 0;
  double heading_signed_deg = 0;  // 2 atan2(z, w) wrapped: the sign of the heading error
};
ErrorAngles errorAngles(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b);

// Time offset [s] to add to B's time stamps so that b matches a, by
// cross-correlation of the mean-removed signals on a grid of step dt_s
// (the median step of ta if 0) over lags up to max_lag_s, refined by a
// parabola through the peak. Error when the signals do not overlap or are flat.
Result<double> estimateTimeOffset(const std::vector<double>& ta, const std::vector<double>& a,
                                  const std::vector<double>& tb, const std::vector<double>& b,
                                  double max_lag_s, double dt_s = 0);

// Circular mean [deg] of angles in degrees (finite values).
double circularMeanDeg(const std::vector<double>& deg);

// Angular-rate magnitude [deg/s] of a quaternion series (central differences).
std::vector<double> rateMagnitude(const std::vector<double>& t,
                                  const std::vector<Eigen::Quaterniond>& q);

// Quaternion columns qw,qx,qy,qz of a table (Error names the missing one).
Result<std::vector<Eigen::Quaterniond>> quaternionsOf(const ColumnTable& t);

}  // namespace rimu::attitude
