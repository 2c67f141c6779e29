# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_calib_fits SOURCES TestCalibFits.cpp LABELS unit)
rimu_test(test_calib_apply SOURCES TestCalibApply.cpp LABELS unit)
rimu_test(test_calibrate_cli SOURCES TestCalibrateCli.cpp LABELS e2e)
rimu_test(test_mounting_check SOURCES TestMountingCheck.cpp LABELS unit)
rimu_test(test_known_rates SOURCES TestKnownRates.cpp LABELS unit)
