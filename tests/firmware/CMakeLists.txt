# SPDX-License-Identifier: GPL-3.0-or-later
# The firmware core (firmware/core, C99) on the host.
rimu_test(test_firmware_core SOURCES TestFirmwareCore.cpp CalibrationHeader.c
  LIBS rimu_fw_core rimu_calib LABELS unit)
# The generated calibration header compiled as a port compiles it.
target_include_directories(test_firmware_core PRIVATE ${CMAKE_SOURCE_DIR}/tests/data/firmware)
set_source_files_properties(CalibrationHeader.c PROPERTIES
  COMPILE_OPTIONS "-std=c99;-pedantic-errors;-Wall;-Wextra;-Wconversion;-Wsign-conversion;-Werror")
# The NUCLEO-F446RE drivers against register-level fakes of the chips.
rimu_test(test_firmware_drivers SOURCES TestFirmwareDrivers.cpp LIBS rimu_fw_core LABELS unit)

# The firmware image on QEMU's netduinoplus2 against the command line
# (firmware/qemu/run; about 40 s).
if(RIMU_FIRMWARE AND RIMU_QEMU_ARM)
  rimu_test(test_e2e_firmware_qemu SOURCES TestFirmwareQemu.cpp LIBS rimu_fw_core Qt6::SerialPort
    LABELS "e2e;firmware" TIMEOUT 300)
  add_dependencies(test_e2e_firmware_qemu rimu rimu_firmware_images)
  target_compile_definitions(test_e2e_firmware_qemu PRIVATE
    RIMU_QEMU_RUN="${CMAKE_SOURCE_DIR}/firmware/qemu/run" RIMU_BUILD_DIR="${CMAKE_BINARY_DIR}")
endif()

# The station's Weights view uploading to the emulated firmware.
if(RIMU_FIRMWARE AND RIMU_QEMU_ARM)
  rimu_test(test_e2e_firmware_station SOURCES TestFirmwareStation.cpp LIBS rimu_station
    LABELS "e2e;firmware;widget" TIMEOUT 300)
  add_dependencies(test_e2e_firmware_station rimu rimu_firmware_images)
  target_compile_definitions(test_e2e_firmware_station PRIVATE
    RIMU_QEMU_RUN="${CMAKE_SOURCE_DIR}/firmware/qemu/run" RIMU_BUILD_DIR="${CMAKE_BINARY_DIR}")
endif()
