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

// The constant mounting rotation and the constant heading offset, jointly:
//   q_A ~ q_h (x) q_B (x) q_m,  q_h = Rot(e_z, psi)
// with q_m on the body side and q_h about the earth frame's vertical (z in
// NED and ENU alike: the heading offset of the two reference frames). Both
// maximise J(psi, q_m) = sum (v_i(psi) . q_m)^2, v_i = q_B,i^-1 (x) q_h^-1 (x)
// q_A,i (the quaternion-average criterion of Markley et al. 2007, eq. 12-13,
// sign-free). v_i is linear in (cos psi/2, sin psi/2), so for each psi J is
// maximised over q_m by the top eigenvector of a 4x4 matrix assembled from
// three sums over the data; psi maximises that top eigenvalue (the profile of
// J), found on a 1-degree grid and refined by golden-section search. (This is
// the fixed point alternating least squares -- q_m by the Markley average for
// a given psi, psi by the constrained average for a given q_m -- converges to,
// without its slow convergence when the two are weakly separable.)
// Separable only when B's vertical moves in B's body axes: a rotation about a
// body axis that always points along the vertical is also a rotation about
// the vertical. When the vertical's spread is below min_spread_deg, psi = 0
// and everything is in q_m (as estimateMounting).
struct JointAlignment {
  Eigen::Quaterniond q_m = Eigen::Quaterniond::Identity();  // body side, w >= 0
  Eigen::Quaterniond q_h = Eigen::Quaterniond::Identity();  // about the vertical, w >= 0
  double heading_offset_deg = 0;                            // psi, (-180, 180]
  double angle_deg = 0;                                     // rotation angle of q_m
  Eigen::Vector3d rotvec_deg = Eigen::Vector3d::Zero();     // axis * angle of q_m
  double residual_rms_deg = 0;     // RMS angle of (q_h (x) q_B (x) q_m)^-1 (x) q_A
  double vertical_spread_deg = 0;  // acos sqrt(top eigenvalue of mean u u^T), u = R_B^T e_z
  bool separable = false;          // vertical_spread_deg >= min_spread_deg
  size_t n = 0;
};
// Error as estimateMounting.
Result<JointAlignment> estimateMountingAndHeading(const std::vector<Eigen::Quaterniond>& q_a,
                                                  const std::vector<Eigen::Quaterniond>& q_b,
                                                  double min_spread_deg = 1.0);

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
