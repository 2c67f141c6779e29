// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The portable firmware core (firmware/core) driven from a test: a device,
// the host decoder on its output, and everything it sent.
#include <QString>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "CollectingSink.h"
#include "fusion/Fuser.h"
#include "fusion/WeightFiles.h"
#include "protocol/RimuDecoder.h"
#include "rimu_device.h"

namespace rimu::test {

struct FirmwareSink : CollectingSink {
  std::vector<DeviceFused> fused;
  std::vector<LinkStats> links;
  std::vector<uint64_t> lostAtLink;  // decoder's lost_packets when each LINK_STATS arrived
  const RimuDecoder* dec = nullptr;
  void onDeviceFused(const DeviceFused& d) override { fused.push_back(d); }
  void onLinkStats(const LinkStats& l) override {
    links.push_back(l);
    lostAtLink.push_back(dec ? dec->stats().lost_packets : 0);
  }
};

class FirmwareHarness {
 public:
  explicit FirmwareHarness(const rimu_dev_config& cfg) : dev_(new rimu_dev) {
    rimu_dev_init(dev_.get(), &cfg);
    sink.dec = &dec;
  }
  rimu_dev* dev() { return dev_.get(); }
  // Takes what may leave now (at most `max` bytes) and decodes it.
  size_t drain(uint64_t now_us, size_t max = 1 << 20) {
    std::vector<uint8_t> out(max);
    const size_t n = rimu_dev_tx(dev_.get(), out.data(), max, now_us);
    bytes.insert(bytes.end(), out.begin(), out.begin() + long(n));
    dec.feed(out.data(), n, sink);
    return n;
  }
  // Sends a command framed like the host does; answered at device time now_us.
  uint32_t command(uint8_t type, const std::vector<uint8_t>& args, uint64_t now_us) {
    uint8_t pkt[RIMU_MAX_PACKET], wire[RIMU_MAX_WIRE];
    const uint32_t seq = seq_++;
    const size_t n = rimu_build_command(pkt, sizeof pkt, seq, 0, type, args.data(), args.size());
    const size_t w = rimu_frame_packet(pkt, n, wire, sizeof wire);
    rimu_dev_rx(dev_.get(), wire, w, now_us);
    return seq;
  }
  const Ack* ackFor(uint32_t seq) const {
    for (const Ack& a : sink.acks)
      if (a.cmd_seq == seq) return &a;
    return nullptr;
  }

  RimuDecoder dec;
  FirmwareSink sink;
  std::vector<uint8_t> bytes;

 private:
  std::unique_ptr<rimu_dev> dev_;
  uint32_t seq_ = 500;
};

// The host's fusion output (core/fusion/Fuser.h).
struct HostFusedSink : FrameSink {
  std::vector<FusedSample> out;
  void onFusedSample(const FusedSample& f) override { out.push_back(f); }
};

// The host's fusion of what the device does: no lever arm, no consistency
// test, the reference cube, with the weights of `blob` as the device has them
// (float32). Null on a bad blob.
inline std::unique_ptr<fusion::Fuser> hostFuserLikeTheDevice(const uint8_t* blob, size_t n,
                                                             FrameSink* out) {
  auto table = fusion::parseBlob(blob, n);
  if (!table) return nullptr;
  fusion::FuserOptions opt;
  opt.lever_arm = false;
  opt.fdi.enabled = false;
  auto f = fusion::Fuser::create(fusion::Mounting::defaultCube(int(table->boards())), *table,
                                 opt, out);
  return f ? std::move(*f) : nullptr;
}

inline const Vec3& sensorOf(const FusedSample& f, int s) {
  return s == 0 ? f.gyr_radps : s == 1 ? f.acc_mps2 : f.mag_uT;
}
inline const Vec3& sensorOf(const BoardSample& b, int s) {
  return s == 0 ? b.gyr_radps : s == 1 ? b.acc_mps2 : b.mag_uT;
}

// The bound the device's float32 fusion keeps to the host's (double): per
// sensor and body axis |device - host| <= 2^-20 max_b |v_b| over the boards of
// the frame (the weights sum to 1, so max_b |v_b| bounds the weighted sum;
// docs/firmware.md section 6). Returns an empty string when the frame keeps it,
// else what broke it; `worst` gets the largest |device - host| / max_b |v_b|.
inline QString fusedWithinFloatRounding(const FusedSample& dev, const FusedSample& host,
                                        const SensorFrame& f, double& worst) {
  for (int s = 0; s < 3; ++s) {
    double scale = 0;
    for (int b = 0; b < f.n_boards; ++b)
      if (!(f.boards[size_t(b)].status & RIMU_ST_ERROR))
        for (double v : sensorOf(f.boards[size_t(b)], s)) scale = std::max(scale, std::abs(v));
    for (size_t k = 0; k < 3; ++k) {
      const double d = sensorOf(dev, s)[k], h = sensorOf(host, s)[k];
      const double err = std::abs(d - h);
      if (!(err <= std::ldexp(scale, -20)))
        return QString("frame seq %1 sensor %2 axis %3: device %4, host %5")
            .arg(f.seq).arg(s).arg(k).arg(d, 0, 'g', 9).arg(h, 0, 'g', 9);
      if (dev.used[size_t(s)][k] != host.used[size_t(s)][k])
        return QString("frame seq %1 sensor %2 axis %3: boards used 0x%4 by the device, 0x%5 "
                       "by the host")
            .arg(f.seq).arg(s).arg(k).arg(dev.used[size_t(s)][k], 0, 16)
            .arg(host.used[size_t(s)][k], 0, 16);
      if (scale > 0) worst = std::max(worst, err / scale);
    }
  }
  return {};
}

inline std::vector<uint8_t> le32(uint32_t v) {
  return {uint8_t(v), uint8_t(v >> 8), uint8_t(v >> 16), uint8_t(v >> 24)};
}

}  // namespace rimu::test
