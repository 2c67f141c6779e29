// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// One function per domain registers its part of the module (Module.cpp calls them).
#include <pybind11/pybind11.h>

namespace rimu::python {
void bindRead(pybind11::module_& m);     // Read.cpp: rimu.read
void bindAllan(pybind11::module_& m);    // Allan.cpp: rimu.allan, rimu.noise_params
void bindWeights(pybind11::module_& m);  // Weights.cpp: rimu.weights
void bindSimulate(pybind11::module_& m);  // Simulate.cpp: rimu.simulate
void bindFuse(pybind11::module_& m);      // Fuse.cpp: rimu.fuse
void bindAttitude(pybind11::module_& m);  // Attitude.cpp: rimu.attitude
void bindCalibrate(pybind11::module_& m);  // Calibrate.cpp: rimu.calibrate
}  // namespace rimu::python
