// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Fault detection and isolation (FDI) of the redundant IMU, one sensor (gyr,
// acc, mag) and BODY axis at a time: each board against the weighted
// consensus of the others (hardware.md 4.2: for the cube H = 1, so the
// parity test is the weighted residual test; with one board per face and a
// signed-permutation mounting every body axis is an independent scalar
// problem).
//
// Per board b, sensor s, body axis k, every frame:
//   x_b   = y_b - beta_b            bias-corrected value; beta_b is the board's
//                                   bias RELATIVE to the consensus, tracked by
//                                   a slow filter (growing memory 1/n during
//                                   the first bias_tau_s, then exponential
//                                   with time constant bias_tau_s), so MEMS
//                                   turn-on biases of 0.5-3 deg/s never trip
//                                   the test: they are learned in the first
//                                   learn_s, before any test runs.
//   c_-b  = sum_{j != b} w_j x_j / sum_{j != b} w_j   leave-one-out consensus
//                                   of the active boards (table weights
//                                   renormalised over them).
//   r_b   = x_b - c_-b ; an isolated board is compared with the full consensus.
//   z_b^2 = r_b^2 / (v_b + (kappa_s |c - c_slow|)^2)
//         v_b: the residual's variance, learned in the first learn_s (its
//         mean square) and then followed slowly (time constant var_tau_s,
//         winsorised at 9 v_b, only while the motion term is below v_b).
//         The motion term covers what a per-axis bias cannot: scale-factor and
//         misalignment differences between boards (a few 1e-3 on MEMS) act on
//         the part of the consensus vector the bias filter has not absorbed,
//         c - c_slow (c_slow: the consensus vector through the same filter),
//         so kappa_s is the tolerated relative scale/misalignment error.
//   D_b   = sum of z_b^2 over the last window_s (M samples) ~ chi^2(M) for a
//         healthy board; fault when D_b > T(M) = the chi^2(M) quantile of
//         1 - false_alarm (hardware.md 4.2; with fewer than M samples in the
//         window, the quantile of that many).
// Isolation (generalised likelihood test, hardware.md 4.2): among the active
// boards the one with the largest D_b / T is isolated (reason "spike" if its
// current sample alone exceeds T, "inconsistent" otherwise), the consensus
// is recomputed without it and the test repeated: up to n - 2 boards, while
// at least 3 remain (with 2, a disagreement is detectable but not
// isolable). The isolated board leaves the same frame's fusion, so a spike
// never reaches the output.
// Hard faults, decided by the caller (Fuser) from the frame and isolated at
// once whatever the count: "dropout" (board error bit or a NaN value),
// "clipping" (the sensor's clip status bit), "stuck" (stuck_samples
// consecutive FRESH samples with exactly the same value).
// Restoration: an isolated board axis comes back once it has had no hard
// fault and D_b <= T for restore_s without interruption. Its relative bias is
// frozen while it is out (the consensus bias stays the same, so neither the
// isolation nor the restoration makes the output step), except after a
// dropout: a board that comes back from a dropout may have restarted with a
// new turn-on bias, so its bias is learned again (learn_s) before the
// restore timer starts.
// Every isolation and restoration is an FdiEvent.
// A restart of the stream (restart(): a device restart or a long gap, found
// by the Fuser) starts the learning again; the axes isolated then are
// restored with reason "restart".
//
// No allocation per frame: all state is sized at construction (an event
// that is recorded appends to a vector). The hot state is laid out per
// sensor axis over the boards (Lane), with the board flags as bitmasks.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fusion/WeightTable.h"
#include "protocol/Frames.h"

namespace rimu::fusion {

enum class FaultReason : uint8_t {
  None = 0,
  Inconsistent,
  Spike,
  Stuck,
  Clipping,
  Dropout,
  Behaved,
  Restart  // restored because the stream restarted (FaultDetector::restart)
};
// "none", "inconsistent", "spike", "stuck", "clipping", "dropout", "behaved",
// "restart"
const char* faultReasonName(FaultReason r);

struct FdiEvent {
  double t_s = 0;
  int board = 0;  // 0-based board index (DEVICE_INFO order)
  Sensor sensor = Sensor::Gyr;
  int axis = 0;                            // body axis 0..2
  bool isolated = true;                    // false: restored
  FaultReason reason = FaultReason::None;  // restored: Behaved or Restart
};

// Every parameter of the detector; the defaults need no tuning for the
// reference cube at 50-1000 Hz (docs/fusion.md).
struct FdiParams {
  bool enabled = true;        // false: no consistency test (hard faults still excluded)
  double false_alarm = 1e-9;  // per window test; T = chi^2(M) quantile of 1 - false_alarm
  double window_s = 0.25;     // chi^2 window (M = round(window_s * rate), >= 1)
  double learn_s = 1.0;       // initial bias / variance learning, no test (start at rest)
  double bias_tau_s = 10.0;   // relative bias filter time constant
  double var_tau_s = 60.0;    // residual variance follow-up time constant
  // Tolerated relative scale-factor / misalignment difference per sensor
  // (gyr, acc, mag): the LSM6DSM has a +-1 % sensitivity tolerance and the
  // cube a few mrad of misalignment (hardware.md 3.4); the magnetometer's
  // soft iron is larger.
  std::array<double, 3> kappa{0.01, 0.01, 0.05};
  int stuck_samples = 40;  // consecutive identical fresh samples
  double restore_s = 5.0;  // clean time before an isolated board axis returns
  // A gap in the device time longer than this restarts the detector (Fuser:
  // the link was lost and came back, the device may have been powered off):
  // what it learned describes the stream before the gap.
  double restart_gap_s = 1.0;
  // A floor for v_b (the residual variance), per sensor, in SI^2: keeps a
  // perfectly quiet (quantised to one value) sensor from dividing by zero.
  std::array<double, 3> var_floor{1e-12, 1e-10, 1e-6};
};

// Counts consecutive fresh samples with identical values, per sensor axis.
struct StuckCounter {
  Vec3 last = kNaN3;
  std::array<int, 3> count{};
  // Returns a bitmask of the sensor axes that are stuck (count >= limit).
  uint8_t update(const Vec3& v, bool fresh, int limit) {
    uint8_t m = 0;
    for (int a = 0; a < 3; ++a) {
      if (fresh) {
        if (v[a] == last[a]) {
          ++count[a];
        } else {
          count[a] = 1;
          last[a] = v[a];
        }
      }
      if (count[a] >= limit) m = uint8_t(m | (1u << a));
    }
    return m;
  }
};

class FaultDetector {
 public:
  // weights[sensor][board][body axis] (a WeightTable's, already in frame
  // board order), rate_hz the nominal frame rate (for window and time
  // constants).
  FaultDetector(const std::array<std::vector<std::array<double, 3>>, kSensors>& weights,
                double rate_hz, const FdiParams& cfg);

  // One sensor of one frame. y[b] body-axis values of board b (NaN: not
  // available); hard[b][k] a hard fault of board b, body axis k (None if
  // none). Writes the fused body-axis values (NaN if no board is left) and the
  // bitmask of the boards used per axis. `fresh` has bit b set when board b's
  // sample is new: a held sample (the magnetometer runs slower than the
  // frames) takes part in the consensus but adds nothing to the test windows
  // or the learning (a repeated residual would count twice). Events are
  // appended to events().
  void process(Sensor s, double t_s, const std::array<Vec3, kMaxBoards>& y,
               const std::array<std::array<FaultReason, 3>, kMaxBoards>& hard, Vec3& fused,
               std::array<uint32_t, 3>& used, uint32_t fresh = ~0u);

  // The stream restarted (a device restart: its sequence counter or clock
  // went back or it sent a new DEVICE_INFO after a gap; a gap longer than
  // restart_gap_s): the relative biases, residual variances and windows
  // learned before describe another power-on (new turn-on biases) and would
  // isolate healthy boards, so everything is learned again from the next
  // frame (learn_s without a test, as at the start). A board axis isolated
  // now is restored with reason Restart at t_s (an event), so that every
  // isolation keeps its restoration. The weights and the configuration stay.
  void restart(double t_s);
  uint64_t restarts() const { return restarts_; }

  int boards() const { return n_; }
  bool isolated(Sensor s, int board, int axis) const {
    return (lane(s, axis).isolated >> board) & 1u;
  }
  double relativeBias(Sensor s, int board, int axis) const {
    return lane(s, axis).bias[size_t(board)];
  }
  double residualVariance(Sensor s, int board, int axis) const {
    return lane(s, axis).var[size_t(board)];
  }
  const std::vector<FdiEvent>& events() const { return events_; }
  std::vector<FdiEvent> takeEvents();
  const FdiParams& config() const { return cfg_; }
  int window() const { return M_; }
  double threshold(int m) const { return thr_[size_t(m)]; }  // T for m samples, 1..M

 private:
  // The hot state of one sensor and body axis, structure-of-arrays over the
  // boards, with the per-board flags as bitmasks: one frame walks the set
  // bits of a mask instead of testing each board's flags (issue 5's
  // 1 M frames/s).
  struct Lane {
    std::array<double, kMaxBoards> w{};      // table weight
    std::array<double, kMaxBoards> bias{};   // relative bias
    std::array<double, kMaxBoards> var{};    // residual variance
    std::array<double, kMaxBoards> sum{};    // window sum of z^2
    std::array<uint64_t, kMaxBoards> n{};    // samples in the bias filter
    std::array<int32_t, kMaxBoards> m{};     // samples in the window
    std::array<int32_t, kMaxBoards> head{};  // ring position
    std::array<double, kMaxBoards> old{};    // the z^2 the next push drops (0 while filling)
    std::array<double, kMaxBoards> Tn{};     // T for the window after the next push
    uint32_t wpos = 0;                       // w > 0
    uint32_t seen = 0;                       // ever valid
    uint32_t isolated = 0;
    uint32_t learned = 0;  // n >= learnN_
    uint32_t relearn = 0;  // back from a dropout: learning its bias again
    uint32_t good = 0;     // isolated and clean since good_since
    // W and W / (W - w_b) for the active set `fmask` (the weights are
    // constant, so they change only when a board leaves or returns).
    uint32_t fmask = ~0u;
    int nact = 0;            // boards in fmask
    double* ring = nullptr;  // board b's z^2 ring: ring + b * M
    double W = 0;
    std::array<double, kMaxBoards> f{};
  };
  // The cold state of one board axis.
  struct Cold {
    uint64_t nvar = 0;
    double var_mean = 0, var_m2 = 0;  // Welford sums of the learning phase
    FaultReason reason = FaultReason::None;
    double good_since = 0;  // start of the current clean run (isolated boards)
  };
  Lane& lane(Sensor s, int k) { return lanes_[size_t(s) * 3 + size_t(k)]; }
  const Lane& lane(Sensor s, int k) const { return lanes_[size_t(s) * 3 + size_t(k)]; }
  size_t idx(Sensor s, int b, int k) const {
    return (size_t(s) * size_t(n_) + size_t(b)) * 3 + size_t(k);
  }
  Cold& cold(Sensor s, int b, int k) { return cold_[idx(s, b, k)]; }
  double* ring(const Lane& L, int b) const { return L.ring + size_t(b) * size_t(M_); }
  void record(double t_s, int b, Sensor s, int k, bool iso, FaultReason r);
  void push(Lane& L, int b, double* ring, double z2);
  void resum(Lane& L, int b, const double* ring);
  void resetWindow(Lane& L, int b);
  void hardFault(Sensor s, int k, int b, double t_s, FaultReason h);
  void setActive(Lane& L, uint32_t act);
  void watchIsolated(Sensor s, int k, int b, double t_s, double x, double c, double tol2);
  // Growing memory 1/(n+1), then the steady-state gain.
  double gain(uint64_t n) const { return n + 1 < biasSwitch_ ? 1.0 / double(n + 1) : gBias_; }

  int n_ = 0;
  int M_ = 1;
  double rate_hz_ = 0;
  FdiParams cfg_;
  uint64_t learnN_ = 0;          // samples of the learning phase
  double gBias_ = 0, gVar_ = 0;  // steady-state filter gains
  uint64_t biasSwitch_ = 1;      // 1 / gBias_
  std::array<Lane, size_t(kSensors) * 3> lanes_{};
  std::vector<Cold> cold_;
  std::vector<double> ring_;
  std::vector<double> thr_;  // thr_[m], m = 0..M
  std::array<Vec3, kSensors> cslow_{};
  std::array<uint64_t, kSensors> nslow_{};
  std::vector<FdiEvent> events_;
  uint64_t restarts_ = 0;
};

}  // namespace rimu::fusion
