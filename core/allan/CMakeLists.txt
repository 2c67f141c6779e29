# SPDX-License-Identifier: GPL-3.0-or-later
rimu_core_library(rimu_allan
  Deviation.cpp
  Confidence.cpp
  NoiseParams.cpp
  Streaming.cpp
  SlopeFit.cpp
  Welch.cpp
)
target_link_libraries(rimu_allan PUBLIC Eigen3::Eigen)
