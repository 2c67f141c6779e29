// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The redundant-IMU fusion: every SensorFrame (board sensor axes, SI) becomes
// one FusedSample (body frame) sent to FrameSink::onFusedSample, source
// `fused` (channels fused.gyr.x ... fused.mag.z).
//
// Per frame and board: gyro and accelerometer values are rotated to the body
// frame with R_bs, the magnetometer's with its own R_bm (Mounting.h); NaN
// entries only spoil the body axes they feed. The accelerometer of board i at
// r_i measures f_i = f_0 + dw x r_i + w x (w x r_i) (hardware.md 3.2); with
// lever_arm on (the default) both terms are subtracted for every board before
// the consistency test and the fusion, w being the fused gyro of the frame
// and dw its central difference (w(t+1) - w(t-1)) / (t(t+1) - t(t-1)) - the
// accelerometer and magnetometer of a frame are therefore fused when the next
// frame arrives, and the last one by finish() (with a backward difference).
// Chosen over weights constrained to sum w_i r_i = 0 because that constraint
// costs noise whenever opposite faces differ (it forces equal weights on each
// opposite pair), while the compensation keeps the inverse-variance weights;
// the residual lever-arm error is the derivative error times the weighted
// mean position sum w_i r_i (millimetres), measured in TestFuser.
// The fused value of each sensor and body axis is the table's weighted mean of
// the boards the FaultDetector keeps, with their relative biases removed
// (FaultDetector.h): while every board is in, exactly the weighted average.
// Board b of the frame (DEVICE_INFO order) is Mounting::boards[b]; its weights
// are the table's entry with the same id.
//
// No allocation per frame (events excepted).

#include <memory>
#include <vector>

#include "common/Result.h"
#include "fusion/FaultDetector.h"
#include "fusion/Mounting.h"
#include "fusion/WeightTable.h"
#include "protocol/Frames.h"

namespace rimu::fusion {

// A 3x3 matrix as plain numbers (row-major), for the per-frame loops.
struct M33 {
  double a[3][3];
  // Filled by Fuser: for a signed permutation, body axis k = sign[k] * y[axis[k]].
  bool perm = false;
  int axis[3] = {0, 1, 2};
  double sign[3] = {1, 1, 1};
};

struct FuserOptions {
  bool lever_arm = true;  // centripetal + tangential compensation of the accelerometers
  FdiParams fdi;
  // Nominal frame rate for the detector's windows and time constants; 0: the
  // stream's DEVICE_INFO, else the table's rate_hz, else the first two time
  // stamps.
  double rate_hz = 0;
};

class Fuser : public FrameSink {
 public:
  // Errors: a mounting board without weights in the table, a table board not
  // in the mounting, weights that are negative or not finite, or an axis whose
  // weights sum to zero.
  static Result<std::unique_ptr<Fuser>> create(const Mounting& m, const WeightTable& w,
                                               const FuserOptions& opt, FrameSink* out);

  void onDeviceInfo(const DeviceInfo& info) override;
  void onSensorFrame(const SensorFrame& f) override;
  // End of input: fuses and emits the frame still held.
  void finish();
  // The stream starts again (a reconnect): the frame still held is fused and
  // emitted, then the fault detector learns again from the next frame
  // (FaultDetector::restart) and the lever-arm derivative and stuck counters
  // start afresh. Called by onSensorFrame() itself when the device time or
  // the sequence counter goes back (a device restart) or jumps by more than
  // FdiParams::restart_gap_s, and by onDeviceInfo() when a DEVICE_INFO is
  // older than the last frame.
  void restart();
  uint64_t restarts() const { return restarts_; }

  uint64_t samples() const { return samples_; }
  // Events so far (the detector exists from the first frame on).
  const std::vector<FdiEvent>& events() const;
  const FaultDetector* detector() const { return det_.get(); }
  const Mounting& mounting() const { return m_; }
  // Weights in frame board order: [sensor][board][body axis].
  const std::array<std::vector<std::array<double, 3>>, kSensors>& weights() const { return w_; }
  double rate_hz() const { return rate_; }

  // Body-frame values of one board (no bias removal, no lever-arm correction):
  // v_b = R y, skipping zero entries of R (a NaN sensor axis only spoils the
  // body axes it feeds).
  static Vec3 toBody(const M33& R, const Vec3& y) {
    if (R.perm)
      return {R.sign[0] * y[size_t(R.axis[0])], R.sign[1] * y[size_t(R.axis[1])],
              R.sign[2] * y[size_t(R.axis[2])]};
    Vec3 v{0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a)
        if (R.a[k][a] != 0) v[size_t(k)] += R.a[k][a] * y[size_t(a)];
    return v;
  }

 private:
  Fuser(const Mounting& m, const FuserOptions& opt, FrameSink* out);
  struct Held {
    double t_s = 0;
    uint32_t seq = 0;
    int n = 0;
    std::array<Vec3, kMaxBoards> acc{}, mag{};
    std::array<uint8_t, kMaxBoards> status{};
    Vec3 gyr = kNaN3;
    std::array<uint32_t, 3> used{};
  };
  void build(double rate_hz);
  void process(const SensorFrame& f);
  void complete(const Vec3& dw);
  void hardFlags(Sensor s, int b, const Vec3& raw, uint8_t status, bool fresh,
                 std::array<FaultReason, 3>& out);

  Mounting m_;
  FuserOptions opt_;
  FrameSink* out_;
  std::array<std::vector<std::array<double, 3>>, kSensors> w_;
  int n_ = 0;
  double rate_ = 0, infoRate_ = 0, tableRate_ = 0;
  std::unique_ptr<FaultDetector> det_;
  // Per board: R_bs, R_bm as arrays, positions, body axes fed by each sensor axis.
  std::vector<std::array<M33, 2>> R_;
  std::vector<Vec3> r_;
  std::vector<std::array<std::array<uint8_t, 3>, 2>> bodyOf_;  // [acc/gyr, mag][sensor axis]
  std::vector<std::array<StuckCounter, kSensors>> stuck_;
  bool haveFirst_ = false;
  SensorFrame first_;
  Held prev_;
  bool havePrev_ = false, havePrev2_ = false;
  Vec3 gyrPrev2_ = kNaN3;
  double tPrev2_ = 0;
  std::array<Vec3, kMaxBoards> yb_{};
  std::array<std::array<FaultReason, 3>, kMaxBoards> hard_{};
  uint64_t samples_ = 0;
  uint64_t restarts_ = 0;
  bool haveLast_ = false;  // the newest frame processed (restart detection)
  double lastT_s_ = 0;
  uint32_t lastSeq_ = 0;
  std::vector<FdiEvent> noEvents_;
};

}  // namespace rimu::fusion
