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
  CalibrateCommand.cpp
  RecordCommand.cpp
  CharacterizeCommand.cpp
  LiveRecording.cpp
  CatalogCommand.cpp
  ReportCommand.cpp
  ExportHdf5Command.cpp
  AttitudeCommand.cpp
  CompareCommand.cpp
  MagcalCommand.cpp
)
target_link_libraries(rimu PRIVATE rimu_core)
# record, characterize --port: Qt Core + SerialPort (a QCoreApplication only in those).
target_link_libraries(rimu PRIVATE rimu_link)
target_link_libraries(rimu PRIVATE rimu_catalog rimu_report hdf5::hdf5)
install(TARGETS rimu RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
