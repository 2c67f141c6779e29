# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_common SOURCES TestCommon.cpp LABELS unit)
