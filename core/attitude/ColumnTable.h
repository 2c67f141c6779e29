// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A numeric CSV table with a header row, read whole: what `rimu compare`
// reads (rimu attitude output, BROAD truth, rimu decode/fuse CSV, any
// spreadsheet export). Delimiter ',', ';' or tab (detected from the header
// like CsvDecoder); empty fields and "nan" are NaN. Strict: a row with the
// wrong number of fields or a field that is not a number is an Error naming
// the file, the line, the column and what was expected.

#include <string>
#include <string_view>
#include <vector>

#include "common/Result.h"

namespace rimu::attitude {

struct ColumnTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[c][row]
  size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
  // Index of a column by name (case-insensitive, "[unit]" suffix ignored); -1 if absent.
  int find(std::string_view name) const;
  const std::vector<double>* column(std::string_view name) const {
    const int i = find(name);
    return i < 0 ? nullptr : &columns[size_t(i)];
  }
};

// `where` names the input in messages (a file name).
Result<ColumnTable> parseColumnTable(std::string_view text, const std::string& where);

}  // namespace rimu::attitude
