// SPDX-License-Identifier: GPL-3.0-or-later
// The RIMU wire protocol decoder against streams built with the C99 header.
#include <QTest>
#include <map>
#include <numbers>
#include <random>

#include "CollectingSink.h"
#include "StreamBuilder.h"
#include "protocol/Crc32.h"
#include "protocol/RimuDecoder.h"

using namespace rimu;
using rimu::test::CollectingSink;
using rimu::test::StreamBuilder;

namespace {
DecodeStats decodeAll(const std::vector<uint8_t>& bytes, CollectingSink& sink,
                      RimuDecoder::Options opt = {}) {
  RimuDecoder d(opt);
  d.feed(bytes.data(), bytes.size(), sink);
  d.finish(sink);
  return d.stats();
}
QString statsLine(const DecodeStats& s) {
  return QString("frames=%1 crc=%2 gaps=%3 skipped=%4 unknown=%5 trunc=%6 malformed=%7")
      .arg(s.frames)
      .arg(s.crc_errors)
      .arg(s.gaps)
      .arg(s.skipped_bytes)
      .arg(s.unknown_packets)
      .arg(s.truncated)
      .arg(s.malformed);
}
}  // namespace

class TestRimuDecoder : public QObject {
  Q_OBJECT
 private slots:
  void crcCheckValues() {
    const char* check = "123456789";
    QCOMPARE(rimu_crc32(reinterpret_cast<const uint8_t*>(check), 9), 0xCBF43926u);
    QCOMPARE(crc32(reinterpret_cast<const uint8_t*>(check), 9), 0xCBF43926u);
    std::mt19937 rng(7);
    std::vector<uint8_t> buf(600);
    for (auto& b : buf) b = uint8_t(rng());
    for (size_t off = 0; off < 9; ++off)
      for (size_t n = 0; n + off <= buf.size(); n += 13)
        QCOMPARE(crc32(buf.data() + off, n), rimu_crc32(buf.data() + off, n));
  }

  void cleanStreamOf120sDecodesExactly() {
    StreamBuilder sb(6);
    sb.frames(15000);
    CollectingSink sink;
    const DecodeStats s = decodeAll(sb.bytes, sink);
    QCOMPARE(s.frames, uint64_t(15000));
    QCOMPARE(sink.frames.size(), size_t(15000));
    QCOMPARE(s.crc_errors, uint64_t(0));
    QCOMPARE(s.gaps, uint64_t(0));
    QCOMPARE(s.skipped_bytes, uint64_t(0));
    QCOMPARE(s.unknown_packets, uint64_t(0));
    QCOMPARE(s.truncated, uint64_t(0));
    QCOMPARE(s.malformed, uint64_t(0));
    QCOMPARE(sink.infos.size(), size_t(120));
    // Exact scaling: raw * datasheet sensitivity, to SI.
    const double kg = double(8.75f) * 1e-3 * std::numbers::pi / 180.0;
    const double ka = double(0.122f) * 1e-3 * 9.80665;
    const double km = double(1.5f) * 0.1;
    for (uint64_t i : {uint64_t(0), uint64_t(1), uint64_t(7777), uint64_t(14999)}) {
      const SensorFrame& f = sink.frames[i];
      QCOMPARE(f.n_boards, 6);
      QCOMPARE(f.t_us, uint64_t(i * 8000));
      QCOMPARE(f.t_s, double(i * 8000) * 1e-6);
      for (unsigned b = 0; b < 6; ++b)
        for (unsigned k = 0; k < 3; ++k) {
          QCOMPARE(f.boards[b].gyr_radps[k], StreamBuilder::raw(i, b, 0, k) * kg);
          QCOMPARE(f.boards[b].acc_mps2[k], StreamBuilder::raw(i, b, 1, k) * ka);
          QCOMPARE(f.boards[b].mag_uT[k], StreamBuilder::raw(i, b, 2, k) * km);
          QCOMPARE(f.boards[b].temp_degC, StreamBuilder::raw(i, b, 3, 0) / 256.0 + 25.0);
        }
    }
    const DeviceInfo& info = sink.infos.front();
    QCOMPARE(info.rate_hz, 125.0);
    QCOMPARE(info.boards.size(), size_t(6));
    QCOMPARE(info.boards[2].serial, std::string("SC"));
    QCOMPARE(info.fw_build, std::string("test"));
    QCOMPARE(info.fw_minor, 2);
  }

  void anyChunkingGivesTheSameResult() {
    StreamBuilder sb(3);
    sb.frames(600);
    // corrupt a few bytes so that the error paths are chunked too
    sb.bytes[1000] ^= 0x55;
    sb.bytes[5000] = 0;
    CollectingSink whole;
    const DecodeStats ref = decodeAll(sb.bytes, whole);
    std::mt19937 rng(3);
    for (int trial = 0; trial < 3; ++trial) {
      RimuDecoder d;
      CollectingSink sink;
      size_t pos = 0;
      while (pos < sb.bytes.size()) {
        size_t n = trial == 0 ? 1 : 1 + rng() % 300;
        n = std::min(n, sb.bytes.size() - pos);
        d.feed(sb.bytes.data() + pos, n, sink);
        pos += n;
      }
      d.finish(sink);
      QCOMPARE(statsLine(d.stats()), statsLine(ref));
      QCOMPARE(sink.frames.size(), whole.frames.size());
      for (size_t i = 0; i < sink.frames.size(); ++i)
        QVERIFY(rimu::test::sameFrame(sink.frames[i], whole.frames[i]));
    }
  }

  void corruptionLosesOnlyCorruptPackets() {
    StreamBuilder sb(6);
    sb.frames(15000);
    CollectingSink clean;
    decodeAll(sb.bytes, clean);
    std::map<uint32_t, size_t> bySeq;
    for (size_t i = 0; i < clean.frames.size(); ++i) bySeq[clean.frames[i].seq] = i;

    std::vector<uint8_t> bad = sb.bytes;
    std::mt19937 rng(11);
    size_t flips = 0;
    for (size_t i = 0; i < bad.size(); ++i)
      if (rng() % 1000 == 0) {
        bad[i] ^= uint8_t(1u << (rng() % 8));
        ++flips;
      }
    // a burst of garbage in the middle
    std::vector<uint8_t> garbage(5000);
    for (auto& g : garbage) g = uint8_t(rng());
    bad.insert(bad.begin() + long(bad.size() / 2), garbage.begin(), garbage.end());

    CollectingSink sink;
    const DecodeStats s = decodeAll(bad, sink);
    QVERIFY2(s.frames > 15000 * 0.7, qPrintable(statsLine(s)));
    QVERIFY(s.frames < 15000);
    QVERIFY(s.crc_errors > 0);
    QVERIFY(s.skipped_bytes >= 1);
    QVERIFY(s.gaps > 0);
    // the failures account for the lost frames: every lost packet is seen as a gap
    QVERIFY(s.lost_packets >= 15000 - s.frames);
    for (const SensorFrame& f : sink.frames) {
      auto it = bySeq.find(f.seq);
      QVERIFY2(it != bySeq.end(), "a frame with a seq that never existed was emitted");
      QVERIFY2(rimu::test::sameFrame(f, clean.frames[it->second]),
               "a surviving frame differs from the clean decode");
    }
    QVERIFY(flips > 1000);
  }

  void startMidPacketCountsSkippedNotCrc() {
    StreamBuilder sb(6);
    sb.frames(250);
    std::vector<uint8_t> cut(sb.bytes.begin() + 37, sb.bytes.end());  // inside DEVICE_INFO
    CollectingSink sink;
    const DecodeStats s = decodeAll(cut, sink);
    QCOMPARE(s.crc_errors, uint64_t(0));
    QVERIFY(s.skipped_bytes > 0);
    // the 125 frames before the second DEVICE_INFO were held, then decoded
    QCOMPARE(s.frames, uint64_t(250));
    QCOMPARE(s.held_dropped, uint64_t(0));
    QCOMPARE(sink.frames.front().seq, 1u);
  }

  // A link lost in the middle of a packet and back in the middle of another
  // (issue 16): the cut is skipped input and a gap, never a CRC error — once
  // the decoder is told of the break. Without it the two halves join into one
  // chunk whose CRC fails.
  void reconnectionMidPacketIsSkippedNotCrc() {
    StreamBuilder sb(6);
    sb.frames(400);
    // Packet boundaries (the byte after each delimiter).
    std::vector<size_t> starts{0};
    for (size_t i = 0; i < sb.bytes.size(); ++i)
      if (sb.bytes[i] == 0) starts.push_back(i + 1);
    const size_t cutA = starts[100] + 23;  // inside packet 100: the link drops
    auto decode = [&](size_t joinB, bool told) {
      RimuDecoder dec;
      CollectingSink sink;
      dec.feed(sb.bytes.data(), cutA, sink);
      if (told) dec.discontinuity();
      dec.feed(sb.bytes.data() + joinB, sb.bytes.size() - joinB, sink);
      dec.finish(sink);
      return std::make_pair(dec.stats(), sink.frames.size());
    };
    // Where the link comes back inside packet 200: an offset at which the
    // two halves happen to form valid COBS, so that an untold decoder counts
    // a CRC error (what the station showed before the fix).
    size_t joinB = 0;
    for (size_t k = 1; k < starts[201] - starts[200] - 1 && joinB == 0; ++k)
      if (decode(starts[200] + k, false).first.crc_errors == 1) joinB = starts[200] + k;
    QVERIFY2(joinB != 0, "no join offset gives a CRC error without discontinuity()");
    // Told of the break, at that offset and at every other one: no CRC error.
    for (size_t k = 1; k + 1 < starts[201] - starts[200]; ++k) {
      const auto [s, frames] = decode(starts[200] + k, true);
      QCOMPARE(s.crc_errors, uint64_t(0));
      QCOMPARE(s.skipped_bytes, uint64_t(23 + (starts[201] - starts[200] - k)));
      QCOMPARE(s.gaps, uint64_t(1));
      QCOMPARE(s.lost_packets, uint64_t(101));  // packets 100..200
      QCOMPARE(s.frames, uint64_t(frames));
      QVERIFY(s.frames > 290);
    }
  }

  void unterminatedLastPacketIsTruncated() {
    StreamBuilder sb(2);
    sb.frames(10);
    std::vector<uint8_t> cut(sb.bytes.begin(), sb.bytes.end() - 5);
    CollectingSink sink;
    const DecodeStats s = decodeAll(cut, sink);
    QCOMPARE(s.truncated, uint64_t(1));
    QCOMPARE(s.crc_errors, uint64_t(0));
    QCOMPARE(s.frames, uint64_t(9));
  }

  void framesBeforeDeviceInfoAreHeldBounded() {
    StreamBuilder sb(2);
    for (uint64_t i = 0; i < 20; ++i) sb.sensorFrame(i, i * 8000);
    sb.deviceInfo(20 * 8000);
    CollectingSink sink;
    RimuDecoder::Options opt;
    opt.max_held_packets = 15;
    const DecodeStats s = decodeAll(sb.bytes, sink, opt);
    QCOMPARE(s.frames, uint64_t(15));
    QCOMPARE(s.held_dropped, uint64_t(5));
    QCOMPARE(sink.frames.front().seq, 5u);  // oldest dropped first

    StreamBuilder never(2);
    for (uint64_t i = 0; i < 20; ++i) never.sensorFrame(i, i * 8000);
    CollectingSink none;
    RimuDecoder d;
    d.feed(never.bytes.data(), never.bytes.size(), none);
    d.finish(none);
    QCOMPARE(d.stats().frames, uint64_t(0));
    QCOMPARE(d.stats().held_dropped, uint64_t(20));
    QVERIFY(d.stats().first_problem.find("no DEVICE_INFO") != std::string::npos);
  }

  void unknownTypesAndVersionsAreSkipped() {
    StreamBuilder sb(1);
    sb.frames(3);
    sb.add([&](uint8_t* p, size_t c) {
      const uint8_t payload[3] = {1, 2, 3};
      return rimu_build_packet(p, c, 0x7E, sb.seq(), 0, payload, 3);
    });
    sb.add([&](uint8_t* p, size_t c) {
      size_t n = rimu_build_packet(p, c, RIMU_PKT_SENSOR_FRAME, sb.seq(), 0, nullptr, 0);
      p[0] = 2;  // a future protocol version, CRC recomputed
      rimu_put_u32(p + n - 4, rimu_crc32(p, n - 4));
      return n;
    });
    sb.frames(3);
    CollectingSink sink;
    const DecodeStats s = decodeAll(sb.bytes, sink);
    QCOMPARE(s.unknown_packets, uint64_t(2));
    QCOMPARE(s.frames, uint64_t(6));
    // An unknown type keeps the v1 header, so its seq counts; a packet of
    // another version is opaque, so its seq number shows up as one gap.
    QCOMPARE(s.gaps, uint64_t(1));
    QCOMPARE(s.lost_packets, uint64_t(1));
  }

  void sequenceGapsAndWrapAround() {
    StreamBuilder sb(1);
    sb.setSeq(0xFFFFFFFEu);
    sb.frames(5);  // seq ...FE, FF, 0, 1, 2, 3 (info + 5 frames)
    CollectingSink sink;
    DecodeStats s = decodeAll(sb.bytes, sink);
    QCOMPARE(s.gaps, uint64_t(0));
    QCOMPARE(s.frames, uint64_t(5));

    StreamBuilder g(1);
    g.frames(3);
    g.setSeq(g.seq() + 4);  // four packets lost
    g.sensorFrame(3, 24000);
    CollectingSink sink2;
    s = decodeAll(g.bytes, sink2);
    QCOMPARE(s.gaps, uint64_t(1));
    QCOMPARE(s.lost_packets, uint64_t(4));
  }

  void garbageOnlyIsBoundedAndEmitsNothing() {
    std::mt19937 rng(5);
    std::vector<uint8_t> g(4 << 20);
    for (auto& b : g) b = uint8_t(rng());
    CollectingSink sink;
    DecodeStats s = decodeAll(g, sink);
    QCOMPARE(s.frames, uint64_t(0));
    QCOMPARE(sink.infos.size(), size_t(0));
    QCOMPARE(s.skipped_bytes + s.crc_errors > 0, true);

    std::vector<uint8_t> noZero(3 << 20, 0x55);  // no delimiter at all
    RimuDecoder d;
    CollectingSink sink2;
    for (size_t i = 0; i < noZero.size(); i += 4096) d.feed(noZero.data() + i, 4096, sink2);
    d.finish(sink2);
    QCOMPARE(d.stats().skipped_bytes, uint64_t(noZero.size()));
    QCOMPARE(d.stats().truncated, uint64_t(0));
  }

  void freshBitsAndBoardErrors() {
    StreamBuilder sb(2);
    sb.deviceInfo(0);
    sb.sensorFrame(0, 0, RIMU_ST_GYR_FRESH | RIMU_ST_ACC_FRESH);  // no mag, no temp yet
    sb.sensorFrame(1, 8000, 0x0F);
    sb.sensorFrame(2, 16000, RIMU_ST_GYR_FRESH | RIMU_ST_ACC_FRESH);  // mag held
    sb.sensorFrame(3, 24000, RIMU_ST_ERROR);
    CollectingSink sink;
    const DecodeStats s = decodeAll(sb.bytes, sink);
    QCOMPARE(s.frames, uint64_t(4));
    QVERIFY(std::isnan(sink.frames[0].boards[0].mag_uT[0]));
    QVERIFY(std::isnan(sink.frames[0].boards[1].temp_degC));
    QVERIFY(!std::isnan(sink.frames[0].boards[0].gyr_radps[2]));
    QVERIFY(!std::isnan(sink.frames[1].boards[0].mag_uT[0]));
    QVERIFY(!sink.frames[2].boards[0].has(kMagFresh));
    QVERIFY(!std::isnan(sink.frames[2].boards[0].mag_uT[1]));
    QVERIFY(std::isnan(sink.frames[3].boards[1].gyr_radps[0]));
    QVERIFY(sink.frames[3].boards[1].has(kBoardError));
    QCOMPARE(s.invalid_samples, uint64_t(2));
  }

  void malformedPacketsAreNotEmitted() {
    StreamBuilder sb(3);
    sb.deviceInfo(0);
    sb.sensorFrame(0, 0);
    // a sensor frame with 2 boards while DEVICE_INFO says 3: valid CRC, inconsistent
    sb.add([&](uint8_t* p, size_t c) {
      rimu_board_raw b[2] = {};
      return rimu_build_sensor_frame(p, c, sb.seq(), 8000, b, 2);
    });
    // a payload length field that lies (CRC recomputed)
    sb.add([&](uint8_t* p, size_t c) {
      rimu_board_raw b[3] = {};
      size_t n = rimu_build_sensor_frame(p, c, sb.seq(), 16000, b, 3);
      rimu_put_u16(p + 2, 5);
      rimu_put_u32(p + n - 4, rimu_crc32(p, n - 4));
      return n;
    });
    sb.sensorFrame(3, 24000);
    CollectingSink sink;
    const DecodeStats s = decodeAll(sb.bytes, sink);
    QCOMPARE(s.frames, uint64_t(2));
    QCOMPARE(s.malformed, uint64_t(2));
    QCOMPARE(s.crc_errors, uint64_t(0));
    QVERIFY(s.first_problem.find("board count") != std::string::npos);
  }

  void ahrsAckEventAndCommands() {
    StreamBuilder sb(1);
    sb.deviceInfo(0);
    const float mag[3] = {20.5f, -1.25f, 40.0f};
    sb.add([&](uint8_t* p, size_t c) {
      return rimu_build_ahrs(p, c, sb.seq(), 1000, 123.5f, -2.25f, 1.5f, mag, 3);
    });
    const uint8_t data[4] = {9, 8, 7, 6};
    sb.add([&](uint8_t* p, size_t c) {
      return rimu_build_ack(p, c, sb.seq(), 2000, RIMU_CMD_READ_WEIGHTS, 77, RIMU_ACK_OK, data, 4);
    });
    sb.add([&](uint8_t* p, size_t c) {
      return rimu_build_event(p, c, sb.seq(), 3000, 1, "SD card full");
    });
    const uint8_t rate[4] = {0x48, 0xE8, 0x01, 0x00};  // 125000 mHz
    sb.add([&](uint8_t* p, size_t c) {
      return rimu_build_command(p, c, sb.seq(), 0, RIMU_CMD_SET_RATE, rate, 4);
    });
    CollectingSink sink;
    DecodeStats s = decodeAll(sb.bytes, sink);
    QCOMPARE(sink.ahrs.size(), size_t(1));
    QCOMPARE(sink.ahrs[0].heading_deg, 123.5);
    QCOMPARE(sink.ahrs[0].pitch_deg, -2.25);
    QCOMPARE(sink.ahrs[0].mag_uT[1], -1.25);
    QCOMPARE(sink.acks.size(), size_t(1));
    QCOMPARE(sink.acks[0].cmd_seq, 77u);
    QCOMPARE(sink.acks[0].data, std::vector<uint8_t>(data, data + 4));
    QCOMPARE(sink.events.size(), size_t(1));
    QCOMPARE(sink.events[0].text, std::string("SD card full"));
    QCOMPARE(s.unknown_packets, uint64_t(1));  // a command in a device stream

    RimuDecoder dev(RimuDecoder::Options{2048, true});
    std::vector<Command> cmds;
    dev.setCommandHandler([&](const Command& c) { cmds.push_back(c); });
    CollectingSink sink2;
    dev.feed(sb.bytes.data(), sb.bytes.size(), sink2);
    QCOMPARE(cmds.size(), size_t(1));
    QCOMPARE(cmds[0].type, uint8_t(RIMU_CMD_SET_RATE));
    QCOMPARE(cmds[0].args, std::vector<uint8_t>(rate, rate + 4));
  }

  void cobsHandlesLongZeroFreeRuns() {
    // An EVENT of 600 non-zero bytes crosses several 254-byte COBS blocks.
    std::string longText(600, 'x');
    longText[253] = 'y';
    StreamBuilder sb(1);
    sb.deviceInfo(0);
    sb.add([&](uint8_t* p, size_t c) {
      return rimu_build_event(p, c, sb.seq(), 1, 0, longText.c_str());
    });
    CollectingSink sink;
    const DecodeStats s = decodeAll(sb.bytes, sink);
    QCOMPARE(sink.events.size(), size_t(1));
    QCOMPARE(sink.events[0].text, longText);
    QCOMPARE(s.skipped_bytes, uint64_t(0));
  }
};

QTEST_APPLESS_MAIN(TestRimuDecoder)
#include "TestRimuDecoder.moc"
