// SPDX-License-Identifier: GPL-3.0-or-later
// `rimu catalog` as a user runs it: import an Allan JSON and a weight table,
// list, show a board and a batch, compare two batches; garbage JSON, a
// corrupt catalog and bad options are one clear line and a non-zero exit.
#include <QFile>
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
    r = runCli({"catalog", "compare", "A", "B", "--db", db_});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.out.contains("same"));
    QVERIFY(!r.out.contains("DIFFERS"));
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
