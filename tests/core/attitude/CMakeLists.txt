# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_attitude_sim SOURCES TestAttitudeSim.cpp LABELS "unit;slow")
target_include_directories(test_attitude_sim PRIVATE ${CMAKE_SOURCE_DIR}/tests/core/fusion)
rimu_test(test_attitude_broad SOURCES TestBroad.cpp LABELS "unit;slow")
rimu_test(test_eskf SOURCES TestEskf.cpp LABELS unit)
rimu_test(test_mag_calibration SOURCES TestMagCalibration.cpp LABELS unit)
rimu_test(test_attitude_compare SOURCES TestAttitudeCompare.cpp LABELS unit)
rimu_test(test_cli_attitude SOURCES TestCliAttitude.cpp LIBS Qt6::Core LABELS "e2e;slow")
add_dependencies(test_cli_attitude rimu)
