// SPDX-License-Identifier: GPL-3.0-or-later
// Confidence intervals: chi-squared bounds (common/Chi2), Greenhall & Riley edf, lag-1
// autocorrelation noise identification. Sources are listed in Confidence.h.
#include "allan/Confidence.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>
#include <utility>

#include "common/Chi2.h"

namespace rimu::allan {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ------------------------------------------------------------ Greenhall ---

using ld = long double;

// [GR2003] eq. (7): sw(t) for the noise exponent alpha (0 ln 0 = 0).
ld sw(ld t, int alpha) {
  const ld at = std::fabs(t);
  switch (alpha) {
    case 2:
      return -at;
    case 1:
      return at == 0 ? 0 : t * t * std::log(at);
    case 0:
      return at * at * at;
    case -1:
      return at == 0 ? 0 : -(t * t * t * t) * std::log(at);
    case -2:
      return -(at * at * at * at * at);
    case -3:
      return at == 0 ? 0 : (t * t * t * t * t * t) * std::log(at);
    case -4:
      return at * at * at * at * at * at * at;
    default:
      return std::numeric_limits<ld>::quiet_NaN();
  }
}

// [GR2003] eq. (8): sx(t) = F^2 [2 sw(t) - sw(t - 1/F) - sw(t + 1/F)];
// F = infinity (f_inf) gives sw(t) of alpha + 2.
ld sx(ld t, ld F, bool f_inf, int alpha) {
  if (f_inf) return sw(t, alpha + 2);
  return F * F * (2 * sw(t, alpha) - sw(t - 1 / F, alpha) - sw(t + 1 / F, alpha));
}

// [GR2003] eq. (9): sz(t) = sum_k (-1)^k C(2d, d+k) sx(t + k), k = -d..d.
ld sz(ld t, ld F, bool f_inf, int alpha, int d) {
  static constexpr ld kBinom[4][4] = {{1, 0, 0, 0}, {2, 1, 0, 0}, {6, 4, 1, 0}, {20, 15, 6, 1}};
  ld s = kBinom[d][0] * sx(t, F, f_inf, alpha);
  for (int k = 1; k <= d; ++k) {
    const ld sign = (k % 2) ? -1 : 1;
    s += sign * kBinom[d][k] * (sx(t - k, F, f_inf, alpha) + sx(t + k, F, f_inf, alpha));
  }
  return s;
}

// [GR2003] eq. (10): BasicSum(J, M, S, F) = sz(0)^2 + (1 - J/M) sz(J/S)^2
//   + 2 sum_{j=1}^{J-1} (1 - j/M) sz(j/S)^2.
ld basicSum(ld J, ld M, ld S, ld F, bool f_inf, int alpha, int d) {
  const ld z0 = sz(0, F, f_inf, alpha, d);
  const ld zJ = sz(J / S, F, f_inf, alpha, d);
  ld s = z0 * z0 + (1 - J / M) * zJ * zJ;
  const auto jmax = static_cast<int64_t>(J);
  for (int64_t j = 1; j < jmax; ++j) {
    const ld z = sz(static_cast<ld>(j) / S, F, f_inf, alpha, d);
    s += 2 * (1 - static_cast<ld>(j) / M) * z * z;
  }
  return s;
}

// [GR2003] Table 1: (a0, a1) for modified variances (F = 1), large r; rows
// alpha = 2..-4, columns d = 1..3; 0 marks combinations with alpha + 2d <= 1.
constexpr double kTable1[7][3][2] = {
    {{2.0 / 3, 1.0 / 3}, {7.0 / 9, 1.0 / 2}, {22.0 / 25, 2.0 / 3}},  // alpha  2
    {{0.840, 0.345}, {0.997, 0.616}, {1.141, 0.843}},                // alpha  1
    {{1.079, 0.368}, {1.033, 0.607}, {1.184, 0.848}},                // alpha  0
    {{0, 0}, {1.048, 0.534}, {1.180, 0.816}},                        // alpha -1
    {{0, 0}, {1.302, 0.535}, {1.175, 0.777}},                        // alpha -2
    {{0, 0}, {0, 0}, {1.194, 0.703}},                                // alpha -3
    {{0, 0}, {0, 0}, {1.489, 0.702}},                                // alpha -4
};
// [GR2003] Table 2: (a0, a1) for unmodified variances (F = m), large r.
constexpr double kTable2[7][3][2] = {
    {{3.0 / 2, 1.0 / 2}, {35.0 / 18, 1.0}, {231.0 / 100, 3.0 / 2}},  // alpha  2
    {{78.6, 25.2}, {790.0, 410.0}, {9950.0, 6520.0}},                // alpha  1
    {{2.0 / 3, 1.0 / 6}, {2.0 / 3, 1.0 / 3}, {7.0 / 9, 1.0 / 2}},    // alpha  0
    {{0, 0}, {0.852, 0.375}, {0.997, 0.617}},                        // alpha -1
    {{0, 0}, {1.079, 0.368}, {1.033, 0.607}},                        // alpha -2
    {{0, 0}, {0, 0}, {1.053, 0.553}},                                // alpha -3
    {{0, 0}, {0, 0}, {1.302, 0.535}},                                // alpha -4
};
// [GR2003] Table 3: (b0, b1), sz(0; m, alpha = 1, d) ~ b0 + b1 ln m, d = 1..3.
constexpr double kTable3[3][2] = {{6.0, 4.0}, {15.23, 12.0}, {47.8, 40.0}};

constexpr int kJmax = 100;  // [GR2003] sec. 4: "Jmax = 100"

}  // namespace


// ---------------------------------------------------------------- edf ------

int64_t edfPhasePointsForTerms(uint64_t n, int d, int64_t m, bool overlapping, bool modified) {
  if (n == 0 || m < 1) return 0;
  const int64_t L = (modified ? m : 1) + m * d;
  // M = 1 + floor(S (N - L) / m) == n  <=  N = L + (n - 1) m / S.
  const auto terms = static_cast<int64_t>(n);
  return overlapping ? L + (terms - 1) : L + (terms - 1) * m;
}

double edfGreenhall(int alpha, int d, int64_t m, int64_t N, bool overlapping, bool modified) {
  if (d < 1 || d > 3 || m < 1 || alpha > 2 || alpha + 2 * d <= 1) return kNaN;
  const ld F = modified ? 1 : static_cast<ld>(m);
  const ld S = overlapping ? static_cast<ld>(m) : 1;
  const ld L = static_cast<ld>(m) / F + static_cast<ld>(m) * d;
  if (static_cast<ld>(N) < L) return kNaN;  // no summand
  const ld M = 1 + std::floor(S * (static_cast<ld>(N) - L) / static_cast<ld>(m));
  const ld J = std::min(M, (d + 1) * S);
  const ld r = M / S;
  const int row = 2 - alpha;
  const int col = d - 1;
  const auto a0 = [&](const double(&t)[7][3][2]) { return static_cast<ld>(t[row][col][0]); };
  const auto a1 = [&](const double(&t)[7][3][2]) { return static_cast<ld>(t[row][col][1]); };
  ld inv = 0;
  if (modified) {  // case 1: F = 1, all alpha
    if (J <= kJmax) {
      const ld z0 = sz(0, 1, false, alpha, d);
      inv = basicSum(J, M, S, 1, false, alpha, d) / (z0 * z0 * M);
    } else if (r > d + 1) {
      inv = (a0(kTable1) - a1(kTable1) / r) / r;
    } else {
      const ld mp = kJmax / r;
      const ld z0 = sz(0, 1, false, alpha, d);
      inv = basicSum(kJmax, kJmax, mp, 1, false, alpha, d) / (z0 * z0 * kJmax);
    }
  } else if (alpha <= 0) {  // case 2: F = m, alpha <= 0
    if (J <= kJmax) {
      const bool f_inf = static_cast<ld>(m) * (d + 1) > kJmax;
      const ld z0 = sz(0, F, f_inf, alpha, d);
      inv = basicSum(J, M, S, F, f_inf, alpha, d) / (z0 * z0 * M);
    } else if (r > d + 1) {
      inv = (a0(kTable2) - a1(kTable2) / r) / r;
    } else {
      const ld mp = kJmax / r;
      const ld z0 = sz(0, 0, true, alpha, d);
      inv = basicSum(kJmax, kJmax, mp, 0, true, alpha, d) / (z0 * z0 * kJmax);
    }
  } else if (alpha == 1) {  // case 3: F = m, flicker PM
    if (J <= kJmax) {
      const ld z0 = sz(0, F, false, 1, d);
      inv = basicSum(J, M, S, F, false, 1, d) / (z0 * z0 * M);
    } else {
      const ld b = static_cast<ld>(kTable3[col][0]) +
                   static_cast<ld>(kTable3[col][1]) * std::log(static_cast<ld>(m));
      if (r > d + 1) {
        inv = (a0(kTable2) - a1(kTable2) / r) / (b * b * r);
      } else {
        const ld mp = kJmax / r;
        inv = basicSum(kJmax, kJmax, mp, mp, false, 1, d) / (b * b * kJmax);
      }
    }
  } else {  // case 4: F = m, white PM: correlations only at whole-tau lags k S
    static constexpr ld kBinom[4][4] = {{1, 0, 0, 0}, {2, 1, 0, 0}, {6, 4, 1, 0}, {20, 15, 6, 1}};
    const ld kmax = std::min<ld>(std::ceil(r) - 1, d);
    ld s = 1;
    for (int k = 1; k <= kmax; ++k) {
      const ld rho = kBinom[d][k] / kBinom[d][0];
      s += 2 * (1 - k / r) * rho * rho;
    }
    inv = s / M;
  }
  if (!(inv > 0)) return kNaN;
  return static_cast<double>(1 / inv);
}

double edfSimple(int alpha, int64_t m, int64_t N) {
  if (m < 1 || N < 2 * m + 1) return kNaN;
  const double n = static_cast<double>(N);
  const double mm = static_cast<double>(m);
  switch (alpha) {
    case 2:  // white PM
      return (n + 1) * (n - 2 * mm) / (2 * (n - mm));
    case 1: {  // flicker PM
      const double a = (n - 1) / (2 * mm);
      const double b = (2 * mm + 1) * (n - 1) / 4;
      if (!(a > 1) || !(b > 1)) return kNaN;
      return std::exp(std::sqrt(std::log(a) * std::log(b)));
    }
    case 0:  // white FM
      return (3 * (n - 1) / (2 * mm) - 2 * (n - 2) / n) * (4 * mm * mm / (4 * mm * mm + 5));
    case -1:  // flicker FM
      if (m == 1) return 2 * (n - 2) / (2.3 * n - 4.9);
      return 5 * n * n / (4 * mm * (n + 3 * mm));
    case -2:  // random-walk FM
      if (N < 4) return kNaN;
      return (n - 2) / (mm * (n - 3) * (n - 3)) *
             ((n - 1) * (n - 1) - 3 * mm * (n - 1) + 4 * mm * mm);
    default:
      return kNaN;
  }
}

// ----------------------------------------------------------- noise ID ------

namespace {

// The lag-1 sums' order. Term i of a record goes to partial sum i % 8 and
// the partial sums are added as a tree at the end (addLanes): eight
// independent chains of additions instead of one, so that a record of 2^18
// points is summed in vectors at the processor's throughput (lag1FirstSums,
// lag1Products) instead of at one addition's latency per point. Every path
// (this one, with gaps; lag1Job, gap-free) adds the same terms in the same
// order, so r1 and alpha are the same on every path bit for bit.
constexpr int kIdLanes = 8;

inline double addLanes(const double* s) {
  return ((s[0] + s[4]) + (s[1] + s[5])) + ((s[2] + s[6]) + (s[3] + s[7]));
}

// Lag-1 autocorrelation over finite values; pairs need both ends finite.
// count receives the number of finite values.
double lag1Autocorrelation(const std::vector<double>& z, int64_t* count) {
  double sum[kIdLanes] = {};
  int64_t n = 0;
  for (size_t i = 0; i < z.size(); ++i)
    if (std::isfinite(z[i])) {
      sum[i % kIdLanes] += z[i];
      ++n;
    }
  *count = n;
  if (n < 2) return kNaN;
  const double mean = addLanes(sum) / static_cast<double>(n);
  double num[kIdLanes] = {}, den[kIdLanes] = {};
  for (size_t i = 0; i < z.size(); ++i) {
    if (!std::isfinite(z[i])) continue;
    const double a = z[i] - mean;
    den[i % kIdLanes] += a * a;
    if (i + 1 < z.size() && std::isfinite(z[i + 1])) num[i % kIdLanes] += a * (z[i + 1] - mean);
  }
  const double d = addLanes(den);
  if (!(d > 0)) return kNaN;
  return addLanes(num) / d;
}

// Barnes' bias function B1(N, mu) (NBS TN 375, as summarised in SP1065).
double b1Theory(double n, int mu) {
  if (mu == 0) return n * std::log(n) / (2 * (n - 1) * std::log(2.0));
  return n * (1 - std::pow(n, mu)) / (2 * (n - 1) * (1 - std::pow(2.0, mu)));
}

// Allan variance at m from phase (tau0 = 1 units, like ybar = dx / m below):
// overlapping (stride 1) or non-overlapping (stride m); terms with a NaN
// end are skipped. NaN without any term.
double avarFromPhase(const double* x, int64_t n, int64_t m, bool overlapping) {
  const int64_t stride = overlapping ? 1 : m;
  double sum = 0;
  int64_t terms = 0;
  for (int64_t i = 0; i + 2 * m < n; i += stride) {
    const double d2 = x[i + 2 * m] - 2 * x[i + m] + x[i];
    if (!std::isfinite(d2)) continue;
    sum += d2 * d2;
    ++terms;
  }
  if (terms == 0) return kNaN;
  const double mm = static_cast<double>(m);
  return sum / (2.0 * static_cast<double>(terms) * mm * mm);
}

// B1 fallback: ratio of the standard variance of the tau-averaged frequencies
// ybar (finite values, gaps skipped) to the Allan variance avar of the same
// tau (overlapping for the overlapping estimators, as Stable32 does: its
// fallback alpha differs between ADEV and OADEV tables at the same m).
int b1NoiseId(const std::vector<double>& ybar, double avar, bool* ok) {
  *ok = false;
  double sum = 0;
  int64_t n = 0;
  for (double v : ybar)
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  if (n < 4 || !(avar > 0)) return 0;
  const double mean = sum / static_cast<double>(n);
  double var = 0;
  for (double v : ybar)
    if (std::isfinite(v)) var += (v - mean) * (v - mean);
  var /= static_cast<double>(n - 1);
  if (!(var > 0)) return 0;
  const double b1 = var / avar;
  const double nn = static_cast<double>(n);
  // Candidates alpha = 1 (PM; B1 does not separate white from flicker PM),
  // 0, -1, -2 with mu = -alpha - 1; boundaries at the geometric means.
  static constexpr int kAlpha[4] = {1, 0, -1, -2};
  int best = kAlpha[3];
  for (int i = 0; i < 3; ++i) {
    const double here = b1Theory(nn, -kAlpha[i] - 1);
    const double next = b1Theory(nn, -kAlpha[i + 1] - 1);
    if (b1 < std::sqrt(here * next)) {
      best = kAlpha[i];
      break;
    }
  }
  *ok = true;
  return best;
}

// The lag-1 estimate r1 has a standard error of about 1/sqrt(n) for n points,
// so 2^18 points (0.002) decide the noise type with two orders of margin on
// the 0.25 decision steps of delta. A longer decimated record is identified
// from the 2^18 points at its centre: the cost per tau is bounded instead of
// O(N/m), which for a 48-hour 125 Hz channel was most of the engine's time.
constexpr int64_t kMaxIdPoints = int64_t(1) << 18;

// needs_b1 (optional): where the record is too short for the lag-1 method,
// set it and return 0 instead of taking the B1 fallback (which needs the
// Allan variance at m).
int identifyNoiseImpl(const double* x_phase, int64_t n_phase, int64_t m, int d, bool overlapping,
                      bool* identified, double avar_hint = kNaN, bool* needs_b1 = nullptr) {
  if (identified) *identified = false;
  d = std::clamp(d, 1, 3);
  const int alpha_min = 2 - 2 * d;
  if (x_phase == nullptr || n_phase < 2 || m < 1) return 0;
  // 1. decimate the phase at m (at most kMaxIdPoints points, centred).
  const int64_t total = (n_phase - 1) / m + 1;
  const int64_t take = std::min(total, kMaxIdPoints);
  const int64_t first = ((total - take) / 2) * m;
  std::vector<double> z;
  z.reserve(static_cast<size_t>(take));
  for (int64_t k = 0, i = first; k < take; ++k, i += m) z.push_back(x_phase[i]);
  int64_t finite = 0;
  for (double v : z)
    if (std::isfinite(v)) ++finite;
  // [RG2004]: the method needs at least about 30 points.
  constexpr int64_t kMinPoints = 30;
  if (finite < kMinPoints) {
    if (needs_b1 != nullptr) {
      *needs_b1 = true;
      return 0;
    }
    std::vector<double> ybar;
    for (size_t i = 0; i + 1 < z.size(); ++i)
      ybar.push_back((z[i + 1] - z[i]) / static_cast<double>(m));
    bool ok = false;
    const double avar =
        std::isfinite(avar_hint) ? avar_hint : avarFromPhase(x_phase, n_phase, m, overlapping);
    const int a = b1NoiseId(ybar, avar, &ok);
    return std::clamp(a, alpha_min, 2);
  }
  // 2./3. difference until delta < 0.25 or dd reaches d.
  for (int dd = 0;; ++dd) {
    int64_t count = 0;
    const double r1 = lag1Autocorrelation(z, &count);
    if (!std::isfinite(r1)) return 0;  // constant data: nothing to identify
    const double delta = r1 / (1 + r1);
    if (delta < 0.25 || dd >= d) {
      if (identified) *identified = true;
      const int p = -static_cast<int>(std::lround(2 * delta)) - 2 * dd;
      return std::clamp(p + 2, alpha_min, 2);
    }
    for (size_t i = 0; i + 1 < z.size(); ++i) z[i] = z[i + 1] - z[i];
    z.pop_back();
  }
}

// The lag-1 method's common case: a gap-free decimated record whose first
// one or two lag-1 autocorrelations (dd = 0, 1) decide the noise type. A
// job reads z_k = src[k stride], k < take; done = false where the record is
// not all finite or needs dd >= 2 (identifyNoiseImpl's general path then).
struct IdJob {
  int64_t m = 0, take = 0;  // the decimation of identifyNoiseImpl step 1:
  const double* src = nullptr;  // z_k = src[k stride], k < take
  int64_t stride = 0;
  bool done = false;
  int alpha = 0;
  bool identified = false;
};

// identifyNoiseImpl's steps 2./3. for dd = 0, 1 from the two lag-1
// autocorrelations (r1[dd]; NaN: constant data).
void decide(IdJob& job, const double* r1, int d) {
  const int alpha_min = 2 - 2 * d;
  for (int dd = 0; dd < 2; ++dd) {
    if (!std::isfinite(r1[dd])) {  // constant data: nothing to identify
      job.done = true;
      job.alpha = 0;
      job.identified = false;
      return;
    }
    const double delta = r1[dd] / (1 + r1[dd]);
    if (delta < 0.25 || dd >= d) {
      job.done = true;
      job.identified = true;
      const int p = -static_cast<int>(std::lround(2 * delta)) - 2 * dd;
      job.alpha = std::clamp(p + 2, alpha_min, 2);
      return;
    }
  }
}

// The kernels hold the kIdLanes partial sums in one vector of eight doubles
// (GCC/clang vector extension: one AVX-512 register, two AVX2 ones, four
// SSE2 ones), each element computed as the scalar code computes it: this
// file is compiled without floating-point contraction (-ffp-contract=off,
// core/allan/CMakeLists.txt), so no clone fuses a multiply and an add, and
// element j is partial sum j of lag1Autocorrelation on every CPU.
#if defined(__x86_64__) && defined(__GNUC__) && defined(__linux__)
#define RIMU_ID_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define RIMU_ID_CLONES
#endif
typedef double V8 __attribute__((vector_size(64)));
typedef double V8u __attribute__((vector_size(64), aligned(8), may_alias));
#define RIMU_LOAD8(p) (*reinterpret_cast<const V8u*>(p))
static_assert(kIdLanes == 8);

// The lag-1 sums of a contiguous finite record z[0 .. n), n >= 3: the sums
// of z and of its differences (lag1Autocorrelation's first loop, dd 0 and 1)
// into s0, s1 (kIdLanes partial sums each).
RIMU_ID_CLONES
void lag1FirstSums(const double* z, int64_t n, double* s0, double* s1) {
  V8 a{}, b{};
  int64_t i = 0;
  for (; i + kIdLanes < n; i += kIdLanes) {
    const V8 v = RIMU_LOAD8(z + i), w = RIMU_LOAD8(z + i + 1);
    a += v;
    b += w - v;
  }
  __builtin_memcpy(s0, &a, sizeof a);
  __builtin_memcpy(s1, &b, sizeof b);
  for (; i < n; ++i) {
    s0[i % kIdLanes] += z[i];
    if (i + 1 < n) s1[i % kIdLanes] += z[i + 1] - z[i];
  }
}

// The products (lag1Autocorrelation's second loop, dd 0 and 1, with the
// means mu0, mu1) into den0, num0, den1, num1.
RIMU_ID_CLONES
void lag1Products(const double* z, int64_t n, double mu0, double mu1, double* den0, double* num0,
                  double* den1, double* num1) {
  V8 d0{}, n0{}, d1{}, n1{};
  int64_t i = 0;
  for (; i + kIdLanes + 1 < n; i += kIdLanes) {
    const V8 r = RIMU_LOAD8(z + i), s = RIMU_LOAD8(z + i + 1), t = RIMU_LOAD8(z + i + 2);
    const V8 a0 = r - mu0;
    d0 += a0 * a0;
    n0 += a0 * (s - mu0);
    const V8 a1 = (s - r) - mu1;
    d1 += a1 * a1;
    n1 += a1 * ((t - s) - mu1);
  }
  __builtin_memcpy(den0, &d0, sizeof d0);
  __builtin_memcpy(num0, &n0, sizeof n0);
  __builtin_memcpy(den1, &d1, sizeof d1);
  __builtin_memcpy(num1, &n1, sizeof n1);
  for (; i < n; ++i) {
    const auto j = static_cast<size_t>(i % kIdLanes);
    const double a0 = z[i] - mu0;
    den0[j] += a0 * a0;
    if (i + 1 < n) {
      num0[j] += a0 * (z[i + 1] - mu0);
      const double a1 = (z[i + 1] - z[i]) - mu1;
      den1[j] += a1 * a1;
      if (i + 2 < n) num1[j] += a1 * ((z[i + 2] - z[i + 1]) - mu1);
    }
  }
}
#undef RIMU_LOAD8

// lag1Autocorrelation of a contiguous record z[0 .. n), n >= 3, and of its
// first differences (r1[0], r1[1]) in two passes over it; false where a
// value is not finite (identifyNoiseImpl's general path skips those).
bool lag1Pair(const double* z, int64_t n, double* r1) {
  double s0[kIdLanes], s1[kIdLanes];
  lag1FirstSums(z, n, s0, s1);
  const double sum0 = addLanes(s0), sum1 = addLanes(s1);
  // A sum is finite exactly when every term is (overflow aside: then the slow path).
  if (!std::isfinite(sum0) || !std::isfinite(sum1)) return false;
  const double mu0 = sum0 / static_cast<double>(n), mu1 = sum1 / static_cast<double>(n - 1);
  double den0[kIdLanes], num0[kIdLanes], den1[kIdLanes], num1[kIdLanes];
  lag1Products(z, n, mu0, mu1, den0, num0, den1, num1);
  const double d0 = addLanes(den0), d1 = addLanes(den1);
  r1[0] = d0 > 0 ? addLanes(num0) / d0 : kNaN;
  r1[1] = d1 > 0 ? addLanes(num1) / d1 : kNaN;
  return true;
}

// One job: its record (gathered into `compact` when strided), both
// difference orders' sums in two passes over it.
void lag1Job(IdJob& job, int d, std::vector<double>& compact) {
  const int64_t n = job.take;
  if (n < 3) return;
  const double* z = job.src;
  if (job.stride != 1) {
    if (compact.size() < static_cast<size_t>(n)) compact.resize(static_cast<size_t>(n));
    for (int64_t k = 0; k < n; ++k) compact[static_cast<size_t>(k)] = job.src[k * job.stride];
    z = compact.data();
  }
  double r1[2];
  if (lag1Pair(z, n, r1)) decide(job, r1, d);
}

}  // namespace

int identifyNoise(const double* x_phase, int64_t n_phase, int64_t m, int d, bool* identified) {
  return identifyNoiseImpl(x_phase, n_phase, m, d, true, identified);
}

int identifyNoise(const double* x_phase, int64_t n_phase, int64_t m, int d, bool overlapping,
                  bool* identified) {
  return identifyNoiseImpl(x_phase, n_phase, m, d, overlapping, identified);
}

// --------------------------------------------------------------- bounds ----

namespace {

bool boundable(double dev, double edf, double confidence) {
  return edf > 0 && std::isfinite(edf) && confidence > 0 && confidence < 1 && dev >= 0;
}

// The quantiles of the bounds: chi2Quantile(1 - p/2, edf), chi2Quantile(p/2, edf).
BoundQuantiles quantilesOf(double edf, double confidence) {
  const double p = 1 - confidence;
  return {edf, chi2Quantile(1 - p / 2, edf), chi2Quantile(p / 2, edf)};
}

void boundsFrom(double dev, const BoundQuantiles& q, double* lo, double* hi) {
  const double var = dev * dev;
  if (lo) *lo = std::sqrt(q.edf * var / q.q_lo);  // SP1065 eq. (45)
  if (hi) *hi = std::sqrt(q.edf * var / q.q_hi);
}

}  // namespace

void chi2Bounds(double dev, double edf, double confidence, double* lo, double* hi) {
  if (boundable(dev, edf, confidence)) {
    boundsFrom(dev, quantilesOf(edf, confidence), lo, hi);
    return;
  }
  if (lo) *lo = kNaN;
  if (hi) *hi = kNaN;
}

namespace {

struct EstimatorShape {
  int d;
  bool overlapping;
  bool modified;
};

EstimatorShape shapeOf(DevType t) {
  switch (t) {
    case DevType::OADEV:
      return {2, true, false};
    case DevType::ADEV:
      return {2, false, false};
    case DevType::MDEV:
      return {2, true, true};
    case DevType::OHDEV:
      return {3, true, false};
  }
  return {2, true, false};
}

// `ahead` (optional): this point's quantiles computed beforehand, used when
// its edf is the one they were computed for (bit for bit), so the bounds are
// the same either way.
void boundPoint(DevPoint& p, const EstimatorShape& e, int64_t n_fallback, double confidence,
                const BoundQuantiles* ahead = nullptr) {
  const int64_t N =
      p.n > 0 ? edfPhasePointsForTerms(p.n, e.d, p.m, e.overlapping, e.modified) : n_fallback;
  p.edf = edfGreenhall(p.alpha, e.d, p.m, N, e.overlapping, e.modified);
  if (ahead != nullptr && std::memcmp(&ahead->edf, &p.edf, sizeof p.edf) == 0 &&
      boundable(p.dev, p.edf, confidence)) {
    boundsFrom(p.dev, *ahead, &p.lo, &p.hi);
    return;
  }
  chi2Bounds(p.dev, p.edf, confidence, &p.lo, &p.hi);
}

}  // namespace

namespace {

// The lag-1 method's common case (lag1Job) for every point's m; jobs[i].done
// = false where the B1 fallback or identifyNoiseImpl's general path must decide.
std::vector<IdJob> batchJobs(const std::vector<int64_t>& ms, const double* x_phase,
                             int64_t n_phase, int d, unsigned threads, NoiseIdScratch& scratch) {
  std::vector<IdJob> jobs(ms.size());
  if (x_phase == nullptr || n_phase < 2) return jobs;
  std::vector<double>& base = scratch.base;  // x[k mb], k <= (n_phase - 1) / mb: the records that start at 0
  std::vector<size_t> todo;
  int64_t mb = 0;
  for (size_t i = 0; i < ms.size(); ++i) {
    const int64_t m = ms[i];
    if (m < 1) continue;
    const int64_t total = (n_phase - 1) / m + 1;
    const int64_t take = std::min(total, kMaxIdPoints);
    if (take < 30) continue;  // the B1 fallback's region (identifyNoiseImpl)
    IdJob& j = jobs[i];
    j.m = m;
    j.take = take;
    j.src = x_phase + ((total - take) / 2) * m;
    j.stride = m;
    // A whole record (take == total) decimated at a multiple of an earlier
    // whole record's m: read from that one's copy, which is far smaller than
    // x (one cache line of x per point for m >= 8 otherwise).
    if (take == total && (mb == 0 || m % mb == 0) && m >= 8) {
      if (mb == 0) {
        mb = m;
        base.resize(static_cast<size_t>(total));
        for (int64_t k = 0; k < total; ++k) base[static_cast<size_t>(k)] = x_phase[k * m];
      }
      j.src = base.data();
      j.stride = m / mb;
    }
    todo.push_back(i);
  }
  // Every thread takes jobs from a shared counter, the longest first; the
  // calling thread works in its scratch (kept from call to call), the others
  // in their own.
  std::stable_sort(todo.begin(), todo.end(),
                   [&](size_t u, size_t v) { return jobs[u].take > jobs[v].take; });
  std::atomic<size_t> next{0};
  auto work = [&](std::vector<double>& compact) {
    for (size_t u = next++; u < todo.size(); u = next++) lag1Job(jobs[todo[u]], d, compact);
  };
  threads = static_cast<unsigned>(std::min<size_t>(std::max(threads, 1u), todo.size()));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t)
    pool.emplace_back([&] {
      std::vector<double> compact;
      work(compact);
    });
  work(scratch.compact);
  for (auto& t : pool) t.join();
  return jobs;
}

}  // namespace

std::vector<NoiseId> identifyNoiseLag1(DevType type, const std::vector<int64_t>& m,
                                       const double* x_phase, int64_t n_phase, unsigned threads,
                                       NoiseIdScratch* scratch) {
  const int d = std::clamp(shapeOf(type).d, 1, 3);
  // This thread's scratch, kept from call to call, unless the caller lends one.
  static thread_local NoiseIdScratch own;
  const std::vector<IdJob> jobs =
      batchJobs(m, x_phase, n_phase, d, threads, scratch ? *scratch : own);
  std::vector<NoiseId> out(jobs.size());
  const bool overlapping = shapeOf(type).overlapping;
  for (size_t i = 0; i < jobs.size(); ++i) {
    out[i] = NoiseId{jobs[i].done, jobs[i].identified, jobs[i].alpha};
    // The rest of the lag-1 method (records with gaps, a third difference)
    // needs no deviation either; only the B1 fallback is left undecided.
    if (!jobs[i].done && m[i] >= 1 && x_phase != nullptr && n_phase >= 2) {
      bool ok = false, needs_b1 = false;
      const int alpha =
          identifyNoiseImpl(x_phase, n_phase, m[i], d, overlapping, &ok, kNaN, &needs_b1);
      if (!needs_b1) out[i] = NoiseId{true, ok, alpha};
    }
  }
  return out;
}

// The rule of fillConfidence's loop for a point's final alpha: an alpha the
// lag-1 method did not identify is not above the last identified one.
namespace {
struct AlphaRule {
  int last_identified = 2;
  int apply(int alpha, bool identified) {
    if (identified) {
      last_identified = alpha;
      return alpha;
    }
    return std::min(alpha, last_identified);
  }
};
}  // namespace

std::vector<BoundQuantiles> boundQuantilesAhead(DevType type, const std::vector<NoiseId>& lag1,
                                                const std::vector<int64_t>& m,
                                                const std::vector<uint64_t>& n,
                                                double confidence) {
  const EstimatorShape e = shapeOf(type);
  std::vector<BoundQuantiles> out;
  AlphaRule rule;
  for (size_t i = 0; i < lag1.size() && i < m.size() && i < n.size(); ++i) {
    // An undecided point's alpha needs its deviation (the B1 fallback), and
    // the rule carries it on to the points after it.
    if (!lag1[i].decided || n[i] == 0) break;
    const int alpha = rule.apply(lag1[i].alpha, lag1[i].identified);
    const int64_t N = edfPhasePointsForTerms(n[i], e.d, m[i], e.overlapping, e.modified);
    const double edf = edfGreenhall(alpha, e.d, m[i], N, e.overlapping, e.modified);
    out.push_back(boundable(0.0, edf, confidence) ? quantilesOf(edf, confidence)
                                                  : BoundQuantiles{});
  }
  return out;
}

void fillConfidence(DevResult& r, const double* x_phase, int64_t n_phase, double confidence,
                    unsigned threads, const std::vector<NoiseId>* lag1,
                    const std::vector<BoundQuantiles>* ahead) {
  const EstimatorShape e = shapeOf(r.type);
  r.confidence = confidence;
  // Only a point without terms needs the count of finite phase points.
  int64_t finite = 0;
  if (std::any_of(r.points.begin(), r.points.end(), [](const DevPoint& p) { return p.n == 0; }))
    for (int64_t i = 0; x_phase && i < n_phase; ++i)
      if (std::isfinite(x_phase[i])) ++finite;
  std::vector<NoiseId> ids;
  if (lag1 == nullptr || lag1->size() != r.points.size()) {
    std::vector<int64_t> ms(r.points.size());
    for (size_t i = 0; i < ms.size(); ++i) ms[i] = r.points[i].m;
    ids = identifyNoiseLag1(r.type, ms, x_phase, n_phase, threads);
    lag1 = &ids;
  }
  const std::vector<NoiseId>& jobs = *lag1;
  // The B1 fallback needs the Allan variance at the point's m in phase units
  // (tau0 = 1); for ADEV/OADEV it is the point's own deviation, already known.
  const bool allan = r.type == DevType::OADEV || r.type == DevType::ADEV;
  // Power-law noise types dominate from white PM at short tau towards random
  // walk at long tau, so alpha does not rise with tau. The B1 fallback (fewer
  // than 30 decimated points) is noisy; a fallback alpha above the last one
  // the lag-1 method identified is replaced by that one. Without this a
  // 10-cluster point of IMU data could be read as flicker PM and get an edf
  // of 300 instead of 20.
  AlphaRule rule;
  for (size_t i = 0; i < r.points.size(); ++i) {
    DevPoint& p = r.points[i];
    bool ok = jobs[i].identified;
    if (jobs[i].decided) {
      p.alpha = jobs[i].alpha;
    } else {
      const double hint = allan ? p.dev * p.dev * r.tau0_s * r.tau0_s : kNaN;
      p.alpha = identifyNoiseImpl(x_phase, n_phase, p.m, e.d, e.overlapping, &ok, hint);
    }
    p.alpha = rule.apply(p.alpha, ok);
    p.alpha_identified = ok;
    boundPoint(p, e, finite, confidence,
               ahead != nullptr && i < ahead->size() ? &(*ahead)[i] : nullptr);
  }
}

namespace detail {

double lag1Autocorrelation(const double* z, int64_t n) {
  int64_t count = 0;
  return rimu::allan::lag1Autocorrelation(std::vector<double>(z, z + std::max<int64_t>(n, 0)),
                                          &count);
}

bool lag1AutocorrelationPair(const double* z, int64_t n, double* r1_z, double* r1_dz) {
  double r1[2];
  if (n < 3 || !lag1Pair(z, n, r1)) return false;
  *r1_z = r1[0];
  *r1_dz = r1[1];
  return true;
}

}  // namespace detail

void fillConfidenceWithAlpha(DevResult& r, const std::vector<int>& alpha_per_point,
                             double confidence) {
  const EstimatorShape e = shapeOf(r.type);
  r.confidence = confidence;
  const auto n_fallback = static_cast<int64_t>(r.samples + 1 - std::min(r.gaps, r.samples + 1));
  for (size_t i = 0; i < r.points.size(); ++i) {
    DevPoint& p = r.points[i];
    if (i < alpha_per_point.size()) {
      p.alpha = alpha_per_point[i];
      p.alpha_identified = true;
    }
    boundPoint(p, e, n_fallback, confidence);
  }
}

}  // namespace rimu::allan
