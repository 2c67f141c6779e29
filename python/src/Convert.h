// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What every binding of the module shares: rimu.Error (raised with the
// one-line message the CLI prints for the same bad input), NumPy arrays that
// take over a std::vector's memory (no copy), the CLI's option-error
// sentences, and JSON documents handed to Python as dicts.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "common/Result.h"

namespace rimu::python {

namespace py = pybind11;

// rimu.Error (a ValueError). Registered by the module's init.
void registerError(py::module_& m);
[[noreturn]] void raise(const std::string& message);
template <class T>
T take(Result<T>&& r) {
  if (!r) raise(r.error().message);
  return std::move(*r);
}
template <class T>
T take(Result<T>&& r, const std::string& prefix) {
  if (!r) raise(prefix + r.error().message);
  return std::move(*r);
}

// A NumPy array owning `v`'s memory (moved; freed when the array dies), of
// `shape` (its product must be v.size()). Needs the GIL.
template <class T>
py::array_t<T> toArray(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(std::move(shape), owned->data(), owner);
}
template <class T>
py::array_t<T> toArray(std::vector<T>&& v) {
  const auto n = static_cast<py::ssize_t>(v.size());
  return toArray(std::move(v), {n});
}

// A number as the user would have typed it on the command line: the shortest
// text that reads back to the same double ("1", "0.5", "1e+20").
std::string shortest(double v);

// The CLI's option errors (app/cli/Args.cpp), word for word, so a Python
// caller sees the sentence `rimu COMMAND --OPTION VALUE` prints.
std::string notOneOf(const std::string& command, const std::string& option,
                     const std::string& value, const std::vector<std::string>& allowed);
std::string outOfRange(const std::string& command, const std::string& option, double value,
                       double min, double max);

// A JSON document as Python objects (dict, list, float, int, str, None).
py::object toPython(const nlohmann::json& j);

}  // namespace rimu::python
