# SPDX-License-Identifier: GPL-3.0-or-later
# PDF characterization reports (QPdfWriter + QPainter). docs/reports.md.
add_library(rimu_report STATIC
  Report.cpp
  CatalogReport.cpp
)
target_include_directories(rimu_report PUBLIC ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(rimu_report PUBLIC rimu_catalog Qt6::Gui nlohmann_json::nlohmann_json)
