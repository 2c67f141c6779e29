// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Inertial-sensor noise parameters from an Allan deviation of rate data
// (IEEE Std 952-1997 annex C, IEEE Std 647; allan-variance.md section 5):
//
//   sigma^2(tau) = 3 Q^2 / tau^2 + N^2 / tau + (2 ln2 / pi) B^2 + K^2 tau / 3 + R^2 tau^2 / 2
//
//   Q  quantization          slope -1    sigma(sqrt 3 s) = Q
//   N  angle/velocity RW     slope -1/2  sigma(1 s)      = N
//   B  bias instability      slope 0     sigma_flat      = sqrt(2 ln2 / pi) B = 0.664 B
//   K  rate random walk      slope +1/2  sigma(3 s)      = K
//   R  rate ramp             slope +1    sigma(sqrt 2 s) = R
//
// Two estimates of each term:
//  * the slope read-out: the line of the term's slope that touches the curve
//    from below (sigma_line(tau) = C tau^p, C = min over the curve of
//    sigma / tau^p), with the tau where it touches (the GUI's markers). A line
//    that touches only at the end of the curve while the curve there is not
//    near the term's slope is "not determined" (the region is not reached).
//    Read-outs are biased where other terms add to the curve (N read at 1 s
//    includes a few per cent of flicker), so they are kept for display only.
//  * the fit: weighted non-negative least squares of the five-term model on
//    sigma^2, exact over all 31 active sets (the NNLS optimum is the best
//    feasible unconstrained solution over the subsets). Weights from the
//    chi-squared variance of each point, var(sigma^2) = 2 sigma^4 / edf, with
//    sigma^2 taken from the model itself (iteratively reweighted: weights from
//    the data would favour the points that came out low). Uncertainties from
//    the covariance of the fit, inflated by sqrt(chi2/dof) when the curve
//    scatters more than its intervals say. The points of an overlapping curve
//    are correlated, so the covariance is optimistic by up to ~1.5x; the
//    intervals of each point are the honest per-tau statement.
//    The fitted values are the reported parameters.
//  A fitted term is "not determined" (never a number) when the fit sets it to
//  zero, when it carries less than `dominance` of the variance at every
//  measured tau (K from a 2-hour log: the +1/2 region is not reached), when
//  no point where it carries that share has its one-sided 95 % chi-squared
//  lower bound (from the point's edf) above the fit without the term (the
//  data do not require it: a last point that came out high cannot create a
//  K), or when its fit uncertainty exceeds its value.
//
// Real curves (issue 18). Three guards keep the fit on the part of the curve
// the model describes, and say when it does not:
//  * The output filter. IEEE 952's terms only ever make the log-log slope of
//    the Allan deviation rise with tau (the slope of a sum of power laws is
//    non-decreasing), so a curve that starts shallower than -1/2 and gets
//    STEEPER with tau is shaped by something outside the model: the sensor's
//    digital low-pass filter, which correlates the white noise over a few
//    samples (LSM6DSM datasheet DocID028165 section 5.4; the ADIS16405 curve
//    of issue 18). That short-tau region is found from the data (slopes over
//    a factor of 2 in tau; the run of steepening slopes from the first point
//    until the slope reaches -0.40) and left out of the fit and of the
//    read-outs; above it the white noise is fitted as band-limited white
//    noise (white noise through a first-order low-pass of time constant T,
//    whose Allan variance is the Gauss-Markov formula
//    N^2/tau [1 - T/(2 tau) (3 - 4 e^(-tau/T) + e^(-2 tau/T))]; any low-pass
//    of unit DC gain has the same N^2/tau - c N^2/tau^2 tail), T chosen from a
//    grid by the best fit. Q is then "not determined" (its -1 region lies
//    inside the filter's). The region and T are reported.
//  * Weights. A point's edf is capped at `max_edf` (a real curve is never
//    the model to better than ~1.6 % in sigma; edf 1e5..1e6 at short tau would
//    otherwise decide the fit alone), and a decade with more than
//    `points_per_decade` points shares that many points' weight.
//  * Goodness of fit. The model is compared with every fitted point's
//    interval at the curve's confidence level (68.3 %), widened to at least
//    the interval of edf = max_edf. A tau range where the model leaves that
//    band at two or more consecutive points on the same side, one of them
//    also outside its 95 % interval Bonferroni-corrected for the number of
//    points (1 - 0.05/n), is a misfit: it is listed, the first
//    line of the result (`warning`) says so, and every term that carries at
//    least `dominance` of the model there is marked inconsistent and taken
//    from its slope read-out (with the read-out point's interval) or, without
//    a read-out, "not determined" with the reason. The fit never keeps a
//    tight interval around a value the data contradict.
//
// Everything is SI inside; display units are in the one table below.

#include <array>
#include <string>

#include "allan/Types.h"
#include "common/Result.h"

namespace rimu::allan {

enum class SensorKind { Gyro, Accel };
enum class Term { Q = 0, N = 1, B = 2, K = 3, R = 4 };
inline constexpr int kTerms = 5;
inline constexpr std::array<Term, kTerms> kAllTerms{Term::Q, Term::N, Term::B, Term::K, Term::R};
const char* termName(Term t);  // "Q", "N", "B", "K", "R"

// sqrt(2 ln 2 / pi): the flicker floor of the Allan deviation is this times B
// (IEEE Std 952-1997 annex C, allan-variance.md 5.1).
inline constexpr double kFlickerFloor = 0.6642824702679601;

// --- Units: the one place (allan-variance.md 5.2) -----------------------------
struct TermUnit {
  const char* si;         // SI unit of the coefficient
  const char* display;    // the unit RIMU shows and exports
  double display_per_si;  // display value = SI value * display_per_si
};
namespace units {
inline constexpr double kDegPerRad = 57.295779513082320876798;  // 180 / pi
inline constexpr double kStandardGravity = 9.80665;  // m/s^2 (3rd CGPM 1901): 1 g, 1000 mg
inline constexpr double kSqrtSecondsPerHour = 60.0;  // sqrt(3600)
inline constexpr double kSecondsPerHour = 3600.0;
}  // namespace units
// Gyro (rate in rad/s): Q arcsec; N deg/sqrt(h) = 60 * deg/s/sqrt(Hz); B deg/h;
// K deg/h/sqrt(h) = 216000 * deg/s/sqrt(s); R deg/h^2.
inline constexpr std::array<TermUnit, kTerms> kGyroUnits{{
    {"rad", "arcsec", units::kDegPerRad * 3600.0},
    {"rad/s/sqrt(Hz)", "deg/sqrt(h)", units::kDegPerRad* units::kSqrtSecondsPerHour},
    {"rad/s", "deg/h", units::kDegPerRad* units::kSecondsPerHour},
    {"rad/s/sqrt(s)", "deg/h/sqrt(h)",
     units::kDegPerRad* units::kSecondsPerHour* units::kSqrtSecondsPerHour},
    {"rad/s^2", "deg/h^2", units::kDegPerRad* units::kSecondsPerHour* units::kSecondsPerHour},
}};
// Accelerometer (rate in m/s^2): Q m/s; N m/s/sqrt(h) = 60 * m/s^2/sqrt(Hz);
// B mg; K m/s^2/sqrt(h) = 60 * m/s^2/sqrt(s); R m/s^2/h.
inline constexpr std::array<TermUnit, kTerms> kAccelUnits{{
    {"m/s", "m/s", 1.0},
    {"m/s^2/sqrt(Hz)", "m/s/sqrt(h)", units::kSqrtSecondsPerHour},
    {"m/s^2", "mg", 1000.0 / units::kStandardGravity},
    {"m/s^2/sqrt(s)", "m/s^2/sqrt(h)", units::kSqrtSecondsPerHour},
    {"m/s^3", "m/s^2/h", units::kSecondsPerHour},
}};
// Kalibr's imu.yaml wants the SI values: *_noise_density = N [rad/s/sqrt(Hz),
// m/s^2/sqrt(Hz)], *_random_walk = K [rad/s^2/sqrt(Hz), m/s^3/sqrt(Hz)]
// (the same numbers as rad/s/sqrt(s), m/s^2/sqrt(s)).
const TermUnit& termUnit(SensorKind kind, Term t);
inline double toDisplay(SensorKind kind, Term t, double si) {
  return si * termUnit(kind, t).display_per_si;
}
inline double fromDisplay(SensorKind kind, Term t, double display) {
  return display / termUnit(kind, t).display_per_si;
}

// --- Results ------------------------------------------------------------------
enum class ParamSource { Fit, Readout };
const char* paramSourceName(ParamSource s);  // "fit", "readout"

struct FittedParam {
  bool determined = false;
  double value = 0;       // SI
  double lo = 0, hi = 0;  // SI, bounds at the curve's confidence level
  double sigma = 0;       // SI, one-sigma uncertainty from the fit covariance
  std::string reason;     // why not determined (empty when determined)
  // Where a determined value comes from: the fit, or (when the fitted model
  // leaves the data's band where this term matters) the slope read-out.
  ParamSource source = ParamSource::Fit;
  // The fit of this term was rejected by the goodness-of-fit check; `note`
  // says where and by how much (value then from the read-out, or none).
  bool inconsistent = false;
  std::string note;
};

struct SlopeReadout {
  bool determined = false;
  double value = 0;  // SI
  double tau_s = 0;  // where the slope line touches the curve
  double slope = 0;  // the line's slope in log-log (-1, -1/2, 0, 1/2, 1)
  std::string reason;
};

// A tau range where the fitted model leaves the data's confidence band.
struct Misfit {
  double tau_lo_s = 0, tau_hi_s = 0;
  double ratio = 1;  // model / data deviation at the worst point of the range
  double tau_worst_s = 0;
  std::string terms;  // the terms that carry the model there, e.g. "N, B"
};

struct NoiseParams {
  SensorKind kind = SensorKind::Gyro;
  std::array<FittedParam, kTerms> fit;
  std::array<SlopeReadout, kTerms> readout;
  int fit_points = 0;       // curve points used
  double chi2_per_dof = 0;  // of the final fit (0 when dof = 0)
  double fit_tau_min_s = 0, fit_tau_max_s = 0;  // the tau range fitted
  // The short-tau region shaped by the output filter (0: none found): points
  // below filter_tau_s are excluded; the white noise is band-limited with
  // time constant filter_time_constant_s (0: plain white noise fitted).
  double filter_tau_s = 0;
  double filter_time_constant_s = 0;
  double filter_slope = 0;  // the curve's slope at its first points
  std::string filter_note;  // one line for the user ("" when none)
  std::vector<Misfit> misfits;
  // "" when the model holds over the fitted range; else the first thing to
  // show: where the model leaves the band and which terms are affected.
  std::string warning;
  bool consistent() const { return misfits.empty(); }
  // The fitted model as fitted (every term the fit used, SI coefficients,
  // N band-limited with filter_time_constant_s): what the check compared
  // with the data, for plots.
  std::array<double, kTerms> model_coeff{};
  double modelDeviation(double tau_s) const;
  const FittedParam& operator[](Term t) const { return fit[static_cast<int>(t)]; }
  const SlopeReadout& line(Term t) const { return readout[static_cast<int>(t)]; }
  // For consumers that need a term (weights, exports): the SI value, or an
  // Error "K not determined: <reason>".
  Result<double> require(Term t) const;
};

struct NoiseFitParams {
  // A term must carry at least this share of the Allan variance at some
  // measured tau to be reported.
  double dominance = 0.25;
  // A slope line touching only at an end of the curve counts if the curve's
  // slope there is within this of the line's.
  double slope_tolerance = 0.25;
  // Issue 18 guards (see the top of this file). Turning all three off gives
  // the pre-issue-18 fit (kept for the regression test that shows its failure).
  bool detect_filter = true;
  double max_edf = 2000;
  int points_per_decade = 10;
  bool check_fit = true;
};

// `curve` must be an Allan deviation (OADEV or ADEV) of rate data in SI units
// (rad/s or m/s^2) with at least 3 points. The fit uses each point's edf,
// capped at (and, where missing, set to) the white FM edf of NIST SP 1065
// table 5, the largest of the FM noise types: a point whose noise was
// identified as white or flicker PM from a few clusters would otherwise get
// an edf hundreds of times too large and pull the fit (seen on simulated
// data: alpha = +1 at tau = N/8 with edf 305 instead of ~20). Errors: wrong deviation type, too few
// points, non-finite values.
Result<NoiseParams> estimateNoiseParams(const DevResult& curve, SensorKind kind,
                                        const NoiseFitParams& opt = {});

// The five-term model: Allan variance at tau for SI coefficients {Q,N,B,K,R}.
double modelAllanVariance(const std::array<double, kTerms>& coeff, double tau_s);

}  // namespace rimu::allan
