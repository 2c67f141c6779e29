// SPDX-License-Identifier: GPL-3.0-or-later
// End to end: rimu simulate -> rimu allan --json -> rimu weights -> rimu fuse
// with faults (events CSV), without (no event), the fused CSV table, the
// --distribution report, and the errors a user meets.
#include <QFile>
#include <QTemporaryDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>
#include <QTest>

#include "CliRunner.h"

using rimu::test::runCli;
using rimu::test::statsOf;

class TestCliFuse : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString path(const QString& name) const { return dir_.filePath(name); }
  static QStringList lines(const QString& p) {
    QFile f(p);
    if (!f.open(QIODevice::ReadOnly)) return {};
    return QString::fromUtf8(f.readAll()).trimmed().split('\n');
  }

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    auto r = runCli({"simulate", "--duration", "90", "--seed", "5", "--out", path("clean.rimu")});
    QCOMPARE(r.exitCode, 0);
    r = runCli({"simulate", "--duration", "90", "--seed", "5", "--fault", "b3.gyr.z:stuck@60",
                "--fault", "b2.gyr.x:spike@30:50", "--out", path("faulty.rimu")});
    QCOMPARE(r.exitCode, 0);
    r = runCli({"allan", path("clean.rimu"), "--skip", "10", "--json", path("allan.json")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = runCli(
        {"weights", path("allan.json"), "--method", "inverse-variance", "--out", path("w.json")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
  }

  void cleanRunHasNoEvent() {
    const auto r = runCli({"fuse", path("clean.rimu"), "--weights", path("w.json"), "--csv",
                           path("fused.csv"), "--events", path("ev.csv")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    const auto s = statsOf(r.out);
    QCOMPARE(s.value("fused"), 11250ull);
    QCOMPARE(s.value("events"), 0ull);
    QCOMPARE(lines(path("ev.csv")), QStringList{"t_s,board,sensor,axis,event,reason"});
    const QStringList csv = lines(path("fused.csv"));
    QCOMPARE(csv.size(), 11251);
    QCOMPARE(csv[0], QString("t_s,seq,fused.gyr.x,fused.gyr.y,fused.gyr.z,fused.acc.x,fused.acc.y,"
                             "fused.acc.z,fused.mag.x,fused.mag.y,fused.mag.z"));
    // Level cube, z down: the fused specific force is about -g on body z.
    const double fz = csv[100].split(',')[7].toDouble();
    QVERIFY(fz < -9.7 && fz > -9.9);
  }

  // The check: the fused white noise measured by `rimu allan` on the
  // fused CSV is within 7 % of the inverse-variance prediction and never worse
  // than the best single board.
  void fusedAllanMatchesThePrediction() {
    if (!QFile::exists(path("fused.csv"))) QSKIP("needs cleanRunHasNoEvent's fused.csv");
    const auto r = runCli({"allan", path("fused.csv"), "--skip", "10", "--channels",
                           "fused.gyr.*,fused.acc.*", "--json", path("fused-allan.json")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QFile af(path("fused-allan.json")), wf(path("w.json"));
    QVERIFY(af.open(QIODevice::ReadOnly) && wf.open(QIODevice::ReadOnly));
    const QJsonObject allan = QJsonDocument::fromJson(af.readAll()).object();
    const QJsonObject w = QJsonDocument::fromJson(wf.readAll()).object();
    QMap<QString, double> measured;
    for (const QJsonValue& c : allan["channels"].toArray()) {
      const QJsonObject ch = c.toObject();
      measured[ch["name"].toString()] = ch["params"].toObject()["N"].toObject()["value_si"].toDouble();
    }
    QCOMPARE(measured.size(), 6);
    int checked = 0;
    for (const char* sensor : {"gyr", "acc"}) {
      const QJsonObject sj = w["sensors"].toObject()[sensor].toObject();
      const QJsonArray weights = sj["weights"].toArray(), noise = sj["noise"].toArray();
      for (int k = 0; k < 3; ++k) {
        double pred2 = 0, best = 1e300;
        for (int b = 0; b < weights.size(); ++b) {
          const double wk = weights[b].toArray()[k].toDouble();
          const double n = noise[b].toArray()[k].toObject()["N"].toDouble();
          pred2 += wk * wk * n * n;
          best = std::min(best, n);
        }
        const QString name = QString("fused.%1.%2").arg(sensor).arg(QChar('x' + k));
        const double got = measured.value(name), pred = std::sqrt(pred2);
        qInfo("%s: N %.4g, predicted %.4g (%+.1f %%), best board %.4g", qPrintable(name), got,
              pred, 100 * (got / pred - 1), best);
        QVERIFY2(std::abs(got / pred - 1) < 0.07, qPrintable(name));
        QVERIFY2(got < best, qPrintable(name));
        ++checked;
      }
    }
    QCOMPARE(checked, 6);
  }

  void faultsBecomeEvents() {
    const auto r = runCli(
        {"fuse", path("faulty.rimu"), "--weights", path("w.json"), "--events", path("ev.csv")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    const QStringList ev = lines(path("ev.csv"));
    QCOMPARE(ev.size(), 4);
    QCOMPARE(ev[1], QString("30.000000,b2,gyr,z,isolated,spike"));
    QVERIFY(ev[2].startsWith("35.") && ev[2].endsWith(",b2,gyr,z,restored,behaved"));
    const QStringList stuck = ev[3].split(',');
    QCOMPARE(stuck.mid(1), (QStringList{"b3", "gyr", "y", "isolated", "stuck"}));
    QVERIFY(stuck[0].toDouble() >= 60 && stuck[0].toDouble() < 61);
    QCOMPARE(statsOf(r.out).value("isolations"), 2ull);
  }

  void distributionReport() {
    const auto r = runCli({"fuse", path("clean.rimu"), "--weights", path("w.json"),
                           "--distribution", "--skip", "10"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY(r.out.contains("distribution of the static channels (paper Fig. 8)"));
    QVERIFY(r.out.contains("fused - STIM300 (paper Table 5)"));
    // 80 s after the skip at 125 Hz.
    QVERIFY(r.out.contains(QRegularExpression("\\n  weighted +10000 ")));
    QVERIFY(r.out.contains(QRegularExpression("\\n  gyr\\.z +10000 ")));
  }

  void errorsAUserMeets() {
    auto r = runCli({"fuse", path("clean.rimu")});
    QCOMPARE(r.exitCode, 2);
    QCOMPARE(r.err.trimmed(),
             QString("rimu fuse: --weights W is required (make one with rimu weights)"));
    QFile f(path("bad.json"));
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{}");
    f.close();
    r = runCli({"fuse", path("clean.rimu"), "--weights", path("bad.json")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.startsWith("rimu fuse: " + path("bad.json") + ": "), qPrintable(r.err));
    r = runCli({"fuse", path("nope.rimu"), "--weights", path("w.json")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("nope.rimu: no such file or directory"));
  }
};

QTEST_GUILESS_MAIN(TestCliFuse)
#include "TestCliFuse.moc"
