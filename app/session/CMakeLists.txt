# SPDX-License-Identifier: GPL-3.0-or-later
# Sessions: the pipeline thread (source -> decoder -> live buffers, health).
add_library(rimu_session STATIC
  MinMaxPyramid.cpp
  LiveStore.cpp
  Pipeline.cpp
  Session.cpp
)
target_include_directories(rimu_session PUBLIC ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(rimu_session PUBLIC rimu_link rimu_widgets rimu_recorder rimu_core Qt6::Core)
set_target_properties(rimu_session PROPERTIES AUTOMOC ON)

# The recorder (session directories, docs/recording.md): no Qt, so the CLI and
# the benchmark use it without the widgets.
add_library(rimu_recorder STATIC Recorder.cpp)
target_include_directories(rimu_recorder PUBLIC ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(rimu_recorder PUBLIC rimu_core)
