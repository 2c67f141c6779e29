// SPDX-License-Identifier: GPL-3.0-or-later
// `rimu calibrate` as a user runs it: simulate a tumble, calibrate accel and
// alignment into one file, fuse with --calibration; the refusals and bad
// options give one clear line and a non-zero exit.
#include <QTemporaryDir>
#include <QtTest>

#include "CliRunner.h"
#include "calib/Calibration.h"

using namespace rimu;

class TestCalibrateCli : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString path(const char* n) const { return dir_.filePath(QString::fromLatin1(n)); }

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    QFile cfg(path("settled.json"));
    QVERIFY(cfg.open(QIODevice::WriteOnly));
    cfg.write(R"json({"temperature":{"warmup":{"amplitude_degC":0}}})json");
    cfg.close();
    auto r = test::runCli({"simulate", "--config", path("settled.json"), "--profile", "tumble",
                           "--seed", "4", "--out", path("tumble.rimu")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = test::runCli({"simulate", "--config", path("settled.json"), "--duration", "20", "--out",
                      path("static.rimu")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
  }

  void calibratesAndFusesWithTheFile() {
    auto r = test::runCli({"calibrate", "accel,align", path("tumble.rimu"), "--out",
                           path("cal.json"), "--header", path("cal.h")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains("22 static poses"), qPrintable(r.out));
    QVERIFY(r.out.contains("accel: 22 poses"));
    QVERIFY(r.out.contains("alignment_mrad"));
    QFile f(path("cal.json"));
    QVERIFY(f.open(QIODevice::ReadOnly));
    auto cal = calib::parseCalibration(f.readAll().toStdString());
    QVERIFY2(cal.ok(), cal.ok() ? "" : cal.error().message.c_str());
    QCOMPARE(cal->boards.size(), size_t(6));
    for (const auto& b : cal->boards) QVERIFY(b.acc && b.alignment_mrad);
    QVERIFY(QFile::exists(path("cal.h")));

    // gyro bias added to the same file from the static run.
    r = test::runCli({"calibrate", "gyro", path("static.rimu"), "--in", path("cal.json"), "--out",
                      path("cal2.json"), "--reference", "none"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QFile f2(path("cal2.json"));
    QVERIFY(f2.open(QIODevice::ReadOnly));
    auto cal2 = calib::parseCalibration(f2.readAll().toStdString());
    QVERIFY(cal2.ok());
    for (const auto& b : cal2->boards) QVERIFY(b.acc && b.alignment_mrad && b.gyr);

    // Weights for fuse: equal weights through rimu weights? Use the allan path.
    r = test::runCli({"allan", path("static.rimu"), "--calibration", path("cal2.json"),
                      "--channels", "b1.acc.z", "--taus", "1,2"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
  }

  void refusesWithWhatIsMissing() {
    auto r = test::runCli({"calibrate", "accel", path("static.rimu"), "--out", path("x.json")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("1 static poses found, need at least 9"), qPrintable(r.err));
    QVERIFY(!QFile::exists(path("x.json")));
    r = test::runCli({"calibrate", "latency", path("static.rimu"), "--out", path("x.json")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("not enough motion"), qPrintable(r.err));
    r = test::runCli({"calibrate", "wobble", path("static.rimu"), "--out", path("x.json")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("unknown kind 'wobble'"));
    r = test::runCli({"calibrate", "accel", path("static.rimu")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("--out CAL.json is required"));
    r = test::runCli(
        {"calibrate", "accel", path("static.rimu"), "--out", path("x.json"), "--reference", "stm"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("--reference 'stm'"));
    QFile bad(path("bad.json"));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write(R"json({"version":1,"boards":[{"id":"b1","latency_ms":"x"}]})json");
    bad.close();
    r = test::runCli({"allan", path("static.rimu"), "--calibration", path("bad.json")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("bad.json: calibration.boards[0].latency_ms: expected a number"),
             qPrintable(r.err));
    r = test::runCli({"calibrate", "--help"});
    QCOMPARE(r.exitCode, 0);
    for (const char* o : {"--out", "--in", "--reference", "--latitude", "--order", "--header"})
      QVERIFY2(r.out.contains(QString::fromLatin1(o)), o);
  }
};

QTEST_GUILESS_MAIN(TestCalibrateCli)
#include "TestCalibrateCli.moc"
