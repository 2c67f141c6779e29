// SPDX-License-Identifier: GPL-3.0-or-later
// The virtual device on a real pseudo-terminal, through Qt SerialPort, as
// the station will use it: streaming, every command and its ACK, weight
// upload with read-back, microSD log download, restart behind a stable link.
#include <QElapsedTimer>
#include <QFileInfo>
#include <QProcess>
#include <QSerialPort>
#include <QTemporaryDir>
#include <QTest>
#include <random>

#include "CollectingSink.h"
#include "protocol/Crc32.h"
#include "protocol/RimuDecoder.h"

using namespace rimu;

namespace {
class Client {
 public:
  explicit Client(const QString& path) {
    port_.setPortName(path);
    ok_ = port_.open(QIODevice::ReadWrite);
    if (ok_) port_.setBaudRate(QSerialPort::Baud115200);
  }
  bool ok() const { return ok_; }
  QString error() const { return port_.errorString(); }

  void pump(int ms) {
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < ms) {
      if (port_.waitForReadyRead(20)) {
        const QByteArray b = port_.readAll();
        dec_.feed(reinterpret_cast<const uint8_t*>(b.constData()), size_t(b.size()), sink_);
      }
    }
  }
  // Sends a command and waits (up to 3 s) for its ACK.
  const Ack* command(uint8_t type, const std::vector<uint8_t>& args = {}) {
    uint8_t pkt[RIMU_MAX_PACKET], wire[RIMU_MAX_WIRE];
    const uint32_t seq = seq_++;
    const size_t n = rimu_build_command(pkt, sizeof pkt, seq, 0, type, args.data(), args.size());
    const size_t w = rimu_frame_packet(pkt, n, wire, sizeof wire);
    port_.write(reinterpret_cast<const char*>(wire), qint64(w));
    port_.waitForBytesWritten(1000);
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < 3000) {
      for (const Ack& a : sink_.acks)
        if (a.cmd_seq == seq && a.cmd_type == type) return &a;
      pump(20);
    }
    return nullptr;
  }
  test::CollectingSink sink_;
  RimuDecoder dec_;

 private:
  QSerialPort port_;
  bool ok_ = false;
  uint32_t seq_ = 100;
};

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
    c.pump(1500);
    QVERIFY(!c.sink_.infos.empty());
    QCOMPARE(c.sink_.infos.back().boards.size(), size_t(6));
    QVERIFY(c.sink_.infos.back().hasStim());
    const size_t before = c.sink_.frames.size();
    QVERIFY2(before > 80, qPrintable(QString::number(before)));  // ~125 frames/s
    QVERIFY(!c.sink_.stims.empty());
    QVERIFY(!c.sink_.ahrs.empty());

    const Ack* a = c.command(RIMU_CMD_STOP);
    QVERIFY(a && a->status == RIMU_ACK_OK);
    c.pump(300);
    const size_t stopped = c.sink_.frames.size();
    c.pump(1200);
    QCOMPARE(c.sink_.frames.size(), stopped);  // no frames while stopped...
    const size_t infos = c.sink_.infos.size();
    c.pump(1100);
    QVERIFY(c.sink_.infos.size() > infos);  // ...but DEVICE_INFO keeps coming
    QVERIFY(!(c.sink_.infos.back().flags & RIMU_INFO_STREAMING));

    a = c.command(RIMU_CMD_START);
    QVERIFY(a && a->status == RIMU_ACK_OK);
    c.pump(500);
    QVERIFY(c.sink_.frames.size() > stopped + 30);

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
    c.pump(300);
    QCOMPARE(c.sink_.infos.back().rate_hz, 250.0);
    const size_t f0 = c.sink_.frames.size();
    c.pump(1000);
    const size_t perSecond = c.sink_.frames.size() - f0;
    QVERIFY2(perSecond > 180 && perSecond < 320, qPrintable(QString::number(perSecond)));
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
    QVERIFY(sim.waitForFinished(5000));
    QCOMPARE(sim.exitCode(), 0);
    QVERIFY(!QFileInfo::exists(link));  // the link goes with its simulator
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
    QVERIFY(a.waitForFinished(5000));
    QCOMPARE(QFileInfo(link).symLinkTarget(), ptyB);  // ...and the old one left it alone
    Client c(link);
    QVERIFY(c.ok());
    c.pump(800);
    QVERIFY(c.sink_.frames.size() > 40);
    b.terminate();
    QVERIFY(b.waitForFinished(5000));
  }
};

QTEST_GUILESS_MAIN(TestPtyDevice)
#include "TestPtyDevice.moc"
