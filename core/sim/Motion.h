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
  Eigen::Vector3d w_b_radps = Eigen::Vector3d::Zero();       // angular rate of body w.r.t. NED, body axes
  Eigen::Vector3d dw_b_radps2 = Eigen::Vector3d::Zero();     // its time derivative, body axes
  Eigen::Vector3d a_n_mps2 = Eigen::Vector3d::Zero();        // linear acceleration of the centre, NED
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
// whole profile about the vertical.
Result<std::unique_ptr<MotionProfile>> makeMotionProfile(const std::string& name,
                                                         double initial_heading_deg = 0.0);
std::vector<std::string> motionProfileNames();

// Heading (yaw), pitch, roll in degrees of a body->NED quaternion (ZYX Euler),
// heading in [0, 360).
Eigen::Vector3d headingPitchRoll_deg(const Eigen::Quaterniond& q_nb);

}  // namespace rimu::sim
