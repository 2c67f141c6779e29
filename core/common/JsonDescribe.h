// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// How a strict JSON reader names a value it did not expect, in its one-line
// error message: "an array of 4 elements", "an object", "\"rimu-calibratio\\n\"",
// "true", "null", "12.5". Strings are shown JSON-escaped (a newline in a
// corrupt file must not break the one line) and cut at 40 characters.
#include <cstdio>
#include <exception>
#include <string>

#include <nlohmann/json.hpp>

namespace rimu {

// An error message as one printable line: control characters from a corrupt
// file (a newline in a key, say) are written as escapes.
inline std::string oneLine(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

// What nlohmann::json's parse error says, for a one-line message: its
// "[json.exception.parse_error.101] parse error at line 1, column 1: " prefix
// becomes "at line 1, column 1: ", control bytes are escaped and the text is
// cut at 160 characters.
inline std::string jsonParseWhy(const std::exception& e) {
  std::string why = e.what();
  if (const size_t at = why.find("] "); why.rfind("[json.exception.", 0) == 0 && at != why.npos)
    why = why.substr(at + 2);
  if (why.rfind("parse error ", 0) == 0) why = why.substr(12);
  if (why.size() > 160) why = why.substr(0, 160) + "...";
  std::string out;
  for (const char ch : oneLine(why)) {  // and the bytes of a binary file as \xHH
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x80) {
      out += ch;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

template <class Json>
std::string describeJson(const Json& j) {
  if (j.is_array()) return "an array of " + std::to_string(j.size()) + " elements";
  if (j.is_object()) return "an object";
  if (j.is_string()) {
    std::string s = j.template get<std::string>();
    const bool cut = s.size() > 40;
    if (cut) s = s.substr(0, 40);
    // dump() escapes control characters; invalid UTF-8 is replaced, not thrown.
    std::string q = Json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    if (cut) q.insert(q.size() - 1, "...");
    return q;
  }
  if (j.is_boolean()) return j.template get<bool>() ? "true" : "false";
  if (j.is_null()) return "null";
  if (j.is_number()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", j.template get<double>());
    return buf;
  }
  return "a value";
}

}  // namespace rimu
