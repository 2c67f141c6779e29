// SPDX-License-Identifier: GPL-3.0-or-later
#include "allan/Deviation.h"

#include <algorithm>
#include <charconv>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>

#if defined(__x86_64__) && defined(__GNUC__) && defined(__linux__)
#include <immintrin.h>
#endif

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#endif

#include "allan/Confidence.h"

namespace rimu::allan {

namespace {

// Which estimator a kernel computes; HDEV is the detail:: non-overlapping
// Hadamard deviation.
enum class Est { OADEV, ADEV, MDEV, OHDEV, HDEV };

Est estOf(DevType t) {
  switch (t) {
    case DevType::OADEV:
      return Est::OADEV;
    case DevType::ADEV:
      return Est::ADEV;
    case DevType::MDEV:
      return Est::MDEV;
    case DevType::OHDEV:
      return Est::OHDEV;
  }
  return Est::OADEV;
}

// [Stable32] stop ratios (User Manual, "Run" / max AF = N / stop ratio).
int stopRatioOf(Est e) {
  switch (e) {
    case Est::OADEV:
    case Est::MDEV:
    case Est::OHDEV:
      return 4;
    case Est::ADEV:
    case Est::HDEV:
      return 5;
  }
  return 4;
}

bool strided(Est e) { return e == Est::ADEV || e == Est::HDEV; }

// Number of term starts i of a gap-free record of n_phase points (for strided
// estimators only the multiples of m among them count).
int64_t termStarts(Est e, int64_t n_phase, int64_t m) {
  switch (e) {
    case Est::OADEV:
    case Est::ADEV:
      return n_phase - 2 * m;
    case Est::MDEV:
      return n_phase - 3 * m + 1;
    case Est::OHDEV:
    case Est::HDEV:
      return n_phase - 3 * m;
  }
  return 0;
}

// Largest m with at least one term in a gap-free record of `samples` samples.
int64_t largestUsefulM(Est e, uint64_t samples) {
  const auto s = static_cast<int64_t>(samples);
  switch (e) {
    case Est::OADEV:
    case Est::ADEV:
      return s / 2;  // N - 2m >= 1, floor(s/m) - 1 >= 1
    case Est::MDEV:
      return (s + 1) / 3;  // N - 3m + 1 >= 1
    case Est::OHDEV:
    case Est::HDEV:
      return s / 3;  // N - 3m >= 1, floor(s/m) - 2 >= 1
  }
  return 0;
}

Result<std::vector<int64_t>> factorsFor(const TauSpec& spec, uint64_t samples, double tau0_s,
                                        Est est) {
  if (!(tau0_s > 0) || !std::isfinite(tau0_s)) {
    return Error{"allan: sample interval tau0 = " + std::to_string(tau0_s) +
                 " s, expected a positive finite number"};
  }
  int64_t mmax = largestUsefulM(est, samples);
  if (spec.stable32_limit) {
    mmax = std::min<int64_t>(mmax, static_cast<int64_t>(samples) / stopRatioOf(est));
  }
  std::vector<int64_t> ms;
  switch (spec.kind) {
    case TauSpec::Octave:
      for (int64_t m = 1; m <= mmax; m *= 2) ms.push_back(m);
      break;
    case TauSpec::Decade:
      // [Stable32] decade spacing 1, 2, 4, 10, 20, 40, 100, ...
      for (int64_t d = 1; d <= mmax; d *= 10) {
        for (const int64_t f : {1, 2, 4}) {
          if (d * f <= mmax) ms.push_back(d * f);
        }
        if (d > std::numeric_limits<int64_t>::max() / 10) break;
      }
      break;
    case TauSpec::LogN: {
      if (spec.per_decade < 1) {
        return Error{"allan: tau set log:" + std::to_string(spec.per_decade) +
                     ", expected at least 1 point per decade"};
      }
      for (int k = 0;; ++k) {
        const double v = std::round(std::pow(10.0, k / static_cast<double>(spec.per_decade)));
        if (!(v <= static_cast<double>(mmax))) break;
        const auto m = static_cast<int64_t>(v);
        if (ms.empty() || ms.back() != m) ms.push_back(m);
      }
      break;
    }
    case TauSpec::All:
      ms.reserve(static_cast<size_t>(std::max<int64_t>(mmax, 0)));
      for (int64_t m = 1; m <= mmax; ++m) ms.push_back(m);
      break;
    case TauSpec::List:
      for (size_t k = 0; k < spec.list_s.size(); ++k) {
        const double t = spec.list_s[k];
        if (!std::isfinite(t)) {
          return Error{"allan: tau list entry " + std::to_string(k + 1) +
                       " is not a finite number, expected a tau in seconds"};
        }
        const double v = std::round(t / tau0_s);
        if (v >= 1 && v <= static_cast<double>(mmax)) ms.push_back(static_cast<int64_t>(v));
      }
      std::sort(ms.begin(), ms.end());
      ms.erase(std::unique(ms.begin(), ms.end()), ms.end());
      break;
  }
  return ms;
}

// ---------------------------------------------------------------------------
// Valid term starts per m, as half-open intervals [s, e).
struct Seg {
  int64_t s, e;
};

void validSegments(const Phase& p, Est est, int64_t m, std::vector<Seg>& out,
                   std::vector<Seg>& scratch) {
  out.clear();
  const int64_t n_phase = static_cast<int64_t>(p.x.size());
  const int64_t starts = termStarts(est, n_phase, m);
  if (starts <= 0) return;
  if (p.runs.empty()) {
    out.push_back({0, starts});
    return;
  }
  scratch.clear();
  auto bad = [&](int64_t a, int64_t b) {  // inclusive [a, b]
    a = std::max<int64_t>(a, 0);
    b = std::min<int64_t>(b, starts - 1);
    if (a <= b) scratch.push_back({a, b + 1});
  };
  const bool third = est == Est::OHDEV || est == Est::HDEV;
  for (const auto& r : p.runs) {
    if (p.point_gaps) {
      if (est == Est::MDEV) {
        bad(r.first - 3 * m + 1, r.last);  // uses x[i .. i+3m-1]
      } else {
        const int kmax = third ? 3 : 2;  // uses x[i + k m], k = 0..kmax
        for (int k = 0; k <= kmax; ++k) bad(r.first - k * m, r.last - k * m);
      }
    } else {
      // samples window of a term: OADEV/ADEV 2m, MDEV 3m - 1, (O)HDEV 3m
      const int64_t w = est == Est::MDEV ? 3 * m - 1 : (third ? 3 * m : 2 * m);
      bad(r.first - w + 1, r.last);
    }
  }
  std::sort(scratch.begin(), scratch.end(), [](const Seg& u, const Seg& v) { return u.s < v.s; });
  int64_t pos = 0;
  for (const auto& b : scratch) {
    if (b.s > pos) out.push_back({pos, b.s});
    pos = std::max(pos, b.e);
  }
  if (pos < starts) out.push_back({pos, starts});
}

uint64_t countTerms(const std::vector<Seg>& segs, Est est, int64_t m) {
  uint64_t n = 0;
  for (const auto& s : segs) {
    if (strided(est)) {
      const int64_t first = (s.s + m - 1) / m * m;
      if (first < s.e) n += static_cast<uint64_t>((s.e - 1 - first) / m + 1);
    } else {
      n += static_cast<uint64_t>(s.e - s.s);
    }
  }
  return n;
}

// ---------------------------------------------------------------------------
// Kernels. Plain indexed loops over contiguous doubles with sixteen
// independent partial sums: vectorised by the compiler at -O2 without
// -ffast-math (SSE2: 8 vectors of 2). On x86-64 with glibc the compiler also
// emits AVX2 and AVX-512 clones, chosen at load time by the CPU (ifunc), since
// the baseline x86-64 target has only 2 doubles per vector.
#if defined(__x86_64__) && defined(__GNUC__) && defined(__linux__)
#define RIMU_ALLAN_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define RIMU_ALLAN_CLONES
#endif

constexpr int kLanes = 16;

inline double addAll(const double* s) {
  double t[kLanes / 2];
  for (int j = 0; j < kLanes / 2; ++j) t[j] = s[j] + s[j + kLanes / 2];
  return ((t[0] + t[4]) + (t[1] + t[5])) + ((t[2] + t[6]) + (t[3] + t[7]));
}

inline double d2(const double* x, int64_t i, int64_t m) {
  return (x[i + 2 * m] - x[i + m]) - (x[i + m] - x[i]);
}

inline double d3(const double* x, int64_t i, int64_t m) {
  const double u1 = x[i + m] - x[i];
  const double u2 = x[i + 2 * m] - x[i + m];
  const double u3 = x[i + 3 * m] - x[i + 2 * m];
  return (u3 - u2) - (u2 - u1);
}

RIMU_ALLAN_CLONES
double sumSq2(const double* x, int64_t m, int64_t i0, int64_t i1) {
  const double* a = x + i0;
  const double* b = a + m;
  const double* c = b + m;
  const int64_t n = i1 - i0;
  double s[kLanes] = {};
  int64_t k = 0;
  for (; k + kLanes <= n; k += kLanes) {
    for (int j = 0; j < kLanes; ++j) {
      const double d = (c[k + j] - b[k + j]) - (b[k + j] - a[k + j]);
      s[j] += d * d;
    }
  }
  double t = 0;
  for (; k < n; ++k) {
    const double d = (c[k] - b[k]) - (b[k] - a[k]);
    t += d * d;
  }
  return addAll(s) + t;
}

RIMU_ALLAN_CLONES
double sumSq3(const double* x, int64_t m, int64_t i0, int64_t i1) {
  const double* a = x + i0;
  const double* b = a + m;
  const double* c = b + m;
  const double* e = c + m;
  const int64_t n = i1 - i0;
  double s[kLanes] = {};
  int64_t k = 0;
  for (; k + kLanes <= n; k += kLanes) {
    for (int j = 0; j < kLanes; ++j) {
      const double u1 = b[k + j] - a[k + j];
      const double u2 = c[k + j] - b[k + j];
      const double u3 = e[k + j] - c[k + j];
      const double d = (u3 - u2) - (u2 - u1);
      s[j] += d * d;
    }
  }
  double t = 0;
  for (; k < n; ++k) {
    const double u1 = b[k] - a[k];
    const double u2 = c[k] - b[k];
    const double u3 = e[k] - c[k];
    const double d = (u3 - u2) - (u2 - u1);
    t += d * d;
  }
  return addAll(s) + t;
}

// sumSq2 / sumSq3 of L averaging factors over the same term starts
// [i0, i1) in one loop: each factor keeps its own sixteen partial sums, added
// in the same order as the single-factor kernel (out[q] is bit for bit
// sumSq2(x, m[q], i0, i1)), but the L chains of additions run side by side
// instead of one after the other: the single kernel waits on its two vector
// accumulators' latency, and x[i0 ..] is loaded once for all L.
//
// Eight doubles as one value (GCC/clang vector extension): element-wise
// arithmetic, as wide as the clone's target allows (one AVX-512 register,
// two AVX2 or four SSE2 ones); each element is computed as the scalar code
// would. With L = 4 the eight accumulators fill eight of AVX-512's 32
// registers but all of AVX2's 16 (the compiler then keeps them on the
// stack): fusedSums uses these kernels only where the CPU has AVX-512
// (multiKernels()), the results being the same either way.
typedef double V8 __attribute__((vector_size(64)));

// Unaligned loads of eight doubles as one vector.
typedef double V8u __attribute__((vector_size(64), aligned(8), may_alias));
#define RIMU_LOAD8(p) (*reinterpret_cast<const V8u*>(p))

template <int L, int Order>
__attribute__((always_inline)) inline void sumSqBody(const double* x, const int64_t* m,
                                                     int64_t i0, int64_t i1, double* out) {
  static_assert(kLanes == 16);
  const double* a = x + i0;
  const double* b[L];
  const double* c[L];
  const double* e[L];
  for (int q = 0; q < L; ++q) {
    b[q] = a + m[q];
    c[q] = b[q] + m[q];
    e[q] = c[q] + m[q];
  }
  const int64_t n = i1 - i0;
  V8 s[L][2];
  for (int q = 0; q < L; ++q) s[q][0] = s[q][1] = V8{};
  int64_t k = 0;
  for (; k + kLanes <= n; k += kLanes) {
#pragma GCC unroll 2
    for (int h = 0; h < 2; ++h) {
      const V8 va = RIMU_LOAD8(a + k + 8 * h);
#pragma GCC unroll 4
      for (int q = 0; q < L; ++q) {
        const V8 vb = RIMU_LOAD8(b[q] + k + 8 * h), vc = RIMU_LOAD8(c[q] + k + 8 * h);
        V8 d;
        if constexpr (Order == 2) {
          d = (vc - vb) - (vb - va);
        } else {
          const V8 ve = RIMU_LOAD8(e[q] + k + 8 * h);
          const V8 u1 = vb - va;
          const V8 u2 = vc - vb;
          const V8 u3 = ve - vc;
          d = (u3 - u2) - (u2 - u1);
        }
        s[q][h] += d * d;
      }
    }
  }
  for (int q = 0; q < L; ++q) {
    double part[kLanes];
    __builtin_memcpy(part, &s[q][0], sizeof s[q][0]);
    __builtin_memcpy(part + 8, &s[q][1], sizeof s[q][1]);
    double t = 0;
    for (int64_t kk = k; kk < n; ++kk) {
      double d;
      if constexpr (Order == 2) {
        d = (c[q][kk] - b[q][kk]) - (b[q][kk] - a[kk]);
      } else {
        const double u1 = b[q][kk] - a[kk];
        const double u2 = c[q][kk] - b[q][kk];
        const double u3 = e[q][kk] - c[q][kk];
        d = (u3 - u2) - (u2 - u1);
      }
      t += d * d;
    }
    out[q] = addAll(part) + t;
  }
}

#undef RIMU_LOAD8

// sumSq2 of L factors in octave steps, m0, 2 m0, 4 m0, ... (the octave tau
// set), AVX-512 only (called where multiKernels()): factor q's x[i + 2 m_q]
// is factor q + 1's x[i + m_(q+1)] and its x[i + m_(q+1)] - x[i] is
// computed once, so the loop loads L + 2 streams instead of 2 L + 1 and
// keeps each in a register (the empty asm stops the compiler from loading
// it again as a memory operand of the next subtraction, which it prefers
// otherwise: 0.60 instead of 0.41 ns per factor and vector). Every value is
// the one sumSq2 forms, in the same order of additions, so out[q] is bit for
// bit sumSq2(x, m0 << q, i0, i1). A factor and vector of eight doubles costs
// 0.41 ns against sumSqBody's 0.46 (aligned) to 1.07 ns (m0 = 1: loads that
// straddle cache lines) on the 2-vCPU EPYC of docs/performance.md.
#if defined(__x86_64__) && defined(__GNUC__) && defined(__linux__)
#define RIMU_ALLAN_OCTAVE 1
template <int L>
__attribute__((target("avx512f"))) void sumSq2Octave(const double* x, int64_t m0, int64_t i0,
                                                     int64_t i1, double* out) {
  static_assert(kLanes == 16);
  const double* a = x + i0;
  const double* p[L + 1];  // p[q] = a + m_q; p[L] = a + 2 m_(L-1)
  for (int q = 0; q <= L; ++q) p[q] = a + (m0 << q);
  const int64_t n = i1 - i0;
  __m512d s[L][2];
  for (int q = 0; q < L; ++q) s[q][0] = s[q][1] = _mm512_setzero_pd();
  int64_t k = 0;
  for (; k + kLanes <= n; k += kLanes) {
#pragma GCC unroll 2
    for (int h = 0; h < 2; ++h) {
      const __m512d va = _mm512_loadu_pd(a + k + 8 * h);
      __m512d vb = _mm512_loadu_pd(p[0] + k + 8 * h);
      __m512d v = _mm512_sub_pd(vb, va);  // x[i + m_q] - x[i]
#pragma GCC unroll 8
      for (int q = 0; q < L; ++q) {
        __m512d vc = _mm512_loadu_pd(p[q + 1] + k + 8 * h);
        __asm__("" : "+v"(vc));
        const __m512d d = _mm512_sub_pd(_mm512_sub_pd(vc, vb), v);
        s[q][h] = _mm512_fmadd_pd(d, d, s[q][h]);
        v = _mm512_sub_pd(vc, va);
        vb = vc;
      }
    }
  }
  for (int q = 0; q < L; ++q) {
    double part[kLanes];
    _mm512_storeu_pd(part, s[q][0]);
    _mm512_storeu_pd(part + 8, s[q][1]);
    double t = 0;
    for (int64_t kk = k; kk < n; ++kk) {
      const double d = (p[q + 1][kk] - p[q][kk]) - (p[q][kk] - a[kk]);
      t += d * d;
    }
    out[q] = addAll(part) + t;
  }
}
// sumSq2Octave<count> for count 2 .. 8.
void octaveSums(int count, const double* x, int64_t m0, int64_t i0, int64_t i1, double* out) {
  switch (count) {
    case 2: return sumSq2Octave<2>(x, m0, i0, i1, out);
    case 3: return sumSq2Octave<3>(x, m0, i0, i1, out);
    case 4: return sumSq2Octave<4>(x, m0, i0, i1, out);
    case 5: return sumSq2Octave<5>(x, m0, i0, i1, out);
    case 6: return sumSq2Octave<6>(x, m0, i0, i1, out);
    case 7: return sumSq2Octave<7>(x, m0, i0, i1, out);
    default: return sumSq2Octave<8>(x, m0, i0, i1, out);
  }
}
#endif

bool multiKernels() {
#if defined(__x86_64__) && defined(__GNUC__) && defined(__linux__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  return avx512;
#else
  return false;
#endif
}

RIMU_ALLAN_CLONES
void sumSq2x4(const double* x, const int64_t* m, int64_t i0, int64_t i1, double* out) {
  sumSqBody<4, 2>(x, m, i0, i1, out);
}
RIMU_ALLAN_CLONES
void sumSq2x2(const double* x, const int64_t* m, int64_t i0, int64_t i1, double* out) {
  sumSqBody<2, 2>(x, m, i0, i1, out);
}
RIMU_ALLAN_CLONES
void sumSq3x4(const double* x, const int64_t* m, int64_t i0, int64_t i1, double* out) {
  sumSqBody<4, 3>(x, m, i0, i1, out);
}
RIMU_ALLAN_CLONES
void sumSq3x2(const double* x, const int64_t* m, int64_t i0, int64_t i1, double* out) {
  sumSqBody<2, 3>(x, m, i0, i1, out);
}

// Sum of D2(i) over [i0, i1) (the start of a running MDEV sum).
RIMU_ALLAN_CLONES
double sumD2(const double* x, int64_t m, int64_t i0, int64_t i1) {
  const double* a = x + i0;
  const double* b = a + m;
  const double* c = b + m;
  const int64_t n = i1 - i0;
  double s[kLanes] = {};
  int64_t k = 0;
  for (; k + kLanes <= n; k += kLanes) {
    for (int j = 0; j < kLanes; ++j) s[j] += (c[k + j] - b[k + j]) - (b[k + j] - a[k + j]);
  }
  double t = 0;
  for (; k < n; ++k) t += (c[k] - b[k]) - (b[k] - a[k]);
  return addAll(s) + t;
}

// One averaging factor's state in the fused pass.
struct Lane {
  int64_t m = 0;
  std::vector<Seg> segs;
  size_t cur = 0;
  double sum = 0;
  uint64_t n = 0;
};

constexpr int64_t kBlock = 1024;  // term starts per block: 8 KiB per stream
constexpr size_t kGroup = 32;     // factors per pass over memory

// A lane being summed over one block: the lane and its segment cursor.
struct Slot {
  const Lane* ln = nullptr;
  size_t cur = 0;
};

// One block [i0, i1) of the lanes slots[0 .. count): emit(j, v) receives
// lane j's pieces (its segments' parts within the block, each summed on its
// own) in segment order, and the cursors move past the segments that end in
// the block. Lanes whose current segment covers the whole block go through
// the multi-factor kernels, four (or two) at a time, in octave runs with
// AVX-512; the rest piece by piece. Every piece is bit for bit sumSq2 /
// sumSq3 of its range whichever kernel sums it, so a lane's sum depends
// only on the order in which its pieces are added.
// The walk of one lane's segments over block [i0, i1) from cursor cur, the
// one sumBlock does and planFar replays: true (cursor untouched) where the
// current segment covers the whole block and the multi-factor kernels sum
// it (passFull then moves the cursor); otherwise piece(lo, hi) for each
// segment's part within the block, in order, and the cursor moved past the
// segments that end in it.
template <class Piece>
bool walkBlock(const std::vector<Seg>& segs, size_t& cur, bool multi, int64_t i0, int64_t i1,
               const Piece& piece) {
  if (multi && cur < segs.size() && segs[cur].s <= i0 && segs[cur].e >= i1) return true;
  while (cur < segs.size()) {
    const Seg& sg = segs[cur];
    if (sg.s >= i1) break;
    const int64_t lo = std::max(sg.s, i0), hi = std::min(sg.e, i1);
    if (lo < hi) piece(lo, hi);
    if (sg.e <= i1) {
      ++cur;
    } else {
      break;
    }
  }
  return false;
}

inline void passFull(const std::vector<Seg>& segs, size_t& cur, int64_t i1) {
  if (segs[cur].e == i1) ++cur;
}

template <class Emit>
void sumBlock(const double* x, Slot* slots, int count, int order, bool multi, int64_t i0,
              int64_t i1, const Emit& emit) {
  int full[kGroup];
  int nfull = 0;
  for (int j = 0; j < count; ++j) {
    Slot& sl = slots[j];
    const int64_t m = sl.ln->m;
    if (walkBlock(sl.ln->segs, sl.cur, multi, i0, i1, [&](int64_t lo, int64_t hi) {
          emit(j, order == 2 ? sumSq2(x, m, lo, hi) : sumSq3(x, m, lo, hi));
        }))
      full[nfull++] = j;
  }
  auto mOf = [&](int f) { return slots[full[f]].ln->m; };
  int f = 0;
#ifdef RIMU_ALLAN_OCTAVE
  // Runs of factors in octave steps share their streams (multi implies AVX-512).
  auto octave = [&](int first, int n) {
    for (int q = first + 1; q < first + n; ++q)
      if (mOf(q) != 2 * mOf(q - 1)) return false;
    return true;
  };
  while (order == 2 && f + 2 <= nfull) {
    double out[8];
    int n = std::min(8, nfull - f);
    while (n >= 2 && !octave(f, n)) --n;
    if (n < 2) break;
    octaveSums(n, x, mOf(f), i0, i1, out);
    for (int q = 0; q < n; ++q) emit(full[f + q], out[q]);
    f += n;
  }
#endif
  for (; f + 4 <= nfull; f += 4) {
    const int64_t ms[4] = {mOf(f), mOf(f + 1), mOf(f + 2), mOf(f + 3)};
    double out[4];
    if (order == 2) {
      sumSq2x4(x, ms, i0, i1, out);
    } else {
      sumSq3x4(x, ms, i0, i1, out);
    }
    for (int q = 0; q < 4; ++q) emit(full[f + q], out[q]);
  }
  if (f + 2 <= nfull) {
    const int64_t ms[2] = {mOf(f), mOf(f + 1)};
    double out[2];
    if (order == 2) {
      sumSq2x2(x, ms, i0, i1, out);
    } else {
      sumSq3x2(x, ms, i0, i1, out);
    }
    emit(full[f], out[0]);
    emit(full[f + 1], out[1]);
    f += 2;
  }
  if (f < nfull) {
    const int64_t m = mOf(f);
    emit(full[f], order == 2 ? sumSq2(x, m, i0, i1) : sumSq3(x, m, i0, i1));
  }
  for (int q = 0; q < nfull; ++q) passFull(slots[full[q]].ln->segs, slots[full[q]].cur, i1);
}

// The grid of blocks of lanes [g0, g1): blocks of kBlock term starts from
// the first valid start of any of them to the last.
struct Grid {
  int64_t begin = 0, end = 0;
  int64_t blocks() const { return end > begin ? (end - begin + kBlock - 1) / kBlock : 0; }
};

Grid gridOf(const std::vector<Lane>& lanes, size_t g0, size_t g1) {
  Grid g{std::numeric_limits<int64_t>::max(), 0};
  for (size_t l = g0; l < g1; ++l) {
    if (lanes[l].segs.empty()) continue;
    g.begin = std::min(g.begin, lanes[l].segs.front().s);
    g.end = std::max(g.end, lanes[l].segs.back().e);
  }
  if (g.end <= g.begin) g = Grid{};
  return g;
}

// Far factors. In the block order a factor's streams x[i + m], x[i + 2m]
// can be found in L2 only while 2m doubles of x fit in it (1 MiB on the
// 2-vCPU EPYC of docs/performance.md); beyond kNearM each stream of a far
// factor reads again what the leading stream read megabytes before. A run
// of far factors (of the same group, the largest at most 8 times the
// smallest m0) is walked instead in residue order: the blocks b = r, r + S,
// r + 2S, ... with S = m0 / kBlock, so that block b + S's streams are block
// b's one m0 further on and each chunk of x is read from memory about once
// per run (the last 2 m_max / m0 + 1 chunks, at most 136 KiB, stay in L2).
// The pieces' values are kept and added to the lane's sum in block order,
// so the sums are bit for bit those of the block order. Each residue r is a
// unit of work that either of twoSided's threads may take: 64 units for
// the three far factors of 1.8 M samples instead of three whole factors,
// which took rimu.allan's two-thread call from 4.5-4.6 to 4.1 ms there. On
// one thread the gain is within the noise (the three far factors alone
// 0.58-0.60 -> 0.48-0.57 ms; bench_allan BM_One/oadev 3.70-3.80 ms before,
// 3.65-3.96 after).
constexpr int64_t kNearM = 32768;
constexpr size_t kRunMax = 8;

struct FarLane {
  size_t lane = 0;
  std::vector<uint32_t> seg_at;    // block b: the lane's segment cursor at its start
  std::vector<uint32_t> piece_at;  // block b: the index of its first piece (b = blocks: all)
  std::vector<double> val;         // the pieces' sums, in the block walk's order
};

struct FarRun {
  Grid grid;
  int64_t step = 1;  // S
  std::vector<FarLane> lanes;
};

// The units of work of a plan, in order: (run, residue).
struct FarPlan {
  std::vector<FarRun> runs;
  std::vector<std::pair<uint32_t, int64_t>> units;
};

// The runs of lanes `which` (indices, factors m of every lane): each run in
// lane order, with its step S. Only the lanes' m and indices decide them, so
// that every thread's plan has the same units.
std::vector<std::pair<std::vector<size_t>, int64_t>> farRuns(const std::vector<int64_t>& m,
                                                             const std::vector<size_t>& which) {
  std::vector<std::pair<std::vector<size_t>, int64_t>> runs;
  std::vector<size_t> order = which;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (a / kGroup != b / kGroup) return a / kGroup < b / kGroup;
    return m[a] < m[b];
  });
  for (size_t k = 0; k < order.size();) {
    const size_t g = order[k] / kGroup;
    const int64_t m0 = m[order[k]];
    size_t e = k + 1;
    while (e < order.size() && e - k < kRunMax && order[e] / kGroup == g && m[order[e]] <= 8 * m0)
      ++e;
    std::vector<size_t> run(order.begin() + static_cast<std::ptrdiff_t>(k),
                            order.begin() + static_cast<std::ptrdiff_t>(e));
    std::sort(run.begin(), run.end());  // lane order, as in fusedSums' blocks
    runs.emplace_back(std::move(run), std::max<int64_t>(1, m0 / kBlock));
    k = e;
  }
  return runs;
}

size_t farUnits(const std::vector<int64_t>& m, const std::vector<size_t>& which) {
  size_t units = 0;
  for (const auto& r : farRuns(m, which)) units += static_cast<size_t>(r.second);
  return units;
}

// A plan for lanes `which` (indices into lanes, ascending): farRuns' runs,
// the cursors and piece indices found by walking each lane's segments as
// sumBlock walks them in block order (walkBlock).
FarPlan planFar(const std::vector<Lane>& lanes, const std::vector<size_t>& which, bool multi) {
  FarPlan plan;
  std::vector<int64_t> ms(lanes.size());
  for (size_t l = 0; l < lanes.size(); ++l) ms[l] = lanes[l].m;
  for (auto& [run, step] : farRuns(ms, which)) {
    const size_t g = run.front() / kGroup;
    FarRun r;
    r.grid = gridOf(lanes, g * kGroup, std::min(lanes.size(), (g + 1) * kGroup));
    r.step = step;
    const int64_t nb = r.grid.blocks();
    for (size_t l : run) {
      FarLane fl;
      fl.lane = l;
      fl.seg_at.resize(static_cast<size_t>(nb) + 1);
      fl.piece_at.resize(static_cast<size_t>(nb) + 1);
      const std::vector<Seg>& segs = lanes[l].segs;
      size_t cur = 0;
      uint32_t pieces = 0;
      for (int64_t b = 0; b < nb; ++b) {
        const int64_t i0 = r.grid.begin + b * kBlock, i1 = std::min(r.grid.end, i0 + kBlock);
        fl.seg_at[static_cast<size_t>(b)] = static_cast<uint32_t>(cur);
        fl.piece_at[static_cast<size_t>(b)] = pieces;
        if (walkBlock(segs, cur, multi, i0, i1, [&](int64_t, int64_t) { ++pieces; })) {
          ++pieces;
          passFull(segs, cur, i1);
        }
      }
      fl.seg_at[static_cast<size_t>(nb)] = static_cast<uint32_t>(cur);
      fl.piece_at[static_cast<size_t>(nb)] = pieces;
      fl.val.assign(pieces, 0.0);
      r.lanes.push_back(std::move(fl));
    }
    for (int64_t q = 0; q < r.step; ++q)
      plan.units.emplace_back(static_cast<uint32_t>(plan.runs.size()), q);
    plan.runs.push_back(std::move(r));
  }
  return plan;
}

// Unit u of the plan on x: the blocks r, r + S, ... of its run.
void sumUnit(const double* x, const std::vector<Lane>& lanes, FarPlan& plan, size_t u, int order,
             bool multi) {
  const auto [ri, q] = plan.units[u];
  FarRun& run = plan.runs[ri];
  const int count = static_cast<int>(run.lanes.size());
  Slot slots[kRunMax];
  uint32_t next[kRunMax];
  const int64_t nb = run.grid.blocks();
  for (int64_t b = q; b < nb; b += run.step) {
    const int64_t i0 = run.grid.begin + b * kBlock, i1 = std::min(run.grid.end, i0 + kBlock);
    for (int j = 0; j < count; ++j) {
      slots[j] = Slot{&lanes[run.lanes[static_cast<size_t>(j)].lane],
                      run.lanes[static_cast<size_t>(j)].seg_at[static_cast<size_t>(b)]};
      next[j] = run.lanes[static_cast<size_t>(j)].piece_at[static_cast<size_t>(b)];
    }
    sumBlock(x, slots, count, order, multi, i0, i1,
             [&](int j, double v) { run.lanes[static_cast<size_t>(j)].val[next[j]++] = v; });
  }
}

// The far lanes' sums from the plans that summed their units: unit u's
// pieces are taken from plans[owner[u]] (plans of the same lanes, on
// copies of the same phase), added in block order.
void addFar(std::vector<Lane>& lanes, const FarPlan* const* plans, const std::vector<char>& owner) {
  const FarPlan& base = *plans[0];
  size_t unit0 = 0;
  for (size_t ri = 0; ri < base.runs.size(); ++ri) {
    const FarRun& run = base.runs[ri];
    const int64_t nb = run.grid.blocks();
    for (size_t j = 0; j < run.lanes.size(); ++j) {
      const FarLane& fl = run.lanes[j];
      double sum = lanes[fl.lane].sum;
      for (int64_t b = 0; b < nb; ++b) {
        const FarLane& src =
            plans[owner[unit0 + static_cast<size_t>(b % run.step)] != 0 ? 1 : 0]->runs[ri].lanes[j];
        for (uint32_t p = fl.piece_at[static_cast<size_t>(b)];
             p < fl.piece_at[static_cast<size_t>(b) + 1]; ++p)
          sum += src.val[p];
      }
      lanes[fl.lane].sum = sum;
      lanes[fl.lane].cur = fl.seg_at.back();
    }
    unit0 += static_cast<size_t>(run.step);
  }
}

// Fused OADEV / OHDEV sums: every lane of a group sums one block before the
// next block is touched (see "Speed" in Deviation.h); on one part, the far
// lanes (m > kNearM) in residue order instead (planFar).
// `part` of `parts`: only the lanes l in [from, to) with l % parts == part
// are summed (the blocks are those of all lanes, so a lane's sum does not
// depend on which lanes a call sums).
void fusedSums(const double* x, std::vector<Lane>& lanes, int order, size_t part = 0,
               size_t parts = 1, size_t from = 0,
               size_t to = std::numeric_limits<size_t>::max()) {
  const bool multi = multiKernels();
  std::vector<size_t> far;
  for (size_t g0 = 0; g0 < lanes.size(); g0 += kGroup) {
    const size_t g1 = std::min(lanes.size(), g0 + kGroup);
    const Grid grid = gridOf(lanes, g0, g1);
    Slot slots[kGroup];
    size_t index[kGroup];
    int count = 0;
    for (size_t l = g0 + (part + parts - g0 % parts) % parts; l < g1; l += parts) {
      if (l < from || l >= to) continue;
      if (parts == 1 && lanes[l].m > kNearM) {
        far.push_back(l);
        continue;
      }
      index[count] = l;
      slots[count++] = Slot{&lanes[l], lanes[l].cur};
    }
    if (count == 0) continue;
    for (int64_t i0 = grid.begin; i0 < grid.end; i0 += kBlock) {
      const int64_t i1 = std::min(grid.end, i0 + kBlock);
      sumBlock(x, slots, count, order, multi, i0, i1,
               [&](int j, double v) { lanes[index[j]].sum += v; });
    }
    for (int j = 0; j < count; ++j) lanes[index[j]].cur = slots[j].cur;
  }
  if (far.empty()) return;
  FarPlan plan = planFar(lanes, far, multi);
  for (size_t u = 0; u < plan.units.size(); ++u) sumUnit(x, lanes, plan, u, order, multi);
  const FarPlan* plans[1] = {&plan};
  addFar(lanes, plans, std::vector<char>(plan.units.size(), 0));
}

// Strided (non-overlapping) sums over i = multiples of m within the segments.
double stridedSum(const double* x, int64_t m, const std::vector<Seg>& segs, int order) {
  double s0 = 0, s1 = 0;
  for (const auto& sg : segs) {
    int64_t i = (sg.s + m - 1) / m * m;
    for (; i + m < sg.e; i += 2 * m) {
      const double a = order == 2 ? d2(x, i, m) : d3(x, i, m);
      const double b = order == 2 ? d2(x, i + m, m) : d3(x, i + m, m);
      s0 += a * a;
      s1 += b * b;
    }
    if (i < sg.e) {
      const double a = order == 2 ? d2(x, i, m) : d3(x, i, m);
      s0 += a * a;
    }
  }
  return s0 + s1;
}

// MDEV: sum over term starts j in the segments of S_j^2 with the running sum
// S_j = sum_{i=j}^{j+m-1} D2(i). Pieces of at most max(64m, 65536) starts,
// each started from a direct sum; four pieces run interleaved.
double mdevSum(const double* x, int64_t m, const std::vector<Seg>& segs) {
  double total = 0;
  const int64_t piece = std::max<int64_t>(64 * m, 65536);
  for (const auto& sg : segs) {
    const int64_t len = sg.e - sg.s;
    const int64_t pieces = (len + piece - 1) / piece;
    const int64_t plen = (len + pieces - 1) / pieces;  // all pieces but the last
    int64_t p = 0;
    // Quads of full-length pieces, lockstep.
    for (; p + 4 <= pieces && sg.s + (p + 4) * plen <= sg.e; p += 4) {
      int64_t j[4];
      double S[4], acc[4];
      for (int q = 0; q < 4; ++q) {
        j[q] = sg.s + (p + q) * plen;
        S[q] = sumD2(x, m, j[q], j[q] + m);
        acc[q] = S[q] * S[q];
      }
      for (int64_t t = 1; t < plen; ++t) {
        for (int q = 0; q < 4; ++q) {
          const int64_t jj = j[q] + t;
          S[q] += d2(x, jj + m - 1, m) - d2(x, jj - 1, m);
          acc[q] += S[q] * S[q];
        }
      }
      total += (acc[0] + acc[1]) + (acc[2] + acc[3]);
    }
    // The rest one by one.
    for (; p < pieces; ++p) {
      const int64_t j0 = sg.s + p * plen;
      const int64_t j1 = std::min(sg.e, j0 + plen);
      if (j0 >= j1) break;
      double S = sumD2(x, m, j0, j0 + m);
      double acc = S * S;
      for (int64_t jj = j0 + 1; jj < j1; ++jj) {
        S += d2(x, jj + m - 1, m) - d2(x, jj - 1, m);
        acc += S * S;
      }
      total += acc;
    }
  }
  return total;
}

// fn(part, parts) on `threads` threads (this one included), parts = threads.
template <class Fn>
void onThreads(unsigned threads, const Fn& fn) {
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back([&fn, t, threads] { fn(t, threads); });
  fn(0, threads);
  for (auto& t : pool) t.join();
}

// A thread for one call's side work, started on another CPU than the
// caller's where the caller may run on another (Linux): on the 2-vCPU EPYC
// of docs/performance.md a new thread was often queued on its creator's CPU
// and moved to the idle one 1-3.6 ms later, or never within the call, which
// made one call in three take 8-11 ms instead of 4.7 (the two halves one
// after the other). The thread is created with the caller's CPUs less the
// one it runs on and, once running, takes back all of the caller's CPUs, so
// the scheduler may still move it when the machine is busy. Joined on
// destruction (also on an exception); fn must not throw.
class SideThread {
 public:
  explicit SideThread(std::function<void()> fn) : fn_(std::move(fn)) {
#if defined(__linux__) && defined(__GLIBC__)
    pthread_attr_t attr;
    if (pthread_attr_init(&attr) == 0) {
      cpu_set_t other;
      const int cpu = sched_getcpu();
      if (cpu >= 0 && cpu < CPU_SETSIZE &&
          pthread_getaffinity_np(pthread_self(), sizeof allowed_, &allowed_) == 0 &&
          CPU_ISSET(cpu, &allowed_) && CPU_COUNT(&allowed_) > 1) {
        other = allowed_;
        CPU_CLR(cpu, &other);
        restore_ = pthread_attr_setaffinity_np(&attr, sizeof other, &other) == 0;
      }
      started_ = pthread_create(&thread_, &attr, &SideThread::entry, this) == 0;
      pthread_attr_destroy(&attr);
    }
    if (started_) return;
    restore_ = false;
#endif
    fallback_ = std::thread(fn_);
  }
  SideThread(const SideThread&) = delete;
  SideThread& operator=(const SideThread&) = delete;
  ~SideThread() { join(); }
  void join() {
#if defined(__linux__) && defined(__GLIBC__)
    if (started_) {
      pthread_join(thread_, nullptr);
      started_ = false;
    }
#endif
    if (fallback_.joinable()) fallback_.join();
  }

 private:
#if defined(__linux__) && defined(__GLIBC__)
  static void* entry(void* self) {
    auto* t = static_cast<SideThread*>(self);
    if (t->restore_) sched_setaffinity(0, sizeof t->allowed_, &t->allowed_);
    t->fn_();
    return nullptr;
  }
  pthread_t thread_{};
  cpu_set_t allowed_{};
  bool started_ = false;
  bool restore_ = false;
#endif
  std::function<void()> fn_;
  std::thread fallback_;
};

// The lanes of one deviation: each factor's m, valid term starts and count.
Result<std::vector<Lane>> setupLanes(const Phase& p, Est est, const TauSpec& taus) {
  auto factors = factorsFor(taus, p.samples, p.tau0_s, est);
  if (!factors) return factors.error();
  std::vector<Lane> lanes(factors->size());
  std::vector<Seg> scratch;
  for (size_t k = 0; k < lanes.size(); ++k) {
    lanes[k].m = (*factors)[k];
    validSegments(p, est, lanes[k].m, lanes[k].segs, scratch);
    lanes[k].n = countTerms(lanes[k].segs, est, lanes[k].m);
  }
  return lanes;
}

// The sums of lanes [from, to) on `threads` threads.
void sumLanes(const double* x, std::vector<Lane>& lanes, Est est, unsigned threads, size_t from,
              size_t to) {
  if (from >= to) return;
  threads = static_cast<unsigned>(std::clamp<size_t>(threads, 1, to - from));
  if (est == Est::OADEV || est == Est::OHDEV) {
    const int order = est == Est::OADEV ? 2 : 3;
    if (threads == 1) {
      fusedSums(x, lanes, order, 0, 1, from, to);
    } else {
      // Each thread on its own copy of the lanes (no shared cache lines), its sums copied back.
      std::vector<std::vector<Lane>> copies(threads, lanes);
      onThreads(threads, [&](size_t part, size_t parts) {
        fusedSums(x, copies[part], order, part, parts, from, to);
      });
      for (size_t l = from; l < to; ++l) lanes[l].sum = copies[l % threads][l].sum;
    }
    return;
  }
  onThreads(threads, [&](size_t part, size_t parts) {
    for (size_t l = from + part; l < to; l += parts) {
      Lane& ln = lanes[l];
      ln.sum = est == Est::MDEV ? mdevSum(x, ln.m, ln.segs)
                                : stridedSum(x, ln.m, ln.segs, est == Est::ADEV ? 2 : 3);
    }
  });
}

// The deviations of summed lanes.
DevResult finish(const Phase& p, const std::vector<Lane>& lanes, Est est, DevType type) {
  DevResult r;
  r.type = type;
  r.tau0_s = p.tau0_s;
  r.samples = p.samples;
  r.gaps = p.gaps;
  r.confidence = 0;
  for (const auto& ln : lanes) {
    if (ln.n < 1) continue;  // no valid term (gaps)
    const double tau = static_cast<double>(ln.m) * p.tau0_s;
    const double md = static_cast<double>(ln.m);
    const double nd = static_cast<double>(ln.n);
    double var = 0;
    switch (est) {
      case Est::OADEV:
      case Est::ADEV:
        var = ln.sum / (2.0 * tau * tau * nd);  // [SP1065] eq. (11), (7)
        break;
      case Est::MDEV:
        var = ln.sum / (2.0 * md * md * tau * tau * nd);  // [SP1065] eq. (14)
        break;
      case Est::OHDEV:
      case Est::HDEV:
        var = ln.sum / (6.0 * tau * tau * nd);  // [SP1065] eq. (18)
        break;
    }
    DevPoint pt;
    pt.tau_s = tau;
    pt.m = ln.m;
    pt.dev = std::sqrt(var);
    pt.lo = pt.hi = pt.dev;
    pt.n = ln.n;
    r.points.push_back(pt);
  }
  return r;
}

Result<DevResult> compute(const Phase& p, Est est, DevType type, const TauSpec& taus,
                          unsigned threads = 1) {
  auto lanes = setupLanes(p, est, taus);
  if (!lanes) return lanes.error();
  sumLanes(p.x.data(), *lanes, est, threads, 0, lanes->size());
  return finish(p, *lanes, est, type);
}

void attachConfidence(DevResult& r, const Phase& p, double confidence, unsigned threads) {
  if (confidence > 0) {
    fillConfidence(r, p.x.data(), static_cast<int64_t>(p.x.size()), confidence, threads);
  }
}

unsigned threadsOf(unsigned requested) {
  return requested ? requested : std::max(1u, std::thread::hardware_concurrency());
}

RIMU_ALLAN_CLONES
double plainSum(std::span<const double> v) {
  const double* p = v.data();
  const size_t n = v.size();
  double s[kLanes] = {};
  size_t k = 0;
  for (; k + kLanes <= n; k += kLanes) {
    for (int j = 0; j < kLanes; ++j) s[j] += p[k + j];
  }
  double t = 0;
  for (; k < n; ++k) t += p[k];
  return addAll(s) + t;
}

// Mean of the finite values, summed in blocks of eight partial sums.
double finiteMean(std::span<const double> v, uint64_t& count) {
  double s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  uint64_t c[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  const size_t n = v.size();
  size_t k = 0;
  for (; k + 8 <= n; k += 8) {
    for (int j = 0; j < 8; ++j) {
      const double y = v[k + j];
      const bool ok = std::isfinite(y);
      s[j] += ok ? y : 0.0;
      c[j] += ok ? 1 : 0;
    }
  }
  double t = 0;
  uint64_t ct = 0;
  for (; k < n; ++k) {
    if (std::isfinite(v[k])) {
      t += v[k];
      ++ct;
    }
  }
  count = ct;
  double sum = t;
  for (int j = 0; j < 8; ++j) {
    sum += s[j];
    count += c[j];
  }
  return count ? sum / static_cast<double>(count) : 0.0;
}

}  // namespace

namespace {
constexpr size_t kHugeAlign = size_t(2) << 20;  // x86-64 huge page
constexpr size_t kHugeMin = size_t(4) << 20;
}  // namespace

template <class T>
void* PhaseAllocator<T>::allocateBytes(size_t bytes) {
  if (bytes < kHugeMin) return ::operator new(bytes);
  const size_t rounded = (bytes + kHugeAlign - 1) / kHugeAlign * kHugeAlign;
  void* p = ::operator new(rounded, std::align_val_t(kHugeAlign));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(p, rounded, MADV_HUGEPAGE);  // a hint: failure is harmless
#endif
  return p;
}

template <class T>
void PhaseAllocator<T>::deallocateBytes(void* p, size_t bytes) {
  if (bytes < kHugeMin) {
    ::operator delete(p);
  } else {
    ::operator delete(p, std::align_val_t(kHugeAlign));
  }
}

template struct PhaseAllocator<double>;

int stopRatio(DevType type) { return stopRatioOf(estOf(type)); }

Result<TauSpec> parseTauSpec(const std::string& s) {
  TauSpec t;
  const std::string bad = "'" + s +
                          "' is not octave, decade, all, log:N (N per decade, 1 to 1000) or a "
                          "list of tau values in seconds like 1,10,100";
  if (s == "octave") return t;
  if (s == "decade") {
    t.kind = TauSpec::Decade;
    return t;
  }
  if (s == "all") {
    t.kind = TauSpec::All;
    return t;
  }
  if (s.rfind("log:", 0) == 0) {
    int n = 0;
    const char* b = s.data() + 4;
    auto [p, ec] = std::from_chars(b, s.data() + s.size(), n);
    if (ec != std::errc() || p != s.data() + s.size() || n < 1 || n > 1000) return Error{bad};
    t.kind = TauSpec::LogN;
    t.per_decade = n;
    return t;
  }
  t.kind = TauSpec::List;
  size_t start = 0;
  while (start <= s.size()) {
    const size_t comma = std::min(s.find(',', start), s.size());
    double v = 0;
    auto [p, ec] = std::from_chars(s.data() + start, s.data() + comma, v);
    if (ec != std::errc() || p != s.data() + comma || !(v > 0) || !std::isfinite(v))
      return Error{bad};
    t.list_s.push_back(v);
    start = comma + 1;
  }
  return t;
}

Result<std::vector<int64_t>> averagingFactors(const TauSpec& spec, uint64_t samples, double tau0_s,
                                              DevType type) {
  return factorsFor(spec, samples, tau0_s, estOf(type));
}

Status toPhase(std::span<const double> data, InputKind kind, double tau0_s, Phase& out) {
  if (!(tau0_s > 0) || !std::isfinite(tau0_s)) {
    return Error{"allan: sample interval tau0 = " + std::to_string(tau0_s) +
                 " s, expected a positive finite number"};
  }
  out.tau0_s = tau0_s;
  out.runs.clear();
  out.gaps = 0;
  out.point_gaps = kind == InputKind::Integrated;
  const size_t n = data.size();
  if (kind == InputKind::Integrated ? n < 2 : n < 1) {
    return Error{"allan: " + std::to_string(n) +
                 (kind == InputKind::Integrated ? " phase points" : " samples") +
                 ", expected at least " + (kind == InputKind::Integrated ? "2" : "1")};
  }
  // Fast path: a plain (vectorised) sum is finite exactly when no value is
  // NaN or infinite (barring overflow, which the slow path then handles).
  const double total = plainSum(data);
  double mean = total / static_cast<double>(n);
  if (!std::isfinite(total)) {
    // Runs of missing values (NaN or infinite).
    uint64_t finite = 0;
    for (size_t i = 0; i < n;) {
      if (std::isfinite(data[i])) {
        ++finite;
        ++i;
        continue;
      }
      size_t j = i;
      while (j + 1 < n && !std::isfinite(data[j + 1])) ++j;
      out.runs.push_back({static_cast<int64_t>(i), static_cast<int64_t>(j)});
      out.gaps += j - i + 1;
      i = j + 1;
    }
    if (finite == 0) return Error{"allan: no finite value in " + std::to_string(n) + " samples"};
    uint64_t count = 0;
    mean = finiteMean(data, count);
  }
  if (kind == InputKind::Integrated) {
    out.buffer.clear();
    out.x = data;
    out.samples = n - 1;
    return okStatus();
  }
  const double scale = kind == InputKind::Rate ? tau0_s : 1.0;
  out.buffer.resize(n + 1);
  double* x = out.buffer.data();
  double acc = 0;
  x[0] = 0;
  if (out.runs.empty()) {
    // Groups of four: the in-group partial sums do not depend on the running
    // total, so the loop-carried chain is one addition per four samples.
    size_t i = 0;
    for (; i + 4 <= n; i += 4) {
      const double v0 = (data[i] - mean) * scale;
      const double v1 = (data[i + 1] - mean) * scale;
      const double v2 = (data[i + 2] - mean) * scale;
      const double v3 = (data[i + 3] - mean) * scale;
      const double p1 = v0 + v1;
      const double p2 = p1 + v2;
      const double p3 = p2 + v3;
      x[i + 1] = acc + v0;
      x[i + 2] = acc + p1;
      x[i + 3] = acc + p2;
      acc += p3;
      x[i + 4] = acc;
    }
    for (; i < n; ++i) {
      acc += (data[i] - mean) * scale;
      x[i + 1] = acc;
    }
  } else {
    for (size_t i = 0; i < n; ++i) {
      const double y = data[i];
      acc += std::isfinite(y) ? (y - mean) * scale : 0.0;
      x[i + 1] = acc;
    }
    // Points strictly inside a run of missing samples are unknown.
    for (const auto& r : out.runs) {
      for (int64_t p = r.first + 1; p <= r.last; ++p) {
        x[p] = std::numeric_limits<double>::quiet_NaN();
      }
    }
  }
  out.x = std::span<const double>(out.buffer.data(), out.buffer.size());
  out.samples = n;
  return okStatus();
}

namespace {

// How many of the largest factors of an OADEV / OHDEV twoSided shares out
// between its threads (the rest: the other thread's, in one fused pass):
// those whose terms add up to at most 15 % of all terms. From the gap-free
// term counts, so that both threads agree before either has its phase.
// Measured on the 2-vCPU EPYC of docs/performance.md (1.8 M samples, 19
// octave factors, rimu.allan, means of 100 calls while the host's memory was
// busy): the identifying thread's own work (phase, noise identification,
// quantiles) done at 3.25-3.45 ms, the other's phase and fused sums of 16
// factors at 4.0-4.15 ms, the side thread taking 57-64 of the 64 units of
// the three largest factors meanwhile; 20 %, 25 % and 30 % were slower
// (4.25-4.27, 4.39-4.44, 4.46-4.55 ms against 4.19-4.24).
size_t sideLanes(Est est, const std::vector<int64_t>& factors, uint64_t samples) {
  if (est != Est::OADEV && est != Est::OHDEV) return 0;
  if (factors.size() < 2) return 0;
  const auto n_phase = static_cast<int64_t>(samples) + 1;
  auto terms = [&](size_t l) {
    return static_cast<uint64_t>(std::max<int64_t>(0, termStarts(est, n_phase, factors[l])));
  };
  uint64_t total = 0;
  for (size_t l = 0; l < factors.size(); ++l) total += terms(l);
  uint64_t side = 0;
  size_t k = 0;
  while (k + 1 < factors.size()) {
    const uint64_t next = terms(factors.size() - 1 - k);
    if ((side + next) * 20 > total * 3) break;
    side += next;
    ++k;
  }
  return k;
}

// Units of work [lo, hi) not yet done, taken from either end by two threads.
struct Pool {
  static constexpr size_t kNone = std::numeric_limits<size_t>::max();
  std::mutex mu;
  size_t lo = 0, hi = 0;
  std::vector<char> by_side;  // unit u summed by the side thread
  size_t takeTop() {
    std::lock_guard<std::mutex> lock(mu);
    return lo < hi ? --hi : kNone;
  }
  size_t takeBottom() {
    std::lock_guard<std::mutex> lock(mu);
    return lo < hi ? lo++ : kNone;
  }
};

// deviation() with threads >= 2 and a confidence level. One thread
// identifies the noise (lag-1 method) and computes the bounds' chi-squared
// quantiles where they need no deviation; the others sum the factors but the
// largest (sideLanes), whose residue units (planFar) either side takes as it
// gets to them. fillConfidence then only adds the B1 fallbacks and the
// bounds. `mainPhase()` and `sidePhase()` give each side its phase; with a
// phase of its own (the same numbers, built from the input on its thread,
// both at once) each thread reads and writes its own core's caches only. On
// the 2-vCPU EPYC of docs/performance.md the two vCPUs do not share a
// last-level cache: a phase written by one thread and read by the other
// crossed between them, and the next call's phase written over lines the
// other thread had read took twice as long (1.17 -> 2.08 ms, 1.8 M samples).
// Every factor's sum, alpha and bound is computed as on one thread.
template <class MainPhase, class SidePhase>
Result<DevResult> twoSided(const DeviationOptions& options, unsigned threads, uint64_t samples,
                           double tau0_s, const MainPhase& mainPhase, const SidePhase& sidePhase) {
  const Est est = estOf(options.type);
  auto factors = factorsFor(options.taus, samples, tau0_s, est);
  if (!factors) return factors.error();
  const size_t lane_count = factors->size();
  // The largest factors' units of work are shared out as the threads get to
  // them: the side thread takes them from the top when its own work is
  // done, this one from the bottom after the rest (each unit's pieces are
  // the same on either thread, on either copy of the phase).
  const size_t from = lane_count - std::min(sideLanes(est, *factors, samples), lane_count);
  std::vector<size_t> shared(lane_count - from);
  for (size_t l = from; l < lane_count; ++l) shared[l - from] = l;
  const int order = est == Est::OHDEV ? 3 : 2;
  const bool multi = multiKernels();
  const size_t units = farUnits(*factors, shared);
  Pool pool;
  pool.lo = 0;
  pool.hi = units;
  pool.by_side.assign(units, 0);
  FarPlan side_plan;
  std::vector<NoiseId> ids;
  std::vector<BoundQuantiles> ahead;
  std::vector<Lane> side_lanes;
  std::exception_ptr side_error;  // e.g. bad_alloc on the side thread, rethrown here
  // The side thread is new for every call: it borrows this thread's scratch
  // (by pointer: a thread_local named inside the lambda would be the side
  // thread's own, fresh every time).
  static thread_local NoiseIdScratch scratch;
  NoiseIdScratch* const lent = &scratch;
  SideThread side([&] {
    try {
      const Phase* sp = sidePhase();
      if (sp == nullptr) return;  // the main thread reports the error
      auto lanes = setupLanes(*sp, est, options.taus);
      if (!lanes) return;
      side_lanes = std::move(*lanes);
      std::vector<int64_t> point_m;
      std::vector<uint64_t> point_n;
      for (const auto& ln : side_lanes)
        if (ln.n >= 1) {
          point_m.push_back(ln.m);
          point_n.push_back(ln.n);
        }
      const double* x = sp->x.data();
      const auto n = static_cast<int64_t>(sp->x.size());
      ids = identifyNoiseLag1(options.type, point_m, x, n, 1, lent);
      ahead = boundQuantilesAhead(options.type, ids, point_m, point_n, options.confidence);
      if (side_lanes.size() != lane_count) return;  // cannot happen: the same phase
      if (units == 0) return;
      side_plan = planFar(side_lanes, shared, multi);
      for (size_t u; (u = pool.takeTop()) != Pool::kNone;) {
        sumUnit(x, side_lanes, side_plan, u, order, multi);
        pool.by_side[u] = 1;
      }
    } catch (...) {
      side_error = std::current_exception();
    }
  });
  Result<const Phase*> mp = mainPhase();
  if (!mp) return mp.error();
  const Phase& p = **mp;
  auto lanes = setupLanes(p, est, options.taus);
  if (!lanes) return lanes.error();
  if (lanes->size() != lane_count) return Error{"allan: internal error: factor sets differ"};
  sumLanes(p.x.data(), *lanes, est, threads - 1, 0, from);
  FarPlan main_plan;
  if (units > 0) {
    main_plan = planFar(*lanes, shared, multi);
    for (size_t u; (u = pool.takeBottom()) != Pool::kNone;)
      sumUnit(p.x.data(), *lanes, main_plan, u, order, multi);
  }
  side.join();
  if (side_error) std::rethrow_exception(side_error);
  if (units > 0) {
    const FarPlan* plans[2] = {&main_plan, &side_plan};
    addFar(*lanes, plans, pool.by_side);
  }
  DevResult r = finish(p, *lanes, est, options.type);
  fillConfidence(r, p.x.data(), static_cast<int64_t>(p.x.size()), options.confidence, threads,
                 &ids, &ahead);
  return r;
}

}  // namespace

Result<DevResult> deviation(const Phase& phase, const DeviationOptions& options) {
  const unsigned threads = threadsOf(options.threads);
  if (threads >= 2 && options.confidence > 0) {
    const Phase* p = &phase;
    return twoSided(
        options, threads, phase.samples, phase.tau0_s, [p]() -> Result<const Phase*> { return p; },
        [p] { return p; });
  }
  auto r = compute(phase, estOf(options.type), options.type, options.taus, threads);
  if (!r) return r;
  attachConfidence(*r, phase, options.confidence, threads);
  return r;
}

Result<DevResult> deviation(std::span<const double> data, InputKind kind, double tau0_s,
                            const DeviationOptions& options, Phase& phase) {
  const unsigned threads = threadsOf(options.threads);
  if (threads < 2 || options.confidence <= 0 || kind == InputKind::Integrated) {
    // Integrated input is its own phase: nothing to build twice.
    if (auto st = toPhase(data, kind, tau0_s, phase); !st) return st.error();
    return deviation(phase, options);
  }
  // The side thread builds its own copy of the phase (toPhase is
  // deterministic: the same numbers) in a buffer this thread keeps.
  static thread_local Phase second;
  Phase* const copy = &second;
  Phase* const own = &phase;
  return twoSided(
      options, threads, data.size(), tau0_s,
      [own, data, kind, tau0_s]() -> Result<const Phase*> {
        if (auto st = toPhase(data, kind, tau0_s, *own); !st) return st.error();
        return own;
      },
      [copy, data, kind, tau0_s]() -> const Phase* {
        return toPhase(data, kind, tau0_s, *copy) ? copy : nullptr;
      });
}

Result<DevResult> deviation(std::span<const double> data, InputKind kind, double tau0_s,
                            const DeviationOptions& options) {
  Phase p;
  if (auto st = toPhase(data, kind, tau0_s, p); !st) return st.error();
  return deviation(p, options);
}

namespace {
// One channel per task on `threads` workers; `prepare(c, p, in)` builds
// channel c's phase in the worker's `p` (`in`: the worker's scratch for
// integrated input) and returns its sample count on failure through r.
template <class Prepare>
std::vector<DevResult> runMany(size_t count, double tau0_s, const DeviationOptions& options,
                               unsigned threads, const Prepare& prepare) {
  std::vector<DevResult> out(count);
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<size_t>(threads, count));
  std::atomic<size_t> next{0};
  DeviationOptions one = options;  // one thread per channel
  one.threads = 1;
  auto work = [&]() {
    Phase p;
    std::vector<double> in;
    for (size_t c = next++; c < count; c = next++) {
      DevResult& r = out[c];
      r.type = options.type;
      r.tau0_s = tau0_s;
      r.confidence = options.confidence;
      if (!prepare(c, p, in, r)) continue;
      if (auto res = deviation(p, one)) {
        r = std::move(*res);
      } else {
        r.samples = p.samples;
        r.gaps = p.gaps;
      }
    }
  };
  if (threads <= 1) {
    work();
    return out;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  return out;
}

uint64_t samplesOf(InputKind kind, uint64_t n) {
  return kind == InputKind::Integrated && n > 0 ? n - 1 : n;
}
}  // namespace

std::vector<DevResult> computeMany(const std::vector<std::span<const double>>& channels,
                                   InputKind kind, double tau0_s, const DeviationOptions& options,
                                   unsigned threads) {
  return runMany(channels.size(), tau0_s, options, threads,
                 [&](size_t c, Phase& p, std::vector<double>&, DevResult& r) {
                   if (toPhase(channels[c], kind, tau0_s, p)) return true;
                   r.samples = samplesOf(kind, channels[c].size());
                   return false;
                 });
}

std::vector<DevResult> computeMany(const std::vector<ChannelSource>& channels, InputKind kind,
                                   double tau0_s, const DeviationOptions& options, unsigned threads) {
  return runMany(
      channels.size(), tau0_s, options, threads,
      [&](size_t c, Phase& p, std::vector<double>& in, DevResult& r) {
        const ChannelSource& ch = channels[c];
        const auto n = static_cast<size_t>(ch.size);
        std::span<const double> data;
        if (kind == InputKind::Integrated) {
          // The phase is the input itself: the worker's scratch holds it.
          in.resize(n);
          if (n) ch.read(in.data());
          data = std::span<const double>(in.data(), n);
        } else {
          // The samples go to buffer[1 .. n]; toPhase's resize keeps them
          // and its cumulative sum reads each sample before it writes that
          // slot, so the phase is built in place.
          p.buffer.resize(n + 1);
          if (n) ch.read(p.buffer.data() + 1);
          data = std::span<const double>(p.buffer.data() + 1, n);
        }
        if (toPhase(data, kind, tau0_s, p)) return true;
        r.samples = samplesOf(kind, n);
        return false;
      });
}

namespace detail {

Result<DevResult> hadamardNonOverlapping(const Phase& phase, const TauSpec& taus) {
  return compute(phase, Est::HDEV, DevType::OHDEV, taus);
}

double sumSquaredDifferences(const double* x, int64_t m, int64_t i0, int64_t i1, int order) {
  if (i1 <= i0) return 0;
  return order == 3 ? sumSq3(x, m, i0, i1) : sumSq2(x, m, i0, i1);
}

void sumSquaredDifferencesMulti(const double* x, const int64_t* m, int count, int64_t i0,
                                int64_t i1, int order, double* out) {
  if (i1 <= i0) {
    std::fill(out, out + count, 0.0);
    return;
  }
  if (count == 4) {
    order == 3 ? sumSq3x4(x, m, i0, i1, out) : sumSq2x4(x, m, i0, i1, out);
  } else {
    order == 3 ? sumSq3x2(x, m, i0, i1, out) : sumSq2x2(x, m, i0, i1, out);
  }
}

bool sumSquaredDifferencesOctave(const double* x, int64_t m0, int count, int64_t i0, int64_t i1,
                                 double* out) {
#ifdef RIMU_ALLAN_OCTAVE
  if (!multiKernels() || count < 2 || count > 8) return false;
  if (i1 <= i0) {
    std::fill(out, out + count, 0.0);
  } else {
    octaveSums(count, x, m0, i0, i1, out);
  }
  return true;
#else
  (void)x, (void)m0, (void)count, (void)i0, (void)i1, (void)out;
  return false;
#endif
}

}  // namespace detail

}  // namespace rimu::allan
