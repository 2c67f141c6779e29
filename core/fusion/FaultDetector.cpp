// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/FaultDetector.h"

#include <algorithm>
#include <cmath>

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
  }
  return "none";
}

namespace {

// Regularised lower incomplete gamma P(a, x) by its power series (x < a + 1)
// and the upper one Q(a, x) by its continued fraction (Legendre's, evaluated
// with the modified Lentz method), the textbook pair (Abramowitz & Stegun
// 6.5.29 and 6.5.31). Both are accurate to a few ulp times the iteration
// count for the degrees of freedom used here.
double lowerSeries(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < 10000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

double upperFraction(double a, double x) {
  constexpr double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

double gammaQ(double a, double x) {
  if (x <= 0) return 1;
  if (x < a + 1) return 1 - lowerSeries(a, x);
  return upperFraction(a, x);
}

}  // namespace

double chiSquaredSurvival(double x, double dof) { return gammaQ(dof / 2, x / 2); }

double chiSquaredUpperQuantile(double p, double dof) {
  if (!(p > 0 && p < 1) || !(dof > 0)) return kNaN;
  double lo = 0, hi = dof + 10 * std::sqrt(2 * dof) + 10;
  while (chiSquaredSurvival(hi, dof) > p) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chiSquaredSurvival(mid, dof) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

FaultDetector::FaultDetector(const std::array<std::vector<std::array<double, 3>>, kSensors>& w,
                             double rate_hz, const FdiConfig& cfg)
    : rate_hz_(rate_hz > 0 ? rate_hz : 125), cfg_(cfg) {
  n_ = int(std::min<size_t>(w[0].size(), kMaxBoards));
  M_ = std::max(1, int(std::lround(cfg_.window_s * rate_hz_)));
  learnN_ = uint64_t(std::max(2L, std::lround(cfg_.learn_s * rate_hz_)));
  gBias_ = 1.0 / std::max(1.0, cfg_.bias_tau_s * rate_hz_);
  gVar_ = 1.0 / std::max(1.0, cfg_.var_tau_s * rate_hz_);
  biasSwitch_ = uint64_t(std::ceil(1.0 / gBias_));
  ax_.resize(size_t(kSensors) * size_t(n_) * 3);
  ring_.assign(ax_.size() * size_t(M_), 0.0);
  thr_.assign(size_t(M_) + 1, 0.0);
  const double pfa = std::clamp(cfg_.false_alarm, 1e-300, 0.5);
  for (int m = 1; m <= M_; ++m) thr_[size_t(m)] = chiSquaredUpperQuantile(pfa, m);
  for (int s = 0; s < kSensors; ++s)
    for (int b = 0; b < n_; ++b)
      for (int k = 0; k < 3; ++k)
        st(Sensor(s), b, k).w =
            b < int(w[size_t(s)].size()) ? w[size_t(s)][size_t(b)][size_t(k)] : 0;
  events_.reserve(64);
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

void FaultDetector::push(AxisState& a, double* r, double z2) {
  if (a.m == M_) a.sum -= r[a.head];
  r[a.head] = z2;
  a.sum += z2;
  a.m = std::min(a.m + 1, M_);
  if (++a.head == M_) {
    a.head = 0;
    // Re-sum once per window: no drift from a huge z^2 leaving the window.
    double s = 0;
    for (int i = 0; i < a.m; ++i) s += r[i];
    a.sum = s;
  }
}

void FaultDetector::process(Sensor s, double t_s, const std::array<Vec3, kMaxBoards>& y,
                            const std::array<std::array<FaultReason, 3>, kMaxBoards>& hard,
                            Vec3& fused, std::array<uint32_t, 3>& used, uint32_t fresh) {
  const size_t si = size_t(s);
  const double kap = cfg_.kappa[si];
  const double floorV = cfg_.var_floor[si];
  std::array<std::array<bool, kMaxBoards>, 3> avail;  // [k][b], b < n_ written below

  // Hard faults and availability; the consensus (also for the motion term).
  Vec3 c0 = kNaN3;
  std::array<double, 3> S0{}, W0{};
  std::array<int, 3> n0{};
  for (int k = 0; k < 3; ++k) {
    double S = 0, W = 0;
    int nAct = 0;
    for (int b = 0; b < n_; ++b) {
      AxisState& a = st(s, b, k);
      const double v = y[size_t(b)][size_t(k)];
      const bool finite = std::isfinite(v);
      FaultReason h = hard[size_t(b)][size_t(k)];
      if (finite && h == FaultReason::None) a.seen = true;
      if (!finite && h == FaultReason::None) h = a.seen ? FaultReason::Dropout : FaultReason::None;
      if (h != FaultReason::None && a.seen) {
        if (!a.isolated) {
          a.isolated = true;
          a.reason = h;
          record(t_s, b, s, k, true, h);
        }
        a.good = false;
        if (h == FaultReason::Dropout) {
          a.relearn = true;
          a.n = 0;
        }
      }
      avail[size_t(k)][size_t(b)] = finite && h == FaultReason::None;
      if (avail[size_t(k)][size_t(b)] && !a.isolated && a.w > 0) {
        S += a.w * (v - a.bias);
        W += a.w;
        ++nAct;
      }
    }
    S0[size_t(k)] = S;
    W0[size_t(k)] = W;
    n0[size_t(k)] = nAct;
    if (W > 0) c0[size_t(k)] = S / W;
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
    const auto& av = avail[size_t(k)];
    double S = S0[size_t(k)], W = W0[size_t(k)];
    int nAct = n0[size_t(k)];
    // z^2 of every active, testing board against the leave-one-out
    // consensus: r = x - c_-b = (x - c) W / (W - w).
    std::array<double, kMaxBoards> z2, r2;  // written before read (same conditions)
    auto residuals = [&] {
      const double c = S / W;
      for (int b = 0; b < n_; ++b) {
        const AxisState& a = st(s, b, k);
        if (!av[size_t(b)] || a.isolated || a.w <= 0 || W - a.w <= 0) continue;
        const double f = W / (W - a.w);
        const double r = (y[size_t(b)][size_t(k)] - a.bias - c) * f;
        r2[size_t(b)] = r * r;
        z2[size_t(b)] = r * r / (a.var + tol2);
      }
    };
    auto consensus = [&] {
      S = 0;
      W = 0;
      nAct = 0;
      for (int b = 0; b < n_; ++b) {
        const AxisState& a = st(s, b, k);
        if (!av[size_t(b)] || a.isolated || a.w <= 0) continue;
        S += a.w * (y[size_t(b)][size_t(k)] - a.bias);
        W += a.w;
        ++nAct;
      }
    };
    if (nAct >= 2) residuals();
    // Isolation: the generalised likelihood test, one board at a time.
    while (cfg_.enabled && nAct >= 3) {
      int best = -1;
      double bestRatio = 1;
      bool spike = false;
      for (int b = 0; b < n_; ++b) {
        const AxisState& a = st(s, b, k);
        if (!av[size_t(b)] || a.isolated || a.w <= 0 || a.n < learnN_) continue;
        const double* rg = ring(s, b, k);
        const double D = a.sum + z2[size_t(b)] - (a.m == M_ ? rg[a.head] : 0.0);
        const int mm = a.m < M_ ? a.m + 1 : M_;
        const double T = thr_[size_t(mm)];
        if (D > bestRatio * T) {
          bestRatio = D / T;
          best = b;
          spike = z2[size_t(b)] > T;
        }
      }
      if (best < 0) break;
      AxisState& a = st(s, best, k);
      a.isolated = true;
      a.good = false;
      a.reason = spike ? FaultReason::Spike : FaultReason::Inconsistent;
      record(t_s, best, s, k, true, a.reason);
      consensus();
      if (nAct >= 2) residuals();
    }

    const double c = W > 0 ? S / W : kNaN;
    fused[size_t(k)] = c;
    uint32_t mask = 0;
    for (int b = 0; b < n_; ++b) {
      AxisState& a = st(s, b, k);
      if (!av[size_t(b)]) continue;
      if (!(fresh & (1u << b))) {
        if (!a.isolated && a.w > 0) mask |= 1u << b;
        continue;
      }
      const double yb = y[size_t(b)][size_t(k)];
      const double x = yb - a.bias;
      double* rg = ring(s, b, k);
      if (!a.isolated && a.w > 0) {
        mask |= 1u << b;
        if (a.n >= learnN_) {
          if (W - a.w > 0) {
            const double rr = r2[size_t(b)];
            push(a, rg, z2[size_t(b)]);
            if (tol2 < a.var)
              a.var = std::max(floorV, a.var + gVar_ * (std::min(rr, 9 * a.var) - a.var));
          }
        } else {
          // Learning: Welford variance of d = y - c (the weighted mean of the
          // raw values while every bias sums to zero), turned into the
          // leave-one-out residual's variance at the end: x - c = (1 - w')(x - c_-b).
          const double d = yb - c;
          ++a.nvar;
          const double delta = d - a.var_mean;
          a.var_mean += delta / double(a.nvar);
          a.var_m2 += delta * (d - a.var_mean);
        }
        a.bias += gain(a.n) * (yb - a.bias - c);
        ++a.n;
        if (a.n == learnN_) {
          const double wr = W > 0 ? a.w / W : 0;
          const double one = std::max(1e-3, 1 - wr);
          a.var =
              std::max(floorV, a.nvar > 1 ? a.var_m2 / double(a.nvar - 1) / (one * one) : floorV);
        }
        continue;
      }
      if (!a.isolated || !std::isfinite(c)) continue;
      // An isolated board: learn its bias again after a dropout, then watch it.
      if (a.relearn) {
        a.bias += (yb - a.bias - c) / double(a.n + 1);
        if (++a.n >= learnN_) {
          a.relearn = false;
          a.m = 0;
          a.sum = 0;
          a.head = 0;
        }
        continue;
      }
      const double r = x - c;
      push(a, rg, r * r / (a.var + tol2));
      if (a.sum > thr_[size_t(a.m)]) {
        a.good = false;
        continue;
      }
      if (!a.good) {
        a.good = true;
        a.good_since = t_s;
      } else if (t_s - a.good_since >= cfg_.restore_s) {
        a.isolated = false;
        a.good = false;
        a.reason = FaultReason::None;
        record(t_s, b, s, k, false, FaultReason::Behaved);
      }
    }
    used[size_t(k)] = mask;
  }
}

}  // namespace rimu::fusion
