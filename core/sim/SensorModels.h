// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The simulated sensors: one cube board (LSM6DSM gyro + accelerometer,
// LSM303AGR magnetometer, temperature), the STIM300 reference and the AHRS
// reference. True inputs in SI, outputs exactly as the device sends them.
//
// Board model, per axis (sensor axes; R = Exp(misalignment) R_bs):
//   y = (1 + 1e-6 (scale_ppm + scale_ppm_per_degC (T - 25))) (N R^T v)
//       + bias + bias_per_degC (T - 25) + noise   [+ fault]
// with N = I for the gyro and N = T^-1 (acc.nonorth_mrad, Tedaldi et al. 2014,
// SimConfig.h) for the accelerometer; a board with latency_ms samples the
// inputs of t - latency (the Simulator passes them).
// where the noise has passed the LSM6DSM's digital filter chain at the output
// rate (sensors.filter_chain; the true motion is not filtered, so motion
// tests keep their timing: docs/simulator.md "Output filters"), and
//   raw = round(y / LSB), clamped to int16 (clip status bit when clamped)
// with v = w_b + C_bn w_ie (gyro) or f_b + dw x r + w x (w x r) (acc) and
// T(t) = ambient + offset - warmup_amplitude exp(-t / warmup_tau).
// Magnetometer (R_m = Exp(misalignment) R_bm): m = soft_iron R_m^T m_b +
// hard_iron + noise, sampled at mag_rate_hz (fresh bit; the last raw value is
// held in between). Temperature: raw = round((T + noise - 25) 256) at
// temp_rate_hz.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "protocol/rimu_protocol.h"
#include "sim/Faults.h"
#include "sim/Noise.h"
#include "sim/SimConfig.h"

namespace rimu::sim {

// True physical inputs at the cube centre, body axes, SI.
struct SensorInputs {
  Eigen::Vector3d w_meas_b = Eigen::Vector3d::Zero();  // w_b + C_bn * earth rate (what gyros see)
  Eigen::Vector3d w_b = Eigen::Vector3d::Zero();       // body rate (lever arm)
  Eigen::Vector3d dw_b = Eigen::Vector3d::Zero();      // body angular acceleration
  Eigen::Vector3d f_b = Eigen::Vector3d::Zero();       // specific force at the centre
  Eigen::Vector3d m_b_uT = Eigen::Vector3d::Zero();    // magnetic field, body axes
};

// Small rotation vector -> rotation matrix (Rodrigues).
Eigen::Matrix3d rotationFromVector(const Eigen::Vector3d& v);
Eigen::Matrix3d toEigen(const Mat3& m);

class BoardModel {
 public:
  BoardModel(const BoardConfig& b, const SensorConfig& s, const TemperatureModel& tm,
             uint32_t board_index, double rate_hz, uint64_t seed);
  void addFault(const FaultSpec& f);
  void setRate(double rate_hz);
  // One frame. warm = exp(-t / warmup_tau). Always draws the same random
  // numbers whatever the faults.
  void sample(double t_s, double warm, bool mag_due, bool temp_due, const SensorInputs& in,
              double frame_dt_s, rimu_board_raw& out);
  // The board temperature without noise at warm-up factor `warm` (truth),
  // without the chamber sweep (sweep_degC adds it).
  double temperature_degC(double warm) const;
  double sweep_degC(double t_s) const;

 private:
  struct ActiveFault {
    FaultSpec spec;
    double value_si = 0;
    bool fired = false;       // spike without duration: done
    bool captured = false;    // stuck: value captured
    int16_t held[3][3] = {};  // stuck: [sensor][axis]
  };
  bool active(ActiveFault& f, double t_s, double frame_dt_s) const;

  uint32_t index_;
  Eigen::Matrix3d Rg_T_, Rm_T_, soft_, acc_Tinv_, gyr_Tinv_;
  Eigen::Vector3d r_, hard_;
  double gyr_scale_[3], gyr_scale_tc_[3], gyr_bias_[3], gyr_bias_tc_[3];
  double acc_scale_[3], acc_scale_tc_[3], acc_bias_[3], acc_bias_tc_[3];
  double gyr_lsb_per_si_, acc_lsb_per_si_, mag_lsb_per_uT_;
  double temp_steady_, temp_amp_, sweep_amp_ = 0, sweep_period_s_ = 600;
  NoiseChannel gyr_noise_[3], acc_noise_[3], mag_noise_[3], temp_noise_;
  // The LSM6DSM's digital chain on the noise (SimConfig.h FilterChain).
  OutputFilter gyr_filt_[3], acc_lpf1_[3], acc_lpf2_[3];
  int16_t mag_raw_[3] = {0, 0, 0};
  int16_t temp_raw_ = 0;
  bool mag_clip_ = false;
  std::vector<ActiveFault> faults_;
};

// STIM300: gyro, accelerometer and inclinometer at the frame rate (it is
// triggered by the firmware once per frame), tactical-grade noise.
class Stim300Model {
 public:
  Stim300Model(const Stim300Config& c, double rate_hz, uint64_t seed);
  void setRate(double rate_hz);
  // Writes the datagram for one trigger; returns its length (0 on failure).
  size_t sample(const SensorInputs& in, uint8_t* out, size_t cap);

 private:
  Stim300Config c_;
  Eigen::Matrix3d R_T_;
  Eigen::Vector3d r_;
  NoiseChannel gyr_[3], acc_[3], incl_[3];
  OutputFilter gyr_filt_[3], acc_filt_[3], incl_filt_[3];  // the configured low-pass
  double counter_ = 0, counter_step_ = 16;
};

// AHRS reference: heading/pitch/roll and field (body axes) with a constant
// error and white noise.
class AhrsModel {
 public:
  AhrsModel(const AhrsConfig& c, uint64_t seed);
  struct Out {
    float hpr_deg[3];
    float mag_uT[3];
  };
  Out sample(const Eigen::Vector3d& true_hpr_deg, const Eigen::Vector3d& m_b_uT);

 private:
  AhrsConfig c_;
  NoiseChannel ang_[3], mag_[3];
};

}  // namespace rimu::sim
