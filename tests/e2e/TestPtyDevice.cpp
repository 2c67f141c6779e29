// SPDX-License-Identifier: GPL-3.0-or-later
// The virtual device on a real pseudo-terminal, through Qt SerialPort, as
// the station will use it: streaming, every command and its ACK, weight
// upload with read-back, microSD log download, restart behind a stable link.
#include <QElapsedTimer>
#include <QFileInfo>
#include <QProcess>
#include <QRegularExpression>
#include <QSerialPort>
#include <QTemporaryDir>
#include <QTest>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <functional>
#include <random>

#include "PtyClient.h"
#include "protocol/Crc32.h"
#include "protocol/RimuDecoder.h"

using namespace rimu;

namespace {
using Client = test::PtyClient<>;

std::vector<uint8_t> le32(uint32_t v) {
  return {uint8_t(v), uint8_t(v >> 8), uint8_t(v >> 16), uint8_t(v >> 24)};
}
}  // namespace

class TestPtyDevice : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

  bool startSim(QProcess& p, const QString& link, QString* ptyPath) {
    p.start(QStringLiteral(RIMU_CLI),
            {"simulate", "--pty", "--link", link, "--profile", "static", "--seed", "3"});
    if (!p.waitForStarted(5000) || !p.waitForReadyRead(10000)) return false;
    *ptyPath = QString::fromUtf8(p.readLine()).trimmed();
    return ptyPath->startsWith("/dev/pts/");
  }

 private slots:
  void streamsAndAnswersEveryCommand() {
    const QString link = dir_.filePath("cube");
    QProcess sim;
    QString pty;
    QVERIFY(startSim(sim, link, &pty));
    QCOMPARE(QFileInfo(link).symLinkTarget(), pty);

    Client c(link);
    QVERIFY2(c.ok(), qPrintable(c.error()));
    QVERIFY(c.pumpUntil([&] {
      return !c.sink_.infos.empty() && c.sink_.frames.size() > 80 && !c.sink_.stims.empty() &&
             !c.sink_.ahrs.empty();
    }));
    QCOMPARE(c.sink_.infos.back().boards.size(), size_t(6));
    QVERIFY(c.sink_.infos.back().hasStim());

    const Ack* a = c.command(RIMU_CMD_STOP);
    QVERIFY(a && a->status == RIMU_ACK_OK);
    const uint32_t stoppedAt = a->seq;
    // DEVICE_INFO keeps coming (once a second of device time)...
    QVERIFY(c.pumpUntil([&] { return Client::after(c.sink_.infos, stoppedAt) >= 2; }));
    QCOMPARE(Client::after(c.sink_.frames, stoppedAt), size_t(0));  // ...but no frame
    QVERIFY(!(c.sink_.infos.back().flags & RIMU_INFO_STREAMING));

    a = c.command(RIMU_CMD_START);
    QVERIFY(a && a->status == RIMU_ACK_OK);
    const uint32_t startedAt = a->seq;
    QVERIFY(c.pumpUntil([&] { return Client::after(c.sink_.frames, startedAt) > 30; }));

    std::vector<uint8_t> blob(900);
    std::mt19937 rng(9);
    for (auto& b : blob) b = uint8_t(rng());
    a = c.command(RIMU_CMD_UPLOAD_WEIGHTS, blob);
    QVERIFY(a && a->status == RIMU_ACK_OK);
    QCOMPARE(a->data, le32(crc32(blob.data(), blob.size())));
    a = c.command(RIMU_CMD_READ_WEIGHTS);
    QVERIFY(a && a->status == RIMU_ACK_OK);
    QCOMPARE(a->data, blob);

    a = c.command(RIMU_CMD_SET_RATE, le32(250000));
    QVERIFY(a && a->status == RIMU_ACK_OK);
    const uint32_t rateAt = a->seq;
    QVERIFY(c.pumpUntil([&] {
      return Client::after(c.sink_.infos, rateAt) >= 1 && Client::after(c.sink_.frames, rateAt) > 100;
    }));
    const auto info = std::find_if(c.sink_.infos.begin(), c.sink_.infos.end(),
                                   [&](const DeviceInfo& i) { return i.seq > rateAt; });
    QCOMPARE(info->rate_hz, 250.0);
    // The device's own clock says the rate: 4 ms between the frames that
    // follow (nothing is lost on a pty that is read: see the decoder's gaps).
    QCOMPARE(c.dec_.stats().gaps, uint64_t(0));
    int checked = 0;
    for (size_t i = 1; i < c.sink_.frames.size(); ++i) {
      const SensorFrame &p = c.sink_.frames[i - 1], &q = c.sink_.frames[i];
      if (p.seq <= info->seq) continue;
      QVERIFY2(q.t_us - p.t_us >= 3999 && q.t_us - p.t_us <= 4001,
               qPrintable(QString::number(q.t_us - p.t_us)));
      ++checked;
    }
    QVERIFY2(checked > 50, qPrintable(QString::number(checked)));
    a = c.command(RIMU_CMD_SET_RATE, le32(0));
    QVERIFY(a && a->status == RIMU_ACK_BAD_ARGUMENT);
    a = c.command(RIMU_CMD_SET_RATE, le32(125000));
    QVERIFY(a && a->status == RIMU_ACK_OK);

    a = c.command(RIMU_CMD_SET_CLOCK, {1, 2, 3, 4, 5, 6, 7, 8});
    QVERIFY(a && a->status == RIMU_ACK_OK && a->data.size() == 8);
    a = c.command(0x4F);
    QVERIFY(a && a->status == RIMU_ACK_UNSUPPORTED);
    a = c.command(RIMU_CMD_GET_INFO);
    QVERIFY(a && a->status == RIMU_ACK_OK);

    // Download the microSD log in 4000-byte pieces and decode it.
    a = c.command(RIMU_CMD_LIST_LOGS);
    QVERIFY(a && a->status == RIMU_ACK_OK);
    QCOMPARE(a->data.size(), size_t(2 + RIMU_LOG_ENTRY_SIZE));
    QCOMPARE(int(a->data[0]), 1);
    const uint32_t size = uint32_t(a->data[4]) | uint32_t(a->data[5]) << 8 |
                          uint32_t(a->data[6]) << 16 | uint32_t(a->data[7]) << 24;
    QVERIFY(size > 100000);
    std::vector<uint8_t> log;
    while (log.size() < size) {
      std::vector<uint8_t> args = {1, 0};
      for (uint8_t b : le32(uint32_t(log.size()))) args.push_back(b);
      args.push_back(0xA0);  // 4000
      args.push_back(0x0F);
      a = c.command(RIMU_CMD_READ_LOG, args);
      QVERIFY(a && a->status == RIMU_ACK_OK && a->data.size() > 4);
      log.insert(log.end(), a->data.begin() + 4, a->data.end());
    }
    QCOMPARE(log.size(), size_t(size));
    test::CollectingSink logSink;
    RimuDecoder logDec;
    logDec.feed(log.data(), log.size(), logSink);
    logDec.finish(logSink);
    QCOMPARE(logDec.stats().frames, uint64_t(1250));  // 10 s at 125 Hz
    QCOMPARE(logDec.stats().crc_errors + logDec.stats().gaps + logDec.stats().truncated,
             uint64_t(0));

    QCOMPARE(c.dec_.stats().crc_errors, uint64_t(0));
    sim.terminate();
    QVERIFY(sim.waitForFinished(30000));
    QCOMPARE(sim.exitCode(), 0);
    QVERIFY(!QFileInfo::exists(link));  // the link goes with its simulator
  }

  // Issue 16: a reader that joins while the device streams starts in the
  // middle of a packet: skipped bytes, never a CRC error.
  void joiningMidPacketCountsSkippedBytes() {
    const QString link = dir_.filePath("cube3");
    QProcess sim;
    QString pty;
    QVERIFY(startSim(sim, link, &pty));
    {  // a first reader takes 7 bytes (inside the first packet) and goes
      const int fd = ::open(pty.toLocal8Bit().constData(), O_RDONLY | O_NOCTTY);
      QVERIFY(fd >= 0);
      uint8_t head[7];
      size_t got = 0;
      while (got < sizeof head) {
        const ssize_t r = ::read(fd, head + got, sizeof head - got);
        QVERIFY(r > 0);
        got += size_t(r);
      }
      ::close(fd);
    }
    Client c(link);
    QVERIFY2(c.ok(), qPrintable(c.error()));
    QVERIFY(c.pumpUntil([&] { return c.sink_.frames.size() > 50; }));
    QCOMPARE(c.dec_.stats().crc_errors, uint64_t(0));
    QVERIFY(c.dec_.stats().skipped_bytes > 0);
    sim.terminate();
    QVERIFY(sim.waitForFinished(30000));
  }

  // Issue 16: a reader too slow for the stream loses whole packets, counted
  // as lost by the sequence counter, never a CRC error or a cut packet.
  void aSlowReaderLosesWholePackets() {
    const QString link = dir_.filePath("cube4");
    QProcess sim;
    // At x1: the FIFO holds 2.5 s of stream scaled by the speed, so the
    // drops start after ~700 packets (kernel buffer and FIFO) instead of
    // ~3100 at x8, which a loaded machine took more than 90 s to produce.
    sim.start(QStringLiteral(RIMU_CLI), {"simulate", "--pty", "--link", link, "--profile",
                                         "static", "--seed", "4"});
    QVERIFY(sim.waitForStarted(5000) && sim.waitForReadyRead(10000));
    QVERIFY(QString::fromUtf8(sim.readLine()).startsWith("/dev/pts/"));
    // Nobody reads (the pty keeps its slave open, so the kernel's buffer
    // fills first) until the device says its FIFO overflowed...
    // (the simulator says so when it starts dropping, then counts once a
    // second: wait until it has dropped at least 200 packets).
    QByteArray err;
    auto droppedSoFar = [&] {
      err += sim.readAllStandardError();
      const QRegularExpression count("(\\d+) packets dropped whole so far");
      qulonglong n = 0;
      for (auto it = count.globalMatch(QString::fromUtf8(err)); it.hasNext();)
        n = it.next().captured(1).toULongLong();
      return n;
    };
    QTRY_VERIFY_WITH_TIMEOUT(droppedSoFar() >= 200, 90000);
    QVERIFY(err.contains("dropping whole packets"));
    // ...then a reader takes everything, until the stream has gone on well
    // past the drop.
    Client c(link);
    QVERIFY2(c.ok(), qPrintable(c.error()));
    QVERIFY(c.pumpUntil([&] { return c.dec_.stats().gaps > 0 && c.sink_.frames.size() > 1000; }));
    const DecodeStats& s = c.dec_.stats();
    QCOMPARE(s.crc_errors, uint64_t(0));
    QCOMPARE(s.skipped_bytes, uint64_t(0));
    QVERIFY2(s.lost_packets >= 200, qPrintable(QString::number(s.lost_packets)));
    sim.terminate();
    QVERIFY(sim.waitForFinished(30000));
    err += sim.readAllStandardError();
    QVERIFY2(err.contains("dropped whole by a slow reader"), err.constData());
  }

  void linkSurvivesARestart() {
    const QString link = dir_.filePath("cube2");
    QProcess a, b;
    QString ptyA, ptyB;
    QVERIFY(startSim(a, link, &ptyA));
    QVERIFY(startSim(b, link, &ptyB));
    QVERIFY(ptyA != ptyB);
    QCOMPARE(QFileInfo(link).symLinkTarget(), ptyB);  // the newest owns the link
    a.terminate();
    QVERIFY(a.waitForFinished(30000));
    QCOMPARE(QFileInfo(link).symLinkTarget(), ptyB);  // ...and the old one left it alone
    Client c(link);
    QVERIFY(c.ok());
    QVERIFY(c.pumpUntil([&] { return c.sink_.frames.size() > 40; }));
    QCOMPARE(c.dec_.stats().crc_errors, uint64_t(0));
    b.terminate();
    QVERIFY(b.waitForFinished(30000));
  }
};

QTEST_GUILESS_MAIN(TestPtyDevice)
#include "TestPtyDevice.moc"
