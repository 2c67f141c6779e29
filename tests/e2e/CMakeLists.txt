# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_e2e_cli SOURCES TestCliDecode.cpp LABELS "e2e")
add_dependencies(test_e2e_cli rimu)
rimu_test(test_e2e_pty SOURCES TestPtyDevice.cpp LIBS Qt6::SerialPort LABELS "e2e")
add_dependencies(test_e2e_pty rimu)
rimu_test(test_e2e_allan SOURCES TestCliAllan.cpp LABELS "e2e" TIMEOUT 600)
add_dependencies(test_e2e_allan rimu)
rimu_test(test_e2e_fuse SOURCES TestCliFuse.cpp LABELS "e2e")
add_dependencies(test_e2e_fuse rimu)
rimu_test(test_e2e_cli_weights SOURCES TestCliWeights.cpp LABELS "e2e")
add_dependencies(test_e2e_cli_weights rimu)
rimu_test(test_e2e_record SOURCES TestRecord.cpp LABELS "e2e;slow" TIMEOUT 300)
add_dependencies(test_e2e_record rimu)
rimu_test(test_e2e_catalog SOURCES TestCliCatalog.cpp LABELS "e2e")
add_dependencies(test_e2e_catalog rimu)
rimu_test(test_e2e_hdf5 SOURCES TestCliHdf5.cpp LIBS hdf5::hdf5 LABELS "e2e")
add_dependencies(test_e2e_hdf5 rimu)
rimu_test(test_e2e_input_options SOURCES TestCliInputOptions.cpp LABELS "e2e")
add_dependencies(test_e2e_input_options rimu)
rimu_test(test_e2e_monitor SOURCES TestCliMonitor.cpp LIBS Qt6::Network LABELS "e2e")
add_dependencies(test_e2e_monitor rimu)

# Batch characterization with GNU parallel into PostgreSQL and as Slurm array
# tasks (issue 22): the cluster of tests/app/catalog's "postgresql" fixture.
rimu_test(test_e2e_batch_characterize SOURCES TestBatchCharacterize.cpp LIBS rimu_catalog Qt6::Sql
  LABELS "e2e;postgresql;slow" TIMEOUT 900)
add_dependencies(test_e2e_batch_characterize rimu)
target_compile_definitions(test_e2e_batch_characterize PRIVATE RIMU_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_tests_properties(test_e2e_batch_characterize PROPERTIES
  ENVIRONMENT "RIMU_TEST_PG=${RIMU_PG_URL};QT_QPA_PLATFORM=offscreen"
  FIXTURES_REQUIRED postgresql RESOURCE_LOCK postgresql)
