// SPDX-License-Identifier: GPL-3.0-or-later
#include "Convert.h"

#include <charconv>
#include <cmath>
#include <sstream>

namespace rimu::python {

namespace {
// Created once by registerError; the module keeps its own reference too.
PyObject* g_error = nullptr;
}  // namespace

void registerError(py::module_& m) {
  static py::exception<std::exception> error(m, "Error", PyExc_ValueError);
  error.doc() =
      "Bad input or arguments. str(e) is the one-line message the rimu command line prints "
      "for the same mistake.";
  g_error = error.ptr();
}

void raise(const std::string& message) {
  PyErr_SetString(g_error, message.c_str());
  throw py::error_already_set();
}

std::string shortest(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string notOneOf(const std::string& command, const std::string& option,
                     const std::string& value, const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : "|") + a;
  return "rimu " + command + ": " + option + " '" + value + "' is not one of " + list;
}

std::string outOfRange(const std::string& command, const std::string& option, double value,
                       double min, double max) {
  std::ostringstream s;
  s << "rimu " << command << ": " << option << " " << shortest(value)
    << " is out of range (expected " << min << " to " << max << ")";
  return s.str();
}

py::object toPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<uint64_t>());
    case nlohmann::json::value_t::number_float:
      // NaN and infinity are null in the CLI's JSON files: None here too.
      return std::isfinite(j.get<double>()) ? py::object(py::float_(j.get<double>()))
                                            : py::object(py::none());
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(toPython(e));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = toPython(it.value());
      return d;
    }
    default:
      return py::none();
  }
}

}  // namespace rimu::python
