// SPDX-License-Identifier: GPL-3.0-or-later
#include "link/Commander.h"

#include <cstdio>
#include <memory>

#include "protocol/Crc32.h"

namespace rimu::link {

const char* commandName(uint8_t type) {
  switch (type) {
    case RIMU_CMD_GET_INFO:
      return "GET_INFO";
    case RIMU_CMD_START:
      return "START";
    case RIMU_CMD_STOP:
      return "STOP";
    case RIMU_CMD_SET_RATE:
      return "SET_RATE";
    case RIMU_CMD_SET_RANGE:
      return "SET_RANGE";
    case RIMU_CMD_UPLOAD_WEIGHTS:
      return "UPLOAD_WEIGHTS";
    case RIMU_CMD_READ_WEIGHTS:
      return "READ_WEIGHTS";
    case RIMU_CMD_LIST_LOGS:
      return "LIST_LOGS";
    case RIMU_CMD_READ_LOG:
      return "READ_LOG";
    case RIMU_CMD_SET_CLOCK:
      return "SET_CLOCK";
    default:
      return "unknown command";
  }
}

const char* ackStatusName(uint8_t status) {
  switch (status) {
    case RIMU_ACK_OK:
      return "ok";
    case RIMU_ACK_UNSUPPORTED:
      return "unsupported";
    case RIMU_ACK_BAD_ARGUMENT:
      return "bad argument";
    case RIMU_ACK_BUSY:
      return "busy";
    case RIMU_ACK_FAILED:
      return "failed";
    default:
      return "unknown status";
  }
}

std::vector<uint8_t> Commander::encode(uint8_t type, uint32_t seq,
                                       const std::vector<uint8_t>& args) {
  std::vector<uint8_t> pkt(RIMU_MAX_PACKET), wire(RIMU_MAX_WIRE);
  const size_t n =
      rimu_build_command(pkt.data(), pkt.size(), seq, 0, type, args.data(), args.size());
  if (n == 0) return {};
  const size_t w = rimu_frame_packet(pkt.data(), n, wire.data(), wire.size());
  wire.resize(w);
  return wire;
}

uint32_t Commander::send(uint8_t type, const std::vector<uint8_t>& args, double now_s, Done done) {
  now_s_ = now_s;
  const uint32_t seq = seq_++;
  const auto bytes = encode(type, seq, args);
  if (bytes.empty()) {
    if (done) {
      CommandResult r;
      r.type = type;
      r.seq = seq;
      r.message = std::string(commandName(type)) + ": arguments too long (" +
                  std::to_string(args.size()) + " bytes, at most " +
                  std::to_string(RIMU_MAX_PAYLOAD) + ")";
      done(r);
    }
    return seq;
  }
  pending_.push_back({type, seq, now_s, std::move(done)});
  write_(bytes);
  return seq;
}

void Commander::setRate(double rate_hz, double now_s, Done done) {
  if (!(rate_hz > 0) || rate_hz > 4294967.0) {
    if (done) {
      CommandResult r;
      r.type = RIMU_CMD_SET_RATE;
      r.message = "SET_RATE: the rate must be in (0, 4294967] Hz";
      done(r);
    }
    return;
  }
  const uint32_t mhz = uint32_t(rate_hz * 1000.0 + 0.5);
  send(RIMU_CMD_SET_RATE, {uint8_t(mhz), uint8_t(mhz >> 8), uint8_t(mhz >> 16), uint8_t(mhz >> 24)},
       now_s, std::move(done));
}

void Commander::uploadWeights(const std::vector<uint8_t>& blob, double now_s, Done done) {
  auto shared = std::make_shared<std::vector<uint8_t>>(blob);
  send(RIMU_CMD_UPLOAD_WEIGHTS, blob, now_s, [this, shared, done](const CommandResult& up) {
    if (!up.ok) return done(up);
    const uint32_t want = crc32(shared->data(), shared->size());
    uint32_t got = 0;
    if (up.data.size() == 4)
      got = uint32_t(up.data[0]) | uint32_t(up.data[1]) << 8 | uint32_t(up.data[2]) << 16 |
            uint32_t(up.data[3]) << 24;
    if (up.data.size() != 4 || got != want) {
      CommandResult r = up;
      r.ok = false;
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "UPLOAD_WEIGHTS: the device stored a blob with CRC-32 0x%08X, sent 0x%08X", got,
                    want);
      r.message = buf;
      return done(r);
    }
    send(RIMU_CMD_READ_WEIGHTS, {}, now_s_, [shared, done](const CommandResult& rd) {
      CommandResult r = rd;
      if (rd.ok && rd.data != *shared) {
        r.ok = false;
        r.message = "READ_WEIGHTS: the read-back differs from the uploaded blob (" +
                    std::to_string(rd.data.size()) + " bytes read, " +
                    std::to_string(shared->size()) + " sent)";
      } else if (rd.ok) {
        r.message = "weights uploaded and read back (" + std::to_string(shared->size()) +
                    " bytes, CRC verified)";
      }
      done(r);
    });
  });
}

void Commander::onAck(const Ack& a) {
  for (size_t i = 0; i < pending_.size(); ++i) {
    if (pending_[i].seq != a.cmd_seq || pending_[i].type != a.cmd_type) continue;
    Pending p = std::move(pending_[i]);
    pending_.erase(pending_.begin() + std::ptrdiff_t(i));
    CommandResult r;
    r.type = a.cmd_type;
    r.seq = a.cmd_seq;
    r.status = a.status;
    r.ok = a.status == RIMU_ACK_OK;
    r.data = a.data;
    r.message = std::string(commandName(r.type)) + ": " + ackStatusName(r.status);
    if (p.done) p.done(r);
    return;
  }
}

void Commander::poll(double now_s) {
  now_s_ = now_s;
  for (size_t i = 0; i < pending_.size();) {
    if (now_s - pending_[i].sent_s < timeout_s_) {
      ++i;
      continue;
    }
    Pending p = std::move(pending_[i]);
    pending_.erase(pending_.begin() + std::ptrdiff_t(i));
    CommandResult r;
    r.type = p.type;
    r.seq = p.seq;
    r.timed_out = true;
    r.message = std::string(commandName(p.type)) + ": no answer within " +
                std::to_string(int(timeout_s_ * 1000)) + " ms";
    if (p.done) p.done(r);
  }
}

void Commander::cancelAll(const std::string& why) {
  auto all = std::move(pending_);
  pending_.clear();
  for (auto& p : all) {
    CommandResult r;
    r.type = p.type;
    r.seq = p.seq;
    r.message = std::string(commandName(p.type)) + ": " + why;
    if (p.done) p.done(r);
  }
}

}  // namespace rimu::link
