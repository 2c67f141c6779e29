// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/StDatalogDecoder.h"

#include <array>
#include <cmath>
#include <numbers>

namespace rimu {
namespace {

// Standard gravity, exact by definition (3rd CGPM, 1901); the firmware's mg
// are thousandths of it.
constexpr double kG0 = 9.80665;
constexpr double kDegToRad = std::numbers::pi / 180;
constexpr double kSecondsPerDay = 86400;

constexpr std::array<std::string_view, 13> kDataLogCols{
    "T [ms]",       "AccX [mg]",    "AccY [mg]",     "AccZ [mg]",     "GyroX [mdps]",
    "GyroY [mdps]", "GyroZ [mdps]", "MagX [mgauss]", "MagY [mgauss]", "MagZ [mgauss]",
    "P [mB]",       "T [\u00B0C]",  "H [%]"};
constexpr std::array<std::string_view, 19> kAllMemsCols{"hh:mm:ss",
                                                        "AccX [mg]",
                                                        "AccY [mg]",
                                                        "AccZ [mg]",
                                                        "GyroX [mdps]",
                                                        "GyroY [mdps]",
                                                        "GyroZ [mdps]",
                                                        "MagX [mgauss]",
                                                        "MagY [mgauss]",
                                                        "MagZ [mgauss]",
                                                        "P [mB]",
                                                        "T1 [C]",
                                                        "T2 [C]",
                                                        "H [%]",
                                                        "qi",
                                                        "qj",
                                                        "qk",
                                                        "qs",
                                                        "Batt%"};
constexpr size_t kDataLogTempCol = 11, kAllMemsTempCol = 11, kAllMemsHumCol = 13;

// "T [°C]" as found in real files: UTF-8, Latin-1 (0xB0), U+FFFD after a bad
// re-encoding, or '?'.
bool isDegreeColumn(std::string_view f) {
  return f == "T [\u00B0C]" || f == "T [\260C]" || f == "T [\uFFFDC]" || f == "T [?C]";
}

// "hh:mm:ss" -> seconds of the day; false if it is not a time of day.
bool parseTimeOfDay(std::string_view s, double& tod_s) {
  int part[3] = {0, 0, 0};
  int idx = 0, digits = 0;
  for (const char c : s) {
    if (c == ':') {
      if (digits == 0 || ++idx > 2) return false;
      digits = 0;
    } else if (c >= '0' && c <= '9') {
      if (++digits > 2) return false;
      part[idx] = part[idx] * 10 + (c - '0');
    } else {
      return false;
    }
  }
  if (idx != 2 || digits == 0) return false;
  if (part[0] > 23 || part[1] > 59 || part[2] > 60) return false;  // 60: a leap second
  tod_s = part[0] * 3600.0 + part[1] * 60.0 + part[2];
  return true;
}

template <size_t N>
std::string joinHeader(const std::array<std::string_view, N>& cols) {
  std::string s;
  for (size_t i = 0; i < N; ++i) s += (i ? "," : "") + std::string(cols[i]);
  return s;
}

}  // namespace

void StDatalogDecoder::feed(const uint8_t* data, size_t n, FrameSink& sink) {
  if (failed_ || n == 0) return;
  lines_.feed(data, n, [&](std::string_view l, uint64_t num, bool overlong, bool term) {
    onLine(l, num, overlong, term, sink);
  });
}

void StDatalogDecoder::finish(FrameSink& sink) {
  if (!failed_) {
    lines_.finish([&](std::string_view l, uint64_t num, bool overlong, bool term) {
      onLine(l, num, overlong, term, sink);
    });
  }
  if (!failed_ && variant_ == Variant::Unknown) {
    failed_ = true;
    error_ = "ST DataLog: empty input, expected the header \"" +
             csv::printable(joinHeader(kDataLogCols), 400) + "\"";
  }
  gaps_.finish();
  stats_.gaps = gaps_.gaps();
  if (!failed_) {
    if (auto v = csv::badRowVerdict(stats_.frames, stats_.malformed, stats_.first_problem);
        !v.empty()) {
      failed_ = true;
      error_ = "ST DataLog: " + v;
    }
  }
}


void StDatalogDecoder::onLine(std::string_view line, uint64_t number, bool overlong,
                              bool terminated, FrameSink& sink) {
  if (failed_) return;
  if (variant_ == Variant::Unknown) {
    if (overlong) {
      failed_ = true;
      error_ = "ST DataLog line " + std::to_string(number) + ": longer than " +
               std::to_string(csv::LineSplitter::kMaxLineBytes) + " bytes, expected the header";
      return;
    }
    if (line.find_first_not_of(" \t") == std::string_view::npos) return;  // blank
    header(line, number);
    return;
  }
  if (line.find_first_not_of(" \t") == std::string_view::npos && !overlong) return;
  if (overlong) {
    ++row_index_;
    badLine(number, terminated,
        "longer than " + std::to_string(csv::LineSplitter::kMaxLineBytes) + " bytes");
    return;
  }
  row(line, number, terminated, sink);
}

void StDatalogDecoder::header(std::string_view line, uint64_t number) {
  csv::splitFields(line, ',', fields_);
  const bool allmems = !fields_.empty() && fields_[0] == "hh:mm:ss";
  std::vector<std::string_view> expected;
  if (allmems) {
    expected.assign(kAllMemsCols.begin(), kAllMemsCols.end());
  } else {
    expected.assign(kDataLogCols.begin(), kDataLogCols.end());
  }
  const std::string want = allmems ? std::string(kAllMemsHeader) : joinHeader(kDataLogCols);
  const std::string where = "ST DataLog line " + std::to_string(number) + ": ";
  std::string problem;
  bool all_numbers = true;
  for (auto f : fields_) {
    double v = 0;
    if (csv::parseNumber(f, v) != csv::NumberParse::Ok) all_numbers = false;
  }
  if (all_numbers) {
    problem = "no header, found a data row \"" + csv::printable(line, 60) + "\"";
  } else if (fields_.size() != expected.size()) {
    problem = "not a SensorTile " + std::string(allmems ? "ALLMEMS1" : "DataLog") +
              " header: found " + std::to_string(fields_.size()) + " columns \"" +
              csv::printable(line, 120) + "\", expected " + std::to_string(expected.size());
  } else {
    for (size_t i = 0; i < expected.size() && problem.empty(); ++i) {
      const bool ok = (!allmems && i == kDataLogTempCol) ? isDegreeColumn(fields_[i])
                                                         : fields_[i] == expected[i];
      if (!ok) {
        problem = "not a SensorTile " + std::string(allmems ? "ALLMEMS1" : "DataLog") +
                  " header: column " + std::to_string(i + 1) + " is \"" +
                  csv::printable(fields_[i], 40) + "\", expected \"" + csv::printable(expected[i]) +
                  "\"";
      }
    }
  }
  if (!problem.empty()) {
    failed_ = true;
    error_ = where + problem + "; expected header \"" + csv::printable(want, 400) + "\"";
    return;
  }
  variant_ = allmems ? Variant::AllMems : Variant::DataLog;
}

void StDatalogDecoder::row(std::string_view line, uint64_t number, bool terminated,
                           FrameSink& sink) {
  const uint64_t index = row_index_++;
  const bool allmems = variant_ == Variant::AllMems;
  const size_t n_expected = allmems ? kAllMemsCols.size() : kDataLogCols.size();
  csv::splitFields(line, ',', fields_);
  if (fields_.size() != n_expected) {
    badLine(number, terminated,
        std::to_string(fields_.size()) + " fields, expected " + std::to_string(n_expected));
    return;
  }
  std::array<double, 19> v{};
  for (size_t i = allmems ? 1 : 0; i < n_expected; ++i) {
    const std::string_view name = allmems ? kAllMemsCols[i] : kDataLogCols[i];
    const auto r = csv::parseNumber(fields_[i], v[i]);
    if (r != csv::NumberParse::Ok || std::isnan(v[i])) {
      badLine(number, terminated,
          "field " + std::to_string(i + 1) + " (" + csv::printable(name) + "): \"" +
              csv::printable(fields_[i], 40) + "\" is not a number");
      return;
    }
  }
  double t_s = 0, t_us = 0;
  if (allmems) {
    double tod = 0;
    if (!parseTimeOfDay(fields_[0], tod)) {
      badLine(number, terminated,
          "field 1 (hh:mm:ss): \"" + csv::printable(fields_[0], 40) + "\" is not a time of day");
      return;
    }
    // The RTC restarts at 00:00:00: a jump back by more than half a day is
    // the next day, a smaller one a real step back (an error below).
    if (has_tod_ && tod < prev_tod_s_ - kSecondsPerDay / 2) ++days_;
    has_tod_ = true;
    prev_tod_s_ = tod;
    t_s = static_cast<double>(days_) * kSecondsPerDay + tod;
    t_us = t_s * 1e6;
  } else {
    double t_ms = v[0];
    // HAL_GetTick() is a uint32 ms counter printed with %d: after 2^31 ms
    // (24.8 days) it prints negative. Undo that.
    if (t_ms < 0 && t_ms >= -2147483648.0 && t_ms == std::floor(t_ms)) t_ms += 4294967296.0;
    if (t_ms < 0 || t_ms > 1e15) {
      badLine(number, terminated,
          "field 1 (T [ms]): \"" + csv::printable(fields_[0], 40) + "\" is out of range");
      return;
    }
    t_s = t_ms / 1000;
    t_us = t_ms * 1000;
  }
  const size_t tc = allmems ? kAllMemsTempCol : kDataLogTempCol;
  const size_t hc = allmems ? kAllMemsHumCol : kDataLogTempCol + 1;

  SensorFrame f;
  f.t_s = t_s;
  f.t_us = static_cast<uint64_t>(std::llround(t_us));
  f.seq = static_cast<uint32_t>(index);
  f.n_boards = 1;
  BoardSample& b = f.boards[0];
  // Columns 1..3 acc [mg], 4..6 gyro [mdps], 7..9 mag [mgauss] (0.1 uT each:
  // 1 gauss = 100 uT). Divide first so that 1000 mdps is exactly 1 deg/s.
  for (size_t k = 0; k < 3; ++k) {
    b.acc_mps2[k] = v[1 + k] / 1000 * kG0;
    b.gyr_radps[k] = v[4 + k] / 1000 * kDegToRad;
    b.mag_uT[k] = v[7 + k] / 10;
  }
  // No cradle: the firmware prints 0.00 for T and 0.0 for H.
  b.temp_degC = (v[tc] == 0 && v[hc] == 0) ? kNaN : v[tc];
  b.status = kGyrFresh | kAccFresh | kMagFresh;
  if (!std::isnan(b.temp_degC)) b.status |= kTempFresh;
  if (gaps_.before(t_s)) {
    failed_ = true;
    error_ = "ST DataLog " + csv::timeBackwards(number, t_s, prev_line_, gaps_.previous());
    return;
  }
  gaps_.add(t_s);
  prev_line_ = number;
  ++stats_.frames;
  sink.onSensorFrame(f);
}

}  // namespace rimu
