// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Deviations of the Allan characterization engine: overlapping Allan (OADEV),
// non-overlapping Allan (ADEV), modified Allan (MDEV) and overlapping Hadamard
// (OHDEV) deviations of rate, integrated or increment data, for one channel or
// for all channels at once on all cores.
//
// Sources:
//  [SP1065] W. J. Riley, "Handbook of Frequency Stability Analysis", NIST
//           Special Publication 1065 (2008): eq. (6)/(7) ADEV, eq. (11) OADEV,
//           eq. (14) MDEV, eq. (18) OHDEV; sec. 12.3/12.4 NBS14 test values.
//  [Stable32] W. J. Riley, Stable32 User Manual: tau sets ("octave",
//           "decade" 1-2-4-10-..., "all") and the largest averaging factor
//           N / stop ratio (ADEV 5, OADEV 4, MDEV 4, HDEV 5, OHDEV 4).
//  [Sesia]  I. Sesia, E. Cantoni, A. Cernigliaro, G. Signorile, G. Fantino,
//           P. Tavella, "An efficient and configurable preprocessing algorithm
//           to improve stability analysis", IEEE TUFFC 63(4), 2016 - the
//           gap-resistant ADEV (AllanTools' gradev): differences touching a
//           missing point are skipped, n counts the valid terms only.
//
// Design
// ------
// Everything works on the phase x (the cumulative integral, Stable32/SP1065
// convention), x has samples + 1 points, tau = m tau0:
//   Rate:       x[0] = 0, x[i+1] = x[i] + (y[i] - mean(y)) tau0 in double.
//               The mean is removed first: MEMS biases are orders of magnitude
//               above the noise, and the removed mean only adds a straight
//               line to the phase, which every difference used here cancels
//               exactly. After that a plain double cumulative sum is as exact
//               as a compensated one for every statistic here: its
//               accumulated rounding drifts slowly and is common to nearby
//               points; what a difference over 2m points sees is ~sqrt(2m)
//               roundings of eps |x|, |x| ~ sqrt(N) sigma tau0 (relative error
//               ~1e-12 for 2e7 samples).
//   Increments: (dtheta, dv per sample) the same with y tau0 replaced by the
//               increment (its mean removed).
//   Integrated: (angle, velocity: "phase") used as is, never copied.
// All three give the same deviations for the same signal (tested).
//
// Estimators over N = samples + 1 phase points, with the second difference
// D2(i) = (x[i+2m] - x[i+m]) - (x[i+m] - x[i]) and the third difference
// D3(i) = D2 at i+m minus D2 at i (written as differences of first
// differences, which keeps large offsets out of the rounding):
//   OADEV  sigma^2 = sum_{i=0}^{N-2m-1} D2(i)^2 / (2 tau^2 n),        n = N - 2m
//   ADEV   the same over i = 0, m, 2m, ... (stride m),              n = floor((N-1)/m) - 1
//   MDEV   sigma^2 = sum_j S_j^2 / (2 m^2 tau^2 n), S_j = sum_{i=j}^{j+m-1} D2(i),
//          j = 0 .. N-3m,                                            n = N - 3m + 1
//          with the running sum S_{j+1} = S_j + D2(j+m) - D2(j): O(N) per tau.
//          The running sum is restarted from a direct sum every max(64m, 65536)
//          terms (bounded rounding drift) and four such pieces are summed
//          interleaved (latency hidden).
//   OHDEV  sigma^2 = sum_{i=0}^{N-3m-1} D3(i)^2 / (6 tau^2 n),         n = N - 3m
//   HDEV   (non-overlapping Hadamard, detail::hadamardNonOverlapping, for
//          comparisons with Stable32's HDEV tables) stride m,          n = floor((N-1)/m) - 2
// These n are Stable32's "#" column.
//
// Speed. OADEV and OHDEV of many averaging factors are computed in one pass
// over memory: the record is walked in blocks of 1024 term starts and every
// m of the set (in groups of up to 32 factors, ascending) sums its block
// before the next block is touched, so x[i+m] / x[i+2m] of one factor are
// still in L1/L2 when the next factor needs them and each cache line of x
// comes from DRAM about once per group and stream instead of three times per
// tau. The inner loop is a plain indexed loop over contiguous doubles with
// sixteen independent partial sums (the compiler vectorises it at -O2 without
// reassociation flags), block partial sums are added into the total
// (pairwise-like rounding). Factors whose valid terms cover a whole block are
// summed four at a time in one loop (the same arithmetic per factor, their
// chains of additions side by side); with AVX-512, up to eight in octave
// steps (m, 2m, 4m, ...) share their streams, x[i + 2m] of one being
// x[i + m'] of the next. Factors beyond m = 32768, whose streams lie further
// apart than L2 holds, are walked in residue order (blocks r, r + S, ...,
// S = m / 1024) with each block's partial sums kept and added in block
// order: the same sums bit for bit.
//
// Gaps (NaN). A missing rate/increment sample k makes every term whose
// samples window contains k invalid (the integral across it is unknown);
// a missing integrated point p makes the terms that use x[p] invalid
// (AllanTools gradev). Invalid terms are skipped exactly (the valid term
// starts of each m are computed as intervals), n counts the valid terms,
// DevResult::gaps counts the missing samples/points, and a point with no
// valid term is dropped. Nothing is joined: for rate data the phase points
// strictly inside a run of missing samples are set to NaN, the rest of the
// phase continues (with the mean in place of the missing samples: those
// values never reach a valid term; the noise identification of Confidence.h
// sees NaN inside the run).
//
// Memory. Integrated input is used in place; Rate and Increments need one
// phase array (samples + 1 doubles) per worker thread, reused for the next
// channel. computeMany on C channels of N doubles therefore peaks at
// C N 8 bytes (the input) + threads (N + 1) 8 bytes.
//
// Confidence. Every result goes through fillConfidence (Confidence.h) with the
// phase, which sets alpha, edf, lo, hi; `DeviationOptions::confidence` = 0 skips it
// (lo = hi = dev, edf = 0).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <new>
#include <span>
#include <string>
#include <vector>

#include "allan/Types.h"
#include "common/Result.h"

namespace rimu::allan {

// Stable32's stop ratio: the largest averaging factor is samples / ratio.
int stopRatio(DevType type);

// The averaging factors of a tau set for a record of `samples` samples
// (phase points - 1) at tau0_s: ascending, unique, >= 1, and each one gives
// at least one term in a gap-free record. With spec.stable32_limit the largest
// is floor(samples / stopRatio(type)).
//   Octave: 1, 2, 4, 8, ...          Decade: 1, 2, 4, 10, 20, 40, 100, ...
//   LogN:   round(10^(k / per_decade)), k = 0, 1, ... (unique)
//   All:    1, 2, 3, ...             List:   round(tau / tau0) of list_s
// Invalid arguments (tau0_s not a positive finite number, per_decade < 1,
// non-finite list entries) give an Error.
Result<std::vector<int64_t>> averagingFactors(const TauSpec& spec, uint64_t samples, double tau0_s,
                                              DevType type);

// A tau set as the user writes it (rimu allan --taus, rimu.allan(taus=...)):
// octave, decade, all, log:N (N per decade, 1 to 1000) or a list of tau in
// seconds "t1,t2,..." (positive, finite). The Error is the rest of the
// sentence "--taus <message>": "'x' is not octave, decade, ...".
Result<TauSpec> parseTauSpec(const std::string& text);

// Allocator of the phase buffers: blocks of >= 4 MiB are 2 MiB aligned and,
// on Linux, marked for transparent huge pages (madvise), which saves the TLB
// misses of the fused pass's far streams (x[i + 2^22] and x[i] are 32 MiB
// apart). Smaller blocks come from operator new.
template <class T>
struct PhaseAllocator {
  using value_type = T;
  PhaseAllocator() = default;
  template <class U>
  PhaseAllocator(const PhaseAllocator<U>&) {}  // NOLINT(google-explicit-constructor)
  T* allocate(size_t n) { return static_cast<T*>(allocateBytes(n * sizeof(T))); }
  void deallocate(T* p, size_t n) { deallocateBytes(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const PhaseAllocator<U>&) const {
    return true;
  }
  static void* allocateBytes(size_t bytes);
  static void deallocateBytes(void* p, size_t bytes);
};

// The phase of one channel as the estimators see it (see Design above).
struct Phase {
  std::span<const double> x;  // phase points (samples + 1); may alias the input
  std::vector<double, PhaseAllocator<double>> buffer;  // owns x for Rate / Increments input
  double tau0_s = 0;
  uint64_t samples = 0;     // x.size() - 1
  uint64_t gaps = 0;        // missing samples (Rate, Increments) or points (Integrated)
  bool point_gaps = false;  // true: gaps are missing phase points (Integrated input)
  // Runs of missing samples/points [first, last], ascending, disjoint.
  struct Run {
    int64_t first = 0, last = 0;
  };
  std::vector<Run> runs;
};

// Builds the phase of `data` (rate, integrated or increment samples) in `out`,
// reusing out.buffer's memory. tau0_s must be positive and finite. An input
// with fewer than 2 phase points (1 rate sample) or no finite value is an
// Error. `data` may lie in out.buffer itself, at out.buffer[1 .. n] with
// out.buffer.size() == n + 1 (computeMany's in-place phase).
Status toPhase(std::span<const double> data, InputKind kind, double tau0_s, Phase& out);

struct DeviationOptions {
  DevType type = DevType::OADEV;
  TauSpec taus;
  // Confidence level for the chi-squared bounds (Confidence.h); 0 = do not
  // compute them (lo = hi = dev, edf = 0).
  double confidence = 0.683;
  // Threads over the taus of this one deviation (0 = all cores): with a
  // confidence level, one thread identifies the noise (the lag-1 method,
  // Confidence.h identifyNoiseLag1) and computes the bounds' chi-squared
  // quantiles, while the others form the sums (the lanes of the fused pass,
  // the per-tau sums of the other estimators); the largest factors of an
  // OADEV / OHDEV are units of work (residues of their blocks) that either
  // takes; without a confidence level, all form the sums. Every tau's
  // arithmetic is the same, so the results are bit for bit those of one
  // thread. computeMany runs one channel per thread and leaves this at 1.
  unsigned threads = 1;
};

// One deviation of one prepared phase.
Result<DevResult> deviation(const Phase& phase, const DeviationOptions& options);

// One deviation of one channel.
Result<DevResult> deviation(std::span<const double> data, InputKind kind, double tau0_s,
                            const DeviationOptions& options);

// The same with the phase built in `phase` (its memory reused from call to
// call; it holds the phase afterwards). With threads >= 2 and a confidence
// level, the thread that identifies the noise builds a second copy of the
// phase from `data` for itself, in a buffer kept by the calling thread (N + 1
// doubles more; Integrated input needs none): the results are the same, bit
// for bit, but each thread reads its own core's caches.
Result<DevResult> deviation(std::span<const double> data, InputKind kind, double tau0_s,
                            const DeviationOptions& options, Phase& phase);

// All channels at once: one channel per task on `threads` worker threads
// (0 = std::thread::hardware_concurrency()), each with its own phase buffer.
// Results in channel order. A channel that cannot be analysed (too short, no
// finite sample) gives a result with no points, samples and gaps set; invalid
// arguments (tau0_s, tau set) give results with no points for every channel
// (check them first with averagingFactors, or use deviation() for the Error).
std::vector<DevResult> computeMany(const std::vector<std::span<const double>>& channels,
                                   InputKind kind, double tau0_s, const DeviationOptions& options,
                                   unsigned threads = 0);

// A channel given by its length and a function that writes its samples, in
// order, to out[0 .. size): e.g. decoding a compact store
// (formats/CompactSamples.h) on the worker thread that needs it, straight into
// that worker's phase buffer. The input then never exists as doubles, and
// computeMany on C such channels peaks at the compact data + threads (N + 1)
// 8 bytes. Results are bit for bit those of the span overload on the same
// values (the phase is built in place by the same code).
struct ChannelSource {
  uint64_t size = 0;
  std::function<void(double* out)> read;
};
std::vector<DevResult> computeMany(const std::vector<ChannelSource>& channels, InputKind kind,
                                   double tau0_s, const DeviationOptions& options, unsigned threads = 0);

namespace detail {
// Non-overlapping Hadamard deviation (Stable32's HDEV, stop ratio 5) of a
// prepared phase, for comparisons with Stable32 tables; type is reported as
// OHDEV and no confidence is attached (DevType has no HDEV yet).
Result<DevResult> hadamardNonOverlapping(const Phase& phase, const TauSpec& taus);

// Sum of D2(i)^2 (order 2) or D3(i)^2 (order 3) over i in [i0, i1) for lag m,
// the vectorised inner loop (exposed for tests and benchmarks).
double sumSquaredDifferences(const double* x, int64_t m, int64_t i0, int64_t i1, int order);

// The fused pass's kernel for several factors over the same term starts:
// out[q] = sumSquaredDifferences(x, m[q], i0, i1, order) bit for bit, q <
// count, count 2 or 4 (exposed for tests).
void sumSquaredDifferencesMulti(const double* x, const int64_t* m, int count, int64_t i0,
                                int64_t i1, int order, double* out);

// The fused pass's kernel for factors in octave steps m0, 2 m0, 4 m0, ...
// (streams shared, AVX-512): out[q] = sumSquaredDifferences(x, m0 << q, i0,
// i1, 2) bit for bit, q < count, count 2 to 8; false (out untouched) where
// the CPU or the build has no such kernel (exposed for tests).
bool sumSquaredDifferencesOctave(const double* x, int64_t m0, int count, int64_t i0, int64_t i1,
                                 double* out);
}  // namespace detail

}  // namespace rimu::allan
