// SPDX-License-Identifier: GPL-3.0-or-later
#include "calib/Recording.h"

#include <algorithm>
#include <cmath>

namespace rimu::calib {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kG0 = 9.80665;

bool finite3(const Vec3& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
}  // namespace

void Recorder::onDeviceInfo(const DeviceInfo& i) {
  if (i.rate_hz > 0) info_rate_ = i.rate_hz;
}

void Recorder::onSensorFrame(const SensorFrame& f) {
  if (r_.n_boards == 0) {
    r_.n_boards = f.n_boards;
    for (int b = 0; b < f.n_boards; ++b) r_.ids.push_back("b" + std::to_string(b + 1));
    r_.gyr.resize(size_t(f.n_boards));
    r_.acc.resize(size_t(f.n_boards));
    r_.temp.resize(size_t(f.n_boards));
    r_.mag.resize(size_t(f.n_boards));
  }
  r_.t_s.push_back(f.t_s);
  for (int b = 0; b < r_.n_boards; ++b) {
    const bool have = b < f.n_boards && !f.boards[size_t(b)].has(kBoardError);
    const BoardSample& s = f.boards[size_t(b)];
    r_.gyr[size_t(b)].push_back(have ? s.gyr_radps : kNaN3);
    r_.acc[size_t(b)].push_back(have ? s.acc_mps2 : kNaN3);
    r_.temp[size_t(b)].push_back(have ? s.temp_degC : kNaN);
    r_.mag[size_t(b)].push_back(have ? s.mag_uT : kNaN3);
  }
  r_.ahrs_mag.push_back(last_ahrs_mag_);
  r_.ref_gyr.push_back(kNaN3);
  r_.ref_acc.push_back(kNaN3);
}

void Recorder::onStimSample(const StimSample& s) {
  r_.stim_timing.push_back({s.t_s, s.counter, s.latency_s});
  if (r_.t_s.empty()) return;
  const double rate = info_rate_ > 0 ? info_rate_ : 125.0;
  const double dt = std::isnan(prev_stim_t_) ? 1.0 / rate : s.t_s - prev_stim_t_;
  prev_stim_t_ = s.t_s;
  if (std::abs(s.t_s - r_.t_s.back()) > 0.5 / rate) return;
  Vec3 g = s.gyr_valid ? s.gyr : kNaN3, a = s.acc_valid ? s.acc : kNaN3;
  if (s.gyr_output == StimOutput::Increment)
    for (auto& v : g) v = dt > 0 ? v / dt : kNaN;
  if (s.acc_output == StimOutput::Increment)
    for (auto& v : a) v = dt > 0 ? v / dt : kNaN;
  r_.ref_gyr.back() = g;
  r_.ref_acc.back() = a;
  r_.has_ref = true;
  if (std::isfinite(s.latency_s)) {
    lat_sum_ += s.latency_s;
    ++lat_n_;
  }
}

void Recorder::onAhrsSample(const AhrsSample& s) {
  if (!finite3(s.mag_uT) || !(s.status & 2)) return;  // bit 1: field valid
  last_ahrs_mag_ = s.mag_uT;
  r_.has_ahrs_mag = true;
}

Recording Recorder::take() {
  r_.rate_hz = info_rate_;
  if (!(r_.rate_hz > 0) && r_.t_s.size() > 1) {
    const double span = r_.t_s.back() - r_.t_s.front();
    if (span > 0) r_.rate_hz = double(r_.t_s.size() - 1) / span;
  }
  if (lat_n_) r_.ref_latency_s = lat_sum_ / double(lat_n_);
  Recording out = std::move(r_);
  r_ = Recording{};
  return out;
}

namespace {

// Clears flag[i] where, over the centred window [i - half, i + half], channel
// x[.][axis] has a NaN, a standard deviation above std_lim or |mean| above
// mean_lim. Prefix sums of x and x^2 (one pass).
void windowTest(const std::vector<Vec3>& x, int axis, size_t half, double std_lim,
                double mean_lim, std::vector<bool>& flag) {
  const size_t n = x.size();
  std::vector<double> s1(n + 1), s2(n + 1);
  std::vector<int> bad(n + 1);
  for (size_t i = 0; i < n; ++i) {
    const double v = x[i][size_t(axis)];
    const bool ok = std::isfinite(v);
    s1[i + 1] = s1[i] + (ok ? v : 0);
    s2[i + 1] = s2[i] + (ok ? v * v : 0);
    bad[i + 1] = bad[i] + (ok ? 0 : 1);
  }
  for (size_t i = 0; i < n; ++i) {
    if (!flag[i]) continue;
    const size_t a = i >= half ? i - half : 0, b = std::min(n, i + half + 1);
    if (bad[b] - bad[a] > 0 || b - a < 3) {
      flag[i] = false;
      continue;
    }
    const double m = double(b - a);
    const double mean = (s1[b] - s1[a]) / m;
    const double var = std::max(0.0, (s2[b] - s2[a]) / m - mean * mean);
    if (std::sqrt(var) > std_lim || std::abs(mean) > mean_lim) flag[i] = false;
  }
}

// Mean of the finite vectors of x[a, b) (NaN when none).
Vec3 meanOf(const std::vector<Vec3>& x, size_t a, size_t b) {
  Vec3 m{};
  size_t n = 0;
  for (size_t k = a; k < b && k < x.size(); ++k) {
    if (!finite3(x[k])) continue;
    for (size_t ax = 0; ax < 3; ++ax) m[ax] += x[k][ax];
    ++n;
  }
  if (n == 0) return kNaN3;
  for (auto& v : m) v /= double(n);
  return m;
}

size_t halfWindow(const Recording& r, double window_s) {
  const double rate = r.rate_hz > 0 ? r.rate_hz : 125.0;
  return std::max<size_t>(1, size_t(std::lround(window_s * rate / 2)));
}

// Runs of set flags longer than min_s after trimming trim_s at both ends,
// with their per-board means.
std::vector<Pose> intervals(const Recording& r, const std::vector<bool>& flag, double min_s,
                            double trim_s) {
  const double rate = r.rate_hz > 0 ? r.rate_hz : 125.0;
  const size_t trim = size_t(std::lround(trim_s * rate));
  std::vector<Pose> poses;
  size_t i = 0;
  const size_t n = r.frames();
  while (i < n) {
    if (!flag[i]) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < n && flag[j]) ++j;
    if (j - i > 2 * trim) {
      const size_t a = i + trim, b = j - trim;
      if (double(b - a) / rate >= min_s) {
        Pose p;
        p.first = a;
        p.last = b;
        p.t0_s = r.t_s[a];
        p.t1_s = r.t_s[b - 1];
        const double m = double(b - a);
        for (int bd = 0; bd < r.n_boards; ++bd) {
          Vec3 sa{}, sg{}, sq{};
          double st = 0;
          size_t nt = 0;
          for (size_t k = a; k < b; ++k) {
            for (size_t ax = 0; ax < 3; ++ax) {
              sa[ax] += r.acc[size_t(bd)][k][ax];
              sg[ax] += r.gyr[size_t(bd)][k][ax];
              sq[ax] += r.acc[size_t(bd)][k][ax] * r.acc[size_t(bd)][k][ax];
            }
            if (std::isfinite(r.temp[size_t(bd)][k])) {
              st += r.temp[size_t(bd)][k];
              ++nt;
            }
          }
          Vec3 sd{};
          for (size_t ax = 0; ax < 3; ++ax) {
            sa[ax] /= m;
            sg[ax] /= m;
            sd[ax] = std::sqrt(std::max(0.0, sq[ax] / m - sa[ax] * sa[ax]) / m);
          }
          p.acc.push_back(sa);
          p.gyr.push_back(sg);
          p.acc_std.push_back(sd);
          p.temp.push_back(nt ? st / double(nt) : kNaN);
          p.mag.push_back(meanOf(r.mag[size_t(bd)], a, b));
        }
        p.ahrs_mag = meanOf(r.ahrs_mag, a, b);
        if (r.has_ref) {
          Vec3 ra{}, rg{};
          size_t nr = 0;
          for (size_t k = a; k < b; ++k) {
            if (!finite3(r.ref_acc[k]) || !finite3(r.ref_gyr[k])) continue;
            for (size_t ax = 0; ax < 3; ++ax) {
              ra[ax] += r.ref_acc[k][ax];
              rg[ax] += r.ref_gyr[k][ax];
            }
            ++nr;
          }
          if (nr > 0)
            for (size_t ax = 0; ax < 3; ++ax) {
              p.ref_acc[ax] = ra[ax] / double(nr);
              p.ref_gyr[ax] = rg[ax] / double(nr);
            }
        }
        poses.push_back(std::move(p));
      }
    }
    i = j;
  }
  return poses;
}

}  // namespace

std::vector<bool> restFrames(const Recording& r, const StaticParams& o) {
  const size_t n = r.frames();
  std::vector<bool> rest(n, n > 0);
  if (n == 0) return rest;
  const size_t half = halfWindow(r, o.window_s);
  const double gstd = o.gyr_std_dps * kDeg, astd = o.acc_std_mg * 1e-3 * kG0;
  const double gmean = o.gyr_mean_dps * kDeg, rmax = o.ref_rate_dps * kDeg;
  for (int b = 0; b < r.n_boards; ++b)
    for (int k = 0; k < 3; ++k) {
      windowTest(r.gyr[size_t(b)], k, half, gstd, gmean, rest);
      windowTest(r.acc[size_t(b)], k, half, astd, 1e9, rest);
    }
  if (r.has_ref)
    for (size_t i = 0; i < n; ++i) {
      const Vec3& g = r.ref_gyr[i];
      if (finite3(g) && std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) > rmax) rest[i] = false;
    }
  return rest;
}

Result<std::vector<Pose>> detectPoses(const Recording& r, const StaticParams& o) {
  if (r.frames() == 0 || r.n_boards == 0) return Error{"no sensor frames in the recording"};
  return intervals(r, restFrames(r, o), o.min_s, o.trim_s);
}

Result<std::vector<Pose>> detectPlateaus(const Recording& r, const PlateauParams& o) {
  if (r.frames() == 0 || r.n_boards == 0) return Error{"no sensor frames in the recording"};
  const size_t n = r.frames();
  std::vector<bool> flat(n, true);
  const size_t half = halfWindow(r, o.window_s);
  for (int b = 0; b < r.n_boards; ++b)
    for (int k = 0; k < 3; ++k) windowTest(r.gyr[size_t(b)], k, half, o.gyr_std_dps * kDeg, 1e9, flat);
  // Turning: the boards' mean rate (over the boards) above min_rate_dps.
  for (size_t i = 0; i < n; ++i) {
    if (!flat[i]) continue;
    double sum = 0;
    int m = 0;
    for (int b = 0; b < r.n_boards; ++b) {
      const Vec3& g = r.gyr[size_t(b)][i];
      if (!finite3(g)) continue;
      sum += std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
      ++m;
    }
    if (m == 0 || sum / m < o.min_rate_dps * kDeg) flat[i] = false;
  }
  return intervals(r, flat, o.min_s, o.trim_s);
}

}  // namespace rimu::calib
