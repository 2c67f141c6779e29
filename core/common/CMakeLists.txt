# SPDX-License-Identifier: GPL-3.0-or-later
# What every domain library uses and none owns: Result/Status, the chi-squared
# distribution, robust statistics, ISO-8601 time, whole-file reads and atomic
# writes, the strict JSON readers' value descriptions.
rimu_core_library(rimu_common
  Chi2.cpp
  Files.cpp
  Statistics.cpp
  Time.cpp
)
