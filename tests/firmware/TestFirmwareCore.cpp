// SPDX-License-Identifier: GPL-3.0-or-later
// The portable firmware core (firmware/core, C99) on the host, its output read
// by RIMU's own decoder: framing, every command and its ACK, weight upload and
// read-back, whole-packet drops on a slow link, the fused IMU against the
// host's fusion, and the QEMU port's sensor feed.
#include <QFile>
#include <QTest>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "FirmwareHarness.h"
#include "calib/Calibration.h"
#include "feed.h"
#include "fusion/Fuser.h"
#include "fusion/WeightFiles.h"
#include "protocol/Crc32.h"
#include "protocol/Stim300.h"

using namespace rimu;
using rimu::test::FirmwareHarness;
using rimu::test::le32;

namespace {

rimu_dev_config config(uint32_t baud = 0) {
  rimu_dev_config c;
  rimu_dev_default_config(&c, 6);
  c.link_baud = baud;
  return c;
}

}  // namespace

// CalibrationHeader.c: tests/data/firmware/rimu_calibration.h loaded into a device.
extern "C" unsigned rimu_test_load_calibration(rimu_dev* dev);

namespace {

// The simulator's DEVICE_INFO as the QEMU feed gets it: six boards, 125 Hz, a STIM300.
rimu_device_info feedInfo(const rimu_board_info* boards) {
  rimu_device_info info{};
  info.n_boards = 6;
  info.rate_mHz = 125000;
  info.flags = RIMU_INFO_HAS_STIM300;
  info.stim_acc_range_g = 10;
  info.boards = boards;
  return info;
}

std::vector<rimu_board_raw> randomSample(std::mt19937& rng, unsigned n);

// `ticks` frame ticks at 125 Hz from device time 0, each with a new random sample.
void runRandomTicks(FirmwareHarness& h, std::mt19937& rng, int ticks) {
  uint64_t t = 0;
  for (int i = 0; i < ticks; ++i, t += 8000) {
    auto s = randomSample(rng, 6);
    rimu_dev_set_sample(h.dev(), s.data(), 6);
    rimu_dev_poll(h.dev(), t);
    h.drain(t);
  }
}

std::vector<rimu_board_raw> randomSample(std::mt19937& rng, unsigned n) {
  std::uniform_int_distribution<int> v(-30000, 30000);
  std::vector<rimu_board_raw> s(n);
  for (auto& b : s) {
    for (int k = 0; k < 3; ++k) {
      b.gyr[k] = int16_t(v(rng));
      b.acc[k] = int16_t(v(rng));
      b.mag[k] = int16_t(v(rng));
    }
    b.temp = int16_t(v(rng));
    b.status = RIMU_ST_GYR_FRESH | RIMU_ST_ACC_FRESH | RIMU_ST_MAG_FRESH;
  }
  return s;
}

fusion::WeightTable randomTable(std::mt19937& rng, size_t n) {
  fusion::WeightTable t;
  std::uniform_real_distribution<double> u(0.2, 1.0);
  for (size_t b = 0; b < n; ++b) t.board_ids.push_back("b" + std::to_string(b + 1));
  for (auto& s : t.weights) {
    s.assign(n, {0, 0, 0});
    for (int k = 0; k < 3; ++k) {
      double sum = 0;
      for (size_t b = 0; b < n; ++b) sum += (s[b][size_t(k)] = u(rng));
      for (size_t b = 0; b < n; ++b) s[b][size_t(k)] /= sum;
    }
  }
  return t;
}

}  // namespace

class TestFirmwareCore : public QObject {
  Q_OBJECT

 private slots:
  void streamsFramesAtTheRateWithInfoEverySecond() {
    FirmwareHarness h(config());
    std::mt19937 rng(1);
    const auto s = randomSample(rng, 6);
    rimu_dev_set_sample(h.dev(), s.data(), 6);
    for (uint64_t t = 0; t <= 2000000; t += 1000) {
      rimu_dev_poll(h.dev(), t);
      h.drain(t);
    }
    const auto& st = h.dec.stats();
    QCOMPARE(st.crc_errors, uint64_t(0));
    QCOMPARE(st.gaps, uint64_t(0));
    QCOMPARE(st.skipped_bytes, uint64_t(0));
    QCOMPARE(st.unknown_packets, uint64_t(0));
    QCOMPARE(st.malformed, uint64_t(0));
    QCOMPARE(h.sink.frames.size(), size_t(251));  // 0 .. 2 s every 8 ms
    for (size_t i = 0; i < h.sink.frames.size(); ++i)
      QCOMPARE(h.sink.frames[i].t_us, uint64_t(i * 8000));
    QCOMPARE(h.sink.fused.size(), h.sink.frames.size());
    QVERIFY(h.sink.infos.size() >= 3);  // at start, then once a second
    QCOMPARE(h.sink.infos.front().rate_hz, 125.0);
    QCOMPARE(h.sink.infos.front().boards.size(), size_t(6));
    QCOMPARE(h.sink.infos.front().boards[0].gyr_mdps_per_lsb, double(8.75f));
    QVERIFY(h.sink.infos.front().flags & RIMU_INFO_STREAMING);
    QCOMPARE(h.sink.links.size(), h.sink.infos.size());
    QCOMPARE(h.sink.links.back().dropped_packets, 0u);
    // the registers as set, the "new" bits only in the first frame after a sample
    QCOMPARE(h.sink.frames[0].boards[2].status & 0x0F, int(s[2].status));
    QCOMPARE(h.sink.frames[1].boards[2].status & 0x0F, 0);
  }

  void answersEveryCommandOnce() {
    FirmwareHarness h(config());
    uint64_t t = 0;
    rimu_dev_poll(h.dev(), t);
    struct Case {
      uint8_t type;
      std::vector<uint8_t> args;
      uint8_t status;
    };
    const std::vector<Case> cases = {
        {RIMU_CMD_GET_INFO, {}, RIMU_ACK_OK},
        {RIMU_CMD_STOP, {}, RIMU_ACK_OK},
        {RIMU_CMD_START, {}, RIMU_ACK_OK},
        {RIMU_CMD_START, {1}, RIMU_ACK_BAD_ARGUMENT},
        {RIMU_CMD_SET_RATE, le32(250000), RIMU_ACK_OK},
        {RIMU_CMD_SET_RATE, le32(999), RIMU_ACK_BAD_ARGUMENT},
        {RIMU_CMD_SET_RATE, le32(2000001), RIMU_ACK_BAD_ARGUMENT},
        {RIMU_CMD_SET_RATE, {1, 2}, RIMU_ACK_BAD_ARGUMENT},
        {RIMU_CMD_SET_RANGE, {0xFF, 8, 0xF4, 0x01, 0}, RIMU_ACK_UNSUPPORTED},
        {RIMU_CMD_UPLOAD_WEIGHTS, {1, 2, 3}, RIMU_ACK_BAD_ARGUMENT},
        {RIMU_CMD_READ_WEIGHTS, {}, RIMU_ACK_OK},
        {RIMU_CMD_LIST_LOGS, {}, RIMU_ACK_UNSUPPORTED},
        {RIMU_CMD_READ_LOG, {0, 0, 0, 0, 0, 0, 100, 0}, RIMU_ACK_UNSUPPORTED},
        {RIMU_CMD_SET_CLOCK, {1, 2, 3, 4, 5, 6, 7, 0}, RIMU_ACK_OK},
        {RIMU_CMD_SET_CLOCK, {1}, RIMU_ACK_BAD_ARGUMENT},
        {0x4A, {}, RIMU_ACK_UNSUPPORTED},
        {0x7F, {9, 9}, RIMU_ACK_UNSUPPORTED},
    };
    std::vector<uint32_t> seqs;
    for (const Case& c : cases) {
      t += 1000;
      seqs.push_back(h.command(c.type, c.args, t));
      rimu_dev_poll(h.dev(), t);
      h.drain(t);
    }
    QCOMPARE(h.sink.acks.size(), cases.size());  // exactly one each
    for (size_t i = 0; i < cases.size(); ++i) {
      const Ack* a = h.ackFor(seqs[i]);
      QVERIFY2(a, qPrintable(QString("no ACK for case %1").arg(i)));
      QCOMPARE(a->cmd_type, cases[i].type);
      QCOMPARE(int(a->status), int(cases[i].status));
    }
    // SET_CLOCK answers with the device time the command arrived at
    const Ack* clk = h.ackFor(seqs[13]);
    QCOMPARE(clk->data.size(), size_t(8));
    uint64_t dt = 0;
    std::memcpy(&dt, clk->data.data(), 8);
    QCOMPARE(dt, uint64_t(14000));
    // SET_RATE: DEVICE_INFO with the new rate, then frames 4 ms apart
    const Ack* rateAckP = h.ackFor(seqs[4]);
    QVERIFY(rateAckP);
    const uint32_t rateAck = rateAckP->seq;
    bool sawInfo = false;
    for (const DeviceInfo& i : h.sink.infos)
      if (i.seq == rateAck + 1) sawInfo = i.rate_hz == 250.0;
    QVERIFY(sawInfo);
    const size_t before = h.sink.frames.size();
    for (int k = 0; k < 100; ++k) {
      t += 1000;
      rimu_dev_poll(h.dev(), t);
      h.drain(t);
    }
    QCOMPARE(h.sink.frames.size() - before, size_t(25));  // 100 ms at 250 Hz
    // the new period counts from the last tick at the old rate
    for (size_t i = 1; i < h.sink.frames.size(); ++i)
      if (h.sink.frames[i].seq > rateAck && h.sink.frames[i - 1].seq < rateAck) {
        QCOMPARE(h.sink.frames[i].t_us - h.sink.frames[i - 1].t_us, uint64_t(4000));
      }
    const auto& f = h.sink.frames;
    QCOMPARE(f.back().t_us - f[f.size() - 2].t_us, uint64_t(4000));
    // STOP: no frame follows, DEVICE_INFO still once a second
    const uint32_t stopSeq = h.command(RIMU_CMD_STOP, {}, t);
    rimu_dev_poll(h.dev(), t);
    h.drain(t);
    const size_t frames = h.sink.frames.size(), infos = h.sink.infos.size();
    for (int k = 0; k < 2000; ++k) {
      t += 1000;
      rimu_dev_poll(h.dev(), t);
      h.drain(t);
    }
    QVERIFY(h.ackFor(stopSeq));
    QCOMPARE(h.sink.frames.size(), frames);
    QVERIFY(h.sink.infos.size() >= infos + 2);
    QVERIFY(!(h.sink.infos.back().flags & RIMU_INFO_STREAMING));
    QCOMPARE(h.dec.stats().crc_errors, uint64_t(0));
  }

  void uploadsWeightsAndReadsThemBack() {
    FirmwareHarness h(config());
    std::mt19937 rng(2);
    auto blob = fusion::toBlob(randomTable(rng, 6));
    QVERIFY(blob);
    uint64_t t = 1000;
    auto roundTrip = [&](uint8_t type, const std::vector<uint8_t>& args) {
      const uint32_t s = h.command(type, args, t);
      rimu_dev_poll(h.dev(), t);
      h.drain(t);
      t += 1000;
      return h.ackFor(s);
    };
    const Ack* a = roundTrip(RIMU_CMD_UPLOAD_WEIGHTS, *blob);
    QVERIFY(a);
    QCOMPARE(int(a->status), int(RIMU_ACK_OK));
    QCOMPARE(a->data, le32(crc32(blob->data(), blob->size())));
    a = roundTrip(RIMU_CMD_READ_WEIGHTS, {});
    QCOMPARE(a->data, *blob);
    // the fused packets now say which table they used
    rimu_dev_poll(h.dev(), t);
    h.drain(t);
    QVERIFY(!h.sink.fused.empty());
    uint32_t crc;
    std::memcpy(&crc, blob->data() + blob->size() - 4, 4);
    QCOMPARE(h.sink.fused.back().weights_crc, crc);

    // a damaged blob, another cube's table: refused, the stored one kept
    auto bad = *blob;
    bad[20] ^= 0x01;
    QCOMPARE(int(roundTrip(RIMU_CMD_UPLOAD_WEIGHTS, bad)->status), int(RIMU_ACK_BAD_ARGUMENT));
    auto five = fusion::toBlob(randomTable(rng, 5));
    QCOMPARE(int(roundTrip(RIMU_CMD_UPLOAD_WEIGHTS, *five)->status), int(RIMU_ACK_BAD_ARGUMENT));
    QCOMPARE(roundTrip(RIMU_CMD_READ_WEIGHTS, {})->data, *blob);
  }

  // The device's float32 fusion against the host's (core/fusion, double),
  // without the consistency test and the lever arm (the device does neither):
  // per axis |device - host| <= 2^-20 * max_b |v_b| (the weights sum to 1).
  void fusedEqualsHostFusion() {
    FirmwareHarness h(config());
    std::mt19937 rng(3);
    const auto table = randomTable(rng, 6);
    auto blob = fusion::toBlob(table);
    h.command(RIMU_CMD_UPLOAD_WEIGHTS, *blob, 0);
    test::HostFusedSink host;
    auto fuser = test::hostFuserLikeTheDevice(blob->data(), blob->size(), &host);
    QVERIFY(fuser);
    runRandomTicks(h, rng, 400);
    for (const SensorFrame& f : h.sink.frames) fuser->onSensorFrame(f);
    fuser->finish();
    QCOMPARE(h.sink.fused.size(), size_t(400));
    QCOMPARE(host.out.size(), size_t(400));
    double worst = 0;
    for (size_t i = 0; i < host.out.size(); ++i) {
      const FusedSample& d = h.sink.fused[i].fused;
      const FusedSample& e = host.out[i];
      const SensorFrame& f = h.sink.frames[i];
      QCOMPARE(d.seq, e.seq);
      QCOMPARE(d.seq, f.seq);
      const QString why = test::fusedWithinFloatRounding(d, e, f, worst);
      QVERIFY2(why.isEmpty(), qPrintable(why));
    }
    qInfo("worst |device - host| / max|v_b|: %.3g (2^%.1f)", worst, std::log2(worst));
  }

  // The header `rimu calibrate --header` writes, compiled into the firmware
  // (firmware/core/rimu_calibration_load.h), calibrates the boards as the
  // host's calibration of the same JSON does (calib::Applier before the
  // fusion): the fused stream within the float32 bound above, and far from
  // the uncalibrated one.
  void calibrationHeaderCalibratesLikeTheHost() {
    auto readText = [](const QString& name) {
      QFile f(QStringLiteral(RIMU_TEST_DATA) + "/firmware/" + name);
      return f.open(QIODevice::ReadOnly) ? f.readAll().toStdString() : std::string();
    };
    auto cal = calib::parseCalibration(readText("calibration.json"));
    QVERIFY2(cal.ok(), cal.ok() ? "" : cal.error().message.c_str());
    // the compiled header is toCHeader's for the JSON (regenerate it if this fails)
    QCOMPARE(QString::fromStdString(calib::toCHeader(*cal)),
             QString::fromStdString(readText("rimu_calibration.h")));
    FirmwareHarness h(config());
    QCOMPARE(rimu_test_load_calibration(h.dev()), 6u);
    std::mt19937 rng(5);
    auto blob = fusion::toBlob(randomTable(rng, 6));
    h.command(RIMU_CMD_UPLOAD_WEIGHTS, *blob, 0);
    test::HostFusedSink host, plain;
    auto fuser = test::hostFuserLikeTheDevice(blob->data(), blob->size(), &host);
    auto uncalibrated = test::hostFuserLikeTheDevice(blob->data(), blob->size(), &plain);
    QVERIFY(fuser && uncalibrated);
    calib::Applier apply(*cal, fusion::Mounting::defaultCube(6), fuser.get());
    runRandomTicks(h, rng, 400);
    for (const SensorFrame& f : h.sink.frames) {
      apply.onSensorFrame(f);
      uncalibrated->onSensorFrame(f);
    }
    apply.finish();
    fuser->finish();
    uncalibrated->finish();
    QCOMPARE(h.sink.fused.size(), size_t(400));
    QCOMPARE(host.out.size(), size_t(400));
    double worst = 0, moved = 0;
    for (size_t i = 0; i < host.out.size(); ++i) {
      const FusedSample& d = h.sink.fused[i].fused;
      QCOMPARE(d.seq, host.out[i].seq);
      const QString why = test::fusedWithinFloatRounding(d, host.out[i], h.sink.frames[i], worst);
      QVERIFY2(why.isEmpty(), qPrintable(why));
      for (size_t k = 0; k < 3; ++k)
        moved = std::max(moved, std::abs(d.acc_mps2[k] - plain.out[i].acc_mps2[k]));
    }
    QVERIFY2(moved > 0.05, qPrintable(QString("calibration moved acc by %1 m/s^2 only").arg(moved)));
    qInfo("calibrated: worst |device - host| / max|v_b| %.3g; acc moved up to %.3f m/s^2", worst,
          moved);
  }

  // Every board sees the same body-frame vector (inverted through the host's
  // mounting, core/fusion/Mounting.h); one board does not answer and reads
  // garbage: the device leaves it out, renormalises, and still gets the vector.
  void leavesOutABoardThatDidNotAnswer() {
    FirmwareHarness h(config());
    std::mt19937 rng(7);
    h.command(RIMU_CMD_UPLOAD_WEIGHTS, *fusion::toBlob(randomTable(rng, 6)), 0);
    const auto m = fusion::Mounting::defaultCube(6);
    const int body[3][3] = {{1000, -2000, 3000}, {-4000, 500, 8192}, {700, -800, 900}};
    std::vector<rimu_board_raw> s(6);
    for (size_t b = 0; b < 6; ++b) {
      for (int k = 0; k < 3; ++k) {
        auto g = m.sensorAxisFor(b, k);
        auto mg = m.magAxisFor(b, k);
        QVERIFY(g && mg);
        s[b].gyr[g->first] = int16_t(g->second * body[0][k]);
        s[b].acc[g->first] = int16_t(g->second * body[1][k]);
        s[b].mag[mg->first] = int16_t(mg->second * body[2][k]);
      }
      s[b].status = 0x07;
    }
    s[2].status = RIMU_ST_ERROR;
    s[2].gyr[0] = s[2].acc[1] = s[2].mag[2] = 31000;
    s[4].status |= RIMU_ST_ACC_CLIP;  // its accelerometer at full scale: left out of acc only
    s[4].acc[0] = 32767;
    rimu_dev_set_sample(h.dev(), s.data(), 6);
    rimu_dev_poll(h.dev(), 0);
    h.drain(0);
    QCOMPARE(h.sink.fused.size(), size_t(1));
    const FusedSample& f = h.sink.fused[0].fused;
    const double kg = double(8.75f) * 1e-3 * M_PI / 180, ka = double(0.122f) * 1e-3 * 9.80665,
                 km = double(1.5f) * 0.1;
    for (int k = 0; k < 3; ++k) {
      QVERIFY(std::abs(f.gyr_radps[size_t(k)] - body[0][k] * kg) <= 1e-6 * std::abs(body[0][k] * kg));
      QVERIFY(std::abs(f.acc_mps2[size_t(k)] - body[1][k] * ka) <= 1e-6 * std::abs(body[1][k] * ka));
      QVERIFY(std::abs(f.mag_uT[size_t(k)] - body[2][k] * km) <= 1e-6 * std::abs(body[2][k] * km));
      QCOMPARE(f.used[0][size_t(k)], 0x3Bu);
      QCOMPARE(f.used[1][size_t(k)], 0x2Bu);
      QCOMPARE(f.used[2][size_t(k)], 0x3Bu);
    }
  }

  // A link slower than the stream: whole packets dropped and counted, every
  // packet that arrives intact, the host's count of lost packets equal to the
  // device's.
  void slowLinkDropsWholePacketsAndCountsThem() {
    FirmwareHarness h(config(115200));  // 11.5 kB/s for a ~28 kB/s stream
    std::mt19937 rng(4);
    uint64_t t = 0;
    for (; t <= 8000000; t += 2000) {  // 8 s: the FIFO and the 2 s of catching up fill first
      if (t % 8000 == 0) {
        const auto s = randomSample(rng, 6);
        rimu_dev_set_sample(h.dev(), s.data(), 6);
      }
      rimu_dev_poll(h.dev(), t);
      h.drain(t, 61);  // an odd size: packets leave in pieces
    }
    // stop, and let the FIFO drain: the LINK_STATS that follow count every drop
    h.command(RIMU_CMD_STOP, {}, t);
    for (const uint64_t end = t + 3000000; t < end; t += 1000) {
      rimu_dev_poll(h.dev(), t);
      h.drain(t, 61);
    }
    const auto& st = h.dec.stats();
    QCOMPARE(st.crc_errors, uint64_t(0));
    QCOMPARE(st.skipped_bytes, uint64_t(0));
    QCOMPARE(st.malformed, uint64_t(0));
    QVERIFY(st.gaps > 0);
    QVERIFY2(h.dev()->txq.dropped_packets > 20,
             qPrintable(QString("%1 packets dropped, %2 ticks skipped").arg(h.dev()->txq.dropped_packets).arg(h.dev()->ticks_skipped)));
    QVERIFY(h.sink.links.size() >= 2);
    const size_t last = h.sink.links.size() - 1;
    QCOMPARE(uint64_t(h.sink.links[last].dropped_packets - h.sink.links[0].dropped_packets),
             h.sink.lostAtLink[last] - h.sink.lostAtLink[0]);
    QCOMPARE(uint64_t(h.dev()->txq.dropped_packets), st.lost_packets);
    QCOMPARE(uint64_t(h.sink.links[last].dropped_packets), h.sink.lostAtLink[last]);
    // the budget: what left in 11 s is what 115200 bit/s carries (plus one burst)
    QVERIFY(h.bytes.size() <= size_t(11.0 * 11520) + RIMU_TXQ_BYTES);
  }

  // The device held up (a write blocked on a host that does not read): the
  // late ticks' frames are dropped whole and counted, not sent in a burst.
  void heldUpDeviceCountsTheFramesItCouldNotSend() {
    FirmwareHarness h(config());
    rimu_dev_poll(h.dev(), 0);
    h.drain(0);
    rimu_dev_poll(h.dev(), 3000000);  // three seconds later: 375 ticks due, 125 too late
    h.drain(3000000);
    rimu_dev_poll(h.dev(), 6000000);
    h.drain(6000000);
    rimu_dev_poll(h.dev(), 6008000);  // more frames: the host sees the last gap
    h.drain(6008000);
    QCOMPARE(h.dec.stats().crc_errors, uint64_t(0));
    QVERIFY(h.sink.frames.size() < 2 * 64 + 2);
    QCOMPARE(h.dec.stats().lost_packets, uint64_t(h.dev()->txq.dropped_packets));
    QVERIFY(h.dev()->txq.dropped_packets > 400);
    QCOMPARE(h.dec.stats().crc_errors, uint64_t(0));
  }

  void receiverSurvivesGarbage() {
    FirmwareHarness h(config());
    std::mt19937 rng(5);
    std::vector<uint8_t> junk(20000);
    for (auto& b : junk) b = uint8_t(rng());
    rimu_dev_rx(h.dev(), junk.data(), junk.size(), 10);
    std::vector<uint8_t> big(RIMU_MAX_WIRE + 100, 0x11);  // oversized chunk
    big.push_back(0);
    rimu_dev_rx(h.dev(), big.data(), big.size(), 20);
    // a command with one bit flipped: CRC error, not answered
    uint8_t pkt[64], wire[80];
    size_t n = rimu_build_command(pkt, sizeof pkt, 7, 0, RIMU_CMD_GET_INFO, nullptr, 0);
    pkt[9] ^= 0x10;
    size_t w = rimu_frame_packet(pkt, n, wire, sizeof wire);
    const uint32_t crcBefore = h.dev()->rx.crc_errors;
    rimu_dev_rx(h.dev(), wire, w, 30);
    QCOMPARE(h.dev()->rx.crc_errors, crcBefore + 1);
    const size_t acks = h.dev()->rx.packets;
    const uint32_t s = h.command(RIMU_CMD_GET_INFO, {}, 40);
    rimu_dev_poll(h.dev(), 40);
    h.drain(40);
    QVERIFY(h.ackFor(s));
    QVERIFY(h.dev()->rx.packets >= acks + 1);
    QVERIFY(h.dev()->rx.bad_chunks > 0);
  }

  // The QEMU port's feed: the simulator's DEVICE_INFO sets the boards'
  // sensitivities, its frames the registers, its STIM300 datagrams pass.
  void qemuFeedTakesTheSimulatorsStream() {
    FirmwareHarness h(config());
    rimu_feed feed;
    rimu_feed_init(&feed, h.dev());
    rimu_dev_config other;
    rimu_dev_default_config(&other, 6);
    for (unsigned b = 0; b < 6; ++b) {
      other.boards[b].gyr_fs_dps = 500;
      other.boards[b].gyr_mdps_per_lsb = 17.5f;
    }
    const rimu_device_info info = feedInfo(other.boards);
    std::vector<uint8_t> stream;
    uint8_t pkt[RIMU_MAX_PACKET], wire[RIMU_MAX_WIRE];
    auto add = [&](size_t n) {
      const size_t w = rimu_frame_packet(pkt, n, wire, sizeof wire);
      stream.insert(stream.end(), wire, wire + w);
    };
    add(rimu_build_device_info(pkt, sizeof pkt, 0, 0, &info));
    std::mt19937 rng(6);
    const auto s = randomSample(rng, 6);
    add(rimu_build_sensor_frame(pkt, sizeof pkt, 1, 8000, s.data(), 6));
    const uint8_t datagram[] = {0x93, 1, 2, 3, 4, 5};
    add(rimu_build_stim300(pkt, sizeof pkt, 2, 8000, datagram, sizeof datagram));
    rimu_feed_bytes(&feed, stream.data(), stream.size(), 5000);
    QCOMPARE(feed.infos, 1u);
    QCOMPARE(feed.samples, 1u);
    QCOMPARE(feed.stims, 1u);
    rimu_dev_poll(h.dev(), 6000);
    h.drain(6000);
    QVERIFY(!h.sink.infos.empty());
    QCOMPARE(h.sink.infos.back().boards[3].gyr_mdps_per_lsb, 17.5);
    QVERIFY(h.sink.infos.back().hasStim());
    QVERIFY(!h.sink.frames.empty());
    QCOMPARE(h.sink.frames.back().boards[4].gyr_radps[1],
             double(s[4].gyr[1]) * double(17.5f) * 1e-3 * M_PI / 180.0);
    QCOMPARE(h.dec.stats().crc_errors, uint64_t(0));
  }

  // The QEMU image's pull feed (semihosting): each frame tick takes the
  // simulator's next SENSOR_FRAME, whatever sizes the source's reads have;
  // late ticks made up take theirs one by one, a tick after a long stall
  // skips the frames in between; STIM300 datagrams pass at their own times;
  // at the end of the source the last registers stay, "new" bits clear.
  void qemuFeedPullsOneSamplePerTick() {
    struct Source {
      std::vector<uint8_t> bytes;
      size_t pos = 0, chunk = 7;
    } src;
    std::vector<std::vector<rimu_board_raw>> samples;
    {
      rimu_dev_config sim;
      rimu_dev_default_config(&sim, 6);
      const rimu_device_info info = feedInfo(sim.boards);
      uint8_t pkt[RIMU_MAX_PACKET], wire[RIMU_MAX_WIRE];
      auto add = [&](size_t n) {
        const size_t w = rimu_frame_packet(pkt, n, wire, sizeof wire);
        src.bytes.insert(src.bytes.end(), wire, wire + w);
      };
      add(rimu_build_device_info(pkt, sizeof pkt, 0, 0, &info));
      std::mt19937 rng(11);
      uint32_t seq = 1;
      for (int k = 0; k < 400; ++k) {
        const uint64_t t = 100000 + uint64_t(k) * 8000;  // the simulator's clock
        rimu::stim300::DatagramValues v{};
        v.counter = uint8_t(k);
        uint8_t datagram[64];
        const size_t dn = rimu::stim300::encodeDatagram(0x93, rimu::stim300::Config{}, v, datagram,
                                                        sizeof datagram);
        add(rimu_build_stim300(pkt, sizeof pkt, seq++, t - 3000, datagram, dn));
        samples.push_back(randomSample(rng, 6));
        for (auto& b : samples.back()) b.status = 0x0F;
        add(rimu_build_sensor_frame(pkt, sizeof pkt, seq++, t, samples.back().data(), 6));
      }
    }
    static rimu_feed feed;
    rimu_dev_config cfg = config();
    cfg.port.sample = [](void*, rimu_dev*, uint64_t t_us) { (void)rimu_feed_pull(&feed, t_us); };
    FirmwareHarness h(cfg);
    rimu_feed_init(&feed, h.dev());
    rimu_feed_source(
        &feed,
        [](void* ctx, uint8_t* buf, size_t max) -> size_t {
          auto* s = static_cast<Source*>(ctx);
          const size_t n = std::min({max, s->chunk, s->bytes.size() - s->pos});
          std::memcpy(buf, s->bytes.data() + s->pos, n);
          s->pos += n;
          s->chunk = s->chunk % 600 + 97;  // 7, 104, 201, ... bytes a read
          return n;
        },
        &src);
    // 10 ticks on time, then a poll 3 periods late (made up: 3 ticks), then
    // a stall of 2.5 s (ticks skipped), then the end of the source
    uint64_t t = 2000000;
    for (int k = 0; k < 10; ++k, t += 8000) {
      rimu_dev_poll(h.dev(), t);
      h.drain(t);
    }
    t += 2 * 8000;
    rimu_dev_poll(h.dev(), t);
    h.drain(t);
    QCOMPARE(h.sink.frames.size(), size_t(13));
    for (size_t k = 0; k < 13; ++k)
      for (int b = 0; b < 6; ++b)
        QCOMPARE(h.sink.frames[k].boards[b].gyr_radps[1],
                 double(samples[k][size_t(b)].gyr[1]) * double(h.dev()->cfg.boards[b].gyr_mdps_per_lsb) *
                     1e-3 * M_PI / 180.0);
    // STIM300: those sampled before the frame taken, at the simulator's times
    // moved onto the device clock (the first frame taken at device 2 s)
    QCOMPARE(h.sink.stims.size(), size_t(13));
    for (size_t k = 1; k < 13; ++k) {
      QCOMPARE(int(h.sink.stims[k].counter), int(k));
      QCOMPARE(h.sink.stims[k].t_s, (2000000.0 + 8000.0 * double(k) - 3000.0) * 1e-6);
    }
    t += 2500000;  // a stall: ticks more than 2 s late are skipped
    for (int k = 0; k < 3; ++k, t += 8000) {
      rimu_dev_poll(h.dev(), t);
      h.drain(t);
    }
    QVERIFY(h.sink.frames[13].t_us - h.sink.frames[12].t_us > 400000);  // ticks skipped
    for (size_t i = 13; i < h.sink.frames.size(); ++i) {
      const SensorFrame& f = h.sink.frames[i];
      const size_t k = size_t((f.t_us - 2000000) / 8000);  // the feed's frame for this instant
      QVERIFY(k < samples.size());
      QCOMPARE(f.boards[2].gyr_radps[0], double(samples[k][2].gyr[0]) *
                                             double(h.dev()->cfg.boards[2].gyr_mdps_per_lsb) *
                                             1e-3 * M_PI / 180.0);
    }
    // the end of the source: the last sample stays, "new" bits clear
    for (int k = 0; k < 500; ++k, t += 8000) {
      rimu_dev_poll(h.dev(), t);
      h.drain(t);
    }
    QVERIFY(feed.ended);
    QCOMPARE(feed.samples, 400u);
    QCOMPARE(feed.rejected, 0u);
    const SensorFrame& last = h.sink.frames.back();
    QCOMPARE(last.boards[5].status & 0x0F, 0);
    QCOMPARE(h.dec.stats().crc_errors, uint64_t(0));
  }
};

QTEST_GUILESS_MAIN(TestFirmwareCore)
#include "TestFirmwareCore.moc"
