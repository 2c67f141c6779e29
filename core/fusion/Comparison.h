// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The paper's comparisons of the fused output (de Alteriis et al., Sensors
// 2023, 23, 2508):
//  - Figure 8: the distribution of a static channel fused by the weighted
//    average (the Fuser's output), by the plain mean of the boards and by the
//    best single board (the board with the smallest standard deviation on
//    that body axis): mean, standard deviation, skewness, excess kurtosis and
//    the Jarque-Bera normality test JB = n/6 (S^2 + K^2/4) with its p-value
//    P(chi^2(2) > JB) = exp(-JB/2) (Jarque & Bera, Economics Letters 6, 1980).
//    Moments are accumulated online (Pebay's one-pass update of M2..M4), so
//    any recording length fits.
//  - Table 5: the fused raw measurements against the STIM300 reference: per
//    body axis the RMSE, mean and standard deviation of fused - STIM300. The
//    STIM300 datagram of a tick arrives after the sensor frame of that tick,
//    and the Fuser emits a sample one frame late: samples are paired by device
//    time (the nearest within half a frame period), whichever comes first.
//    STIM300 increments (dang / dvel) are turned into rates by the time since
//    the previous datagram; STIM300 axes are taken to body axes by R_b_stim.
// Samples before t_first + skip_s are left out of both.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fusion/Fuser.h"
#include "fusion/Mounting.h"
#include "protocol/Frames.h"

namespace rimu::fusion {

// One-pass central moments (NaN ignored).
class Moments {
 public:
  void add(double x);
  uint64_t n() const { return n_; }
  double mean() const { return n_ ? mean_ : kNaN; }
  double stddev() const;  // sample standard deviation (n - 1)
  double skewness() const;
  double excessKurtosis() const;

 private:
  uint64_t n_ = 0;
  double mean_ = 0, M2_ = 0, M3_ = 0, M4_ = 0;
};

struct DistributionStats {
  uint64_t n = 0;
  double mean = kNaN, stddev = kNaN, skewness = kNaN, excess_kurtosis = kNaN;
  double jarque_bera = kNaN, jb_p = kNaN;  // statistic and p-value
};
DistributionStats statsOf(const Moments& m);
DistributionStats statsOf(const std::vector<double>& x);

struct ChannelComparison {
  Sensor sensor = Sensor::Gyr;
  int axis = 0;  // body
  DistributionStats weighted, plain_mean, best_single;
  int best_board = -1;
};

struct ReferenceDiff {
  Sensor sensor = Sensor::Gyr;
  int axis = 0;
  uint64_t n = 0;
  double rmse = kNaN, mean = kNaN, stddev = kNaN;
};

struct ComparisonOptions {
  double skip_s = 0;
  Eigen::Matrix3d R_b_stim = Eigen::Matrix3d::Identity();
  double rate_hz = 0;  // pairing tolerance = 0.5 / rate; 0: DEVICE_INFO's, else 125
};

// Feed it the decoder's frames (board values, STIM300) and the Fuser's
// samples.
class Comparison : public FrameSink {
 public:
  Comparison(const Mounting& m, const ComparisonOptions& opt);
  void onDeviceInfo(const DeviceInfo& info) override;
  void onSensorFrame(const SensorFrame& f) override;
  void onStimSample(const StimSample& s) override;
  void onFusedSample(const FusedSample& s) override;

  // gyr x, y, z, acc x, y, z.
  std::vector<ChannelComparison> distribution() const;
  // gyr x, y, z, acc x, y, z against the STIM300; empty without STIM300 data.
  std::vector<ReferenceDiff> reference() const;
  // Both as text tables in display units (deg/s, m/s^2) for `rimu fuse --distribution`.
  std::string report() const;

 private:
  bool keep(double t_s);
  void pair(const Vec3& fg, const Vec3& fa, const Vec3& sg, const Vec3& sa);
  struct Timed {
    double t_s = 0;
    Vec3 gyr = kNaN3, acc = kNaN3;
    bool used = false;
  };
  static constexpr int kRing = 64;

  Mounting m_;
  ComparisonOptions opt_;
  std::vector<std::array<M33, 1>> R_;
  double rate_ = 0;
  bool haveT0_ = false;
  double t0_ = 0;
  std::array<Moments, 6> fused_, mean_;
  std::vector<std::array<Moments, 6>> board_;
  std::array<Moments, 6> diff_;
  std::array<double, 6> diffSq_{};
  std::array<Timed, kRing> stim_{}, fusedRing_{};
  int stimHead_ = 0, fusedHead_ = 0;
  bool haveStimPrev_ = false;
  double stimPrevT_ = 0;
};

}  // namespace rimu::fusion
