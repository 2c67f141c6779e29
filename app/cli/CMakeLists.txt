# SPDX-License-Identifier: GPL-3.0-or-later
# `rimu`, the command line: one small file per subcommand over core.
add_executable(rimu
  main.cpp
  Args.cpp
  InputFile.cpp
  DecodeCommand.cpp
  SimulateCommand.cpp
  Pty.cpp
  MonitorCommand.cpp
  AllanCommand.cpp
  WeightsCommand.cpp
  ExportCommand.cpp
  CheckCommand.cpp
  FuseCommand.cpp
)
target_link_libraries(rimu PRIVATE rimu_core)
install(TARGETS rimu RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
