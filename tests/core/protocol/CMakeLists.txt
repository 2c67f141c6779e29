# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_rimu_decoder SOURCES TestRimuDecoder.cpp)
# The firmware header, compiled as strict C99 by itself.
add_executable(test_c99_header c99_header_check.c)
target_include_directories(test_c99_header PRIVATE ${CMAKE_SOURCE_DIR}/core)
set_target_properties(test_c99_header PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_compile_options(test_c99_header PRIVATE -pedantic-errors -Wall -Wextra -Wconversion -Wsign-conversion)
add_test(NAME test_c99_header COMMAND test_c99_header)
set_tests_properties(test_c99_header PROPERTIES LABELS unit)
rimu_test(test_stim300 SOURCES TestStim300.cpp LABELS unit)
rimu_test(test_packet_fifo SOURCES TestPacketFifo.cpp LABELS unit)
