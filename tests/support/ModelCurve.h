// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An ideal Allan deviation curve of known IEEE 952 terms, for the slope-fit
// and characterization-view tests: sigma(tau) = sqrt(N^2 / tau + (0.664 B)^2
// + K^2 tau / 3) on octave taus from 8 ms, bands +-10 %, edf 100.
#include <cmath>
#include <cstdint>

#include "allan/NoiseParams.h"
#include "allan/Types.h"

namespace rimu::test {

inline allan::DevResult modelCurve(double N, double B, double K) {
  allan::DevResult r;
  r.tau0_s = 0.008;
  r.samples = 1 << 24;
  for (int64_t m = 1; m <= (1 << 20); m *= 2) {
    allan::DevPoint p;
    p.m = m;
    p.tau_s = double(m) * r.tau0_s;
    const double fb = allan::kFlickerFloor * B;
    p.dev = std::sqrt(N * N / p.tau_s + fb * fb + K * K * p.tau_s / 3);
    p.lo = p.dev * 0.9;
    p.hi = p.dev * 1.1;
    p.edf = 100;
    r.points.push_back(p);
  }
  return r;
}

}  // namespace rimu::test
