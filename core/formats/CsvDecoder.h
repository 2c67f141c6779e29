// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A generic CSV importer for one IMU, and the streaming text helpers that the
// CSV-based decoders (this one, StDatalogDecoder) share.
//
// Canonical layout (SI units, one header row, any column order):
//   t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z[,temp]
//   rad/s, m/s^2, uT, degC, s
// Each data row becomes one ImuSample (channel source "imu") through
// FrameSink::onImuSample.
//
// What is accepted:
// - Delimiter ',', ';' or tab, detected from the first line (the one that
//   occurs most often; ',' on a tie), or set in CsvOptions. Spaces around
//   fields are ignored, so ", " works too. A field in double quotes loses its
//   quotes (quoted delimiters are not supported). With ';' or tab a decimal
//   comma ("0,25") is accepted.
// - A unit in square brackets after a header name (`gyr_x [deg/s]`) is used
//   unless CsvOptions::units sets that group.
// - Columns are found by their canonical name (case-insensitive; the time
//   also as t, time, timestamp; temp also as temperature) or by
//   CsvOptions::columns. Unused columns are ignored and listed by
//   ignoredColumns().
// - Without a time column, CsvOptions::rate_hz gives t_s = index / rate_hz.
//   A single-column file (header or not) maps its column to
//   CsvOptions::single_column_field. A headerless file with several columns
//   needs a column map by position ("gyr_x=2": columns are numbered from 1).
// - Empty fields and "nan" are NaN for that channel; lines holding only
//   delimiters and spaces are skipped like blank lines.
// Counted, not fatal (DecodeStats): a row with the wrong number of fields, a
// non-number, an empty or NaN time, a line over 64 KiB -> malformed (a bad
// unterminated last line -> truncated) and skipped; a step over 1.5x the
// median of the first steps -> gaps (final after finish()).
// Fatal (error(), one line, nothing emitted): no header and no rate; no time
// column and no rate; a mapped column missing from the header; an unknown
// unit; a header without any usable column.
// Fatal after the rows before it (error(), one line naming the line): a time
// stamp before the previous row's (csv::kTimeBackwards); more than
// csv::kMaxBadRowFraction of the data rows malformed (judged by finish()).

#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "common/Result.h"
#include "protocol/Frames.h"

namespace rimu {

namespace csv {

// Splits a byte stream into lines, whatever the chunking: LF or CRLF ends, a
// UTF-8 byte order mark before the first line is dropped, a line longer than
// kMaxLineBytes (without its line end) is reported as overlong and never
// buffered beyond that bound.
class LineSplitter {
 public:
  static constexpr size_t kMaxLineBytes = 64 * 1024;

  // onLine(std::string_view text, uint64_t line_number_from_1, bool overlong,
  //        bool terminated)
  template <class F>
  void feed(const uint8_t* data, size_t n, F&& onLine) {
    size_t i = 0;
    while (i < n) {
      const void* nl = std::memchr(data + i, '\n', n - i);
      const size_t end = nl ? static_cast<size_t>(static_cast<const uint8_t*>(nl) - data) : n;
      const char* p = reinterpret_cast<const char*>(data + i);
      const size_t len = end - i;
      if (!nl) {
        append(p, len);
        break;
      }
      if (buf_.empty() && !overflow_) {
        deliver(std::string_view(p, len), true, onLine);  // the whole line is here: no copy
      } else {
        append(p, len);
        deliver(std::string_view(buf_), true, onLine);
      }
      buf_.clear();
      overflow_ = false;
      i = end + 1;
    }
  }
  template <class F>
  void finish(F&& onLine) {
    if (!buf_.empty() || overflow_) deliver(std::string_view(buf_), false, onLine);
    buf_.clear();
    overflow_ = false;
  }
  uint64_t lines() const { return line_no_; }

 private:
  void append(const char* p, size_t len) {
    if (overflow_) return;
    // +1: a CR that belongs to the line end.
    if (buf_.size() + len > kMaxLineBytes + 1) {
      overflow_ = true;
      buf_.clear();
      return;
    }
    buf_.append(p, len);
  }
  template <class F>
  void deliver(std::string_view s, bool terminated, F& onLine) {
    ++line_no_;
    if (overflow_) {
      onLine(std::string_view(), line_no_, true, terminated);
      return;
    }
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
    if (line_no_ == 1 && s.substr(0, 3) == "\xEF\xBB\xBF") s.remove_prefix(3);
    onLine(s, line_no_, s.size() > kMaxLineBytes, terminated);
  }
  std::string buf_;
  bool overflow_ = false;
  uint64_t line_no_ = 0;
};

// The bad-row rule of every text decoder (CSV, ST DataLog, RIMU table;
// docs/file-formats.md "Bad rows"): a file with more than 1 % of its data
// rows malformed is refused, since what is left is no longer the recording
// (one corrupt row in a hundred, an SD card sector say, is skipped and
// counted). Rows = rows emitted + malformed rows; a bad last line without a
// line end (an interrupted write) is truncated, not malformed, and does not
// count.
inline constexpr double kMaxBadRowFraction = 0.01;
// Empty when `bad` malformed rows beside `good` rows pass the rule, else the
// one-line reason: "3 of 4 data rows are malformed (more than 1 % are
// refused); first: line 2: ...".
std::string badRowVerdict(uint64_t good, uint64_t bad, const std::string& first_problem);

// Time stamps must not go backwards in a text recording (a time column, the
// DataLog's T [ms]): "line 31: time 0.2 s is before the previous row's 0.3 s
// (line 30); time stamps must not go backwards". Equal stamps are fine (the
// ALLMEMS1 log has 1 s resolution).
std::string timeBackwards(uint64_t line, double t_s, uint64_t prev_line, double prev_t_s);

// Counts discontinuities of a time column: a step backwards, or a step more
// than 1.5x the median of the first kWarmup positive steps. The warm-up steps
// are judged once the median is known, so the count is final after finish().
class GapCounter {
 public:
  static constexpr int kWarmup = 16;
  static constexpr double kFactor = 1.5;
  // True when t_s is before the previous time stamp added.
  bool before(double t_s) const { return has_prev_ && t_s < prev_; }
  double previous() const { return prev_; }
  void add(double t_s);
  void finish();
  uint64_t gaps() const { return gaps_; }
  double typicalStep() const { return typical_; }

 private:
  void settle();
  void judge(double step);
  bool has_prev_ = false, ready_ = false;
  double prev_ = 0, typical_ = 0;
  std::array<double, kWarmup> warm_{};
  int n_warm_ = 0;
  uint64_t gaps_ = 0;
};

// Splits `line` at `delim`, trimming spaces and tabs around each field and
// dropping one pair of surrounding double quotes. `out` is overwritten.
void splitFields(std::string_view line, char delim, std::vector<std::string_view>& out);

enum class NumberParse { Ok, Empty, Bad };
// A decimal number ("+1.5e3", "-2", "nan"); `decimal_comma` also accepts
// "0,25". Non-finite results other than NaN are Bad.
NumberParse parseNumber(std::string_view s, double& out, bool decimal_comma = false);

// `s` for an error message: control and non-ASCII bytes as \xHH, at most
// `max_chars` characters then "...".
std::string printable(std::string_view s, size_t max_chars = 80);

}  // namespace csv

// Canonical field name -> column name in the file (header text, with or
// without its "[unit]", case-insensitive; or a 1-based position for a file
// without a header). Fields: t_s (alias time), gyr_x..z, acc_x..z, mag_x..z,
// temp.
using CsvColumnMap = std::map<std::string, std::string>;

// Units per group; empty = the header's "[unit]" or else SI. Accepted names
// (case-insensitive):
//   time: s, ms, us, ns
//   gyr:  rad/s, deg/s (dps), mdps
//   acc:  m/s2 (m/s^2), g, mg            (g = 9.80665 m/s^2)
//   mag:  uT, nT, gauss, mgauss          (1 gauss = 100 uT)
//   temp: degC (C)
struct CsvUnits {
  std::string time, gyr, acc, mag, temp;
};

struct CsvOptions {
  // Explicit field -> column mapping; fields not named here are still found
  // by their canonical name.
  CsvColumnMap columns;
  // Unit per group, overriding a "[unit]" in the header.
  CsvUnits units;
  // Field delimiter; 0 = detect from the first line among ',', ';', '\t'.
  char delimiter = 0;
  // Sample rate [Hz] for files without a time column (t_s = index / rate_hz).
  // 0 = none. When the file has a time column, the column wins.
  double rate_hz = 0;
  // Field a lone, unmapped column goes to (single-column files); any field
  // but t_s.
  std::string single_column_field = "gyr_x";
};

class CsvDecoder : public Decoder {
 public:
  explicit CsvDecoder(CsvOptions options = {});
  void feed(const uint8_t* data, size_t n, FrameSink& sink) override;
  void finish(FrameSink& sink) override;

  // Header columns that feed no field (empty until the header is read), in
  // file order, as written in the header.
  const std::vector<std::string>& ignoredColumns() const { return ignored_; }
  // The delimiter in use (0 until the first line is read).
  char delimiter() const { return delim_; }

  // CLI helpers. parseColumnMap("t_s=time,gyr_x=wx"): comma-separated
  // field=column pairs. parseUnits("gyr=deg/s,acc=g,time=ms"): comma-separated
  // group=unit pairs. makeOptions: both plus the rate ("" and 0 = not given).
  // Errors name the item and list what is accepted.
  static Result<CsvColumnMap> parseColumnMap(std::string_view spec);
  static Result<CsvUnits> parseUnits(std::string_view spec);
  static Result<CsvOptions> makeOptions(std::string_view columns, std::string_view units,
                                        double rate_hz);

  // The canonical field names, in ImuSample order: t_s, gyr_x..z, acc_x..z,
  // mag_x..z, temp.
  static const std::array<const char*, 11>& fieldNames();

 private:
  enum class Phase { Header, Data, Failed };
  void onLine(std::string_view line, uint64_t number, bool overlong, bool terminated,
              FrameSink& sink);
  bool setup(std::string_view first_line, bool* first_is_data);
  void dataRow(std::string_view line, uint64_t number, bool terminated, FrameSink& sink);
  void fail(std::string message);

  CsvOptions opt_;
  Phase phase_ = Phase::Header;
  char delim_ = 0;
  bool decimal_comma_ = false;
  size_t n_cols_ = 0;
  std::array<int, 11> col_{};             // field -> column index, -1 = absent
  std::array<double, 11> mul_{}, div_{};  // field -> SI = value / div * mul
  std::vector<std::string> col_names_;    // for messages
  std::vector<std::string> ignored_;
  std::vector<std::string_view> fields_;  // reused per row
  uint64_t row_index_ = 0;
  uint64_t prev_line_ = 0;  // line of the previous time stamp
  csv::LineSplitter lines_;
  csv::GapCounter gaps_;
};

}  // namespace rimu
