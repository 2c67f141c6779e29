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
// with T_a = [[1, -a_yz, a_zy], [0, 1, -a_zx], [0, 0, 1]] (Tedaldi, Pretto &
// Menegatti, ICRA 2014, eq. 1; nonorth_mrad = (a_yz, a_zy, a_zx)) — exactly
// the inverse of the simulator's error model (docs/sim-config.md).

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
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
  bool operator==(const GyrCal&) const = default;
};

// Polynomial bias model per axis: coefficients of (T - ref)^1 .. ^order.
struct ThermalCal {
  double ref_degC = 25;
  int order = 1;
  std::array<std::vector<double>, 3> acc_mg{}, gyr_dps{};  // [axis][power - 1]
  Vec3 acc_residual_mg{}, gyr_residual_dps{};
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
  std::optional<double> latency_ms;
  double latency_sigma_ms = 0;
  std::optional<ThermalCal> thermal;
  bool operator==(const BoardCal&) const = default;
};

struct Calibration {
  static constexpr int kVersion = 1;
  std::string reference;       // "stim", "b1", ... or "" (none)
  double latitude_deg = kNaN;  // of the gravity used by the accelerometer fit
  double gravity_mps2 = kNaN;
  std::string source;  // the recording(s) it came from
  std::vector<BoardCal> boards;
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
  Eigen::Vector3d acc_b = Eigen::Vector3d::Zero(), gyr_b = Eigen::Vector3d::Zero();  // SI
  bool thermal = false;
  ThermalCal th;
  double acc_Tcal = kNaN, gyr_Tcal = kNaN;
};

// Builds the correction of board `id` mounted with the nominal rotation R_nom
// (sensor -> body). Output values stay in the board's nominal sensor axes, so
// every consumer keeps its nominal mounting: y' = R_nom^T Exp(m) R_nom f_s.
BoardCorrection correctionFor(const BoardCal& c, const Eigen::Matrix3d& R_nom);
// Applies it to one board sample in place (NaN stays NaN; no allocation).
void apply(const BoardCorrection& c, BoardSample& s);

// A FrameSink filter: corrects every SensorFrame's boards (matched to the
// calibration by id, in DEVICE_INFO order b1..bN unless set) and forwards
// everything to `out`. This is the one line consumers add:
//   calib::Applier cal(calibration, mounting_rotations, &sink); decoder.feed(..., cal);
class Applier : public FrameSink {
 public:
  // R_nom[b]: nominal sensor -> body rotation of board b (frame order);
  // ids[b]: its id. A board without a calibration entry passes unchanged.
  Applier(const Calibration& c, const std::vector<std::string>& ids,
          const std::vector<Eigen::Matrix3d>& R_nom, FrameSink* out);
  // The same from a mounting (ids and R_bs of its boards).
  Applier(const Calibration& c, const fusion::Mounting& m, FrameSink* out);
  void onDeviceInfo(const DeviceInfo& i) override { out_->onDeviceInfo(i); }
  void onSensorFrame(const SensorFrame& f) override;
  void onStimSample(const StimSample& s) override { out_->onStimSample(s); }
  void onAhrsSample(const AhrsSample& s) override { out_->onAhrsSample(s); }
  void onImuSample(const ImuSample& s) override { out_->onImuSample(s); }
  void onAck(const Ack& a) override { out_->onAck(a); }
  void onEvent(const DeviceEvent& e) override { out_->onEvent(e); }
  void onFusedSample(const FusedSample& s) override { out_->onFusedSample(s); }
  int calibratedBoards() const;

 private:
  std::vector<BoardCorrection> corr_;
  FrameSink* out_;
  SensorFrame work_;
};

// Small rotation vector <-> rotation matrix.
Eigen::Matrix3d expRotation(const Eigen::Vector3d& v);
Eigen::Vector3d logRotation(const Eigen::Matrix3d& R);

}  // namespace rimu::calib
