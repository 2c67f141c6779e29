// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Motion profiles of the simulated cube. One mechanism for all: a profile is
// a smooth function of time giving the body attitude q_nb (body -> NED; body
// frame x forward, y right, z down) and the linear acceleration of the cube
// centre in NED. Angular rate and angular acceleration are derived from q_nb
// by the profile (analytically where it can, otherwise by central
// differences), so truth, gyros and lever-arm terms are consistent.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "common/Result.h"

namespace rimu::sim {

struct Kinematics {
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  // body -> NED
  Eigen::Vector3d w_b_radps =
      Eigen::Vector3d::Zero();  // angular rate of body w.r.t. NED, body axes
  Eigen::Vector3d dw_b_radps2 = Eigen::Vector3d::Zero();  // its time derivative, body axes
  Eigen::Vector3d a_n_mps2 = Eigen::Vector3d::Zero();     // linear acceleration of the centre, NED
};

class MotionProfile {
 public:
  virtual ~MotionProfile() = default;
  virtual std::string name() const = 0;
  // The length of the profile's own script; after it the cube stays at rest
  // in its final pose. 0 for `static` (any duration).
  virtual double naturalDuration_s() const = 0;
  // Kinematics at time t (t = 0 at the start of the simulation). Must be
  // deterministic and cheap (called once per frame).
  virtual Kinematics at(double t_s) const = 0;
};

// "static", "turntable", "tumble", "flight". initial_heading_deg turns the
// whole profile about the vertical. An unknown name gives an Error listing the
// known ones.
//
// All profiles are built from one mechanism: a script of segments, each a
// rotation about an axis fixed in the body with a trapezoidal rate whose
// ramps are quintic smoothsteps (10x^3 - 15x^4 + 6x^5), so the rate and the
// angular acceleration are continuous everywhere; rate, angular acceleration
// and attitude are analytic (no numerical differentiation). A rest is a
// segment with zero rate. Optional small-angle wobble is composed on the
// body side, again with analytic rate and angular acceleration.
//
// static: level at the initial heading, all rates and accelerations zero.
//
// turntable (311 s): 5 s rest, then for body axis x, then y, then z, the six
// plateaus of model::turntablePlateaus() in order (+10, -10, +50, -50, +150,
// -150 deg/s), each: 1 s ramp up, 10 s plateau, 1 s ramp down, 5 s rest.
// Each +/- pair cancels, so the cube is back at its start pose after every
// pair. The peak angular acceleration is 150 deg/s * 1.875 / 1 s.
//
// tumble (multi-position calibration): 10 s rest at each pose of
// tumblePoses_hpr_deg() in order, then back to the first pose (level) for a
// final 10 s rest. Between poses the cube turns about the fixed body axis of
// the relative rotation, over max(3 s, 2 * angle / 80 deg/s), so the peak
// rate is at most 80 deg/s.
//
// flight (a small drone flight, after the paper's Figure 17): rest on the
// ground; take-off (vertical acceleration 2 m/s^2 up, climb, stop, ~7.5 m);
// hover with a sum-of-sinusoids wobble (< 3 deg per axis); heading +90 and
// back at 10 deg/s; slow pitch and roll manoeuvres (10 deg tilt at 10 deg/s:
// fly out, stop, fly back, stop); fast heading turns (+-180 deg at 90 deg/s,
// +-360 deg at 180 deg/s); fast pitch (20 deg tilts at 90 deg/s) and roll
// (30 deg tilts at 150 deg/s) manoeuvres; landing (mirror of the take-off);
// rest. The horizontal acceleration is the drone's: the thrust is along body
// -z (of the scripted attitude, wobble excluded) and balances gravity plus the
// scripted vertical acceleration, so a tilt accelerates the drone the way it
// leans (a = g0 tan(tilt) in level flight, g0 = model::kStandardGravity_mps2).
// Every manoeuvre is mirrored, so the velocity ends at zero and the drone
// lands where it took off. 136 s in all; peak rate ~185 deg/s (with wobble),
// peak angular acceleration ~34 rad/s^2, peak specific force ~1.2 g.
Result<std::unique_ptr<MotionProfile>> makeMotionProfile(const std::string& name,
                                                         double initial_heading_deg = 0.0);
std::vector<std::string> motionProfileNames();

// The documented tumble poses as (heading, pitch, roll) in degrees, ZYX Euler,
// before the initial heading is applied (21 poses, 293 s in all):
//   0 (0, 0, 0) level, +z down    1 (0, 0, 45)     2 (0, 0, 90) +y down
//   3 (0, 0, 135)                 4 (0, 0, 180) +z up
//   5 (0, 0, -135)                6 (0, 0, -90) +y up    7 (0, 0, -45)
//   8 (0, 45, 0)                  9 (0, 90, 0) +x up
//  10 (0, -45, 0)                11 (0, -90, 0) +x down
//  12 (0, -35.26, 45) body (1,1,1) down  13 (0, 35.26, -135) body (-1,-1,-1) down
//  14 (0, -45, 90) body (1,1,0) down     15 (0, 45, -90) body (-1,-1,0) down
//  16 (0, 45, 90) body (-1,1,0) down     17 (0, -45, -90) body (1,-1,0) down
//  18 (0, -35.26, -45) body (1,-1,1) down  19 (0, 35.26, 135) body (-1,1,-1) down
//  20 (90, 0, 0) level, heading 90; then back to pose 0.
// (Poses 14-19 were added for the accelerometer calibration, docs/calibration.md:
// they couple body x and y.)
// (35.26 deg = atan(1/sqrt(2)).)
std::vector<Eigen::Vector3d> tumblePoses_hpr_deg();
inline constexpr double kTumbleRest_s = 10.0;

// Quaternion of ZYX Euler angles in degrees: Rz(heading) Ry(pitch) Rx(roll).
Eigen::Quaterniond quaternionFromHpr_deg(double heading_deg, double pitch_deg, double roll_deg);

// Heading (yaw), pitch, roll in degrees of a body->NED quaternion (ZYX Euler),
// heading in [0, 360).
Eigen::Vector3d headingPitchRoll_deg(const Eigen::Quaterniond& q_nb);

}  // namespace rimu::sim
