// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/Comparison.h"

#include <cmath>
#include <cstdio>

namespace rimu::fusion {

namespace {
const char* const kSensorNames[3] = {"gyr", "acc", "mag"};
constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
}  // namespace

// P. Pebay, "Formulas for robust, one-pass parallel computation of
// covariances and arbitrary-order statistical moments", Sandia SAND2008-6212.
void Moments::add(double x) {
  if (!std::isfinite(x)) return;
  const double n1 = double(n_);
  ++n_;
  const double n = double(n_);
  const double delta = x - mean_, dn = delta / n, dn2 = dn * dn, t1 = delta * dn * n1;
  mean_ += dn;
  M4_ += t1 * dn2 * (n * n - 3 * n + 3) + 6 * dn2 * M2_ - 4 * dn * M3_;
  M3_ += t1 * dn * (n - 2) - 3 * dn * M2_;
  M2_ += t1;
}

double Moments::stddev() const { return n_ > 1 ? std::sqrt(M2_ / double(n_ - 1)) : kNaN; }
double Moments::skewness() const {
  return n_ > 2 && M2_ > 0 ? std::sqrt(double(n_)) * M3_ / std::pow(M2_, 1.5) : kNaN;
}
double Moments::excessKurtosis() const {
  return n_ > 3 && M2_ > 0 ? double(n_) * M4_ / (M2_ * M2_) - 3 : kNaN;
}

DistributionStats statsOf(const Moments& m) {
  DistributionStats s;
  s.n = m.n();
  s.mean = m.mean();
  s.stddev = m.stddev();
  s.skewness = m.skewness();
  s.excess_kurtosis = m.excessKurtosis();
  if (std::isfinite(s.skewness) && std::isfinite(s.excess_kurtosis)) {
    s.jarque_bera =
        double(s.n) / 6 * (s.skewness * s.skewness + s.excess_kurtosis * s.excess_kurtosis / 4);
    s.jb_p = std::exp(-s.jarque_bera / 2);  // chi^2(2) survival
  }
  return s;
}

DistributionStats statsOf(const std::vector<double>& x) {
  Moments m;
  for (double v : x) m.add(v);
  return statsOf(m);
}

Comparison::Comparison(const Mounting& m, const ComparisonOptions& opt) : m_(m), opt_(opt) {
  R_.resize(m.boards.size());
  for (size_t b = 0; b < m.boards.size(); ++b)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R_[b][0].a[i][j] = m.boards[b].R_bs(i, j);
  board_.resize(m.boards.size());
  rate_ = opt.rate_hz;
}

void Comparison::onDeviceInfo(const DeviceInfo& info) {
  if (rate_ <= 0 && info.rate_hz > 0) rate_ = info.rate_hz;
}

bool Comparison::keep(double t_s) {
  if (!haveT0_) {
    haveT0_ = true;
    t0_ = t_s;
  }
  return t_s >= t0_ + opt_.skip_s;
}

void Comparison::onSensorFrame(const SensorFrame& f) {
  if (!keep(f.t_s)) return;
  const int n = std::min<int>(f.n_boards, int(R_.size()));
  std::array<double, 6> sum{};
  std::array<int, 6> cnt{};
  for (int b = 0; b < n; ++b) {
    const BoardSample& s = f.boards[size_t(b)];
    const Vec3 g = Fuser::toBody(R_[size_t(b)][0], s.gyr_radps);
    const Vec3 a = Fuser::toBody(R_[size_t(b)][0], s.acc_mps2);
    for (int k = 0; k < 3; ++k) {
      const double v[2] = {g[size_t(k)], a[size_t(k)]};
      for (int j = 0; j < 2; ++j) {
        const size_t c = size_t(j * 3 + k);
        if (!std::isfinite(v[j]) || (s.status & kBoardError)) continue;
        board_[size_t(b)][c].add(v[j]);
        sum[c] += v[j];
        ++cnt[c];
      }
    }
  }
  for (size_t c = 0; c < 6; ++c)
    if (cnt[c]) mean_[c].add(sum[c] / cnt[c]);
}

void Comparison::pair(const Vec3& fg, const Vec3& fa, const Vec3& sg, const Vec3& sa) {
  for (int k = 0; k < 3; ++k) {
    const double d[2] = {fg[size_t(k)] - sg[size_t(k)], fa[size_t(k)] - sa[size_t(k)]};
    for (int j = 0; j < 2; ++j) {
      if (!std::isfinite(d[j])) continue;
      diff_[size_t(j * 3 + k)].add(d[j]);
      diffSq_[size_t(j * 3 + k)] += d[j] * d[j];
    }
  }
}

void Comparison::onFusedSample(const FusedSample& s) {
  if (!keep(s.t_s)) return;
  for (int k = 0; k < 3; ++k) {
    fused_[size_t(k)].add(s.gyr_radps[size_t(k)]);
    fused_[size_t(3 + k)].add(s.acc_mps2[size_t(k)]);
  }
  const double tol = 0.5 / (rate_ > 0 ? rate_ : 125);
  int best = -1;
  double bestDt = tol;
  for (int i = 0; i < kRing; ++i) {
    const Timed& t = stim_[size_t(i)];
    if (t.used || !std::isfinite(t.gyr[0])) continue;
    const double dt = std::abs(t.t_s - s.t_s);
    if (dt < bestDt) {
      bestDt = dt;
      best = i;
    }
  }
  if (best >= 0) {
    stim_[size_t(best)].used = true;
    pair(s.gyr_radps, s.acc_mps2, stim_[size_t(best)].gyr, stim_[size_t(best)].acc);
    return;
  }
  fusedRing_[size_t(fusedHead_)] = Timed{s.t_s, s.gyr_radps, s.acc_mps2, false};
  fusedHead_ = (fusedHead_ + 1) % kRing;
}

void Comparison::onStimSample(const StimSample& s) {
  const double dt = haveStimPrev_ ? s.t_s - stimPrevT_ : 0;
  haveStimPrev_ = true;
  stimPrevT_ = s.t_s;
  if (!keep(s.t_s)) return;
  Vec3 g = s.gyr, a = s.acc;
  if (s.gyr_output == StimOutput::Increment || s.acc_output == StimOutput::Increment) {
    if (!(dt > 0)) return;
    if (s.gyr_output == StimOutput::Increment)
      for (auto& v : g) v /= dt;
    if (s.acc_output == StimOutput::Increment)
      for (auto& v : a) v /= dt;
  }
  if (!s.gyr_valid) g = kNaN3;
  if (!s.acc_valid) a = kNaN3;
  Vec3 gb{0, 0, 0}, ab{0, 0, 0};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      gb[size_t(i)] += opt_.R_b_stim(i, j) * g[size_t(j)];
      ab[size_t(i)] += opt_.R_b_stim(i, j) * a[size_t(j)];
    }
  const double tol = 0.5 / (rate_ > 0 ? rate_ : 125);
  for (int i = 0; i < kRing; ++i) {
    Timed& f = fusedRing_[size_t(i)];
    if (f.used || !std::isfinite(f.gyr[0]) || std::abs(f.t_s - s.t_s) >= tol) continue;
    f.used = true;
    pair(f.gyr, f.acc, gb, ab);
    return;
  }
  stim_[size_t(stimHead_)] = Timed{s.t_s, gb, ab, false};
  stimHead_ = (stimHead_ + 1) % kRing;
}

std::vector<ChannelComparison> Comparison::distribution() const {
  std::vector<ChannelComparison> out;
  for (size_t c = 0; c < 6; ++c) {
    ChannelComparison r;
    r.sensor = c < 3 ? Sensor::Gyr : Sensor::Acc;
    r.axis = int(c % 3);
    r.weighted = statsOf(fused_[c]);
    r.plain_mean = statsOf(mean_[c]);
    double bestStd = 0;
    for (size_t b = 0; b < board_.size(); ++b) {
      const double sd = board_[b][c].stddev();
      if (std::isfinite(sd) && (r.best_board < 0 || sd < bestStd)) {
        bestStd = sd;
        r.best_board = int(b);
      }
    }
    if (r.best_board >= 0) r.best_single = statsOf(board_[size_t(r.best_board)][c]);
    out.push_back(r);
  }
  return out;
}

std::vector<ReferenceDiff> Comparison::reference() const {
  std::vector<ReferenceDiff> out;
  bool any = false;
  for (const auto& d : diff_) any = any || d.n() > 0;
  if (!any) return out;
  for (size_t c = 0; c < 6; ++c) {
    ReferenceDiff r;
    r.sensor = c < 3 ? Sensor::Gyr : Sensor::Acc;
    r.axis = int(c % 3);
    r.n = diff_[c].n();
    if (r.n) {
      r.mean = diff_[c].mean();
      r.stddev = diff_[c].stddev();
      r.rmse = std::sqrt(diffSq_[c] / double(r.n));
    }
    out.push_back(r);
  }
  return out;
}

std::string Comparison::report() const {
  std::string s;
  char line[320];
  auto row = [&](const char* what, const DistributionStats& d, double k) {
    std::snprintf(line, sizeof line, "  %-14s %9llu %13.6g %12.6g %9.4f %9.4f %12.4g %9.3g\n", what,
                  (unsigned long long)d.n, d.mean * k, d.stddev * k, d.skewness, d.excess_kurtosis,
                  d.jarque_bera, d.jb_p);
    s += line;
  };
  s += "distribution of the static channels (paper Fig. 8); gyr in deg/s, acc in m/s^2\n";
  for (const auto& c : distribution()) {
    const double k = c.sensor == Sensor::Gyr ? kRadToDeg : 1.0;
    std::snprintf(line, sizeof line, "%s body %c:  %-12s %9s %13s %12s %9s %9s %12s %9s\n",
                  kSensorNames[int(c.sensor)], "xyz"[c.axis], "", "n", "mean", "std", "skewness",
                  "ex.kurt", "jarque-bera", "p");
    s += line;
    row("weighted", c.weighted, k);
    row("plain mean", c.plain_mean, k);
    std::string best = "best single";
    if (c.best_board >= 0 && size_t(c.best_board) < m_.boards.size())
      best = "best " + m_.boards[size_t(c.best_board)].id;
    row(best.c_str(), c.best_single, k);
  }
  const auto ref = reference();
  if (ref.empty()) {
    s += "STIM300 reference: none in the input\n";
    return s;
  }
  s += "fused - STIM300 (paper Table 5); gyr in deg/s, acc in m/s^2\n";
  std::snprintf(line, sizeof line, "  %-8s %9s %13s %13s %13s\n", "channel", "n", "rmse", "mean",
                "std");
  s += line;
  for (const auto& r : ref) {
    const double k = r.sensor == Sensor::Gyr ? kRadToDeg : 1.0;
    const std::string ch = std::string(kSensorNames[int(r.sensor)]) + "." + "xyz"[r.axis];
    std::snprintf(line, sizeof line, "  %-8s %9llu %13.6g %13.6g %13.6g\n", ch.c_str(),
                  (unsigned long long)r.n, r.rmse * k, r.mean * k, r.stddev * k);
    s += line;
  }
  return s;
}

}  // namespace rimu::fusion
