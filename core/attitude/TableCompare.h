// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Two tables compared channel against channel (`rimu compare`): an estimate
// against a reference, two recordings, two enclosures. A is the table the
// comparison runs on (its time stamps); B is interpolated at them (angles
// unwrapped, quaternions normalised-lerped), after B's time is shifted by a
// chosen offset. Differences are A - B (AttitudeCompare.h conventions).
//
// Steps, each a call so that a caller can report between them:
//   channelPairs()     which columns are compared (named, or all both have)
//   searchTimeOffset() the cross-correlation offset of B's time (reported,
//                      applied on request)
//   compareTables()    the rows used (time, skip, mask), BROAD's error angles
//                      with the mounting and heading offsets when both tables
//                      have quaternions, and per channel the paper's Tables
//                      5-7 statistics, Figure 15a trends and Table 6 windows.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "attitude/Alignment.h"
#include "attitude/AttitudeCompare.h"
#include "attitude/ColumnTable.h"
#include "common/Result.h"

namespace rimu::attitude {

// Column-name rules (case-insensitive).
bool isAngleColumn(const std::string& name);    // heading, yaw, pitch, roll, *_deg, *[deg]*
bool isHeadingColumn(const std::string& name);  // heading, yaw
// Time, sequence, quaternion and movement-flag columns: not compared by default.
bool isBookkeepingColumn(const std::string& name);
// The time column: t_s, t, time or timestamp; nullptr without one.
const std::vector<double>* timeColumn(const ColumnTable& t);

struct ChannelPair {
  std::string a, b;  // A's column and B's
  std::string label() const { return a == b ? a : a + ":" + b; }
};
// From a list "a,b:c" (A's a against B's a, A's b against B's c), or, when
// list is null, every column both tables have but the bookkeeping ones.
// Errors (a usage error): an empty item, a column a table lacks (named by
// name_a / name_b).
Result<std::vector<ChannelPair>> channelPairs(const ColumnTable& a, const ColumnTable& b,
                                              const std::string* list, const std::string& name_a,
                                              const std::string& name_b);

// The offset [s] to add to B's time so that it matches A, by cross-
// correlation (estimateTimeOffset) of the angular-rate magnitude when both
// tables have quaternions, else of the first pair's channel (unwrapped for
// an angle). `signal` says which.
struct TimeOffsetSearch {
  Result<double> offset_s = Error{"not searched"};
  std::string signal;
};
TimeOffsetSearch searchTimeOffset(const ColumnTable& a, const ColumnTable& b,
                                  const std::vector<ChannelPair>& pairs, double max_lag_s);

struct TableCompareOptions {
  double b_time_offset_s = 0;  // added to B's time stamps
  double skip_s = 0;           // A's first seconds left out
  // Rows where this column (B's at A's times, nearest below; else A's) is
  // non-zero; nullopt: "movement" when either table has it (BROAD's metric).
  std::optional<std::string> mask;
  Eigen::Quaterniond mounting = Eigen::Quaterniond::Identity();  // B compared as q_B (x) q_m
  bool remove_mounting = false;         // estimate q_m and q_h and compare q_h (x) q_B (x) q_m
  bool remove_heading_offset = false;   // remove the constant heading offset
  double window_s = 0;                  // > 0: Table 6 windows per channel
};

struct ChannelComparison {
  ChannelPair pair;
  bool angle = false;
  // The heading offset removed from this channel (remove_heading_offset, a
  // heading column).
  std::optional<double> removed_heading_offset_deg;
  DiffStats diff;
  double trend_a = 0, trend_b = 0;  // units/s (deg/s for angles)
  std::vector<WindowStats> windows;
};

struct TableComparison {
  std::string mask_name;  // empty: no mask
  char mask_from = 0;     // 'A' or 'B'
  bool quaternions = false;
  // With quaternions: the joint mounting / heading estimate (over the rows
  // used), the constant heading offset after it and BROAD's error angles
  // (total, heading, inclination) of q_A (x) q_B^-1.
  Result<JointAlignment> mounting = Error{"no quaternions"};
  double heading_offset_deg = 0;
  DiffStats total, heading, inclination;
  std::vector<ChannelComparison> channels;
  double t_first_s = 0;  // A's first time stamp used (windows count from it)
};
// Errors: a table without a time column; a mask column neither table has
// (a usage error). A failed mounting estimate is no error here: `mounting`
// holds it, nothing is removed, and a caller that asked for remove_mounting
// decides.
Result<TableComparison> compareTables(const ColumnTable& a, const ColumnTable& b,
                                      const std::vector<ChannelPair>& pairs,
                                      const TableCompareOptions& o);

}  // namespace rimu::attitude
