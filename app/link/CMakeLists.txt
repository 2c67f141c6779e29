# SPDX-License-Identifier: GPL-3.0-or-later
# Where bytes come from: demo device, serial port / pty, replay file.
add_library(rimu_link STATIC
  Source.cpp
  DemoSource.cpp
  SerialSource.cpp
  ReplaySource.cpp
  NetworkSource.cpp
  Commander.cpp
)
target_include_directories(rimu_link PUBLIC ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(rimu_link PUBLIC rimu_core Qt6::Core Qt6::SerialPort)
target_link_libraries(rimu_link PUBLIC Qt6::Network)
set_target_properties(rimu_link PROPERTIES AUTOMOC ON)
