# SPDX-License-Identifier: GPL-3.0-or-later
# Google Benchmark programs; figures go in docs/performance.md.
#   build/release/bench/bench_decode --benchmark_min_time=2
function(rimu_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rimu_core benchmark::benchmark benchmark::benchmark_main)
endfunction()
rimu_bench(bench_decode BenchDecode.cpp)
target_include_directories(bench_decode PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
rimu_bench(bench_simulator BenchSimulator.cpp)
rimu_bench(bench_allan BenchAllan.cpp)
rimu_bench(bench_noise_params BenchNoiseParams.cpp)
target_include_directories(bench_noise_params PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
rimu_bench(bench_fusion BenchFusion.cpp)
target_include_directories(bench_fusion PRIVATE ${CMAKE_SOURCE_DIR}/tests/core/fusion)
rimu_bench(bench_calib BenchCalib.cpp)
rimu_bench(bench_attitude bench_attitude.cpp)
rimu_bench(bench_catalog bench_catalog.cpp)
target_link_libraries(bench_catalog PRIVATE rimu_catalog)
target_include_directories(bench_catalog PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
rimu_bench(bench_recorder BenchRecorder.cpp)
target_link_libraries(bench_recorder PRIVATE rimu_core)
# Whole commands on generated recordings (issue 19); skipped unless RIMU_BENCH_DATA is set.
rimu_bench(bench_commands BenchCommands.cpp)
target_compile_definitions(bench_commands PRIVATE RIMU_CLI="$<TARGET_FILE:rimu>")
add_dependencies(bench_commands rimu)
# The station's replay open / seek on the 48 h recording (issue 19); skipped unless RIMU_BENCH_DATA is set.
add_executable(bench_replay BenchReplay.cpp)
target_link_libraries(bench_replay PRIVATE rimu_link benchmark::benchmark)
