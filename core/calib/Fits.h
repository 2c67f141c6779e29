// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The calibration fits (docs/calibration.md has every equation and source).
// Each takes a Recording, the poses found in it and the options, writes its
// items into `cal` (per board, by id) and returns the printable report (one
// line per board with the fit and its residuals), or an Error saying what the
// recording lacks ("only 6 static poses, need at least 9 ...").
//
//  fitAccel    multi-position norm calibration (Tedaldi et al., ICRA 2014;
//              Skog & Haendel 2006): bias, scale, non-orthogonality per board
//              so that |f| = g (WGS-84 Somigliana at the latitude) in every pose.
//  fitGyro     bias from the rest poses (minus the Earth rate: the reference's
//              reading, or its vertical part omega_e sin(lat) along the measured
//              up); then, against a reference (stim or bN), the full 3x3
//              least squares y - b = A R_nom^T w_ref over the near-constant
//              rotations, split like fitGyroRates (A = U Q, RQ) into scale,
//              non-orthogonality and the gyro triad's own alignment; refused
//              (naming the body axis) when the rotations do not turn about
//              all three axes.
//  fitAlign    Wahba's problem by SVD (Markley 1988) per board: calibrated
//              specific-force vectors at the poses (and calibrated rate vectors
//              during rotations) against the reference's.
//  fitLatency  cross-correlation of body rates against the reference (integer
//              lag), refined by least squares on the rate derivative.
//  fitThermal  bias against board temperature per axis: polynomial of order
//              1..3 with one offset per pose, from the rest frames.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "calib/Calibration.h"
#include "calib/KnownRates.h"
#include "calib/Recording.h"
#include "common/Result.h"
#include "fusion/Mounting.h"

namespace rimu::calib {

struct FitOptions {
  double latitude_deg = 40.85;  // for g (Somigliana) and the Earth rate
  double height_m = 0;
  // "stim" (the STIM300), "bN" (a master board) or "none".
  std::string reference = "stim";
  fusion::Mounting mounting = fusion::Mounting::defaultCube(6);  // nominal R_bs per board
  Eigen::Matrix3d R_b_stim = Eigen::Matrix3d::Identity();        // STIM300 axes -> body
  int min_poses = 9;
  double min_axis_g = 0.5;  // every axis must see +-0.5 g in some pose
  int thermal_order = 1;
  double min_thermal_span_degC = 2.0;
  double motion_min_dps = 5.0;      // rotation samples for gyro scale / alignment / latency
  double max_ang_acc_radps2 = 0.3;  // gyro scale and alignment: near-constant rates only
  double max_latency_s = 0.25;      // search range of the cross-correlation
};

// WGS-84 normal gravity (Somigliana, NIMA TR8350.2) at latitude and height.
double localGravity(double latitude_deg, double height_m);

Result<std::string> fitAccel(const Recording& r, const std::vector<Pose>& poses,
                             const FitOptions& o, Calibration& cal);
Result<std::string> fitGyro(const Recording& r, const std::vector<Pose>& poses, const FitOptions& o,
                            Calibration& cal);
Result<std::string> fitAlign(const Recording& r, const std::vector<Pose>& poses,
                             const FitOptions& o, Calibration& cal);
Result<std::string> fitLatency(const Recording& r, const FitOptions& o, Calibration& cal);
Result<std::string> fitThermal(const Recording& r, const std::vector<Pose>& poses,
                               const FitOptions& o, Calibration& cal);

// Magnetometer-to-body alignment per board: the affine fit m_k = M r_k + h
// over the static poses (h: hard iron and the reference's offsets), r_k the
// reference field in body axes — the AHRS field (reference stim or none) or
// the master board's field (reference bN, its nominal R_bm); the rotation is
// the proper orthogonal factor of R_bm M (SVD, as Wahba's problem), so a
// symmetric soft iron does not tilt it. Residual: RMS angle between m_k - h
// and M r_k, mrad.
Result<std::string> fitMagAlign(const Recording& r, const std::vector<Pose>& poses,
                                const FitOptions& o, Calibration& cal);

// The turntable procedure of the simulator's `turntable` profile
// (model::turntablePlateaus: x, y, z at +-10, +-50, +-150 deg/s, 10 s each), in
// order. A rates file gives others (KnownRates.h, rimu calibrate --rates).
std::vector<KnownRate> turntableRates();

// Gyro calibration from known rates without a reference (fitGyroRates): the
// bias from the rest poses (as fitGyro with reference none), then per board
// the full matrix A of  y_p - b = A R_nom^T w_p  over the constant-rate
// plateaus (detectPlateaus, matched in order to `rates`: each plateau must
// turn at its rate, within 10 % + 0.5 deg/s on b1, and, when the rate has a
// duration_s, last between half of it and it + 2 s), split A = U Q (RQ
// decomposition: U = diag(1+s) T^-1 upper triangular, Q a rotation) into
// scale, non-orthogonality and the gyro triad's alignment.
Result<std::string> fitGyroRates(const Recording& r, const std::vector<Pose>& poses,
                                 const std::vector<Pose>& plateaus,
                                 const std::vector<KnownRate>& rates, const FitOptions& o,
                                 Calibration& cal);

// Wahba's problem: the rotation R minimising sum w_k |ref_k - R obs_k|^2
// (SVD solution, Markley 1988). Needs two non-parallel pairs.
Result<Eigen::Matrix3d> solveWahba(const std::vector<Eigen::Vector3d>& ref,
                                   const std::vector<Eigen::Vector3d>& obs,
                                   const std::vector<double>& w);

}  // namespace rimu::calib
