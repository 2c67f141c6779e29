# SPDX-License-Identifier: GPL-3.0-or-later
# rimu-station, the desktop application. rimu_station holds everything but
# main() so the tests can link it.
add_library(rimu_station STATIC
  StationOptions.cpp
  DevicePanel.cpp
  HealthPanel.cpp
  MainWindow.cpp
  Benchmark.cpp
  Translations.cpp
  Log.cpp
  CharacterizationRunner.cpp
  PollingWorker.cpp
  DeviceCommands.cpp
  SampleRing.cpp
  MagCalCollector.cpp
  MountingWizard.cpp
  SessionControls.cpp
  AttitudeRunner.cpp
  CatalogService.cpp
  CatalogView.cpp
  CatalogViewBatch.cpp
  CatalogViewCalibrations.cpp
  CatalogViewCompare.cpp
  CatalogViewHistory.cpp
  CatalogViewImport.cpp
  CatalogViewParts.cpp
  CatalogViewReport.cpp
  Views.cpp
)
target_include_directories(rimu_station PUBLIC ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(rimu_station PUBLIC rimu_session rimu_link rimu_widgets rimu_core
  rimu_catalog rimu_report
  Qt6::Widgets Qt6::SerialPort)
set_target_properties(rimu_station PROPERTIES AUTOMOC ON)

add_executable(rimu-station main.cpp)
target_link_libraries(rimu-station PRIVATE rimu_station)

# The Italian translation (translations/rimu_it.ts), compiled by lrelease and
# embedded under :/i18n. Every tr() the station shows is in widgets/ or app/
# (the link and session messages too). Refresh the .ts after changing a
# user-visible string with `cmake --build build/release --target
# update_translations`; test_translations fails while lupdate would change it.
set(RIMU_LUPDATE_ARGS -silent -locations none -I app -I widgets -I core widgets app
  CACHE INTERNAL "lupdate's arguments (run in the source directory) before -ts FILE")
add_custom_target(update_translations
  COMMAND Qt6::lupdate ${RIMU_LUPDATE_ARGS} -ts translations/rimu_it.ts
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)
qt_add_lrelease(rimu-station TS_FILES ${CMAKE_SOURCE_DIR}/translations/rimu_it.ts
  QM_FILES_OUTPUT_VARIABLE RIMU_QM_FILES)
qt_add_resources(rimu-station "rimu_translations" PREFIX "/i18n" BASE ${CMAKE_CURRENT_BINARY_DIR}
  FILES ${RIMU_QM_FILES})
install(TARGETS rimu-station RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
