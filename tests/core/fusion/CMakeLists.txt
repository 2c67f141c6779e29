# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_fusion_fuser SOURCES TestFuser.cpp LABELS "unit;slow")
rimu_test(test_fusion_fault_detector SOURCES TestFaultDetector.cpp LABELS unit)
rimu_test(test_mounting SOURCES TestMounting.cpp LABELS unit)
rimu_test(test_weights SOURCES TestWeights.cpp LABELS unit)
rimu_test(test_weight_files SOURCES TestWeightFiles.cpp LABELS unit)
rimu_test(test_fusion_fdi_long SOURCES TestFdiLongRuns.cpp LABELS "unit;slow")
rimu_test(test_fusion_comparison SOURCES TestComparison.cpp LABELS unit)
