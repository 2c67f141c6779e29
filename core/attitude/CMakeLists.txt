# SPDX-License-Identifier: GPL-3.0-or-later
# Attitude: the error-state Kalman filter, magnetometer calibration and the
# comparison against a reference (docs/attitude.md).
rimu_core_library(rimu_attitude
  Eskf.cpp
  Smoother.cpp
  MagCalibration.cpp
  ColumnTable.cpp
  AttitudeCompare.cpp
  AttitudeFeeder.cpp
  Alignment.cpp
  ReferencePairing.cpp
  TableCompare.cpp
)
target_link_libraries(rimu_attitude PUBLIC rimu_fusion rimu_model rimu_formats rimu_protocol
  Eigen3::Eigen nlohmann_json::nlohmann_json)
