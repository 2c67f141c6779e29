// SPDX-License-Identifier: GPL-3.0-or-later
// End to end through the command line: rimu weights (the predicted-noise
// table, refusals, mounting files), rimu export to every format, rimu check
// on every format and on a blob with each byte changed, the generated C
// header compiled by `cc -std=c99 -Wall -Wextra -Werror` against the blob,
// and a real `rimu simulate | rimu allan --json` run.
#include <QDir>
#include <QFile>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QRegularExpression>
#include <QTest>
#include <cmath>
#include <nlohmann/json.hpp>

#include "CliRunner.h"
#include "fusion/WeightFiles.h"
#include "fusion/WeightTable.h"

using rimu::test::runCli;

namespace {
QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}
bool writeAll(const QString& path, const QByteArray& bytes) {
  QFile f(path);
  return f.open(QIODevice::WriteOnly) && f.write(bytes) == bytes.size();
}
QString g4(double v) { return QString::asprintf("%.4g", v); }
// The table row of one sensor and axis in the N block.
QString row(const QString& out, const QString& sensor, const QString& axis, int block = 0) {
  int from = block == 0 ? out.indexOf("white noise N") : out.indexOf("bias instability B");
  for (const QString& l : out.mid(from).split('\n'))
    if (l.startsWith(sensor.leftJustified(6) + " " + axis.leftJustified(4) + " ")) return l;
  return {};
}
}  // namespace

class TestCliWeights : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  const QString allan_ = QStringLiteral(RIMU_TEST_DATA "/fusion/allan-cube.json");
  QString path(const QString& name) const { return dir_.filePath(name); }

 private slots:
  void initTestCase() { QVERIFY(dir_.isValid()); }

  void weightsPrintsThePredictionAndWritesTheTable() {
    const auto r = runCli({"weights", allan_, "--method", "inverse-variance", "--batch", "B1",
                           "--out", path("w.json")});
    QCOMPARE(r.exitCode, 0);
    QVERIFY2(r.err.isEmpty(), r.err.toUtf8());
    QVERIFY(
        r.out.startsWith("predicted fused noise per body axis (6 boards, allan-cube.json "
                         "(input hand-written.rimu, skip 0 s); * = --method)\nwhite noise N\n"));
    QVERIFY(r.out.contains("inverse-variance*"));
    // Body x of the gyros: sensor z on b1 (+X) and b2 (-X), sensor x on b3..b6
    // (hardware.md 3.1): N = 0.12, 0.11, 0.14, 0.11, 0.13, 0.12 deg/sqrt(h).
    const double n[6] = {0.12, 0.11, 0.14, 0.11, 0.13, 0.12};
    double inv = 0, sum = 0;
    for (double v : n) inv += 1 / (v * v), sum += v * v;
    const QString gx = row(r.out, "gyr", "x");
    QVERIFY2(gx.contains(" " + g4(1 / std::sqrt(inv)) + " "), gx.toUtf8());     // inverse variance
    QVERIFY2(gx.contains(" " + g4(std::sqrt(sum) / 6) + " "), gx.toUtf8());     // equal
    QVERIFY2(gx.contains(" 0.11 (b2) "), gx.toUtf8());                          // best board
    QVERIFY2(gx.contains(" " + g4(0.11 / std::sqrt(6.0)) + " "), gx.toUtf8());  // sqrt(n) bound
    QVERIFY(gx.endsWith("deg/sqrt(h)"));
    QVERIFY(row(r.out, "acc", "z").endsWith("m/s/sqrt(h)"));
    QVERIFY(row(r.out, "gyr", "y", 1).endsWith("deg/h"));
    QVERIFY(row(r.out, "acc", "y", 1).endsWith("mg"));
    QVERIFY(r.out.contains("wrote " + path("w.json") + ": inverse-variance weights, 6 boards\n"));
    // The file is what the library computes from the same input.
    auto t = rimu::fusion::parseWeightsJson(readAll(path("w.json")).toStdString());
    QVERIFY2(t, t ? "" : t.error().message.c_str());
    QCOMPARE(QString::fromStdString(t->batch), QString("B1"));
    QCOMPARE(t->rate_hz, 125.0);
    QCOMPARE(t->created_utc.size(), size_t(20));
    double w0 = (1 / (0.12 * 0.12)) / inv;
    QVERIFY(std::abs(t->weights[0][0][0] - w0) < 1e-12);
  }

  void paperAndEqualAndUsageErrors() {
    auto r = runCli({"weights", allan_, "--method", "paper", "--out", path("wp.json")});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.out.contains("paper*"));
    auto t = rimu::fusion::parseWeightsJson(readAll(path("wp.json")).toStdString());
    QVERIFY(t && t->method == rimu::fusion::Method::Paper);
    r = runCli({"weights", allan_, "--method", "equal"});
    QCOMPARE(r.exitCode, 0);
    r = runCli({"weights", allan_});
    QCOMPARE(r.exitCode, 2);
    QCOMPARE(r.err,
             QString("rimu weights: --method is required: paper, inverse-variance or equal\n"));
    r = runCli({"weights", allan_, "--method", "median"});
    QCOMPARE(r.exitCode, 2);
    QCOMPARE(r.err, QString("rimu weights: --method: expected paper, inverse-variance or equal, "
                            "got \"median\"\n"));
    r = runCli({"weights", path("missing.json"), "--method", "equal"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.startsWith("rimu weights: cannot open " + path("missing.json") + ": "),
             qPrintable(r.err));
  }

  void notDeterminedIsRefusedWithTheReason() {
    nlohmann::json j = nlohmann::json::parse(readAll(allan_).toStdString());
    for (auto& c : j["channels"])
      if (c["name"] == "b3.gyr.x") {
        c["params"]["B"] = nullptr;
        c["not_determined"]["B"] = "its flat slope region is not reached";
      }
    QVERIFY(writeAll(path("noB.json"), QByteArray::fromStdString(j.dump())));
    auto r = runCli({"weights", path("noB.json"), "--method", "paper", "--out", path("x.json")});
    QCOMPARE(r.exitCode, 1);
    // b3 is on +Y: its sensor x is body x.
    const QString why =
        "paper weights need B and N of every board: b3 gyr body x: B not "
        "determined (b3.gyr.x: its flat slope region is not reached)";
    QCOMPARE(r.err, "rimu weights: " + why + "\n");
    QVERIFY(r.out.contains("refused: " + why + "\n"));
    QVERIFY(row(r.out, "gyr", "x").contains(" refused "));
    QVERIFY(!QFile::exists(path("x.json")));
    // Inverse variance does not need B.
    r = runCli({"weights", path("noB.json"), "--method", "inverse-variance"});
    QCOMPARE(r.exitCode, 0);
  }

  void inconsistentParameterIsRefusedOrWarned() {
    // Issue 18 item 5: the weights say what they rest on, per board and
    // axis, and a method resting on a parameter marked inconsistent (the
    // fitted model leaves the data's band; value from the read-out) is
    // refused unless --accept-readout, which warns.
    nlohmann::json j = nlohmann::json::parse(readAll(allan_).toStdString());
    for (auto& c : j["channels"])
      if (c["name"] == "b2.acc.z") {
        c["params"]["B"]["source"] = "readout";
        c["params"]["B"]["inconsistent"] = true;
        c["params"]["B"]["note"] = "the fitted model leaves the data's 68.3 % band at tau = 41 .. 164 s";
      }
    QVERIFY(writeAll(path("incons.json"), QByteArray::fromStdString(j.dump())));
    auto r = runCli({"weights", path("incons.json"), "--method", "paper", "--out", path("i.json")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.startsWith("rimu weights: refused: the paper weights rest on 1 parameter(s) "
                              "marked inconsistent: b2.acc.z B (readout: the fitted model leaves"),
             qPrintable(r.err));
    QCOMPARE(r.err.count('\n'), 1);  // one line
    QVERIFY(!QFile::exists(path("i.json")));
    // The provenance table: per board and axis, fit / readout / -.
    QVERIFY(r.out.contains("parameters per board and axis"));
    QVERIFY(r.out.contains(QRegularExpression("\\nb2\\.acc\\.z +fit +readout! +fit")));
    QVERIFY(r.out.contains(QRegularExpression("\\nb1\\.gyr\\.x +fit +fit +")));
    // --accept-readout: the weights, with a warning.
    r = runCli({"weights", path("incons.json"), "--method", "paper", "--accept-readout", "--out",
                path("i.json")});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.err.startsWith("rimu weights: warning: the paper weights rest on 1 parameter(s)"));
    QVERIFY(QFile::exists(path("i.json")));
    // A method that does not need B is not affected.
    r = runCli({"weights", path("incons.json"), "--method", "inverse-variance"});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.err.isEmpty());
  }

  void mountingFileChangesTheBodyAxes() {
    // b1 on +Z instead of +X: its body x is now sensor x (N 0.10, the best).
    QVERIFY(writeAll(path("m.json"), R"({"boards": [{"face": "+Z"}, {"face": "-X"}, {"face": "+Y"},
        {"face": "-Y"}, {"id": "b5", "face": "+Z"}, {"face": "-Z", "serial": "SN6"}]})"));
    auto r = runCli({"weights", allan_, "--method", "inverse-variance", "--mounting",
                     path("m.json"), "--out", path("wm.json")});
    QCOMPARE(r.exitCode, 0);
    QVERIFY2(row(r.out, "gyr", "x").contains(" 0.1 (b1) "), r.out.toUtf8());
    auto t = rimu::fusion::parseWeightsJson(readAll(path("wm.json")).toStdString());
    QVERIFY(t);
    QCOMPARE(QString::fromStdString(t->serials[5]), QString("SN6"));
    QVERIFY(writeAll(path("m5.json"), R"({"boards": [{}, {}, {}, {}, {}]})"));
    r = runCli({"weights", allan_, "--method", "equal", "--mounting", path("m5.json")});
    QCOMPARE(r.exitCode, 1);
    QCOMPARE(r.err, QString("rimu weights: mounting: no board b6 (allan-cube.json (input "
                            "hand-written.rimu, skip 0 s) has channels for it; the mounting has "
                            "5 boards)\n"));
    QVERIFY(writeAll(path("mbad.json"), R"({"boards": [{"face": "up"}]})"));
    r = runCli({"weights", allan_, "--method", "equal", "--mounting", path("mbad.json")});
    QCOMPARE(r.exitCode, 1);
    QCOMPARE(r.err, "rimu weights: " + path("mbad.json") +
                        ": mounting: boards[0].face: expected a face +X, -X, +Y, -Y, +Z, -Z or "
                        "none, got \"up\"\n");
  }

  void exportEveryFormatAndCheckIt() {
    QVERIFY(runCli({"weights", allan_, "--method", "inverse-variance", "--out", path("w.json")})
                .exitCode == 0);
    const char* formats[4] = {"json", "c-header", "blob", "kalibr"};
    const char* files[4] = {"out.json", "rimu_weights.h", "w.bin", "imu.yaml"};
    for (int i = 0; i < 4; ++i) {
      const auto r =
          runCli({"export", path("w.json"), "--format", formats[i], "--out", path(files[i])});
      QVERIFY2(r.exitCode == 0, r.err.toUtf8());
      const auto c = runCli({"check", path(files[i])});
      QVERIFY2(c.exitCode == 0, c.err.toUtf8());
      QVERIFY(c.out.startsWith(path(files[i]) + ": valid "));
      QVERIFY(c.out.endsWith(QString("(%1)\n").arg(formats[i])));
    }
    QCOMPARE(readAll(path("out.json")), readAll(path("w.json")));
    QCOMPARE(readAll(path("w.bin")).size(), 232);
    // The same CRC everywhere.
    auto t = rimu::fusion::parseWeightsJson(readAll(path("w.json")).toStdString());
    QVERIFY(t);
    const QString crc = QString::asprintf("CRC-32 0x%08X", *rimu::fusion::blobCrc(*t));
    for (const char* f : {"w.json", "rimu_weights.h", "w.bin"})
      QVERIFY(runCli({"check", path(f)}).out.contains(crc));
    // Kalibr: the fused prediction, largest axis, SI; update_rate from the data or --rate.
    auto k = rimu::fusion::parseKalibrYaml(readAll(path("imu.yaml")).toStdString());
    QVERIFY(k);
    QCOMPARE(k->gyroscope_noise_density, rimu::fusion::kalibrFor(*t)->gyroscope_noise_density);
    QCOMPARE(k->update_rate, 125.0);
    QVERIFY(runCli({"export", path("w.json"), "--format", "kalibr", "--out", path("k2.yaml"),
                    "--rate", "250"})
                .exitCode == 0);
    QCOMPARE(rimu::fusion::parseKalibrYaml(readAll(path("k2.yaml")).toStdString())->update_rate,
             250.0);
    // From a blob the header and blob can be re-exported, Kalibr cannot.
    QVERIFY(
        runCli({"export", path("w.bin"), "--format", "c-header", "--out", path("h2.h")}).exitCode ==
        0);
    const auto r =
        runCli({"export", path("w.bin"), "--format", "kalibr", "--out", path("k3.yaml")});
    QCOMPARE(r.exitCode, 1);
    QCOMPARE(r.err, QString("rimu export: kalibr: the weight table holds no noise parameters (a "
                            "blob or C header has only weights): export from the weight JSON\n"));
    QCOMPARE(runCli({"export", path("w.json"), "--format", "yaml", "--out", path("z")}).exitCode,
             2);
    QCOMPARE(runCli({"export", path("w.json"), "--format", "blob", "--out", "-"}).exitCode, 2);
  }

  void generatedHeaderCompilesAsStrictC99() {
    const QString cc = QStandardPaths::findExecutable("cc");
    if (cc.isEmpty()) QSKIP("no C compiler 'cc' on this machine");
    QVERIFY(runCli({"weights", allan_, "--method", "paper", "--out", path("wc.json")}).exitCode ==
            0);
    QVERIFY(
        runCli({"export", path("wc.json"), "--format", "c-header", "--out", path("rimu_weights.h")})
            .exitCode == 0);
    QVERIFY(
        runCli({"export", path("wc.json"), "--format", "blob", "--out", path("wc.bin")}).exitCode ==
        0);
    // Firmware side: the compiled-in weights equal the blob's, CRC included,
    // read with the C99 reader of rimu_protocol.h.
    QVERIFY(writeAll(path("main.c"), R"(#include <stdio.h>
#include "protocol/rimu_protocol.h"
#include "rimu_weights.h"
int main(int argc, char **argv) {
  static uint8_t buf[RIMU_WBLOB_MAX_SIZE + 1];
  rimu_weights w;
  unsigned s, b, k;
  size_t n;
  FILE *f = argc > 1 ? fopen(argv[1], "rb") : NULL;
  if (!f) return 10;
  n = fread(buf, 1, sizeof buf, f);
  fclose(f);
  if (rimu_weights_parse(buf, n, &w) != RIMU_WBLOB_OK) return 11;
  if (w.crc != RIMU_WEIGHTS_CRC32 || w.n_boards != RIMU_WEIGHTS_N_BOARDS) return 12;
  for (s = 0; s < 3u; ++s)
    for (b = 0; b < RIMU_WEIGHTS_N_BOARDS; ++b)
      for (k = 0; k < 3u; ++k)
        if (w.w[s][b][k] != rimu_weight(s, b, k)) return 13;
  printf("ok %u\n", (unsigned)w.n_boards);
  return 0;
}
)"));
    // A unit that includes the header and uses none of it: no unused warnings.
    QVERIFY(writeAll(path("unused.c"),
                     "#include \"rimu_weights.h\"\nint rimu_unused(void);\n"
                     "int rimu_unused(void) { return RIMU_WEIGHTS_N_BOARDS; }\n"));
    const QString core = QDir(QStringLiteral(RIMU_TEST_DATA "/../../core")).absolutePath();
    QProcess p;
    p.setWorkingDirectory(dir_.path());
    p.start(cc, {"-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic-errors", "-I", core, "-I",
                 dir_.path(), "main.c", "unused.c", "-o", "fwcheck"});
    QVERIFY(p.waitForFinished(60000));
    QVERIFY2(p.exitCode() == 0, p.readAllStandardError().constData());
    QProcess run;
    run.start(path("fwcheck"), {path("wc.bin")});
    QVERIFY(run.waitForFinished(10000));
    QCOMPARE(run.exitCode(), 0);
    QCOMPARE(QString::fromUtf8(run.readAllStandardOutput()), QString("ok 6\n"));
  }

  void checkRejectsEverySingleByteChange() {
    QVERIFY(runCli({"weights", allan_, "--method", "inverse-variance", "--out", path("w.json")})
                .exitCode == 0);
    QVERIFY(
        runCli({"export", path("w.json"), "--format", "blob", "--out", path("w.bin")}).exitCode ==
        0);
    const QByteArray good = readAll(path("w.bin"));
    QCOMPARE(good.size(), 232);
    // One byte of every field of the blob (magic, version, board count,
    // sensor count, reserved, weights of each sensor, CRC): the CLI's exit
    // code and message. Every byte with four flips each is the unit test's
    // (test_weight_files everySingleByteChangeIsRejected), without a process
    // per byte, which made this test outlast its timeout under load.
    int rejected = 0;
    for (int i : {0, 3, 4, 6, 8, 10, 12, 79, 85, 157, 227, 228, 231}) {
      QByteArray bad = good;
      bad[i] = char(bad[i] ^ 0x10);
      QVERIFY(writeAll(path("bad.bin"), bad));
      const auto r = runCli({"check", path("bad.bin")});
      QVERIFY2(r.exitCode == 1, QByteArray::number(i));
      QVERIFY2(r.err.startsWith("rimu check: " + path("bad.bin") + ": "), r.err.toUtf8());
      QVERIFY(r.out.isEmpty());
      ++rejected;
    }
    QCOMPARE(rejected, 13);
    QByteArray bad = good;
    bad[100] = char(bad[100] ^ 1);
    QVERIFY(writeAll(path("bad.bin"), bad));
    QVERIFY(runCli({"check", path("bad.bin")}).err.contains("): the blob is damaged\n"));
  }

  void checkNamesTheProblem() {
    QVERIFY(runCli({"weights", allan_, "--method", "equal", "--out", path("we.json")}).exitCode ==
            0);
    QByteArray j = readAll(path("we.json"));
    j.replace("\"schema_version\": 1", "\"schema_version\": 3");
    QVERIFY(writeAll(path("v3.json"), j));
    auto r = runCli({"check", path("v3.json")});
    QCOMPARE(r.exitCode, 1);
    QCOMPARE(r.err, "rimu check: " + path("v3.json") +
                        ": weights JSON: schema_version: expected 1, got 3\n");
    QVERIFY(writeAll(path("junk.txt"), "hello\n"));
    r = runCli({"check", path("junk.txt")});
    QCOMPARE(r.exitCode, 1);
    QCOMPARE(r.err, "rimu check: " + path("junk.txt") +
                        ": not a RIMU weight file: expected weights JSON ('{'), a C header, a "
                        "RIMW blob or a Kalibr imu.yaml\n");
    QCOMPARE(runCli({"check"}).exitCode, 2);
    QCOMPARE(runCli({"check", path("nope")}).exitCode, 1);
  }

  // The real pipeline: simulate -> rimu allan --json -> rimu weights. One
  // minute of data determines N but never K (the +1/2 region starts after
  // hours), so the Kalibr export is refused with the reason.
  void fromARealAllanRun() {
    QVERIFY(
        runCli({"simulate", "--duration", "60", "--seed", "3", "--out", path("s.rimu")}).exitCode ==
        0);
    auto r = runCli(
        {"allan", path("s.rimu"), "--channels", "b*.gyr.*,b*.acc.*", "--json", path("allan.json")});
    QVERIFY2(r.exitCode == 0, r.err.toUtf8());
    r = runCli(
        {"weights", path("allan.json"), "--method", "inverse-variance", "--out", path("ws.json")});
    QVERIFY2(r.exitCode == 0, r.err.toUtf8());
    QVERIFY2(r.out.contains("(6 boards, allan.json (input ") && r.out.contains("s.rimu, skip 0 s)"),
             r.out.toUtf8());
    auto t = rimu::fusion::parseWeightsJson(readAll(path("ws.json")).toStdString());
    QVERIFY(t);
    // Inverse variance beats the best single board on every axis.
    const auto fused = rimu::fusion::predictFused(*t);
    for (int s = 0; s < 2; ++s)
      for (int k = 0; k < 3; ++k) {
        const auto best = rimu::fusion::bestSingleBoard(
            rimu::fusion::axisNoise(*t, static_cast<rimu::fusion::Sensor>(s), k));
        QVERIFY(*fused[size_t(s)][size_t(k)].N < *best.value);
        QVERIFY(*fused[size_t(s)][size_t(k)].N >= *best.sqrt_n_bound);
      }
    r = runCli({"export", path("ws.json"), "--format", "kalibr", "--out", path("k.yaml")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.startsWith("rimu export: kalibr: accelerometer_random_walk needs the rate "
                              "random walk K of every acc body axis: body x: K not determined ("),
             r.err.toUtf8());
    QVERIFY(!QFile::exists(path("k.yaml")));
  }
};

QTEST_GUILESS_MAIN(TestCliWeights)
#include "TestCliWeights.moc"
