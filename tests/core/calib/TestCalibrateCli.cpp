// SPDX-License-Identifier: GPL-3.0-or-later
// `rimu calibrate` as a user runs it: simulate a tumble, calibrate accel and
// alignment into one file, fuse with --calibration; the refusals and bad
// options give one clear line and a non-zero exit.
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "CliRunner.h"
#include "calib/Calibration.h"

using namespace rimu;

class TestCalibrateCli : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString path(const char* n) const { return dir_.filePath(QString::fromLatin1(n)); }
  // A calibration file the CLI wrote, parsed.
  static Result<calib::Calibration> readCal(const QString& file) {
    QFile f(file);
    if (!f.open(QIODevice::ReadOnly)) return Error{"cannot open " + file.toStdString()};
    return calib::parseCalibration(f.readAll().toStdString());
  }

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

  // Issue #10 "done means", as a user runs it: tumble -> calibrate
  // accel,align -> a static run fused with --calibration agrees with the
  // STIM300 within 1 mg mean on every body axis (tens of mg without).
  void fusedStaticAgreesWithStimWithinOneMg() {
    auto r = test::runCli({"calibrate", "accel,align", path("tumble.rimu"), "--out",
                           path("done.json")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = test::runCli({"simulate", "--config", path("settled.json"), "--duration", "40", "--seed",
                      "8", "--out", path("static40.rimu")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = test::runCli({"allan", path("static40.rimu"), "--json", path("allan.json")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = test::runCli({"weights", path("allan.json"), "--method", "equal", "--out", path("w.json")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    // The mean of "fused - STIM300" rows acc.x/y/z, in m/s^2.
    auto accMeans = [&](const QString& text) {
      QList<double> m;
      bool inRef = false;
      for (const QString& line : text.split('\n')) {
        if (line.startsWith("fused - STIM300")) inRef = true;
        const QStringList f = line.simplified().split(' ');
        if (inRef && f.size() == 5 && f[0].startsWith("acc.")) m.append(f[3].toDouble());
      }
      return m;
    };
    r = test::runCli({"fuse", path("static40.rimu"), "--weights", path("w.json"),
                      "--distribution"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    const QList<double> before = accMeans(r.out + r.err);
    r = test::runCli({"fuse", path("static40.rimu"), "--weights", path("w.json"), "--distribution",
                      "--calibration", path("done.json")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    const QList<double> after = accMeans(r.out + r.err);
    QCOMPARE(before.size(), 3);
    QCOMPARE(after.size(), 3);
    double worstBefore = 0;
    for (int k = 0; k < 3; ++k) {
      qInfo("acc.%c fused - STIM300 mean: before %.3f mg, after %.4f mg", "xyz"[k],
            before[k] / 9.80665e-3, after[k] / 9.80665e-3);
      QVERIFY(std::abs(after[k]) < 1e-3 * 9.80665);
      worstBefore = std::max(worstBefore, std::abs(before[k]));
    }
    QVERIFY(worstBefore > 5e-3 * 9.80665);
  }

  void gyroFromTheTurntableWithoutReference() {
    auto r = test::runCli({"simulate", "--config", path("settled.json"), "--profile", "turntable",
                           "--seed", "6", "--out", path("tt.rimu")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = test::runCli({"calibrate", "gyro", path("tt.rimu"), "--turntable", "--out",
                      path("tt.json")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains("18 known-rate plateaus"), qPrintable(r.out));
    auto cal = readCal(path("tt.json"));
    QVERIFY2(cal.ok(), cal.ok() ? "" : cal.error().message.c_str());
    for (const auto& b : cal->boards)
      QVERIFY(b.gyr && b.gyr->has_scale && b.gyr->nonorth_mrad && b.gyr->alignment_mrad);
    // The same procedure from a rates file (rimu calibrate --rates): the
    // calibration file is the same, byte for byte.
    QFile rates(path("rates.csv"));
    QVERIFY(rates.open(QIODevice::WriteOnly));
    rates.write("# the turntable procedure of rimu simulate --profile turntable\n"
                "wx_dps,wy_dps,wz_dps,duration_s\n");
    for (int axis = 0; axis < 3; ++axis)
      for (double w : {10.0, -10.0, 50.0, -50.0, 150.0, -150.0}) {
        QByteArray row;
        for (int k = 0; k < 3; ++k) row += QByteArray::number(k == axis ? w : 0.0) + ",";
        rates.write(row + "10\n");
      }
    rates.close();
    r = test::runCli({"calibrate", "gyro", path("tt.rimu"), "--rates", path("rates.csv"), "--out",
                      path("tt-rates.json")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains("18 known-rate plateaus"), qPrintable(r.out));
    QFile f(path("tt.json")), f2(path("tt-rates.json"));
    QVERIFY(f.open(QIODevice::ReadOnly) && f2.open(QIODevice::ReadOnly));
    QCOMPARE(f2.readAll(), f.readAll());
    // A malformed rates file: one line naming the file, line and column.
    QFile bad(path("bad-rates.csv"));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("wx_dps,wy_dps,wz_dps\n10,0,0\n0,1O,0\n");
    bad.close();
    r = test::runCli({"calibrate", "gyro", path("tt.rimu"), "--rates", path("bad-rates.csv"),
                      "--out", path("x.json")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("bad-rates.csv: line 3, column 3 (wy_dps): expected a rate in deg/s, "
                            "a number in [-2000, 2000], got \"1O\""),
             qPrintable(r.err));
    QCOMPARE(r.err.count(QLatin1Char('\n')), 1);
    r = test::runCli({"calibrate", "gyro", path("tt.rimu"), "--rates", path("rates.csv"),
                      "--turntable", "--out", path("x.json")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("--turntable and --rates FILE exclude each other"));
    QVERIFY(!QFile::exists(path("x.json")));
    // The STIM300's own latency against the device clock goes into the file
    // (references.stim300; the simulator's default latency field, 250 us).
    r = test::runCli({"calibrate", "latency", path("tt.rimu"), "--out", path("lat.json")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains("stim300 (reference) latency_ms 0.250"), qPrintable(r.out));
    auto lat = readCal(path("lat.json"));
    QVERIFY2(lat.ok(), lat.ok() ? "" : lat.error().message.c_str());
    QVERIFY(lat->stim300.has_value());
    QCOMPARE(lat->stim300->latency_ms, 0.25);
    // A tumble is not a turntable: the plateaus do not match the known rates.
    r = test::runCli({"calibrate", "gyro", path("tumble.rimu"), "--turntable", "--out",
                      path("x.json")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("constant-rate plateaus found, the known rates list 18"),
             qPrintable(r.err));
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
    for (const char* o :
         {"--out", "--in", "--reference", "--latitude", "--order", "--header", "--rates"})
      QVERIFY2(r.out.contains(QString::fromLatin1(o)), o);
  }
};

QTEST_GUILESS_MAIN(TestCalibrateCli)
#include "TestCalibrateCli.moc"
