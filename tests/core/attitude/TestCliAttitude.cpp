// SPDX-License-Identifier: GPL-3.0-or-later
// rimu attitude / compare / magcal as a user runs them, on a BROAD trial.
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "CliRunner.h"

using rimu::test::runCli;

namespace {
const QString kImu = QStringLiteral(RIMU_TEST_DATA "/broad/02_undisturbed_slow_rotation_B.imu.csv");
const QString kTruth =
    QStringLiteral(RIMU_TEST_DATA "/broad/02_undisturbed_slow_rotation_B.truth.csv");

double numberAfter(const QString& text, const QString& key) {
  const int i = text.indexOf(key);
  if (i < 0) return -1;
  return text.mid(i + key.size()).trimmed().split(' ').first().toDouble();
}
}  // namespace

class TestCliAttitude : public QObject {
  Q_OBJECT
 private slots:
  void attitudeThenCompare() {
    QTemporaryDir dir;
    const QString est = dir.filePath("est.csv");
    auto r = runCli({"attitude", "--input", kImu, "--frame", "enu", "--output", est});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY(r.out.contains("samples=53240 source=imu"));
    QFile f(est);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QCOMPARE(f.readLine().trimmed(), QByteArray("t_s,qw,qx,qy,qz,heading,pitch,roll,bgx,bgy,bgz"));
    int rows = 0;
    while (!f.atEnd()) rows += f.readLine().size() > 1 ? 1 : 0;
    QCOMPARE(rows, 53240);  // one row per input sample

    r = runCli({"compare", est, kTruth});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY(r.out.contains("mask: movement (from B)"));
    const double total = numberAfter(r.out, "total RMSE");
    QVERIFY2(total > 0.5 && total < 1.6, qPrintable(r.out));  // 1.18 measured (TestBroad)
    // Removing the constant heading offset can only lower the error.
    auto r2 = runCli({"compare", est, kTruth, "--remove-heading-offset", "--align"});
    QVERIFY2(r2.exitCode == 0, qPrintable(r2.err));
    QVERIFY(r2.out.contains("(removed)") && r2.out.contains("(applied)"));
    QVERIFY(numberAfter(r2.out, "total RMSE") < total);

    // Channel comparison with windows: the estimate against itself is zero.
    auto r3 = runCli({"compare", est, est, "--columns", "heading,pitch:pitch", "--window", "60"});
    QVERIFY2(r3.exitCode == 0, qPrintable(r3.err));
    QVERIFY(r3.out.contains("heading"));
    QVERIFY(r3.out.contains("window_s"));
    QVERIFY(numberAfter(r3.out, "\nheading") == 53240.0);
  }

  // --smooth: one row per input sample, a lower error than online; --set and
  // --smooth-window: one clear line and exit 2 for each mistake.
  void smoothAndSet() {
    QTemporaryDir dir;
    const QString on = dir.filePath("on.csv"), sm = dir.filePath("sm.csv");
    auto r = runCli({"attitude", "--input", kImu, "--frame", "enu", "--output", on});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = runCli({"attitude", "--input", kImu, "--frame", "enu", "--smooth", "--output", sm});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    auto rows = [](const QString& path) {
      QFile f(path);
      if (!f.open(QIODevice::ReadOnly)) return -1;
      int n = -1;  // the header
      while (!f.atEnd()) n += f.readLine().size() > 1 ? 1 : 0;
      return n;
    };
    QCOMPARE(rows(sm), 53240);
    const double eOn = numberAfter(runCli({"compare", on, kTruth}).out, "total RMSE");
    const double eSm = numberAfter(runCli({"compare", sm, kTruth}).out, "total RMSE");
    qInfo("trial 02: online %.3f deg, smoothed %.3f deg", eOn, eSm);
    QVERIFY2(eSm > 0 && eSm < 0.8 * eOn, qPrintable(QString::number(eSm)));
    // --set changes the filter: a much weaker heading update changes the result.
    const QString weak = dir.filePath("weak.csv");
    r = runCli({"attitude", "--input", kImu, "--frame", "enu", "--set", "mag_noise_rad_rthz=50",
                "--set", "bias_motion_sigma_radps=0", "--output", weak});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY(std::abs(numberAfter(runCli({"compare", weak, kTruth}).out, "total RMSE") - eOn) >
            0.05);
    const struct {
      QStringList args;
      const char* says;
    } bad[] = {
        {{"--set", "nope=1"}, "ESKF parameter \"nope\": unknown"},
        {{"--set", "mag_noise_rad_rthz=abc"}, "expected NAME=NUMBER"},
        {{"--set", "mag_noise_rad_rthz"}, "expected NAME=NUMBER"},
        {{"--set", "mag_norm_tol=-1"}, "mag_norm_tol = -1"},
        {{"--smooth-window", "60"}, "--smooth-window needs --smooth"},
        {{"--smooth", "--smooth-window", "0"}, "--smooth-window"},
    };
    for (const auto& b : bad) {
      QStringList a{"attitude", "--input", kImu, "--output", dir.filePath("x.csv")};
      a << b.args;
      r = runCli(a);
      QVERIFY2(r.exitCode == 2, qPrintable(b.args.join(' ') + ": " + r.err));
      QVERIFY2(r.err.contains(QString::fromUtf8(b.says)), qPrintable(r.err));
      QCOMPARE(r.err.trimmed().count('\n'), 0);
    }
  }

  void magcal() {
    QTemporaryDir dir;
    const QString cal = dir.filePath("cal.json");
    auto r = runCli({"magcal", kImu, "--out", cal});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err + r.out));
    QVERIFY(r.out.contains("verdict: pass"));
    const double field = numberAfter(r.out, "field");
    QVERIFY(field > 40 && field < 50);  // BROAD: undisturbed norm 42-46 uT
    // The calibration feeds rimu attitude.
    r = runCli({"attitude", "--input", kImu, "--mag-cal", cal, "--output", dir.filePath("e.csv")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    // A threshold that cannot be met: exit 3, the file still written.
    r = runCli({"magcal", kImu, "--out", cal, "--max-fit-error", "0.01"});
    QCOMPARE(r.exitCode, 3);
    QVERIFY(r.out.contains("verdict: fit error"));
    // Issue #17 item 6: the simulated cube at rest (it said coverage 100 %, gap 7.9 deg).
    r = runCli({"simulate", "--profile", "static", "--duration", "30", "--out",
                dir.filePath("still.rimu")});
    QCOMPARE(r.exitCode, 0);
    r = runCli({"magcal", dir.filePath("still.rimu"), "--source", "b1", "--out", cal});
    QCOMPARE(r.exitCode, 3);
    QVERIFY2(r.out.contains("coverage 0.0 %") && r.out.contains("largest gap 180.0 deg"),
             qPrintable(r.out));
    QVERIFY2(r.out.contains("directions not resolved"), qPrintable(r.out));
  }

  // --calibration with a real file from `rimu calibrate` on a simulated
  // tumble: board 1's accelerometer bias (tens of mg, a tilt of a degree or
  // more) and its misalignment are calibrated out, so the tilt (inclination)
  // error against the simulator's truth drops.
  void calibrationReducesTheTiltError() {
    QTemporaryDir dir;
    auto p = [&](const char* n) { return dir.filePath(QString::fromLatin1(n)); };
    QFile cfg(p("settled.json"));
    QVERIFY(cfg.open(QIODevice::WriteOnly));
    cfg.write(R"json({"temperature":{"warmup":{"amplitude_degC":0}}})json");
    cfg.close();
    auto r = runCli({"simulate", "--config", p("settled.json"), "--profile", "tumble", "--seed",
                     "4", "--out", p("tumble.rimu")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = runCli({"calibrate", "accel,align", p("tumble.rimu"), "--out", p("cal.json")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = runCli({"simulate", "--config", p("settled.json"), "--duration", "30", "--seed", "5",
                "--truth", p("truth.csv"), "--out", p("static.rimu")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    double incl[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      QStringList a{"attitude",   "--input", p("static.rimu"), "--source",  "b1",
                    "--latitude", "40.85",   "--output",       p("est.csv")};
      if (k == 1) a << "--calibration" << p("cal.json");
      r = runCli(a);
      QVERIFY2(r.exitCode == 0, qPrintable(r.err));
      r = runCli({"compare", p("est.csv"), p("truth.csv"), "--skip", "5"});
      QVERIFY2(r.exitCode == 0, qPrintable(r.err));
      incl[k] = numberAfter(r.out, "inclination RMSE");
    }
    qInfo("b1 tilt error against truth: %.3f deg uncalibrated, %.3f deg calibrated", incl[0],
          incl[1]);
    QVERIFY2(incl[0] > 0.5, qPrintable(QString::number(incl[0])));
    QVERIFY2(incl[1] < 0.2 && incl[1] < incl[0] / 5, qPrintable(QString::number(incl[1])));
  }

  // The process noise comes from the Allan result of the source, and says so.
  void noiseFromAllan() {
    QTemporaryDir dir;
    auto p = [&](const char* n) { return dir.filePath(QString::fromLatin1(n)); };
    auto r = runCli({"simulate", "--duration", "60", "--seed", "2", "--out", p("s.rimu")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = runCli({"allan", p("s.rimu"), "--json", p("allan.json")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = runCli({"attitude", "--input", p("s.rimu"), "--source", "b2", "--allan", p("allan.json"),
                "--output", p("e.csv")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains("from board b2 of"), qPrintable(r.out));
    // The simulated boards' ARW is 0.1-0.3 deg/sqrt(h) (core/sim defaults).
    const double arw = numberAfter(r.out, "gyro noise: ARW");
    QVERIFY2(arw > 0.08 && arw < 0.4, qPrintable(r.out));
    r = runCli({"attitude", "--input", p("s.rimu"), "--source", "b2", "--output", p("e.csv")});
    QVERIFY(r.out.contains("from the defaults"));
    // The default gyro noise density (EskfParams) printed in deg/sqrt(h).
    QVERIFY2(std::abs(numberAfter(r.out, "gyro noise: ARW") - 0.2269) < 1e-3, qPrintable(r.out));
    // Issue #17 item 8: the help's default is what the command uses and prints (it said
    // 0.23,10,0.4 while the filter ran with RRW 24.75 deg/h/sqrt(h)).
    const QString defaults = r.out.section("gyro noise: ", 1).section(" from ", 0, 0);
    const auto help = runCli({"attitude", "--help"});
    const QString helpText = help.out.simplified();
    const QString given =
        helpText.section("else from --weights' noise, else ", 1).section(':', 0, 0);
    QVERIFY2(given.count(',') == 2, qPrintable(helpText));
    r = runCli({"attitude", "--input", p("s.rimu"), "--source", "b2", "--noise", given, "--output",
                p("e.csv")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QCOMPARE(r.out.section("gyro noise: ", 1).section(" from ", 0, 0), defaults);
    r = runCli({"attitude", "--input", p("s.rimu"), "--source", "stim", "--allan", p("allan.json"),
                "--output", p("e.csv")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("--allan"));
    r = runCli({"attitude", "--input", p("s.rimu"), "--source", "b2", "--allan", p("allan.json"),
                "--noise", "0.2,5,1", "--output", p("e.csv")});
    QCOMPARE(r.exitCode, 2);
  }

  // The STIM300's latency field and counter in `compare --stim`, and the
  // mounting rotation estimated and removed.
  void stimTimingAndMounting() {
    QTemporaryDir dir;
    auto p = [&](const char* n) { return dir.filePath(QString::fromLatin1(n)); };
    auto r = runCli({"simulate", "--profile", "flight", "--duration", "20", "--truth",
                     p("truth.csv"), "--out", p("f.rimu")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = runCli({"attitude", "--input", p("f.rimu"), "--source", "stim", "--output", p("stim.csv")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = runCli({"compare", p("truth.csv"), p("stim.csv"), "--stim", p("f.rimu"), "--stim-align"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    // The simulator's STIM300 reports 250 us (core/sim default), at 125 Hz: step 16.
    QVERIFY2(r.out.contains("datagrams): -0.250 ms (applied)"), qPrintable(r.out));
    QVERIFY(r.out.contains("counter step 16 (125.0 Hz), 0 gaps"));
    QVERIFY(r.out.contains("jitter 0.000 ms"));
    r = runCli({"compare", p("truth.csv"), p("stim.csv"), "--stim-align"});
    QCOMPARE(r.exitCode, 2);

    // The truth turned by a known constant rotation (3 deg about (1, 2, 2)/3),
    // and, in rh.csv, also by a 5 deg heading offset on the earth side.
    QFile in(p("truth.csv")), out(p("rot.csv")), outH(p("rh.csv"));
    QVERIFY(in.open(QIODevice::ReadOnly) && out.open(QIODevice::WriteOnly) &&
            outH.open(QIODevice::WriteOnly));
    const QList<QByteArray> head = in.readLine().trimmed().split(',');
    out.write("t_s,qw,qx,qy,qz\n");
    outH.write("t_s,qw,qx,qy,qz\n");
    const double a = 3 * 3.14159265358979323846 / 180, s = std::sin(a / 2) / 3;
    const double mw = std::cos(a / 2), mx = s, my = 2 * s, mz = 2 * s;
    const double h = 5 * 3.14159265358979323846 / 180, hw = std::cos(h / 2), hz = std::sin(h / 2);
    while (!in.atEnd()) {
      const QList<QByteArray> f = in.readLine().trimmed().split(',');
      if (f.size() < 5) continue;
      const double w = f[1].toDouble(), x = f[2].toDouble(), y = f[3].toDouble(),
                   z = f[4].toDouble();
      // q (x) q_m
      const double rw = w * mw - x * mx - y * my - z * mz, rx = w * mx + x * mw + y * mz - z * my,
                   ry = w * my - x * mz + y * mw + z * mx, rz = w * mz + x * my - y * mx + z * mw;
      out.write(QString::asprintf("%s,%.12f,%.12f,%.12f,%.12f\n", f[0].constData(), rw, rx, ry, rz)
                    .toLatin1());
      // q_h (x) q (x) q_m, q_h = (hw, 0, 0, hz)
      outH.write(QString::asprintf("%s,%.12f,%.12f,%.12f,%.12f\n", f[0].constData(),
                                   hw * rw - hz * rz, hw * rx - hz * ry, hw * ry + hz * rx,
                                   hw * rz + hz * rw)
                     .toLatin1());
    }
    QCOMPARE(head.value(1), QByteArray("qw"));
    out.close();
    outH.close();
    r = runCli({"compare", p("rh.csv"), p("truth.csv"), "--remove-mounting"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY2(std::abs(numberAfter(r.out, "samples):") - 3.0) < 0.001, qPrintable(r.out));
    QVERIFY2(std::abs(numberAfter(r.out, "heading offset psi =") - 5.0) < 0.001, qPrintable(r.out));
    QVERIFY2(numberAfter(r.out, "total RMSE") < 0.001, qPrintable(r.out));
    r = runCli({"compare", p("rot.csv"), p("truth.csv")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY2(std::abs(numberAfter(r.out, "samples):") - 3.0) < 0.001, qPrintable(r.out));
    QVERIFY(r.out.contains("rotation vector (+1.000, +2.000, +2.000) deg"));
    QVERIFY(numberAfter(r.out, "total RMSE") > 2.9);
    r = runCli({"compare", p("rot.csv"), p("truth.csv"), "--remove-mounting"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY(r.out.contains("(removed)"));
    QVERIFY2(numberAfter(r.out, "total RMSE") < 0.001, qPrintable(r.out));
  }

  void badInputSaysWhat() {
    QTemporaryDir dir;
    auto r = runCli({"attitude", "--input", kImu});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("--output"));
    r = runCli({"attitude", "--input", dir.filePath("none.csv"), "--output", "-"});
    QVERIFY(r.exitCode != 0);
    QVERIFY(r.err.contains("none.csv"));
    r = runCli({"attitude", "--input", kImu, "--output", "-", "--frame", "xyz"});
    QCOMPARE(r.exitCode, 2);
    r = runCli({"attitude", "--input", kImu, "--output", "-", "--source", "fused"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("--weights"));
    r = runCli({"attitude", "--input", kImu, "--output", "-", "--noise", "0.2,x,1"});
    QCOMPARE(r.exitCode, 2);
    QFile bad(dir.filePath("bad.json"));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("{\"hard_iron_uT\": [1, 2]}");
    bad.close();
    r = runCli({"attitude", "--input", kImu, "--output", "-", "--mag-cal", bad.fileName()});
    QVERIFY(r.exitCode != 0);
    QVERIFY(r.err.contains("hard_iron_uT"));
    QFile t(dir.filePath("t.csv"));
    QVERIFY(t.open(QIODevice::WriteOnly));
    t.write("t_s,heading\n0,1\n1,2,3\n");
    t.close();
    r = runCli({"compare", t.fileName(), kTruth});
    QVERIFY(r.exitCode != 0);
    QVERIFY(r.err.contains("t.csv:3"));
    r = runCli({"compare", kTruth, kTruth, "--columns", "nope"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("nope"));
    for (const char* cmd : {"attitude", "compare", "magcal"}) {
      r = runCli({cmd, "--help"});
      QCOMPARE(r.exitCode, 0);
      QVERIFY(r.out.contains("Example") || r.out.contains("example"));
    }
  }
};

QTEST_GUILESS_MAIN(TestCliAttitude)
#include "TestCliAttitude.moc"
