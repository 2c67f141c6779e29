// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The slope lines of the IEEE 952 terms, for the characterization view's
// markers and the PDF report's lines (IEEE Std 952-1997
// annex C; core/allan/NoiseParams.h): a line of the term's log-log slope
// (Q -1, N -1/2, B 0, K +1/2, R +1) fitted to the Allan deviation points in a
// region of tau the user chooses (by dragging the marker), and the term read
// from the line where IEEE 952 reads it (Q at sqrt 3 s, N at 1 s, B = floor
// / sqrt(2 ln 2 / pi), K at 3 s, R at sqrt 2 s). The line's coefficient is
// the geometric mean of sigma / tau^p over the region's points; its interval
// the same mean of the points' confidence bounds. Pure functions, no Qt.
#include <string>

#include "allan/NoiseParams.h"
#include "allan/Types.h"

namespace rimu::allan {

struct SlopeRegion {
  Term term = Term::N;
  double tau_lo_s = 0, tau_hi_s = 0;
  double center_s() const;  // geometric centre
};

struct SlopeFitResult {
  bool ok = false;
  std::string why;      // when not ok
  double slope = 0;     // p
  double coeff = 0;     // C: sigma_line(tau) = C tau^p
  double value_si = 0;  // the term in SI units
  double lo_si = 0, hi_si = 0;
  int points = 0;  // curve points inside the region
};

double termSlope(Term t);
// The line of a term's value v: sigma_line(tau) = v * lineCoeffPerValue(t) *
// tau^termSlope(t) (Q sqrt 3, N 1, B kFlickerFloor, K 1/sqrt 3, R 1/sqrt 2).
double lineCoeffPerValue(Term t);
// Where IEEE 952 reads the term on its line (Q sqrt 3 s, N 1 s, K 3 s, R
// sqrt 2 s); 0 for B, read on the flat floor.
double readoutTau(Term t);
// The line's value at tau (C tau^p).
double lineAt(const SlopeFitResult& f, double tau_s);
SlopeFitResult fitSlope(const DevResult& curve, const SlopeRegion& region);
// A region one octave either side of `center_s`.
SlopeRegion regionAround(Term t, double center_s);
// Where a marker starts: at the Allan engine's read-out tau when it has one,
// else N at 1 s, Q at the first point, B at the curve's minimum, K and R at
// the last point (clamped into the curve).
SlopeRegion defaultRegion(const DevResult& curve, const NoiseParams* params,
                          Term t);

}  // namespace rimu::allan
