// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Magnetometer calibration: ellipsoid least squares after Q. Li and J. G.
// Griffiths, "Least squares ellipsoid specific fitting", Proc. Geometric
// Modeling and Processing 2004, pp. 335-340 (doi:10.1109/GMAP.2004.1290055).
//
// The raw field lies on an ellipsoid m_raw = A m + h (soft iron A, hard iron
// h). The fit finds the quadric v = (a b c f g h p q r d),
//   a x^2 + b y^2 + c z^2 + 2f yz + 2g xz + 2h xy + 2p x + 2q y + 2r z + d = 0,
// minimising |D v|^2 under the ellipsoid constraint 4J - I^2 = 1 (k = 4; Li &
// Griffiths eq. 6-14: a generalised eigenproblem on the 6x6 Schur complement,
// the eigenvector of the only positive eigenvalue). With M the 3x3 quadratic
// part and u the linear part, the centre is h = -M^-1 u; the corrected field
//   m = W (m_raw - h),  W = F * sqrtm(M / k'),  k' = h^T M h - d,
// lies on a sphere of radius F, F = the geometric mean of the semi-axes
// (so the volume is kept and the field magnitude is the local field).
//
// Quality: fit error = RMS(|m| - F) / F in %; sphere coverage = share of the
// 8 x 16 equal-area cells of the unit sphere (8 bands equal in z, 16 sectors)
// that hold at least one corrected direction; the largest gap = the largest
// angle from any cell centre to the nearest sample direction.
// Coverage counts directions the field actually visited, so it needs the
// directions resolved: the corrected samples scatter about the sphere by the
// fit residual, RMS(|m| - F), in every direction alike (isotropic noise), so
// one direction is known to atan(residual / F), the direction noise. A cube
// that never turned gives a blob of noise, which the ellipsoid fit turns into
// a tiny "sphere" through it (field ~0.5 uT, residual ~40 %: every direction
// and none); above max_direction_noise_deg the coverage is 0 % and the gap
// 180 deg, with the reason in the verdict (issue #17 item 6).
// Thresholds (MagCalThresholds) give pass/fail with the reason.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/Result.h"

namespace rimu::attitude {

struct MagCalThresholds {
  double max_fit_error_pct = 2.0;  // residual of a good consumer-MEMS calibration is ~0.5-2 %
  double min_coverage_pct = 50.0;  // half the sphere's cells: rotations about >= 2 axes
  double max_gap_deg = 60.0;       // no unvisited cap wider than this
  // Directions count as visited only when one is known this well (a residual
  // of 8.7 % of the field; a good fit has 0.5-2 %).
  double max_direction_noise_deg = 5.0;
  // The geomagnetic field is 22-67 uT over the Earth (WMM2020 report, fig. 19);
  // outside that range the sensor scale or the environment is wrong.
  double min_field_uT = 20.0;
  double max_field_uT = 70.0;
  size_t min_samples = 100;
};

struct MagCalibration {
  Eigen::Vector3d hard_iron_uT = Eigen::Vector3d::Zero();
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();  // m = soft_iron (raw - hard_iron)
  double field_uT = 0;                                      // radius of the corrected sphere
  // Quality (NaN when unknown, e.g. read from a file without them).
  double fit_error_pct = 0, coverage_pct = 0, max_gap_deg = 0;
  double direction_noise_deg = 0;  // atan(RMS residual / F): how well one direction is known
  bool directions_resolved = true;  // direction_noise_deg <= the threshold: coverage means something
  size_t samples = 0;
  bool pass = false;
  std::string verdict;  // "pass", or the failed checks

  Eigen::Vector3d apply(const Eigen::Vector3d& raw_uT) const {
    return soft_iron * (raw_uT - hard_iron_uT);
  }
  // JSON: {"hard_iron_uT":[x,y,z], "soft_iron":[[..],[..],[..]], "field_uT":F,
  //  "fit_error_pct":.., "coverage_pct":.., "max_gap_deg":.., "samples":N, "pass":b}
  std::string toJson() const;
  // Reads toJson()'s layout; only hard_iron_uT and soft_iron are required.
  // Errors name the key and what was expected.
  static Result<MagCalibration> fromJson(const std::string& text);
};

// Fits raw samples (uT; NaN rows skipped). Error: too few samples, or the
// points do not determine an ellipsoid (degenerate / not positive definite).
Result<MagCalibration> fitMagCalibration(const std::vector<Eigen::Vector3d>& raw_uT,
                                         const MagCalThresholds& th = {});

// The cell (band * 16 + sector, 0..127) of a unit direction on the 8x16 grid
// that sphereCoverage counts: bands equal in z from -1, sectors in azimuth
// from +x towards +y (the station's coverage map draws these cells).
inline constexpr int kSphereBands = 8, kSphereSectors = 16;
int sphereCell(const Eigen::Vector3d& dir);

// Coverage [%] and largest gap [deg] of unit directions on the 8x16 grid.
void sphereCoverage(const std::vector<Eigen::Vector3d>& dirs, double* coverage_pct,
                    double* max_gap_deg);

}  // namespace rimu::attitude
