// SPDX-License-Identifier: GPL-3.0-or-later
// The catalog on real SQLite files: migrations (fresh, from version 1, a
// newer database refused), corrupt and truncated files, imports, a board's
// history, outliers by robust sigma, two batches compared, versioned weight
// tables, and the Allan JSON parser's errors.
#include <QCoreApplication>
#include <QFile>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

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

 private slots:
  void freshCatalogIsAtTheCurrentSchema() {
    auto c = Catalog::open(path("sub/dir/fresh.sqlite"));  // creates the directories
    QVERIFY2(c.ok(), c.ok() ? "" : c.error().message.c_str());
    QCOMPARE(c->schemaVersion(), kSchemaVersion);
    auto b = c->batches();
    QVERIFY(b.ok());
    QVERIFY(b->empty());
    // Reopening applies nothing and keeps the version.
    auto again = Catalog::open(QStringLiteral("sqlite:") + path("sub/dir/fresh.sqlite"));
    QVERIFY(again.ok());
    QCOMPARE(again->schemaVersion(), kSchemaVersion);
  }

  void migratesAVersion1CatalogKeepingItsData() {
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
    auto c = Catalog::open(path("batch.sqlite"));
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
    auto c = Catalog::open(path("compare.sqlite"));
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
    auto c = Catalog::open(path("weights.sqlite"));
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
      QCOMPARE(c->schemaVersion(), 3);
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
    QCOMPARE(versions, (QList<int>{1, 2, 3}));
    db.close();
    db = QSqlDatabase();
    QSqlDatabase::removeDatabase("v2check");
  }

  void versionsCalibrationsPerCubeByteExact() {
    auto c = Catalog::open(path("cal.sqlite"));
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
};

QTEST_GUILESS_MAIN(TestCatalog)
#include "TestCatalog.moc"
