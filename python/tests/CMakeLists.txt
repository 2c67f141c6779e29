# SPDX-License-Identifier: GPL-3.0-or-later
# The module's pytest suite under ctest (label python), one ctest test per
# file: the module from this build tree (PYTHONPATH), the rimu command line of
# the same tree for the comparisons (RIMU_CLI), the reference data in tests/data.
foreach(name allan read errors memory stub weights example simulate fuse attitude calibrate)
  add_test(NAME test_python_${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(test_python_${name} PROPERTIES
    LABELS python TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${RIMU_PYTHON_DIR};RIMU_CLI=$<TARGET_FILE:rimu>;RIMU_TEST_DATA=${CMAKE_SOURCE_DIR}/tests/data;PYTHONDONTWRITEBYTECODE=1")
endforeach()
