# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_report SOURCES TestReport.cpp LIBS Qt6::Gui LABELS e2e)
add_dependencies(test_report rimu)
