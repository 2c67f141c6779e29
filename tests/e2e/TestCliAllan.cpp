// SPDX-License-Identifier: GPL-3.0-or-later
// End to end: rimu simulate -> recording -> rimu allan with --json, --csv and
// --params: structure, units, noise parameters near the simulator's
// configured truth (rimu simulate --print-config), and the errors a user meets.
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "CliRunner.h"
#include "sim/SimConfig.h"

using rimu::test::runCli;

namespace {
constexpr double kRate = 25;        // Hz: keeps the simulation short in Debug+ASan builds
constexpr double kDuration = 2400;  // s
constexpr double kSkip = 600;       // s of warm-up dropped (3 warm-up time constants = 900 s)

QJsonObject channel(const QJsonDocument& d, const QString& name) {
  for (const auto& c : d.object()["channels"].toArray())
    if (c.toObject()["name"].toString() == name) return c.toObject();
  return {};
}
}  // namespace

class TestCliAllan : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString rec_;
  QJsonObject truth_;

  QString path(const QString& n) const { return dir_.filePath(n); }
  static bool oneLine(const rimu::test::CliResult& r) {
    return r.exitCode != 0 && !r.err.trimmed().isEmpty() && r.err.trimmed().count('\n') == 0;
  }

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    rec_ = path("static.rimu");
    auto r = runCli({"simulate", "--duration", QString::number(kDuration), "--rate",
                     QString::number(kRate), "--seed", "5", "--out", rec_},
                    240000);
    QCOMPARE(r.exitCode, 0);
    r = runCli({"simulate", "--print-config"});
    QCOMPARE(r.exitCode, 0);
    truth_ = QJsonDocument::fromJson(r.out.toUtf8()).object();
    QVERIFY(truth_.contains("boards"));
  }

  void jsonCsvAndParamsAgreeWithTheTruth() {
    const auto r = runCli({"allan", rec_, "--skip", QString::number(kSkip), "--channels",
                           "b1.gyr.*,b1.acc.*,stim.gyr.x", "--json", path("a.json"), "--csv",
                           path("a.csv"), "--params"});
    QCOMPARE(r.exitCode, 0);
    QFile jf(path("a.json"));
    QVERIFY(jf.open(QIODevice::ReadOnly));
    const QJsonDocument doc = QJsonDocument::fromJson(jf.readAll());
    QVERIFY(doc.isObject());
    QCOMPARE(doc.object()["dev"].toString(), QString("oadev"));
    QCOMPARE(doc.object()["confidence"].toDouble(), 0.683);
    const QJsonArray chans = doc.object()["channels"].toArray();
    QCOMPARE(chans.size(), 7);
    QCOMPARE(chans[0].toObject()["name"].toString(), QString("b1.gyr.x"));
    QCOMPARE(chans[6].toObject()["name"].toString(), QString("stim.gyr.x"));

    // Structure and units.
    int csvRowsExpected = 0;
    for (const auto& cv : chans) {
      const QJsonObject c = cv.toObject();
      const bool gyro = c["name"].toString().contains(".gyr.");
      QCOMPARE(c["unit"].toString(), gyro ? QString("rad/s") : QString("m/s^2"));
      QCOMPARE(c["rate_hz"].toDouble(), kRate);
      QCOMPARE(c["samples"].toInt(), int((kDuration - kSkip) * kRate));
      QCOMPARE(c["gaps"].toInt(), 0);
      QVERIFY(std::abs(c["t0_s"].toDouble() - kSkip) < 1.0 / kRate);
      const QJsonArray pts = c["points"].toArray();
      // Octave: tau0 * 2^k up to N/4 = 11250 samples -> m = 1 .. 8192.
      QCOMPARE(pts.size(), 14);
      csvRowsExpected += int(pts.size());
      for (int i = 0; i < pts.size(); ++i) {
        const QJsonObject p = pts[i].toObject();
        QVERIFY(std::abs(p["tau"].toDouble() - std::ldexp(1.0 / kRate, i)) < 1e-12);
        QVERIFY(p["lo"].toDouble() < p["dev"].toDouble());
        QVERIFY(p["dev"].toDouble() < p["hi"].toDouble());
        QVERIFY(p["edf"].toDouble() > 0);
        QVERIFY(p["n"].toInt() > 0);
      }
      const QJsonObject params = c["params"].toObject(), ro = c["readout"].toObject();
      for (const char* k : {"Q", "N", "B", "K", "R"}) {
        QVERIFY(params.contains(k));
        QVERIFY(ro.contains(k));
      }
      QCOMPARE(params["N"].toObject()["unit"].toString(),
               gyro ? QString("deg/sqrt(h)") : QString("m/s/sqrt(h)"));
      QCOMPARE(ro["N"].toObject()["unit"].toString(), params["N"].toObject()["unit"].toString());
      QVERIFY(ro["N"].toObject()["tau"].toDouble() > 0);
      // 30 minutes cannot show rate random walk: not a number, with a reason.
      QVERIFY(params["K"].isNull());
      QVERIFY(!c["not_determined"].toObject()["K"].toString().isEmpty());
      QVERIFY(params["Q"].isNull());
    }

    // Values: N against the configured density plus the white noise the
    // 16-bit quantisation adds (LSB^2 / 12 per sample, i.e. LSB^2 / (12 f_s)
    // per Hz: the simulator's truth is the density before quantisation), B
    // against the configured bias instability.
    const QJsonObject b1 = truth_["boards"].toArray()[0].toObject();
    const QJsonObject sensors = truth_["sensors"].toObject();
    const double gyrLsb = rimu::sim::gyrMdpsPerLsb(sensors["gyr_fs_dps"].toInt()) * 1e-3;  // deg/s
    const double accLsb =
        rimu::sim::accMgPerLsb(sensors["acc_fs_g"].toInt()) * 1e-3 * 9.80665;  // m/s^2
    for (int axis = 0; axis < 3; ++axis) {
      const char* ax[] = {"x", "y", "z"};
      // gyro: deg/sqrt(h) = 60 deg/s/sqrt(Hz)
      const double nG = b1["gyr"].toObject()["arw"].toArray()[axis].toDouble();
      const double qG = 60 * gyrLsb / std::sqrt(12 * kRate);
      const double nGq = std::sqrt(nG * nG + qG * qG);
      const QJsonObject g = channel(doc, QString("b1.gyr.") + ax[axis]);
      const double nFit = g["params"].toObject()["N"].toObject()["value"].toDouble();
      QVERIFY2(std::abs(nFit / nGq - 1) < 0.03,
               qPrintable(QString("gyr %1 N %2 vs %3").arg(ax[axis]).arg(nFit).arg(nGq)));
      const double bG = b1["gyr"].toObject()["bi"].toArray()[axis].toDouble();
      const QJsonValue bFit = g["params"].toObject()["B"];
      QVERIFY(bFit.isObject());
      QCOMPARE(bFit.toObject()["unit"].toString(), QString("deg/h"));
      QVERIFY2(std::abs(bFit.toObject()["value"].toDouble() / bG - 1) < 0.3,
               qPrintable(QString("gyr %1 B %2 vs %3")
                              .arg(ax[axis])
                              .arg(bFit.toObject()["value"].toDouble())
                              .arg(bG)));
      // accelerometer: m/s/sqrt(h) = 60 m/s^2/sqrt(Hz), B in mg
      const double nA = b1["acc"].toObject()["vrw"].toArray()[axis].toDouble();
      const double qA = 60 * accLsb / std::sqrt(12 * kRate);
      const double nAq = std::sqrt(nA * nA + qA * qA);
      const QJsonObject a = channel(doc, QString("b1.acc.") + ax[axis]);
      const double nAFit = a["params"].toObject()["N"].toObject()["value"].toDouble();
      // The simulator's flicker bank rolls off below 1 s (core/sim/Noise.h)
      // where the IEEE model keeps it flat; where flicker crosses the white
      // noise below 2 s (accelerometer z: 0.8 s) the fit trades that for a
      // lower N (-4.6 % here at 25 Hz, -2.5 % at 125 Hz over 6 h).
      const double bAsi = b1["acc"].toObject()["bi"].toArray()[axis].toDouble() * 1e-3 * 9.80665;
      const double crossover_s = std::pow(nA / 60, 2) / (0.441271 * bAsi * bAsi);
      const double tolN = crossover_s > 2 ? 0.03 : 0.06;
      QVERIFY2(std::abs(nAFit / nAq - 1) < tolN,
               qPrintable(QString("acc %1 N %2 vs %3").arg(ax[axis]).arg(nAFit).arg(nAq)));
      const QJsonObject bA = a["params"].toObject()["B"].toObject();
      QCOMPARE(bA["unit"].toString(), QString("mg"));
      const double bAt = b1["acc"].toObject()["bi"].toArray()[axis].toDouble();
      QVERIFY2(
          std::abs(bA["value"].toDouble() / bAt - 1) < 0.3,
          qPrintable(
              QString("acc %1 B %2 vs %3").arg(ax[axis]).arg(bA["value"].toDouble()).arg(bAt)));
    }
    // The STIM300: ARW 0.15 deg/sqrt(h); its bias instability (0.3 deg/h)
    // lies beyond 30 minutes of data: not determined.
    const QJsonObject st = channel(doc, "stim.gyr.x");
    const double nSt = truth_["stim300"].toObject()["gyr"].toObject()["arw"].toDouble();
    QVERIFY(std::abs(st["params"].toObject()["N"].toObject()["value"].toDouble() / nSt - 1) < 0.03);
    QVERIFY(st["params"].toObject()["B"].isNull());

    // CSV: the same numbers.
    QFile cf(path("a.csv"));
    QVERIFY(cf.open(QIODevice::ReadOnly));
    const QStringList lines = QString::fromUtf8(cf.readAll()).trimmed().split('\n');
    QCOMPARE(lines[0], QString("channel,tau,dev,dev_lo,dev_hi,edf,n"));
    QCOMPARE(lines.size(), csvRowsExpected + 1);
    const QStringList f = lines[1].split(',');
    QCOMPARE(f.size(), 7);
    QCOMPARE(f[0], QString("b1.gyr.x"));
    const QJsonObject p0 = chans[0].toObject()["points"].toArray()[0].toObject();
    QCOMPARE(f[1].toDouble(), p0["tau"].toDouble());
    QCOMPARE(f[2].toDouble(), p0["dev"].toDouble());
    QCOMPARE(f[3].toDouble(), p0["lo"].toDouble());
    QCOMPARE(f[4].toDouble(), p0["hi"].toDouble());
    QCOMPARE(f[6].toInt(), p0["n"].toInt());

    // --params: a table with units; K not determined with its reason.
    // Warnings and filter notes come first, then the table.
    QStringList table = r.out.trimmed().split('\n');
    while (!table.isEmpty() && (table[0].startsWith("warning: ") || table[0].startsWith("note: ")))
      table.removeFirst();
    QVERIFY(!r.out.contains("warning: "));  // the simulator's curves fit
    QVERIFY(!table.isEmpty() && table[0].startsWith("channel "));
    QVERIFY(table[0].contains(" from "));
    QVERIFY(
        r.out.contains(QRegularExpression("\\nb1\\.gyr\\.x +N +[0-9.]+ +[0-9.]+ +[0-9.]+ +"
                                          "deg/sqrt\\(h\\)")));
    QVERIFY(r.out.contains(QRegularExpression("\\nb1\\.acc\\.y +B +[0-9.]+ .* mg ")));
    QVERIFY(
        r.out.contains(QRegularExpression("\\nb1\\.gyr\\.x +K +- .*deg/h/sqrt\\(h\\).*not "
                                          "determined: ")));
    QCOMPARE(table.size(), 1 + 7 * 5);
    QVERIFY(r.out.contains(QRegularExpression("\\nb1\\.gyr\\.x +N +[0-9.].* fit ")));
  }

  void movingCubeIsNotStaticAndSaysSo() {
    // Issue 17 item 5: `rimu allan flight.rimu --params` must not give K and
    // R with tight intervals silently: the warning comes first, the JSON says
    // so, and the parameters are marked inconsistent.
    auto r = runCli({"simulate", "--profile", "flight", "--seed", "3", "--out", path("f.rimu")});
    QCOMPARE(r.exitCode, 0);
    r = runCli({"allan", path("f.rimu"), "--channels", "b1.gyr.x,b1.acc.z", "--params", "--json",
                path("f.json")});
    QCOMPARE(r.exitCode, 0);
    QVERIFY2(r.out.startsWith("warning: b1.gyr.x: not static: "), qPrintable(r.out.left(300)));
    QVERIFY(r.err.contains("rimu allan: warning: b1.acc.z: not static: "));
    QFile jf(path("f.json"));
    QVERIFY(jf.open(QIODevice::ReadOnly));
    const QJsonObject c = QJsonDocument::fromJson(jf.readAll()).object()["channels"].toArray()[0]
                              .toObject();
    QCOMPARE(c["motion"].toObject()["static"].toBool(true), false);
    QVERIFY(c["motion"].toObject()["moving"].toInt() > 10);
    QVERIFY(c["fit"].toObject()["warning"].toString().startsWith("not static"));
    for (const QString k : {"Q", "N", "B", "K", "R"}) {
      const QJsonValue p = c["params"].toObject()[k];
      if (p.isObject()) QVERIFY(p.toObject()["inconsistent"].toBool());
    }
    // The static recording is static.
    r = runCli({"allan", rec_, "--channels", "b1.gyr.x", "--json", "-"});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject s =
        QJsonDocument::fromJson(r.out.toUtf8()).object()["channels"].toArray()[0].toObject();
    QVERIFY(s["motion"].toObject()["static"].toBool());
  }

  void csvToStdoutByDefaultAndOtherDeviations() {
    auto r = runCli({"allan", rec_, "--channels", "b2.gyr.z", "--taus", "1,10,100"});
    QCOMPARE(r.exitCode, 0);
    QStringList lines = r.out.trimmed().split('\n');
    QCOMPARE(lines.size(), 4);
    QCOMPARE(lines[0], QString("channel,tau,dev,dev_lo,dev_hi,edf,n"));
    QCOMPARE(lines[2].split(',')[0], QString("b2.gyr.z"));
    QVERIFY(std::abs(lines[2].split(',')[1].toDouble() - 10.0) < 1e-9);
    r = runCli({"allan", rec_, "--channels", "b2.gyr.z", "--dev", "mdev", "--taus", "decade",
                "--confidence", "0.95", "--json", "-"});
    QCOMPARE(r.exitCode, 0);
    const QJsonDocument d = QJsonDocument::fromJson(r.out.toUtf8());
    QCOMPARE(d.object()["dev"].toString(), QString("mdev"));
    QCOMPARE(d.object()["confidence"].toDouble(), 0.95);
    const QJsonObject c = channel(d, "b2.gyr.z");
    QVERIFY(c["params"].toObject()["N"].isNull());
    QVERIFY(c["not_determined"].toObject()["N"].toString().contains("oadev or adev"));
    const QJsonArray pts = c["points"].toArray();
    QVERIFY(pts.size() >= 6);
    QVERIFY(std::abs(pts[3].toObject()["tau"].toDouble() - 10.0 / kRate) < 1e-12);
  }

  void errorsAreOneClearLine() {
    auto r = runCli({"allan", path("missing.rimu")});
    QVERIFY(oneLine(r));
    QVERIFY(r.err.contains("missing.rimu: no such file"));
    r = runCli({"allan", rec_, "--taus", "weekly"});
    QVERIFY(oneLine(r));
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("--taus 'weekly' is not octave, decade, all, log:N"));
    r = runCli({"allan", rec_, "--taus", "log:0"});
    QVERIFY(oneLine(r));
    r = runCli({"allan", rec_, "--taus", "1,-2"});
    QVERIFY(oneLine(r));
    r = runCli({"allan", rec_, "--dev", "tdev"});
    QVERIFY(oneLine(r));
    QVERIFY(r.err.contains("--dev 'tdev' is not one of oadev|adev|mdev|hdev"));
    r = runCli({"allan", rec_, "--confidence", "1"});
    QVERIFY(oneLine(r));
    QVERIFY(r.err.contains("strictly between 0 and 1"));
    r = runCli({"allan", rec_, "--input-kind", "phase"});
    QVERIFY(oneLine(r));
    r = runCli({"allan", rec_, "--channels", "b9.*"});
    QVERIFY(oneLine(r));
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("no channel matches \"b9.*\" (the stream has: b1.gyr.x, "));
    r = runCli({"allan", rec_, "--channels", "b1.gyr.x,,b2.*"});
    QVERIFY(oneLine(r));
    QVERIFY(r.err.contains("empty pattern"));
    r = runCli({"allan", rec_, "--skip", "5000"});
    QVERIFY(oneLine(r));
    QVERIFY(r.err.contains("no sample left after skipping the first 5000 s"));
    r = runCli({"allan", rec_, "--csv", path("no/such/dir/x.csv")});
    QVERIFY(oneLine(r));
    QVERIFY(r.err.contains("cannot create"));
    r = runCli({"allan", rec_, "--csv", "-", "--json", "-"});
    QVERIFY(oneLine(r));
    r = runCli({"allan", rec_, "--bogus"});
    QVERIFY(oneLine(r));
    QVERIFY(r.err.contains("unknown option '--bogus'"));
    r = runCli({"allan"});
    QVERIFY(oneLine(r));
    QFile e(path("empty.bin"));
    QVERIFY(e.open(QIODevice::WriteOnly));
    e.close();
    r = runCli({"allan", path("empty.bin")});
    QVERIFY(oneLine(r));
    QVERIFY(r.err.contains("is empty"));
    QFile g(path("garbage.bin"));
    QVERIFY(g.open(QIODevice::WriteOnly));
    QByteArray junk(5000, 0);
    for (int i = 0; i < junk.size(); ++i) junk[i] = char((i * 7919) % 251);
    g.write(junk);
    g.close();
    r = runCli({"allan", path("garbage.bin")});
    QVERIFY(oneLine(r));
  }
};

QTEST_GUILESS_MAIN(TestCliAllan)
#include "TestCliAllan.moc"
