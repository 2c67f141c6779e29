# SPDX-License-Identifier: GPL-3.0-or-later
# rimu-station, the desktop application. rimu_station holds everything but
# main() so the tests can link it.
add_library(rimu_station STATIC
  StationOptions.cpp
  DevicePanel.cpp
  HealthPanel.cpp
  MainWindow.cpp
  Benchmark.cpp
)
target_include_directories(rimu_station PUBLIC ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(rimu_station PUBLIC rimu_session rimu_link rimu_widgets rimu_core
  Qt6::Widgets Qt6::SerialPort)
set_target_properties(rimu_station PROPERTIES AUTOMOC ON)

add_executable(rimu-station main.cpp)
target_link_libraries(rimu-station PRIVATE rimu_station)
install(TARGETS rimu-station RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
