# SPDX-License-Identifier: GPL-3.0-or-later
# Redundant-IMU fusion: mounting, weights and weight files, fusion with fault
# detection and isolation, distribution and reference comparisons.
rimu_core_library(rimu_fusion
  Mounting.cpp
  WeightTable.cpp
  WeightFiles.cpp
  WeightsBlob.cpp
  WeightsCHeader.cpp
  WeightsJson.cpp
  WeightsKalibr.cpp
  Fuser.cpp
  FaultDetector.cpp
  Comparison.cpp
)
target_link_libraries(rimu_fusion PUBLIC rimu_model rimu_allan rimu_formats rimu_protocol Eigen3::Eigen
  nlohmann_json::nlohmann_json)
