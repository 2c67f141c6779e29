// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/Simulator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>

#include "model/Cube.h"
#include "model/Earth.h"
#include "protocol/rimu_protocol.h"
#include "sim/Disturbances.h"
#include "sim/Faults.h"
#include "sim/SensorModels.h"

namespace rimu::sim {

namespace {

// Frame rates the virtual device accepts (SET_RATE): the LSM6DSM output data
// rates reach 6.66 kHz, but the STIM300 external trigger needs 0.5..127 ms
// between triggers (TS1524, hardware.md 1.7) and six boards plus references
// must fit the link: 10..1000 Hz.
constexpr double kMinRate_hz = 10, kMaxRate_hz = 1000;
constexpr double kStaticDefaultDuration_s = 120;

void copyText(char* dst, size_t n, const std::string& s) {
  for (size_t i = 0; i < n; ++i) dst[i] = i < s.size() ? s[i] : '\0';
}

Status checkRate(double hz) {
  if (!(hz >= kMinRate_hz && hz <= kMaxRate_hz)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "rate: expected %g..%g Hz, got %g", kMinRate_hz, kMaxRate_hz,
                  hz);
    return Error{buf};
  }
  return okStatus();
}

class SimulatorImpl final : public Simulator {
 public:
  SimulatorImpl(const SimConfig& cfg, const SimOptions& opt, std::unique_ptr<MotionProfile> motion,
                std::vector<FaultSpec> faults, std::vector<DisturbanceSpec> disturbances)
      : cfg_(cfg), opt_(opt), motion_(std::move(motion)), dist_(std::move(disturbances)) {
    earth_.latitude_deg = std::isnan(opt.latitude_deg) ? cfg.earth.latitude_deg : opt.latitude_deg;
    cfg_.earth.latitude_deg = earth_.latitude_deg;
    earth_.height_m = cfg.earth.height_m;
    earth_.field_uT = cfg.earth.field_uT;
    earth_.inclination_deg = cfg.earth.inclination_deg;
    earth_.declination_deg = cfg.earth.declination_deg;
    g_n_ = earth_.gravity_n();
    we_n_ = earth_.earthRate_n();
    m_n_ = earth_.magneticField_n_uT();

    setRateInternal(opt.rate_hz);
    double d = opt.duration_s;
    if (!(d > 0)) d = motion_->naturalDuration_s();
    if (!(d > 0)) d = kStaticDefaultDuration_s;
    duration_s_ = d;
    duration_us_ = static_cast<uint64_t>(std::llround(d * 1e6));

    for (size_t i = 0; i < cfg.boards.size(); ++i) {
      boards_.emplace_back(cfg.boards[i], cfg.sensors, cfg.temperature, static_cast<uint32_t>(i),
                           rate_hz_, opt.seed);
      for (const auto& f : faults)
        if (f.board == cfg.boards[i].id) boards_.back().addFault(f);
    }
    if (cfg.stim300.enabled) stim_.emplace(cfg.stim300, rate_hz_, opt.seed);
    if (cfg.ahrs.enabled) ahrs_.emplace(cfg.ahrs, opt.seed);

    // DEVICE_INFO content.
    int ma = 0, mi = 0, pa = 0;
    std::sscanf(cfg.device.firmware_version.c_str(), "%d.%d.%d", &ma, &mi, &pa);
    info_.fw_major = static_cast<uint8_t>(ma);
    info_.fw_minor = static_cast<uint8_t>(mi);
    info_.fw_patch = static_cast<uint8_t>(pa);
    info_.n_boards = static_cast<uint8_t>(cfg.boards.size());
    info_.stim_acc_range_g =
        cfg.stim300.enabled ? static_cast<uint8_t>(cfg.stim300.acc_range_g) : 0;
    info_.stim_gyro_mode = 0;
    info_.stim_acc_mode = 0;
    info_.ahrs_rate_hz = cfg.ahrs.enabled ? static_cast<uint8_t>(std::lround(cfg.ahrs.rate_hz)) : 0;
    copyText(info_.fw_build, sizeof info_.fw_build, cfg.device.firmware_build);
    copyText(info_.device_serial, sizeof info_.device_serial, cfg.device.serial);
    binfo_.resize(cfg.boards.size());
    for (size_t i = 0; i < cfg.boards.size(); ++i) {
      rimu_board_info& b = binfo_[i];
      copyText(b.serial, sizeof b.serial, cfg.boards[i].serial);
      b.face = model::faceCode(cfg.boards[i].face);
      b.acc_fs_g = static_cast<uint8_t>(cfg.sensors.acc_fs_g);
      b.gyr_fs_dps = static_cast<uint16_t>(cfg.sensors.gyr_fs_dps);
      b.mag_fs_gauss = static_cast<uint8_t>(kMagFsGauss);
      b.filter_code = static_cast<uint8_t>(cfg.sensors.filter_code);
      b.mag_rate_hz = static_cast<uint8_t>(std::lround(cfg.sensors.mag_rate_hz));
      b.temp_rate_hz = static_cast<uint8_t>(std::lround(cfg.sensors.temp_rate_hz));
      b.acc_mg_per_lsb = static_cast<float>(accMgPerLsb(cfg.sensors.acc_fs_g));
      b.gyr_mdps_per_lsb = static_cast<float>(gyrMdpsPerLsb(cfg.sensors.gyr_fs_dps));
      b.mag_mgauss_per_lsb = static_cast<float>(kMagMgaussPerLsb);
      b.temp_lsb_per_degC = static_cast<float>(kTempLsbPerDegC);
      b.temp_offset_degC = static_cast<float>(kTempOffsetDegC);
    }
    info_.boards = binfo_.data();
  }

  bool run(double t_end_s, std::vector<uint8_t>& out) override {
    const double lim_us = std::min(t_end_s * 1e6, static_cast<double>(duration_us_));
    while (t_next_us_ < duration_us_ && static_cast<double>(t_next_us_) < lim_us) frame(out);
    return t_next_us_ < duration_us_;
  }
  double time_s() const override { return static_cast<double>(t_next_us_) * 1e-6; }
  double duration_s() const override { return duration_s_; }
  double rate_hz() const override { return rate_hz_; }
  void setStreaming(bool on) override { streaming_ = on; }
  bool streaming() const override { return streaming_; }
  Status setRate(double hz) override {
    Status s = checkRate(hz);
    if (!s) return s;
    setRateInternal(hz);
    for (auto& b : boards_) b.setRate(hz);
    if (stim_) stim_->setRate(hz);
    return okStatus();
  }
  void appendDeviceInfo(std::vector<uint8_t>& out) override {
    info_.rate_mHz = rate_mHz_;
    info_.flags = (stim_ ? RIMU_INFO_HAS_STIM300 : 0u) | (ahrs_ ? RIMU_INFO_HAS_AHRS : 0u) |
                  (streaming_ ? RIMU_INFO_STREAMING : 0u);
    emit(rimu_build_device_info(pkt_.data(), pkt_.size(), seq_++, t_next_us_, &info_), out);
  }
  void appendAck(uint8_t cmd_type, uint32_t cmd_seq, uint8_t status, const uint8_t* data, size_t n,
                 std::vector<uint8_t>& out) override {
    emit(rimu_build_ack(pkt_.data(), pkt_.size(), seq_++, t_next_us_, cmd_type, cmd_seq, status,
                        data, n),
         out);
  }
  void setTruthCallback(std::function<void(double, const Kinematics&)> cb) override {
    truth_ = std::move(cb);
  }
  const SimConfig& config() const override { return cfg_; }

 private:
  void setRateInternal(double hz) {
    base_us_ = t_next_us_;
    k_since_base_ = 0;
    rate_hz_ = hz;
    rate_mHz_ = static_cast<uint32_t>(std::llround(hz * 1000.0));
  }

  void emit(size_t n, std::vector<uint8_t>& out) {
    if (n == 0) return;
    const size_t old = out.size();
    out.resize(old + n + n / 254u + 2u);
    const size_t w = rimu_frame_packet(pkt_.data(), n, out.data() + old, out.size() - old);
    out.resize(old + w);
  }

  // The inputs of the frame at t_s: the motion, then the environment's
  // disturbances over the frame (they move nothing: the truth stays kin).
  SensorInputs inputsOf(const Kinematics& kin, double t_s) const {
    const Eigen::Matrix3d C_bn = kin.q_nb.toRotationMatrix().transpose();
    SensorInputs in;
    in.w_b = kin.w_b_radps;
    in.w_meas_b = kin.w_b_radps + C_bn * we_n_;
    in.dw_b = kin.dw_b_radps2;
    in.f_b = C_bn * (kin.a_n_mps2 - g_n_);
    if (dist_.empty()) {
      in.m_b_uT = C_bn * m_n_;
    } else {
      in.m_b_uT = C_bn * dist_.driftedField(t_s, m_n_);
      dist_.apply(t_s, C_bn, in.f_b, in.m_b_uT);
    }
    return in;
  }

  static bool due(uint64_t& count, double rate_hz, uint64_t t_us) {
    bool d = false;
    while (static_cast<double>(count) * 1e6 / rate_hz <= static_cast<double>(t_us) + 0.5) {
      ++count;
      d = true;
    }
    return d;
  }

  void frame(std::vector<uint8_t>& out) {
    const uint64_t t_us = t_next_us_;
    const double t_s = static_cast<double>(t_us) * 1e-6;
    const double dt = 1.0 / rate_hz_;

    if (static_cast<double>(t_us) >= static_cast<double>(n_info_) * 1e6) {
      while (static_cast<double>(t_us) >= static_cast<double>(n_info_) * 1e6) ++n_info_;
      appendDeviceInfo(out);
    }

    const Kinematics kin = motion_->at(t_s);
    const SensorInputs in = inputsOf(kin, t_s);

    const bool mag_due = due(n_mag_, cfg_.sensors.mag_rate_hz, t_us);
    const bool temp_due = due(n_temp_, cfg_.sensors.temp_rate_hz, t_us);
    const double warm = std::exp(-t_s / cfg_.temperature.warmup_tau_s);
    for (size_t i = 0; i < boards_.size(); ++i) {
      // A board with a latency samples the inputs of an earlier instant.
      const double lat_s = cfg_.boards[i].latency_ms * 1e-3;
      if (lat_s > 0) {
        const double t_late = std::max(0.0, t_s - lat_s);
        const SensorInputs late = inputsOf(motion_->at(t_late), t_late);
        boards_[i].sample(t_s, warm, mag_due, temp_due, late, dt, raw_[i]);
      } else {
        boards_[i].sample(t_s, warm, mag_due, temp_due, in, dt, raw_[i]);
      }
    }
    if (streaming_)
      emit(rimu_build_sensor_frame(pkt_.data(), pkt_.size(), seq_++, t_us, raw_.data(),
                                   static_cast<unsigned>(boards_.size())),
           out);
    if (stim_) {
      const size_t n = stim_->sample(in, dgram_.data(), dgram_.size());
      if (streaming_ && n > 0)
        emit(rimu_build_stim300(pkt_.data(), pkt_.size(), seq_++, t_us, dgram_.data(), n), out);
    }
    if (ahrs_ && due(n_ahrs_, cfg_.ahrs.rate_hz, t_us)) {
      const double lat_s = cfg_.ahrs.latency_ms * 1e-3;
      const Kinematics seen = lat_s > 0 ? motion_->at(std::max(0.0, t_s - lat_s)) : kin;
      const AhrsModel::Out a =
          ahrs_->sample(headingPitchRoll_deg(seen.q_nb),
                        lat_s > 0 ? inputsOf(seen, std::max(0.0, t_s - lat_s)).m_b_uT : in.m_b_uT);
      if (streaming_)
        emit(rimu_build_ahrs(pkt_.data(), pkt_.size(), seq_++, t_us, a.hpr_deg[0], a.hpr_deg[1],
                             a.hpr_deg[2], a.mag_uT, 3),
             out);
    }
    if (truth_) truth_(t_s, kin);

    ++k_since_base_;
    t_next_us_ = base_us_ + k_since_base_ * 1000000000ull / rate_mHz_;
  }

  SimConfig cfg_;
  SimOptions opt_;
  std::unique_ptr<MotionProfile> motion_;
  Disturbances dist_;
  model::EarthModel earth_;
  Eigen::Vector3d g_n_, we_n_, m_n_;
  std::vector<BoardModel> boards_;
  std::optional<Stim300Model> stim_;
  std::optional<AhrsModel> ahrs_;
  std::function<void(double, const Kinematics&)> truth_;

  double rate_hz_ = 125, duration_s_ = 0;
  uint32_t rate_mHz_ = 125000;
  uint64_t duration_us_ = 0, t_next_us_ = 0, base_us_ = 0, k_since_base_ = 0;
  uint64_t n_info_ = 0, n_mag_ = 0, n_temp_ = 0, n_ahrs_ = 0;
  uint32_t seq_ = 0;
  bool streaming_ = true;

  rimu_device_info info_{};
  std::vector<rimu_board_info> binfo_;
  std::array<rimu_board_raw, RIMU_MAX_BOARDS> raw_{};
  std::array<uint8_t, RIMU_MAX_PACKET> pkt_{};
  std::array<uint8_t, 128> dgram_{};
};

}  // namespace

Result<std::unique_ptr<Simulator>> Simulator::create(const SimConfig& cfg, const SimOptions& opt) {
  Status v = validateConfig(cfg);
  if (!v) return v.error();
  Status r = checkRate(opt.rate_hz);
  if (!r) return r.error();
  if (!std::isnan(opt.latitude_deg) && !(opt.latitude_deg >= -90 && opt.latitude_deg <= 90))
    return Error{"latitude: expected -90..90 degrees"};
  if (!(opt.duration_s <= 1e9)) return Error{"duration: expected at most 1e9 s"};
  std::vector<std::string> ids;
  for (const auto& b : cfg.boards) ids.push_back(b.id);
  auto faults = parseFaults(opt.faults, ids);
  if (!faults) return faults.error();
  auto dist = parseDisturbances(opt.disturbances);
  if (!dist) return dist.error();
  auto motion = makeMotionProfile(opt.profile);
  if (!motion) return motion.error();
  return std::unique_ptr<Simulator>(new SimulatorImpl(
      cfg, opt, std::move(motion.value()), std::move(faults.value()), std::move(dist.value())));
}

}  // namespace rimu::sim
