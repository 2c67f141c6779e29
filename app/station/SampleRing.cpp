// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/SampleRing.h"

#include <algorithm>
#include <limits>

namespace rimu::station {

namespace {
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
const char* const kNames[SampleRing::kPerBoard] = {"gyr.x", "gyr.y", "gyr.z", "acc.x", "acc.y",
                                                   "acc.z", "mag.x", "mag.y", "mag.z", "temp"};
}  // namespace

SampleRing::SampleRing(size_t capacity) : cap_(capacity) {}

void SampleRing::onDeviceInfo(const DeviceInfo& info) {
  std::lock_guard lock(mu_);
  rate_hz_ = info.rate_hz;
  const int n = int(info.boards.size());
  if (n != boards_) {
    boards_ = n;
    data_.assign(cap_ * size_t(n * kPerBoard), 0.0f);
    head_ = filled_ = 0;
  }
}

void SampleRing::onSensorFrame(const SensorFrame& f) {
  std::lock_guard lock(mu_);
  if (boards_ == 0 || f.n_boards != boards_) return;
  float* row = data_.data() + head_ * size_t(boards_ * kPerBoard);
  for (int b = 0; b < boards_; ++b) {
    const BoardSample& s = f.boards[size_t(b)];
    float* v = row + b * kPerBoard;
    const bool bad = s.has(kBoardError);
    for (int k = 0; k < 3; ++k) {
      v[k] = bad ? kNaNf : float(s.gyr_radps[k]);
      v[3 + k] = bad ? kNaNf : float(s.acc_mps2[k]);
      v[6 + k] = bad ? kNaNf : float(s.mag_uT[k]);
    }
    v[9] = float(s.temp_degC);
  }
  head_ = (head_ + 1) % cap_;
  filled_ = std::min(filled_ + 1, cap_);
}

std::vector<std::string> SampleRing::sampleChannels() const {
  std::lock_guard lock(mu_);
  std::vector<std::string> out;
  for (int b = 0; b < boards_; ++b)
    for (const char* n : kNames) out.push_back("b" + std::to_string(b + 1) + "." + n);
  return out;
}

bool SampleRing::samples(const std::string& channel, std::vector<double>& out,
                         double& rate_hz) const {
  std::lock_guard lock(mu_);
  int idx = -1;
  for (int b = 0; b < boards_ && idx < 0; ++b)
    for (int k = 0; k < kPerBoard; ++k)
      if (channel == "b" + std::to_string(b + 1) + "." + kNames[k]) idx = b * kPerBoard + k;
  if (idx < 0 || filled_ == 0) return false;
  const size_t stride = size_t(boards_ * kPerBoard);
  out.resize(filled_);
  const size_t first = (head_ + cap_ - filled_) % cap_;
  for (size_t i = 0; i < filled_; ++i)
    out[i] = double(data_[((first + i) % cap_) * stride + size_t(idx)]);
  rate_hz = rate_hz_;
  return true;
}

}  // namespace rimu::station
