// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The slope-fit markers of the characterization view (IEEE Std 952-1997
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

namespace rimu::widgets {

struct SlopeRegion {
  allan::Term term = allan::Term::N;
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

double termSlope(allan::Term t);
// The line's value at tau (C tau^p).
double lineAt(const SlopeFitResult& f, double tau_s);
SlopeFitResult fitSlope(const allan::DevResult& curve, const SlopeRegion& region);
// A region one octave either side of `center_s`.
SlopeRegion regionAround(allan::Term t, double center_s);
// Where a marker starts: at the Allan engine's read-out tau when it has one,
// else N at 1 s, Q at the first point, B at the curve's minimum, K and R at
// the last point (clamped into the curve).
SlopeRegion defaultRegion(const allan::DevResult& curve, const allan::NoiseParams* params,
                          allan::Term t);

}  // namespace rimu::widgets
