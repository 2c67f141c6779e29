// SPDX-License-Identifier: GPL-3.0-or-later
// End to end through the command line: rimu simulate -> file -> rimu decode,
// clean and damaged, and the errors a user meets.
#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QTest>
#include <random>

#include "CliRunner.h"

using rimu::test::runCli;
using rimu::test::statsOf;

class TestCliDecode : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString clean_;

  QString path(const QString& name) const { return dir_.filePath(name); }
  static QMap<qulonglong, QString> rowsBySeq(const QString& csvPath) {
    QFile f(csvPath);
    QMap<qulonglong, QString> rows;
    if (!f.open(QIODevice::ReadOnly)) return rows;
    f.readLine();  // header
    while (!f.atEnd()) {
      const QString line = QString::fromUtf8(f.readLine()).trimmed();
      const QStringList cols = line.split(',');
      if (cols.size() > 2) rows[cols[1].toULongLong()] = line;
    }
    return rows;
  }

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    clean_ = path("static120.rimu");
    const auto r = runCli({"simulate", "--duration", "120", "--seed", "42", "--out", clean_});
    QCOMPARE(r.exitCode, 0);
  }

  void simulated120sDecodesTo15000Frames() {
    const auto r = runCli({"decode", clean_, "--stats", "--csv", path("clean.csv")});
    QCOMPARE(r.exitCode, 0);
    const auto s = statsOf(r.out);
    QCOMPARE(s.value("frames"), 15000ull);
    for (const char* k : {"crc_errors", "gaps", "skipped_bytes", "unknown_packets", "truncated"})
      QCOMPARE(s.value(k), 0ull);
    QVERIFY(r.out.trimmed().split('\n').last().startsWith("frames=15000 crc_errors=0 gaps=0"));
    const auto rows = rowsBySeq(path("clean.csv"));
    QCOMPARE(rows.size(), 15000);
    QFile f(path("clean.csv"));
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QString header = QString::fromUtf8(f.readLine()).trimmed();
    QVERIFY(header.startsWith("t_s,seq,b1.gyr.x,b1.gyr.y,b1.gyr.z,b1.acc.x"));
    QVERIFY(header.contains(",b6.temp,stim.gyr.x"));
    QVERIFY(header.endsWith("ahrs.heading,ahrs.pitch,ahrs.roll,ahrs.mag.x,ahrs.mag.y,ahrs.mag.z"));
  }

  void sessionDirectoryListsItsAnnotations() {
    // A session directory as rimu-station writes it: the manifest's
    // "annotation" events are listed with their device and host times.
    const QString d = path("noted");
    QVERIFY(QDir().mkpath(d));
    QVERIFY(QFile::copy(clean_, d + "/stream.rimu"));
    QFile m(d + "/manifest.json");
    QVERIFY(m.open(QIODevice::WriteOnly));
    // (No raw string here: moc mis-parses a raw string holding a closing
    // parenthesis and a quote.)
    m.write(
        "{\"format\": \"rimu-session\", \"version\": 1, \"stream\": \"stream.rimu\",\n"
        " \"start_s\": 1800000000, \"complete\": true, \"bytes\": 1, \"gaps\": [],\n"
        " \"events\": [{\"t_s\": 1800000000, \"kind\": \"connected\", \"text\": \"demo\"},\n"
        "  {\"t_s\": 1800000012.5, \"kind\": \"annotation\", \"text\": \"gear \\\"down\\\"\",\n"
        "   \"device_t_s\": 12.25},\n"
        "  {\"t_s\": 1800000020, \"kind\": \"annotation\", \"text\": \"old note\"},\n"
        "  {\"t_s\": 1800000021, \"kind\": \"annotation\", \"text\": \"spurious\"},\n"
        "  {\"t_s\": 1800000030, \"kind\": \"annotation-edit\", \"text\": \"new note\",\n"
        "   \"ref\": 2},\n"
        "  {\"t_s\": 1800000031, \"kind\": \"annotation-delete\", \"text\": \"\", \"ref\": 3}]}");
    m.close();
    const auto r = runCli({"decode", d, "--stats"});
    QCOMPARE(r.exitCode, 0);
    QVERIFY2(r.out.contains(
                 "annotation device_t_s=12.250000 host_t_s=1800000012.500 text=\"gear \\\"down\\\"\"\n"),
             qPrintable(r.out));
    // Corrected in the station (annotation-edit / -delete): as they stand.
    QVERIFY2(r.out.contains("annotation device_t_s=- host_t_s=1800000020.000 text=\"new note\"\n"),
             qPrintable(r.out));
    QVERIFY(!r.out.contains("old note") && !r.out.contains("spurious"));
    QVERIFY(!r.out.contains("connected"));
    QVERIFY(r.out.trimmed().split('\n').last().startsWith("frames=15000 "));
  }

  void sameSeedSameBytes() {
    const auto r = runCli({"simulate", "--duration", "5", "--seed", "42", "--out", path("a.rimu")});
    const auto r2 =
        runCli({"simulate", "--duration", "5", "--seed", "42", "--out", path("b.rimu")});
    const auto r3 =
        runCli({"simulate", "--duration", "5", "--seed", "43", "--out", path("c.rimu")});
    QCOMPARE(r.exitCode + r2.exitCode + r3.exitCode, 0);
    QFile a(path("a.rimu")), b(path("b.rimu")), c(path("c.rimu"));
    QVERIFY(a.open(QIODevice::ReadOnly) && b.open(QIODevice::ReadOnly) &&
            c.open(QIODevice::ReadOnly));
    const QByteArray ba = a.readAll();
    QVERIFY(ba.size() > 100000);
    QCOMPARE(ba, b.readAll());
    QVERIFY(ba != c.readAll());
  }

  void damagedFileKeepsEverySurvivingFrame() {
    QFile in(clean_);
    QVERIFY(in.open(QIODevice::ReadOnly));
    QByteArray bytes = in.readAll();
    std::mt19937 rng(1234);
    for (qsizetype i = 0; i < bytes.size(); ++i)
      if (rng() % 1000 == 0) bytes[i] = char(bytes[i] ^ char(1 << (rng() % 8)));
    QByteArray garbage(4000, 0);
    for (auto& g : garbage) g = char(rng());
    bytes.insert(bytes.size() / 3, garbage);
    QFile out(path("damaged.rimu"));
    QVERIFY(out.open(QIODevice::WriteOnly));
    out.write(bytes);
    out.close();

    const auto r =
        runCli({"decode", path("damaged.rimu"), "--stats", "--csv", path("damaged.csv")});
    QCOMPARE(r.exitCode, 0);
    const auto s = statsOf(r.out);
    QVERIFY(s.value("frames") > 10000);
    QVERIFY(s.value("frames") < 15000);
    QVERIFY(s.value("crc_errors") > 0);
    QVERIFY(s.value("gaps") > 0);
    QVERIFY(s.value("skipped_bytes") > 0);
    const auto clean = rowsBySeq(path("clean.csv"));
    const auto damaged = rowsBySeq(path("damaged.csv"));
    QCOMPARE(qulonglong(damaged.size()), s.value("frames"));
    int referenceDiffers = 0;
    for (auto it = damaged.begin(); it != damaged.end(); ++it) {
      QVERIFY2(clean.contains(it.key()), "frame with an invented seq");
      // The board columns must match exactly. Reference columns are the latest
      // reference sample, which may be an older one when a reference packet
      // was lost, so compare them separately.
      const QStringList a = it.value().split(','), b = clean[it.key()].split(',');
      QCOMPARE(a.size(), b.size());
      for (int c = 0; c < 2 + 6 * 10; ++c) QCOMPARE(a[c], b[c]);
      if (a != b) ++referenceDiffers;
    }
    // ~1 in 16 reference packets is hit at this damage rate, each leaving one row
    // with the previous reference sample
    QVERIFY(referenceDiffers < damaged.size() / 4);
  }

  void truncatedFileCountsTruncatedNotCrc() {
    QFile in(clean_);
    QVERIFY(in.open(QIODevice::ReadOnly));
    const QByteArray bytes = in.read(in.size() / 2 + 17);
    QFile out(path("half.rimu"));
    QVERIFY(out.open(QIODevice::WriteOnly));
    out.write(bytes.mid(55));  // also starts mid-packet
    out.close();
    const auto r = runCli({"decode", path("half.rimu"), "--stats"});
    QCOMPARE(r.exitCode, 0);
    const auto s = statsOf(r.out);
    QCOMPARE(s.value("truncated"), 1ull);
    QCOMPARE(s.value("crc_errors"), 0ull);
    QVERIFY(s.value("skipped_bytes") > 0);
  }

  void errorsAreOneClearLine() {
    auto r = runCli({"decode", path("missing.rimu")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("missing.rimu") && r.err.contains("no such file"));
    QCOMPARE(r.err.trimmed().count('\n'), 0);

    r = runCli({"decode", clean_, "--format", "nmea"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(
        r.err.contains("--format 'nmea' is not one of auto|rimu|stim300|st-datalog|csv|rimu-csv"));

    r = runCli({"decode", clean_, "--bogus"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("unknown option '--bogus'"));

    r = runCli({"decode", clean_, "--stim300-acc-range", "12"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("5, 10, 30 or 80"));

    r = runCli({"frobnicate"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("unknown command 'frobnicate'"));

    // a RIMU recording forced through the CSV decoder: a clear refusal
    r = runCli({"decode", clean_, "--format", "stim300", "--stats"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("no frames decoded"));

    QFile empty(path("empty.rimu"));
    QVERIFY(empty.open(QIODevice::WriteOnly));
    empty.close();
    r = runCli({"decode", path("empty.rimu")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("is empty"));

    r = runCli({"simulate", "--duration", "1"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("exactly one of --out FILE or --pty"));

    r = runCli(
        {"simulate", "--duration", "1", "--fault", "b9.gyr.q:melt@x", "--out", path("f.rimu")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("b9.gyr.q:melt@x"));

    QFile cfg(path("bad.json"));
    QVERIFY(cfg.open(QIODevice::WriteOnly));
    cfg.write("{\"boards\": 3}");
    cfg.close();
    r = runCli({"simulate", "--config", path("bad.json"), "--out", path("g.rimu")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("bad.json") && r.err.contains("boards"), qPrintable(r.err));
  }

  // Issue #17 item 7: bad input that exited 0. Each is refused with one line and exit 1, and
  // the rule lives in the decoder, so every reading command refuses the same file.
  void badInputIsRefusedByEveryCommand() {
    auto write = [&](const QString& name, const QByteArray& b) {
      QFile f(path(name));
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(b);
    };
    // 3 of 4 rows malformed.
    write("bad-rows.csv", "t_s,gyr_x,gyr_y,gyr_z\n0,1,1,1\n0.01,x,1,1\n0.02,1\n0.03,1,1,1,1\n");
    for (const QStringList& cmd :
         {QStringList{"decode", path("bad-rows.csv"), "--stats"},
          QStringList{"allan", path("bad-rows.csv"), "--params"},
          QStringList{"export-hdf5", path("bad-rows.csv"), "--out", path("bad-rows.h5")}}) {
      const auto r = runCli(cmd);
      QVERIFY2(r.exitCode == 1, qPrintable(cmd.join(' ') + ": " + r.err));
      QVERIFY2(r.err.contains("bad-rows.csv: CSV: 3 of 4 data rows are malformed (more than 1 % "
                              "are refused); first: line 3"),
               qPrintable(r.err));
      QCOMPARE(r.err.count('\n'), 1);
    }
    // Time going backwards: an error naming the line, not gaps=19.
    QByteArray back = "t_s,gyr_x\n";
    for (int i = 0; i < 40; ++i) back += QByteArray::number(i % 20 * 0.01) + ",1\n";
    write("backwards.csv", back);
    auto r = runCli({"decode", path("backwards.csv"), "--stats"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("CSV line 22: time 0 s is before the previous row's 0.19 s (line 21); "
                            "time stamps must not go backwards"),
             qPrintable(r.err));
    // fuse --distribution --skip past the end: no table of NaN.
    QCOMPARE(runCli({"weights", RIMU_TEST_DATA "/fusion/allan-cube.json", "--method",
                     "inverse-variance", "--out", path("w.json")})
                 .exitCode,
             0);
    r = runCli({"fuse", clean_, "--weights", path("w.json"), "--distribution", "--skip", "5000"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("--skip 5000 s leaves no sample for --distribution: the recording "
                            "spans 119.992 s (15000 frames)"),
             qPrintable(r.err));
    QVERIFY(!r.out.contains("nan") && !r.out.contains("STIM300 reference"));
    // A random file given to rimu weights: our words, not nlohmann's.
    QByteArray noise(4096, 0);
    std::mt19937 rng(5);
    for (auto& c : noise) c = char(rng());
    write("random.bin", noise);
    r = runCli({"weights", path("random.bin"), "--method", "equal"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.startsWith("rimu weights: random.bin: not JSON, expected rimu allan --json "
                              "output"),
             qPrintable(r.err));
    QVERIFY2(!r.err.contains("json.exception"), qPrintable(r.err));
    QCOMPARE(r.err.count('\n'), 1);
    // record --port with a typo: fails and leaves no run1/ behind, so the retry is not refused.
    r = runCli({"record", "--port", path("no-such-tty"), "--out", path("run1")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("cannot open"), qPrintable(r.err));
    QVERIFY2(!QDir(path("run1")).exists(), qPrintable(r.err));
    QDir().mkpath(path("existing"));
    r = runCli({"record", "--port", path("no-such-tty"), "--out", path("existing")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(QDir(path("existing")).exists());
    QVERIFY(QDir(path("existing")).isEmpty());
    // --port takes network specs too, and says what it expects when one is malformed.
    r = runCli({"record", "--port", "tcp://127.0.0.1", "--out", path("run2")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("expected a port 1..65535 after the host"), qPrintable(r.err));
    QVERIFY(!QDir(path("run2")).exists());
  }

  void printedConfigRoundTrips() {
    auto r = runCli({"simulate", "--print-config"});
    QCOMPARE(r.exitCode, 0);
    QFile cfg(path("default.json"));
    QVERIFY(cfg.open(QIODevice::WriteOnly));
    cfg.write(r.out.toUtf8());
    cfg.close();
    const auto a = runCli({"simulate", "--config", path("default.json"), "--duration", "3", "--out",
                           path("cfg.rimu")});
    const auto b = runCli({"simulate", "--duration", "3", "--out", path("nocfg.rimu")});
    QCOMPARE(a.exitCode + b.exitCode, 0);
    QFile x(path("cfg.rimu")), y(path("nocfg.rimu"));
    QVERIFY(x.open(QIODevice::ReadOnly) && y.open(QIODevice::ReadOnly));
    QCOMPARE(x.readAll(), y.readAll());
  }

  void truthFileFollowsTheMotion() {
    const auto r = runCli({"simulate", "--profile", "turntable", "--duration", "60", "--out",
                           path("tt.rimu"), "--truth", path("tt.truth.csv")});
    QCOMPARE(r.exitCode, 0);
    QFile f(path("tt.truth.csv"));
    QVERIFY(f.open(QIODevice::ReadOnly));
    QCOMPARE(QString::fromUtf8(f.readLine()).trimmed(),
             QString("t_s,qw,qx,qy,qz,heading,pitch,roll"));
    int rows = 0;
    double maxRoll = 0;
    while (!f.atEnd()) {
      const QStringList c = QString::fromUtf8(f.readLine()).trimmed().split(',');
      QCOMPARE(c.size(), 8);
      const double qn = std::hypot(std::hypot(c[1].toDouble(), c[2].toDouble()),
                                   std::hypot(c[3].toDouble(), c[4].toDouble()));
      QVERIFY(std::abs(qn - 1) < 1e-6);
      maxRoll = std::max(maxRoll, std::abs(c[7].toDouble()));
      ++rows;
    }
    QCOMPARE(rows, 60 * 125);
    QVERIFY(maxRoll > 10);  // the turntable rolls the cube about x first

    // The sensors see the motion the truth file describes: on the +50 deg/s
    // plateau about x (t = 39..49 s, docs/simulator.md), the rate from
    // consecutive truth quaternions and the STIM300's x rate agree.
    const auto d = runCli({"decode", path("tt.rimu"), "--csv", path("tt.csv")});
    QCOMPARE(d.exitCode, 0);
    QFile c(path("tt.csv"));
    QVERIFY(c.open(QIODevice::ReadOnly));
    const QStringList header = QString::fromUtf8(c.readLine()).trimmed().split(',');
    const int sx = int(header.indexOf("stim.gyr.x")), b5x = int(header.indexOf("b5.gyr.x"));
    QVERIFY(sx > 0 && b5x > 0);
    double stimSum = 0, b5Sum = 0;
    int n = 0;
    while (!c.atEnd()) {
      const QStringList cols = QString::fromUtf8(c.readLine()).trimmed().split(',');
      const double t = cols[0].toDouble();
      if (t < 40 || t >= 48) continue;
      stimSum += cols[sx].toDouble();
      b5Sum += cols[b5x].toDouble();
      ++n;
    }
    QCOMPARE(n, 8 * 125);
    const double kRadToDeg = 180.0 / M_PI;
    // +50 deg/s plus Earth rate (< 0.005 deg/s); the STIM300's bias is tiny
    QVERIFY2(std::abs(stimSum / n * kRadToDeg - 50.0) < 0.02,
             qPrintable(QString::number(stimSum / n * kRadToDeg)));
    // board b5 sits on the +Z face (sensor axes = body axes): its x gyro sees
    // the same rate, off by its turn-on bias and scale error (< 1 deg/s)
    QVERIFY2(std::abs(b5Sum / n * kRadToDeg - 50.0) < 1.0,
             qPrintable(QString::number(b5Sum / n * kRadToDeg)));
  }
};

QTEST_GUILESS_MAIN(TestCliDecode)
#include "TestCliDecode.moc"
