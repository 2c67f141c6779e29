// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Shared types of the Allan characterization engine (issue "Allan
// characterization engine"). Conventions follow NIST SP 1065 and IEEE Std
// 952/647: data are "frequency" (rate: rad/s, m/s^2) or "phase" (their
// cumulative integral: rad, m/s) or per-sample increments (dtheta, dv).
// Deviations are in the rate's unit (rad/s or m/s^2), tau in seconds.
// NaN marks a missing sample (a gap); gaps are handled as in the
// gap-resistant ADEV, never by joining pieces.

#include <cstdint>
#include <string>
#include <vector>

namespace rimu::allan {

enum class InputKind { Rate, Integrated, Increments };
enum class DevType { OADEV, ADEV, MDEV, OHDEV };  // CLI names: oadev, adev, mdev, hdev

struct TauSpec {
  enum Kind { Octave, Decade, LogN, All, List } kind = Octave;
  int per_decade = 10;             // LogN
  std::vector<double> list_s;      // List: tau values in seconds (rounded to whole m)
  bool stable32_limit = true;      // largest m = N / stop ratio (OADEV 4, ADEV 5, MDEV 4, OHDEV 4)
};

// Power-law noise exponent alpha of S_y(f) ~ f^alpha: 2 white PM, 1 flicker PM,
// 0 white FM (= angle/velocity random walk for IMU rate data), -1 flicker FM
// (= bias instability), -2 random-walk FM (= rate random walk).
struct DevPoint {
  double tau_s = 0;
  int64_t m = 0;          // averaging factor, tau = m * tau0
  double dev = 0;         // the deviation
  double lo = 0, hi = 0;  // confidence bounds on dev
  double edf = 0;         // equivalent degrees of freedom
  uint64_t n = 0;         // number of terms summed
  int alpha = 0;          // noise type used for the edf
  bool alpha_identified = false;  // false: too few samples to identify; a default was used
};

struct DevResult {
  DevType type = DevType::OADEV;
  double tau0_s = 0;
  uint64_t samples = 0;   // input samples (rate samples; phase points - 1)
  uint64_t gaps = 0;      // missing samples
  double confidence = 0.683;
  std::vector<DevPoint> points;
};

}  // namespace rimu::allan
