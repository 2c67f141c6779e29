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
# The noise identification's vector kernels must round as its scalar code
# does on every CPU (Confidence.cpp, "The kernels ..."): no fused
# multiply-add formed from a product and a sum, in any target clone.
set_source_files_properties(Confidence.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
