// SPDX-License-Identifier: GPL-3.0-or-later
// rimu attitude / compare / magcal as a user runs them, on a BROAD trial.
#include <QTemporaryDir>
#include <QtTest>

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
