# SPDX-License-Identifier: GPL-3.0-or-later
# Files: CSV importers, format detection, tabular output.
rimu_core_library(rimu_formats
  StDatalogDecoder.cpp
  CsvDecoder.cpp
  FormatDetect.cpp
  FrameTable.cpp
)
target_link_libraries(rimu_formats PUBLIC rimu_protocol)
target_sources(rimu_formats PRIVATE ChannelCollector.cpp CompactSamples.cpp)
target_sources(rimu_formats PRIVATE TableDecoder.cpp)
