// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The reference cube (paper Sec. 2; ../shared/docs/research/hardware.md 3.1):
// six SensorTile boards, one on each face of a 5 cm cube, each with its
// sensor z axis outward. One table of the faces for the fusion's mounting,
// the simulator's default boards, DEVICE_INFO face codes and the catalog.
// Body frame: x forward, y right, z down.
#include <cstdint>
#include <string>

#include "protocol/rimu_protocol.h"

namespace rimu::model {

struct CubeFace {
  const char* name;  // "+X" ... "-Z"
  std::uint8_t code;  // RIMU_FACE_* of DEVICE_INFO
  double R_bs[3][3];  // sensor -> body rotation, rows (hardware.md 3.1)
  double normal[3];   // outward unit normal in body axes
};

// In DEVICE_INFO order: b1 on +X ... b6 on -Z.
inline constexpr CubeFace kCubeFaces[6] = {
    {"+X", RIMU_FACE_PX, {{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}}, {1, 0, 0}},
    {"-X", RIMU_FACE_NX, {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}, {-1, 0, 0}},
    {"+Y", RIMU_FACE_PY, {{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}, {0, 1, 0}},
    {"-Y", RIMU_FACE_NY, {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {0, -1, 0}},
    {"+Z", RIMU_FACE_PZ, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 1}},
    {"-Z", RIMU_FACE_NZ, {{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}, {0, 0, -1}},
};

// Board centre distance from the cube centre: half the 5 cm edge plus PCB and
// die height (hardware.md 3.1: 25-28 mm).
inline constexpr double kBoardOffset_m = 0.027;

// LSM303AGR magnetometer axes relative to the LSM6DSM axes on the SensorTile
// (hardware.md 2.4: mag_x = acc_y, mag_y = acc_x, z same): a signed
// permutation with det -1, magnetometer -> accel/gyro sensor axes, rows.
inline constexpr double kSensorTileMagSwap[3][3] = {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}};

// The face of a name ("+X" ...) or a DEVICE_INFO code; nullptr for "none",
// RIMU_FACE_UNKNOWN and anything else.
const CubeFace* cubeFace(const std::string& name);
const CubeFace* cubeFace(int code);
// "+X" ... "-Z" for a RIMU_FACE_* code, "" when unknown.
std::string faceName(int code);
// RIMU_FACE_* for a name, RIMU_FACE_UNKNOWN for "none" and anything else.
std::uint8_t faceCode(const std::string& name);

}  // namespace rimu::model
