// SPDX-License-Identifier: GPL-3.0-or-later
// The firmware on an emulated Cortex-M4 (QEMU netduinoplus2, firmware/qemu/run)
// against the command line and the station's serial code: `rimu record` gets
// every frame at the rate with zero CRC errors, each carrying the simulator's
// next sample, SET_RATE changes it, a weight
// table uploaded by `rimu record --weights` reads back identical, the
// device's fused stream equals the host's fusion of the same raw frames to
// float32 rounding, and a deliberately slow reader makes the device drop
// whole packets and count them, never a CRC error.
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <map>

#include "CliRunner.h"
#include "FirmwareHarness.h"
#include "PtyClient.h"
#include "fusion/Fuser.h"
#include "fusion/WeightFiles.h"

using namespace rimu;
using rimu::test::FirmwareSink;
using rimu::test::le32;

namespace {

struct Decoded {
  FirmwareSink sink;
  RimuDecoder dec;
};

// Decodes a recording (a session's stream.rimu) into `d`.
bool decodeFile(const QString& path, Decoded& d) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return false;
  const QByteArray b = f.readAll();
  d.sink.dec = &d.dec;
  d.dec.feed(reinterpret_cast<const uint8_t*>(b.constData()), size_t(b.size()), d.sink);
  d.dec.finish(d.sink);
  return true;
}

}  // namespace

class TestFirmwareQemu : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QProcess device_;
  QString link_;
  QByteArray blob_;
  QString weightsJson_;

  // `rimu record` on the device for `seconds`, with more options; the session's stream.
  QString record(const QString& name, double seconds, const QStringList& more = {}) {
    const QString out = dir_.filePath(name);
    const auto r = test::runCli(QStringList{"record", "--port", link_, "--out", out, "--duration",
                                            QString::number(seconds), "--quiet"} +
                                more);
    if (r.exitCode != 0) {
      qWarning("rimu record: exit %d: %s", r.exitCode, qPrintable(r.err));
      return {};
    }
    return out + "/stream.rimu";
  }

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    link_ = dir_.filePath("rimu-fw");
    device_.setProcessChannelMode(QProcess::SeparateChannels);
    device_.start(QStringLiteral(RIMU_QEMU_RUN),
                  {link_, "--build", QStringLiteral(RIMU_BUILD_DIR), "--", "--seed", "3"});
    QVERIFY(device_.waitForStarted(5000));
    QVERIFY2(device_.waitForReadyRead(60000), qPrintable(device_.readAllStandardError()));
    const QString pty = QString::fromUtf8(device_.readLine()).trimmed();
    QVERIFY2(pty.startsWith("/dev/pts/"), qPrintable(pty + device_.readAllStandardError()));
    QCOMPARE(QFileInfo(link_).symLinkTarget(), pty);
    // the device is up when its frames carry the feed's first sample
    {
      test::PtyClient<> c(link_, true);
      QVERIFY2(c.ok(), qPrintable(c.error()));
      QVERIFY(c.pumpUntil([&] {
        return !c.sink_.frames.empty() && !(c.sink_.frames.back().boards[0].status & RIMU_ST_ERROR);
      }));
    }

    // the weight table of docs/firmware.md's example
    weightsJson_ = dir_.filePath("w.json");
    const QString bin = dir_.filePath("w.bin");
    auto r = test::runCli({"weights", QStringLiteral(RIMU_TEST_DATA) + "/fusion/allan-cube.json",
                           "--method", "inverse-variance", "--out", weightsJson_});
    QCOMPARE(r.exitCode, 0);
    r = test::runCli({"export", weightsJson_, "--format", "blob", "--out", bin});
    QCOMPARE(r.exitCode, 0);
    QFile f(bin);
    QVERIFY(f.open(QIODevice::ReadOnly));
    blob_ = f.readAll();
    QCOMPARE(blob_.size(), 232);
  }

  void cleanupTestCase() {
    if (device_.state() != QProcess::NotRunning) {
      device_.terminate();  // the script stops QEMU and the feed and removes the link
      QVERIFY(device_.waitForFinished(20000));
    }
    QVERIFY(!QFileInfo::exists(link_));
  }

  // Upload from the command line (rimu record --weights verifies the read-back
  // itself), then read it back again here, through Qt SerialPort.
  void weightTableReadsBackIdentical() {
    QVERIFY(!record("upload", 2, {"--weights", dir_.filePath("w.bin")}).isEmpty());
    test::PtyClient<> c(link_, true);
    QVERIFY2(c.ok(), qPrintable(c.error()));
    const Ack* a = c.command(RIMU_CMD_READ_WEIGHTS);
    QVERIFY(a);
    QCOMPARE(int(a->status), int(RIMU_ACK_OK));
    QCOMPARE(QByteArray(reinterpret_cast<const char*>(a->data.data()), qsizetype(a->data.size())),
             blob_);
    // and a damaged table is refused, the stored one kept
    QByteArray damaged = blob_;
    damaged[40] = char(damaged[40] ^ 0x04);
    const std::vector<uint8_t> bad(damaged.begin(), damaged.end());
    a = c.command(RIMU_CMD_UPLOAD_WEIGHTS, bad);
    QVERIFY(a);
    QCOMPARE(int(a->status), int(RIMU_ACK_BAD_ARGUMENT));
    a = c.command(RIMU_CMD_READ_WEIGHTS);
    QCOMPARE(a->data.size(), size_t(blob_.size()));
    QCOMPARE(c.dec_.stats().crc_errors, uint64_t(0));
  }

  // Ten seconds: every frame at 125 Hz, no CRC error, no gap; the fused
  // stream against the host's fusion of the same raw frames with the same
  // table: |device - host| <= 2^-20 max_b |v_b| per axis (float32 rounding).
  void recordsEveryFrameAndFusesLikeTheHost() {
    const QString stream = record("ten", 10, {"--rate", "125", "--weights", dir_.filePath("w.bin")});
    QVERIFY(!stream.isEmpty());
    Decoded d;
    QVERIFY(decodeFile(stream, d));
    const DecodeStats& st = d.dec.stats();
    QCOMPARE(st.crc_errors, uint64_t(0));
    QCOMPARE(st.gaps, uint64_t(0));
    QCOMPARE(st.malformed, uint64_t(0));
    QCOMPARE(st.unknown_packets, uint64_t(0));
    const auto& fr = d.sink.frames;
    QVERIFY2(fr.size() >= 1150, qPrintable(QString::number(fr.size())));  // 10 s less connecting
    for (size_t i = 1; i < fr.size(); ++i)
      QVERIFY2(fr[i].t_us - fr[i - 1].t_us == 8000,
               qPrintable(QString("frame %1: %2 us after the one before").arg(i).arg(
                   fr[i].t_us - fr[i - 1].t_us)));
    QVERIFY(!d.sink.infos.empty());
    QCOMPARE(d.sink.infos.back().rate_hz, 125.0);
    for (const SensorFrame& f : fr)
      for (int b = 0; b < f.n_boards; ++b) QVERIFY(!(f.boards[b].status & RIMU_ST_ERROR));
    // Every frame carries the simulator's next sample (the device reads its
    // feed one sample per frame tick, docs/firmware.md section 7). The feed,
    // `rimu simulate --seed 3` as initTestCase starts it, made again here
    // into a file; the recording's first frame found in it (the device has
    // been sampling since it booted); from there the recording's frame k is
    // the feed's frame o + k: every board's registers and "new" bits. The
    // host shows a magnetometer or temperature value only from its first
    // "new" sample on (docs/protocol.md section 3), so those are compared
    // where the recording has one.
    {
      const QString feedFile = dir_.filePath("feed.rimu");
      const auto r = test::runCli({"simulate", "--seed", "3", "--duration", "900", "--out", feedFile});
      QCOMPARE(r.exitCode, 0);
      Decoded feed;
      QVERIFY(decodeFile(feedFile, feed));
      const auto& sf = feed.sink.frames;
      auto same = [](double dev, double sim, bool held) {
        return dev == sim || (held && std::isnan(dev));
      };
      auto sameSample = [&](const SensorFrame& dev, const SensorFrame& sim, bool imuOnly) {
        if (dev.n_boards != sim.n_boards) return false;
        for (int b = 0; b < dev.n_boards; ++b) {
          const BoardSample &x = dev.boards[size_t(b)], &y = sim.boards[size_t(b)];
          for (size_t k = 0; k < 3; ++k) {
            if (x.gyr_radps[k] != y.gyr_radps[k] || x.acc_mps2[k] != y.acc_mps2[k]) return false;
            if (!imuOnly && !same(x.mag_uT[k], y.mag_uT[k], true)) return false;
          }
          if (!imuOnly && (!same(x.temp_degC, y.temp_degC, true) || x.status != y.status))
            return false;
        }
        return true;
      };
      size_t o = 0;
      while (o < sf.size() && !sameSample(fr[0], sf[o], true)) ++o;
      QVERIFY2(o + fr.size() <= sf.size(),
               qPrintable(QString("the recording's first frame (device time %1 us) is not among "
                                  "the feed's first 900 s (found at %2 of %3)")
                              .arg(fr[0].t_us).arg(o).arg(sf.size())));
      for (size_t k = 0; k < fr.size(); ++k)
        QVERIFY2(sameSample(fr[k], sf[o + k], false),
                 qPrintable(QString("recording frame %1 (seq %2) is not the feed's frame %3: "
                                    "gyro x %4 against %5 rad/s, status %6 against %7")
                                .arg(k).arg(fr[k].seq).arg(o + k)
                                .arg(fr[k].boards[0].gyr_radps[0]).arg(sf[o + k].boards[0].gyr_radps[0])
                                .arg(fr[k].boards[0].status).arg(sf[o + k].boards[0].status)));
      // the STIM300 datagrams pass through in the feed's order, none left out
      const auto& ds = d.sink.stims;
      const auto& fs = feed.sink.stims;
      QVERIFY(ds.size() + 2 >= fr.size());
      size_t so = 0;
      while (so < fs.size() && !(fs[so].counter == ds[0].counter && fs[so].gyr == ds[0].gyr)) ++so;
      QVERIFY(so + ds.size() <= fs.size());
      for (size_t k = 0; k < ds.size(); ++k) {
        QCOMPARE(ds[k].counter, fs[so + k].counter);
        QVERIFY(ds[k].gyr == fs[so + k].gyr);
      }
      qInfo("%zu frames, each the feed's next (from its frame %zu); %zu STIM300 datagrams in order",
            fr.size(), o, ds.size());
    }

    // the device's fusion, with the uploaded table
    uint32_t crc;
    std::memcpy(&crc, blob_.constData() + blob_.size() - 4, 4);
    test::HostFusedSink host;
    auto fuser = test::hostFuserLikeTheDevice(reinterpret_cast<const uint8_t*>(blob_.constData()),
                                              size_t(blob_.size()), &host);
    QVERIFY(fuser);
    for (const SensorFrame& f : fr) fuser->onSensorFrame(f);
    fuser->finish();
    std::map<uint32_t, const FusedSample*> bySeq;
    // from the upload on (record --weights, at connecting), every FUSED used the table
    bool uploaded = false;
    for (const DeviceFused& x : d.sink.fused) {
      uploaded = uploaded || x.weights_crc == crc;
      if (!uploaded) continue;
      QCOMPARE(x.weights_crc, crc);
      bySeq[x.fused.seq] = &x.fused;
    }
    // (the upload takes its time: the device reads the host's bytes one by one,
    // docs/firmware.md section 7)
    QVERIFY2(bySeq.size() >= 500,
             qPrintable(QString("%1 of %2 FUSED with the table").arg(bySeq.size()).arg(d.sink.fused.size())));
    QCOMPARE(host.out.size(), fr.size());
    // The host shows a board's value only after its first "new" sample in the
    // recording (docs/protocol.md section 3); the device holds the registers
    // it has. Compared from the first frame on which every board and sensor
    // has had one.
    double worst = 0;
    size_t compared = 0, first = fr.size();
    {
      uint32_t seen = 0;
      for (size_t i = 0; i < fr.size() && first == fr.size(); ++i) {
        for (int b = 0; b < fr[i].n_boards; ++b)
          seen |= uint32_t(fr[i].boards[b].status & 0x07) << (3 * b);
        if (seen == (1u << (3 * fr[i].n_boards)) - 1) first = i;
      }
    }
    QVERIFY2(first < fr.size() / 2, qPrintable(QString("first complete frame %1").arg(first)));
    for (size_t i = first; i < host.out.size(); ++i) {
      const auto it = bySeq.find(host.out[i].seq);
      if (it == bySeq.end()) continue;  // before the upload, or after the end of the recording
      ++compared;
      const QString why = test::fusedWithinFloatRounding(*it->second, host.out[i], fr[i], worst);
      QVERIFY2(why.isEmpty(), qPrintable(why));
    }
    QVERIFY(compared >= bySeq.size() - first - 2);
    qInfo("%zu fused frames compared; worst |device - host| / max|v_b| = %.3g", compared, worst);
  }

  void setRateChangesTheFrameRate() {
    const QString stream = record("rate250", 6, {"--rate", "250"});
    QVERIFY(!stream.isEmpty());
    Decoded d;
    QVERIFY(decodeFile(stream, d));
    QCOMPARE(d.dec.stats().crc_errors, uint64_t(0));
    QCOMPARE(d.sink.infos.back().rate_hz, 250.0);
    // the frames after the DEVICE_INFO that announced the rate: 4 ms apart
    uint32_t from = 0;
    for (const DeviceInfo& i : d.sink.infos)
      if (i.rate_hz == 250.0) {
        from = i.seq;
        break;
      }
    // Every frame on the 4 ms grid. At 250 Hz the emulated device writes 60 kB/s
    // byte by byte through QEMU, which a loaded host does not always keep up
    // with: a frame that is missing was dropped whole and counted (seq gap),
    // never sent at another rate.
    size_t n = 0, apart = 0;
    const SensorFrame* prev = nullptr;
    for (const SensorFrame& f : d.sink.frames) {
      if (f.seq < from) continue;
      if (prev) {
        const uint64_t dt = f.t_us - prev->t_us;
        QVERIFY2(dt % 4000 == 0,
                 qPrintable(QString("frame seq %1 at %2 us, %3 us after seq %4 (rate 250 from seq %5)")
                                .arg(f.seq).arg(f.t_us).arg(dt).arg(prev->seq).arg(from)));
        apart += dt == 4000 ? 1 : 0;
      }
      prev = &f;
      ++n;
    }
    QVERIFY2(n >= 500, qPrintable(QString::number(n)));  // > 2 s at 250 Hz
    QVERIFY2(apart * 10 >= n * 9, qPrintable(QString("%1 of %2 frames 4 ms apart").arg(apart).arg(n)));
    QCOMPARE(d.dec.stats().lost_packets == 0, apart + 1 == n);
    qInfo("250 Hz: %zu frames, %zu of the steps 4 ms, %llu packets lost", n, apart,
          static_cast<unsigned long long>(d.dec.stats().lost_packets));
    QVERIFY(!record("rate125", 1, {"--rate", "125"}).isEmpty());
  }

  // A reader that takes 3 kB/s of a ~30 kB/s stream for 8 s: QEMU's USART
  // write blocks the emulated device while the pty is full, the device
  // finds its frame ticks late and drops their packets whole, counting them
  // in LINK_STATS. The host sees gaps, never a CRC error, and counts as many
  // lost packets as the device says it dropped.
  void slowReaderGetsWholePacketsAndTheDropCount() {
    const int fd = ::open(QFile::encodeName(link_).constData(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    QVERIFY(fd >= 0);
    // What the pty still holds from before this reader (QEMU writes into it
    // until it notices the last reader has gone) is not this stream: dropped.
    QCOMPARE(::tcflush(fd, TCIFLUSH), 0);
    FirmwareSink sink;
    RimuDecoder dec;
    sink.dec = &dec;
    std::vector<uint8_t> buf(65536);
    auto readSome = [&](size_t max) {
      const ssize_t r = ::read(fd, buf.data(), max);
      if (r > 0) dec.feed(buf.data(), size_t(r), sink);
    };
    // START: the device may have been stopped by nothing, but say it anyway
    uint8_t pkt[64], wire[80];
    const size_t n = rimu_build_command(pkt, sizeof pkt, 1, 0, RIMU_CMD_START, nullptr, 0);
    const size_t w = rimu_frame_packet(pkt, n, wire, sizeof wire);
    QCOMPARE(::write(fd, wire, w), ssize_t(w));
    // First read at full speed for two seconds of device time: QEMU treats
    // the pty as unconnected until its next check (about a second after the
    // last reader left) and meanwhile drops what does not fit; a reader that
    // is slow from the first byte would see that as damaged packets.
    QElapsedTimer fast;
    fast.start();
    while (fast.elapsed() < 20000 &&
           (sink.frames.size() < 2 || sink.frames.back().t_us - sink.frames.front().t_us < 2000000)) {
      pollfd p{fd, POLLIN, 0};
      ::poll(&p, 1, 50);
      readSome(buf.size());
    }
    QElapsedTimer clock;
    clock.start();
    // The slow phase: 300 bytes every 100 ms for 8 s, paced by the clock (the
    // reader is slow on purpose; nothing is waited for).
    for (qint64 slot = 1; slot <= 80; ++slot) {
      const qint64 wait = slot * 100 - clock.elapsed();
      if (wait > 0) ::poll(nullptr, 0, int(wait));
      readSome(300);
    }
    // then fast, until a LINK_STATS reports what was dropped
    QElapsedTimer t;
    t.start();
    const size_t linksBefore = sink.links.size();
    while (t.elapsed() < 20000 &&
           (sink.links.size() < linksBefore + 2 || sink.links.back().dropped_packets == 0)) {
      pollfd p{fd, POLLIN, 0};
      ::poll(&p, 1, 50);
      readSome(buf.size());
    }
    ::close(fd);
    const DecodeStats& st = dec.stats();
    QCOMPARE(st.crc_errors, uint64_t(0));
    QCOMPARE(st.malformed, uint64_t(0));
    QVERIFY2(st.gaps > 0 && sink.links.size() >= 2,
             qPrintable(QString("%1 frames, %2 gaps, %3 LINK_STATS, %4 ACKs")
                            .arg(sink.frames.size()).arg(st.gaps).arg(sink.links.size())
                            .arg(sink.acks.size())));
    const size_t last = sink.links.size() - 1;
    QVERIFY(sink.links[last].dropped_packets > sink.links[0].dropped_packets);
    QCOMPARE(uint64_t(sink.links[last].dropped_packets - sink.links[0].dropped_packets),
             sink.lostAtLink[last] - sink.lostAtLink[0]);
    qInfo("slow reader: %llu packets lost, device counted %u; %llu bytes skipped at the start",
          static_cast<unsigned long long>(st.lost_packets),
          sink.links[last].dropped_packets - sink.links[0].dropped_packets,
          static_cast<unsigned long long>(st.skipped_bytes));
  }
};

QTEST_GUILESS_MAIN(TestFirmwareQemu)
#include "TestFirmwareQemu.moc"
