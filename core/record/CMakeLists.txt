# SPDX-License-Identifier: GPL-3.0-or-later
# Sessions on disk and characterization sessions, without Qt: the manifest of a
# session directory (docs/recording.md), atomic file replacement, the Allan
# characterization engine (warm-up, temperature stability, streaming Allan,
# autosave, the `rimu allan` JSON document).
rimu_core_library(rimu_record
  AtomicFile.cpp
  Manifest.cpp
  AllanJson.cpp
  Characterization.cpp
  MotionCheck.cpp
)
target_link_libraries(rimu_record PUBLIC rimu_allan rimu_protocol nlohmann_json::nlohmann_json)
