// SPDX-License-Identifier: GPL-3.0-or-later
#include "session/LiveStore.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rimu::session {

namespace {
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
}

LiveStore::LiveStore() : LiveStore(Options{}) {}
LiveStore::LiveStore(Options opt) : opt_(opt) {}

void LiveStore::setLayout(const DeviceInfo& info) {
  const int boards = int(info.boards.size());
  std::lock_guard lock(mu_);
  if (boards == boards_ && info.hasStim() == stim_ && info.hasAhrs() == ahrs_) return;
  boards_ = boards;
  stim_ = info.hasStim();
  ahrs_ = info.hasAhrs();
  desc_.clear();
  map_.clear();
  const char* axes[] = {"x", "y", "z"};
  for (int b = 0; b < boards; ++b) {
    const std::string src = "b" + std::to_string(b + 1);
    int i = 0;
    for (const char* sensor : {"gyr", "acc", "mag"})
      for (const char* a : axes) {
        desc_.push_back({src + '.' + sensor + '.' + a, src, sensor, a});
        map_.push_back({kCube, b * 10 + i++});
      }
    desc_.push_back({src + ".temp", src, "temp", ""});
    map_.push_back({kCube, b * 10 + 9});
  }
  if (boards > 0) {
    int i = 0;
    for (const char* sensor : {"gyr", "acc", "mag"})
      for (const char* a : axes) {
        desc_.push_back({std::string("fused.") + sensor + '.' + a, "fused", sensor, a});
        map_.push_back({kFused, i++});
      }
  }
  if (stim_) {
    int i = 0;
    for (const char* sensor : {"gyr", "acc"})
      for (const char* a : axes) {
        desc_.push_back({std::string("stim.") + sensor + '.' + a, "stim", sensor, a});
        map_.push_back({kStim, i++});
      }
    desc_.push_back({"stim.temp", "stim", "temp", ""});
    map_.push_back({kStim, 6});
  }
  if (ahrs_) {
    int i = 0;
    for (const char* a : axes) {
      desc_.push_back({std::string("ahrs.mag.") + a, "ahrs", "mag", a});
      map_.push_back({kAhrs, i++});
    }
    for (const char* a : {"heading", "pitch", "roll"}) {
      desc_.push_back({std::string("ahrs.") + a, "ahrs", "att", a});
      map_.push_back({kAhrs, i++});
    }
  }
  // Size the coarse levels to cover history_s at the device's rates.
  auto make = [&](int channels, double rate_hz) {
    MinMaxPyramid::Config c;
    c.channels = channels;
    c.raw_capacity = opt_.raw_capacity;
    c.history_samples = size_t(opt_.history_s * std::max(1.0, rate_hz));
    return std::make_unique<MinMaxPyramid>(c);
  };
  const double rate = info.rate_hz > 0 ? info.rate_hz : 125;
  streams_[kCube] = boards > 0 ? make(boards * 10, rate) : nullptr;
  streams_[kStim] = stim_ ? make(7, rate) : nullptr;
  streams_[kFused] = boards > 0 ? make(9, rate) : nullptr;
  streams_[kAhrs] = ahrs_ ? make(6, info.ahrs_rate_hz > 0 ? info.ahrs_rate_hz : rate) : nullptr;
  ++generation_;
}

void LiveStore::push(Stream s, double t, const float* v) {
  MinMaxPyramid* p = streams_[s].get();
  if (!p) return;
  if (!p->push(t, v)) {
    if (!std::isfinite(t)) return;
    p->clear();  // time went backwards: the device restarted
    ++restarts_;
    p->push(t, v);
  }
}

void LiveStore::addFrame(const SensorFrame& f) {
  std::lock_guard lock(mu_);
  if (!streams_[kCube]) return;
  const int nb = std::min(f.n_boards, boards_);
  scratch_.assign(size_t(boards_) * 10, kNaNf);
  for (int b = 0; b < nb; ++b) {
    const BoardSample& s = f.boards[size_t(b)];
    if (s.has(kBoardError)) continue;  // NaN: a gap in the plot
    float* o = scratch_.data() + b * 10;
    for (int a = 0; a < 3; ++a) {
      o[a] = float(s.gyr_radps[size_t(a)]);
      o[3 + a] = float(s.acc_mps2[size_t(a)]);
      o[6 + a] = float(s.mag_uT[size_t(a)]);
    }
    o[9] = float(s.temp_degC);
  }
  push(kCube, f.t_s, scratch_.data());
}

void LiveStore::addStim(const StimSample& s) {
  std::lock_guard lock(mu_);
  float v[7];
  std::fill(v, v + 7, kNaNf);
  // Increment outputs (rad, m/s per sample) are not rates: not plotted here.
  for (int a = 0; a < 3; ++a) {
    if (s.gyr_output == StimOutput::Rate && s.gyr_valid) v[a] = float(s.gyr[size_t(a)]);
    if (s.acc_output == StimOutput::Rate && s.acc_valid) v[3 + a] = float(s.acc[size_t(a)]);
  }
  v[6] = float(s.meanGyroTempDegC());
  push(kStim, s.t_s, v);
}

void LiveStore::addAhrs(const AhrsSample& a) {
  std::lock_guard lock(mu_);
  // Heading in [-180, 180]: a cube pointing near north (the demo, a bench)
  // would otherwise jump between 0 and 360 and draw a wall of lines.
  const float heading = float(std::remainder(a.heading_deg, 360.0));
  const float v[6] = {float(a.mag_uT[0]), float(a.mag_uT[1]), float(a.mag_uT[2]), heading,
                      float(a.pitch_deg), float(a.roll_deg)};
  push(kAhrs, a.t_s, v);
}

void LiveStore::addFused(const FusedSample& s) {
  std::lock_guard lock(mu_);
  float v[9];
  for (int a = 0; a < 3; ++a) {
    v[a] = float(s.gyr_radps[size_t(a)]);
    v[3 + a] = float(s.acc_mps2[size_t(a)]);
    v[6 + a] = float(s.mag_uT[size_t(a)]);
  }
  push(kFused, s.t_s, v);
}

void LiveStore::clear() {
  std::lock_guard lock(mu_);
  for (auto& s : streams_)
    if (s) s->clear();
}

uint64_t LiveStore::layoutGeneration() const {
  std::lock_guard lock(mu_);
  return generation_;
}

std::vector<widgets::ChannelDesc> LiveStore::channels() const {
  std::lock_guard lock(mu_);
  return desc_;
}

double LiveStore::latestTime_s() const {
  std::lock_guard lock(mu_);
  if (streams_[kCube] && streams_[kCube]->pushed()) return streams_[kCube]->latestTime_s();
  double t = std::numeric_limits<double>::quiet_NaN();
  for (const auto& s : streams_)
    if (s && s->pushed()) t = std::fmax(t, s->latestTime_s());
  return t;
}

void LiveStore::envelopes(const std::vector<int>& ids, double t0_s, double dt_s, int n,
                          std::vector<widgets::Envelope>& out) const {
  std::lock_guard lock(mu_);
  out.resize(ids.size());
  int level[kStreams];
  for (int s = 0; s < kStreams; ++s)
    level[s] = streams_[size_t(s)] ? streams_[size_t(s)]->levelFor(t0_s, dt_s) : 0;
  for (size_t i = 0; i < ids.size(); ++i) {
    const int id = ids[i];
    if (id < 0 || size_t(id) >= map_.size() || !streams_[map_[size_t(id)].stream]) {
      out[i].reset(t0_s, dt_s, size_t(std::max(0, n)));
      continue;
    }
    const Channel& c = map_[size_t(id)];
    streams_[c.stream]->envelopeAt(level[c.stream], c.index, t0_s, dt_s, n, out[i]);
  }
}

uint64_t LiveStore::samples(Stream s) const {
  std::lock_guard lock(mu_);
  return streams_[s] ? streams_[s]->pushed() : 0;
}

uint64_t LiveStore::restarts() const {
  std::lock_guard lock(mu_);
  return restarts_;
}

size_t LiveStore::memoryBytes() const {
  std::lock_guard lock(mu_);
  size_t n = sizeof(*this);
  for (const auto& s : streams_)
    if (s) n += s->memoryBytes();
  return n;
}

}  // namespace rimu::session
