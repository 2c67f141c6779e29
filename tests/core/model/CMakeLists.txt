# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_model_earth SOURCES TestEarth.cpp LABELS unit)
rimu_test(test_model_cube SOURCES TestCube.cpp LABELS unit)
