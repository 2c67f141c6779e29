// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/FrameTable.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

namespace rimu::formats {
namespace {
const char* const kAxes[3] = {"x", "y", "z"};
void triad(std::vector<std::string>& v, const std::string& prefix) {
  for (const char* a : kAxes) v.push_back(prefix + "." + a);
}
bool incrementMode(int unitCode) { return unitCode == 1 || unitCode == 3 || unitCode == 4; }
}  // namespace

std::vector<std::string> stimChannelNames(bool incGyr, bool incAcc, bool incl) {
  std::vector<std::string> v;
  triad(v, incGyr ? "stim.dang" : "stim.gyr");
  triad(v, incAcc ? "stim.dvel" : "stim.acc");
  if (incl) triad(v, "stim.incl");
  v.push_back("stim.temp");
  return v;
}

std::vector<std::string> imuChannelNames() {
  std::vector<std::string> v;
  triad(v, "imu.gyr");
  triad(v, "imu.acc");
  triad(v, "imu.mag");
  v.push_back("imu.temp");
  return v;
}

std::vector<std::string> fusedChannelNames() {
  std::vector<std::string> v;
  triad(v, "fused.gyr");
  triad(v, "fused.acc");
  triad(v, "fused.mag");
  return v;
}

std::vector<std::string> cubeChannelNames(const DeviceInfo& info) {
  std::vector<std::string> v;
  for (size_t b = 0; b < info.boards.size(); ++b) {
    const std::string p = "b" + std::to_string(b + 1);
    triad(v, p + ".gyr");
    triad(v, p + ".acc");
    triad(v, p + ".mag");
    v.push_back(p + ".temp");
  }
  if (info.hasStim()) {
    for (auto& s : stimChannelNames(incrementMode(info.stim_gyro_mode & 7),
                                    incrementMode(info.stim_acc_mode), true))
      v.push_back(std::move(s));
  }
  if (info.hasAhrs()) {
    v.insert(v.end(), {"ahrs.heading", "ahrs.pitch", "ahrs.roll"});
    triad(v, "ahrs.mag");
  }
  return v;
}

namespace {
constexpr int kCacheBits = 14;
constexpr size_t kFlushAt = size_t(1) << 16;  // bytes of rows buffered before a write
constexpr size_t kRowRoom = size_t(1) << 14;  // free bytes at a row's start: > any row + 32
}  // namespace

CsvFrameWriter::CsvFrameWriter(std::FILE* out) : out_(out) {
  line_.resize(kFlushAt + kRowRoom);
  Cached empty;
  const double nan = kNaN;
  std::memcpy(&empty.bits, &nan, sizeof nan);  // never looked up: NaN is written as ""
  cache_.assign(size_t(1) << kCacheBits, empty);
}

void CsvFrameWriter::begin(Mode m, std::vector<std::string> cols) {
  mode_ = m;
  columns_ = {"t_s", "seq"};
  for (auto& c : cols) columns_.push_back(std::move(c));
  if (!out_) return;
  std::string h;
  for (size_t i = 0; i < columns_.size(); ++i) h += (i ? "," : "") + columns_[i];
  h += '\n';
  if (std::fwrite(h.data(), 1, h.size(), out_) != h.size()) failed_ = true;
}

void CsvFrameWriter::num(double v) {
  char* p = line_.data() + pos_;
  *p++ = ',';
  ++pos_;
  if (std::isnan(v)) return;
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof v);
  Cached& c = cache_[(bits * 0x9E3779B97F4A7C15ull) >> (64 - kCacheBits)];
  if (c.bits != bits) {
    auto r = std::to_chars(c.text, c.text + sizeof c.text, v);
    c.bits = bits;
    c.len = static_cast<uint8_t>(r.ptr - c.text);
  }
  std::memcpy(p, c.text, sizeof c.text);  // fixed size: one move; the row room covers it
  pos_ += c.len;
}

void CsvFrameWriter::rowStart(double t_s, uint64_t seq) {
  // Room for the widest row (16 boards and the references: < 200 fields of
  // at most 25 characters) and the 32-byte moves of num().
  if (line_.size() - pos_ < kRowRoom) line_.resize(pos_ + kRowRoom);
  char* p = line_.data() + pos_;
  char* end = p + 64;
  auto r = std::to_chars(p, end, t_s);
  *r.ptr++ = ',';
  r = std::to_chars(r.ptr, end, seq);
  pos_ = size_t(r.ptr - line_.data());
}

void CsvFrameWriter::endRow() {
  line_[pos_++] = '\n';
  ++rows_;
  if (pos_ < kFlushAt) return;
  if (out_ && std::fwrite(line_.data(), 1, pos_, out_) != pos_) failed_ = true;
  pos_ = 0;
}

void CsvFrameWriter::onDeviceInfo(const DeviceInfo& info) {
  // The table's columns are fixed by the first DEVICE_INFO; a later one with a
  // different board count cannot change the header (decode says so in stats).
  if (!haveInfo_) {
    info_ = info;
    haveInfo_ = true;
  }
}

void CsvFrameWriter::stimFields(const StimSample& s) {
  for (double v : s.gyr) num(v);
  for (double v : s.acc) num(v);
  if (stimIncl_)
    for (double v : s.incl) num(v);
  num(s.meanGyroTempDegC());
}

void CsvFrameWriter::onSensorFrame(const SensorFrame& f) {
  if (mode_ == Mode::None) {
    if (!haveInfo_) {
      // Formats without DEVICE_INFO (ST DataLog): the boards the frame has,
      // no references.
      info_ = DeviceInfo{};
      info_.boards.resize(size_t(f.n_boards));
      haveInfo_ = true;
    }
    stimCols_ = info_.hasStim();
    ahrsCols_ = info_.hasAhrs();
    begin(Mode::Cube, cubeChannelNames(info_));
  }
  if (mode_ != Mode::Cube) return;
  if (!out_) {  // statistics only: count, format nothing
    ++rows_;
    return;
  }
  rowStart(f.t_s, f.seq);
  const int n = std::min<int>(f.n_boards, int(info_.boards.size()));
  for (int b = 0; b < int(info_.boards.size()); ++b) {
    const BoardSample& s = b < n ? f.boards[b] : BoardSample{};
    for (double v : s.gyr_radps) num(v);
    for (double v : s.acc_mps2) num(v);
    for (double v : s.mag_uT) num(v);
    num(s.temp_degC);
  }
  if (stimCols_) {
    if (haveStim_) {
      stimFields(stim_);
    } else {
      for (int i = 0; i < 10; ++i) num(kNaN);
    }
  }
  if (ahrsCols_) {
    const AhrsSample& a = haveAhrs_ ? ahrs_ : AhrsSample{};
    num(a.heading_deg);
    num(a.pitch_deg);
    num(a.roll_deg);
    for (double v : a.mag_uT) num(v);
  }
  endRow();
}

void CsvFrameWriter::onStimSample(const StimSample& s) {
  if (mode_ == Mode::None && !haveInfo_) {
    stimIncl_ = !std::isnan(s.incl[0]);
    begin(Mode::Stim, stimChannelNames(s.gyr_output == StimOutput::Increment,
                                       s.acc_output == StimOutput::Increment, stimIncl_));
  }
  if (mode_ == Mode::Stim) {
    if (!out_) {
      ++rows_;
      return;
    }
    rowStart(s.t_s, s.seq);
    stimFields(s);
    endRow();
    return;
  }
  stim_ = s;
  haveStim_ = true;
}

void CsvFrameWriter::onAhrsSample(const AhrsSample& a) {
  ahrs_ = a;
  haveAhrs_ = true;
}

void CsvFrameWriter::onImuSample(const ImuSample& s) {
  if (mode_ == Mode::None) begin(Mode::Imu, imuChannelNames());
  if (mode_ != Mode::Imu) return;
  if (!out_) {
    ++rows_;
    return;
  }
  rowStart(s.t_s, s.index);
  for (double v : s.gyr_radps) num(v);
  for (double v : s.acc_mps2) num(v);
  for (double v : s.mag_uT) num(v);
  num(s.temp_degC);
  endRow();
}

void CsvFrameWriter::onFusedSample(const FusedSample& s) {
  if (mode_ == Mode::None) begin(Mode::Fused, fusedChannelNames());
  if (mode_ != Mode::Fused) return;
  if (!out_) {
    ++rows_;
    return;
  }
  rowStart(s.t_s, s.seq);
  for (double v : s.gyr_radps) num(v);
  for (double v : s.acc_mps2) num(v);
  for (double v : s.mag_uT) num(v);
  endRow();
}

Status CsvFrameWriter::flush(const std::string& what) {
  if (out_ && pos_ > 0 && std::fwrite(line_.data(), 1, pos_, out_) != pos_) failed_ = true;
  pos_ = 0;
  if (out_ && std::fflush(out_) != 0) failed_ = true;
  if (failed_) return Error{"cannot write " + what + ": " + std::strerror(errno)};
  return okStatus();
}

}  // namespace rimu::formats
