// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/SensorModels.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "protocol/Stim300.h"

namespace rimu::sim {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG0 = 9.80665;  // standard gravity (CGPM 1901): mg <-> m/s^2
constexpr uint32_t kStimSource = 16, kAhrsSource = 17;
enum : uint32_t { kGyr = 0, kAcc = 1, kMag = 2, kTemp = 3, kIncl = 4, kAtt = 5 };

// Display units -> SI noise densities.
ChannelNoise gyrNoise(double arw_deg_sqrt_h, double bi_deg_h, double rrw_deg_h_sqrt_h) {
  // deg/sqrt(h) -> rad/s/sqrt(Hz): x deg / 60 s^0.5; deg/h -> rad/s: / 3600;
  // deg/h/sqrt(h) -> rad/s/sqrt(s): / 3600 / 60.
  return {arw_deg_sqrt_h * kDeg / 60.0, bi_deg_h * kDeg / 3600.0,
          rrw_deg_h_sqrt_h * kDeg / 3600.0 / 60.0};
}
ChannelNoise accNoise(double vrw_mps_sqrt_h, double bi_mg, double rrw_mps2_sqrt_h) {
  return {vrw_mps_sqrt_h / 60.0, bi_mg * 1e-3 * kG0, rrw_mps2_sqrt_h / 60.0};
}

inline int16_t quantise(double v_lsb, bool& clip) {
  if (v_lsb >= 32767.0) {
    clip = true;
    return 32767;
  }
  if (v_lsb <= -32768.0) {
    clip = true;
    return -32768;
  }
  return static_cast<int16_t>(std::lrint(v_lsb));
}

}  // namespace

Eigen::Matrix3d rotationFromVector(const Eigen::Vector3d& v) {
  const double a = v.norm();
  if (a < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, v / a).toRotationMatrix();
}

Eigen::Matrix3d toEigen(const Mat3& m) {
  Eigen::Matrix3d e;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e(i, j) = m[i][j];
  return e;
}

BoardModel::BoardModel(const BoardConfig& b, const SensorConfig& s, const TemperatureModel& tm,
                       uint32_t board_index, double rate_hz, uint64_t seed)
    : index_(board_index) {
  const Eigen::Matrix3d mis = rotationFromVector(
      Eigen::Vector3d(b.misalignment_mrad[0], b.misalignment_mrad[1], b.misalignment_mrad[2]) *
      1e-3);
  Rg_T_ = (mis * toEigen(b.rotation)).transpose();
  Rm_T_ = (mis * toEigen(b.mag_rotation)).transpose();
  soft_ = toEigen(b.mag.soft_iron);
  {
    // Tedaldi, Pretto & Menegatti, ICRA 2014, eq. 1: T maps the skewed sensor
    // axes to an orthogonal frame whose x is the sensor x and whose y lies in
    // the sensor x-y plane; the sensor senses T^-1 f.
    // The gyro triad has the same model (gyr.nonorth_mrad).
    auto tinv = [](const Vec3& a) {
      Eigen::Matrix3d T;
      T << 1, -a[0] * 1e-3, a[1] * 1e-3, 0, 1, -a[2] * 1e-3, 0, 0, 1;
      Eigen::Matrix3d Ti = Eigen::Matrix3d::Identity();  // unit upper triangular: back substitution
      Ti(0, 1) = -T(0, 1);
      Ti(1, 2) = -T(1, 2);
      Ti(0, 2) = T(0, 1) * T(1, 2) - T(0, 2);
      return Ti;
    };
    acc_Tinv_ = tinv(b.acc.nonorth_mrad);
    gyr_Tinv_ = tinv(b.gyr.nonorth_mrad);
  }
  r_ = Eigen::Vector3d(b.position_m[0], b.position_m[1], b.position_m[2]);
  hard_ = Eigen::Vector3d(b.mag.hard_iron_uT[0], b.mag.hard_iron_uT[1], b.mag.hard_iron_uT[2]);
  for (int k = 0; k < 3; ++k) {
    gyr_scale_[k] = 1.0 + 1e-6 * b.gyr.scale_ppm[k];
    gyr_scale_tc_[k] = 1e-6 * b.gyr.scale_ppm_per_degC[k];
    gyr_bias_[k] = b.gyr.bias[k] * kDeg;
    gyr_bias_tc_[k] = b.gyr.bias_per_degC[k] * kDeg;
    acc_scale_[k] = 1.0 + 1e-6 * b.acc.scale_ppm[k];
    acc_scale_tc_[k] = 1e-6 * b.acc.scale_ppm_per_degC[k];
    acc_bias_[k] = b.acc.bias[k] * 1e-3 * kG0;
    acc_bias_tc_[k] = b.acc.bias_per_degC[k] * 1e-3 * kG0;
    const auto ku = static_cast<uint32_t>(k);
    gyr_noise_[k] = NoiseChannel(gyrNoise(b.gyr.arw[k], b.gyr.bi[k], b.gyr.rrw[k]), rate_hz, seed,
                                 board_index, kGyr, ku);
    acc_noise_[k] = NoiseChannel(accNoise(b.acc.vrw[k], b.acc.bi[k], b.acc.rrw[k]), rate_hz, seed,
                                 board_index, kAcc, ku);
    const FilterChain fc = lsm6dsmFilterChain(s);
    gyr_filt_[k] = OutputFilter(fc.gyr_hz, rate_hz);
    acc_lpf1_[k] = OutputFilter(fc.acc_lpf1_hz, rate_hz);
    acc_lpf2_[k] = OutputFilter(fc.acc_lpf2_hz, rate_hz);
    // Sampled once per magnetometer sample: unit rate, sigma = RMS per sample.
    mag_noise_[k] = NoiseChannel({b.mag.noise_uT[k], 0, 0}, 1.0, seed, board_index, kMag, ku);
  }
  temp_noise_ = NoiseChannel({b.temp.noise_degC, 0, 0}, 1.0, seed, board_index, kTemp, 0);
  // LSB sizes: LSM6DSM mdps/LSB and mg/LSB (hardware.md 2.1), LSM303AGR 1.5
  // mgauss/LSB = 0.15 uT (hardware.md 2.2).
  gyr_lsb_per_si_ = 1.0 / (gyrMdpsPerLsb(s.gyr_fs_dps) * 1e-3 * kDeg);
  acc_lsb_per_si_ = 1.0 / (accMgPerLsb(s.acc_fs_g) * 1e-3 * kG0);
  mag_lsb_per_uT_ = 1.0 / (kMagMgaussPerLsb * 0.1);
  temp_steady_ = tm.ambient_degC + b.temp.offset_degC;
  temp_amp_ = tm.warmup_amplitude_degC;
  sweep_amp_ = tm.sweep_amplitude_degC;
  sweep_period_s_ = tm.sweep_period_s;
}

void BoardModel::setRate(double rate_hz) {
  for (int k = 0; k < 3; ++k) {
    gyr_noise_[k].setRate(rate_hz);
    acc_noise_[k].setRate(rate_hz);
    gyr_filt_[k].setRate(rate_hz);
    acc_lpf1_[k].setRate(rate_hz);
    acc_lpf2_[k].setRate(rate_hz);
  }
}

void BoardModel::addFault(const FaultSpec& f) {
  ActiveFault a;
  a.spec = f;
  a.value_si = faultValueSI(f);
  faults_.push_back(a);
}

double BoardModel::temperature_degC(double warm) const { return temp_steady_ - temp_amp_ * warm; }

double BoardModel::sweep_degC(double t_s) const {
  if (sweep_amp_ == 0) return 0;
  return sweep_amp_ * std::sin(2 * 3.14159265358979323846 * t_s / sweep_period_s_);
}

bool BoardModel::active(ActiveFault& f, double t_s, double frame_dt_s) const {
  // Frame k covers [t_k, t_k + dt): a fault starting at T acts from the first
  // frame with t_k + dt > T (tolerance for rounding of t_k).
  const double eps = 1e-9;
  if (t_s + frame_dt_s <= f.spec.t_s + eps) return false;
  if (f.spec.kind == FaultKind::Spike && !f.spec.has_duration) {
    if (f.fired) return false;
    f.fired = true;
    return true;
  }
  return t_s < f.spec.t_s + f.spec.duration_s - eps;
}

void BoardModel::sample(double t_s, double warm, bool mag_due, bool temp_due,
                        const SensorInputs& in, double frame_dt_s, rimu_board_raw& out) {
  const double T = temperature_degC(warm) + sweep_degC(t_s);
  const double dT = T - kTempOffsetDegC;

  // True inputs in sensor axes.
  const Eigen::Vector3d wg = gyr_Tinv_ * (Rg_T_ * in.w_meas_b);
  const Eigen::Vector3d f_i = in.f_b + in.dw_b.cross(r_) + in.w_b.cross(in.w_b.cross(r_));
  const Eigen::Vector3d fa = acc_Tinv_ * (Rg_T_ * f_i);

  double g[3], a[3];
  NoiseChannel::Sample gn[3], an[3];
  for (int k = 0; k < 3; ++k) {
    gn[k] = gyr_noise_[k].next();
    an[k] = acc_noise_[k].next();
    const double gnf = gyr_filt_[k].step(gn[k].total());
    const double anf = acc_lpf2_[k].step(acc_lpf1_[k].step(an[k].total()));
    g[k] = (gyr_scale_[k] + gyr_scale_tc_[k] * dT) * wg[k] + gyr_bias_[k] + gyr_bias_tc_[k] * dT +
           gnf;
    a[k] = (acc_scale_[k] + acc_scale_tc_[k] * dT) * fa[k] + acc_bias_[k] + acc_bias_tc_[k] * dT +
           anf;
  }
  double m[3] = {0, 0, 0};
  NoiseChannel::Sample mn[3];
  if (mag_due) {
    const Eigen::Vector3d ms = soft_ * (Rm_T_ * in.m_b_uT) + hard_;
    for (int k = 0; k < 3; ++k) {
      mn[k] = mag_noise_[k].next();
      m[k] = ms[k] + mn[k].total();
    }
  }
  double temp_meas = T;
  if (temp_due) temp_meas += temp_noise_.next().total();

  // Faults that change values (before quantisation).
  bool dropout = false;
  for (auto& f : faults_) {
    if (!active(f, t_s, frame_dt_s)) continue;
    const FaultSpec& s = f.spec;
    if (s.kind == FaultKind::Dropout) {
      dropout = true;
      continue;
    }
    if (s.kind == FaultKind::Stuck) continue;  // below, on raw values
    for (int sensor = 0; sensor < 3; ++sensor) {
      if (s.sensor >= 0 && s.sensor != sensor) continue;
      if (sensor == 2 && !mag_due) continue;
      for (int k = 0; k < 3; ++k) {
        if (s.axis >= 0 && s.axis != k) continue;
        double add = 0;
        if (s.kind == FaultKind::Noise) {
          const double w = sensor == 0 ? gn[k].white : sensor == 1 ? an[k].white : mn[k].white;
          add = (f.value_si - 1.0) * w;
        } else {
          add = f.value_si;  // bias step or spike
        }
        (sensor == 0 ? g : sensor == 1 ? a : m)[k] += add;
      }
    }
  }
  bool gclip = false, aclip = false, mclip = false;
  for (int k = 0; k < 3; ++k) {
    out.gyr[k] = quantise(g[k] * gyr_lsb_per_si_, gclip);
    out.acc[k] = quantise(a[k] * acc_lsb_per_si_, aclip);
  }
  if (mag_due) {
    for (int k = 0; k < 3; ++k) mag_raw_[k] = quantise(m[k] * mag_lsb_per_uT_, mclip);
    mag_clip_ = mclip;
  }
  if (temp_due) {
    bool tclip = false;
    temp_raw_ = quantise((temp_meas - kTempOffsetDegC) * kTempLsbPerDegC, tclip);
  }
  for (int k = 0; k < 3; ++k) out.mag[k] = mag_raw_[k];
  out.temp = temp_raw_;

  // Stuck axes repeat the raw value of their first faulty frame.
  for (auto& f : faults_) {
    if (f.spec.kind != FaultKind::Stuck || !active(f, t_s, frame_dt_s)) continue;
    for (int sensor = 0; sensor < 3; ++sensor) {
      if (f.spec.sensor >= 0 && f.spec.sensor != sensor) continue;
      int16_t* v = sensor == 0 ? out.gyr : sensor == 1 ? out.acc : out.mag;
      for (int k = 0; k < 3; ++k) {
        if (f.spec.axis >= 0 && f.spec.axis != k) continue;
        if (!f.captured) f.held[sensor][k] = v[k];
        v[k] = f.held[sensor][k];
      }
    }
    f.captured = true;
  }

  uint8_t st = RIMU_ST_GYR_FRESH | RIMU_ST_ACC_FRESH;
  if (mag_due) st |= RIMU_ST_MAG_FRESH;
  if (temp_due) st |= RIMU_ST_TEMP_FRESH;
  if (gclip) st |= RIMU_ST_GYR_CLIP;
  if (aclip) st |= RIMU_ST_ACC_CLIP;
  if (mag_clip_) st |= RIMU_ST_MAG_CLIP;
  if (dropout) {
    st = RIMU_ST_ERROR;
    for (int k = 0; k < 3; ++k) out.gyr[k] = out.acc[k] = out.mag[k] = 0;
    out.temp = 0;
  }
  out.status = st;
}

// ---------------------------------------------------------------------------

Stim300Model::Stim300Model(const Stim300Config& c, double rate_hz, uint64_t seed) : c_(c) {
  R_T_ = toEigen(c.rotation).transpose();
  r_ = Eigen::Vector3d(c.position_m[0], c.position_m[1], c.position_m[2]);
  for (uint32_t k = 0; k < 3; ++k) {
    gyr_[k] = NoiseChannel(gyrNoise(c.gyr_arw, c.gyr_bi, 0), rate_hz, seed, kStimSource, kGyr, k);
    acc_[k] = NoiseChannel(accNoise(c.acc_vrw, c.acc_bi, 0), rate_hz, seed, kStimSource, kAcc, k);
    incl_[k] =
        NoiseChannel(accNoise(c.incl_vrw, c.incl_bi, 0), rate_hz, seed, kStimSource, kIncl, k);
    // The configured low-pass runs on the 2 kHz internal samples; at the
    // trigger rate it bends the curve only when its corner lies below 0.45 x
    // that rate (OutputFilter), e.g. 16 Hz at 125 Hz.
    gyr_filt_[k] = OutputFilter(c.lpf_hz, rate_hz);
    acc_filt_[k] = OutputFilter(c.lpf_hz, rate_hz);
    incl_filt_[k] = OutputFilter(c.lpf_hz, rate_hz);
  }
  setRate(rate_hz);
}

void Stim300Model::setRate(double rate_hz) {
  for (int k = 0; k < 3; ++k) {
    gyr_[k].setRate(rate_hz);
    acc_[k].setRate(rate_hz);
    incl_[k].setRate(rate_hz);
    gyr_filt_[k].setRate(rate_hz);
    acc_filt_[k].setRate(rate_hz);
    incl_filt_[k].setRate(rate_hz);
  }
  // The sample counter counts the internal 2 kHz samples (TS1524; hardware.md 1.5).
  counter_step_ = 2000.0 / rate_hz;
}

size_t Stim300Model::sample(const SensorInputs& in, uint8_t* out, size_t cap) {
  stim300::DatagramValues v;
  const Eigen::Vector3d w = R_T_ * in.w_meas_b;
  const Eigen::Vector3d f = R_T_ * (in.f_b + in.dw_b.cross(r_) + in.w_b.cross(in.w_b.cross(r_)));
  for (int k = 0; k < 3; ++k) {
    v.gyr[static_cast<size_t>(k)] = w[k] + gyr_filt_[k].step(gyr_[k].next().total());
    v.acc[static_cast<size_t>(k)] = f[k] + acc_filt_[k].step(acc_[k].next().total());
    v.incl[static_cast<size_t>(k)] = f[k] + incl_filt_[k].step(incl_[k].next().total());
  }
  v.temp_degC.fill(c_.temp_degC);
  v.counter = static_cast<uint8_t>(static_cast<uint64_t>(counter_) & 0xFF);
  counter_ += counter_step_;
  if (counter_ >= 256.0 * 1024) counter_ -= 256.0 * 1024;  // keeps precision; mod 256 unchanged
  v.latency_us = static_cast<uint16_t>(c_.latency_us);
  stim300::Config sc;
  sc.acc_range_g = c_.acc_range_g;
  return stim300::encodeDatagram(static_cast<uint8_t>(c_.datagram_id), sc, v, out, cap);
}

// ---------------------------------------------------------------------------

AhrsModel::AhrsModel(const AhrsConfig& c, uint64_t seed) : c_(c) {
  for (uint32_t k = 0; k < 3; ++k) {
    ang_[k] = NoiseChannel({c.noise_deg[k], 0, 0}, 1.0, seed, kAhrsSource, kAtt, k);
    mag_[k] = NoiseChannel({c.mag_noise_uT, 0, 0}, 1.0, seed, kAhrsSource, kMag, k);
  }
}

AhrsModel::Out AhrsModel::sample(const Eigen::Vector3d& hpr, const Eigen::Vector3d& m_b) {
  Out o{};
  for (int k = 0; k < 3; ++k) {
    double a = hpr[k] + c_.error_deg[static_cast<size_t>(k)] + ang_[k].next().total();
    if (k == 0) {
      a = std::fmod(a, 360.0);
      if (a < 0) a += 360.0;
    }
    o.hpr_deg[k] = static_cast<float>(a);
    o.mag_uT[k] = static_cast<float>(m_b[k] + mag_[k].next().total());
  }
  return o;
}

}  // namespace rimu::sim
