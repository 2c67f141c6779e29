# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.25)
project(rimu VERSION 0.1.0
  DESCRIPTION "RIMU Station: ground station and lab bench for redundant MEMS IMUs"
  HOMEPAGE_URL "https://example.invalid/rimu"
  LANGUAGES C CXX)

option(RIMU_WERROR "Treat warnings as errors (CI)" OFF)
option(RIMU_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RIMU_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(RIMU_BUILD_TESTS "Build the tests" ON)
option(RIMU_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

find_program(RIMU_CCACHE ccache)
if(RIMU_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${RIMU_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${RIMU_CCACHE})
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow $<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor> -Wcast-align
                    -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
# GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string at
# -O2 (GCC bug 105329); the warning stays on for clang.
add_compile_options($<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(RIMU_WERROR)
  add_compile_options(-Werror)
endif()
if(RIMU_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Test SerialPort Widgets Charts Svg LinguistTools)
# catalog (Qt SQL), network source (Qt Network), PDF reports (Qt Gui: QPdfWriter)
find_package(Qt6 6.4 REQUIRED COMPONENTS Network Sql Gui)
# HDF5 export (Debian libhdf5-dev, C API)
find_package(HDF5 REQUIRED COMPONENTS C)
qt_standard_project_setup()

include(GNUInstallDirs)

add_subdirectory(core)
add_subdirectory(widgets)
add_subdirectory(app)
add_subdirectory(firmware)

if(RIMU_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# `import rimu` (python/): ON by default when Debian's pybind11 (pybind11-dev,
# python3-pybind11) and the Python headers are found. Debian's own python3
# comes first (the package installs into its dist-packages); give
# -DPython3_EXECUTABLE=... for another interpreter. In a sanitizer tree the
# module is instrumented too and its tests load it into Debian's
# (uninstrumented) python3 with the compiler's ASan runtime preloaded
# (python/tests/CMakeLists.txt).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(rimu_python_default ON)
else()
  set(rimu_python_default OFF)
endif()
option(RIMU_PYTHON "Build the Python module rimu (python/, pybind11)" ${rimu_python_default})
if(RIMU_PYTHON)
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR "RIMU_PYTHON is ON but Python 3 headers or pybind11 are missing: "
                        "apt-get install python3-dev pybind11-dev python3-pybind11")
  endif()
  message(STATUS "Python module rimu: built for ${Python3_EXECUTABLE} (${Python3_VERSION}), "
                 "pybind11 ${pybind11_VERSION}")
  add_subdirectory(python)
elseif(Python3_FOUND AND pybind11_FOUND)
  message(STATUS "Python module rimu: not built (RIMU_PYTHON=OFF)")
else()
  message(STATUS "Python module rimu: not built (pybind11 or the Python 3 headers not found: "
                 "apt-get install python3-dev pybind11-dev python3-pybind11)")
endif()
if(RIMU_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: benchmarks are not built")
  endif()
endif()

include(packaging/Packaging.cmake)
