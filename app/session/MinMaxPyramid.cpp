// SPDX-License-Identifier: GPL-3.0-or-later
#include "session/MinMaxPyramid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rimu::session {

namespace {
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

MinMaxPyramid::MinMaxPyramid(Config cfg) : cfg_(cfg), last_t_(kNaN) {
  cfg_.channels = std::max(1, cfg_.channels);
  cfg_.factor = std::max(2, cfg_.factor);
  cfg_.levels = std::clamp(cfg_.levels, 1, 8);
  cfg_.raw_capacity = std::max<size_t>(16, cfg_.raw_capacity);
  const size_t nch = size_t(cfg_.channels);
  size_t block = 1;
  for (int l = 0; l < cfg_.levels; ++l) {
    Level L;
    L.block = block;
    L.cap = l == 0 ? cfg_.raw_capacity
                   : std::max<size_t>(16, (cfg_.history_samples + block - 1) / block);
    L.t.resize(L.cap);
    L.lo.resize(L.cap * nch);
    if (l > 0) {
      L.hi.resize(L.cap * nch);
      L.partLo.assign(nch, kNaNf);
      L.partHi.assign(nch, kNaNf);
    }
    levels_.push_back(std::move(L));
    block *= size_t(cfg_.factor);
  }
}

void MinMaxPyramid::clear() {
  for (Level& L : levels_) {
    L.head = L.count = L.partN = 0;
    std::fill(L.partLo.begin(), L.partLo.end(), kNaNf);
    std::fill(L.partHi.begin(), L.partHi.end(), kNaNf);
  }
  pushed_ = 0;
  last_t_ = kNaN;
}

bool MinMaxPyramid::push(double t_s, const float* v) {
  if (!std::isfinite(t_s) || t_s < last_t_) return false;
  const size_t nch = size_t(cfg_.channels);
  {
    Level& L = levels_[0];
    L.t[L.head] = t_s;
    for (size_t c = 0; c < nch; ++c) L.lo[c * L.cap + L.head] = v[c];
    L.head = (L.head + 1) % L.cap;
    L.count = std::min(L.count + 1, L.cap);
  }
  for (size_t l = 1; l < levels_.size(); ++l) {
    Level& L = levels_[l];
    if (L.partN == 0) L.partT = t_s;
    for (size_t c = 0; c < nch; ++c) {
      L.partLo[c] = std::fmin(L.partLo[c], v[c]);  // fmin/fmax ignore a NaN operand
      L.partHi[c] = std::fmax(L.partHi[c], v[c]);
    }
    if (++L.partN == L.block) {
      L.t[L.head] = L.partT;
      for (size_t c = 0; c < nch; ++c) {
        L.lo[c * L.cap + L.head] = L.partLo[c];
        L.hi[c * L.cap + L.head] = L.partHi[c];
        L.partLo[c] = L.partHi[c] = kNaNf;
      }
      L.head = (L.head + 1) % L.cap;
      L.count = std::min(L.count + 1, L.cap);
      L.partN = 0;
    }
  }
  ++pushed_;
  last_t_ = t_s;
  return true;
}

double MinMaxPyramid::oldestTime_s(int level) const {
  const Level& L = levels_[size_t(level)];
  if (L.count == 0) return L.partN ? L.partT : kNaN;
  return L.t[(L.head + L.cap - L.count) % L.cap];
}

size_t MinMaxPyramid::memoryBytes() const {
  size_t n = sizeof(*this);
  for (const Level& L : levels_)
    n += sizeof(Level) + L.t.capacity() * sizeof(double) +
         (L.lo.capacity() + L.hi.capacity() + L.partLo.capacity() + L.partHi.capacity()) *
             sizeof(float);
  return n;
}

double MinMaxPyramid::rate_hz() const {
  const Level& L = levels_[0];
  if (L.count < 2) return 0;
  const double span = last_t_ - oldestTime_s(0);
  return span > 0 ? double(L.count - 1) / span : 0;
}

int MinMaxPyramid::levelFor(double t0_s, double dt_s) const {
  const double perBucket = dt_s * rate_hz();  // samples per bucket
  int l = 0;
  while (l + 1 < levels() && double(levels_[size_t(l + 1)].block) <= perBucket) ++l;
  // Reach back to the window's start if a coarser level can.
  while (l + 1 < levels() && levels_[size_t(l)].count > 0 && oldestTime_s(l) > t0_s &&
         levels_[size_t(l + 1)].count > 0 && oldestTime_s(l + 1) < oldestTime_s(l))
    ++l;
  return l;
}

size_t MinMaxPyramid::firstAtOrAfter(const Level& L, double t) const {
  size_t a = 0, b = L.count;  // binary search over the logical (oldest-first) order
  const size_t base = (L.head + L.cap - L.count) % L.cap;
  while (a < b) {
    const size_t m = (a + b) / 2;
    if (L.t[(base + m) % L.cap] < t)
      a = m + 1;
    else
      b = m;
  }
  return a;
}

void MinMaxPyramid::envelope(int channel, double t0_s, double dt_s, int n,
                             widgets::Envelope& out) const {
  envelopeAt(levelFor(t0_s, dt_s), channel, t0_s, dt_s, n, out);
}

void MinMaxPyramid::envelopeAt(int level, int channel, double t0_s, double dt_s, int n,
                               widgets::Envelope& out) const {
  out.reset(t0_s, dt_s, size_t(std::max(0, n)));
  if (n <= 0 || !(dt_s > 0) || channel < 0 || channel >= cfg_.channels || level < 0 ||
      level >= levels())
    return;
  const Level& L = levels_[size_t(level)];
  const double t1 = t0_s + dt_s * n;
  const size_t base = (L.head + L.cap - L.count) % L.cap;
  const float* lo = L.lo.data() + size_t(channel) * L.cap;
  const float* hi = level == 0 ? lo : L.hi.data() + size_t(channel) * L.cap;
  const double inv = 1.0 / dt_s;
  auto add = [&](double t, float vlo, float vhi) {
    const auto b = size_t(std::clamp(int((t - t0_s) * inv), 0, n - 1));
    out.lo[b] = std::fmin(out.lo[b], vlo);
    out.hi[b] = std::fmax(out.hi[b], vhi);
  };
  for (size_t i = firstAtOrAfter(L, t0_s); i < L.count; ++i) {
    const size_t s = (base + i) % L.cap;
    if (L.t[s] >= t1) break;
    add(L.t[s], lo[s], hi[s]);
  }
  if (level > 0 && L.partN > 0 && L.partT >= t0_s && L.partT < t1)
    add(L.partT, L.partLo[size_t(channel)], L.partHi[size_t(channel)]);
}

}  // namespace rimu::session
