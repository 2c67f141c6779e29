// SPDX-License-Identifier: GPL-3.0-or-later
// The Python module `rimu`: core/'s engines with NumPy arrays in and out
// (docs/python.md). Links core libraries only; no Qt.
#include "Bindings.h"
#include "Convert.h"

PYBIND11_MODULE(rimu, m) {
  m.doc() =
      "RIMU's engines from Python: read recordings into NumPy arrays (SI units), Allan "
      "deviations with confidence intervals, IEEE 952 noise parameters, fusion weights, "
      "fusion, attitude, board calibration, simulation. "
      "Errors are rimu.Error with the rimu command line's one-line messages.";
  m.attr("__version__") = RIMU_VERSION;
  rimu::python::registerError(m);
  rimu::python::bindRead(m);
  rimu::python::bindAllan(m);
  rimu::python::bindWeights(m);
  rimu::python::bindSimulate(m);
  rimu::python::bindFuse(m);
  rimu::python::bindAttitude(m);
  rimu::python::bindCalibrate(m);
}
