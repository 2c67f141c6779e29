# SPDX-License-Identifier: GPL-3.0-or-later
# Calibration (issue #10): static poses, accelerometer / gyro / alignment /
# latency / thermal fits, the calibration file and its Applier.
rimu_core_library(rimu_calib
  Calibration.cpp
  Recording.cpp
  Fits.cpp
  MountingCheck.cpp
  KnownRates.cpp
  Calibrate.cpp
)
target_link_libraries(rimu_calib PUBLIC rimu_fusion rimu_model rimu_attitude rimu_protocol Eigen3::Eigen
  nlohmann_json::nlohmann_json)
