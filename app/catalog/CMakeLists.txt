# SPDX-License-Identifier: GPL-3.0-or-later
# The catalog of boards, batches, sessions, noise parameters and weight tables
# (Qt SQL; SQLite by default). docs/catalog.md.
add_library(rimu_catalog STATIC
  BatchStatistics.cpp
  Calibrations.cpp
  Catalog.cpp
  Import.cpp
  Migrations.cpp
  Queries.cpp
  SessionDir.cpp
  Sql.cpp
)
target_include_directories(rimu_catalog PUBLIC ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(rimu_catalog PUBLIC rimu_core Qt6::Core Qt6::Sql nlohmann_json::nlohmann_json)
