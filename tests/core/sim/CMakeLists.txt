# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_sim_motion SOURCES TestMotion.cpp LABELS unit)
rimu_test(test_sim_noise SOURCES TestNoise.cpp LABELS unit)
rimu_test(test_sim_noise_allan SOURCES TestNoiseAllan.cpp LABELS "unit;slow")
rimu_test(test_sim_config SOURCES TestSimConfig.cpp LABELS unit)
rimu_test(test_simulator SOURCES TestSimulator.cpp LABELS unit)
rimu_test(test_sim_disturbances SOURCES TestDisturbances.cpp LABELS unit)
