// SPDX-License-Identifier: GPL-3.0-or-later
#include "attitude/ReferencePairing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "attitude/AttitudeCompare.h"
#include "attitude/Eskf.h"

namespace rimu::attitude {

namespace {
constexpr double kDeg = std::numbers::pi / 180;

// a + f (b - a), heading across the wrap.
HprDeg lerp(const HprDeg& a, const HprDeg& b, double f) {
  HprDeg v;
  v[0] = wrap180(a[0] + f * wrap180(b[0] - a[0]));
  for (size_t k = 1; k < 3; ++k) v[k] = a[k] + f * (b[k] - a[k]);
  return v;
}
}  // namespace

ReferencePairing::ReferencePairing(bool keep_estimates, Limits limits)
    : keep_(keep_estimates), lim_(limits) {}

void ReferencePairing::addReference(double t_s, const HprDeg& ref_deg) {
  const Ref r{t_s, t_s + lag_s_, ref_deg};
  if (!history_.empty() && r.key_s <= history_.back().t_s) {
    if (r.key_s >= history_.front().t_s) compare(r);
    return;  // older than the history: not compared
  }
  if (pending_.size() >= lim_.max_pending) pending_.pop_front();
  pending_.push_back(r);
}

void ReferencePairing::compare(const Ref& r) {
  auto hi = std::lower_bound(history_.begin(), history_.end(), r.key_s,
                             [](const Est& e, double t) { return e.t_s < t; });
  if (hi == history_.end()) return;
  HprDeg est = hi->hpr;
  if (hi != history_.begin() && hi->t_s > r.key_s) {
    const Est& lo = *(hi - 1);
    est = lerp(lo.hpr, hi->hpr, (r.key_s - lo.t_s) / (hi->t_s - lo.t_s));
  }
  if (keep_) {
    if (pairs_.size() >= lim_.max_pairs) pairs_.pop_front();
    pairs_.push_back({r.t_s, est, r.hpr});
  } else {
    if (diffs_.size() >= lim_.max_pairs) diffs_.pop_front();
    diffs_.push_back({float(wrap180(est[0] - r.hpr[0])), float(est[1] - r.hpr[1]),
                      float(est[2] - r.hpr[2])});
  }
}

void ReferencePairing::addEstimate(const AttitudeEstimate& e) {
  last_ = e;
  if (!e.valid) {
    history_.clear();  // not compared while the filter (re)initialises
    return;
  }
  const Eigen::Vector3d v = headingPitchRoll(e.q_nb) / kDeg;
  if (!history_.empty() && e.t_s <= history_.back().t_s) history_.clear();  // time went back
  history_.push_back({e.t_s, {v[0], v[1], v[2]}});
  while (history_.front().t_s < e.t_s - lim_.history_s) history_.pop_front();
  while (!pending_.empty() && pending_.front().key_s <= e.t_s) {
    const Ref r = pending_.front();
    pending_.pop_front();
    if (r.key_s >= history_.front().t_s) compare(r);
  }
}

void ReferencePairing::setLag(double lag_s) {
  const double d = lag_s - lag_s_;
  lag_s_ = lag_s;
  if (!keep_ || pairs_.size() < 2 || d == 0) return;
  std::vector<double> t;
  std::vector<HprDeg> e;
  t.reserve(pairs_.size());
  e.reserve(pairs_.size());
  for (const PairedAttitude& p : pairs_) t.push_back(p.t_s), e.push_back(p.est_deg);
  size_t j = 0;
  for (size_t i = 0; i < pairs_.size(); ++i) {
    const double x = t[i] + d;
    while (j + 1 < t.size() && t[j + 1] < x) ++j;
    if (x <= t.front())
      pairs_[i].est_deg = e.front();
    else if (j + 1 >= t.size())
      pairs_[i].est_deg = e.back();
    else
      pairs_[i].est_deg = lerp(e[j], e[j + 1], t[j + 1] > t[j] ? (x - t[j]) / (t[j + 1] - t[j]) : 0.0);
  }
}

std::array<std::vector<double>, 3> ReferencePairing::differences() const {
  std::array<std::vector<double>, 3> d;
  for (auto& v : d) v.reserve(compared());
  if (keep_) {
    for (const PairedAttitude& p : pairs_) {
      d[0].push_back(wrap180(p.est_deg[0] - p.ref_deg[0]));
      d[1].push_back(p.est_deg[1] - p.ref_deg[1]);
      d[2].push_back(p.est_deg[2] - p.ref_deg[2]);
    }
  } else {
    for (const auto& x : diffs_)
      for (size_t k = 0; k < 3; ++k) d[k].push_back(double(x[k]));
  }
  return d;
}

std::vector<double> angleRateDeg(const std::vector<double>& t, const std::vector<double>& heading,
                                 const std::vector<double>& pitch, const std::vector<double>& roll) {
  constexpr size_t w = 2;
  const std::vector<double> hu = unwrapDeg(heading);
  std::vector<double> out(t.size(), std::nan(""));
  for (size_t i = w; i + w < t.size(); ++i) {
    const double dt = t[i + w] - t[i - w];
    if (!(dt > 0)) continue;
    const double a = (hu[i + w] - hu[i - w]) / dt, b = (pitch[i + w] - pitch[i - w]) / dt,
                 c = (roll[i + w] - roll[i - w]) / dt;
    out[i] = std::sqrt(a * a + b * b + c * c);
  }
  return out;
}

Result<DelaySearch> searchReferenceDelay(const std::deque<PairedAttitude>& pairs,
                                         const DelaySearchParams& p) {
  if (pairs.empty()) return Error{"no estimate - reference pairs yet"};
  const double t1 = pairs.back().t_s;
  std::vector<double> t, est[3], ref[3];
  for (auto it = std::lower_bound(pairs.begin(), pairs.end(), t1 - p.span_s,
                                  [](const PairedAttitude& q, double x) { return q.t_s < x; });
       it != pairs.end(); ++it) {
    t.push_back(it->t_s);
    for (size_t k = 0; k < 3; ++k) est[k].push_back(it->est_deg[k]), ref[k].push_back(it->ref_deg[k]);
  }
  const std::vector<double> re = angleRateDeg(t, est[0], est[1], est[2]);
  const std::vector<double> rr = angleRateDeg(t, ref[0], ref[1], ref[2]);
  // Motion seen by the estimate (smooth: the reference's noise does not count).
  double ss = 0;
  size_t n = 0;
  for (double v : re)
    if (std::isfinite(v)) ss += v * v, ++n;
  const double rms = n > 0 ? std::sqrt(ss / double(n)) : 0;
  const double span = t.back() - t.front();
  if (rms < p.min_rate_dps) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "needs motion: the estimate turned at %.2f deg/s RMS over the last %.0f s "
                  "(at least %.0f deg/s)",
                  rms, span, p.min_rate_dps);
    return Error{buf};
  }
  // B = the reference, already compared at t + lag: the offset that makes it
  // match the estimate moves the lag by as much.
  auto o = estimateTimeOffset(t, re, t, rr, p.max_delay_s);
  if (!o) return o.error();
  return DelaySearch{*o, span};
}

std::vector<double> centredHistogram(const std::vector<double>& v, double half, int bins) {
  std::vector<double> h(size_t(std::max(bins, 0)), 0.0);
  if (bins <= 0 || !(half > 0)) return h;
  size_t n = 0;
  const double w = 2 * half / bins;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    ++n;
    const double i = std::floor((x + half) / w);
    if (i >= 0 && i < bins) h[size_t(i)] += 1;
  }
  if (n > 0)
    for (double& x : h) x *= 100.0 / double(n);
  return h;
}

}  // namespace rimu::attitude
