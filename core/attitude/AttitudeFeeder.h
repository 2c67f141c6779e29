// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Decoder output -> one IMU's samples -> the ESKF -> one estimate per sample.
//
// Sources: "fused" (FusedSample from a Fuser placed in front), "imu" (a
// generic single-IMU CSV), "bN" (board N of a cube recording, rotated to the
// body frame with the mounting's R_bs / R_bm), "stim" (the STIM300: no
// magnetometer, so heading is gyro-only after init), or "auto" (the only IMU
// in the input; with several, error() lists them).
//
// Every sample passes through prepare() before the filter: the one place for
// input corrections (the magnetometer calibration now; the sensor
// calibration of core/calib, `--calibration`, is one more line there).

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "attitude/Eskf.h"
#include "attitude/MagCalibration.h"
#include "attitude/Smoother.h"
#include "fusion/Fuser.h"
#include "fusion/Mounting.h"
#include "fusion/WeightTable.h"
#include "protocol/Frames.h"

namespace rimu::attitude {

struct MotionSample {
  double t_s = 0;
  Eigen::Vector3d gyr_radps, acc_mps2, mag_uT;  // body axes, NaN = absent
};

struct AttitudeEstimate {
  double t_s = 0;
  Eigen::Quaterniond q_nb;  // body -> NED
  Eigen::Vector3d bias_radps;
  bool valid = false;  // false before initialisation
};

class AttitudeFeeder : public FrameSink {
 public:
  // Error for an unknown source name (lists the accepted forms).
  static Result<std::string> checkSource(const std::string& source);
  AttitudeFeeder(const EskfParams& p, std::string source, fusion::Mounting mounting);

  // Input corrections, applied in this order in prepare().
  void setMagCalibration(const MagCalibration& c) { magCal_ = c; }
  void setCorrection(std::function<void(MotionSample&)> f) { correction_ = std::move(f); }
  // Called with every prepared sample (e.g. to collect magnetometer data).
  void setSampleCallback(std::function<void(const MotionSample&)> f) { onSample_ = std::move(f); }
  // Called with every estimate; without one, no filter runs.
  void setEstimateCallback(std::function<void(const AttitudeEstimate&)> f) {
    onEstimate_ = std::move(f);
  }

  void onDeviceInfo(const DeviceInfo& info) override;
  void onSensorFrame(const SensorFrame& f) override;
  void onStimSample(const StimSample& s) override;
  void onImuSample(const ImuSample& s) override;
  void onFusedSample(const FusedSample& s) override;

  // Smoothing (rimu attitude --smooth): the estimates are held back and
  // replaced by the RTS smoother's (Smoother.h) before they reach the estimate
  // callback, in order. A run longer than window_s + overlap_s is smoothed in
  // blocks: when window_s + overlap_s are held, the backward pass runs over
  // them and the first window_s are emitted; the overlap_s after them only
  // start the next pass, so every emitted sample saw at least overlap_s of
  // the future. Memory: RtsSmoother::bytesPerSample() per held sample. Call
  // before the first sample.
  void setSmoothing(bool on, double window_s = 1800, double overlap_s = 600);
  bool smoothing() const { return smoother_ != nullptr; }
  // End of the input: with smoothing, runs the backward pass and emits every
  // estimate; without, nothing.
  void finish();

  // The one place input samples pass before the filter.
  void prepare(MotionSample& s) const;
  void process(MotionSample s);

  const std::string& error() const { return error_; }
  const std::string& source() const { return source_; }
  const Eskf& filter() const { return eskf_; }
  uint64_t samples() const { return samples_; }
  uint64_t timeErrors() const { return timeErrors_; }

 private:
  bool accept(const std::string& kind, int n_boards, bool stim);
  EskfParams p_;
  Eskf eskf_;
  std::unique_ptr<RtsSmoother> smoother_;
  double smoothWindow_s_ = 0, smoothOverlap_s_ = 0;
  void emitSmoothed(size_t n);
  std::string source_;
  fusion::Mounting m_;
  std::optional<MagCalibration> magCal_;
  std::function<void(MotionSample&)> correction_;
  std::function<void(const MotionSample&)> onSample_;
  std::function<void(const AttitudeEstimate&)> onEstimate_;
  std::string error_;
  bool haveT_ = false;
  double tPrev_ = 0;
  uint64_t samples_ = 0, timeErrors_ = 0;
  int board_ = -1;
};

// The filter's gyro process noise from Allan parameters (issue #6: ARW ->
// gyro noise, BI / RRW -> bias random walk; EskfParams::fromNoise). The
// filter has one value per term for all axes: the RMS over the three body
// axes. A term not determined on some axis stays 0 here and the filter keeps
// its default for it (applyGyroNoise).
struct GyroNoise {
  double arw_rad_rts = 0, bi_radps = 0, rrw_radps_rts = 0;  // 0 = not determined
  std::string from;                                         // where they came from
};
GyroNoise gyroNoiseOf(const std::array<fusion::AxisNoise, 3>& body_axes, std::string from);
// The predicted fused gyro noise of a weight table (fusion::predictFused).
GyroNoise gyroNoiseOfTable(const fusion::WeightTable& t, const std::string& from);
// From a per-board Allan result (rimu allan --json): board N for source "bN"
// (its sensor axes turned to body axes with the mounting), the fused
// prediction with `weights` for source "fused". Error for other sources or a
// board the result lacks.
Result<GyroNoise> gyroNoiseOfAllan(const fusion::NoiseSet& set, const std::string& source,
                                   const fusion::Mounting& m, const fusion::WeightTable* weights);
// Sets each determined term (the others keep p's values).
void applyGyroNoise(EskfParams& p, const GyroNoise& n);
// The gyro noise a weight table (read from `name`) gives `source`: the
// predicted fused noise for "fused", the board's own for "bN"; nullopt for a
// source the table does not hold.
std::optional<GyroNoise> gyroNoiseOfSource(const fusion::WeightTable& t, const std::string& source,
                                           const std::string& name);
// Applies n when it has an ARW and returns where the filter's gyro noise
// comes from, as rimu attitude prints it; `fallback` without n.
std::string applyGyroNoiseFrom(EskfParams& p, const std::optional<GyroNoise>& n,
                               const std::string& fallback);

// Decoder output -> an optional Fuser (whose output sink is the feeder, for
// source "fused") and the feeder itself (every other source).
class FeederInput : public FrameSink {
 public:
  FeederInput(fusion::Fuser* fuser, AttitudeFeeder* feeder) : fuser_(fuser), feeder_(feeder) {}
  void onDeviceInfo(const DeviceInfo& i) override {
    if (fuser_) fuser_->onDeviceInfo(i);
    feeder_->onDeviceInfo(i);
  }
  void onSensorFrame(const SensorFrame& f) override {
    if (fuser_) fuser_->onSensorFrame(f);
    feeder_->onSensorFrame(f);
  }
  void onStimSample(const StimSample& s) override { feeder_->onStimSample(s); }
  void onImuSample(const ImuSample& s) override { feeder_->onImuSample(s); }
  void onFusedSample(const FusedSample& s) override { feeder_->onFusedSample(s); }

 private:
  fusion::Fuser* fuser_;
  AttitudeFeeder* feeder_;
};

}  // namespace rimu::attitude
