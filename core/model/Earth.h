// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The Earth the cube sits on, for every engine (the simulator's physics, the
// attitude filter's gravity and Earth-rate compensation, the calibration
// fits): WGS-84 normal gravity (Somigliana), Earth rotation and a local
// geomagnetic field, all expressed in the local NED frame (x north, y east,
// z down).

#include <Eigen/Core>

namespace rimu::model {

struct EarthModel {
  double latitude_deg = 40.85;  // Naples, where the paper's cube was tested
  double height_m = 0;
  double field_uT = 46.0;         // total intensity F
  double inclination_deg = 56.0;  // dip, positive down
  double declination_deg = 0.0;   // magnetic north east of true north

  // WGS-84 Somigliana normal gravity at latitude and height (NIMA TR8350.2),
  // m/s^2, positive; e.g. 9.8024559 at 40.85 deg, h = 0.
  double gravity_mps2() const;
  // Gravity vector in NED: (0, 0, +g).
  Eigen::Vector3d gravity_n() const;
  // Earth rate in NED: omega_e (cos(lat), 0, -sin(lat)), omega_e = 7.292115e-5 rad/s.
  Eigen::Vector3d earthRate_n() const;
  // Magnetic field in NED, microtesla.
  Eigen::Vector3d magneticField_n_uT() const;
};

// WGS-84 constants (NIMA TR8350.2).
inline constexpr double kEarthRate_radps = 7.292115e-5;
inline constexpr double kStandardGravity_mps2 = 9.80665;  // exact (CGPM 1901)

}  // namespace rimu::model
