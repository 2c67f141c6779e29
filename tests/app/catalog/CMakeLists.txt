# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_catalog SOURCES TestCatalog.cpp LIBS rimu_catalog Qt6::Sql LABELS unit)
