// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/TableDecoder.h"

#include <charconv>
#include <cmath>
#include <cstring>

namespace rimu::formats {
namespace {

// Field numbers within a source.
//   Board: gyr xyz 0-2, acc 3-5, mag 6-8, temp 9
//   Stim:  gyr/dang 0-2, acc/dvel 3-5, incl 6-8, temp 9
//   Ahrs:  heading 0, pitch 1, roll 2, mag 3-5
//   Imu:   gyr 0-2, acc 3-5, mag 6-8, temp 9
//   Fused: gyr 0-2, acc 3-5, mag 6-8
constexpr int kStimFields = 10, kAhrsFields = 6, kFields = 10;

int axisOf(std::string_view a) {
  if (a == "x") return 0;
  if (a == "y") return 1;
  if (a == "z") return 2;
  return -1;
}

// sensor.axis -> field for board / imu / fused layouts; -1 if unknown.
int triadField(std::string_view sensor, std::string_view axis, bool temp_ok) {
  if (sensor == "temp" && axis.empty() && temp_ok) return 9;
  const int k = axisOf(axis);
  if (k < 0) return -1;
  if (sensor == "gyr") return k;
  if (sensor == "acc") return 3 + k;
  if (sensor == "mag") return 6 + k;
  return -1;
}

bool differs(const std::vector<double>& a, const double* b, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    const bool na = std::isnan(a[i]), nb = std::isnan(b[i]);
    if (na != nb || (!na && a[i] != b[i])) return true;
  }
  return false;
}

}  // namespace

TableDecoder::TableDecoder() = default;

bool TableDecoder::looksLikeTable(std::string_view h) {
  if (h.substr(0, 3) == "\xEF\xBB\xBF") h.remove_prefix(3);
  if (h.substr(0, 7) != "t_s,seq") return false;
  // at least one dotted channel name after t_s,seq
  return h.size() > 8 && h[7] == ',' && h.find('.', 8) != std::string_view::npos;
}

bool TableDecoder::header(std::string_view s) {
  std::vector<std::string_view> f;
  csv::splitFields(s, ',', f);
  if (f.size() < 3 || f[0] != "t_s" || f[1] != "seq") {
    error_ = "line 1: expected a RIMU table header 't_s,seq,<source>.<sensor>.<axis>,...', got '" +
             csv::printable(s) + "'";
    return false;
  }
  for (size_t i = 2; i < f.size(); ++i) {
    const std::string_view name = f[i];
    const size_t d1 = name.find('.');
    const std::string_view src = name.substr(0, d1);
    const std::string_view rest = d1 == std::string_view::npos ? "" : name.substr(d1 + 1);
    const size_t d2 = rest.find('.');
    const std::string_view sensor = rest.substr(0, d2);
    const std::string_view axis = d2 == std::string_view::npos ? "" : rest.substr(d2 + 1);
    Column c{Column::Board, 0, -1};
    if (src.size() >= 2 && src[0] == 'b') {
      int b = 0;
      auto [p, ec] = std::from_chars(src.data() + 1, src.data() + src.size(), b);
      if (ec == std::errc() && p == src.data() + src.size() && b >= 1 && b <= kMaxBoards) {
        c.kind = Column::Board;
        c.board = b - 1;
        c.field = triadField(sensor, axis, true);
        boards_ = std::max(boards_, b);
      }
    } else if (src == "imu" || src == "fused") {
      c.kind = src == "imu" ? Column::Imu : Column::Fused;
      c.field = triadField(sensor, axis, src == "imu");
      (src == "imu" ? hasImu_ : hasFused_) = true;
    } else if (src == "stim") {
      c.kind = Column::Stim;
      hasStim_ = true;
      const int k = axisOf(axis);
      if (sensor == "temp" && axis.empty())
        c.field = 9;
      else if (k >= 0 && (sensor == "gyr" || sensor == "dang")) {
        c.field = k;
        stimDang_ = sensor == "dang";
      } else if (k >= 0 && (sensor == "acc" || sensor == "dvel")) {
        c.field = 3 + k;
        stimDvel_ = sensor == "dvel";
      } else if (k >= 0 && sensor == "incl")
        c.field = 6 + k;
    } else if (src == "ahrs") {
      c.kind = Column::Ahrs;
      hasAhrs_ = true;
      if (sensor == "heading" && axis.empty())
        c.field = 0;
      else if (sensor == "pitch" && axis.empty())
        c.field = 1;
      else if (sensor == "roll" && axis.empty())
        c.field = 2;
      else if (sensor == "mag" && axisOf(axis) >= 0)
        c.field = 3 + axisOf(axis);
    }
    if (c.field < 0) {
      error_ = "line 1, column " + std::to_string(i + 1) + ": unknown channel '" +
               csv::printable(name) +
               "' (expected b<N>.gyr|acc|mag.x|y|z, b<N>.temp, stim.*, ahrs.*, imu.*, fused.*)";
      return false;
    }
    cols_.push_back(c);
  }
  values_.resize(cols_.size());
  prevStim_.assign(kStimFields, kNaN);
  prevAhrs_.assign(kAhrsFields, kNaN);
  return true;
}

void TableDecoder::feed(const uint8_t* data, size_t n, FrameSink& sink) {
  if (!error_.empty()) return;
  lines_.feed(data, n, [&](std::string_view s, uint64_t num, bool over, bool term) {
    line(s, num, over, term, sink);
  });
}

void TableDecoder::finish(FrameSink& sink) {
  if (error_.empty())
    lines_.finish([&](std::string_view s, uint64_t num, bool over, bool term) {
      line(s, num, over, term, sink);
    });
  gaps_.finish();
  stats_.gaps = gaps_.gaps();
  if (error_.empty() && !haveHeader_) error_ = "empty file: expected a RIMU table header";
  if (error_.empty()) error_ = csv::badRowVerdict(stats_.frames, stats_.malformed,
                                                   stats_.first_problem);
}

void TableDecoder::line(std::string_view s, uint64_t number, bool overlong, bool terminated,
                        FrameSink& sink) {
  if (!error_.empty()) return;
  if (!haveHeader_) {
    if (overlong) {
      error_ = "line 1: header longer than 64 KiB";
      return;
    }
    haveHeader_ = header(s);
    return;
  }
  if (overlong) {
    badLine(number, terminated, "longer than 64 KiB");
    return;
  }
  if (s.find_first_not_of(" \t") == std::string_view::npos) return;  // blank line
  csv::splitFields(s, ',', fields_);
  if (fields_.size() != cols_.size() + 2) {
    badLine(number, terminated,
            "expected " + std::to_string(cols_.size() + 2) + " fields, got " +
                std::to_string(fields_.size()));
    return;
  }
  row(number, terminated, sink);
}

void TableDecoder::row(uint64_t number, bool terminated, FrameSink& sink) {
  double t = 0, seq = 0;
  if (csv::parseNumber(fields_[0], t) != csv::NumberParse::Ok || !std::isfinite(t)) {
    badLine(number, terminated, "t_s '" + csv::printable(fields_[0]) + "' is not a number");
    return;
  }
  if (csv::parseNumber(fields_[1], seq) != csv::NumberParse::Ok || !(seq >= 0) ||
      seq > 4294967295.0 || seq != std::floor(seq)) {
    badLine(number, terminated, "seq '" + csv::printable(fields_[1]) + "' is not a count");
    return;
  }
  for (size_t i = 0; i < cols_.size(); ++i) {
    const auto r = csv::parseNumber(fields_[i + 2], values_[i]);
    if (r == csv::NumberParse::Empty)
      values_[i] = kNaN;
    else if (r == csv::NumberParse::Bad) {
      badLine(number, terminated,
              "column " + std::to_string(i + 3) + ": '" + csv::printable(fields_[i + 2]) +
                  "' is not a number");
      return;
    }
  }
  const auto useq = static_cast<uint32_t>(seq);
  // Time going back is an error, except where the device restarted (its seq
  // starts again too): `rimu decode` writes such a recording as it came.
  if (gaps_.before(t) && !(havePrevSeq_ && useq < prevSeq_)) {
    error_ = csv::timeBackwards(number, t, prevLine_, gaps_.previous());
    return;
  }
  gaps_.add(t);
  prevLine_ = number;
  prevSeq_ = useq;
  havePrevSeq_ = true;
  double stim[kStimFields], ahrs[kAhrsFields], imu[kFields], fused[kFields];
  std::fill(std::begin(stim), std::end(stim), kNaN);
  std::fill(std::begin(ahrs), std::end(ahrs), kNaN);
  std::fill(std::begin(imu), std::end(imu), kNaN);
  std::fill(std::begin(fused), std::end(fused), kNaN);
  SensorFrame f;
  f.t_s = t;
  f.t_us = t >= 0 && t < 1.8e13 ? uint64_t(std::llround(t * 1e6)) : 0;  // 1.8e13 s ~ 2^64 us
  f.seq = useq;
  f.n_boards = boards_;
  for (size_t i = 0; i < cols_.size(); ++i) {
    const Column& c = cols_[i];
    const double v = values_[i];
    switch (c.kind) {
      case Column::Board: {
        BoardSample& b = f.boards[size_t(c.board)];
        if (c.field < 3)
          b.gyr_radps[size_t(c.field)] = v;
        else if (c.field < 6)
          b.acc_mps2[size_t(c.field - 3)] = v;
        else if (c.field < 9)
          b.mag_uT[size_t(c.field - 6)] = v;
        else
          b.temp_degC = v;
        if (!std::isnan(v))
          b.status |= c.field < 3   ? kGyrFresh
                      : c.field < 6 ? kAccFresh
                      : c.field < 9 ? kMagFresh
                                    : kTempFresh;
        break;
      }
      case Column::Stim:
        stim[c.field] = v;
        break;
      case Column::Ahrs:
        ahrs[c.field] = v;
        break;
      case Column::Imu:
        imu[c.field] = v;
        break;
      case Column::Fused:
        fused[c.field] = v;
        break;
    }
  }
  if (hasStim_ && differs(prevStim_, stim, kStimFields)) {
    prevStim_.assign(stim, stim + kStimFields);
    StimSample s;
    s.t_s = t;
    s.seq = useq;
    s.gyr_output = stimDang_ ? StimOutput::Increment : StimOutput::Rate;
    s.acc_output = stimDvel_ ? StimOutput::Increment : StimOutput::Rate;
    for (int k = 0; k < 3; ++k) {
      s.gyr[k] = stim[k];
      s.acc[k] = stim[3 + k];
      s.incl[k] = stim[6 + k];
    }
    s.temp_degC[0] = stim[9];
    s.gyr_valid = !std::isnan(stim[0]);
    s.acc_valid = !std::isnan(stim[3]);
    s.incl_valid = !std::isnan(stim[6]);
    if (s.gyr_valid || s.acc_valid) sink.onStimSample(s);
  }
  if (hasAhrs_ && differs(prevAhrs_, ahrs, kAhrsFields)) {
    prevAhrs_.assign(ahrs, ahrs + kAhrsFields);
    AhrsSample a;
    a.t_s = t;
    a.seq = useq;
    a.heading_deg = ahrs[0];
    a.pitch_deg = ahrs[1];
    a.roll_deg = ahrs[2];
    a.mag_uT = {ahrs[3], ahrs[4], ahrs[5]};
    a.status = uint8_t((std::isnan(ahrs[0]) ? 0 : 1) | (std::isnan(ahrs[3]) ? 0 : 2));
    if (a.status) sink.onAhrsSample(a);
  }
  if (boards_ > 0) sink.onSensorFrame(f);
  if (hasImu_) {
    ImuSample m;
    m.t_s = t;
    m.index = useq;
    m.gyr_radps = {imu[0], imu[1], imu[2]};
    m.acc_mps2 = {imu[3], imu[4], imu[5]};
    m.mag_uT = {imu[6], imu[7], imu[8]};
    m.temp_degC = imu[9];
    sink.onImuSample(m);
  }
  if (hasFused_) {
    FusedSample fs;
    fs.t_s = t;
    fs.seq = useq;
    fs.gyr_radps = {fused[0], fused[1], fused[2]};
    fs.acc_mps2 = {fused[3], fused[4], fused[5]};
    fs.mag_uT = {fused[6], fused[7], fused[8]};
    sink.onFusedSample(fs);
  }
  ++stats_.frames;
}

}  // namespace rimu::formats
