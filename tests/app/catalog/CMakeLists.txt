# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_catalog SOURCES TestCatalog.cpp LIBS rimu_catalog Qt6::Sql LABELS unit)

# The same suite on a real PostgreSQL server (the "postgresql" fixture of
# tests/CMakeLists.txt).
add_test(NAME test_catalog_postgresql COMMAND test_catalog)
set_tests_properties(test_catalog_postgresql PROPERTIES
  ENVIRONMENT "RIMU_TEST_PG=${RIMU_PG_URL};QT_QPA_PLATFORM=offscreen"
  FIXTURES_REQUIRED postgresql RESOURCE_LOCK postgresql LABELS "unit;postgresql" TIMEOUT 300)
