# SPDX-License-Identifier: GPL-3.0-or-later
# One libFuzzer target per parser: rimu_fuzzer(NAME SOURCE).
# With RIMU_FUZZ (clang) they are real libFuzzer binaries and a short run of
# each is a ctest (label fuzz). Without it the same harness is linked with a
# small driver that replays the seed corpus, so the harness always compiles
# and its seeds always pass.
set(RIMU_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzzer runs under ctest")
function(rimu_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE rimu_core)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(RIMU_FUZZ)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name})
    add_test(NAME ${name}
      COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
        sh -c "mkdir -p '${work}' && exec '$<TARGET_FILE:${name}>' -max_total_time=${RIMU_FUZZ_SECONDS} -max_len=8192 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 '${work}' '${corpus}'")
  else()
    target_sources(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/ReplayMain.cpp)
    add_test(NAME ${name} COMMAND ${name} ${corpus})
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "fuzz" TIMEOUT 600)
endfunction()

rimu_fuzzer(fuzz_rimu_decoder FuzzRimuDecoder.cpp)
rimu_fuzzer(fuzz_st_datalog FuzzStDatalog.cpp)
rimu_fuzzer(fuzz_csv_decoder FuzzCsvDecoder.cpp)
rimu_fuzzer(fuzz_stim300_decoder FuzzStim300Decoder.cpp)
rimu_fuzzer(fuzz_sim_config FuzzSimConfig.cpp)
rimu_fuzzer(fuzz_weight_files FuzzWeightFiles.cpp)
rimu_fuzzer(fuzz_table_decoder FuzzTableDecoder.cpp)
rimu_fuzzer(fuzz_manifest FuzzManifest.cpp)
rimu_fuzzer(fuzz_calibration FuzzCalibration.cpp)
rimu_fuzzer(fuzz_known_rates FuzzKnownRates.cpp)
rimu_fuzzer(fuzz_attitude_inputs FuzzAttitudeInputs.cpp)
rimu_fuzzer(fuzz_allan_json_reader FuzzAllanJsonReader.cpp)
rimu_fuzzer(fuzz_firmware_commands FuzzFirmwareCommands.cpp)
target_link_libraries(fuzz_firmware_commands PRIVATE rimu_fw_core)
