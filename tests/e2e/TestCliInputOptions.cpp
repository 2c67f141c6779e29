// SPDX-License-Identifier: GPL-3.0-or-later
// One set of input options for every command that reads a recording
// (issue 17 item 13): --format, --stim300-acc-range, --csv-columns,
// --csv-units and --rate are accepted by decode, allan, fuse, attitude,
// characterize --input, magcal, calibrate, export-hdf5 and compare --stim,
// and they mean the same everywhere: `rimu allan` of a CSV in deg/s and g
// with --csv-units gives the deviations of the same data in SI units.
#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <numbers>
#include <random>

#include "CliRunner.h"

using namespace rimu::test;

class TestCliInputOptions : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;

  QString path(const QString& name) const { return tmp_.filePath(name); }

 private slots:
  void everyReadingCommandTakesTheInputOptions() {
    const QStringList in = {"--format", "csv", "--stim300-acc-range", "30", "--csv-columns",
                            "t_s=time,gyr_x=wx", "--csv-units", "time=ms,gyr=deg/s,acc=g",
                            "--rate", "100"};
    const QString missing = path("no-such-file.csv");
    const QList<QStringList> commands = {
        {"decode", missing},
        {"allan", missing},
        {"fuse", missing, "--weights", path("no-such-file-w.json")},
        {"attitude", "--input", missing, "--output", path("att.csv")},
        {"characterize", "--input", missing, "--duration", "10", "--out", path("ch")},
        {"magcal", missing, "--out", path("mag.json")},
        {"calibrate", "accel", missing, "--out", path("cal.json")},
        {"export-hdf5", missing, "--out", path("x.h5")},
        {"compare", missing, missing, "--stim", missing},
    };
    for (const QStringList& c : commands) {
      const auto r = runCli(c + in);
      // 2 would be a refused option; the input is what is missing.
      QVERIFY2(r.exitCode == 1, qPrintable(c.join(' ') + " -> " + QString::number(r.exitCode) +
                                           ": " + r.err));
      QVERIFY2(r.err.contains("no-such-file"), qPrintable(c.join(' ') + ": " + r.err));
      const auto help = runCli({c.first(), "--help"});
      for (const char* opt :
           {"--format", "--stim300-acc-range", "--csv-columns", "--csv-units", "--rate"})
        QVERIFY2(help.out.contains(opt), qPrintable(c.first() + " --help lacks " + opt));
    }
    // A wrong value is refused the same way, as a wrong option (exit 2),
    // before anything is read (compare reads its tables A and B first).
    for (const QStringList& c : commands) {
      if (c.first() == "compare") continue;
      const auto r = runCli(c + QStringList{"--csv-units", "gyr=furlongs"});
      QVERIFY2(r.exitCode == 2 && r.err.contains("furlongs"), qPrintable(c.first() + ": " + r.err));
    }
  }

  void allanReadsDisplayUnitsLikeDecode() {
    // 30 s at 100 Hz of a noisy gyro and accelerometer, once in SI, once in
    // deg/s and g with the time in ms and renamed columns.
    std::mt19937 rng(2);
    std::normal_distribution<double> n(0, 1);
    QFile si(path("si.csv")), disp(path("disp.csv"));
    QVERIFY(si.open(QIODevice::WriteOnly) && disp.open(QIODevice::WriteOnly));
    si.write("t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z\n");
    disp.write("time,wx,wy,wz,ax,ay,az\n");
    constexpr double kDeg = std::numbers::pi / 180, kG = 9.80665;
    for (int i = 0; i < 3000; ++i) {
      double g[3], a[3];
      for (int k = 0; k < 3; ++k) {
        g[k] = 0.5 + 0.1 * n(rng);  // deg/s
        a[k] = (k == 2 ? 1.0 : 0.0) + 1e-3 * n(rng);  // g
      }
      si.write(QString::asprintf("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", i * 0.01,
                                 g[0] * kDeg, g[1] * kDeg, g[2] * kDeg, a[0] * kG, a[1] * kG,
                                 a[2] * kG)
                   .toUtf8());
      disp.write(QString::asprintf("%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", i * 10, g[0], g[1],
                                   g[2], a[0], a[1], a[2])
                     .toUtf8());
    }
    si.close();
    disp.close();
    const auto a = runCli({"allan", path("si.csv"), "--csv", "-"});
    QVERIFY2(a.exitCode == 0, qPrintable(a.err));
    const auto b = runCli({"allan", path("disp.csv"), "--csv", "-", "--csv-columns",
                           "t_s=time,gyr_x=wx,gyr_y=wy,gyr_z=wz,acc_x=ax,acc_y=ay,acc_z=az",
                           "--csv-units", "time=ms,gyr=deg/s,acc=g"});
    QVERIFY2(b.exitCode == 0, qPrintable(b.err));
    const QStringList la = a.out.trimmed().split('\n'), lb = b.out.trimmed().split('\n');
    QCOMPARE(la.size(), lb.size());
    QVERIFY(la.size() > 20);
    for (int i = 1; i < la.size(); ++i) {
      const QStringList fa = la[i].split(','), fb = lb[i].split(',');
      QCOMPARE(fa[0], fb[0]);  // channel
      const double da = fa[2].toDouble(), db = fb[2].toDouble();
      QVERIFY2(std::fabs(da - db) <= 1e-9 * std::fabs(da), qPrintable(la[i] + " vs " + lb[i]));
    }
  }
};

QTEST_GUILESS_MAIN(TestCliInputOptions)
#include "TestCliInputOptions.moc"
