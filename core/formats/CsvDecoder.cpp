// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/CsvDecoder.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace rimu {
namespace csv {

std::string badRowVerdict(uint64_t good, uint64_t bad, const std::string& first_problem) {
  const uint64_t rows = good + bad;
  if (bad == 0 || static_cast<double>(bad) <= kMaxBadRowFraction * static_cast<double>(rows))
    return {};
  return std::to_string(bad) + " of " + std::to_string(rows) +
         " data rows are malformed (more than 1 % are refused); first: " + first_problem;
}

std::string timeBackwards(uint64_t line, double t_s, uint64_t prev_line, double prev_t_s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "time %.9g s is before the previous row's %.9g s (line %llu)",
                t_s, prev_t_s, static_cast<unsigned long long>(prev_line));
  return "line " + std::to_string(line) + ": " + buf + "; time stamps must not go backwards";
}

void GapCounter::add(double t_s) {
  if (!has_prev_) {
    has_prev_ = true;
    prev_ = t_s;
    return;
  }
  const double step = t_s - prev_;
  prev_ = t_s;
  if (ready_) {
    judge(step);
    return;
  }
  warm_[static_cast<size_t>(n_warm_++)] = step;
  if (n_warm_ == kWarmup) settle();
}

void GapCounter::finish() {
  if (!ready_) settle();
}

void GapCounter::settle() {
  std::array<double, kWarmup> pos{};
  size_t n = 0;
  for (int i = 0; i < n_warm_; ++i) {
    if (warm_[static_cast<size_t>(i)] > 0) pos[n++] = warm_[static_cast<size_t>(i)];
  }
  if (n > 0) {
    std::sort(pos.begin(), pos.begin() + static_cast<std::ptrdiff_t>(n));
    typical_ = (n % 2 == 1) ? pos[n / 2] : 0.5 * (pos[n / 2 - 1] + pos[n / 2]);
  }
  ready_ = true;
  for (int i = 0; i < n_warm_; ++i) judge(warm_[static_cast<size_t>(i)]);
  n_warm_ = 0;
}

void GapCounter::judge(double step) {
  // Without a positive typical step (all time stamps equal so far) only steps
  // backwards count. The 1e-9 keeps decimal rounding (0.07 - 0.04 > 0.03) from
  // turning a step of exactly 1.5x into a gap.
  if (step < 0 || (typical_ > 0 && step > kFactor * typical_ * (1 + 1e-9))) ++gaps_;
}

void splitFields(std::string_view line, char delim, std::vector<std::string_view>& out) {
  out.clear();
  size_t start = 0;
  for (;;) {
    const size_t end = line.find(delim, start);
    std::string_view f =
        line.substr(start, end == std::string_view::npos ? line.npos : end - start);
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t')) f.remove_suffix(1);
    if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = f.substr(1, f.size() - 2);
    out.push_back(f);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
}

NumberParse parseNumber(std::string_view s, double& out, bool decimal_comma) {
  if (s.empty()) return NumberParse::Empty;
  if (s.front() == '+') {
    s.remove_prefix(1);
    if (s.empty() || s.front() == '-' || s.front() == '+') return NumberParse::Bad;
  }
  double v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    // A decimal comma: "0,25" with ';' or tab delimiters (European spreadsheets).
    if (!decimal_comma || s.size() > 64 || std::count(s.begin(), s.end(), ',') != 1) {
      return NumberParse::Bad;
    }
    char tmp[64];
    std::copy(s.begin(), s.end(), tmp);
    *std::find(tmp, tmp + s.size(), ',') = '.';
    r = std::from_chars(tmp, tmp + s.size(), v, std::chars_format::general);
    if (r.ec != std::errc() || r.ptr != tmp + s.size()) return NumberParse::Bad;
  }
  if (std::isinf(v)) return NumberParse::Bad;
  out = v;
  return NumberParse::Ok;
}

std::string printable(std::string_view s, size_t max_chars) {
  std::string out;
  for (const char c : s) {
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7F) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned>(u));
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace csv

namespace {

constexpr size_t kFields = 11;
constexpr size_t kTime = 0, kTemp = 10;
constexpr std::array<const char*, kFields> kFieldNames{
    "t_s", "gyr_x", "gyr_y", "gyr_z", "acc_x", "acc_y", "acc_z", "mag_x", "mag_y", "mag_z", "temp"};
constexpr double kPi = std::numbers::pi;
// Standard gravity, exact by definition (3rd CGPM, 1901).
constexpr double kG0 = 9.80665;

// SI value = file value / div * mul (dividing first keeps 1000 mdps exactly
// one degree per second).
struct UnitDef {
  const char* name;
  double mul, div;
};
struct Group {
  const char* name;
  const char* accepted;  // for error messages
  std::vector<UnitDef> units;
};

enum GroupId { kGTime = 0, kGGyr, kGAcc, kGMag, kGTemp };

const std::array<Group, 5>& groups() {
  static const std::array<Group, 5> g{{
      // Time: the divisor turns the column into seconds.
      {"time", "s, ms, us, ns", {{"s", 1, 1}, {"ms", 1, 1e3}, {"us", 1, 1e6}, {"ns", 1, 1e9}}},
      {"gyr",
       "rad/s, deg/s, dps, mdps",
       {{"rad/s", 1, 1}, {"deg/s", kPi / 180, 1}, {"dps", kPi / 180, 1}, {"mdps", kPi / 180, 1e3}}},
      {"acc",
       "m/s2, m/s^2, g, mg",
       {{"m/s2", 1, 1}, {"m/s^2", 1, 1}, {"g", kG0, 1}, {"mg", kG0, 1e3}}},
      // 1 gauss = 1e-4 T = 100 uT; 1 mgauss = 0.1 uT.
      {"mag",
       "uT, nT, gauss, mgauss",
       {{"ut", 1, 1},
        {"\xC2\xB5t", 1, 1},
        {"\xCE\xBCt", 1, 1},
        {"nt", 1, 1e3},
        {"gauss", 100, 1},
        {"mgauss", 1, 10}}},
      {"temp", "degC, C", {{"degc", 1, 1}, {"c", 1, 1}, {"\u00B0c", 1, 1}}},
  }};
  return g;
}

GroupId groupOf(size_t field) {
  if (field == kTime) return kGTime;
  if (field <= 3) return kGGyr;
  if (field <= 6) return kGAcc;
  if (field <= 9) return kGMag;
  return kGTemp;
}

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return r;
}

const UnitDef* findUnit(GroupId g, std::string_view name) {
  const std::string l = lower(name);
  for (const auto& u : groups()[g].units) {
    if (l == u.name) return &u;
  }
  return nullptr;
}

std::string unknownUnit(GroupId g, std::string_view name) {
  return "unknown " + std::string(groups()[g].name) + " unit \"" + csv::printable(name) +
         "\" (accepted: " + groups()[g].accepted + ")";
}

int fieldIndex(std::string_view name) {
  const std::string l = lower(name);
  if (l == "time") return 0;
  for (size_t i = 0; i < kFields; ++i) {
    if (l == kFieldNames[i]) return static_cast<int>(i);
  }
  return -1;
}

std::string fieldList() {
  std::string s;
  for (size_t i = 0; i < kFields; ++i) s += (i ? ", " : "") + std::string(kFieldNames[i]);
  return s;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// "gyr_x [deg/s]" -> name "gyr_x", unit "deg/s"; no brackets -> unit "".
void splitHeaderName(std::string_view raw, std::string_view& name, std::string_view& unit) {
  name = raw;
  unit = {};
  if (raw.size() >= 2 && raw.back() == ']') {
    const size_t open = raw.rfind('[');
    if (open != std::string_view::npos) {
      name = trim(raw.substr(0, open));
      unit = trim(raw.substr(open + 1, raw.size() - open - 2));
    }
  }
}

// Items of "a=b,c=d"; an empty item is skipped.
template <class F>
Status forEachPair(std::string_view spec, const char* what, F&& f) {
  size_t start = 0;
  while (start <= spec.size()) {
    size_t end = spec.find(',', start);
    if (end == std::string_view::npos) end = spec.size();
    const std::string_view item = trim(spec.substr(start, end - start));
    start = end + 1;
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string_view::npos) {
      return Error{std::string(what) + ": \"" + csv::printable(item) + "\" is not key=value"};
    }
    const std::string_view k = trim(item.substr(0, eq)), v = trim(item.substr(eq + 1));
    if (k.empty() || v.empty()) {
      return Error{std::string(what) + ": \"" + csv::printable(item) +
                   "\" needs a name on both sides of '='"};
    }
    Status s = f(k, v);
    if (!s) return s;
  }
  return okStatus();
}

}  // namespace

const std::array<const char*, 11>& CsvDecoder::fieldNames() { return kFieldNames; }

Result<CsvColumnMap> CsvDecoder::parseColumnMap(std::string_view spec) {
  CsvColumnMap map;
  Status s = forEachPair(spec, "column map", [&](std::string_view k, std::string_view v) -> Status {
    const int f = fieldIndex(k);
    if (f < 0) {
      return Error{"column map: unknown field \"" + csv::printable(k) +
                   "\" (fields: " + fieldList() + ")"};
    }
    const std::string key = kFieldNames[static_cast<size_t>(f)];
    if (map.count(key)) return Error{"column map: field \"" + key + "\" given twice"};
    map[key] = std::string(v);
    return okStatus();
  });
  if (!s) return s.error();
  return map;
}

Result<CsvUnits> CsvDecoder::parseUnits(std::string_view spec) {
  CsvUnits u;
  std::array<std::string*, 5> slot{&u.time, &u.gyr, &u.acc, &u.mag, &u.temp};
  Status s = forEachPair(spec, "units", [&](std::string_view k, std::string_view v) -> Status {
    const std::string l = lower(k);
    for (size_t g = 0; g < groups().size(); ++g) {
      if (l != groups()[g].name) continue;
      if (!findUnit(static_cast<GroupId>(g), v)) {
        return Error{"units: " + unknownUnit(static_cast<GroupId>(g), v)};
      }
      if (!slot[g]->empty()) return Error{"units: group \"" + l + "\" given twice"};
      *slot[g] = std::string(v);
      return okStatus();
    }
    return Error{"units: unknown group \"" + csv::printable(k) +
                 "\" (groups: time, gyr, acc, mag, temp)"};
  });
  if (!s) return s.error();
  return u;
}

Result<CsvOptions> CsvDecoder::makeOptions(std::string_view columns, std::string_view units,
                                           double rate_hz) {
  CsvOptions o;
  auto m = parseColumnMap(columns);
  if (!m) return m.error();
  auto u = parseUnits(units);
  if (!u) return u.error();
  if (!(rate_hz >= 0) || !std::isfinite(rate_hz)) {
    return Error{"rate: " + std::to_string(rate_hz) + " Hz is not a sample rate (expected > 0)"};
  }
  o.columns = std::move(m.value());
  o.units = std::move(u.value());
  o.rate_hz = rate_hz;
  return o;
}

CsvDecoder::CsvDecoder(CsvOptions options) : opt_(std::move(options)) {
  col_.fill(-1);
  const std::array<const std::string*, 5> units{&opt_.units.time, &opt_.units.gyr, &opt_.units.acc,
                                                &opt_.units.mag, &opt_.units.temp};
  for (size_t g = 0; g < units.size(); ++g) {
    if (!units[g]->empty() && !findUnit(static_cast<GroupId>(g), *units[g])) {
      fail("CSV options: " + unknownUnit(static_cast<GroupId>(g), *units[g]));
      return;
    }
  }
  for (const auto& [field, column] : opt_.columns) {
    if (fieldIndex(field) < 0) {
      fail("CSV options: unknown field \"" + csv::printable(field) +
           "\" in the column map (fields: " + fieldList() + ")");
      return;
    }
  }
  const int single = fieldIndex(opt_.single_column_field);
  if (single <= 0) {
    fail("CSV options: single-column field \"" + csv::printable(opt_.single_column_field) +
         "\" is not a data field (fields: " + fieldList().substr(5) + ")");
    return;
  }
  if (!(opt_.rate_hz >= 0) || !std::isfinite(opt_.rate_hz)) {
    fail("CSV options: rate " + std::to_string(opt_.rate_hz) + " Hz is not a sample rate");
    return;
  }
  const char d = opt_.delimiter;
  if (d == '\n' || d == '\r' || d == '"' || d == ' ') {
    fail("CSV options: delimiter must not be a space, quote or line end");
    return;
  }
}

void CsvDecoder::fail(std::string message) {
  error_ = std::move(message);
  phase_ = Phase::Failed;
}


void CsvDecoder::feed(const uint8_t* data, size_t n, FrameSink& sink) {
  if (phase_ == Phase::Failed || n == 0) return;
  lines_.feed(data, n, [&](std::string_view l, uint64_t num, bool overlong, bool term) {
    onLine(l, num, overlong, term, sink);
  });
}

void CsvDecoder::finish(FrameSink& sink) {
  if (phase_ != Phase::Failed) {
    lines_.finish([&](std::string_view l, uint64_t num, bool overlong, bool term) {
      onLine(l, num, overlong, term, sink);
    });
  }
  if (phase_ == Phase::Header) {
    fail("CSV: empty input, no header or data row (" + std::to_string(lines_.lines()) +
         " blank lines)");
  }
  if (col_[kTime] >= 0) gaps_.finish();
  stats_.gaps = gaps_.gaps();
  if (phase_ == Phase::Data) {
    if (auto v = csv::badRowVerdict(stats_.frames, stats_.malformed, stats_.first_problem);
        !v.empty())
      fail("CSV: " + v);
  }
}

void CsvDecoder::onLine(std::string_view line, uint64_t number, bool overlong, bool terminated,
                        FrameSink& sink) {
  if (phase_ == Phase::Failed) return;
  if (phase_ == Phase::Header) {
    if (overlong) {
      fail("CSV line " + std::to_string(number) + ": longer than " +
           std::to_string(csv::LineSplitter::kMaxLineBytes) + " bytes, not a header");
      return;
    }
    // Blank and delimiter-only lines before the header are skipped.
    if (line.find_first_not_of(" \t,;") == std::string_view::npos) return;
    bool first_is_data = false;
    if (!setup(line, &first_is_data)) {
      error_ = "CSV line " + std::to_string(number) + ": " + error_;
      return;
    }
    phase_ = Phase::Data;
    if (!first_is_data) return;
  }
  if (overlong) {
    ++row_index_;
    badLine(number, terminated,
        "longer than " + std::to_string(csv::LineSplitter::kMaxLineBytes) + " bytes");
    return;
  }
  dataRow(line, number, terminated, sink);
}

bool CsvDecoder::setup(std::string_view first, bool* first_is_data) {
  delim_ = opt_.delimiter;
  if (delim_ == 0) {
    const auto c = std::count(first.begin(), first.end(), ',');
    const auto s = std::count(first.begin(), first.end(), ';');
    const auto t = std::count(first.begin(), first.end(), '\t');
    delim_ = ',';
    if (s > c && s >= t) delim_ = ';';
    if (t > c && t > s) delim_ = '\t';
  }
  decimal_comma_ = delim_ != ',';
  csv::splitFields(first, delim_, fields_);
  n_cols_ = fields_.size();

  bool header = false;
  for (auto f : fields_) {
    double v = 0;
    if (csv::parseNumber(f, v, decimal_comma_) == csv::NumberParse::Bad) header = true;
  }
  *first_is_data = !header;

  std::vector<std::string_view> bare(n_cols_), unit(n_cols_);
  col_names_.clear();
  for (size_t i = 0; i < n_cols_; ++i) {
    if (header) {
      col_names_.emplace_back(fields_[i]);
      splitHeaderName(fields_[i], bare[i], unit[i]);
    } else {
      col_names_.push_back(std::to_string(i + 1));
    }
  }
  auto columnList = [&] {
    std::string s;
    for (size_t i = 0; i < n_cols_ && s.size() < 200; ++i) {
      s += (i ? ", " : "") + csv::printable(col_names_[i], 40);
    }
    return s;
  };
  const bool time_mapped = opt_.columns.count("t_s") || opt_.columns.count("time");

  if (!header && opt_.rate_hz <= 0 && !time_mapped) {
    error_ =
        "no header row (the first line is data) and no sample rate: give the rate (rate_hz, "
        "--rate) or a header with a time column";
    phase_ = Phase::Failed;
    return false;
  }

  std::vector<bool> used(n_cols_, false);
  // Explicit mapping first.
  for (const auto& [fname, cname] : opt_.columns) {
    const auto f = static_cast<size_t>(fieldIndex(fname));
    int found = -1;
    if (header) {
      const std::string want = lower(trim(cname));
      for (size_t i = 0; i < n_cols_ && found < 0; ++i) {
        if (lower(col_names_[i]) == want || lower(bare[i]) == want) found = static_cast<int>(i);
      }
    } else {
      int pos = 0;
      auto r = std::from_chars(cname.data(), cname.data() + cname.size(), pos);
      if (r.ec == std::errc() && r.ptr == cname.data() + cname.size() && pos >= 1 &&
          static_cast<size_t>(pos) <= n_cols_) {
        found = pos - 1;
      }
    }
    if (found < 0) {
      error_ = "column map " + std::string(kFieldNames[f]) + "=" + csv::printable(cname) +
               ": no column \"" + csv::printable(cname) + "\"" +
               (header ? " in the header (columns: " + columnList() + ")"
                       : " in a file without header and with " + std::to_string(n_cols_) +
                             " columns (give positions 1.." + std::to_string(n_cols_) + ")");
      phase_ = Phase::Failed;
      return false;
    }
    col_[f] = found;
    used[static_cast<size_t>(found)] = true;
  }
  // Then canonical names for the fields not mapped.
  if (header) {
    for (size_t f = 0; f < kFields; ++f) {
      if (col_[f] >= 0) continue;
      for (size_t i = 0; i < n_cols_; ++i) {
        if (used[i]) continue;
        const std::string b = lower(bare[i]);
        bool match = b == kFieldNames[f];
        if (f == kTime) match = match || b == "t" || b == "time" || b == "timestamp";
        if (f == kTemp) match = match || b == "temperature";
        if (match) {
          col_[f] = static_cast<int>(i);
          used[i] = true;
          break;
        }
      }
    }
  }
  bool any_data = false;
  for (size_t f = 1; f < kFields; ++f) any_data = any_data || col_[f] >= 0;
  if (!any_data && n_cols_ == 1 && !used[0]) {
    const auto f = static_cast<size_t>(fieldIndex(opt_.single_column_field));
    col_[f] = 0;
    used[0] = true;
    any_data = true;
  }
  if (col_[kTime] < 0 && opt_.rate_hz <= 0) {
    error_ =
        "no time column (t_s, t, time or timestamp, or a column map entry t_s=...) and no sample "
        "rate (rate_hz, --rate); columns: " +
        columnList();
    phase_ = Phase::Failed;
    return false;
  }
  if (!any_data) {
    error_ = header ? "no known column in the header (columns: " + columnList() +
                          "); expected names among " + fieldList() + " or a column map"
                    : "a file without header and with " + std::to_string(n_cols_) +
                          " columns needs a column map by position (e.g. gyr_x=1,gyr_y=2)";
    phase_ = Phase::Failed;
    return false;
  }
  // Units: option, else the header's [unit], else SI.
  const std::array<const std::string*, 5> opt_units{
      &opt_.units.time, &opt_.units.gyr, &opt_.units.acc, &opt_.units.mag, &opt_.units.temp};
  for (size_t f = 0; f < kFields; ++f) {
    if (col_[f] < 0) continue;
    const GroupId g = groupOf(f);
    const auto c = static_cast<size_t>(col_[f]);
    std::string_view u = *opt_units[g];
    if (u.empty()) u = unit[c];
    const UnitDef* def = u.empty() ? &groups()[g].units[0] : findUnit(g, u);
    if (!def) {
      error_ = "column \"" + csv::printable(col_names_[c]) + "\": " + unknownUnit(g, u);
      phase_ = Phase::Failed;
      return false;
    }
    mul_[f] = def->mul;
    div_[f] = def->div;
  }
  ignored_.clear();
  for (size_t i = 0; i < n_cols_; ++i) {
    if (!used[i]) ignored_.push_back(col_names_[i]);
  }
  return true;
}

void CsvDecoder::dataRow(std::string_view line, uint64_t number, bool terminated, FrameSink& sink) {
  // Blank lines and lines of empty fields only (",,,," from spreadsheets) are
  // no rows.
  bool blank = true;
  for (const char c : line) {
    if (c != ' ' && c != '\t' && c != delim_) {
      blank = false;
      break;
    }
  }
  if (blank) return;
  const uint64_t index = row_index_++;
  csv::splitFields(line, delim_, fields_);
  if (fields_.size() != n_cols_) {
    badLine(number, terminated,
        std::to_string(fields_.size()) + " fields, expected " + std::to_string(n_cols_));
    return;
  }
  std::array<double, kFields> v{};
  v.fill(kNaN);
  for (size_t f = 0; f < kFields; ++f) {
    if (col_[f] < 0) continue;
    const auto c = static_cast<size_t>(col_[f]);
    double x = kNaN;
    const auto r = csv::parseNumber(fields_[c], x, decimal_comma_);
    if (r == csv::NumberParse::Bad) {
      badLine(number, terminated,
          "column \"" + csv::printable(col_names_[c], 40) + "\": \"" +
              csv::printable(fields_[c], 40) + "\" is not a number");
      return;
    }
    if (r == csv::NumberParse::Empty) x = kNaN;
    if (f == kTime && std::isnan(x)) {
      badLine(number, terminated,
          "column \"" + csv::printable(col_names_[c], 40) +
              "\": " + (r == csv::NumberParse::Empty ? "empty time" : "time is NaN"));
      return;
    }
    v[f] = x / div_[f] * mul_[f];
  }
  ImuSample s;
  s.index = index;
  if (col_[kTime] >= 0) {
    s.t_s = v[kTime];
    if (gaps_.before(s.t_s)) {
      fail("CSV " + csv::timeBackwards(number, s.t_s, prev_line_, gaps_.previous()));
      return;
    }
    gaps_.add(s.t_s);
    prev_line_ = number;
  } else {
    s.t_s = static_cast<double>(index) / opt_.rate_hz;
  }
  s.gyr_radps = {v[1], v[2], v[3]};
  s.acc_mps2 = {v[4], v[5], v[6]};
  s.mag_uT = {v[7], v[8], v[9]};
  s.temp_degC = v[kTemp];
  ++stats_.frames;
  sink.onImuSample(s);
}

}  // namespace rimu
