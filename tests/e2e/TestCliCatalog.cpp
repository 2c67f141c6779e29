// SPDX-License-Identifier: GPL-3.0-or-later
// `rimu catalog` as a user runs it: import an Allan JSON and a weight table,
// list, show a board and a batch, compare two batches; garbage JSON, a
// corrupt catalog and bad options are one clear line and a non-zero exit.
#include <QDir>
#include <QFile>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QTest>

#include "CliRunner.h"

using rimu::test::runCli;

class TestCliCatalog : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString db_;
  QString allan_ = QStringLiteral(RIMU_TEST_DATA "/fusion/allan-cube.json");
  QString write(const char* name, const QByteArray& bytes) {
    QFile f(tmp_.filePath(name));
    f.open(QIODevice::WriteOnly);
    f.write(bytes);
    return f.fileName();
  }

 private slots:
  void initTestCase() { db_ = tmp_.filePath("cat.sqlite"); }

  void importListShowCompare() {
    auto r = runCli({"catalog", "import", allan_, "--batch", "A", "--serial", "b1=SN-A1", "--face",
                     "b1=+X", "--db", db_});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY(r.out.contains("imported session 1: 6 boards"));
    r = runCli({"catalog", "import", allan_, "--batch", "B", "--db", db_});
    QVERIFY(r.exitCode == 0);
    // The same source into the same batch again (a retry): nothing written, exit 0.
    r = runCli({"catalog", "import", allan_, "--batch", "A", "--db", db_});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY2(r.out.startsWith("already imported as session 1 of batch A (same source"),
             qPrintable(r.out));
    auto w = runCli({"weights", allan_, "--method", "inverse-variance", "--batch", "A", "--out",
                     tmp_.filePath("w.json")});
    QVERIFY2(w.exitCode == 0, qPrintable(w.err));
    r = runCli({"catalog", "import", tmp_.filePath("w.json"), "--session", "1", "--db", db_});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY(r.out.contains("weight table version 1 of batch A"));
    r = runCli({"catalog", "import", tmp_.filePath("w.json"), "--db", db_});
    QVERIFY(r.out.contains("version 2"));

    r = runCli({"catalog", "list", "batches", "--db", db_});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.out.contains(QRegularExpression("A\\s+6\\s+1\\s+2")));
    r = runCli({"catalog", "list", "boards", "--batch", "A", "--db", db_});
    QVERIFY(r.out.contains("SN-A1"));
    QVERIFY(r.out.contains("A-b6"));
    QVERIFY(!r.out.contains("B-b1"));
    r = runCli({"catalog", "list", "sessions", "--db", db_});
    QVERIFY(r.out.contains("allan"));

    r = runCli({"catalog", "show", "board", "SN-A1", "--db", db_});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.out.contains("face +X"));
    // b1.gyr.x N of the reference file: 0.1 deg/sqrt(h), interval 0.097 .. 0.103.
    QVERIFY2(r.out.contains(
                 QRegularExpression("gyr\\s+x\\s+N\\s+0.1\\s+0.097\\s+0.103\\s+deg/sqrt\\(h\\)")),
             qPrintable(r.out));
    r = runCli({"catalog", "show", "batch", "A", "--db", db_});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.out.contains("robust"));
    // Issue #17 item 10: the outlier flag says how to exclude the board, and the command works.
    QVERIFY2(r.out.contains("to leave an outlier out of the fusion"), qPrintable(r.out));
    const QString offer = "A-b5 (b5 in session 1): rimu weights " + allan_ +
                          " --method inverse-variance --exclude b5 --out weights.json";
    QVERIFY2(r.out.contains(offer), qPrintable(r.out));
    QStringList cmd = offer.section(": rimu ", 1).split(' ');
    cmd.last() = tmp_.filePath("no-b5.json");
    auto x = runCli(cmd);
    QVERIFY2(x.exitCode == 0, qPrintable(x.err));
    QVERIFY2(x.out.contains("excluded: b5"), qPrintable(x.out));
    r = runCli({"catalog", "compare", "A", "B", "--db", db_});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.out.contains("same"));
    QVERIFY(!r.out.contains("DIFFERS"));
  }

  // Issue #17 item 12: a plain Allan JSON import took no serials, faces or start time. Now
  // the recording its "input" names is read: DEVICE_INFO's serials and faces, the session
  // manifest's start (start_s, host clock) as UTC.
  void allanImportTakesSerialsFacesAndStartFromItsRecording() {
    const QString d = tmp_.filePath("sess");
    QVERIFY(QDir().mkpath(d));
    auto r = runCli({"simulate", "--duration", "30", "--seed", "6", "--out", d + "/stream.rimu"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    write("sess/manifest.json",
          "{\"format\": \"rimu-session\", \"version\": 1, \"stream\": \"stream.rimu\", "
          "\"start_s\": 1800000000, \"complete\": true, \"bytes\": 1, \"gaps\": [], "
          "\"events\": []}");
    const QString json = tmp_.filePath("sess-allan.json");
    r = runCli({"allan", d, "--json", json, "--channels", "b*.gyr.*"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    const QString db = tmp_.filePath("fill.sqlite");
    r = runCli({"catalog", "import", json, "--batch", "S", "--db", db});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = runCli({"catalog", "list", "boards", "--batch", "S", "--db", db});
    QVERIFY2(r.out.contains(QRegularExpression("SIM-B1\\s+S\\s+\\+X")), qPrintable(r.out));
    QVERIFY2(r.out.contains(QRegularExpression("SIM-B6\\s+S\\s+-Z")), qPrintable(r.out));
    r = runCli({"catalog", "list", "sessions", "--batch", "S", "--db", db});
    QVERIFY2(r.out.contains("2027-01-15T08:00:00Z"), qPrintable(r.out));
    // An Allan JSON whose recording is gone: imported, with a note saying what is missing.
    QFile::remove(d + "/stream.rimu");
    r = runCli({"catalog", "import", json, "--batch", "T", "--db", db});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY2(r.err.contains("note: the recording"), qPrintable(r.err));
  }

  // Calibrations (issue #10 item 7): import two versions of one cube and one
  // of another, list them, get the exact bytes back; a corrupt calibration is
  // refused with the calibration reader's one line.
  void calibrationsImportListShow() {
    const QString cdb = tmp_.filePath("cal.sqlite");
    // CRLF, a trailing blank line and a non-ASCII source: bytes, not a re-serialisation.
    const QByteArray cal =
        "{\r\n  \"format\": \"rimu-calibration\",\r\n  \"version\": 1,\r\n  \"reference\": "
        "\"stim\",\r\n  \"source\": \"tumble \xc2\xb0" "C.rimu\",\r\n  \"boards\": [\r\n    "
        "{\"id\": \"b1\", \"acc\": {\"bias_mg\": [1.5, -2, 0.25], \"scale_ppm\": [100, 0, -50], "
        "\"nonorth_mrad\": [0.1, 0, 0]}, \"latency_ms\": 2},\r\n    {\"id\": \"b2\", "
        "\"alignment_mrad\": [0.5, 0, -0.5]}\r\n  ]\r\n}\r\n\r\n";
    const QString file = write("cal.json", cal);
    auto r = runCli({"catalog", "import", allan_, "--batch", "C", "--db", cdb});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    r = runCli({"catalog", "import-calibration", file, "--cube", "CUBE-7", "--session", "1",
                "--date", "2026-12-01T08:00:00Z", "--db", cdb});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains("imported calibration 1: cube CUBE-7 version 1, 2 boards"),
             qPrintable(r.out));
    r = runCli({"catalog", "import-calibration", file, "--cube", "CUBE-7", "--db", cdb});
    QVERIFY(r.out.contains("version 2"));
    r = runCli({"catalog", "import-calibration", file, "--cube", "CUBE-8", "--db", cdb});
    QVERIFY(r.out.contains("cube CUBE-8 version 1"));

    r = runCli({"catalog", "calibrations", "--db", cdb});
    QCOMPARE(r.exitCode, 0);
    QCOMPARE(r.out.count('\n'), 4);  // header + 3
    QVERIFY2(r.out.contains(QRegularExpression(
                 "1\\s+CUBE-7\\s+1\\s+2026-12-01T08:00:00Z\\s+1\\s+stim\\s+b1\\(acc,latency\\) "
                 "b2\\(align\\)")),
             qPrintable(r.out));
    r = runCli({"catalog", "calibrations", "--cube", "CUBE-8", "--db", cdb});
    QCOMPARE(r.out.count('\n'), 2);
    QVERIFY(r.out.contains("CUBE-8"));
    QVERIFY(!r.out.contains("CUBE-7"));

    const QString back = tmp_.filePath("back.json");
    r = runCli({"catalog", "show-calibration", "1", "--out", back, "--db", cdb});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QFile f(back);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QCOMPARE(f.readAll(), cal);
    // The bytes back are a calibration every --calibration reader takes.
    r = runCli({"catalog", "show-calibration", "3", "--db", cdb});
    QCOMPARE(r.exitCode, 0);
    QCOMPARE(r.out.toUtf8(), cal);

    // Refused, one line each.
    const QString corrupt = write("corrupt-cal.json",
                                  "{\"version\": 1, \"boards\": [{\"id\": \"b1\", \"acc\": "
                                  "{\"bias_mg\": [1, 2]}}]}");
    r = runCli({"catalog", "import-calibration", corrupt, "--cube", "CUBE-7", "--db", cdb});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("corrupt-cal.json: calibration.boards[0].acc"), qPrintable(r.err));
    QCOMPARE(r.err.count('\n'), 1);
    r = runCli({"catalog", "import-calibration", file, "--db", cdb});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("--cube ID is required"));
    r = runCli({"catalog", "import-calibration", file, "--cube", "CUBE-7", "--session", "9",
                "--db", cdb});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("no session 9"));
    r = runCli({"catalog", "show-calibration", "77", "--db", cdb});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("no calibration 77"));
    r = runCli({"catalog", "show-calibration", "x1", "--db", cdb});
    QCOMPARE(r.exitCode, 2);
    r = runCli({"catalog", "calibrations", "--db", cdb});
    QCOMPARE(r.out.count('\n'), 4);  // nothing was added by the refusals
    r = runCli({"catalog", "--help"});
    for (const char* o : {"import-calibration", "show-calibration", "calibrations", "--cube",
                          "--date", "--out"})
      QVERIFY2(r.out.contains(o), o);
  }

  void badInputIsOneClearLine() {
    const QString garbage = write("garbage.json", "{\"channels\": [ {\"name\": 12 } ]");
    auto r = runCli({"catalog", "import", garbage, "--batch", "G", "--db", db_});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("garbage.json"), qPrintable(r.err));
    QCOMPARE(r.err.count('\n'), 1);
    const QString wrong = write("wrong.json",
                                "{\"channels\": [ {\"name\": \"b1.gyr.x\", "
                                "\"params\": {\"N\": {\"value\": 1, \"unit\": "
                                "\"mg\"}}} ]}");
    r = runCli({"catalog", "import", wrong, "--batch", "G", "--db", db_});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("$.channels[0].params.N.unit"), qPrintable(r.err));
    const QString binary = write("noise.bin", QByteArray(300, char(0xA5)));
    r = runCli({"catalog", "import", binary, "--batch", "G", "--db", db_});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("neither an Allan JSON"));
    r = runCli({"catalog", "import", allan_, "--db", db_});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("--batch NAME"));
    r = runCli({"catalog", "import", allan_, "--batch", "G", "--face", "b1=up", "--db", db_});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("+X -X +Y -Y +Z -Z"));
    r = runCli({"catalog", "frobnicate", "--db", db_});
    QCOMPARE(r.exitCode, 2);
    r = runCli({"catalog", "show", "board", "NOPE", "--db", db_});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("no board with serial 'NOPE'"));
    // A corrupt catalog file.
    const QString corrupt =
        write("corrupt.sqlite", QByteArray("SQLite format 3\0", 16) + QByteArray(5000, char(0x11)));
    r = runCli({"catalog", "list", "batches", "--db", corrupt});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("corrupt"), qPrintable(r.err));
    QCOMPARE(r.err.count('\n'), 1);
    // --help lists every option.
    r = runCli({"catalog", "--help"});
    QCOMPARE(r.exitCode, 0);
    for (const char* o :
         {"--db", "--batch", "--serial", "--face", "--kind", "--start", "--session", "--sigma"})
      QVERIFY(r.out.contains(o));
  }
};

QTEST_GUILESS_MAIN(TestCliCatalog)
#include "TestCliCatalog.moc"
