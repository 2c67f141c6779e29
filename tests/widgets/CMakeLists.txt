# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_painter_plot SOURCES TestPainterPlot.cpp LIBS rimu_widgets LABELS widget)
rimu_test(test_live_view SOURCES TestLiveView.cpp LIBS rimu_widgets LABELS widget)
rimu_test(test_characterization_view SOURCES TestCharacterizationView.cpp LIBS rimu_widgets LABELS widget)
rimu_test(test_weights_view SOURCES TestWeightsView.cpp LIBS rimu_widgets LABELS widget)
rimu_test(test_psd_view SOURCES TestPsdView.cpp LIBS rimu_widgets LABELS widget)
rimu_test(test_attitude_view SOURCES TestAttitudeView.cpp LIBS rimu_widgets LABELS widget)
rimu_test(test_charts_curve_plot SOURCES TestChartsCurvePlot.cpp LIBS rimu_widgets LABELS widget)
