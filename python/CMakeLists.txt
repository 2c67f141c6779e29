# SPDX-License-Identifier: GPL-3.0-or-later
# `import rimu`: the engines of core/ from Python (pybind11 from Debian,
# python3-pybind11 / pybind11-dev). The module links core libraries only (no
# Qt). It is built into ${RIMU_PYTHON_DIR} (build/<tree>/python/rimu*.so with
# rimu.pyi beside it): PYTHONPATH=build/<tree>/python python3 -c "import rimu".
set(RIMU_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "")

pybind11_add_module(rimu_python MODULE
  src/Module.cpp
  src/Convert.cpp
  src/Read.cpp
  src/Allan.cpp
  src/Weights.cpp
  src/Simulate.cpp
  src/Fuse.cpp
  src/Attitude.cpp
  src/Calibrate.cpp
)
set_target_properties(rimu_python PROPERTIES
  OUTPUT_NAME rimu
  LIBRARY_OUTPUT_DIRECTORY ${RIMU_PYTHON_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
# The static core libraries end up in a shared object.
foreach(lib rimu_common rimu_model rimu_protocol rimu_formats rimu_sim rimu_allan rimu_fusion
            rimu_record rimu_attitude rimu_calib)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()
target_link_libraries(rimu_python PRIVATE rimu_calib rimu_attitude rimu_record rimu_fusion rimu_sim
                                          rimu_allan rimu_formats rimu_protocol rimu_common)
# app/cli for its header-only option parsers (NumberList.h), so the module parses as the CLI does.
target_include_directories(rimu_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
                                               ${CMAKE_SOURCE_DIR}/app/cli)
# pybind11 and Python headers are system headers: the project's warnings stay on for our code.
target_compile_options(rimu_python PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fvisibility=hidden>)
add_custom_command(TARGET rimu_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/rimu.pyi
          ${RIMU_PYTHON_DIR}/rimu.pyi)

# Debian's Python policy: public modules of Debian's python3 live in
# /usr/lib/python3/dist-packages, extensions named with their ABI tag
# (rimu.cpython-311-x86_64-linux-gnu.so, as pybind11 names it). The package
# (packaging/Packaging.cmake, prefix /usr) depends on that python3 version.
set(RIMU_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Install directory of the Python module, relative to the prefix")
install(TARGETS rimu_python LIBRARY DESTINATION ${RIMU_PYTHON_INSTALL_DIR})
install(FILES rimu.pyi DESTINATION ${RIMU_PYTHON_INSTALL_DIR})

if(RIMU_BUILD_TESTS)
  add_subdirectory(tests)
endif()
