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
rimu_bench(bench_fusion BenchFusion.cpp)
target_include_directories(bench_fusion PRIVATE ${CMAKE_SOURCE_DIR}/tests/core/fusion)
