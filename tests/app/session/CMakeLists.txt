# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_minmax_pyramid SOURCES TestMinMaxPyramid.cpp LIBS rimu_session LABELS unit)
rimu_test(test_pipeline SOURCES TestPipeline.cpp LIBS rimu_session LABELS unit)
rimu_test(test_session_features SOURCES TestSessionFeatures.cpp LIBS rimu_session LABELS unit)
