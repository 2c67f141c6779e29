# SPDX-License-Identifier: GPL-3.0-or-later
# The engines: C++20 and Eigen, no Qt. One static library per domain folder
# (QGroundControl style); rimu_core is all of them. Include paths are relative
# to core/, e.g. #include "protocol/Frames.h".
function(rimu_core_library name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/core)
  target_compile_definitions(${name} PUBLIC RIMU_VERSION="${PROJECT_VERSION}")
  if(NOT name STREQUAL "rimu_common")
    target_link_libraries(${name} PUBLIC rimu_common)
  endif()
endfunction()
add_subdirectory(common)
add_subdirectory(protocol)
add_subdirectory(model)
add_subdirectory(formats)
add_subdirectory(sim)
add_subdirectory(allan)
add_subdirectory(fusion)
add_subdirectory(record)
add_subdirectory(calib)
add_subdirectory(attitude)
add_library(rimu_core INTERFACE)
target_link_libraries(rimu_core INTERFACE rimu_attitude rimu_calib rimu_record rimu_fusion rimu_allan rimu_sim rimu_formats rimu_model rimu_protocol rimu_common)
