// SPDX-License-Identifier: GPL-3.0-or-later
// Batch characterization the two ways labs run it (issue 22 item 4,
// docs/catalog.md "Batch characterization"): six simulated recordings
// characterized by docs/examples/characterize-parallel.sh (GNU parallel, two
// jobs at a time) into the PostgreSQL catalog of the test cluster, and by
// docs/examples/characterize-array.sbatch, both submitted to a real
// single-node Slurm (tests/support/slurm-cluster: slurmctld, slurmd and munge
// of Debian's slurm-wlm, started in about a second) as a six-task array, two
// at a time, into PostgreSQL, and run as its tasks would be run
// (SLURM_ARRAY_TASK_ID 0..5) into SQLite; each catalog must equal a
// sequential run's, value for value. Run again, they measure and import
// nothing twice; a bad recording fails its own job only, with exit 1, and an
// unreachable catalog with 75 (retry).
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QTemporaryDir>
#include <QScopeGuard>
#include <QTest>
#include <QCoreApplication>
#include <map>
#include <tuple>

#include "CliRunner.h"
#include "PgTestDb.h"
#include "catalog/Catalog.h"

using namespace rimu;
using rimu::test::runCli;

namespace {
constexpr int kRecordings = 6;
const QString kExamples = QStringLiteral(RIMU_SOURCE_DIR "/docs/examples/");

test::CliResult runScript(const QString& script, const QStringList& args,
                          const QMap<QString, QString>& env = {}) {
  QProcess p;
  QProcessEnvironment e = QProcessEnvironment::systemEnvironment();
  e.insert("RIMU", QStringLiteral(RIMU_CLI));
  e.insert("RIMU_DURATION", "20");
  e.insert("RIMU_CHARACTERIZE_OPTS", "--no-warmup");
  for (auto it = env.begin(); it != env.end(); ++it) e.insert(it.key(), it.value());
  p.setProcessEnvironment(e);
  p.start(script, args);
  test::CliResult r;
  if (!p.waitForStarted(10000)) return r;
  if (!p.waitForFinished(600000)) {
    p.kill();
    p.waitForFinished(5000);
    return r;
  }
  r.exitCode = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  r.out = QString::fromUtf8(p.readAllStandardOutput());
  r.err = QString::fromUtf8(p.readAllStandardError());
  return r;
}

// What a catalog holds for batch LAB, independent of import order: per
// (board, recording) every term's determination, value and interval.
using Key = std::tuple<std::string, std::string, std::string, std::string, char>;
struct Value {
  bool determined;
  double value, lo, hi;
  bool operator==(const Value&) const = default;
};
std::map<Key, Value> contents(const QString& where, int* sessions) {
  std::map<Key, Value> m;
  auto c = catalog::Catalog::open(where);
  if (!c) qFatal("%s", c.error().message.c_str());
  auto all = c->sessions("LAB");
  auto boards = c->boards("LAB");
  if (!all || !boards) qFatal("%s: cannot list batch LAB", qPrintable(where));
  *sessions = int(all->size());
  for (const auto& b : *boards) {
    auto h = c->boardHistory(b.serial);
    if (!h) qFatal("%s", h.error().message.c_str());
    for (const auto& s : h->sessions)
      for (const auto& n : s.noise)
        m[{b.serial, QFileInfo(QString::fromStdString(s.session.file)).fileName().toStdString(),
           n.sensor, n.axis, allan::termName(n.term)[0]}] = {
            n.value.determined, n.value.value_si, n.value.lo_si, n.value.hi_si};
  }
  return m;
}
}  // namespace

class TestBatchCharacterize : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  const QString pg_ = qEnvironmentVariable("RIMU_TEST_PG");
  QString rec(int i) const { return tmp_.filePath(QStringLiteral("rec/cube%1.rimu").arg(i)); }
  std::map<Key, Value> reference_;

 private slots:
  void initTestCase() {
    QVERIFY2(!pg_.isEmpty(), "RIMU_TEST_PG: the ctest fixture 'postgresql' names the cluster");
    QVERIFY(rimu::test::pgResetSchema(pg_));
    QVERIFY(QDir().mkpath(tmp_.filePath("rec")));
    for (int i = 1; i <= kRecordings; ++i) {
      auto r = runCli({"simulate", "--duration", "40", "--seed", QString::number(i), "--out", rec(i)});
      QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    }
    // The reference: one job after the other into SQLite.
    for (int i = 1; i <= kRecordings; ++i) {
      auto r = runCli({"characterize", "--input", rec(i), "--duration", "20", "--no-warmup",
                       "--quiet", "--out", tmp_.filePath(QStringLiteral("seq/cube%1").arg(i)),
                       "--catalog", tmp_.filePath("seq.sqlite"), "--batch", "LAB"});
      QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    }
    int n = 0;
    reference_ = contents(tmp_.filePath("seq.sqlite"), &n);
    QCOMPARE(n, kRecordings);
    QVERIFY(reference_.size() > size_t(kRecordings * 6 * 6));  // six boards, gyr+acc x/y/z
  }

  void gnuParallelIntoPostgresqlEqualsTheSequentialRun() {
    auto r = runScript(kExamples + "characterize-parallel.sh",
                       {tmp_.filePath("rec"), tmp_.filePath("par"), pg_, "LAB", "2"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    int n = 0;
    const auto got = contents(pg_, &n);
    QCOMPARE(n, kRecordings);
    QCOMPARE(got.size(), reference_.size());
    QVERIFY(got == reference_);
    // Again: nothing measured, nothing imported twice.
    r = runScript(kExamples + "characterize-parallel.sh",
                  {tmp_.filePath("rec"), tmp_.filePath("par"), pg_, "LAB", "2"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY(contents(pg_, &n) == reference_);
    QCOMPARE(n, kRecordings);
  }

  // A real Slurm: `sbatch --array=0-5%2 --wait` of the example script.
  void slurmArrayJobIntoPostgresqlEqualsTheSequentialRun() {
    const QString script = QStringLiteral(RIMU_SOURCE_DIR "/tests/support/slurm-cluster");
    const QString dir = tmp_.filePath("slurm");
    // Ports of this run's own (another tree's test may run beside it).
    const QString port = QString::number(20000 + 2 * (QCoreApplication::applicationPid() % 10000));
    auto up = rimu::test::runProgram(script, {"start", dir, port});
    if (up.exitCode == 77) QSKIP(qPrintable("no Slurm here: " + up.err.trimmed()));
    QVERIFY2(up.exitCode == 0, qPrintable(up.err));
    const auto down = qScopeGuard([&] { rimu::test::runProgram(script, {"stop", dir}); });
    QVERIFY(rimu::test::pgResetSchema(pg_));
    QFile list(tmp_.filePath("slurm-list.txt"));
    QVERIFY(list.open(QIODevice::WriteOnly));
    for (int i = 1; i <= kRecordings; ++i) list.write((rec(i) + "\n").toUtf8());
    list.close();
    QVERIFY(QDir().mkpath(tmp_.filePath("slurm-logs")));
    const QMap<QString, QString> env{{"SLURM_CONF", up.out.trimmed()}};
    for (int pass = 0; pass < 2; ++pass) {  // submitted again: nothing twice
      auto r = runScript("sbatch",
                         {"--wait", "--array=0-" + QString::number(kRecordings - 1) + "%2",
                          "--chdir", tmp_.filePath("slurm-logs"), kExamples + "characterize-array.sbatch",
                          list.fileName(), tmp_.filePath("slurm-out"), pg_, "LAB"},
                         env);
      QVERIFY2(r.exitCode == 0, qPrintable(r.out + r.err));
      int n = 0;
      QVERIFY(contents(pg_, &n) == reference_);
      QCOMPARE(n, kRecordings);
    }
    // One log per task and submission, as the script's #SBATCH --output names it.
    QCOMPARE(QDir(tmp_.filePath("slurm-logs")).entryList({"rimu-characterize-*.log"}).size(),
             2 * kRecordings);
  }

  // The array script without Slurm, task by task (what a user can try on a laptop).
  void slurmArrayTasksEqualTheSequentialRun() {
    QFile list(tmp_.filePath("list.txt"));
    QVERIFY(list.open(QIODevice::WriteOnly));
    for (int i = 1; i <= kRecordings; ++i) list.write((rec(i) + "\n").toUtf8());
    list.close();
    const QString db = tmp_.filePath("array.sqlite");
    // Twice over every task (a re-submitted array): the second pass adds nothing.
    for (int pass = 0; pass < 2; ++pass)
      for (int task = 0; task < kRecordings; ++task) {
        auto r = runScript(kExamples + "characterize-array.sbatch",
                           {list.fileName(), tmp_.filePath("array"), db, "LAB"},
                           {{"SLURM_ARRAY_TASK_ID", QString::number(task)}});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
      }
    auto r = runScript(kExamples + "characterize-array.sbatch",
                       {list.fileName(), tmp_.filePath("array"), db, "LAB"},
                       {{"SLURM_ARRAY_TASK_ID", QString::number(kRecordings)}});
    QCOMPARE(r.exitCode, 1);  // no such line: fails for good
    int n = 0;
    QVERIFY(contents(db, &n) == reference_);
    QCOMPARE(n, kRecordings);
  }

  // Exit codes a scheduler acts on.
  void badInputFailsForGoodAnUnreachableCatalogIsARetry() {
    QFile bad(tmp_.filePath("bad/broken.rimu"));
    QVERIFY(QDir().mkpath(tmp_.filePath("bad")));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("not a recording at all\n");
    bad.close();
    auto r = runCli({"characterize", "--input", bad.fileName(), "--duration", "20", "--out",
                     tmp_.filePath("bad-out"), "--catalog", tmp_.filePath("x.sqlite"), "--batch",
                     "LAB"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.trimmed().count('\n') == 0, qPrintable(r.err));
    r = runCli({"characterize", "--input", rec(1), "--duration", "20", "--no-warmup", "--quiet",
                "--out", tmp_.filePath("retry"), "--catalog",
                "postgresql://nobody@/rimu?host=" + tmp_.filePath("no-server"), "--batch", "LAB"});
    QCOMPARE(r.exitCode, 75);
    const QString last = r.err.trimmed().split('\n').last();  // the error, one line
    QVERIFY2(last.startsWith("rimu characterize: --catalog: catalog postgresql://nobody@") &&
                 last.contains("cannot open"),
             qPrintable(r.err));
    // A refusal is no reason to retry: exit 1 (a password in the URL, say).
    r = runCli({"characterize", "--input", rec(1), "--duration", "20", "--no-warmup", "--quiet",
                "--out", tmp_.filePath("retry"), "--catalog", "postgresql://u:s3cret@/rimu?host=/nowhere",
                "--batch", "LAB"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("pgpass") && !r.err.contains("s3cret"), qPrintable(r.err));
    // The retry, once the catalog is there, imports without measuring again.
    r = runCli({"characterize", "--input", rec(1), "--duration", "20", "--no-warmup", "--out",
                tmp_.filePath("retry"), "--catalog", tmp_.filePath("retry.sqlite"), "--batch",
                "LAB"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY2(r.err.contains("already holds the complete results"), qPrintable(r.err));
    QVERIFY2(r.err.contains("imported as session 1 of batch LAB"), qPrintable(r.err));
    r = runCli({"characterize", "--input", rec(1), "--duration", "20", "--out",
                tmp_.filePath("retry"), "--catalog", tmp_.filePath("retry.sqlite")});
    QCOMPARE(r.exitCode, 2);  // --catalog without --batch: usage
  }
};

QTEST_GUILESS_MAIN(TestBatchCharacterize)
#include "TestBatchCharacterize.moc"
