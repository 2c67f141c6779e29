// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The simulator's configuration: the true properties of every simulated
// sensor (the ground truth that estimators are scored against), the sensor
// settings, the references, the Earth model and the device strings.
//
// Values are stored in the configuration's DISPLAY units, exactly as in the
// JSON (docs/sim-config.md lists every key, its unit and its default), so a
// configuration round-trips bit for bit; SensorModels converts to SI once.
//
// Parsing (parseConfig) MERGES onto the defaults: every key is optional and a
// missing key keeps its default, except `boards`, which, when present,
// replaces the whole default board list; inside each given board a missing key
// takes the value of the "typical board" (typicalBoard(face)): rotation and
// position from its face, mid-range noise, no deterministic errors. A full
// configuration as written by toJson() (`rimu simulate --print-config`)
// parses back to the identical configuration. Unknown keys, wrong types,
// wrong sizes, out-of-range values, non-orthonormal rotations, duplicate ids
// and board counts outside 1..16 are refused with the JSON path and the
// reason, e.g. "boards[2].gyr.arw: expected an array of 3 non-negative
// numbers, got 2 elements".

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/Result.h"
#include "protocol/Frames.h"

namespace rimu::sim {

using Mat3 = std::array<Vec3, 3>;  // rows

inline constexpr Mat3 kIdentity3{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

struct GyrTruth {
  Vec3 arw{};                 // deg/sqrt(h), white noise density BEFORE quantisation
  Vec3 bi{};                  // deg/h, bias instability (Allan floor = 0.664 bi)
  Vec3 rrw{};                 // deg/h/sqrt(h), rate random walk
  Vec3 bias{};                // deg/s, turn-on bias at 25 degC
  Vec3 scale_ppm{};           // scale-factor error at 25 degC
  Vec3 bias_per_degC{};       // deg/s per degC, bias temperature coefficient
  Vec3 scale_ppm_per_degC{};  // ppm per degC
  // Non-orthogonality of the gyro triad, the same convention as the
  // accelerometer's (AccTruth::nonorth_mrad): the gyro senses T^-1 w.
  Vec3 nonorth_mrad{};
  bool operator==(const GyrTruth&) const = default;
};

struct AccTruth {
  Vec3 vrw{};   // m/s/sqrt(h), white noise density BEFORE quantisation
  Vec3 bi{};    // mg, bias instability
  Vec3 rrw{};   // m/s^2/sqrt(h), rate random walk (acceleration random walk)
  Vec3 bias{};  // mg, turn-on bias at 25 degC
  Vec3 scale_ppm{};
  Vec3 bias_per_degC{};       // mg per degC
  Vec3 scale_ppm_per_degC{};  // ppm per degC
  // Non-orthogonality of the accelerometer triad (Tedaldi et al., ICRA 2014):
  // (alpha_yz, alpha_zy, alpha_zx) in mrad; the sensed vector is T^-1 f with
  // T = [[1, -a_yz, a_zy], [0, 1, -a_zx], [0, 0, 1]] (docs/sim-config.md).
  Vec3 nonorth_mrad{};
  bool operator==(const AccTruth&) const = default;
};

struct MagTruth {
  Vec3 hard_iron_uT{};
  Mat3 soft_iron = kIdentity3;  // m_meas = soft_iron * m_true + hard_iron + noise
  Vec3 noise_uT{};              // white noise, RMS per sample
  bool operator==(const MagTruth&) const = default;
};

struct TempTruth {
  double offset_degC = 0;  // steady-state self-heating above ambient
  double noise_degC = 0;   // RMS per sample
  bool operator==(const TempTruth&) const = default;
};

struct BoardConfig {
  std::string id;                  // "b1".. : letters, digits, '_' (used by fault specs)
  std::string face;                // "+X", "-X", "+Y", "-Y", "+Z", "-Z" or "none"
  std::string serial;              // <= 15 ASCII characters (DEVICE_INFO)
  Mat3 rotation = kIdentity3;      // R_bs: sensor -> body, columns = sensor axes in body
  Vec3 position_m{};               // sensor position from the cube centre, body axes
  Mat3 mag_rotation = kIdentity3;  // R_bm: magnetometer axes -> body (det -1 allowed)
  Vec3 misalignment_mrad{};        // small rotation vector (body axes): R_true = Exp(m) R
  double latency_ms = 0;           // the board samples its inputs this long before t_s
  GyrTruth gyr;
  AccTruth acc;
  MagTruth mag;
  TempTruth temp;
  bool operator==(const BoardConfig&) const = default;
};

// Sensor settings shared by all boards (LSM6DSM + LSM303AGR, hardware.md 2.1/2.2).
struct SensorConfig {
  int gyr_fs_dps = 250;      // 125/250/500/1000/2000 -> 4.375/8.75/17.5/35/70 mdps/LSB
  int acc_fs_g = 4;          // 2/4/8/16 -> 0.061/0.122/0.244/0.488 mg/LSB
  double mag_rate_hz = 100;  // LSM303AGR ODR 10/20/50/100 Hz
  double temp_rate_hz = 52;  // LSM6DSM temperature refresh (~52 Hz)
  int filter_code = 0;       // reported in DEVICE_INFO
  // The LSM6DSM's digital filter chain (datasheet DocID028165 Rev 7 section
  // 5.4, Figures 6, 8 and 9; docs/simulator.md "Output filters"). Off by
  // default for now: with it on, the fault detector's chi-squared window
  // (which assumes uncorrelated residuals) isolates healthy boards now and
  // then (twice in 20 min of a static cube): docs/fusion.md "Known limit".
  // The Allan tests of issue 18 switch it on.
  bool filters = false;
  double odr_hz = 104;   // LSM6DSM ODR: 12.5, 26, 52, 104, 208, 416, 833, 1666, 3332, 6664 Hz
  int acc_lpf2_div = 0;  // accelerometer composite LPF2 at ODR/div: 0 off, 9, 50, 100, 400
  bool operator==(const SensorConfig&) const = default;
};
// The chain's corners for the settings (0 = that stage is off):
// gyro: the fixed digital low-pass after the ADC at ~ODR/3 (4.3, 8.3, 16.7,
// 33, 67, 133, 222, 274, 292, 297 Hz for 12.5 .. 6664 Hz);
// accelerometer: the digital LPF1 at ODR/2 (LPF1_BW_SEL = 0), then LPF2 at
// ODR/acc_lpf2_div when enabled (CTRL8_XL LPF2_XL_EN, HPCF_XL).
struct FilterChain {
  double gyr_hz = 0, acc_lpf1_hz = 0, acc_lpf2_hz = 0;
};
FilterChain lsm6dsmFilterChain(const SensorConfig& s);
double gyrMdpsPerLsb(int gyr_fs_dps);            // 0 when the range is unknown
double accMgPerLsb(int acc_fs_g);                // 0 when the range is unknown
inline constexpr double kMagMgaussPerLsb = 1.5;  // LSM303AGR, hardware.md 2.2
inline constexpr double kMagFsGauss = 50;        // LSM303AGR
inline constexpr double kTempLsbPerDegC = 256;   // LSM6DSM OUT_TEMP, hardware.md 2.1
inline constexpr double kTempOffsetDegC = 25;    // raw 0 = 25 degC

struct TemperatureModel {
  double ambient_degC = 25;
  // Board temperature T(t) = ambient + offset - amplitude * exp(-t / tau):
  // the boards warm up after power-on and settle (paper Fig. 9: ~15 min to
  // settle at ~39 degC).
  double warmup_amplitude_degC = 8;
  double warmup_tau_s = 300;  // 3 tau = 15 min
  // A climate-chamber sweep on top: + sweep_amplitude * sin(2 pi t / period).
  // The boards follow the chamber without lag (docs/sim-config.md). Default
  // 0: no sweep. Used to fit thermal coefficients over several cycles, which
  // decorrelates the temperature from the slow bias drift (docs/calibration.md).
  double sweep_amplitude_degC = 0;
  double sweep_period_s = 600;
  bool operator==(const TemperatureModel&) const = default;
};

struct Stim300Config {
  bool enabled = true;
  // Paper Table 3 (STIM300 datasheet TS1524): gyro ARW 0.15 deg/sqrt(h),
  // BI 0.3 deg/h; acc VRW 0.07 m/s/sqrt(h), BI 0.04 mg.
  double gyr_arw = 0.15;  // deg/sqrt(h)
  double gyr_bi = 0.3;    // deg/h
  double acc_vrw = 0.07;  // m/s/sqrt(h)
  double acc_bi = 0.04;   // mg
  // Inclinometer (TS1524 1.7 typ.: VRW 0.08 m/s/sqrt(h), BI 0.06 mg).
  double incl_vrw = 0.08;
  double incl_bi = 0.06;
  Mat3 rotation = kIdentity3;   // STIM300 axes -> body
  Vec3 position_m{0, 0, 0.08};  // below the cube
  int datagram_id = 0xA7;       // rate + acc + incl + temperatures
  int acc_range_g = 10;         // 5, 10, 30, 80
  int latency_us = 250;         // paper: 2 kHz sampling triggered at 125 Hz, mean delay 250 us
  double temp_degC = 35;
  // Configured low-pass filter -3 dB frequency [Hz] (TS1524: 16, 33, 66,
  // 131 or 262 Hz; hardware.md 1.7 quotes the 262 Hz setting); 0 = off.
  int lpf_hz = 262;
  bool operator==(const Stim300Config&) const = default;
};

struct AhrsConfig {
  bool enabled = true;
  double rate_hz = 50;
  Vec3 error_deg{0.3, 0.1, -0.1};    // constant heading, pitch, roll error
  Vec3 noise_deg{0.05, 0.02, 0.02};  // white noise of heading, pitch, roll
  double mag_noise_uT = 0.05;
  // The AHRS reports the attitude of this long before the packet's time
  // stamp (its filter and link delay; a real unit's is tens of ms), so a
  // comparison must align time first (docs/attitude.md "Comparison").
  double latency_ms = 0;
  bool operator==(const AhrsConfig&) const = default;
};

struct EarthConfig {
  double latitude_deg = 40.85;  // Naples (the paper's lab)
  double height_m = 0;
  double field_uT = 46;
  double inclination_deg = 56;
  double declination_deg = 0;
  bool operator==(const EarthConfig&) const = default;
};

struct DeviceStrings {
  std::string firmware_version = "1.0.0";   // MAJOR.MINOR.PATCH, each 0..255
  std::string firmware_build = "rimu-sim";  // <= 15 ASCII characters
  std::string serial = "SIM-0001";          // <= 15 ASCII characters
  bool operator==(const DeviceStrings&) const = default;
};

struct SimConfig {
  DeviceStrings device;
  SensorConfig sensors;
  TemperatureModel temperature;
  std::vector<BoardConfig> boards;
  Stim300Config stim300;
  AhrsConfig ahrs;
  EarthConfig earth;
  bool operator==(const SimConfig&) const = default;
};

// Six boards on the faces +X, -X, +Y, -Y, +Z, -Z of the 5 cm cube with fixed
// (not random) levels spread the way boards of one batch differ.
SimConfig defaultConfig();
// The nominal mounting of a board on `face` (hardware.md 3.1) and its
// position 27 mm from the centre along the face normal; typical noise.
Result<BoardConfig> typicalBoard(const std::string& face);
// JSON text -> configuration, merged onto the defaults (see above).
Result<SimConfig> parseConfig(const std::string& json_text);
// Validates a configuration built in code (the same checks as parseConfig).
Status validateConfig(const SimConfig& cfg);
// Pretty JSON (2-space indent), keys in a fixed order, every key present.
std::string toJson(const SimConfig& cfg);

}  // namespace rimu::sim
