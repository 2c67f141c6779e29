// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/Noise.h"

#include <Eigen/Dense>
#include <algorithm>
#include <vector>

namespace rimu::sim {

Rng::Rng(uint64_t seed, uint64_t stream) {
  // Two splitmix64 passes decorrelate neighbouring seeds and stream ids; the
  // four state words then come from one splitmix64 sequence (never all zero
  // in practice: splitmix64 is a bijection of a counter).
  uint64_t a = seed;
  uint64_t b = stream ^ 0xD1B54A32D192ED03ull;
  uint64_t x = splitmix64(a) ^ (splitmix64(b) * 0x9E3779B97F4A7C15ull);
  for (auto& w : s_) w = splitmix64(x);
  if ((s_[0] | s_[1] | s_[2] | s_[3]) == 0) s_[0] = 1;
}

double flickerTimeConstant_s(int j) { return std::pow(10.0, 0.5 * (j - 3)); }

double gaussMarkovAllanVariance(double s2, double T_s, double tau_s) {
  const double r = T_s / tau_s;
  const double e1 = std::exp(-tau_s / T_s);
  const double bracket = 1.0 - 0.5 * r * (3.0 - 4.0 * e1 + e1 * e1);
  return 2.0 * s2 * r * bracket;
}

namespace {

std::array<double, kFlickerProcesses> fitUnitVariances() {
  // Targets: sum_j w_j A_j(tau_i) = 1 on 81 log-spaced taus over the band
  // (20 per decade); w >= 0 by an active-set loop (drop the most negative
  // weight and re-solve). Scaled by 0.664^2 at the end.
  constexpr int kTaus = 81;
  Eigen::MatrixXd A(kTaus, kFlickerProcesses);
  for (int i = 0; i < kTaus; ++i) {
    const double tau =
        kFlickerBandLow_s * std::pow(kFlickerBandHigh_s / kFlickerBandLow_s, i / double(kTaus - 1));
    for (int j = 0; j < kFlickerProcesses; ++j)
      A(i, j) = gaussMarkovAllanVariance(1.0, flickerTimeConstant_s(j), tau);
  }
  std::vector<bool> active(kFlickerProcesses, true);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(kFlickerProcesses);
  for (int iter = 0; iter < kFlickerProcesses; ++iter) {
    std::vector<int> idx;
    for (int j = 0; j < kFlickerProcesses; ++j)
      if (active[j]) idx.push_back(j);
    Eigen::MatrixXd Aa(kTaus, static_cast<Eigen::Index>(idx.size()));
    for (size_t c = 0; c < idx.size(); ++c) Aa.col(static_cast<Eigen::Index>(c)) = A.col(idx[c]);
    const Eigen::VectorXd sol = Aa.colPivHouseholderQr().solve(Eigen::VectorXd::Ones(kTaus));
    w.setZero();
    int worst = -1;
    double worst_v = 0;
    for (size_t c = 0; c < idx.size(); ++c) {
      w(idx[c]) = sol(static_cast<Eigen::Index>(c));
      if (sol(static_cast<Eigen::Index>(c)) < worst_v) {
        worst_v = sol(static_cast<Eigen::Index>(c));
        worst = idx[c];
      }
    }
    if (worst < 0) break;
    active[static_cast<size_t>(worst)] = false;
  }
  std::array<double, kFlickerProcesses> out{};
  for (int j = 0; j < kFlickerProcesses; ++j)
    out[static_cast<size_t>(j)] = std::max(0.0, w(j)) * kAllanFloorFactor * kAllanFloorFactor;
  return out;
}

}  // namespace

const std::array<double, kFlickerProcesses>& flickerUnitVariances() {
  static const std::array<double, kFlickerProcesses> v = fitUnitVariances();
  return v;
}

double flickerAllanVariance(double bias_instability, double tau_s) {
  const auto& v = flickerUnitVariances();
  double sum = 0;
  for (int j = 0; j < kFlickerProcesses; ++j)
    sum += gaussMarkovAllanVariance(v[static_cast<size_t>(j)], flickerTimeConstant_s(j), tau_s);
  return sum * bias_instability * bias_instability;
}

NoiseChannel::NoiseChannel(const ChannelNoise& p, double rate_hz, uint64_t seed, uint32_t source,
                           uint32_t sensor, uint32_t axis)
    : white_(seed, streamId(source, sensor, axis, NoiseComponent::White)),
      flicker_(seed, streamId(source, sensor, axis, NoiseComponent::Flicker)),
      rrw_(seed, streamId(source, sensor, axis, NoiseComponent::RateRandomWalk)),
      p_(p) {
  if (p.bias_instability > 0) {
    const auto& unit = flickerUnitVariances();
    const double b2 = p.bias_instability * p.bias_instability;
    for (int j = 0; j < kFlickerProcesses; ++j) {
      const double s2 = unit[static_cast<size_t>(j)] * b2;
      if (s2 <= 0) continue;
      Gm g;
      g.s2 = s2;
      g.T_s = flickerTimeConstant_s(j);
      // Stationary start: x ~ N(0, s2); the exact AR(1) step keeps it so.
      g.x = std::sqrt(s2) * flicker_.normal();
      gm_[static_cast<size_t>(n_gm_++)] = g;
    }
  }
  setRate(rate_hz);
}

void NoiseChannel::setRate(double rate_hz) {
  const double dt = 1.0 / rate_hz;
  sigma_w_ = p_.white_density * std::sqrt(rate_hz);
  sigma_rw_ = p_.rate_random_walk * std::sqrt(dt);
  for (int j = 0; j < n_gm_; ++j) {
    Gm& g = gm_[static_cast<size_t>(j)];
    g.every = std::max(1, static_cast<int>(g.T_s / (50.0 * dt)));
    g.phi = std::exp(-g.every * dt / g.T_s);
    g.q = std::sqrt(g.s2 * (1.0 - g.phi * g.phi));
    g.countdown = g.every;
  }
}

OutputFilter::OutputFilter(double corner_hz, double rate_hz, int sections)
    : corner_hz_(corner_hz), sections_(std::max(1, std::min(2, sections))) {
  setRate(rate_hz);
}

void OutputFilter::setRate(double rate_hz) {
  n_ = 0;
  if (!(corner_hz_ > 0) || !(rate_hz > 0) || corner_hz_ >= 0.45 * rate_hz) return;
  // Second-order Butterworth low-pass, bilinear transform with pre-warping:
  // K = tan(pi fc / fs), Q = 1/sqrt(2).
  const double K = std::tan(3.14159265358979323846 * corner_hz_ / rate_hz);
  const double Q = 0.70710678118654752440;
  const double norm = 1.0 / (1.0 + K / Q + K * K);
  Biquad b;
  b.b0 = K * K * norm;
  b.b1 = 2.0 * b.b0;
  b.b2 = b.b0;
  b.a1 = 2.0 * (K * K - 1.0) * norm;
  b.a2 = (1.0 - K / Q + K * K) * norm;
  for (int i = 0; i < sections_; ++i) {
    // Keep the state across a rate change (a SET_RATE): only the taps change.
    b.z1 = q_[i].z1;
    b.z2 = q_[i].z2;
    q_[i] = b;
  }
  n_ = sections_;
}

}  // namespace rimu::sim
