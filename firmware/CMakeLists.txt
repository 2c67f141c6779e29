# SPDX-License-Identifier: GPL-3.0-or-later
# The device side (docs/firmware.md section 6).
#
# rimu_fw_core: the portable C99 device core (core/) and the sensor drivers
# (drivers/), built for the host so that the tests and the fuzzer can call
# them. The firmware images are a separate CMake project (targets/) built with
# Debian's gcc-arm-none-eabi through ExternalProject: it gets its own
# toolchain file and none of this tree's flags (no sanitizers, no host -march).
add_library(rimu_fw_core STATIC
  core/rimu_link.c
  core/rimu_device.c
  drivers/lsm6dsm.c
  drivers/lsm303agr.c
  drivers/stim300_uart.c
  ports/qemu/feed.c)
target_include_directories(rimu_fw_core PUBLIC core drivers ports/qemu ${CMAKE_SOURCE_DIR}/core/protocol)
set_target_properties(rimu_fw_core PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
# The firmware's own warning set, as on the target (also without RIMU_WERROR).
target_compile_options(rimu_fw_core PRIVATE -pedantic-errors -Wall -Wextra -Wconversion
  -Wsign-conversion -Werror)

# RIMU_FIRMWARE: the QEMU and NUCLEO-F446RE images. ON by default when the
# cross compiler is found.
find_program(RIMU_ARM_GCC arm-none-eabi-gcc)
find_program(RIMU_QEMU_ARM qemu-system-arm)
if(RIMU_ARM_GCC)
  set(_fw_default ON)
else()
  set(_fw_default OFF)
endif()
option(RIMU_FIRMWARE "Build the firmware images (gcc-arm-none-eabi, libnewlib-arm-none-eabi)"
  ${_fw_default})
set(RIMU_FIRMWARE_DIR ${CMAKE_BINARY_DIR}/firmware/images CACHE INTERNAL "")
# A board calibration for the images: the rimu_calibration.h that
# `rimu calibrate ... --header` wrote (docs/firmware.md, "Calibration").
# Empty: the boards run uncalibrated (identity).
set(RIMU_FW_CALIBRATION "" CACHE FILEPATH
    "rimu_calibration.h from rimu calibrate --header, compiled into the firmware images")
if(RIMU_FW_CALIBRATION AND NOT EXISTS "${RIMU_FW_CALIBRATION}")
  message(FATAL_ERROR "RIMU_FW_CALIBRATION: no file ${RIMU_FW_CALIBRATION} "
                      "(the header of rimu calibrate --header, or empty)")
endif()
if(RIMU_FIRMWARE)
  if(NOT RIMU_ARM_GCC)
    message(FATAL_ERROR "RIMU_FIRMWARE is ON but arm-none-eabi-gcc is missing: "
                        "apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi")
  endif()
  include(ExternalProject)
  ExternalProject_Add(rimu_firmware_images
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/targets
    BINARY_DIR ${RIMU_FIRMWARE_DIR}
    CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/cmake/arm-none-eabi.cmake
               -DCMAKE_BUILD_TYPE=MinSizeRel
               -DRIMU_PROTOCOL_DIR=${CMAKE_SOURCE_DIR}/core/protocol
               -DRIMU_FW_CALIBRATION=${RIMU_FW_CALIBRATION}
    CMAKE_GENERATOR ${CMAKE_GENERATOR}
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON
    BUILD_BYPRODUCTS ${RIMU_FIRMWARE_DIR}/rimu-qemu.elf ${RIMU_FIRMWARE_DIR}/rimu-nucleo-f446.elf)
  # The images are part of `all`, so a plain build (and CI) always has them.
  set_target_properties(rimu_firmware_images PROPERTIES EXCLUDE_FROM_ALL OFF)
  message(STATUS "Firmware images: built with ${RIMU_ARM_GCC} into ${RIMU_FIRMWARE_DIR}")
  if(NOT RIMU_QEMU_ARM)
    message(STATUS "qemu-system-arm not found: the emulated-device test (test_e2e_firmware_qemu) "
                   "is not run (apt-get install qemu-system-arm)")
  endif()
else()
  message(STATUS "Firmware images: not built (arm-none-eabi-gcc not found: "
                 "apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi)")
endif()
