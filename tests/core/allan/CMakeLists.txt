# SPDX-License-Identifier: GPL-3.0-or-later
rimu_test(test_allan_deviation SOURCES TestDeviation.cpp LABELS unit)
# Confidence intervals; zlib (optional) reads the gzip GPS phase record.
find_package(ZLIB QUIET)
if(ZLIB_FOUND)
  rimu_test(test_allan_confidence SOURCES TestConfidence.cpp LIBS ZLIB::ZLIB LABELS unit)
  target_compile_definitions(test_allan_confidence PRIVATE RIMU_HAVE_ZLIB=1)
else()
  rimu_test(test_allan_confidence SOURCES TestConfidence.cpp LABELS unit)
endif()
rimu_test(test_allan_params SOURCES TestNoiseParams.cpp LABELS unit)
rimu_test(test_allan_params_sim SOURCES TestNoiseParamsSim.cpp LABELS "unit;slow")
rimu_test(test_allan_streaming SOURCES TestStreaming.cpp LABELS unit)
rimu_test(test_allan_compute_many_sources SOURCES TestComputeManySources.cpp LABELS unit)
