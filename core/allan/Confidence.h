// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Confidence intervals of the Allan characterization engine: chi-squared
// bounds for non-integer degrees of freedom (quantiles: common/Chi2), the Greenhall & Riley
// equivalent degrees of freedom (edf), power-law noise identification per tau
// by the lag-1 autocorrelation, and chi-squared bounds on every DevPoint.
//
// Sources:
//  [SP1065]  W. J. Riley, "Handbook of Frequency Stability Analysis",
//            NIST Special Publication 1065 (2008).
//  [GR2003]  C. A. Greenhall, W. J. Riley, "Uncertainty of stability variances
//            based on finite differences", Proc. 35th PTTI Meeting (2003),
//            NASA NTRS 20050061319 (the edf algorithm Stable32 uses).
//  [RG2004]  W. J. Riley, C. A. Greenhall, "Power law noise identification
//            using the lag 1 autocorrelation", Proc. 18th EFTF (2004).
//  [Barnes]  J. A. Barnes, "Tables of bias functions, B1 and B2, for variances
//            based on finite samples of processes with power law spectral
//            densities", NBS Technical Note 375 (1969).
//
// Noise exponent alpha of S_y(f) ~ f^alpha (see Types.h): +2 white PM,
// +1 flicker PM, 0 white FM, -1 flicker FM, -2 random-walk FM; -3, -4 are
// accepted for Hadamard (d = 3) only.

#include <cstdint>
#include <limits>
#include <vector>

#include "allan/Types.h"

namespace rimu::allan {


// Equivalent degrees of freedom of a stability variance estimated from N phase
// points, after [GR2003] sec. 4 ("EDF algorithm"): d = 2 for the Allan family
// (ADEV, OADEV, MDEV, TDEV), d = 3 for Hadamard (HDEV, OHDEV); filter factor
// F = 1 for modified (MDEV, TDEV), F = m otherwise; stride factor S = m for
// overlapping estimators, S = 1 for non-overlapping ones. With L = m/F + m d
// the filter length, M = 1 + floor(S (N - L) / m) the number of summands (the
// "#" column of Stable32), J = min(M, (d+1) S), r = M / S and Jmax = 100:
//   case 1 (modified, all alpha):   J <= Jmax: BasicSum (eq. 10) / (M sz(0)^2);
//                                   r > d+1: (1/r)(a0 - a1/r), Table 1;
//                                   else m' = Jmax/r, BasicSum(Jmax, Jmax, m', 1).
//   case 2 (unmodified, alpha <= 0): as case 1 with F = m when m (d+1) <= Jmax,
//                                   F = infinity otherwise (sx -> sw(alpha + 2));
//                                   large r: Table 2.
//   case 3 (unmodified, alpha = 1): F = m; large r: Table 2 with the ln m
//                                   normalisation b0 + b1 ln m of Table 3.
//   case 4 (unmodified, alpha = 2): closed form; the phase second differences
//                                   are then correlated only at lags of whole
//                                   tau: 1/edf = (1/M)[1 + 2 sum_{k=1}^{K-1}
//                                   (1 - k/r) C(2d, d+k)^2 / C(2d, d)^2],
//                                   K = min(ceil(r), d + 1), which for r > d is
//                                   [GR2003]'s (1/M)(C(4d,2d)/C(2d,d)^2 - d/(2r)).
// The functions sw (eq. 7), sx (eq. 8), sz (eq. 9) and BasicSum (eq. 10) are
// evaluated in long double (F = m up to ~1e7 without visible roundoff).
// Only M matters, so N enters only through M: callers with gaps pass the N of
// a gap-free record with the same number of terms (edfPhasePointsForTerms).
// Returns NaN when m < 1, N < L (no term), d outside 1..3 or alpha outside
// 1 - 2d < alpha <= 2 (the variance does not converge, [GR2003] sec. 2).
double edfGreenhall(int alpha, int d, int64_t m, int64_t N, bool overlapping, bool modified);

// The number of phase points of a gap-free record that gives exactly n terms
// for (d, m, overlapping, modified), i.e. the N with M(N) = n in edfGreenhall.
// 0 when n == 0 or m < 1.
int64_t edfPhasePointsForTerms(uint64_t n, int d, int64_t m, bool overlapping, bool modified);

// Simple edf approximations for the overlapping Allan variance, SP1065
// Table 5 (after Stein 1985); N phase points.
// alpha 2, 1, 0, -1, -2; NaN for other alpha or too few points. Reference
// only: fillConfidence uses edfGreenhall.
double edfSimple(int alpha, int64_t m, int64_t N);

// Dominant power-law noise type at averaging factor m from phase data, by the
// lag-1 autocorrelation method of [RG2004] (also in SP1065's noise
// identification section):
//  1. decimate the phase: z_k = x[k m] (equivalently, averaged frequency at
//     tau = m tau0 is the first difference of z);
//  2. remove the mean; r1 = sum (z_k - mean)(z_{k+1} - mean) / sum (z_k - mean)^2,
//     delta = r1 / (1 + r1);
//  3. if delta < 0.25 or dd >= d (the deviation's difference order, 2 Allan,
//     3 Hadamard): p = -round(2 delta) - 2 dd, alpha = p + 2 (phase);
//     else difference z once more (dd += 1) and go to 2.
// Gaps: NaN phase points stay NaN through decimation and differencing; the
// mean and the sums run over the finite values only and the lag-1 sum over
// pairs of consecutive finite values (the valid segments).
// The method needs >= 30 finite values after decimation ([RG2004]: at least
// about 30). With fewer, the fallback is the B1 ratio ([Barnes], summarised
// in SP1065): the ratio of the standard variance to the Allan variance of the
// tau-averaged frequencies, compared with B1(N, mu) for mu = -alpha - 1
// (alpha = 1, 0, -1, -2; geometric-mean boundaries), and *identified is set
// to false. With fewer than 4 averaged frequencies the result is 0 (white FM)
// and *identified = false. identified may be null. The result is clamped to
// the range edfGreenhall accepts for d (alpha >= 2 - 2d).
// Measured on the Stable32 tables (TestConfidence): the lag-1 result equals
// Stable32's alpha on every octave row with >= 30 decimated points (OCXO,
// GPS), on 165-167 of 169 OCXO all-tau rows (601 of 611 rows in all); the
// B1 fallback is rough (179 of 322 rows).
// This overload uses the overlapping Allan variance in the B1 ratio.
int identifyNoise(const double* x_phase, int64_t n_phase, int64_t m, int d, bool* identified);
// Same, choosing the Allan variance of the B1 fallback: overlapping (OADEV,
// MDEV, OHDEV) or non-overlapping (ADEV); fillConfidence passes r.type's.
int identifyNoise(const double* x_phase, int64_t n_phase, int64_t m, int d, bool overlapping,
                  bool* identified);

// Chi-squared bounds on a deviation, SP1065 eq. (45):
// var_lo = edf s^2 / chi2Quantile(1 - p/2, edf), var_hi = edf s^2 /
// chi2Quantile(p/2, edf), p = 1 - confidence; lo, hi are the square roots.
// NaN bounds when edf is not a positive number or confidence not in (0, 1).
// Stable32 (1.53, 1.60) evidently takes the quantiles for edf > 100 at tail
// probabilities 0.16 / 0.84 for its 0.683 confidence factor (its intervals
// there are 0.62 % narrower); these are exact: against Stable32's tables the
// bounds differ by at most 4.5e-4 relative (6.5e-5 when that is emulated).
void chi2Bounds(double dev, double edf, double confidence, double* lo, double* hi);

// Fills alpha, alpha_identified, edf, lo and hi of every point of r (tau_s,
// m, dev, n already set by the deviation engine) and r.confidence:
// alpha = identifyNoise(x, n, m, d) per tau, edf = edfGreenhall with
//   OADEV: d 2, overlapping;  ADEV: d 2, non-overlapping;
//   MDEV: d 2, overlapping, modified;  OHDEV: d 3, overlapping;
// and the N of edfPhasePointsForTerms(point.n, ...), which equals the phase
// count of a gap-free record and, with gaps, is the record length that gives
// the same number of valid terms (N for the edf = valid terms' equivalent).
// Points with n == 0 use the number of finite phase points.
// `threads` > 1 identifies the noise of several taus at once on that many
// threads (the same results: every tau's computation is the same).
// `lag1` (optional): identifyNoiseLag1's result for these points, computed
// beforehand (e.g. beside the deviation's sums); otherwise computed here.
// `ahead` (optional): boundQuantilesAhead's result for these points; a point
// whose edf comes out as the one computed ahead takes its quantiles from there
// (the same numbers, computed earlier), the others compute theirs.
struct NoiseId;
struct BoundQuantiles;
void fillConfidence(DevResult& r, const double* x_phase, int64_t n_phase,
                    double confidence = 0.683, unsigned threads = 1,
                    const std::vector<NoiseId>* lag1 = nullptr,
                    const std::vector<BoundQuantiles>* ahead = nullptr);

// The part of fillConfidence's noise identification that needs only the
// phase and each point's m (not its deviation): the lag-1 method where it
// decides (decided = true: alpha, identified as identifyNoise gives them);
// decided = false leaves the point to fillConfidence (the B1 fallback for
// fewer than 30 decimated points, which needs the point's deviation).
// type gives the difference order d (2 Allan family, 3 Hadamard).
struct NoiseId {
  bool decided = false;
  bool identified = false;
  int alpha = 0;
};
// The memory the identification works in (compact copies of strided
// decimated records: a few MB for long records). Without one the calling
// thread's own, kept from call to call; a short-lived thread should borrow
// a long-lived one's (fresh pages cost).
struct NoiseIdScratch {
  std::vector<double> compact, base;
};
std::vector<NoiseId> identifyNoiseLag1(DevType type, const std::vector<int64_t>& m,
                                       const double* x_phase, int64_t n_phase,
                                       unsigned threads = 1, NoiseIdScratch* scratch = nullptr);

// The chi-squared quantiles of a point's bounds (chi2Quantile(1 - p/2, edf)
// and chi2Quantile(p/2, edf), p = 1 - confidence) for its edf. They cost more
// than the rest of fillConfidence (an edf of 10^6 takes thousands of terms of
// the incomplete gamma series per evaluation) and need no deviation where the
// lag-1 method decided alpha.
struct BoundQuantiles {
  double edf = std::numeric_limits<double>::quiet_NaN();
  double q_lo = std::numeric_limits<double>::quiet_NaN();
  double q_hi = std::numeric_limits<double>::quiet_NaN();
};
// fillConfidence's edf and quantiles of the leading points whose alpha
// identifyNoiseLag1 decided (lag1), from each point's m and term count n;
// the vector ends at the first undecided point (its alpha needs the
// deviation). Bit for bit what fillConfidence computes for them.
std::vector<BoundQuantiles> boundQuantilesAhead(DevType type, const std::vector<NoiseId>& lag1,
                                                const std::vector<int64_t>& m,
                                                const std::vector<uint64_t>& n,
                                                double confidence);

// As fillConfidence with a given alpha per point (e.g. Stable32's own); the N
// comes from point.n as above, or from r.samples + 1 - r.gaps when n == 0.
// alpha_identified is set true (the caller vouches for it). Points beyond the
// vector's size keep their current alpha.
void fillConfidenceWithAlpha(DevResult& r, const std::vector<int>& alpha_per_point,
                             double confidence = 0.683);

namespace detail {
// The lag-1 autocorrelation of z[0 .. n) over its finite values, as the
// general path of the noise identification computes it (gaps, a third
// difference), and the gap-free kernels' pair: that of z and that of its
// first differences (false where a value is not finite or n < 3). The same
// additions in the same order, so the same bits (exposed for tests).
double lag1Autocorrelation(const double* z, int64_t n);
bool lag1AutocorrelationPair(const double* z, int64_t n, double* r1_z, double* r1_dz);
}  // namespace detail

}  // namespace rimu::allan
