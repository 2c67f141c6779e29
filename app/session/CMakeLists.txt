# SPDX-License-Identifier: GPL-3.0-or-later
# Sessions: the pipeline thread (source -> decoder -> live buffers, health).
add_library(rimu_session STATIC
  MinMaxPyramid.cpp
  LiveStore.cpp
  Pipeline.cpp
  Session.cpp
)
target_include_directories(rimu_session PUBLIC ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(rimu_session PUBLIC rimu_link rimu_view_data rimu_core Qt6::Core)
set_target_properties(rimu_session PROPERTIES AUTOMOC ON)
