# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_catalog SOURCES TestCatalog.cpp LIBS rimu_catalog Qt6::Sql LABELS unit)

# The same suite on a real PostgreSQL server (issue 22): a throwaway cluster
# (tests/support/pg-cluster) started by a fixture in a temporary directory,
# Unix socket only, removed afterwards. Its directory is fixed per build tree
# so that the cleanup finds what the setup made; /tmp, so that the server's
# own user can reach it when the tests run as root.
string(MD5 _rimu_build_hash "${CMAKE_BINARY_DIR}")
string(SUBSTRING "${_rimu_build_hash}" 0 10 _rimu_build_hash)
set(RIMU_PG_DIR "/tmp/rimu-pg-${_rimu_build_hash}" CACHE INTERNAL "")
set(RIMU_PG_URL "postgresql://rimu_admin@/rimu?host=${RIMU_PG_DIR}" CACHE INTERNAL "")
add_test(NAME postgresql_start
         COMMAND sh -c "'${CMAKE_SOURCE_DIR}/tests/support/pg-cluster' stop '${RIMU_PG_DIR}' && \
'${CMAKE_SOURCE_DIR}/tests/support/pg-cluster' start '${RIMU_PG_DIR}'")
set_tests_properties(postgresql_start PROPERTIES FIXTURES_SETUP postgresql LABELS "postgresql"
  TIMEOUT 120)
add_test(NAME postgresql_stop
         COMMAND "${CMAKE_SOURCE_DIR}/tests/support/pg-cluster" stop "${RIMU_PG_DIR}")
set_tests_properties(postgresql_stop PROPERTIES FIXTURES_CLEANUP postgresql LABELS "postgresql")
add_test(NAME test_catalog_postgresql COMMAND test_catalog)
set_tests_properties(test_catalog_postgresql PROPERTIES
  ENVIRONMENT "RIMU_TEST_PG=${RIMU_PG_URL};QT_QPA_PLATFORM=offscreen"
  FIXTURES_REQUIRED postgresql RESOURCE_LOCK postgresql LABELS "unit;postgresql" TIMEOUT 300)
