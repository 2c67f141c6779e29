# SPDX-License-Identifier: GPL-3.0-or-later
# The module's pytest suite under ctest (label python), one ctest test per
# file: the module from this build tree (PYTHONPATH), the rimu command line of
# the same tree for the comparisons (RIMU_CLI), the reference data in tests/data.
# In a sanitizer tree (RIMU_SANITIZE) the module is instrumented and python3
# is not: the compiler's shared ASan runtime (with UBSan's handlers) is
# preloaded so that it comes first, as ASan requires. Leak checking is off
# there (the interpreter keeps its objects at exit by design; test_memory's
# 10 000-call loops in the release tree check the module's own growth) and so
# is ASan's quarantine.
set(_python_env "")
if(RIMU_SANITIZE)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set(_asan_rt libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so)
  else()
    set(_asan_rt libasan.so)
  endif()
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${_asan_rt}
                  OUTPUT_VARIABLE _asan_path OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT IS_ABSOLUTE "${_asan_path}" OR NOT EXISTS "${_asan_path}")
    message(FATAL_ERROR "RIMU_SANITIZE with RIMU_PYTHON: the ASan runtime ${_asan_rt} of "
                        "${CMAKE_CXX_COMPILER} was not found (got '${_asan_path}'); "
                        "-DRIMU_PYTHON=OFF leaves the module out")
  endif()
  set(_python_env
      "LD_PRELOAD=${_asan_path};ASAN_OPTIONS=detect_leaks=0:quarantine_size_mb=0:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  message(STATUS "Python tests: python3 with ${_asan_path} preloaded")
endif()
set(_python_tests allan read errors memory stub weights example simulate fuse attitude calibrate)
if(RIMU_SANITIZE)
  # test_memory measures the process's resident size over 10 000-call loops;
  # under ASan that is its allocator's (and takes 4 minutes): the release tree
  # runs it.
  list(REMOVE_ITEM _python_tests memory)
endif()
foreach(name ${_python_tests})
  add_test(NAME test_python_${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(test_python_${name} PROPERTIES
    LABELS python TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${RIMU_PYTHON_DIR};RIMU_CLI=$<TARGET_FILE:rimu>;RIMU_TEST_DATA=${CMAKE_SOURCE_DIR}/tests/data;PYTHONDONTWRITEBYTECODE=1;${_python_env}")
endforeach()
