// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The calibration of the cube's boards (issue #10, docs/calibration.md): per
// board the accelerometer's bias, scale factor and non-orthogonality, the
// gyro's bias and scale factor, the board's alignment (a small rotation from
// its nominal face mounting), its latency and a thermal bias model, each with
// its uncertainty; the JSON file (docs/calibration.schema.json) and the one
// function every consumer applies before fusion (Applier).
//
// Model of one board (sensor axes, SI; T the board temperature):
//   accelerometer  f_s = T_a diag(1 / (1 + s_a)) (y_a - b_a(T))
//   gyro           w_s = diag(1 / (1 + s_g)) (y_g - b_g(T))
//   b(T)           = b + p(T) - p(T_cal),  p(T) = sum_k c_k (T - T_ref)^k (thermal)
//   alignment      v_b = Exp(m) R_nom v_s   (m = alignment_mrad, body axes)
//   magnetometer   m' = R_bm^T Exp(m_m) R_bm m   (m_m = mag_alignment_mrad)
// with T_a = [[1, -a_yz, a_zy], [0, 1, -a_zx], [0, 0, 1]] (Tedaldi, Pretto &
// Menegatti, ICRA 2014, eq. 1; nonorth_mrad = (a_yz, a_zy, a_zx)) — exactly
// the inverse of the simulator's error model (docs/sim-config.md).

#include <Eigen/Core>
#include <array>
#include <deque>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "common/Result.h"
#include "fusion/Mounting.h"
#include "protocol/Frames.h"

namespace rimu::calib {

struct AccCal {
  Vec3 bias_mg{}, scale_ppm{}, nonorth_mrad{};
  Vec3 bias_sigma_mg{}, scale_sigma_ppm{}, nonorth_sigma_mrad{};
  double temp_degC = kNaN;  // mean board temperature of the poses (NaN: unknown)
  int poses = 0;
  double residual_mg = 0;  // RMS of |f| - g over the poses
  bool operator==(const AccCal&) const = default;
};

struct GyrCal {
  Vec3 bias_dps{}, scale_ppm{};
  Vec3 bias_sigma_dps{}, scale_sigma_ppm{};
  double temp_degC = kNaN;
  bool has_scale = false;   // scale fitted (else 0: bias only)
  double residual_dps = 0;  // RMS of the rate residual (scale fit) or of the pose biases
  // From known turntable rates (fitGyroRates, file version 2): the gyro
  // triad's non-orthogonality (the accelerometer's T convention) and its own
  // rotation from the nominal mounting (body axes); when present the gyro
  // uses it instead of the board's alignment_mrad.
  std::optional<Vec3> nonorth_mrad, alignment_mrad;
  Vec3 nonorth_sigma_mrad{}, alignment_sigma_mrad{};
  int plateaus = 0;  // known-rate plateaus used (0: not a turntable fit)
  bool operator==(const GyrCal&) const = default;
};

// Polynomial bias model per axis: coefficients of (T - ref)^1 .. ^order.
struct ThermalCal {
  double ref_degC = 25;
  int order = 1;
  std::array<std::vector<double>, 3> acc_mg{}, gyr_dps{};  // [axis][power - 1]
  Vec3 acc_residual_mg{}, gyr_residual_dps{};
  // 1-sigma of the linear coefficients (mg/degC, deg/s/degC), with the
  // residuals' lag-1 autocorrelation taken into account (docs/calibration.md).
  Vec3 acc_sigma_mg{}, gyr_sigma_dps{};
  double span_degC = 0;  // temperature range of the fit
  bool operator==(const ThermalCal&) const = default;
  // p(T) of one axis.
  static double eval(const std::vector<double>& c, double dT);
};

struct BoardCal {
  std::string id;
  std::optional<AccCal> acc;
  std::optional<GyrCal> gyr;
  std::optional<Vec3> alignment_mrad;
  double alignment_residual_mrad = 0;
  int alignment_vectors = 0;
  // The magnetometer's rotation from its nominal mounting R_bm (body axes,
  // fitMagAlign, version 2): R_m = Exp(m) R_bm. The Applier (with a mounting)
  // turns the field into the nominal magnetometer axes, m' = R_bm^T Exp(m) R_bm m;
  // hard and soft iron stay core/attitude's MagCalibration.
  std::optional<Vec3> mag_alignment_mrad;
  double mag_alignment_residual_mrad = 0;
  int mag_alignment_poses = 0;
  std::optional<double> latency_ms;
  double latency_sigma_ms = 0;
  std::optional<ThermalCal> thermal;
  bool operator==(const BoardCal&) const = default;
};

// The STIM300 reference's own timing against the device clock (fitLatency,
// file version 3; attitude::stimTiming over every datagram): its samples
// are latency_ms older than the device time stamps of their datagrams (the
// datagram latency field, TS1524), and its sample counter runs drift_ppm
// against the device clock with jitter_rms_ms of time-stamp jitter. Board
// latencies fitted against the STIM300 are relative to its samples: relative
// to the device clock a board's latency is latency_ms(board) + latency_ms.
struct ReferenceTiming {
  double latency_ms = 0, latency_std_ms = 0, latency_min_ms = 0, latency_max_ms = 0;
  double drift_ppm = 0, jitter_rms_ms = 0;
  int datagrams = 0, gaps = 0;
  bool operator==(const ReferenceTiming&) const = default;
};

struct Calibration {
  // 2: gyr.nonorth_mrad / gyr.alignment_mrad, thermal sigmas; 3: the
  // references object (references.stim300). Versions 1 and 2 are still read.
  static constexpr int kVersion = 3;
  std::string reference;       // "stim", "b1", ... or "" (none)
  double latitude_deg = kNaN;  // of the gravity used by the accelerometer fit
  double gravity_mps2 = kNaN;
  std::string source;  // the recording(s) it came from
  std::vector<BoardCal> boards;
  std::optional<ReferenceTiming> stim300;  // JSON references.stim300
  bool operator==(const Calibration&) const = default;

  // The entry for `id`, created (in board order) when missing.
  BoardCal& board(const std::string& id);
  const BoardCal* find(const std::string& id) const;
  // Copies every item `other` has into this one (the later kind wins).
  void merge(const Calibration& other);
};

// JSON (docs/calibration.schema.json); errors name the JSON path.
Result<Calibration> parseCalibration(const std::string& json_text);
std::string toJson(const Calibration& c);
// The C99 header for the firmware (rimu_calibration.h): one static table.
std::string toCHeader(const Calibration& c);

// The applied form of one board: plain numbers for the per-frame loop.
struct BoardCorrection {
  bool active = false;
  Eigen::Matrix3d acc_M = Eigen::Matrix3d::Identity();  // R_nom^T Exp(m) R_nom T_a diag(1/(1+s))
  Eigen::Matrix3d gyr_M = Eigen::Matrix3d::Identity();  // R_nom^T Exp(m) R_nom diag(1/(1+s))
  bool mag = false;                                      // mag_M applies (else field unchanged)
  Eigen::Matrix3d mag_M = Eigen::Matrix3d::Identity();  // R_bm^T Exp(m_mag) R_bm
  Eigen::Vector3d acc_b = Eigen::Vector3d::Zero(), gyr_b = Eigen::Vector3d::Zero();  // SI
  bool thermal = false;
  ThermalCal th;
  double acc_Tcal = kNaN, gyr_Tcal = kNaN;
  double latency_s = 0;  // applied by Applier (a time shift), not by apply()
};

// Builds the correction of board `id` mounted with the nominal rotation R_nom
// (sensor -> body). Output values stay in the board's nominal sensor axes, so
// every consumer keeps its nominal mounting: y' = R_nom^T Exp(m) R_nom f_s.
BoardCorrection correctionFor(const BoardCal& c, const Eigen::Matrix3d& R_nom);
// The same with the magnetometer's nominal rotation R_bm (magnetometer axes
// -> body), so that its mag_alignment_mrad is applied too.
BoardCorrection correctionFor(const BoardCal& c, const Eigen::Matrix3d& R_nom,
                              const Eigen::Matrix3d& R_bm);
// Applies it to one board sample in place (NaN stays NaN; no allocation).
void apply(const BoardCorrection& c, BoardSample& s);

// A FrameSink filter: corrects every SensorFrame's boards (matched to the
// calibration by id, in DEVICE_INFO order b1..bN unless set) and forwards
// everything to `out`. This is the one line consumers add:
//   calib::Applier cal(calibration, mounting_rotations, &sink); decoder.feed(..., cal);
//   ...; decoder.finish(cal); cal.finish();
//
// Latency: a board with latency_ms = L sampled at t - L what its frame stamps
// t. The Applier gives frame t the board's gyro and accelerometer values
// linearly interpolated at stamp t + L (between the two frames around it, at
// most 1.5 frame periods apart; at a gap or at the ends the sample stays as
// it was). For L > 0 that needs the frames up to t + L, so the whole stream
// (every frame type, order kept) is held back by delay_s(); finish() emits
// what is held. Without latencies nothing is held and finish() does nothing.
class Applier : public FrameSink {
 public:
  // R_nom[b]: nominal sensor -> body rotation of board b (frame order);
  // ids[b]: its id. A board without a calibration entry passes unchanged.
  // Without the magnetometers' R_bm this form leaves the field unchanged;
  // the mounting form applies mag_alignment_mrad.
  Applier(const Calibration& c, const std::vector<std::string>& ids,
          const std::vector<Eigen::Matrix3d>& R_nom, FrameSink* out);
  // The same from a mounting (ids and R_bs of its boards).
  Applier(const Calibration& c, const fusion::Mounting& m, FrameSink* out);
  // Without latency shifting (a live view that must not lag): the same but
  // latency_ms is ignored.
  struct NoLatency {};
  Applier(const Calibration& c, const fusion::Mounting& m, FrameSink* out, NoLatency);
  void onDeviceInfo(const DeviceInfo& i) override { pass(i); }
  void onSensorFrame(const SensorFrame& f) override;
  void onStimSample(const StimSample& s) override { pass(s); }
  void onAhrsSample(const AhrsSample& s) override { pass(s); }
  void onImuSample(const ImuSample& s) override { pass(s); }
  void onAck(const Ack& a) override { pass(a); }
  void onEvent(const DeviceEvent& e) override { pass(e); }
  void onFusedSample(const FusedSample& s) override { pass(s); }
  // Emits every frame still held for the latency shift (call after the
  // decoder's finish). Idempotent.
  void finish();
  int calibratedBoards() const;
  // How far the output lags the input for the latency shift (max positive
  // latency of the boards; 0 without latencies).
  double delay_s() const { return lead_s_; }

 private:
  using Other = std::variant<DeviceInfo, StimSample, AhrsSample, ImuSample, Ack, DeviceEvent,
                             FusedSample>;
  template <class T>
  void pass(const T& v) {
    if (!shift_ || held_ == 0) return emitOther(Other(v));
    others_.push_back({received_, Other(v)});
  }
  void emitOther(const Other& o);
  void emitFrame(size_t k);  // win_[k], shifted
  void release(bool all);
  void setupLatency();

  std::vector<BoardCorrection> corr_;
  FrameSink* out_;
  SensorFrame work_;
  // Latency shift.
  bool shift_ = false;
  double lead_s_ = 0, lag_s_ = 0;  // max positive / max negative latency
  std::deque<SensorFrame> win_;    // statically corrected frames, win_[0] = frame base_
  size_t base_ = 0, received_ = 0, emitted_ = 0, held_ = 0;
  std::deque<std::pair<size_t, Other>> others_;  // (frames received before it, frame)
  double dt_ = 0;                                // smallest positive frame step seen
};

// Small rotation vector <-> rotation matrix.
Eigen::Matrix3d expRotation(const Eigen::Vector3d& v);
Eigen::Vector3d logRotation(const Eigen::Matrix3d& R);

}  // namespace rimu::calib
