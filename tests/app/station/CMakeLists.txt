# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_station_options SOURCES TestStationOptions.cpp LIBS rimu_station LABELS unit)
target_compile_definitions(test_station_options PRIVATE RIMU_STATION="$<TARGET_FILE:rimu-station>")
add_dependencies(test_station_options rimu-station)
rimu_test(test_main_window SOURCES TestMainWindow.cpp LIBS rimu_station LABELS widget)
rimu_test(test_station_views SOURCES TestStationViews.cpp LIBS rimu_station LABELS widget)
rimu_test(test_e2e_station SOURCES TestStationE2E.cpp LIBS rimu_station LABELS e2e)
add_dependencies(test_e2e_station rimu)
rimu_test(test_characterization_runner SOURCES TestCharacterizationRunner.cpp LIBS rimu_station LABELS e2e slow)
list(JOIN RIMU_LUPDATE_ARGS "|" RIMU_LUPDATE_ARGS_JOINED)
rimu_test(test_translations SOURCES TestTranslations.cpp LIBS rimu_station LABELS widget)
target_compile_definitions(test_translations PRIVATE
  RIMU_TS_FILE="${CMAKE_SOURCE_DIR}/translations/rimu_it.ts"
  RIMU_QM_DIR="${CMAKE_BINARY_DIR}/app/station"
  RIMU_SOURCE_DIR="${CMAKE_SOURCE_DIR}" RIMU_LUPDATE="$<TARGET_FILE:Qt6::lupdate>"
  RIMU_LUPDATE_ARGS="${RIMU_LUPDATE_ARGS_JOINED}")
add_dependencies(test_translations rimu-station)
rimu_test(test_e2e_station_workflow SOURCES TestStationWorkflow.cpp LIBS rimu_station LABELS e2e slow TIMEOUT 600)
add_dependencies(test_e2e_station_workflow rimu)
rimu_test(test_session_controls SOURCES TestSessionControls.cpp LIBS rimu_station LABELS widget)
rimu_test(test_catalog_view SOURCES TestCatalogView.cpp LIBS rimu_station Qt6::Sql LABELS widget)
rimu_test(test_mag_cal SOURCES TestMagCal.cpp LIBS rimu_station LABELS widget)
rimu_test(test_mounting_wizard SOURCES TestMountingWizard.cpp LIBS rimu_station LABELS widget)
rimu_test(test_station_log SOURCES TestStationLog.cpp LIBS rimu_station LABELS widget)
rimu_test(test_attitude_runner SOURCES TestAttitudeRunner.cpp LIBS rimu_station LABELS e2e slow)
rimu_test(test_health_panel SOURCES TestHealthPanel.cpp LIBS rimu_station LABELS widget)
target_compile_definitions(test_health_panel PRIVATE RIMU_QM_DIR="${CMAKE_BINARY_DIR}/app/station")
add_dependencies(test_health_panel rimu-station)
# Issue 22: the station's catalog view on the lab's PostgreSQL server (the
# "postgresql" fixture of tests/CMakeLists.txt).
add_test(NAME test_catalog_view_postgresql
         COMMAND test_catalog_view aSecondBenchSeesTheLabServersBatches)
set_tests_properties(test_catalog_view_postgresql PROPERTIES
  ENVIRONMENT "RIMU_TEST_PG=${RIMU_PG_URL};QT_QPA_PLATFORM=offscreen"
  FIXTURES_REQUIRED postgresql RESOURCE_LOCK postgresql LABELS "widget;postgresql" TIMEOUT 300)
