// SPDX-License-Identifier: GPL-3.0-or-later
#include "calib/KnownRates.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "common/JsonDescribe.h"

namespace rimu::calib {

namespace {

const char* const kNames[4] = {"wx_dps", "wy_dps", "wz_dps", "duration_s"};
const char* const kHeader = "wx_dps,wy_dps,wz_dps[,duration_s]";

std::string where(size_t line, size_t col) {
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

// A found field as the message shows it: quoted, control characters
// escaped, at most 40 characters.
std::string shown(const std::string& s) {
  const bool cut = s.size() > 40;
  return "\"" + oneLine(cut ? s.substr(0, 40) : s) + (cut ? "...\"" : "\"");
}

bool isSpace(char c) { return c == ' ' || c == '\t'; }

struct Field {
  std::string text;  // trimmed
  size_t col = 1;    // 1-based column of its first character (or of the comma if empty)
};

// Splits one line (comment and line end already removed) at commas.
std::vector<Field> split(const std::string& line) {
  std::vector<Field> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    const size_t end = comma == std::string::npos ? line.size() : comma;
    size_t a = start, b = end;
    while (a < b && isSpace(line[a])) ++a;
    while (b > a && isSpace(line[b - 1])) --b;
    out.push_back({line.substr(a, b - a), a + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// A decimal number (digits, sign, point, exponent; no inf, nan or hex),
// locale-independent.
bool number(const std::string& s, double& v) {
  if (s.empty()) return false;
  for (char c : s)
    if (!((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E'))
      return false;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (*first == '+') ++first;
  if (first == last || *first == '+' || (first != s.data() && *first == '-')) return false;
  const auto r = std::from_chars(first, last, v, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == last && std::isfinite(v);
}

}  // namespace

Result<std::vector<KnownRate>> parseKnownRates(const std::string& text) {
  std::vector<KnownRate> out;
  size_t columns = 0;  // 0: header not seen yet
  size_t lineNo = 0, pos = 0;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) pos = 3;  // UTF-8 byte-order mark
  while (pos < text.size()) {
    ++lineNo;
    size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    bool blank = true;
    for (char c : line) blank = blank && isSpace(c);
    if (blank) continue;
    const std::vector<Field> f = split(line);
    if (columns == 0) {
      if (f.size() < 3 || f.size() > 4) {
        const size_t col = f.size() > 4 ? f[4].col : line.size() + 1;
        return Error{where(lineNo, col) + ": the header has " + std::to_string(f.size()) +
                     " fields, expected " + kHeader + " (3 or 4)"};
      }
      for (size_t k = 0; k < f.size(); ++k)
        if (f[k].text != kNames[k])
          return Error{where(lineNo, f[k].col) + ": header field " + shown(f[k].text) +
                       ", expected \"" + kNames[k] + "\" (header " + kHeader + ")"};
      columns = f.size();
      continue;
    }
    if (f.size() != columns) {
      const size_t col = f.size() > columns ? f[columns].col : line.size() + 1;
      return Error{where(lineNo, col) + ": " + std::to_string(f.size()) +
                   " fields, the header has " + std::to_string(columns) +
                   (columns == 4 ? " (wx_dps,wy_dps,wz_dps,duration_s)" : " (wx_dps,wy_dps,wz_dps)")};
    }
    if (out.size() >= kMaxKnownRates)
      return Error{"line " + std::to_string(lineNo) + ": more than " +
                   std::to_string(kMaxKnownRates) + " rates"};
    KnownRate kr;
    for (size_t k = 0; k < 3; ++k) {
      double v = 0;
      if (!number(f[k].text, v) || std::abs(v) > kMaxKnownRate_dps)
        return Error{where(lineNo, f[k].col) + " (" + kNames[k] +
                     "): expected a rate in deg/s, a number in [-2000, 2000], got " +
                     shown(f[k].text)};
      kr.w_dps[k] = v;
    }
    if (kr.w_dps[0] == 0 && kr.w_dps[1] == 0 && kr.w_dps[2] == 0)
      return Error{where(lineNo, f[0].col) +
                   ": the rate is zero about every axis, expected a turning plateau (rests "
                   "between plateaus are not listed)"};
    if (columns == 4) {
      double d = 0;
      if (!number(f[3].text, d) || !(d > 0) || d > kMaxPlateau_s)
        return Error{where(lineNo, f[3].col) +
                     " (duration_s): expected a plateau length in seconds, a number in (0, "
                     "86400], got " +
                     shown(f[3].text)};
      kr.duration_s = d;
    }
    out.push_back(kr);
  }
  if (columns == 0)
    return Error{"line " + std::to_string(lineNo + (lineNo == 0 ? 1 : 0)) +
                 ": no header, expected the line " + kHeader + " before the rates"};
  if (out.empty())
    return Error{"line " + std::to_string(lineNo) +
                 ": no rates after the header, expected one row per plateau"};
  return out;
}

std::string formatKnownRates(const std::vector<KnownRate>& rates) {
  bool durations = !rates.empty();
  for (const auto& r : rates) durations = durations && std::isfinite(r.duration_s);
  std::string s = durations ? "wx_dps,wy_dps,wz_dps,duration_s\n" : "wx_dps,wy_dps,wz_dps\n";
  char buf[160];
  for (const auto& r : rates) {
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", r.w_dps[0], r.w_dps[1], r.w_dps[2]);
    s += buf;
    if (durations) {
      std::snprintf(buf, sizeof buf, ",%.17g", r.duration_s);
      s += buf;
    }
    s += "\n";
  }
  return s;
}

}  // namespace rimu::calib
