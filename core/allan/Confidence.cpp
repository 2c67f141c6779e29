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

// Lag-1 autocorrelation over finite values; pairs need both ends finite.
// count receives the number of finite values.
double lag1Autocorrelation(const std::vector<double>& z, int64_t* count) {
  double sum = 0;
  int64_t n = 0;
  for (double v : z)
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  *count = n;
  if (n < 2) return kNaN;
  const double mean = sum / static_cast<double>(n);
  double num = 0, den = 0;
  for (size_t i = 0; i < z.size(); ++i) {
    if (!std::isfinite(z[i])) continue;
    const double a = z[i] - mean;
    den += a * a;
    if (i + 1 < z.size() && std::isfinite(z[i + 1])) num += a * (z[i + 1] - mean);
  }
  if (!(den > 0)) return kNaN;
  return num / den;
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

// The lag-1 method's common case, for up to kBatch taus at once: the
// decimated records of gap-free phase, whose first one or two lag-1
// autocorrelations (dd = 0, 1) decide the noise type. identifyNoiseImpl walks
// each record three times per difference order, one long chain of dependent
// additions at a time (the sum, then the two products), which leaves the
// processor waiting on each addition's latency; here the records of four taus
// and both difference orders advance together, eight independent chains per
// loop. Every chain adds the same terms in the same order as
// lag1Autocorrelation, so r1 and hence alpha are bit for bit the same; a tau
// whose record is not all finite or that needs dd >= 2 goes through
// identifyNoiseImpl (done = false).
struct IdJob {
  int64_t m = 0, take = 0;  // the decimation of identifyNoiseImpl step 1:
  const double* src = nullptr;  // z_k = src[k stride], k < take
  int64_t stride = 0;
  bool done = false;
  int alpha = 0;
  bool identified = false;
};

constexpr int kBatch = 4;
constexpr int64_t kChunk = 256;  // rows of the interleaved block (8 KiB, in L1)

// Rows k0 .. k1 - 1 of the four decimated records, interleaved: z[(k - k0) kBatch + q].
inline void gatherRows(const double* const* src, const int64_t* m, int64_t k0, int64_t k1,
                       double* z) {
  for (int64_t k = k0; k < k1; ++k)
    for (int q = 0; q < kBatch; ++q) z[(k - k0) * kBatch + q] = src[q][k * m[q]];
}

// identifyNoiseImpl's steps 2./3. for dd = 0, 1 from the lag-1 sums.
void decide(IdJob& job, double den0, double num0, double den1, double num1, int d) {
  const int alpha_min = 2 - 2 * d;
  const double den[2] = {den0, den1}, num[2] = {num0, num1};
  for (int dd = 0; dd < 2; ++dd) {
    const double r1 = den[dd] > 0 ? num[dd] / den[dd] : kNaN;
    if (!std::isfinite(r1)) {  // constant data: nothing to identify
      job.done = true;
      job.alpha = 0;
      job.identified = false;
      return;
    }
    const double delta = r1 / (1 + r1);
    if (delta < 0.25 || dd >= d) {
      job.done = true;
      job.identified = true;
      const int p = -static_cast<int>(std::lround(2 * delta)) - 2 * dd;
      job.alpha = std::clamp(p + 2, alpha_min, 2);
      return;
    }
  }
}

// The hot loops of lag1Batch over `rows` interleaved rows (one more, two
// more rows are read). A row holds one value of each of the kBatch records,
// so it is one four-double vector (GCC/clang vector extension): the records'
// chains advance side by side, each element computed exactly as the scalar
// code (no fused multiply-add in these targets), eight (sums) and sixteen
// (products) independent chains in a few registers.
typedef double V4 __attribute__((vector_size(32)));
static_assert(kBatch == 4);

// Unaligned access to four doubles as one vector.
typedef double V4u __attribute__((vector_size(32), aligned(8), may_alias));
#define RIMU_LOAD4(p) (*reinterpret_cast<const V4u*>(p))
#define RIMU_STORE4(p, v) (*reinterpret_cast<V4u*>(p) = (v))

#if defined(__x86_64__) && defined(__GNUC__) && defined(__linux__)
// AVX2 has no FMA: the same roundings as the baseline build.
#define RIMU_ID_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RIMU_ID_CLONES
#endif

RIMU_ID_CLONES
void sumRows(const double* z, int64_t rows, double* s0, double* s1) {
  V4 a = RIMU_LOAD4(s0), b = RIMU_LOAD4(s1);
  for (int64_t k = 0; k < rows; ++k) {
    const V4 r = RIMU_LOAD4(z + k * kBatch), r1 = RIMU_LOAD4(z + (k + 1) * kBatch);
    a += r;
    b += r1 - r;
  }
  RIMU_STORE4(s0, a);
  RIMU_STORE4(s1, b);
}

RIMU_ID_CLONES
void productRows(const double* z, int64_t rows, const double* m0, const double* m1, double* den0,
                 double* num0, double* den1, double* num1) {
  V4 d0 = RIMU_LOAD4(den0), n0 = RIMU_LOAD4(num0), d1 = RIMU_LOAD4(den1), n1 = RIMU_LOAD4(num1);
  const V4 mu0 = RIMU_LOAD4(m0), mu1 = RIMU_LOAD4(m1);
  for (int64_t k = 0; k < rows; ++k) {
    const V4 r = RIMU_LOAD4(z + k * kBatch), r1 = RIMU_LOAD4(z + (k + 1) * kBatch),
             r2 = RIMU_LOAD4(z + (k + 2) * kBatch);
    const V4 a0 = r - mu0;
    d0 += a0 * a0;
    n0 += a0 * (r1 - mu0);
    const V4 a1 = (r1 - r) - mu1;
    d1 += a1 * a1;
    n1 += a1 * ((r2 - r1) - mu1);
  }
  RIMU_STORE4(den0, d0);
  RIMU_STORE4(num0, n0);
  RIMU_STORE4(den1, d1);
  RIMU_STORE4(num1, n1);
}
#undef RIMU_LOAD4
#undef RIMU_STORE4

void lag1Batch(IdJob* jobs, int count, int d, std::vector<double>& rowsBuffer) {
  int64_t L[kBatch] = {}, m[kBatch] = {}, lmin = std::numeric_limits<int64_t>::max();
  const double* src[kBatch] = {};
  for (int q = 0; q < kBatch; ++q) {
    const IdJob& j = jobs[q < count ? q : 0];  // unused lanes repeat the first
    L[q] = j.take;
    m[q] = j.stride;
    src[q] = j.src;
    lmin = std::min(lmin, L[q]);
  }
  auto v = [src, m](int q, int64_t k) { return src[q][k * m[q]]; };
  // Several taus: their interleaved rows are gathered once, in the first
  // loop, and read again by the second from this thread's buffer (at most
  // kBatch 2^18 doubles, kept for the next call): reading x twice costs more
  // than the arithmetic. One tau (from a compact copy): gathered twice in small blocks.
  double small[(kChunk + 2) * kBatch];
  const bool keep = count > 1;
  if (keep && rowsBuffer.size() < static_cast<size_t>(lmin * kBatch))
    rowsBuffer.resize(static_cast<size_t>(lmin * kBatch));
  auto block = [&](int64_t k0) { return keep ? rowsBuffer.data() + k0 * kBatch : small; };
  // Sums of z (dd 0) and of its differences (dd 1), as lag1Autocorrelation's first loop.
  double s0[kBatch] = {}, s1[kBatch] = {};
  const int64_t ka = lmin - 1;
  for (int64_t k0 = 0; k0 < ka; k0 += kChunk) {
    const int64_t k1 = std::min(ka, k0 + kChunk);
    double* z = block(k0);
    gatherRows(src, m, k0, k1 + 1, z);
    sumRows(z, k1 - k0, s0, s1);
  }
  double m0[kBatch] = {}, m1[kBatch] = {};
  bool finite[kBatch] = {};
  for (int q = 0; q < count; ++q) {
    for (int64_t k = ka; k < L[q]; ++k) s0[q] += v(q, k);
    for (int64_t k = ka; k + 1 < L[q]; ++k) s1[q] += v(q, k + 1) - v(q, k);
    // A sum is finite exactly when every term is (overflow aside: then the slow path).
    finite[q] = std::isfinite(s0[q]) && std::isfinite(s1[q]);
    m0[q] = s0[q] / static_cast<double>(L[q]);
    m1[q] = s1[q] / static_cast<double>(L[q] - 1);
  }
  // The lag-1 products, as lag1Autocorrelation's second loop.
  double den0[kBatch] = {}, num0[kBatch] = {}, den1[kBatch] = {}, num1[kBatch] = {};
  const int64_t kb = lmin - 2;
  for (int64_t k0 = 0; k0 < kb; k0 += kChunk) {
    const int64_t k1 = std::min(kb, k0 + kChunk);
    double* z = block(k0);
    if (!keep) gatherRows(src, m, k0, k1 + 2, z);
    productRows(z, k1 - k0, m0, m1, den0, num0, den1, num1);
  }
  for (int q = 0; q < count; ++q) {
    IdJob& job = jobs[q];
    if (!finite[q]) continue;
    const int64_t n = L[q];
    for (int64_t k = std::max<int64_t>(kb, 0); k < n; ++k) {
      const double a = v(q, k) - m0[q];
      den0[q] += a * a;
      if (k + 1 < n) num0[q] += a * (v(q, k + 1) - m0[q]);
    }
    for (int64_t k = std::max<int64_t>(kb, 0); k + 1 < n; ++k) {
      const double a = (v(q, k + 1) - v(q, k)) - m1[q];
      den1[q] += a * a;
      if (k + 2 < n) num1[q] += a * ((v(q, k + 2) - v(q, k + 1)) - m1[q]);
    }
    decide(job, den0[q], num0[q], den1[q], num1[q], d);
  }
}

// P taus (records of any lengths), each walked as lag1Single walks it (the same
// additions in the same order), the P records side by side over their common
// length: P times the independent chains while the shortest lasts.
template <int P>
void lag1Walk(IdJob* jobs, int d) {
  const double* v[P];
  int64_t st[P], n[P];
  double s0[P], s1[P];
  int64_t common = std::numeric_limits<int64_t>::max();
  for (int p = 0; p < P; ++p) {
    v[p] = jobs[p].src;
    st[p] = jobs[p].stride;
    n[p] = jobs[p].take;
    s0[p] = s1[p] = 0;
    common = std::min(common, n[p]);
  }
  auto sums = [&](int p, int64_t k) {
    s0[p] += v[p][k * st[p]];
    s1[p] += v[p][(k + 1) * st[p]] - v[p][k * st[p]];
  };
  int64_t k = 0;
  for (; k + 1 < common; ++k)
    for (int p = 0; p < P; ++p) sums(p, k);
  double m0[P], m1[P];
  bool ok[P];
  for (int p = 0; p < P; ++p) {
    for (int64_t kk = k; kk + 1 < n[p]; ++kk) sums(p, kk);
    s0[p] += v[p][(n[p] - 1) * st[p]];
    ok[p] = std::isfinite(s0[p]) && std::isfinite(s1[p]);  // else the slow path
    m0[p] = s0[p] / static_cast<double>(n[p]);
    m1[p] = s1[p] / static_cast<double>(n[p] - 1);
  }
  double den0[P], num0[P], den1[P], num1[P];
  auto products = [&](int p, int64_t kk) {
    const double z0 = v[p][kk * st[p]], z1 = v[p][(kk + 1) * st[p]], z2 = v[p][(kk + 2) * st[p]];
    const double a0 = z0 - m0[p];
    den0[p] += a0 * a0;
    num0[p] += a0 * (z1 - m0[p]);
    const double a1 = (z1 - z0) - m1[p];
    den1[p] += a1 * a1;
    num1[p] += a1 * ((z2 - z1) - m1[p]);
  };
  for (int p = 0; p < P; ++p) den0[p] = num0[p] = den1[p] = num1[p] = 0;
  k = 0;
  for (; k + 2 < common; ++k)
    for (int p = 0; p < P; ++p) products(p, k);
  for (int p = 0; p < P; ++p) {
    if (!ok[p]) continue;
    for (int64_t kk = k; kk + 2 < n[p]; ++kk) products(p, kk);
    {  // k = n - 2: the last term of num0, the last of den1
      const double z0 = v[p][(n[p] - 2) * st[p]], z1 = v[p][(n[p] - 1) * st[p]];
      const double a0 = z0 - m0[p];
      den0[p] += a0 * a0;
      num0[p] += a0 * (z1 - m0[p]);
      const double a1 = (z1 - z0) - m1[p];
      den1[p] += a1 * a1;
    }
    const double a = v[p][(n[p] - 1) * st[p]] - m0[p];  // k = n - 1
    den0[p] += a * a;
    decide(jobs[p], den0[p], num0[p], den1[p], num1[p], d);
  }
}

// One tau: both difference orders in one walk of its record (six chains).
void lag1Single(IdJob& job, int d) { lag1Walk<1>(&job, d); }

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

// The lag-1 method's common case (lag1Batch, lag1Single) for every point's m:
// taus of equal record lengths four at a time; jobs[i].done = false where the
// B1 fallback or identifyNoiseImpl's general path must decide.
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
  // Tasks: runs of up to kBatch jobs of similar record lengths (the shortest
  // at least 3/4 of the longest: lag1Batch walks the common length together
  // and each record's rest alone; e.g. m = 1, 2, 4 with 2^18 points and
  // m = 8 with N/8 fill the four lanes).
  std::stable_sort(todo.begin(), todo.end(),
                   [&](size_t u, size_t v) { return jobs[u].take > jobs[v].take; });
  std::vector<std::pair<size_t, int>> tasks;  // (first index in todo, count)
  for (size_t t = 0; t < todo.size();) {
    int c = 1;
    while (c < kBatch && t + static_cast<size_t>(c) < todo.size() &&
           4 * jobs[todo[t + static_cast<size_t>(c)]].take >= 3 * jobs[todo[t]].take)
      ++c;
    tasks.emplace_back(t, c);
    t += static_cast<size_t>(c);
  }
  auto run = [&](size_t t) {
    IdJob group[kBatch];
    const auto [t0, count] = tasks[t];
    for (int q = 0; q < count; ++q) group[q] = jobs[todo[t0 + static_cast<size_t>(q)]];
    lag1Batch(group, count, d, scratch.rows);
    for (int q = 0; q < count; ++q) jobs[todo[t0 + static_cast<size_t>(q)]] = group[q];
  };
  // The calling thread takes the tasks of several taus (their row buffer
  // is this thread's, kept from call to call); every thread takes the single
  // taus from a shared counter.
  // Single taus go in pairs (lag1Walk<2>): the longest with the next.
  std::vector<size_t> single;
  for (size_t t = 0; t < tasks.size(); ++t)
    if (tasks[t].second == 1) single.push_back(todo[tasks[t].first]);
  std::atomic<size_t> next{0};
  auto singles = [&]() {
    for (size_t u = 2 * next++; u < single.size(); u = 2 * next++) {
      if (u + 1 < single.size()) {
        IdJob pair[2] = {jobs[single[u]], jobs[single[u + 1]]};
        lag1Walk<2>(pair, d);
        jobs[single[u]] = pair[0];
        jobs[single[u + 1]] = pair[1];
      } else {
        lag1Single(jobs[single[u]], d);
      }
    }
  };
  threads = static_cast<unsigned>(std::min<size_t>(std::max(threads, 1u), tasks.size()));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(singles);
  for (size_t t = 0; t < tasks.size(); ++t)
    if (tasks[t].second > 1) run(t);
  singles();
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
