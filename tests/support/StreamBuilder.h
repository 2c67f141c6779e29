// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Builds RIMU protocol streams with the C99 firmware header, exactly as
// firmware would: for decoder tests and benchmarks. Board values follow a
// deterministic pattern so a test can predict every decoded value.

#include <cstdint>
#include <cstring>
#include <vector>

#include "protocol/rimu_protocol.h"

namespace rimu::test {

class StreamBuilder {
 public:
  explicit StreamBuilder(unsigned n_boards = 6, uint32_t rate_mHz = 125000)
      : n_(n_boards), rate_mHz_(rate_mHz) {
    for (unsigned b = 0; b < n_; ++b) {
      rimu_board_info& bi = boards_[b];
      std::memset(&bi, 0, sizeof bi);
      bi.serial[0] = 'S';
      bi.serial[1] = char('A' + b);
      bi.face = uint8_t(1 + b % 6);
      bi.acc_fs_g = 4;
      bi.gyr_fs_dps = 250;
      bi.mag_fs_gauss = 50;
      bi.mag_rate_hz = 100;
      bi.temp_rate_hz = 52;
      bi.acc_mg_per_lsb = 0.122f;    // LSM6DSM at +-4 g
      bi.gyr_mdps_per_lsb = 8.75f;   // LSM6DSM at +-250 dps
      bi.mag_mgauss_per_lsb = 1.5f;  // LSM303AGR
      bi.temp_lsb_per_degC = 256.0f;
      bi.temp_offset_degC = 25.0f;
    }
  }

  // The raw value of board b, sensor s (0 gyr, 1 acc, 2 mag, 3 temp), axis k in frame i.
  static int16_t raw(uint64_t i, unsigned b, unsigned s, unsigned k) {
    return int16_t((i * 7919u + b * 104729u + s * 1299709u + k * 15485863u) % 65536u - 32768);
  }

  void deviceInfo(uint64_t t_us) {
    rimu_device_info info{};
    info.fw_major = 1;
    info.fw_minor = 2;
    info.fw_patch = 3;
    info.n_boards = uint8_t(n_);
    info.rate_mHz = rate_mHz_;
    info.flags = RIMU_INFO_STREAMING;
    std::memcpy(info.fw_build, "test", 4);
    std::memcpy(info.device_serial, "UID0", 4);
    info.boards = boards_;
    add([&](uint8_t* p, size_t c) { return rimu_build_device_info(p, c, seq_, t_us, &info); });
  }

  void sensorFrame(uint64_t i, uint64_t t_us, uint8_t status = 0x0F) {
    rimu_board_raw b[RIMU_MAX_BOARDS];
    for (unsigned k = 0; k < n_; ++k) {
      for (unsigned a = 0; a < 3; ++a) {
        b[k].gyr[a] = raw(i, k, 0, a);
        b[k].acc[a] = raw(i, k, 1, a);
        b[k].mag[a] = raw(i, k, 2, a);
      }
      b[k].temp = raw(i, k, 3, 0);
      b[k].status = status;
    }
    add([&](uint8_t* p, size_t c) { return rimu_build_sensor_frame(p, c, seq_, t_us, b, n_); });
  }

  // A 125 Hz-style stream: DEVICE_INFO at 0 and every `info_every` frames.
  void frames(uint64_t count, unsigned info_every = 125) {
    const double dt_us = 1e9 / rate_mHz_;
    for (uint64_t i = 0; i < count; ++i) {
      const auto t = uint64_t(double(i) * dt_us + 0.5);
      if (i % info_every == 0) deviceInfo(t);
      sensorFrame(i, t);
    }
  }

  template <class F>
  void add(F build) {
    uint8_t pkt[RIMU_MAX_PACKET];
    const size_t n = build(pkt, sizeof pkt);
    uint8_t wire[RIMU_MAX_WIRE];
    const size_t w = rimu_frame_packet(pkt, n, wire, sizeof wire);
    bytes.insert(bytes.end(), wire, wire + w);
    ++seq_;
  }

  void setSeq(uint32_t s) { seq_ = s; }
  uint32_t seq() const { return seq_; }
  std::vector<uint8_t> bytes;
  rimu_board_info boards_[RIMU_MAX_BOARDS];

 private:
  unsigned n_;
  uint32_t rate_mHz_;
  uint32_t seq_ = 0;
};

}  // namespace rimu::test
