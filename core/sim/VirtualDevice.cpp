// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/VirtualDevice.h"

#include <algorithm>
#include <cmath>

#include "protocol/Crc32.h"

namespace rimu::sim {
namespace {
uint16_t u16(const uint8_t* p) { return uint16_t(p[0] | (p[1] << 8)); }
uint32_t u32(const uint8_t* p) {
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}
struct NullSink final : FrameSink {};
}  // namespace

VirtualDevice::VirtualDevice(std::unique_ptr<Simulator> sim, SimConfig cfg, SimOptions opt)
    : sim_(std::move(sim)),
      cfg_(std::move(cfg)),
      opt_(std::move(opt)),
      decoder_(RimuDecoder::Options{64, true}) {
  decoder_.setCommandHandler([this](const Command& c) { pending_.push_back(c); });
}

void VirtualDevice::receive(const uint8_t* p, size_t n) {
  NullSink sink;
  decoder_.feed(p, n, sink);
}

bool VirtualDevice::produce(double t_end_s, std::vector<uint8_t>& out) {
  auto cmds = std::move(pending_);
  pending_.clear();
  for (const Command& c : cmds) handle(c, out);
  return sim_->run(t_end_s, out);
}

const std::vector<uint8_t>& VirtualDevice::log() {
  if (!logBuilt_) {
    SimOptions o = opt_;
    o.profile = "static";
    o.duration_s = kLogSeconds;
    o.seed = opt_.seed + 1000;
    o.faults.clear();
    if (auto s = Simulator::create(cfg_, o)) {
      while ((*s)->run((*s)->time_s() + 1.0, log_)) {
      }
    }
    logBuilt_ = true;
  }
  return log_;
}

void VirtualDevice::handle(const Command& c, std::vector<uint8_t>& out) {
  ++answered_;
  const auto ack = [&](uint8_t status, const uint8_t* data = nullptr, size_t n = 0) {
    sim_->appendAck(c.type, c.seq, status, data, n, out);
  };
  const size_t n = c.args.size();
  const uint8_t* a = c.args.data();
  switch (c.type) {
    case RIMU_CMD_GET_INFO:
      ack(RIMU_ACK_OK);
      sim_->appendDeviceInfo(out);
      return;
    case RIMU_CMD_START:
    case RIMU_CMD_STOP:
      sim_->setStreaming(c.type == RIMU_CMD_START);
      ack(RIMU_ACK_OK);
      return;
    case RIMU_CMD_SET_RATE: {
      if (n != 4) return ack(RIMU_ACK_BAD_ARGUMENT);
      if (!sim_->setRate(u32(a) * 1e-3)) return ack(RIMU_ACK_BAD_ARGUMENT);
      ack(RIMU_ACK_OK);
      sim_->appendDeviceInfo(out);
      return;
    }
    case RIMU_CMD_UPLOAD_WEIGHTS: {
      if (n == 0) return ack(RIMU_ACK_BAD_ARGUMENT);
      weights_.assign(a, a + n);
      uint8_t crc[4];
      rimu_put_u32(crc, crc32(weights_.data(), weights_.size()));
      return ack(RIMU_ACK_OK, crc, 4);
    }
    case RIMU_CMD_READ_WEIGHTS:
      return ack(RIMU_ACK_OK, weights_.data(), weights_.size());
    case RIMU_CMD_LIST_LOGS: {
      uint8_t d[2 + RIMU_LOG_ENTRY_SIZE] = {};
      rimu_put_u16(d, 1);
      rimu_put_u16(d + 2, 1);
      rimu_put_u32(d + 4, uint32_t(log().size()));
      rimu_put_u32(d + 8, 0);  // the virtual card's clock was never set
      rimu_put_text(d + 12, kLogName, 24);
      return ack(RIMU_ACK_OK, d, sizeof d);
    }
    case RIMU_CMD_READ_LOG: {
      if (n != 8 || u16(a) != 1) return ack(RIMU_ACK_BAD_ARGUMENT);
      const uint32_t off = u32(a + 2);
      const size_t want = std::min<size_t>(u16(a + 6), 4000);
      const auto& l = log();
      std::vector<uint8_t> d(4);
      rimu_put_u32(d.data(), off);
      if (off < l.size())
        d.insert(d.end(), l.begin() + off, l.begin() + off + std::min(want, l.size() - off));
      return ack(RIMU_ACK_OK, d.data(), d.size());
    }
    case RIMU_CMD_SET_CLOCK: {
      if (n != 8) return ack(RIMU_ACK_BAD_ARGUMENT);
      uint8_t d[8];
      rimu_put_u64(d, uint64_t(std::llround(sim_->time_s() * 1e6)));
      return ack(RIMU_ACK_OK, d, 8);
    }
    default:
      // SET_RANGE and anything newer: this virtual firmware keeps its ranges.
      return ack(RIMU_ACK_UNSUPPORTED);
  }
}

}  // namespace rimu::sim
