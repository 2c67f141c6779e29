// SPDX-License-Identifier: GPL-3.0-or-later
// docs/examples/firmware_example.c, the example of docs/firmware.md, compiles as strict C99
// against core/protocol/rimu_protocol.h and a header from `rimu export --format c-header`, and
// does what the guide says when run on blobs from `rimu export --format blob`: accepts a good
// one (ACK status 0, same CRC as the header), refuses a damaged, short or foreign one with the
// reader's error code and keeps the compiled-in weights, fuses the six boards' gyro back to the
// body rate it was given, and frames a sensor frame with one delimiter.
#include <QDir>
#include <QFile>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include "CliRunner.h"
#include "protocol/rimu_protocol.h"

using rimu::test::runCli;
using rimu::test::runProgram;

class TestFirmwareExample : public QObject {
  Q_OBJECT

  QTemporaryDir dir_;
  QString cc_;
  QString path(const QString& f) const { return dir_.filePath(f); }
  static QString root() { return QDir(QStringLiteral(RIMU_TEST_DATA "/../..")).absolutePath(); }

  bool writeAll(const QString& p, const QByteArray& b) {
    QFile f(p);
    return f.open(QIODevice::WriteOnly) && f.write(b) == b.size();
  }
  QByteArray readAll(const QString& p) {
    QFile f(p);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
  }
  // The ACK status line and the two fusion lines are the same whatever blob was offered.
  void checkFusionAndFrame(const QString& out) {
    QVERIFY2(out.contains("fused gyro: 0.1000 -0.2001 0.2999 rad/s from 6 boards\n"),
             qPrintable(out));
    QVERIFY2(out.contains("fused gyro: 0.1000 -0.2001 0.2999 rad/s from 5 boards\n"),
             qPrintable(out));
    QVERIFY2(out.contains("sensor frame: 147 bytes, 149 on the wire, delimiter only at the end: "
                          "yes\n"),
             qPrintable(out));
  }

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    cc_ = QStandardPaths::findExecutable("cc");
    if (cc_.isEmpty()) QSKIP("no C compiler 'cc' on this machine");
    QCOMPARE(runCli({"weights", RIMU_TEST_DATA "/fusion/allan-cube.json", "--method",
                     "inverse-variance", "--out", path("w.json")})
                 .exitCode,
             0);
    QCOMPARE(
        runCli({"export", path("w.json"), "--format", "c-header", "--out", path("rimu_weights.h")})
            .exitCode,
        0);
    QCOMPARE(
        runCli({"export", path("w.json"), "--format", "blob", "--out", path("w.bin")}).exitCode, 0);
    // the exact command of docs/firmware.md
    QProcess p;
    p.setWorkingDirectory(dir_.path());
    p.start(cc_, {"-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic-errors", "-I",
                  root() + "/core/protocol", "-I", dir_.path(),
                  root() + "/docs/examples/firmware_example.c", "-o", path("firmware_example")});
    QVERIFY(p.waitForFinished(60000));
    QVERIFY2(p.exitCode() == 0, p.readAllStandardError().constData());
  }

  void acceptsTheExportedBlob() {
    const auto check = runCli({"check", path("w.bin")});
    QCOMPARE(check.exitCode, 0);
    // "w.bin: valid RIMW blob: 6 boards, CRC-32 0x13BA1159 (blob)": the same CRC on both sides
    const qsizetype at = check.out.indexOf("CRC-32 0x");
    QVERIFY(at > 0);
    const QString crc = check.out.mid(at + 7, 10);
    const auto r = runProgram(path("firmware_example"), {path("w.bin")});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.err.isEmpty());
    QVERIFY2(r.out.startsWith("weights: blob accepted, 6 boards, CRC-32 " + crc +
                              " (compiled-in header: " + crc + ")\n"),
             qPrintable(r.out));
    QVERIFY(r.out.contains("ack: status 0 for command 0x45 seq 7\n"));
    checkFusionAndFrame(r.out);
  }

  void refusesADamagedBlobAndKeepsTheCompiledInWeights() {
    const QByteArray good = readAll(path("w.bin"));
    QCOMPARE(good.size(), 232);
    QByteArray bad = good;
    bad[100] = char(bad[100] ^ 0x01);  // a weight bit: only the CRC can tell
    QVERIFY(writeAll(path("bad.bin"), bad));
    auto r = runProgram(path("firmware_example"), {path("bad.bin")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.out.startsWith("weights: blob refused: RIMU_WBLOB_ERR_CRC (9); keeping CRC-32 "),
             qPrintable(r.out));
    QVERIFY(r.out.contains("ack: status 2 for command 0x45 seq 7\n"));
    checkFusionAndFrame(r.out);

    QVERIFY(writeAll(path("short.bin"), good.left(20)));
    r = runProgram(path("firmware_example"), {path("short.bin")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.out.startsWith("weights: blob refused: RIMU_WBLOB_ERR_SHORT (2)"),
             qPrintable(r.out));

    QByteArray magic = good;
    magic[0] = 'X';
    QVERIFY(writeAll(path("magic.bin"), magic));
    r = runProgram(path("firmware_example"), {path("magic.bin")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.out.startsWith("weights: blob refused: RIMU_WBLOB_ERR_MAGIC (3)"),
             qPrintable(r.out));
  }

  void refusesAValidBlobForAnotherCube() {
    // a valid five-board blob (equal weights 0.2, built here with the header's CRC): `rimu check`
    // accepts it, the six-board firmware refuses it
    QByteArray blob("RIMW", 4);
    const char head[8] = {1, 0, 5, 0, 3, 0, 0, 0};
    blob.append(head, 8);
    uint8_t le[4];
    rimu_put_f32(le, 0.2f);
    for (int i = 0; i < 3 * 5 * 3; ++i) blob.append(reinterpret_cast<const char*>(le), 4);
    rimu_put_u32(
        le, rimu_crc32(reinterpret_cast<const uint8_t*>(blob.constData()), size_t(blob.size())));
    blob.append(reinterpret_cast<const char*>(le), 4);
    QCOMPARE(blob.size(), 16 + 36 * 5);
    QVERIFY(writeAll(path("w5.bin"), blob));
    const auto check = runCli({"check", path("w5.bin")});
    QVERIFY2(check.exitCode == 0, qPrintable(check.err));
    const auto r = runProgram(path("firmware_example"), {path("w5.bin")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.out.startsWith("weights: blob refused: 5 boards, this cube has 6; keeping CRC-32 "),
             qPrintable(r.out));
  }

  void reportsAMissingFile() {
    const auto r = runProgram(path("firmware_example"), {path("nope.bin")});
    QCOMPARE(r.exitCode, 2);
    QCOMPARE(r.err, "firmware_example: cannot open " + path("nope.bin") + "\n");
    QCOMPARE(runProgram(path("firmware_example"), {}).exitCode, 2);
  }
};

QTEST_GUILESS_MAIN(TestFirmwareExample)
#include "TestFirmwareExample.moc"
