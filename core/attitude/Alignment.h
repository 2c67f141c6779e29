// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Alignment of an estimate and a reference before they are compared
// (docs/attitude.md "Comparison"), beside the cross-correlation time offset
// of AttitudeCompare.h:
//
// * estimateMounting: the constant rotation q_m between two aligned
//   quaternion series such that q_A ~ q_B (x) q_m (the convention of
//   `rimu compare --mounting`): the average of q_B^-1 (x) q_A by Markley,
//   Cheng, Crassidis and Oshman, "Averaging Quaternions", J. Guidance,
//   Control and Dynamics 30(4), 2007, eq. 12-13: the eigenvector of the
//   largest eigenvalue of M = sum q_i q_i^T (sign-free, so q and -q agree).
//   That maximiser of sum (q_i . q)^2 is the Wahba solution for the frames
//   the rotations carry (Markley 1988).
//
// * stimTiming: the STIM300's own timing from its datagrams (datasheet
//   TS1524 rev.31 section 5.5; ../shared/docs/research/hardware.md 1.5 and
//   1.7): the sample counter counts the internal 2 kHz samples modulo 256,
//   and the latency field [1 us per LSB] is the time from the sample being
//   digitised and filtered to the trigger, so the sample epoch is
//   t_trigger - latency. A RIMU recording stamps each datagram with the
//   device time of the trigger (core/protocol/RimuDecoder), so the STIM300
//   table's times move by -latency. (The filter group delay, 2.2 ms for the
//   gyro at the 262 Hz filter, comes on top; it is a property of the
//   configuration and not in the datagram.) The counter, unwrapped with the
//   device time's help across gaps, is a second clock: the fit
//   t_device = a + (1 + drift) t_counter gives the device clock's drift
//   against the STIM300 and the jitter of the time stamps (the residuals).

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "common/Result.h"

namespace rimu::attitude {

struct MountingEstimate {
  Eigen::Quaterniond q_m = Eigen::Quaterniond::Identity();  // q_A ~ q_B (x) q_m, w >= 0
  double angle_deg = 0;                                     // rotation angle of q_m
  Eigen::Vector3d rotvec_deg = Eigen::Vector3d::Zero();     // axis * angle
  double residual_rms_deg = 0;  // RMS angle of (q_B (x) q_m)^-1 (x) q_A over the samples
  size_t n = 0;
};
// Pairs with a non-finite quaternion are skipped; Error with fewer than one
// pair or when the sizes differ.
Result<MountingEstimate> estimateMounting(const std::vector<Eigen::Quaterniond>& q_a,
                                          const std::vector<Eigen::Quaterniond>& q_b);

struct StimTimingSample {
  double t_s = 0;        // the time stamp of the datagram (device time in a RIMU recording)
  uint8_t counter = 0;   // the datagram's sample counter
  double latency_s = 0;  // the datagram's latency field
};

struct StimTiming {
  size_t n = 0;
  uint64_t gaps = 0;         // counter steps other than the usual one
  int counter_step = 0;      // the usual step (2000 Hz / datagram rate)
  double latency_mean_s = 0, latency_std_s = 0, latency_min_s = 0, latency_max_s = 0;
  double drift_ppm = 0;      // device clock against the STIM300 counter
  double jitter_rms_s = 0, jitter_max_s = 0;  // residuals of the clock fit
  // Add to the STIM300 table's time stamps to put its samples at their
  // sampling instants: -latency_mean_s.
  double offset_s = 0;
};
// Error with fewer than 3 samples, time stamps that do not increase, or a
// counter that does not move.
Result<StimTiming> stimTiming(const std::vector<StimTimingSample>& s);

}  // namespace rimu::attitude
