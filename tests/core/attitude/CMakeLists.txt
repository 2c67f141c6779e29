# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_attitude_sim SOURCES TestAttitudeSim.cpp LABELS "unit;slow")
target_include_directories(test_attitude_sim PRIVATE ${CMAKE_SOURCE_DIR}/tests/core/fusion)
rimu_test(test_attitude_broad SOURCES TestBroad.cpp LABELS "unit;slow")
rimu_test(test_eskf SOURCES TestEskf.cpp LABELS unit)
rimu_test(test_mag_calibration SOURCES TestMagCalibration.cpp LABELS unit)
rimu_test(test_attitude_compare SOURCES TestAttitudeCompare.cpp LABELS unit)
rimu_test(test_cli_attitude SOURCES TestCliAttitude.cpp LIBS Qt6::Core LABELS "e2e;slow")
add_dependencies(test_cli_attitude rimu)
rimu_test(test_attitude_alignment SOURCES TestAlignment.cpp LABELS unit)
rimu_test(test_reference_pairing SOURCES TestReferencePairing.cpp LABELS unit)
rimu_test(test_table_compare SOURCES TestTableCompare.cpp LABELS unit)
# bench/broad_score.py, the BROAD evaluation (docs/attitude.md "Evaluation"):
# Debian's python3 with NumPy (packaging/install-deps.sh), the rimu CLI. (The
# top level finds Python after the tests' directories: Debian's interpreter,
# as it does, unless one is given.)
set(rimu_broad_python "${Python3_EXECUTABLE}")
if(NOT rimu_broad_python AND EXISTS /usr/bin/python3)
  set(rimu_broad_python /usr/bin/python3)
endif()
if(rimu_broad_python)
  add_test(NAME test_broad_score
           COMMAND ${rimu_broad_python} ${CMAKE_CURRENT_SOURCE_DIR}/test_broad_score.py
                   $<TARGET_FILE:rimu> ${CMAKE_SOURCE_DIR})
  set_tests_properties(test_broad_score PROPERTIES LABELS "e2e" TIMEOUT 300)
else()
  message(STATUS "test_broad_score: no python3 interpreter, not registered")
endif()
