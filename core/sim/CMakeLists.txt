# SPDX-License-Identifier: GPL-3.0-or-later
# The device simulator: sensors, references, physics, motions, faults.
rimu_core_library(rimu_sim
  SimConfig.cpp
  Noise.cpp
  SensorModels.cpp
  Faults.cpp
  Disturbances.cpp
  Simulator.cpp
  Motion.cpp
  Truth.cpp
)
target_link_libraries(rimu_sim PUBLIC rimu_model rimu_protocol Eigen3::Eigen nlohmann_json::nlohmann_json)
target_sources(rimu_sim PRIVATE VirtualDevice.cpp)
