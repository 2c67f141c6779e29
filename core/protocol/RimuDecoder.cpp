// SPDX-License-Identifier: GPL-3.0-or-later
#include "protocol/RimuDecoder.h"

#include <cmath>
#include <cstring>
#include <numbers>

#include "protocol/Crc32.h"
#include "protocol/Stim300.h"

namespace rimu {
namespace {

constexpr size_t kMinPacket = RIMU_HEADER_SIZE + RIMU_CRC_SIZE;
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kStandardGravity = 9.80665;  // m/s^2 per g (CGPM 1901)

inline uint16_t u16(const uint8_t* p) { return uint16_t(p[0] | (p[1] << 8)); }
inline int16_t i16(const uint8_t* p) { return int16_t(u16(p)); }
inline uint32_t u32(const uint8_t* p) {
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}
inline uint64_t u64(const uint8_t* p) { return uint64_t(u32(p)) | (uint64_t(u32(p + 4)) << 32); }
inline float f32(const uint8_t* p) {
  uint32_t u = u32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
std::string text(const uint8_t* p, size_t n) {
  size_t len = 0;
  while (len < n && p[len]) ++len;
  return std::string(reinterpret_cast<const char*>(p), len);
}

// Strict COBS decode of one chunk (no 0x00 inside). Returns the decoded
// length, or SIZE_MAX when the chunk is not valid COBS. `out` has
// kCobsSlack bytes beyond the longest output: a run of up to 16 bytes (most
// of a sensor frame's runs, its small counts hold zero bytes) is moved as
// one 16-byte copy instead of a memcpy call of its length.
constexpr size_t kCobsSlack = 16;
size_t cobsDecode(const uint8_t* in, size_t n, uint8_t* out) {
  size_t r = 0, w = 0;
  while (r < n) {
    const size_t code = in[r];
    if (code == 0 || r + code > n) return SIZE_MAX;
    if (code <= 17 && r + 17 <= n)
      std::memcpy(out + w, in + r + 1, 16);  // in bounds; the extra bytes are overwritten
    else
      std::memcpy(out + w, in + r + 1, code - 1);
    w += code - 1;
    r += code;
    if (code != 0xFF && r < n) out[w++] = 0;
  }
  return w;
}

// Forwards STIM300 samples with the time and seq of the RIMU packet that
// carried them (device time of the trigger, not the STIM300's counter).
struct StimForward final : FrameSink {
  FrameSink* out = nullptr;
  double t_s = 0;
  uint32_t seq = 0;
  void onStimSample(const StimSample& s) override {
    StimSample c = s;
    c.t_s = t_s;
    c.seq = seq;
    out->onStimSample(c);
  }
};

}  // namespace

BoardLsb boardLsb(const BoardInfo& bi) {
  // Scale factors: LSM6DSM / LSM303AGR sensitivities as DEVICE_INFO states them.
  BoardLsb l;
  l.gyr_radps = bi.gyr_mdps_per_lsb * 1e-3 * kDegToRad;
  l.acc_mps2 = bi.acc_mg_per_lsb * 1e-3 * kStandardGravity;
  l.mag_uT = bi.mag_mgauss_per_lsb * 0.1;  // 1 mgauss = 0.1 uT
  return l;
}

RimuDecoder::RimuDecoder() : RimuDecoder(Options{}) {}
RimuDecoder::RimuDecoder(Options opt) : opt_(opt) {
  pending_.reserve(RIMU_MAX_WIRE);
  decoded_.resize(RIMU_MAX_WIRE + kCobsSlack);
}
RimuDecoder::~RimuDecoder() = default;

RimuDecoder::Carry RimuDecoder::carry() const {
  Carry c;
  c.synced = synced_;
  c.discarding = discarding_;
  c.discard_count = discard_count_;
  c.pending = pending_;
  c.have_seq = have_seq_;
  c.last_seq = last_seq_;
  c.info = info_;
  c.held = held_;
  c.seen = seen_;
  if (stim_) c.stim = stim_->carry();
  return c;
}

void RimuDecoder::feed(const uint8_t* data, size_t n, FrameSink& sink) {
  const uint8_t* end = data + n;
  while (data < end) {
    const auto* z = static_cast<const uint8_t*>(std::memchr(data, 0, size_t(end - data)));
    const uint8_t* stop = z ? z : end;
    const size_t len = size_t(stop - data);
    if (discarding_) {
      discard_count_ += len;
    } else if (pending_.size() + len > RIMU_MAX_WIRE) {
      // Longer than any legal packet: garbage. Drop it now, keep memory bounded.
      discarding_ = true;
      discard_count_ = pending_.size() + len;
      pending_.clear();
    } else if (z && pending_.empty()) {
      chunk(data, len, sink);  // the common case: a whole chunk in the input, no copy
    } else {
      pending_.insert(pending_.end(), data, stop);
      if (z) {
        chunk(pending_.data(), pending_.size(), sink);
        pending_.clear();
      }
    }
    if (z && discarding_) {
      stats_.skipped_bytes += discard_count_ + 1;
      discarding_ = false;
      discard_count_ = 0;
      synced_ = true;
    }
    data = z ? z + 1 : end;
  }
}

void RimuDecoder::discontinuity() {
  // The unfinished chunk can never be completed; the next bytes may be the
  // tail of a packet sent while nobody listened.
  stats_.skipped_bytes += pending_.size() + discard_count_;
  pending_.clear();
  discarding_ = false;
  discard_count_ = 0;
  synced_ = false;
}

void RimuDecoder::chunk(const uint8_t* p, size_t n, FrameSink& sink) {
  const bool first = !synced_;
  synced_ = true;
  if (n == 0) return;  // consecutive delimiters: idle line, not an error
  const size_t m = cobsDecode(p, n, decoded_.data());
  if (m == SIZE_MAX || m < kMinPacket) {
    stats_.skipped_bytes += n + 1;
    return;
  }
  const uint32_t want = u32(decoded_.data() + m - RIMU_CRC_SIZE);
  if (crc32(decoded_.data(), m - RIMU_CRC_SIZE) != want) {
    if (first) {
      stats_.skipped_bytes += n + 1;  // the tail of a packet we joined in the middle of
    } else {
      ++stats_.crc_errors;
      noteProblem("CRC error in packet after seq " + std::to_string(last_seq_));
    }
    return;
  }
  packet(decoded_.data(), m - RIMU_CRC_SIZE, sink);
}

void RimuDecoder::malformed(const char* what, uint32_t seq) {
  ++stats_.malformed;
  noteProblem(std::string(what) + " (packet seq " + std::to_string(seq) + ")");
}

// A packet whose CRC is good: header + payload, without the CRC.
void RimuDecoder::packet(const uint8_t* p, size_t n, FrameSink& sink) {
  const uint8_t version = p[0], type = p[1];
  const uint32_t seq = u32(p + 4);
  if (version != RIMU_PROTOCOL_VERSION) {
    ++stats_.unknown_packets;
    return;
  }
  if (u16(p + 2) != n - RIMU_HEADER_SIZE) {
    malformed("payload length field disagrees with the packet size", seq);
    return;
  }
  if (have_seq_ && seq != last_seq_ + 1) {
    ++stats_.gaps;
    const uint32_t missing = seq - last_seq_ - 1;
    if (missing < 0x80000000u) stats_.lost_packets += missing;  // else: counter reset
  }
  have_seq_ = true;
  last_seq_ = seq;

  const bool data =
      type == RIMU_PKT_SENSOR_FRAME || type == RIMU_PKT_STIM300 || type == RIMU_PKT_AHRS;
  if (data && !info_) {
    if (held_.size() >= opt_.max_held_packets) {
      held_.pop_front();
      ++stats_.held_dropped;
    }
    held_.emplace_back(p, p + n);
    return;
  }
  dispatch(p, n, sink);
  if (type == RIMU_PKT_DEVICE_INFO && info_ && !held_.empty()) {
    auto held = std::move(held_);
    held_.clear();
    for (const auto& h : held) dispatch(h.data(), h.size(), sink);
  }
}

void RimuDecoder::dispatch(const uint8_t* p, size_t n, FrameSink& sink) {
  const uint8_t type = p[1];
  switch (type) {
    case RIMU_PKT_SENSOR_FRAME:
      decodeSensorFrame(p, n, sink);
      return;
    case RIMU_PKT_STIM300:
      decodeStim(p, n, sink);
      return;
    case RIMU_PKT_AHRS:
      decodeAhrs(p, n, sink);
      return;
    case RIMU_PKT_ACK:
      decodeAck(p, n, sink);
      return;
    case RIMU_PKT_EVENT:
      decodeEvent(p, n, sink);
      return;
    case RIMU_PKT_FUSED:
      decodeFused(p, n, sink);
      return;
    case RIMU_PKT_LINK_STATS:
      decodeLinkStats(p, n, sink);
      return;
    case RIMU_PKT_DEVICE_INFO: {
      DeviceInfo info;
      if (!decodeDeviceInfo(p, n, info)) return;
      const bool stimChanged = !info_ || info_->stim_acc_range_g != info.stim_acc_range_g ||
                               info_->stim_gyro_mode != info.stim_gyro_mode ||
                               info_->stim_acc_mode != info.stim_acc_mode;
      if (!info_ || info_->boards.size() != info.boards.size()) seen_.fill(0);
      info_ = std::move(info);
      if (stimChanged) {
        stim300::Config c;
        c.acc_range_g = info_->stim_acc_range_g ? info_->stim_acc_range_g : 10;
        c.gyro_unit = stim300::GyroUnit(info_->stim_gyro_mode & 0x7);
        c.acc_unit = stim300::AccUnit(info_->stim_acc_mode);
        c.incl_unit = stim300::AccUnit::Acceleration;
        stim_ = std::make_unique<stim300::Stim300Decoder>(c);
      }
      sink.onDeviceInfo(*info_);
      return;
    }
    default:
      if (type >= RIMU_CMD_GET_INFO &&
          opt_.accept_commands) {  // any command, even unknown: the device answers UNSUPPORTED
        if (onCommand_) {
          Command c{type, u32(p + 4), u64(p + 8),
                    std::vector<uint8_t>(p + RIMU_HEADER_SIZE, p + n)};
          onCommand_(c);
        }
        return;
      }
      ++stats_.unknown_packets;
  }
}

bool RimuDecoder::decodeDeviceInfo(const uint8_t* p, size_t n, DeviceInfo& out) {
  const uint32_t seq = u32(p + 4);
  const uint8_t* q = p + RIMU_HEADER_SIZE;
  const size_t len = n - RIMU_HEADER_SIZE;
  if (len < RIMU_DEVICE_INFO_FIXED_SIZE) {
    malformed("DEVICE_INFO shorter than its fixed part", seq);
    return false;
  }
  const unsigned nb = q[3];
  if (nb < 1 || nb > kMaxBoards ||
      len != RIMU_DEVICE_INFO_FIXED_SIZE + nb * size_t(RIMU_DEVICE_INFO_BOARD_SIZE)) {
    malformed("DEVICE_INFO board count disagrees with its length", seq);
    return false;
  }
  out.t_s = double(u64(p + 8)) * 1e-6;
  out.seq = seq;
  out.fw_major = q[0];
  out.fw_minor = q[1];
  out.fw_patch = q[2];
  out.rate_hz = u32(q + 4) * 1e-3;
  out.flags = u32(q + 8);
  out.stim_acc_range_g = q[12];
  out.stim_gyro_mode = q[13];
  out.stim_acc_mode = q[14];
  out.ahrs_rate_hz = q[15];
  out.fw_build = text(q + 16, 16);
  out.device_serial = text(q + 32, 16);
  if (!(out.rate_hz > 0)) {
    malformed("DEVICE_INFO nominal rate is zero", seq);
    return false;
  }
  if (out.hasStim() && out.stim_acc_range_g != 5 && out.stim_acc_range_g != 10 &&
      out.stim_acc_range_g != 30 && out.stim_acc_range_g != 80) {
    malformed("DEVICE_INFO STIM300 accelerometer range is not 5, 10, 30 or 80 g", seq);
    return false;
  }
  out.boards.resize(nb);
  const uint8_t* b = q + RIMU_DEVICE_INFO_FIXED_SIZE;
  for (unsigned i = 0; i < nb; ++i, b += RIMU_DEVICE_INFO_BOARD_SIZE) {
    BoardInfo& bi = out.boards[i];
    bi.serial = text(b, 16);
    bi.face = b[16];
    bi.acc_fs_g = b[17];
    bi.gyr_fs_dps = u16(b + 18);
    bi.mag_fs_gauss = b[20];
    bi.filter_code = b[21];
    bi.mag_rate_hz = b[22];
    bi.temp_rate_hz = b[23];
    bi.acc_mg_per_lsb = double(f32(b + 24));
    bi.gyr_mdps_per_lsb = double(f32(b + 28));
    bi.mag_mgauss_per_lsb = double(f32(b + 32));
    bi.temp_lsb_per_degC = double(f32(b + 36));
    bi.temp_offset_degC = double(f32(b + 40));
    auto good = [](double v) { return std::isfinite(v) && v > 0; };
    if (!good(bi.acc_mg_per_lsb) || !good(bi.gyr_mdps_per_lsb) || !good(bi.mag_mgauss_per_lsb) ||
        !good(bi.temp_lsb_per_degC) || !std::isfinite(bi.temp_offset_degC) || bi.face > 6) {
      malformed("DEVICE_INFO board sensitivity not a positive number or face unknown", seq);
      return false;
    }
  }
  return true;
}

void RimuDecoder::decodeSensorFrame(const uint8_t* p, size_t n, FrameSink& sink) {
  const uint32_t seq = u32(p + 4);
  const uint8_t* q = p + RIMU_HEADER_SIZE;
  const size_t len = n - RIMU_HEADER_SIZE;
  const size_t nb = len ? q[0] : 0;
  if (len < 1 || len != 1 + nb * RIMU_SENSOR_FRAME_BOARD_SIZE) {
    malformed("SENSOR_FRAME length disagrees with its board count", seq);
    return;
  }
  if (nb != info_->boards.size()) {
    malformed("SENSOR_FRAME board count differs from DEVICE_INFO", seq);
    return;
  }
  SensorFrame& f = frame_;
  f.t_us = u64(p + 8);
  f.t_s = double(f.t_us) * 1e-6;
  f.seq = seq;
  f.n_boards = int(nb);
  const uint8_t* b = q + 1;
  for (size_t i = 0; i < nb; ++i, b += RIMU_SENSOR_FRAME_BOARD_SIZE) {
    const BoardInfo& bi = info_->boards[i];
    BoardSample& s = f.boards[i];
    const uint8_t st = b[20];
    s.status = st;
    seen_[i] |= st;
    if (st & RIMU_ST_ERROR) {
      s.gyr_radps = s.acc_mps2 = s.mag_uT = kNaN3;
      s.temp_degC = kNaN;
      ++stats_.invalid_samples;
      continue;
    }
    const BoardLsb lsb = boardLsb(bi);
    const double kg = lsb.gyr_radps, ka = lsb.acc_mps2, km = lsb.mag_uT;
    for (int k = 0; k < 3; ++k) {
      s.gyr_radps[k] = seen_[i] & RIMU_ST_GYR_FRESH ? i16(b + 2 * k) * kg : kNaN;
      s.acc_mps2[k] = seen_[i] & RIMU_ST_ACC_FRESH ? i16(b + 6 + 2 * k) * ka : kNaN;
      s.mag_uT[k] = seen_[i] & RIMU_ST_MAG_FRESH ? i16(b + 12 + 2 * k) * km : kNaN;
    }
    s.temp_degC = seen_[i] & RIMU_ST_TEMP_FRESH
                      ? i16(b + 18) / bi.temp_lsb_per_degC + bi.temp_offset_degC
                      : kNaN;
  }
  ++stats_.frames;
  sink.onSensorFrame(f);
}

void RimuDecoder::decodeStim(const uint8_t* p, size_t n, FrameSink& sink) {
  const uint32_t seq = u32(p + 4);
  StimForward fwd;
  fwd.out = &sink;
  fwd.t_s = double(u64(p + 8)) * 1e-6;
  fwd.seq = seq;
  const DecodeStats before = stim_->stats();
  stim_->feed(p + RIMU_HEADER_SIZE, n - RIMU_HEADER_SIZE, fwd);
  const DecodeStats& after = stim_->stats();
  if (after.frames == before.frames) {
    malformed("STIM300 packet holds no valid datagram", seq);
  }
  stats_.invalid_samples += after.invalid_samples - before.invalid_samples;
}

void RimuDecoder::decodeAhrs(const uint8_t* p, size_t n, FrameSink& sink) {
  const uint32_t seq = u32(p + 4);
  if (n - RIMU_HEADER_SIZE != RIMU_AHRS_PAYLOAD_SIZE) {
    malformed("AHRS packet has the wrong length", seq);
    return;
  }
  const uint8_t* q = p + RIMU_HEADER_SIZE;
  AhrsSample a;
  a.t_s = double(u64(p + 8)) * 1e-6;
  a.seq = seq;
  a.status = q[24];
  const bool att = a.status & 1u, mag = a.status & 2u;
  a.heading_deg = att ? double(f32(q)) : kNaN;
  a.pitch_deg = att ? double(f32(q + 4)) : kNaN;
  a.roll_deg = att ? double(f32(q + 8)) : kNaN;
  for (int k = 0; k < 3; ++k) a.mag_uT[k] = mag ? double(f32(q + 12 + 4 * k)) : kNaN;
  sink.onAhrsSample(a);
}

void RimuDecoder::decodeAck(const uint8_t* p, size_t n, FrameSink& sink) {
  const uint32_t seq = u32(p + 4);
  if (n - RIMU_HEADER_SIZE < RIMU_ACK_FIXED_SIZE) {
    malformed("ACK shorter than 6 bytes", seq);
    return;
  }
  const uint8_t* q = p + RIMU_HEADER_SIZE;
  Ack a;
  a.t_s = double(u64(p + 8)) * 1e-6;
  a.seq = seq;
  a.cmd_type = q[0];
  a.cmd_seq = u32(q + 1);
  a.status = q[5];
  a.data.assign(q + RIMU_ACK_FIXED_SIZE, p + n);
  sink.onAck(a);
}

void RimuDecoder::decodeEvent(const uint8_t* p, size_t n, FrameSink& sink) {
  const uint32_t seq = u32(p + 4);
  if (n - RIMU_HEADER_SIZE < 1) {
    malformed("EVENT without severity", seq);
    return;
  }
  DeviceEvent e;
  e.t_s = double(u64(p + 8)) * 1e-6;
  e.seq = seq;
  e.severity = p[RIMU_HEADER_SIZE];
  e.text.assign(reinterpret_cast<const char*>(p + RIMU_HEADER_SIZE + 1), n - RIMU_HEADER_SIZE - 1);
  sink.onEvent(e);
}


void RimuDecoder::decodeFused(const uint8_t* p, size_t n, FrameSink& sink) {
  const uint32_t seq = u32(p + 4);
  if (n - RIMU_HEADER_SIZE < RIMU_FUSED_PAYLOAD_SIZE) {
    malformed("FUSED shorter than 50 bytes", seq);
    return;
  }
  const uint8_t* q = p + RIMU_HEADER_SIZE;
  DeviceFused d;
  d.seq = seq;
  d.weights_crc = u32(q + 4);
  d.fused.seq = u32(q);
  d.fused.t_s = double(u64(p + 8)) * 1e-6;
  for (int k = 0; k < 3; ++k) {
    d.fused.gyr_radps[k] = double(f32(q + 8 + 4 * k));
    d.fused.acc_mps2[k] = double(f32(q + 20 + 4 * k));
    d.fused.mag_uT[k] = double(f32(q + 32 + 4 * k));
  }
  for (int s = 0; s < 3; ++s) d.fused.used[s].fill(u16(q + 44 + 2 * s));
  sink.onDeviceFused(d);
}

void RimuDecoder::decodeLinkStats(const uint8_t* p, size_t n, FrameSink& sink) {
  const uint32_t seq = u32(p + 4);
  if (n - RIMU_HEADER_SIZE < RIMU_LINK_STATS_PAYLOAD_SIZE) {
    malformed("LINK_STATS shorter than 20 bytes", seq);
    return;
  }
  const uint8_t* q = p + RIMU_HEADER_SIZE;
  LinkStats l;
  l.t_s = double(u64(p + 8)) * 1e-6;
  l.seq = seq;
  l.dropped_packets = u32(q);
  l.dropped_bytes = u32(q + 4);
  l.sent_packets = u32(q + 8);
  l.fifo_bytes = u32(q + 12);
  l.fifo_high_water = u32(q + 16);
  sink.onLinkStats(l);
}

void RimuDecoder::finish(FrameSink&) {
  if (discarding_) {
    stats_.skipped_bytes += discard_count_;
    discarding_ = false;
    discard_count_ = 0;
  } else if (!pending_.empty()) {
    if (synced_)
      ++stats_.truncated;
    else
      stats_.skipped_bytes += pending_.size();
    pending_.clear();
  }
  if (!held_.empty()) {
    stats_.held_dropped += held_.size();
    noteProblem(std::to_string(held_.size()) +
                " data packets arrived but no DEVICE_INFO did: their scaling is unknown");
    held_.clear();
  }
}

}  // namespace rimu
