# SPDX-License-Identifier: GPL-3.0-or-later
# Sessions on disk and characterization sessions, without Qt: the manifest of a
# session directory (docs/recording.md), the Allan
# characterization engine (warm-up, temperature stability, streaming Allan,
# autosave, the `rimu allan` JSON document).
rimu_core_library(rimu_record
  Manifest.cpp
  AllanJson.cpp
  Characterization.cpp
  MotionCheck.cpp
  Recorder.cpp
  RecordingReader.cpp
  AllanJsonReader.cpp
  RecordingScan.cpp
)
target_link_libraries(rimu_record PUBLIC rimu_allan rimu_formats rimu_protocol nlohmann_json::nlohmann_json)
