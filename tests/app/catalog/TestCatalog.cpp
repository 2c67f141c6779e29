// SPDX-License-Identifier: GPL-3.0-or-later
// The catalog on real SQLite files and, when RIMU_TEST_PG names a throwaway
// PostgreSQL cluster (tests/support/pg-cluster, the ctest fixture of
// tests/app/catalog/CMakeLists.txt), on a real PostgreSQL server: the same
// tests for both dialects where they apply. Migrations (fresh, from version 1,
// a newer database refused, two clients at once), corrupt and truncated
// files, imports (two writers at once, the same source twice), a board's
// history, outliers by robust sigma, two batches compared, versioned weight
// tables, hostile names, the PostgreSQL roles and URL rules, and the Allan
// JSON parser's errors.
#include <QCoreApplication>
#include <QFile>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QSqlError>
#include <QTest>
#include <QUrl>
#include <QUrlQuery>
#include <atomic>
#include <cmath>
#include <mutex>
#include <set>
#include <thread>

#include "PgTestDb.h"
#include "SyntheticAllan.h"
#include "catalog/Catalog.h"
#include "calib/Calibration.h"
#include "common/Statistics.h"
#include "fusion/WeightFiles.h"

using namespace rimu;
using namespace rimu::catalog;

namespace {
record::AllanResult makeResult(int n, double base, int odd = -1, double factor = 1) {
  return rimu::test::syntheticAllan(n, base, 5, odd, factor);
}
}  // namespace

class TestCatalog : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString path(const char* name) const { return dir_.filePath(QString::fromLatin1(name)); }
  // The PostgreSQL variant: RIMU_TEST_PG = the admin URL of the fixture's
  // cluster (postgresql://rimu_admin@/rimu?host=SOCKETDIR).
  const QString pg_ = qEnvironmentVariable("RIMU_TEST_PG");
  bool pg() const { return !pg_.isEmpty(); }
  QString resetFor_;
  // A fresh, empty catalog location for this test function: an SQLite file
  // (its name), or the PostgreSQL database with its schema dropped and made
  // again as docs/catalog.md sets it up (once per test function).
  QString location(const char* name) {
    if (!pg()) return path(name);
    const QString fn = QString::fromLatin1(QTest::currentTestFunction());
    if (resetFor_ != fn) {
      resetFor_ = fn;
      const bool ok = rimu::test::pgResetSchema(pg_);
      if (!ok) qFatal("cannot reset the test database behind %s", qPrintable(pg_));
    }
    return pg_;
  }
  // The same database as another role.
  QString as(const char* role) const {
    QUrl u(pg_);
    u.setUserName(QString::fromLatin1(role));
    return u.toString();
  }
  // Statements as the cluster's superuser (raw SQL: the test's own set-up).
  bool superuser(const QStringList& sql) { return rimu::test::pgSuperuser(pg_, sql); }

 private slots:
  void freshCatalogIsAtTheCurrentSchema() {
    auto c = Catalog::open(location("sub/dir/fresh.sqlite"));  // creates the directories
    QVERIFY2(c.ok(), c.ok() ? "" : c.error().message.c_str());
    QCOMPARE(c->schemaVersion(), kSchemaVersion);
    auto b = c->batches();
    QVERIFY(b.ok());
    QVERIFY(b->empty());
    // Reopening applies nothing and keeps the version.
    auto again = Catalog::open(pg() ? pg_ : QStringLiteral("sqlite:") + path("sub/dir/fresh.sqlite"));
    QVERIFY(again.ok());
    QCOMPARE(again->schemaVersion(), kSchemaVersion);
  }

  void migratesAVersion1CatalogKeepingItsData() {
    if (pg()) QSKIP("SQLite files (the PostgreSQL variant: newerCatalogRefusedOnEitherDialect)");
    const QString file = path("v1.sqlite");
    {
      QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "v1");
      db.setDatabaseName(file);
      QVERIFY(db.open());
      QSqlQuery q(db);
      for (const char* sql : migrations().at(0).sql) QVERIFY2(q.exec(sql), sql);
      QVERIFY(q.exec("INSERT INTO schema_version VALUES (1, '2025-01-01T00:00:00Z')"));
      QVERIFY(q.exec("INSERT INTO batches VALUES (1, 'OLD', '2025-01-01T00:00:00Z')"));
      QVERIFY(q.exec("INSERT INTO boards VALUES (1, 'SN-OLD', 1, '+Z')"));
      db.close();
    }
    QSqlDatabase::removeDatabase("v1");
    auto c = Catalog::open(file);
    QVERIFY2(c.ok(), c.ok() ? "" : c.error().message.c_str());
    QCOMPARE(c->schemaVersion(), kSchemaVersion);
    auto boards = c->boards();
    QVERIFY(boards.ok());
    QCOMPARE(boards->size(), size_t(1));
    QCOMPARE(boards->at(0).serial, std::string("SN-OLD"));
    QCOMPARE(boards->at(0).face, std::string("+Z"));
    QCOMPARE(boards->at(0).note, std::string());  // the column version 2 added
  }

  void refusesANewerCatalog() {
    if (pg()) QSKIP("SQLite files (the PostgreSQL variant: newerCatalogRefusedOnEitherDialect)");
    const QString file = path("newer.sqlite");
    { QVERIFY(Catalog::open(file).ok()); }
    {
      QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "newer");
      db.setDatabaseName(file);
      QVERIFY(db.open());
      QSqlQuery q(db);
      QVERIFY(q.exec("INSERT INTO schema_version VALUES (99, '2099-01-01T00:00:00Z')"));
      db.close();
    }
    QSqlDatabase::removeDatabase("newer");
    auto c = Catalog::open(file);
    QVERIFY(!c.ok());
    QVERIFY2(c.error().message.find("schema version 99 is newer than this program's (" +
                                    std::to_string(kSchemaVersion) + ")") !=
                 std::string::npos,
             c.error().message.c_str());
  }

  void refusesCorruptTruncatedAndForeignFiles() {
    if (pg()) QSKIP("SQLite files (the PostgreSQL variant: newerCatalogRefusedOnEitherDialect)");
    // Not SQLite at all.
    QFile junk(path("junk.sqlite"));
    QVERIFY(junk.open(QIODevice::WriteOnly));
    junk.write("this is a text file, not a database\n");
    junk.close();
    auto a = Catalog::open(path("junk.sqlite"));
    QVERIFY(!a.ok());
    QVERIFY2(a.error().message.find("not an SQLite database") != std::string::npos,
             a.error().message.c_str());

    // A real catalog with data, truncated to half.
    const QString full = path("full.sqlite");
    {
      auto c = Catalog::open(full);
      QVERIFY(c.ok());
      ImportOptions o;
      o.batch = "T";
      o.file = "synthetic";
      QVERIFY(c->importAllan(makeResult(20, 0.2), o).ok());
    }
    QFile f(full);
    QVERIFY(f.open(QIODevice::ReadWrite));
    const qint64 size = f.size();
    QVERIFY(size > 8192);
    QVERIFY(f.resize(size / 2));
    f.close();
    auto b = Catalog::open(full);
    QVERIFY(!b.ok());
    QVERIFY2(b.error().message.find("corrupt") != std::string::npos, b.error().message.c_str());

    // Garbage after a valid header: pages overwritten.
    const QString smashed = path("smashed.sqlite");
    {
      auto c = Catalog::open(smashed);
      QVERIFY(c.ok());
      ImportOptions o;
      o.batch = "S";
      QVERIFY(c->importAllan(makeResult(20, 0.2), o).ok());
    }
    QFile g(smashed);
    QVERIFY(g.open(QIODevice::ReadWrite));
    QVERIFY(g.seek(100));
    g.write(QByteArray(4000, char(0x5a)));
    g.close();
    auto s = Catalog::open(smashed);
    QVERIFY(!s.ok());
    QVERIFY2(s.error().message.find("catalog") != std::string::npos, s.error().message.c_str());

    // Another application's database.
    {
      QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "foreign");
      db.setDatabaseName(path("foreign.sqlite"));
      QVERIFY(db.open());
      QSqlQuery q(db);
      QVERIFY(q.exec("CREATE TABLE customers (id INTEGER)"));
      db.close();
    }
    QSqlDatabase::removeDatabase("foreign");
    auto d = Catalog::open(path("foreign.sqlite"));
    QVERIFY(!d.ok());
    QVERIFY2(d.error().message.find("not a RIMU catalog") != std::string::npos,
             d.error().message.c_str());
  }

  void importsHistoryAndFlagsOutliers() {
    auto c = Catalog::open(location("batch.sqlite"));
    QVERIFY(c.ok());
    ImportOptions o;
    o.batch = "B7";
    o.file = "first.json";
    o.serial = {{"b1", "SN-1"}};
    o.face = {{"b1", "+X"}};
    // Board 4 has three times the white noise of the others.
    auto s1 = c->importAllan(makeResult(8, 0.2, 3, 3.0), o);
    QVERIFY2(s1.ok(), s1.ok() ? "" : s1.error().message.c_str());
    QCOMPARE(s1->boards, 8);
    QCOMPARE(s1->params, 8 * 6 * 2);
    QCOMPARE(s1->points, 8 * 6 * 5);
    QCOMPARE(s1->serials.at(0), std::string("SN-1"));
    QCOMPARE(s1->serials.at(1), std::string("B7-b2"));  // default serial

    auto v = c->batch("B7");
    QVERIFY(v.ok());
    QCOMPARE(v->boards.size(), size_t(8));
    // gyr/acc x/y/z N and B of board 4 are all outliers, nothing else.
    QCOMPARE(v->outliers(), 12);
    for (const auto& t : v->terms)
      for (const auto& x : t.values) QCOMPARE(x.outlier, x.serial == "B7-b4");
    // The median and the robust sigma of gyr.x N by hand.
    std::vector<double> xs;
    for (int b = 1; b <= 8; ++b) xs.push_back(0.2 * (1 + 0.02 * b) * (b == 4 ? 3.0 : 1.0));
    auto [med, sig] = rimu::medianAndRobustSigma(xs);
    const auto& gx = v->terms.front();
    QCOMPARE(gx.sensor, std::string("gyr"));
    QCOMPARE(gx.term, allan::Term::N);
    QVERIFY(std::fabs(allan::toDisplay(allan::SensorKind::Gyro, allan::Term::N, gx.median_si) -
                      med) < 1e-9);
    QVERIFY(std::fabs(allan::toDisplay(allan::SensorKind::Gyro, allan::Term::N, gx.sigma_si) -
                      sig) < 1e-9);

    // A second session of the same boards: the history has both, the batch
    // view uses the newest (where board 4 is normal again).
    o.file = "second.json";
    auto s2 = c->importAllan(makeResult(8, 0.2), o);
    QVERIFY(s2.ok());
    auto h = c->boardHistory("B7-b4");
    QVERIFY(h.ok());
    QCOMPARE(h->sessions.size(), size_t(2));
    QCOMPARE(h->sessions[0].session.file, std::string("first.json"));
    QCOMPARE(h->sessions[1].slot, std::string("b4"));
    QCOMPARE(h->board.face, std::string());
    QCOMPARE(c->boardHistory("SN-1")->board.face, std::string("+X"));
    bool sawN = false;
    for (const auto& n : h->sessions[0].noise)
      if (n.sensor == "gyr" && n.axis == "x" && n.term == allan::Term::N) {
        sawN = true;
        QVERIFY(n.value.determined);
        QVERIFY(n.value.lo_si < n.value.value_si && n.value.value_si < n.value.hi_si);
      }
    QVERIFY(sawN);
    QCOMPARE(c->batch("B7")->outliers(), 0);
    QVERIFY(!c->boardHistory("nope").ok());
    QVERIFY(!c->batch("nope").ok());

    // A board cannot move to another batch silently.
    ImportOptions other;
    other.batch = "B8";
    other.serial = {{"b1", "SN-1"}};
    auto bad = c->importAllan(makeResult(1, 0.2), other);
    QVERIFY(!bad.ok());
    QVERIFY(bad.error().message.find("belongs to batch 'B7'") != std::string::npos);
    // ... and the failed import left nothing behind (one transaction).
    auto batches = c->batches();
    QVERIFY(batches.ok());
    QCOMPARE(batches->size(), size_t(1));
    QCOMPARE(c->sessions()->size(), size_t(2));

    // The curves come back for reports.
    auto chs = c->sessionChannels(s1->session_id);
    QVERIFY(chs.ok());
    QCOMPARE(chs->size(), size_t(8 * 6));
    QCOMPARE(chs->front().name, std::string("b1.gyr.x"));
    QCOMPARE(chs->front().points.size(), size_t(5));
    QVERIFY(chs->front().readout[1].determined);
  }

  void comparesBatches() {
    auto c = Catalog::open(location("compare.sqlite"));
    QVERIFY(c.ok());
    ImportOptions a, b;
    a.batch = "A";
    b.batch = "B";
    QVERIFY(c->importAllan(makeResult(6, 0.2), a).ok());
    QVERIFY(c->importAllan(makeResult(6, 0.4), b).ok());  // twice the noise
    auto cmp = c->compare("A", "B");
    QVERIFY(cmp.ok());
    bool sawGyrN = false;
    for (const auto& t : *cmp) {
      QVERIFY(std::fabs(t.ratio - 2.0) < 1e-9);
      QVERIFY(t.differs);
      QCOMPARE(t.n_a, 18);  // 6 boards x 3 axes
      if (t.sensor == "gyr" && t.term == allan::Term::N) sawGyrN = true;
    }
    QVERIFY(sawGyrN);
    auto same = c->compare("A", "A");
    QVERIFY(same.ok());
    for (const auto& t : *same) QVERIFY(!t.differs);
    QVERIFY(!c->compare("A", "Z").ok());
  }

  void versionsWeightTables() {
    auto c = Catalog::open(location("weights.sqlite"));
    QVERIFY(c.ok());
    ImportOptions o;
    o.batch = "W";
    auto s = c->importAllan(makeResult(6, 0.2), o);
    QVERIFY(s.ok());
    QFile f(QStringLiteral(RIMU_TEST_DATA "/fusion/allan-cube.json"));
    QVERIFY(f.open(QIODevice::ReadOnly));
    auto noise = fusion::parseAllanJson(f.readAll().toStdString(), "allan-cube.json");
    QVERIFY(noise.ok());
    auto t = fusion::computeWeights(*noise, fusion::Mounting::defaultCube(6),
                                    fusion::Method::InverseVariance, "W");
    QVERIFY(t.ok());
    auto v1 = c->importWeights(*t, "", s->session_id, "w1.json");
    QVERIFY2(v1.ok(), v1.ok() ? "" : v1.error().message.c_str());
    QCOMPARE(*v1, 1);
    auto v2 = c->importWeights(*t, "W", 0, "w2.json");
    QVERIFY(v2.ok());
    QCOMPARE(*v2, 2);
    auto latest = c->latestWeights("W");
    QVERIFY(latest.ok() && latest->has_value());
    QCOMPARE((*latest)->first, 2);
    QCOMPARE((*latest)->second.weights, t->weights);
    QCOMPARE(c->batches()->at(0).weight_tables, 2);
    // A session of another batch is refused.
    ImportOptions x;
    x.batch = "X";
    auto sx = c->importAllan(makeResult(1, 0.2), x);
    QVERIFY(sx.ok());
    QVERIFY(!c->importWeights(*t, "W", sx->session_id, "w3.json").ok());
  }

  void allanParserNamesTheProblem() {
    struct Case {
      const char* text;
      const char* expect;
    };
    const Case cases[] = {
        {"", "not valid JSON"},
        {"[1,2]", "expected a JSON object"},
        {"{\"channels\": 3}", "missing array \"channels\""},
        {"{\"channels\": []}", "empty"},
        {"{\"channels\": [{\"name\": \"gyr\"}]}", "expected SOURCE.SENSOR.AXIS"},
        {"{\"channels\": [{\"name\": \"b1.gyr.x\", \"points\": [{\"tau\": -1, \"dev\": 1}]}]}",
         "expected tau > 0"},
        {"{\"channels\": [{\"name\": \"b1.gyr.x\", \"params\": {\"N\": {\"value\": 1, \"unit\": "
         "\"furlong\"}}}]}",
         "unit 'furlong'"},
        {"{\"channels\": [{\"name\": \"b1.gyr.x\", \"params\": {\"N\": {\"value\": \"x\", "
         "\"unit\": \"deg/sqrt(h)\"}}}]}",
         "$.channels[0].params.N.value: expected a number"},
    };
    for (const Case& k : cases) {
      auto r = record::parseAllanResult(k.text, "f.json");
      QVERIFY2(!r.ok(), k.text);
      QVERIFY2(r.error().message.find(k.expect) != std::string::npos, r.error().message.c_str());
      QVERIFY(r.error().message.rfind("f.json", 0) == 0);
    }
    // Display units convert to SI, bounds too.
    auto ok = record::parseAllanResult(
        "{\"channels\": [{\"name\": \"b2.acc.y\", \"params\": {\"B\": {\"value\": 0.05, \"lo\": "
        "0.04, \"hi\": 0.06, \"unit\": \"mg\"}}, \"readout\": {\"B\": {\"value\": 0.05, \"unit\": "
        "\"mg\", \"tau\": 40}}}]}",
        "g.json");
    QVERIFY(ok.ok());
    const auto& b = ok->channels[0].params[2];
    QVERIFY(b.determined);
    QVERIFY(std::fabs(b.value_si - 0.05e-3 * 9.80665) < 1e-15);
    QVERIFY(std::fabs(b.lo_si - 0.04e-3 * 9.80665) < 1e-15);
    QCOMPARE(ok->channels[0].readout[2].tau_s, 40.0);
    QCOMPARE(ok->channels[0].source, std::string("b2"));
  }

  // Version 3 added calibrations: a catalog at version 2 (built by the
  // migrations it had) with a session and a weight table upgrades in one
  // step, keeps its data and takes calibrations afterwards.
  void migratesAVersion2CatalogToCalibrations() {
    if (pg()) QSKIP("SQLite files (the PostgreSQL variant: newerCatalogRefusedOnEitherDialect)");
    const QString file = path("v2.sqlite");
    {
      QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "v2");
      db.setDatabaseName(file);
      QVERIFY(db.open());
      QSqlQuery q(db);
      for (int m = 0; m < 2; ++m)
        for (const char* sql : migrations().at(size_t(m)).sql) QVERIFY2(q.exec(sql), sql);
      QVERIFY(q.exec("INSERT INTO schema_version VALUES (1, '2025-01-01T00:00:00Z')"));
      QVERIFY(q.exec("INSERT INTO schema_version VALUES (2, '2025-06-01T00:00:00Z')"));
      QVERIFY(q.exec("INSERT INTO batches VALUES (1, 'V2', '2025-06-01T00:00:00Z')"));
      QVERIFY(q.exec("INSERT INTO boards VALUES (1, 'SN-V2', 1, '+Y', 'kept')"));
      QVERIFY(q.exec("INSERT INTO sessions VALUES (1, 1, 'allan', '', 60, 'a.json', "
                     "'2025-06-01T00:00:00Z', 0, NULL, NULL, NULL, NULL)"));
      QVERIFY(!db.tables().contains("calibrations"));
      db.close();
    }
    QSqlDatabase::removeDatabase("v2");
    {
      auto c = Catalog::open(file);
      QVERIFY2(c.ok(), c.ok() ? "" : c.error().message.c_str());
      QCOMPARE(c->schemaVersion(), kSchemaVersion);
      auto boards = c->boards();
      QVERIFY(boards.ok());
      QCOMPARE(boards->size(), size_t(1));
      QCOMPARE(boards->at(0).note, std::string("kept"));
      auto none = c->calibrations();
      QVERIFY(none.ok());
      QVERIFY(none->empty());
      calib::Calibration cal;
      cal.source = "tumble.rimu";
      cal.board("b1").latency_ms = 2.5;
      auto r = c->importCalibration(calib::toJson(cal), {"CUBE-1", 1, "", "cal.json"});
      QVERIFY2(r.ok(), r.ok() ? "" : r.error().message.c_str());
      QCOMPARE(r->session_id, int64_t(1));
    }
    QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "v2check");
    db.setDatabaseName(file);
    QVERIFY(db.open());
    QSqlQuery q(db);
    QVERIFY(q.exec("SELECT version FROM schema_version ORDER BY version"));
    QList<int> versions;
    while (q.next()) versions << q.value(0).toInt();
    QCOMPARE(versions, (QList<int>{1, 2, 3, 4}));
    db.close();
    db = QSqlDatabase();
    QSqlDatabase::removeDatabase("v2check");
  }

  void versionsCalibrationsPerCubeByteExact() {
    auto c = Catalog::open(location("cal.sqlite"));
    QVERIFY(c.ok());
    calib::Calibration cal;
    cal.reference = "stim";
    cal.source = "tumble-\xc2\xb0.rimu";  // non-ASCII survives
    calib::AccCal acc;
    acc.bias_mg = {1, 2, 3};
    cal.board("b1").acc = acc;
    cal.board("b2").alignment_mrad = Vec3{0.1, 0.2, 0.3};
    cal.board("b2").latency_ms = 1.0;
    std::string text = calib::toJson(cal);
    // CRLF line ends and trailing spaces: the bytes, not a re-serialisation.
    std::string crlf;
    for (char ch : text) crlf += ch == '\n' ? std::string("  \r\n") : std::string(1, ch);
    auto v1 = c->importCalibration(crlf, {"CUBE-A", 0, "2026-12-01T09:00:00Z", "a1.json"});
    QVERIFY2(v1.ok(), v1.ok() ? "" : v1.error().message.c_str());
    QCOMPARE(v1->version, 1);
    QCOMPARE(v1->boards.size(), size_t(2));
    QCOMPARE(v1->boards[0].kinds, std::string("acc"));
    QCOMPARE(v1->boards[1].kinds, std::string("align,latency"));
    auto v2 = c->importCalibration(text, {"CUBE-A", 0, "", "a2.json"});
    QVERIFY(v2.ok());
    QCOMPARE(v2->version, 2);
    auto b1 = c->importCalibration(text, {"CUBE-B", 0, "", "b.json"});
    QVERIFY(b1.ok());
    QCOMPARE(b1->version, 1);  // versions count per cube

    auto all = c->calibrations();
    QVERIFY(all.ok());
    QCOMPARE(all->size(), size_t(3));
    auto a = c->calibrations("CUBE-A");
    QVERIFY(a.ok());
    QCOMPARE(a->size(), size_t(2));
    QCOMPARE(a->at(0).calibrated_utc, std::string("2026-12-01T09:00:00Z"));
    QCOMPARE(a->at(0).reference, std::string("stim"));
    QCOMPARE(a->at(0).boards.size(), size_t(2));
    auto back = c->calibrationBytes(v1->id);
    QVERIFY(back.ok());
    QVERIFY(*back == crlf);

    // Refused: a corrupt file (the reader's line), no cube, an unknown
    // session, a bad date; nothing is added.
    auto bad = c->importCalibration("{\"version\": 1, \"boards\": [{\"id\": 7}]}",
                                    {"CUBE-A", 0, "", "bad.json"});
    QVERIFY(!bad.ok());
    QVERIFY2(bad.error().message.find("bad.json: ") != std::string::npos &&
                 bad.error().message.find('\n') == std::string::npos,
             bad.error().message.c_str());
    QVERIFY(!c->importCalibration(text, {"", 0, "", "x.json"}).ok());
    auto noSession = c->importCalibration(text, {"CUBE-A", 42, "", "x.json"});
    QVERIFY(!noSession.ok());
    QVERIFY(noSession.error().message.find("no session 42") != std::string::npos);
    QVERIFY(!c->importCalibration(text, {"CUBE-A", 0, "yesterday", "x.json"}).ok());
    QCOMPARE(c->calibrations()->size(), size_t(3));
    QVERIFY(!c->calibrationBytes(99).ok());
  }

  void locationFromOptionEnvironmentOrDefault() {
    QCOMPARE(resolveLocation("x.sqlite"), QString("x.sqlite"));
    qputenv("RIMU_CATALOG", "sqlite:/tmp/from-env.sqlite");
    QCOMPARE(resolveLocation(""), QString("sqlite:/tmp/from-env.sqlite"));
    qunsetenv("RIMU_CATALOG");
    QVERIFY(resolveLocation("").endsWith("/catalog.sqlite"));
    auto pg = Catalog::open("postgresql://bench@localhost/rimu");
    if (!QSqlDatabase::isDriverAvailable("QPSQL")) {
      QVERIFY(!pg.ok());
      QVERIFY(pg.error().message.find("QPSQL") != std::string::npos);
    }
  }

  // Two writers at once (two benches, or GNU parallel on one): every
  // session of both arrives, none twice, the batch's boards once.
  void twoWritersAtOnceLoseAndDuplicateNothing() {
    const QString where = location("concurrent.sqlite");
    { QVERIFY(Catalog::open(where).ok()); }
    constexpr int kEach = 6;
    std::atomic<int> failures{0};
    std::string firstError;
    std::mutex mu;
    auto bench = [&](int who) {
      auto c = Catalog::open(where);
      if (!c) {
        std::lock_guard l(mu);
        ++failures, firstError = c.error().message;
        return;
      }
      for (int k = 0; k < kEach; ++k) {
        ImportOptions o;
        o.batch = "LAB";
        o.file = "bench" + std::to_string(who) + "-" + std::to_string(k) + ".json";
        o.source_sha256 = std::string(63, '0') + char('a' + who * kEach + k);
        auto r = c->importAllan(makeResult(6, 0.2 + 0.01 * k), o);
        if (!r || r->already) {
          std::lock_guard l(mu);
          ++failures;
          if (!r) firstError = r.error().message;
        }
      }
    };
    std::thread a(bench, 0), b(bench, 1);
    a.join();
    b.join();
    QVERIFY2(failures == 0, firstError.c_str());
    auto c = Catalog::open(where);
    QVERIFY(c.ok());
    auto sessions = c->sessions("LAB");
    QVERIFY(sessions.ok());
    QCOMPARE(sessions->size(), size_t(2 * kEach));
    std::set<int64_t> ids;
    for (const auto& x : *sessions) ids.insert(x.id);
    QCOMPARE(ids.size(), size_t(2 * kEach));
    auto boards = c->boards("LAB");
    QVERIFY(boards.ok());
    QCOMPARE(boards->size(), size_t(6));
    for (const auto& bd : *boards) QCOMPARE(bd.sessions, 2 * kEach);
  }

  // The same source (checksum) imported again, or by two writers at the
  // same moment: one session.
  void theSameSourceTwiceIsOneSession() {
    // (Into another batch it is another session: a deliberate second claim.)
    const QString where = location("idempotent.sqlite");
    auto c = Catalog::open(where);
    QVERIFY(c.ok());
    ImportOptions o;
    o.batch = "LAB";
    o.file = "run.json";
    o.source_sha256 = std::string(64, 'e');
    auto first = c->importAllan(makeResult(6, 0.2), o);
    QVERIFY(first.ok() && !first->already);
    auto again = c->importAllan(makeResult(6, 0.2), o);
    QVERIFY(again.ok());
    QVERIFY(again->already);
    QCOMPARE(again->session_id, first->session_id);
    o.source_sha256 = std::string(64, 'f');
    std::atomic<int> imported{0}, already{0}, failed{0};
    auto bench = [&] {
      auto cc = Catalog::open(where);
      if (!cc) return void(++failed);
      auto r = cc->importAllan(makeResult(6, 0.3), o);
      if (!r) return void(++failed);
      ++(r->already ? already : imported);
    };
    std::thread a(bench), b(bench);
    a.join();
    b.join();
    QCOMPARE(failed.load(), 0);
    QCOMPARE(imported.load(), 1);
    QCOMPARE(already.load(), 1);
    QCOMPARE(c->sessions("LAB")->size(), size_t(2));
    o.batch = "OTHER";
    auto other = c->importAllan(makeResult(6, 0.3), o);
    QVERIFY(other.ok() && !other->already);
  }

  // Two clients opening a fresh catalog together: the migrations run once.
  void migrationsRunOnceWithTwoClients() {
    const QString where = location("fresh-two.sqlite");
    std::atomic<int> failed{0};
    std::string why;
    std::mutex mu;
    auto client = [&] {
      auto c = Catalog::open(where);
      if (!c || c->schemaVersion() != kSchemaVersion) {
        std::lock_guard l(mu);
        ++failed;
        why = c ? "wrong version" : c.error().message;
      }
    };
    std::thread a(client), b(client), d(client);
    a.join();
    b.join();
    d.join();
    QVERIFY2(failed == 0, why.c_str());
    auto c = Catalog::open(where);
    QVERIFY(c.ok());
    QCOMPARE(c->schemaVersion(), kSchemaVersion);
    // A second client running a migration again fails on its CREATE TABLE
    // ("already exists") or, on SQLite, on the file's lock: none did.
    QVERIFY(c->batches().ok());
  }

  // Every statement is prepared: names are data.
  void hostileNamesAreJustNames() {
    auto c = Catalog::open(location("hostile.sqlite"));
    QVERIFY(c.ok());
    ImportOptions o;
    o.batch = "x'); DROP TABLE boards; --";
    o.file = "it's \"quoted\"; DELETE FROM sessions; --.json";
    o.serial = {{"b1", "SN'1; DROP TABLE batches"}};
    auto r = c->importAllan(makeResult(2, 0.2), o);
    QVERIFY2(r.ok(), r.ok() ? "" : r.error().message.c_str());
    auto batches = c->batches();
    QVERIFY(batches.ok());
    QCOMPARE(batches->size(), size_t(1));
    QCOMPARE(batches->at(0).name, o.batch);
    auto h = c->boardHistory("SN'1; DROP TABLE batches");
    QVERIFY2(h.ok(), h.ok() ? "" : h.error().message.c_str());
    QCOMPARE(h->sessions.size(), size_t(1));
    QCOMPARE(h->sessions[0].session.file, o.file);
    QVERIFY(c->batch(o.batch).ok());
    QCOMPARE(c->boards()->size(), size_t(2));
  }

  // A catalog newer than this program is refused with one line, on either
  // dialect, and left as it is.
  void newerCatalogRefusedOnEitherDialect() {
    const QString where = location("newer2.sqlite");
    { QVERIFY(Catalog::open(where).ok()); }
    const QString bump = QStringLiteral("INSERT INTO schema_version VALUES (%1, '2099-01-01T00:00:00Z')")
                             .arg(kSchemaVersion + 1);
    if (pg()) {
      QVERIFY(superuser({bump}));
    } else {
      {
        QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "newer2");
        db.setDatabaseName(where);
        QVERIFY(db.open());
        QSqlQuery q(db);
        QVERIFY(q.exec(bump));
        db.close();
      }
      QSqlDatabase::removeDatabase("newer2");
    }
    auto c = Catalog::open(where);
    QVERIFY(!c.ok());
    const std::string& m = c.error().message;
    QVERIFY2(m.find("schema version " + std::to_string(kSchemaVersion + 1) +
                    " is newer than this program's") != std::string::npos,
             m.c_str());
    QVERIFY(m.find('\n') == std::string::npos);
  }

  // docs/catalog.md's roles: a bench writes, an analyst only reads.
  void writerWritesReaderOnlyReads() {
    if (!pg()) QSKIP("PostgreSQL roles");
    {
      auto admin = Catalog::open(location("roles"));  // creates the schema (the owner migrates)
      QVERIFY2(admin.ok(), admin.ok() ? "" : admin.error().message.c_str());
    }
    ImportOptions o;
    o.batch = "LAB";
    o.file = "bench.json";
    auto writer = Catalog::open(as("rimu_writer"));
    QVERIFY2(writer.ok(), writer.ok() ? "" : writer.error().message.c_str());
    auto w = writer->importAllan(makeResult(3, 0.2), o);
    QVERIFY2(w.ok(), w.ok() ? "" : w.error().message.c_str());
    auto reader = Catalog::open(as("rimu_reader"));
    QVERIFY2(reader.ok(), reader.ok() ? "" : reader.error().message.c_str());
    auto seen = reader->batches();
    QVERIFY(seen.ok());
    QCOMPARE(seen->size(), size_t(1));  // the bench's batch, seen from the analyst's side
    QVERIFY(reader->boardHistory("LAB-b2").ok());
    o.file = "analyst.json";
    auto r = reader->importAllan(makeResult(3, 0.2), o);
    QVERIFY(!r.ok());
    QVERIFY2(r.error().message.find("permission denied") != std::string::npos,
             r.error().message.c_str());
    QVERIFY(r.error().message.find('\n') == std::string::npos);
    QCOMPARE(reader->sessions()->size(), size_t(1));
  }

  // Locations: options passed through, a password refused without echoing it.
  void postgresqlUrlRules() {
    auto c = pgConnection("postgresql://bench@lab-server:5433/rimu?sslmode=verify-full&"
                          "sslrootcert=/etc/rimu/ca.pem&application_name=bench-3");
    QVERIFY2(c.ok(), c.ok() ? "" : c.error().message.c_str());
    QCOMPARE(c->host, QString("lab-server"));
    QCOMPARE(c->port, 5433);
    QCOMPARE(c->user, QString("bench"));
    QCOMPARE(c->database, QString("rimu"));
    QCOMPARE(c->options,
             QString("sslmode=verify-full;sslrootcert=/etc/rimu/ca.pem;application_name=bench-3"));
    auto sock = pgConnection("postgresql://bench@/rimu?host=/run/postgresql&port=5444");
    QVERIFY(sock.ok());
    QCOMPARE(sock->host, QString("/run/postgresql"));
    QCOMPARE(sock->port, 5444);
    QVERIFY(pgConnection("postgresql:///?service=lab").ok());
    for (const char* bad : {"postgresql://bench:s3cret@lab/rimu",
                            "postgresql://bench@lab/rimu?password=s3cret"}) {
      auto r = pgConnection(bad);
      QVERIFY(!r.ok());
      QVERIFY2(r.error().message.find("pgpass") != std::string::npos, r.error().message.c_str());
      QVERIFY(r.error().message.find("s3cret") == std::string::npos);
    }
    QVERIFY(pgConnection("postgresql://bench@lab/rimu?sslmode=require;x=1").error().message.find(
                "';'") != std::string::npos);
    QVERIFY(pgConnection("postgresql://bench@lab/rimu?frobnicate=1").error().message.find(
                "unknown option 'frobnicate'") != std::string::npos);
    QVERIFY(!pgConnection("postgresql://bench@lab").ok());  // no database
    auto opened = Catalog::open("postgresql://bench:s3cret@lab/rimu");
    QVERIFY(!opened.ok());
    QVERIFY(opened.error().message.find("s3cret") == std::string::npos ||
            !QSqlDatabase::isDriverAvailable("QPSQL"));
  }
};

QTEST_GUILESS_MAIN(TestCatalog)
#include "TestCatalog.moc"
