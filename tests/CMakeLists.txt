# SPDX-License-Identifier: GPL-3.0-or-later
# Tests mirror the sources. Labels: unit, widget, e2e, fuzz, slow; firmware (the emulated device, tests/firmware).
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

# The catalog's PostgreSQL tests (issue 22) run on a throwaway cluster
# (tests/support/pg-cluster) started by a fixture in a temporary directory,
# Unix socket only, removed afterwards. Its directory is fixed per build tree
# so that the cleanup finds what the setup made; /tmp, so that the server's
# own user can reach it when the tests run as root.
string(MD5 _rimu_build_hash "${CMAKE_BINARY_DIR}")
string(SUBSTRING "${_rimu_build_hash}" 0 10 _rimu_build_hash)
set(RIMU_PG_DIR "/tmp/rimu-pg-${_rimu_build_hash}" CACHE INTERNAL "")
set(RIMU_PG_URL "postgresql://rimu_admin@/rimu?host=${RIMU_PG_DIR}" CACHE INTERNAL "")
add_test(NAME postgresql_start
         COMMAND sh -c "'${CMAKE_SOURCE_DIR}/tests/support/pg-cluster' stop '${RIMU_PG_DIR}' && \
'${CMAKE_SOURCE_DIR}/tests/support/pg-cluster' start '${RIMU_PG_DIR}'")
set_tests_properties(postgresql_start PROPERTIES FIXTURES_SETUP postgresql LABELS "postgresql"
  TIMEOUT 120)
add_test(NAME postgresql_stop
         COMMAND "${CMAKE_SOURCE_DIR}/tests/support/pg-cluster" stop "${RIMU_PG_DIR}")
set_tests_properties(postgresql_stop PROPERTIES FIXTURES_CLEANUP postgresql LABELS "postgresql")

add_subdirectory(core/common)
add_subdirectory(core/model)
add_subdirectory(core/protocol)
add_subdirectory(core/formats)
add_subdirectory(core/sim)
add_subdirectory(core/allan)
add_subdirectory(core/fusion)
add_subdirectory(core/record)
add_subdirectory(core/calib)
add_subdirectory(core/attitude)
add_subdirectory(e2e)
add_subdirectory(firmware)
add_subdirectory(fuzz)
add_subdirectory(widgets)
add_subdirectory(app)
add_subdirectory(docs)
add_subdirectory(packaging)
