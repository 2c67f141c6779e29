// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Sensor noise for the simulator: a fast seedable RNG, standard normals, and
// one noise channel (one sensor axis) made of white noise, flicker noise
// (bias instability) and rate random walk.
//
// Random streams. Every channel component draws from its own generator,
// derived from (seed, stream id) with splitmix64, so adding a sensor, a fault
// or changing one channel's parameters never changes another channel's
// numbers. streamId() packs (source, sensor, axis, component).
//
// Generator: xoshiro256++ (Blackman & Vigna, "Scrambled linear pseudorandom
// number generators", ACM TOMS 47(4), 2021), state seeded by splitmix64 as
// its authors recommend. Normals: Marsaglia's polar method (Marsaglia & Bray,
// SIAM Review 6(3), 1964), both values of a pair used.
//
// Noise model of one channel, in SI units per sample at rate f_s (dt = 1/f_s):
//   white       sigma_w = N sqrt(f_s)            (N: ARW/VRW density, unit/sqrt(s))
//   flicker     sum of M first-order Gauss-Markov processes (bias instability B)
//   rate RW     b_k = b_{k-1} + K sqrt(dt) n_k    (K: unit/s/sqrt(s))
//
// Flicker band and approximation. The bank has 2 processes per decade with
// time constants T_j = 10^(j/2) s, j = -3 .. 9 (0.0316 s .. 31 623 s). The
// Allan variance of a GM process of variance s^2 and time constant T is
//   sigma_A^2(tau) = (2 s^2 T / tau) [1 - (T/(2 tau)) (3 - 4 e^{-tau/T} + e^{-2 tau/T})]
// The variances s_j^2 are fitted once (non-negative least squares on 81
// log-spaced taus, by construction independent of B) so that the summed Allan
// deviation equals 0.664 B over the band  tau = 0.1 s .. 10^4 s  to within
// +-0.5 % (kFlickerRipple; checked by the unit test). The band reaches down
// to 0.1 s because the IEEE model's flicker term is flat at every tau: a floor
// that rolled off below 1 s biased fitted white-noise levels low by a few per
// cent on boards whose flicker meets the white noise near 1 s. Below 0.1 s
// the floor rolls off (far under the white noise); beyond ~3x10^4 s it
// falls as tau^-1/2. Each process starts in its stationary distribution (so a
// random turn-on component of the bias is part of the flicker).
// A process with T_j > 50 dt is updated only every k_j = floor(T_j / (50 dt))
// samples (exact AR(1) step over k_j dt, value held in between); that
// changes its Allan variance only at tau < k_j dt, where it is < 2 % of its
// peak. On average ~3.7 updates per sample instead of 13 at 125 Hz.

#include <array>
#include <cmath>
#include <cstdint>

namespace rimu::sim {

inline uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  Rng() : Rng(0, 0) {}
  Rng(uint64_t seed, uint64_t stream);

  uint64_t next() {
    const uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Standard normal.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      // Uniform in (-1, 1).
      u = static_cast<double>(static_cast<int64_t>(next()) >> 11) * 0x1.0p-52;
      v = static_cast<double>(static_cast<int64_t>(next()) >> 11) * 0x1.0p-52;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    has_spare_ = true;
    return u * m;
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<uint64_t, 4> s_{};
  double spare_ = 0;
  bool has_spare_ = false;
};

// Stream ids: source 0..15 = boards, 16 = STIM300, 17 = AHRS; sensor 0 gyr,
// 1 acc, 2 mag, 3 temp, 4 incl, 5 attitude; axis 0..2; component 0 white,
// 1 flicker, 2 rate random walk.
enum class NoiseComponent : uint32_t { White = 0, Flicker = 1, RateRandomWalk = 2 };
inline constexpr uint64_t streamId(uint32_t source, uint32_t sensor, uint32_t axis,
                                   NoiseComponent c) {
  return (uint64_t{source} << 24) | (uint64_t{sensor} << 16) | (uint64_t{axis} << 8) |
         static_cast<uint64_t>(c);
}

// Parameters of one channel in SI units.
struct ChannelNoise {
  double white_density = 0;     // N: unit/sqrt(Hz) (rad/s/sqrt(Hz), m/s^2/sqrt(Hz))
  double bias_instability = 0;  // B: unit; the Allan floor is 0.664 B
  double rate_random_walk = 0;  // K: unit/sqrt(s)
};

// The flicker bank's layout (see above).
inline constexpr int kFlickerProcesses = 13;
inline constexpr double kFlickerBandLow_s = 0.1;
inline constexpr double kFlickerBandHigh_s = 1.0e4;
inline constexpr double kFlickerRipple = 0.005;
inline constexpr double kAllanFloorFactor = 0.664;  // sqrt(2 ln2 / pi), IEEE Std 952-1997
// Time constant of process j and its variance for B = 1 (the fitted shape).
double flickerTimeConstant_s(int j);
const std::array<double, kFlickerProcesses>& flickerUnitVariances();
// Closed-form Allan variance of a GM process of variance s2 and time constant T.
double gaussMarkovAllanVariance(double s2, double T_s, double tau_s);
// Allan variance of the whole bank for bias instability B.
double flickerAllanVariance(double bias_instability, double tau_s);

// One noise channel sampled at a fixed rate. All three components are always
// drawn (when their level is non-zero) from their own streams.
class NoiseChannel {
 public:
  struct Sample {
    double white = 0;    // white part
    double colored = 0;  // flicker + rate random walk
    double total() const { return white + colored; }
  };

  NoiseChannel() = default;
  NoiseChannel(const ChannelNoise& p, double rate_hz, uint64_t seed, uint32_t source,
               uint32_t sensor, uint32_t axis);

  Sample next() {
    Sample s;
    if (sigma_w_ > 0) s.white = sigma_w_ * white_.normal();
    if (n_gm_ > 0) {
      for (int j = 0; j < n_gm_; ++j) {
        Gm& g = gm_[j];
        if (--g.countdown == 0) {
          g.countdown = g.every;
          g.x = g.phi * g.x + g.q * flicker_.normal();
        }
      }
      double sum = 0;
      for (int j = 0; j < n_gm_; ++j) sum += gm_[j].x;
      s.colored = sum;
    }
    if (sigma_rw_ > 0) {
      rw_ += sigma_rw_ * rrw_.normal();
      s.colored += rw_;
    }
    return s;
  }

  double whiteSigmaPerSample() const { return sigma_w_; }
  // A new sample rate (the firmware's SET_RATE): the processes keep their
  // state, the per-sample steps are recomputed.
  void setRate(double rate_hz);

 private:
  struct Gm {
    double x = 0, phi = 0, q = 0;
    int every = 1, countdown = 1;
    double s2 = 0, T_s = 1;
  };
  Rng white_, flicker_, rrw_;
  ChannelNoise p_;
  double sigma_w_ = 0, sigma_rw_ = 0, rw_ = 0;
  int n_gm_ = 0;
  std::array<Gm, kFlickerProcesses> gm_{};
};

// A sensor's digital output low-pass, run at the output rate on the noise
// (docs/simulator.md "Output filters"): `sections` cascaded second-order
// Butterworth sections (bilinear transform with the corner pre-warped), unit
// DC gain, so the white-noise density at low frequency, the flicker floor and
// the random walk are unchanged and only the short-tau end of the Allan curve
// bends (slope shallower than -1/2 below a few filter time constants, as on a
// real LSM6DSM or ADIS16405). A corner at or above 0.45 x the output rate is
// outside the output's band: the filter is then a pass-through (the sampled
// output of a sensor filtered above its read-out Nyquist is white).
class OutputFilter {
 public:
  OutputFilter() = default;
  OutputFilter(double corner_hz, double rate_hz, int sections = 1);
  bool active() const { return n_ > 0; }
  double corner_hz() const { return corner_hz_; }
  void setRate(double rate_hz);
  double step(double x) {
    for (int i = 0; i < n_; ++i) {
      Biquad& q = q_[i];
      const double y = q.b0 * x + q.z1;
      q.z1 = q.b1 * x - q.a1 * y + q.z2;
      q.z2 = q.b2 * x - q.a2 * y;
      x = y;
    }
    return x;
  }

 private:
  struct Biquad {
    double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0, z1 = 0, z2 = 0;
  };
  double corner_hz_ = 0;
  int sections_ = 1;
  int n_ = 0;
  std::array<Biquad, 2> q_{};
};

}  // namespace rimu::sim
