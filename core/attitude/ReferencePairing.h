// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Live pairing of an attitude estimate with a reference (the AHRS) that
// arrives on its own clock and with its own latency, for the station's
// attitude view (app/station/AttitudeRunner) and anything else that compares
// a running filter with a reference sample by sample.
//
// Every reference sample at time t is compared with the estimate at t + lag,
// interpolated linearly between the two estimates around that instant
// (heading across the +-180 deg wrap): a reference newer than the newest
// estimate waits (bounded) until the estimate passes it; one older than the
// newest estimate is interpolated from the recent history (the AHRS's
// packets arrive after the cube's frames of the same instant) instead of
// being lost. The lag comes from searchReferenceDelay(): the cross-
// correlation of the angle rates of both, which static data cannot give.
//
// Angles are heading, pitch and roll in degrees (the tables print degrees);
// a difference is estimate - reference, heading wrapped to (-180, 180].
#include <array>
#include <cstddef>
#include <deque>
#include <vector>

#include "attitude/AttitudeFeeder.h"
#include "common/Result.h"

namespace rimu::attitude {

using HprDeg = std::array<double, 3>;  // heading, pitch, roll [deg]

struct PairedAttitude {
  double t_s = 0;  // the reference's time stamp
  HprDeg est_deg{}, ref_deg{};
};

class ReferencePairing {
 public:
  struct Limits {
    size_t max_pairs = size_t(1) << 18;  // kept pairs (at the AHRS's 50 Hz about 87 min)
    size_t max_pending = 4096;           // references waiting for a newer estimate
    double history_s = 5.0;              // estimates kept for older references
  };
  // keep_estimates: keep every pair (estimate and reference, for plots,
  // trends and the delay search); otherwise only the differences, as float.
  explicit ReferencePairing(bool keep_estimates, Limits limits);
  explicit ReferencePairing(bool keep_estimates) : ReferencePairing(keep_estimates, Limits{}) {}

  void addReference(double t_s, const HprDeg& ref_deg);
  // An invalid estimate (the filter (re)initialising) clears the history:
  // nothing is compared until it is valid again; time going back too.
  void addEstimate(const AttitudeEstimate& e);

  // The reference at t is compared with the estimate at t + lag_s. A change
  // moves the kept estimates along their own series by the difference
  // (linear, held at the ends): what pairing with the new lag would have given.
  void setLag(double lag_s);
  double lag_s() const { return lag_s_; }

  bool keepsEstimates() const { return keep_; }
  const std::deque<PairedAttitude>& pairs() const { return pairs_; }  // keep_estimates only
  size_t compared() const { return keep_ ? pairs_.size() : diffs_.size(); }
  size_t pending() const { return pending_.size(); }
  // Estimate - reference per angle, in the order compared.
  std::array<std::vector<double>, 3> differences() const;
  const AttitudeEstimate& last() const { return last_; }

 private:
  struct Ref {
    double t_s, key_s;  // key: the estimate's instant it is compared with (t + lag)
    HprDeg hpr;
  };
  struct Est {
    double t_s;
    HprDeg hpr;
  };
  void compare(const Ref& r);
  bool keep_;
  Limits lim_;
  double lag_s_ = 0;
  AttitudeEstimate last_;
  std::deque<Ref> pending_;
  std::deque<Est> history_;
  std::deque<PairedAttitude> pairs_;
  std::deque<std::array<float, 3>> diffs_;
};

// Time alignment of the reference: the offset [s] to add to the current lag
// so that the reference's angle rates match the estimate's, by cross-
// correlation (estimateTimeOffset) over the newest span_s of pairs.
struct DelaySearchParams {
  double max_delay_s = 1.0;   // |lag| searched and kept within this
  double span_s = 120.0;      // the newest pairs used
  double min_rate_dps = 2.0;  // the estimate's angle rate (RMS) needed: static data carry no timing
};
struct DelaySearch {
  double offset_s = 0;  // add to the lag (then clamp to +-max_delay_s)
  double span_s = 0;    // the data seconds it used
};
// Errors: "needs motion: ..." (the estimate turned too slowly, with the
// rate and the span), or estimateTimeOffset's message.
Result<DelaySearch> searchReferenceDelay(const std::deque<PairedAttitude>& pairs,
                                         const DelaySearchParams& p);

// |d(heading, pitch, roll)/dt| [deg/s] by central differences over +-2
// samples (the AHRS's white noise, 0.05 deg at 50 Hz, would read as
// 1.8 deg/s over +-1), heading unwrapped; NaN at the ends.
std::vector<double> angleRateDeg(const std::vector<double>& t, const std::vector<double>& heading,
                                 const std::vector<double>& pitch, const std::vector<double>& roll);

// Share of the finite values per bin [%], `bins` bins centred on 0 over +-half.
std::vector<double> centredHistogram(const std::vector<double>& v, double half, int bins);

}  // namespace rimu::attitude
