// SPDX-License-Identifier: GPL-3.0-or-later
#include "allan/Streaming.h"

#include <cmath>
#include <string>

#include "allan/Confidence.h"

namespace rimu::allan {
namespace {

bool powerOfTwo(int64_t v) { return v > 0 && (v & (v - 1)) == 0; }

// Autocorrelation of the second-difference weights of white FM at lag u
// (in units of m): D2 = sum w y, w = -1 on [0, m), +1 on [m, 2m).
double wfmCorr(double u) {
  u = std::abs(u);
  if (u <= 1) return 2 - 3 * u;
  if (u <= 2) return u - 2;
  return 0;
}

// Wraps a ring index.
inline int64_t wrap(int64_t i, int64_t size) { return i < 0 ? i + size : i; }

}  // namespace

double decimatedEdfRatio(int64_t D) {
  // edf = n^2 R(0)^2 / sum_{i,j} R((i - j) s)^2. For n -> infinity the ratio of
  // stride s = m/D to stride 1 is [2 m integral_0^2 r(u)^2 du] / [s sum_{|l|<2D}
  // r(l/D)^2] with integral_0^2 r^2 = 4/3.
  if (D < 1) return 0;
  double sum = 0;
  for (int64_t l = -2 * D + 1; l <= 2 * D - 1; ++l) {
    const double r = wfmCorr(static_cast<double>(l) / static_cast<double>(D));
    sum += r * r;
  }
  return (8.0 * static_cast<double>(D) / 3.0) / sum;
}

Result<StreamingAllan> StreamingAllan::create(int channels, const StreamingOptions& opt) {
  if (channels < 1)
    return Error{"streaming Allan: expected at least 1 channel, got " + std::to_string(channels)};
  if (!(std::isfinite(opt.tau0_s) && opt.tau0_s > 0))
    return Error{"streaming Allan: tau0_s must be a positive number of seconds"};
  if (!powerOfTwo(opt.full_overlap_max_m) || !powerOfTwo(opt.decimated_terms) ||
      opt.decimated_terms > opt.full_overlap_max_m)
    return Error{
        "streaming Allan: full_overlap_max_m and decimated_terms must be powers of two with "
        "decimated_terms <= full_overlap_max_m"};
  if (opt.max_m < 1) return Error{"streaming Allan: max_m must be at least 1"};
  if (!(opt.confidence >= 0 && opt.confidence < 1))
    return Error{"streaming Allan: confidence must be in [0, 1)"};
  StreamingAllan s;
  s.opt_ = opt;
  int64_t fullMax = 0;
  std::vector<Level> levels;
  for (int64_t m = 1; m <= opt.max_m && m > 0; m *= 2) {
    Level l;
    l.m = m;
    if (m <= opt.full_overlap_max_m) {
      fullMax = m;
    } else {
      l.stride = m / opt.decimated_terms;
      l.x.assign(static_cast<size_t>(2 * opt.decimated_terms + 1), 0.0);
      l.bad.assign(l.x.size(), 0);
    }
    levels.push_back(std::move(l));
    if (m > (int64_t{1} << 61)) break;
  }
  s.nFull_ = 0;
  for (const Level& l : levels) s.nFull_ += l.stride == 1 ? 1 : 0;
  s.ringSize_ = 2 * fullMax + 1;
  s.ch_.resize(static_cast<size_t>(channels));
  for (Channel& c : s.ch_) {
    c.x.assign(static_cast<size_t>(s.ringSize_), 0.0);
    c.badRing.assign(c.x.size(), 0);
    c.levels = levels;
  }
  if (opt.kind != InputKind::Integrated) {
    // Phase point 0 (x = 0) exists before the first sample.
    s.head_ = 0;
    for (Channel& c : s.ch_) s.step(c, 0.0, 0);
  }
  return s;
}

int64_t StreamingAllan::strideFor(int64_t m) const {
  if (ch_.empty()) return 0;
  for (const Level& l : ch_[0].levels)
    if (l.m == m) return l.stride;
  return 0;
}

void StreamingAllan::pushMissing() {
  std::vector<double> nan(ch_.size(), std::nan(""));
  push(nan.data());
}

void StreamingAllan::push(const double* values) {
  ++frames_;
  const uint64_t k = opt_.kind == InputKind::Integrated ? frames_ - 1 : frames_;
  head_ = head_ + 1 == ringSize_ ? 0 : head_ + 1;
  for (size_t i = 0; i < ch_.size(); ++i) {
    Channel& c = ch_[i];
    const double v = values[i];
    double x;
    if (opt_.kind == InputKind::Integrated) {
      if (std::isnan(v)) {
        ++c.gaps;
        ++c.bad;
        x = std::nan("");
      } else {
        if (!c.started) {
          c.started = true;
          c.ref = v;
        }
        x = v - c.ref;
      }
    } else {
      if (std::isnan(v)) {
        ++c.gaps;
        ++c.bad;  // the phase is not advanced; terms across this sample are skipped
      } else {
        if (!c.started) {
          c.started = true;
          c.ref = v;
        }
        const double d = opt_.kind == InputKind::Rate ? (v - c.ref) * opt_.tau0_s : v - c.ref;
        // Neumaier's compensated summation keeps the phase exact to ~1 ulp.
        const double t = c.phase + d;
        if (std::abs(c.phase) >= std::abs(d))
          c.comp += (c.phase - t) + d;
        else
          c.comp += (d - t) + c.phase;
        c.phase = t;
      }
      x = c.phase + c.comp;
    }
    step(c, x, k);
  }
}

void StreamingAllan::step(Channel& c, double x, uint64_t k) {
  const bool integrated = opt_.kind == InputKind::Integrated;
  const int64_t h = head_;
  c.x[static_cast<size_t>(h)] = x;
  c.badRing[static_cast<size_t>(h)] = c.bad;
  const int64_t kk = static_cast<int64_t>(k);
  for (size_t li = 0; li < nFull_; ++li) {
    Level& l = c.levels[li];
    const int64_t m = l.m;
    if (kk < 2 * m) break;
    const size_t s1 = static_cast<size_t>(wrap(h - m, ringSize_));
    const size_t s2 = static_cast<size_t>(wrap(h - 2 * m, ringSize_));
    if (!integrated && c.bad != c.badRing[s2]) continue;
    const double d = (x - c.x[s1]) - (c.x[s1] - c.x[s2]);
    if (integrated && std::isnan(d)) continue;
    l.sum += d * d;
    ++l.n;
  }
  const int64_t ringD = 2 * opt_.decimated_terms + 1;
  for (size_t li = nFull_; li < c.levels.size(); ++li) {
    Level& l = c.levels[li];
    if ((kk & (l.stride - 1)) != 0) break;  // strides ascend: none further divides k
    l.head = l.head + 1 == ringD ? 0 : l.head + 1;
    l.x[static_cast<size_t>(l.head)] = x;
    l.bad[static_cast<size_t>(l.head)] = c.bad;
    if (kk < 2 * l.m) continue;
    const int64_t D = opt_.decimated_terms;
    const size_t s1 = static_cast<size_t>(wrap(l.head - D, ringD));
    const size_t s2 = static_cast<size_t>(wrap(l.head - 2 * D, ringD));
    if (!integrated && c.bad != l.bad[s2]) continue;
    const double d = (x - l.x[s1]) - (l.x[s1] - l.x[s2]);
    if (integrated && std::isnan(d)) continue;
    l.sum += d * d;
    ++l.n;
  }
}

DevResult StreamingAllan::curve(int channel) const {
  DevResult r;
  r.type = DevType::OADEV;
  r.tau0_s = opt_.tau0_s;
  r.confidence = opt_.confidence;
  if (channel < 0 || channel >= channels()) return r;
  const Channel& c = ch_[static_cast<size_t>(channel)];
  const uint64_t points = opt_.kind == InputKind::Integrated ? frames_ : frames_ + 1;
  r.samples = points > 0 ? points - 1 : 0;
  r.gaps = c.gaps;
  const int64_t maxM = static_cast<int64_t>(r.samples / 4);  // Stable32 stop ratio, OADEV
  std::vector<int64_t> stride;
  for (const Level& l : c.levels) {
    if (l.m > maxM) break;
    if (l.n == 0) continue;
    DevPoint p;
    p.m = l.m;
    p.tau_s = static_cast<double>(l.m) * opt_.tau0_s;
    p.n = l.n;
    p.dev = std::sqrt(l.sum / (2.0 * p.tau_s * p.tau_s * static_cast<double>(l.n)));
    p.lo = p.hi = p.dev;
    r.points.push_back(p);
    stride.push_back(l.stride);
  }
  if (opt_.confidence <= 0) return r;
  const int np = static_cast<int>(r.points.size());
  const double ratio = decimatedEdfRatio(opt_.decimated_terms);
  for (int i = 0; i < np; ++i) {
    DevPoint& p = r.points[static_cast<size_t>(i)];
    const int a = i > 0 ? i - 1 : i, b = i + 1 < np ? i + 1 : i;
    int alpha = 0;
    if (a != b) {
      const DevPoint &pa = r.points[static_cast<size_t>(a)], &pb = r.points[static_cast<size_t>(b)];
      const double mu = 2.0 * std::log(pb.dev / pa.dev) / std::log(pb.tau_s / pa.tau_s);
      alpha = mu < -1.5 ? 2 : mu < -0.5 ? 0 : mu < 0.5 ? -1 : -2;
      p.alpha_identified = std::isfinite(mu);
      if (!std::isfinite(mu)) alpha = 0;
    }
    p.alpha = alpha;
    const int64_t s = stride[static_cast<size_t>(i)];
    const uint64_t nFullEq = s == 1 ? p.n : (p.n - 1) * static_cast<uint64_t>(s) + 1;
    const int64_t N = edfPhasePointsForTerms(nFullEq, 2, p.m, true, false);
    double edf = edfGreenhall(alpha, 2, p.m, N, true, false);
    if (!(edf > 0)) edf = edfSimple(0, p.m, N);
    if (!(edf > 0)) edf = 1;
    if (s > 1) edf *= ratio;
    p.edf = edf;
    chi2Bounds(p.dev, edf, opt_.confidence, &p.lo, &p.hi);
  }
  return r;
}

std::vector<DevResult> StreamingAllan::curves() const {
  std::vector<DevResult> v;
  v.reserve(ch_.size());
  for (int i = 0; i < channels(); ++i) v.push_back(curve(i));
  return v;
}

size_t StreamingAllan::memoryBytes() const {
  size_t b = sizeof(*this) + ch_.capacity() * sizeof(Channel);
  for (const Channel& c : ch_) {
    b += c.x.capacity() * sizeof(double) + c.badRing.capacity() * sizeof(uint64_t);
    b += c.levels.capacity() * sizeof(Level);
    for (const Level& l : c.levels)
      b += l.x.capacity() * sizeof(double) + l.bad.capacity() * sizeof(uint64_t);
  }
  return b;
}

}  // namespace rimu::allan
