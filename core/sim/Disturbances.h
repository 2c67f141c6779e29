// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Disturbances of the cube's environment (`rimu simulate --disturb SPEC`):
// what BROAD's disturbed trials do to a real IMU (Laidig et al. 2021: tapping,
// vibration, a magnet beside the path, a magnet attached to the sensor) plus a
// field that drifts. They act on every sensor of the cube alike (boards,
// STIM300, AHRS) and move nothing: the truth (--truth) is the undisturbed
// motion. A 10 g tap rings the mount by about 0.2 mm; a 1 g vibration at 50 Hz
// moves it by 0.1 mm: below what an attitude can see.
//
// Grammar:   KIND@T_S[+DURATION_S][:VALUE[,VALUE2]]
//   tap         a knock that rings the mount: along the body diagonal
//               (1, 1, 1)/sqrt(3) the velocity v(t) = V e^(-t/10 ms) sin(2 pi
//               100 Hz t), so the acceleration peaks at about VALUE [g] and the
//               cube is at rest again afterwards (no net velocity); sampled at
//               the frame instants, so each frame sees the ring at its own
//               phase, as BROAD's 285 Hz samples see spikes of up to 16 g. With
//               +DURATION_S, VALUE2 taps per second (default 2) over that time.
//   vibration   VALUE amplitude [g] at VALUE2 [Hz] (default 50) along the body
//               diagonal, sampled at the frame instants: above half the frame
//               rate it aliases, as in a MEMS sensor whose digital filter
//               passes it. Needs +DURATION_S.
//   magnet      a magnet beside the path: VALUE [uT] of a fixed field pointing
//               magnetic east (horizontal: the largest heading error), ramped in
//               and out over 2 s. Needs +DURATION_S.
//   attached-magnet  a magnet on the cube: VALUE [uT] along body +x (it turns
//               with the cube, a hard-iron offset). Needs +DURATION_S.
//   field-drift the horizontal field turns by VALUE [deg] about the vertical,
//               linearly over DURATION_S, and stays turned. Needs +DURATION_S.
// Examples: tap@30:8  tap@20+60:6,1  vibration@40+60:0.5,83  magnet@50+20:30
//           attached-magnet@40+60:15  field-drift@0+600:3

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/Result.h"

namespace rimu::sim {

enum class DisturbanceKind { Tap, Vibration, Magnet, AttachedMagnet, FieldDrift };

struct DisturbanceSpec {
  std::string text;
  DisturbanceKind kind = DisturbanceKind::Tap;
  double t_s = 0;
  double duration_s = 0;  // 0: a single tap
  double value = 0;       // g, uT or deg (see above)
  double value2 = 0;      // taps per second or vibration frequency [Hz]
};

Result<DisturbanceSpec> parseDisturbance(const std::string& spec);
Result<std::vector<DisturbanceSpec>> parseDisturbances(const std::vector<std::string>& specs);

// Adds the disturbances at the frame instant t_s to the physical inputs:
// specific force f_b [m/s^2] and field m_b [uT] in body axes; C_bn turns NED
// vectors into body axes.
class Disturbances {
 public:
  explicit Disturbances(std::vector<DisturbanceSpec> specs) : specs_(std::move(specs)) {}
  bool empty() const { return specs_.empty(); }
  void apply(double t_s, const Eigen::Matrix3d& C_bn, Eigen::Vector3d& f_b,
             Eigen::Vector3d& m_b_uT) const;
  // The earth field in NED after the drifts active at t_s (for a field m_n).
  Eigen::Vector3d driftedField(double t_s, const Eigen::Vector3d& m_n) const;

 private:
  std::vector<DisturbanceSpec> specs_;
};

}  // namespace rimu::sim
