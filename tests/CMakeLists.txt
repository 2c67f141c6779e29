# SPDX-License-Identifier: GPL-3.0-or-later
# Tests mirror the sources. Labels: unit, widget, e2e, fuzz, slow.
#   rimu_test(NAME SOURCES a.cpp ... [LIBS ...] [LABELS unit ...])
# Every test links the libraries; none compiles production sources itself.
set(RIMU_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(RIMU_TEST_SUPPORT ${CMAKE_CURRENT_SOURCE_DIR}/support)
function(rimu_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE rimu_core Qt6::Test ${T_LIBS})
  target_include_directories(${name} PRIVATE ${RIMU_TEST_SUPPORT})
  target_compile_definitions(${name} PRIVATE RIMU_TEST_DATA="${RIMU_TEST_DATA}"
    RIMU_CLI="$<TARGET_FILE:rimu>")
  add_test(NAME ${name} COMMAND ${name})
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endfunction()

add_subdirectory(core/protocol)
add_subdirectory(core/formats)
add_subdirectory(core/sim)
add_subdirectory(core/allan)
add_subdirectory(core/fusion)
add_subdirectory(e2e)
add_subdirectory(fuzz)
add_subdirectory(widgets)
add_subdirectory(app)
