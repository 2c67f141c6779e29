// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Mounting geometry of the redundant IMU: for every board the rotation from
// its accelerometer/gyro axes to the body frame (a signed permutation on the
// nominal cube, a general rotation once misalignment is calibrated), a
// separate rotation for its magnetometer (on the SensorTile the LSM303AGR
// axes are swapped relative to the LSM6DSM: det -1), and its position (lever
// arm) from the body origin. Body frame: x forward, y right, z down, origin at
// the cube centre (docs/fusion.md). A measurement in sensor axes is
// y_s = R_bs^T v_b; fusion maps it back with v_b = R_bs y_s.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/Result.h"
#include "protocol/Frames.h"

namespace rimu::fusion {

struct BoardMounting {
  std::string id;      // "b1" ...
  std::string serial;  // from DEVICE_INFO or the mounting file, may be empty
  std::string face;    // "+X", "-X", "+Y", "-Y", "+Z", "-Z" or "" (general)
  Eigen::Matrix3d R_bs = Eigen::Matrix3d::Identity();  // acc/gyro axes -> body
  Eigen::Matrix3d R_bm = Eigen::Matrix3d::Identity();  // magnetometer axes -> body
  Eigen::Vector3d r_m = Eigen::Vector3d::Zero();       // position in body axes [m]
};

struct Mounting {
  std::vector<BoardMounting> boards;

  // The reference cube: boards on the faces in DEVICE_INFO order, 27 mm from
  // the centre, R_bs per docs/sim-config.md (hardware notes 3.1), the
  // SensorTile magnetometer swap.
  static Mounting defaultCube(int n_boards = 6);
  // From DEVICE_INFO faces (unknown faces: an Error naming the board).
  static Result<Mounting> fromDeviceInfo(const DeviceInfo& info);
  // Documented JSON (docs/fusion.md); errors name the JSON path.
  static Result<Mounting> parse(const std::string& json_text);
  std::string toJson() const;

  // For a signed-permutation mounting: which sensor axis (0..2) of board b
  // measures body axis k, and its sign. Error if R_bs is not a signed
  // permutation (then fusion uses the full rotation).
  Result<std::pair<int, int>> sensorAxisFor(size_t board, int body_axis) const;
  // The same for the magnetometer's axes (R_bm).
  Result<std::pair<int, int>> magAxisFor(size_t board, int body_axis) const;
  // Index of the board with this id, or -1.
  int indexOf(const std::string& id) const;
};

// The nominal mounting of one board on a cube face ("+X" ... "-Z", "none" or
// "" = identity at the centre); an Error for any other name.
Result<BoardMounting> faceMounting(const std::string& face);
// Whether every entry of R is 0 or +-1 (within 1e-9) with one nonzero per row
// and column.
bool isSignedPermutation(const Eigen::Matrix3d& R);
// Row k of a signed permutation: the column holding the nonzero and its sign.
Result<std::pair<int, int>> signedPermutationAxis(const Eigen::Matrix3d& R, int body_axis);
// The SensorTile magnetometer swap (hardware.md 2.4): mag_x = acc_y, mag_y = acc_x.
Eigen::Matrix3d sensorTileMagSwap();

}  // namespace rimu::fusion
