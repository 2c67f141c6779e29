// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A channel decimated to buckets: the smallest and largest sample of each
// bucket of time [t0_s + i*dt_s, t0_s + (i+1)*dt_s). This is what a plot
// draws (one bucket per pixel column), never one point per sample. NaN in
// a bucket means it holds no sample (a gap, or a board reporting an error).
#include <cstddef>
#include <vector>

namespace rimu::widgets {

struct Envelope {
  double t0_s = 0;
  double dt_s = 0;
  std::vector<float> lo, hi;  // same size: the number of buckets
  size_t size() const { return lo.size(); }
  void reset(double t0, double dt, size_t n);  // all buckets empty (NaN)
};

}  // namespace rimu::widgets
