// SPDX-License-Identifier: GPL-3.0-or-later
#include "attitude/ColumnTable.h"

#include <algorithm>
#include <cctype>
#include <limits>

#include "formats/CsvDecoder.h"

namespace rimu::attitude {

namespace {

std::string canon(std::string_view s) {
  const auto br = s.find('[');
  if (br != std::string_view::npos) s = s.substr(0, br);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

int ColumnTable::find(std::string_view name) const {
  const std::string n = canon(name);
  for (size_t i = 0; i < names.size(); ++i)
    if (canon(names[i]) == n) return int(i);
  return -1;
}

Result<ColumnTable> parseColumnTable(std::string_view text, const std::string& where) {
  ColumnTable t;
  std::vector<std::string_view> fields;
  char delim = 0;
  bool header = true;
  std::string err;
  csv::LineSplitter lines;
  auto onLine = [&](std::string_view line, uint64_t no, bool overlong, bool) {
    if (!err.empty()) return;
    const std::string at = where + ":" + std::to_string(no) + ": ";
    if (overlong) {
      err = at + "line longer than 64 KiB";
      return;
    }
    if (line.find_first_not_of(" \t,;") == std::string_view::npos) return;  // blank
    if (header) {
      const auto c = std::count(line.begin(), line.end(), ',');
      const auto sc = std::count(line.begin(), line.end(), ';');
      const auto tb = std::count(line.begin(), line.end(), '\t');
      delim = (sc > c && sc >= tb) ? ';' : (tb > c && tb > sc) ? '\t' : ',';
      csv::splitFields(line, delim, fields);
      for (auto f : fields) {
        double dummy = 0;
        if (csv::parseNumber(f, dummy) == csv::NumberParse::Ok) {
          err = at + "expected a header row of column names, got the number \"" +
                csv::printable(f) + "\"";
          return;
        }
        t.names.emplace_back(f);
      }
      t.columns.resize(t.names.size());
      header = false;
      return;
    }
    csv::splitFields(line, delim, fields);
    if (fields.size() != t.names.size()) {
      err = at + std::to_string(fields.size()) + " fields, expected " +
            std::to_string(t.names.size()) + " (as in the header)";
      return;
    }
    for (size_t i = 0; i < fields.size(); ++i) {
      double v = 0;
      const auto r = csv::parseNumber(fields[i], v, delim != ',');
      if (r == csv::NumberParse::Empty) v = std::numeric_limits<double>::quiet_NaN();
      if (r == csv::NumberParse::Bad) {
        err = at + "column \"" + csv::printable(t.names[i]) + "\": expected a number, got \"" +
              csv::printable(fields[i]) + "\"";
        return;
      }
      t.columns[i].push_back(v);
    }
  };
  lines.feed(reinterpret_cast<const uint8_t*>(text.data()), text.size(), onLine);
  lines.finish(onLine);
  if (!err.empty()) return Error{err};
  if (t.names.empty()) return Error{where + ": empty (expected a CSV header and rows)"};
  if (t.rows() == 0) return Error{where + ": a header but no data rows"};
  return t;
}

}  // namespace rimu::attitude
