# SPDX-License-Identifier: GPL-3.0-or-later
# The physical world the engines share, not the simulator's: the reference
# cube (face table, board offset, SensorTile axes), the Earth (WGS-84 gravity,
# Earth rate, geomagnetic field) and the turntable calibration procedure.
rimu_core_library(rimu_model
  Cube.cpp
  Earth.cpp
  Turntable.cpp
)
target_link_libraries(rimu_model PUBLIC Eigen3::Eigen)
