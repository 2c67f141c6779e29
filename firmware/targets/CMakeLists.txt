# SPDX-License-Identifier: GPL-3.0-or-later
# The firmware images, cross-compiled (toolchain: ../cmake/arm-none-eabi.cmake).
# Built from the top-level tree through ExternalProject (RIMU_FIRMWARE).
cmake_minimum_required(VERSION 3.25)
project(rimu_firmware C)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
get_filename_component(FW ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
if(NOT RIMU_PROTOCOL_DIR)
  set(RIMU_PROTOCOL_DIR ${FW}/../core/protocol)
endif()
add_compile_options(-Wall -Wextra -Wconversion -Wsign-conversion -Wdouble-promotion -Werror
                    -pedantic-errors)

add_library(rimu_device_core STATIC ${FW}/core/rimu_link.c ${FW}/core/rimu_device.c)
target_include_directories(rimu_device_core PUBLIC ${FW}/core ${RIMU_PROTOCOL_DIR})

function(rimu_image name ld)
  cmake_parse_arguments(I "" "" "SOURCES;INCLUDES" ${ARGN})
  add_executable(${name}.elf ${FW}/ports/stm32/startup.c ${I_SOURCES})
  target_include_directories(${name}.elf PRIVATE ${FW}/ports/stm32 ${I_INCLUDES})
  if(RIMU_FW_CALIBRATION)
    # the ports include "rimu_calibration.h" and load it at start (rimu_calibration_load.h)
    get_filename_component(_cal_dir ${RIMU_FW_CALIBRATION} DIRECTORY)
    get_filename_component(_cal_name ${RIMU_FW_CALIBRATION} NAME)
    if(NOT _cal_name STREQUAL "rimu_calibration.h")
      message(FATAL_ERROR "RIMU_FW_CALIBRATION must name a file rimu_calibration.h, not ${_cal_name}")
    endif()
    target_include_directories(${name}.elf PRIVATE ${_cal_dir})
    target_compile_definitions(${name}.elf PRIVATE RIMU_HAVE_CALIBRATION=1)
    set_property(TARGET ${name}.elf APPEND PROPERTY LINK_DEPENDS ${RIMU_FW_CALIBRATION})
  endif()
  target_link_libraries(${name}.elf PRIVATE rimu_device_core)
  target_link_options(${name}.elf PRIVATE -T${FW}/ports/stm32/${ld}
                      -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map)
  set_target_properties(${name}.elf PROPERTIES LINK_DEPENDS ${FW}/ports/stm32/${ld})
  add_custom_command(TARGET ${name}.elf POST_BUILD
    COMMAND arm-none-eabi-objcopy -O binary ${name}.elf ${name}.bin
    COMMAND arm-none-eabi-size ${name}.elf
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} VERBATIM)
endfunction()

rimu_image(rimu-qemu f405.ld
  SOURCES ${FW}/ports/qemu/main.c ${FW}/ports/qemu/feed.c
  INCLUDES ${FW}/ports/qemu)

add_library(rimu_drivers STATIC ${FW}/drivers/lsm6dsm.c ${FW}/drivers/lsm303agr.c
            ${FW}/drivers/stim300_uart.c)
target_include_directories(rimu_drivers PUBLIC ${FW}/drivers ${RIMU_PROTOCOL_DIR})
rimu_image(rimu-nucleo-f446 f446.ld
  SOURCES ${FW}/ports/nucleo-f446/main.c)
target_link_libraries(rimu-nucleo-f446.elf PRIVATE rimu_drivers)
