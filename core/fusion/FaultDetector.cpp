// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/FaultDetector.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "common/Chi2.h"

namespace rimu::fusion {

const char* faultReasonName(FaultReason r) {
  switch (r) {
    case FaultReason::None:
      return "none";
    case FaultReason::Inconsistent:
      return "inconsistent";
    case FaultReason::Spike:
      return "spike";
    case FaultReason::Stuck:
      return "stuck";
    case FaultReason::Clipping:
      return "clipping";
    case FaultReason::Dropout:
      return "dropout";
    case FaultReason::Behaved:
      return "behaved";
    case FaultReason::Restart:
      return "restart";
  }
  return "none";
}

FaultDetector::FaultDetector(const std::array<std::vector<std::array<double, 3>>, kSensors>& w,
                             double rate_hz, const FdiParams& cfg)
    : rate_hz_(rate_hz > 0 ? rate_hz : 125), cfg_(cfg) {
  n_ = int(std::min<size_t>(w[0].size(), kMaxBoards));
  M_ = std::max(1, int(std::lround(cfg_.window_s * rate_hz_)));
  learnN_ = uint64_t(std::max(2L, std::lround(cfg_.learn_s * rate_hz_)));
  gBias_ = 1.0 / std::max(1.0, cfg_.bias_tau_s * rate_hz_);
  gVar_ = 1.0 / std::max(1.0, cfg_.var_tau_s * rate_hz_);
  biasSwitch_ = uint64_t(std::ceil(1.0 / gBias_));
  cold_.resize(size_t(kSensors) * size_t(n_) * 3);
  ring_.assign(cold_.size() * size_t(M_), 0.0);
  thr_.assign(size_t(M_) + 1, 0.0);
  const double pfa = std::clamp(cfg_.false_alarm, 1e-300, 0.5);
  for (int m = 1; m <= M_; ++m) thr_[size_t(m)] = chi2UpperQuantile(pfa, m);
  for (int s = 0; s < kSensors; ++s)
    for (int k = 0; k < 3; ++k) {
      Lane& L = lane(Sensor(s), k);
      L.ring = ring_.data() + (size_t(s) * 3 + size_t(k)) * size_t(n_) * size_t(M_);
      for (int b = 0; b < n_; ++b) {
        const double wb = b < int(w[size_t(s)].size()) ? w[size_t(s)][size_t(b)][size_t(k)] : 0;
        L.w[size_t(b)] = wb;
        if (wb > 0) L.wpos |= 1u << b;
        L.var[size_t(b)] = std::max(cfg_.var_floor[size_t(s)], 1e-300);  // until learned
        resetWindow(L, b);
      }
    }
  events_.reserve(64);
}

void FaultDetector::restart(double t_s) {
  ++restarts_;
  for (int s = 0; s < kSensors; ++s)
    for (int k = 0; k < 3; ++k) {
      Lane& L = lane(Sensor(s), k);
      for (uint32_t m = L.isolated; m; m &= m - 1)
        record(t_s, std::countr_zero(m), Sensor(s), k, false, FaultReason::Restart);
      L.seen = L.isolated = L.learned = L.relearn = L.good = 0;
      L.fmask = ~0u;  // setActive() recomputes W and f at the next frame
      for (int b = 0; b < n_; ++b) {
        const size_t i = size_t(b);
        L.bias[i] = 0;
        L.n[i] = 0;
        L.var[i] = std::max(cfg_.var_floor[size_t(s)], 1e-300);
        resetWindow(L, b);
      }
    }
  std::fill(cold_.begin(), cold_.end(), Cold{});
  std::fill(ring_.begin(), ring_.end(), 0.0);
  cslow_ = {};
  nslow_ = {};
}

std::vector<FdiEvent> FaultDetector::takeEvents() {
  std::vector<FdiEvent> e;
  e.swap(events_);
  events_.reserve(64);
  return e;
}

void FaultDetector::record(double t_s, int b, Sensor s, int k, bool iso, FaultReason r) {
  events_.push_back(FdiEvent{t_s, b, s, k, iso, r});
}

// Re-sum once per window: no drift from a huge z^2 leaving the window.
void FaultDetector::resum(Lane& L, int b, const double* r) {
  double t = 0;
  for (int j = 0; j < L.m[size_t(b)]; ++j) t += r[j];
  L.sum[size_t(b)] = t;
}

void FaultDetector::resetWindow(Lane& L, int b) {
  const size_t i = size_t(b);
  L.m[i] = 0;
  L.sum[i] = 0;
  L.head[i] = 0;
  L.old[i] = 0;
  L.Tn[i] = thr_[1];
}

inline void FaultDetector::push(Lane& L, int b, double* r, double z2) {
  const size_t i = size_t(b);
  int& head = L.head[i];
  int& m = L.m[i];
  L.sum[i] += z2 - L.old[i];
  r[head] = z2;
  if (m < M_) ++m;
  if (++head == M_) {
    head = 0;
    resum(L, b, r);
  }
  L.old[i] = m == M_ ? r[head] : 0.0;
  L.Tn[i] = thr_[size_t(m < M_ ? m + 1 : M_)];
}

void FaultDetector::hardFault(Sensor s, int k, int b, double t_s, FaultReason h) {
  Lane& L = lane(s, k);
  const uint32_t bit = 1u << b;
  if (!(L.isolated & bit)) {
    L.isolated |= bit;
    cold(s, b, k).reason = h;
    record(t_s, b, s, k, true, h);
  }
  L.good &= ~bit;
  if (h == FaultReason::Dropout) {
    L.relearn |= bit;
    L.learned &= ~bit;
    L.n[size_t(b)] = 0;
  }
}

void FaultDetector::setActive(Lane& L, uint32_t act) {
  if (act == L.fmask) return;
  L.fmask = act;
  L.f.fill(0.0);
  double W = 0;
  int n = 0;
  for (uint32_t m = act; m; m &= m - 1, ++n) W += L.w[size_t(std::countr_zero(m))];
  L.W = W;
  L.nact = n;
  for (uint32_t m = act; m; m &= m - 1) {
    const size_t b = size_t(std::countr_zero(m));
    L.f[b] = W - L.w[b] > 0 ? W / (W - L.w[b]) : 0;
  }
}

// An isolated board: learn its bias again after a dropout, then watch it
// until it has behaved for restore_s.
void FaultDetector::watchIsolated(Sensor s, int k, int b, double t_s, double yb, double c,
                                  double tol2) {
  Lane& L = lane(s, k);
  const size_t i = size_t(b);
  const uint32_t bit = 1u << b;
  if (L.relearn & bit) {
    L.bias[i] += (yb - L.bias[i] - c) / double(L.n[i] + 1);
    if (++L.n[i] >= learnN_) {
      L.relearn &= ~bit;
      L.learned |= bit;
      resetWindow(L, b);
    }
    return;
  }
  const double r = yb - L.bias[i] - c;
  push(L, b, ring(L, b), r * r / (L.var[i] + tol2));
  if (L.sum[i] > thr_[size_t(L.m[i])]) {
    L.good &= ~bit;
    return;
  }
  Cold& cd = cold(s, b, k);
  if (!(L.good & bit)) {
    L.good |= bit;
    cd.good_since = t_s;
  } else if (t_s - cd.good_since >= cfg_.restore_s) {
    L.isolated &= ~bit;
    L.good &= ~bit;
    cd.reason = FaultReason::None;
    record(t_s, b, s, k, false, FaultReason::Behaved);
  }
}

void FaultDetector::process(Sensor s, double t_s, const std::array<Vec3, kMaxBoards>& y,
                            const std::array<std::array<FaultReason, 3>, kMaxBoards>& hard,
                            Vec3& fused, std::array<uint32_t, 3>& used, uint32_t fresh) {
  const size_t si = size_t(s);
  const double kap = cfg_.kappa[si];
  const double floorV = cfg_.var_floor[si];
  std::array<uint32_t, 3> avail{};

  // Hard faults and availability; the consensus (also for the motion term).
  Vec3 c0 = kNaN3;
  std::array<double, 3> S0{};
  // yk[k][b]: the available values of body axis k, 0 elsewhere (so that the
  // dense loops below, where f = 0 outside the active set, stay finite).
  std::array<std::array<double, kMaxBoards>, 3> yk;
  for (int k = 0; k < 3; ++k) {
    Lane& L = lane(s, k);
    uint32_t av = 0;
    for (int b = 0; b < n_; ++b) {
      const uint32_t bit = 1u << b;
      const double v = y[size_t(b)][size_t(k)];
      const bool finite = std::isfinite(v);
      yk[size_t(k)][size_t(b)] = finite ? v : 0.0;
      FaultReason h = hard[size_t(b)][size_t(k)];
      if (h == FaultReason::None) {
        if (finite) {
          L.seen |= bit;
          av |= bit;
          continue;
        }
        if (!(L.seen & bit)) continue;
        h = FaultReason::Dropout;
      }
      // A board of weight 0 (excluded from the table) is out of the fusion
      // anyway: no isolation events for it.
      if ((L.seen & bit) && (L.wpos & bit)) hardFault(s, k, b, t_s, h);
    }
    avail[size_t(k)] = av;
    const uint32_t act = av & ~L.isolated & L.wpos;
    setActive(L, act);
    double S = 0;
    for (uint32_t m = act; m; m &= m - 1) {
      const size_t b = size_t(std::countr_zero(m));
      S += L.w[b] * (y[b][size_t(k)] - L.bias[b]);
    }
    S0[size_t(k)] = S;
    if (L.W > 0) c0[size_t(k)] = S / L.W;
  }
  double tol2 = 0;
  Vec3& cs = cslow_[si];
  if (std::isfinite(c0[0]) && std::isfinite(c0[1]) && std::isfinite(c0[2])) {
    if (nslow_[si] == 0) cs = c0;
    double d2 = 0;
    for (int k = 0; k < 3; ++k)
      d2 += (c0[size_t(k)] - cs[size_t(k)]) * (c0[size_t(k)] - cs[size_t(k)]);
    tol2 = kap * kap * d2;
    const double g = gain(nslow_[si]);
    for (int k = 0; k < 3; ++k) cs[size_t(k)] += g * (c0[size_t(k)] - cs[size_t(k)]);
    ++nslow_[si];
  }

  for (int k = 0; k < 3; ++k) {
    Lane& L = lane(s, k);
    const uint32_t av = avail[size_t(k)];
    uint32_t act = L.fmask;
    double S = S0[size_t(k)];
    // z^2 of every active, testing board against the leave-one-out
    // consensus: r = x - c_-b = (x - c) W / (W - w). In the same pass, the
    // board with the largest D / T (the generalised likelihood test); it is
    // isolated, the consensus recomputed without it and the test repeated.
    const auto& Y = yk[size_t(k)];
    std::array<double, kMaxBoards> z2, r2;
    for (;;) {
      const int nAct = L.nact;
      if (nAct < 2) break;
      const double c = S / L.W;
      // Dense over the boards (f = 0 outside the active set): vectorisable.
      for (int b = 0; b < n_; ++b) {
        const size_t i = size_t(b);
        const double r = (Y[i] - L.bias[i] - c) * L.f[i];
        r2[i] = r * r;
        z2[i] = r2[i] / (L.var[i] + tol2);
      }
      if (!cfg_.enabled || nAct < 3) break;
      const uint32_t eligible = act & L.learned;
      uint32_t over = 0;  // boards with D > T
      for (int b = 0; b < n_; ++b) {
        const size_t i = size_t(b);
        over |= uint32_t(L.sum[i] + z2[i] - L.old[i] > L.Tn[i]) << b;
      }
      over &= eligible;
      if (!over) break;
      int best = -1;
      double bestRatio = 1;
      for (uint32_t m = over; m; m &= m - 1) {
        const size_t i = size_t(std::countr_zero(m));
        const double ratio = (L.sum[i] + z2[i] - L.old[i]) / L.Tn[i];
        if (ratio > bestRatio) {
          bestRatio = ratio;
          best = int(i);
        }
      }
      if (best < 0) break;
      const uint32_t bit = 1u << best;
      L.isolated |= bit;
      L.good &= ~bit;
      const FaultReason why =
          z2[size_t(best)] > L.Tn[size_t(best)] ? FaultReason::Spike : FaultReason::Inconsistent;
      cold(s, best, k).reason = why;
      record(t_s, best, s, k, true, why);
      act &= ~bit;
      setActive(L, act);
      S = 0;
      for (uint32_t m = act; m; m &= m - 1) {
        const size_t i = size_t(std::countr_zero(m));
        S += L.w[i] * (Y[i] - L.bias[i]);
      }
    }

    const double W = L.W;
    const double c = W > 0 ? S / W : kNaN;
    fused[size_t(k)] = c;
    // Held samples take part in the consensus but not in the learning.
    uint32_t mask = act & av & ~fresh;
    for (uint32_t m = av & fresh; m; m &= m - 1) {
      const int b = std::countr_zero(m);
      const size_t i = size_t(b);
      const uint32_t bit = 1u << b;
      const double yb = Y[i];
      if (!(act & bit)) {
        if ((L.isolated & bit) && std::isfinite(c)) watchIsolated(s, k, b, t_s, yb, c, tol2);
        continue;
      }
      mask |= bit;
      if (L.learned & bit) {
        if (L.f[i] != 0) {
          push(L, b, ring(L, b), z2[i]);
          double& v = L.var[i];
          if (tol2 < v) v = std::max(floorV, v + gVar_ * (std::min(r2[i], 9 * v) - v));
        }
      } else {
        // Learning: Welford variance of d = y - c (the weighted mean of the
        // raw values while every bias sums to zero), turned into the
        // leave-one-out residual's variance at the end: x - c = (1 - w')(x - c_-b).
        Cold& cd = cold(s, b, k);
        const double d = yb - c;
        ++cd.nvar;
        const double delta = d - cd.var_mean;
        cd.var_mean += delta / double(cd.nvar);
        cd.var_m2 += delta * (d - cd.var_mean);
      }
      L.bias[i] += gain(L.n[i]) * (yb - L.bias[i] - c);
      if (++L.n[i] == learnN_) {
        Cold& cd = cold(s, b, k);
        L.learned |= bit;
        const double wr = W > 0 ? L.w[i] / W : 0;
        const double one = std::max(1e-3, 1 - wr);
        L.var[i] =
            std::max(floorV, cd.nvar > 1 ? cd.var_m2 / double(cd.nvar - 1) / (one * one) : floorV);
      }
    }
    used[size_t(k)] = mask;
  }
}

}  // namespace rimu::fusion
