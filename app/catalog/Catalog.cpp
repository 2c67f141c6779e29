// SPDX-License-Identifier: GPL-3.0-or-later
#include "catalog/Catalog.h"

#include <QCryptographicHash>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSqlError>
#include <QSqlQuery>
#include <QStandardPaths>
#include <QUrl>
#include <QVariant>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <set>

#include "calib/Calibration.h"
#include "fusion/WeightFiles.h"

namespace rimu::catalog {

// --- Schema ---------------------------------------------------------------------
// Portable SQL: INTEGER/BIGINT/SMALLINT, DOUBLE PRECISION, VARCHAR(n), TEXT;
// no AUTOINCREMENT/SERIAL (ids are allocated as MAX(id) + 1 inside the
// importing transaction), no SQLite-only syntax.
const std::vector<Migration>& migrations() {
  static const std::vector<Migration> m = {
      {1,
       "batches, boards, sessions, noise parameters, Allan curves, temperatures, weight tables",
       {
           "CREATE TABLE schema_version (version INTEGER NOT NULL PRIMARY KEY, "
           "applied_utc VARCHAR(32) NOT NULL)",
           "CREATE TABLE batches (id INTEGER NOT NULL PRIMARY KEY, name VARCHAR(200) NOT NULL "
           "UNIQUE, created_utc VARCHAR(32) NOT NULL)",
           "CREATE TABLE boards (id INTEGER NOT NULL PRIMARY KEY, serial VARCHAR(100) NOT NULL "
           "UNIQUE, batch_id INTEGER NOT NULL REFERENCES batches(id), face VARCHAR(8) NOT NULL)",
           "CREATE TABLE sessions (id INTEGER NOT NULL PRIMARY KEY, batch_id INTEGER NOT NULL "
           "REFERENCES batches(id), kind VARCHAR(32) NOT NULL, start_utc VARCHAR(32) NOT NULL, "
           "duration_s DOUBLE PRECISION NOT NULL, file VARCHAR(2000) NOT NULL, imported_utc "
           "VARCHAR(32) NOT NULL, temp_n BIGINT NOT NULL, temp_min_degc DOUBLE PRECISION, "
           "temp_max_degc DOUBLE PRECISION, temp_mean_degc DOUBLE PRECISION, temp_std_degc DOUBLE "
           "PRECISION)",
           "CREATE TABLE session_boards (session_id INTEGER NOT NULL REFERENCES sessions(id), "
           "board_id INTEGER NOT NULL REFERENCES boards(id), slot VARCHAR(16) NOT NULL, temp_n "
           "BIGINT NOT NULL, temp_min_degc DOUBLE PRECISION, temp_max_degc DOUBLE PRECISION, "
           "temp_mean_degc DOUBLE PRECISION, temp_std_degc DOUBLE PRECISION, PRIMARY KEY "
           "(session_id, board_id))",
           "CREATE TABLE noise_params (session_id INTEGER NOT NULL, board_id INTEGER NOT NULL, "
           "sensor VARCHAR(8) NOT NULL, axis VARCHAR(8) NOT NULL, term CHAR(1) NOT NULL, "
           "determined SMALLINT NOT NULL, value_si DOUBLE PRECISION, lo_si DOUBLE PRECISION, "
           "hi_si DOUBLE PRECISION, reason VARCHAR(1000) NOT NULL, readout_si DOUBLE PRECISION, "
           "readout_tau_s DOUBLE PRECISION, PRIMARY KEY (session_id, board_id, sensor, axis, "
           "term), FOREIGN KEY (session_id, board_id) REFERENCES session_boards(session_id, "
           "board_id))",
           "CREATE TABLE allan_points (session_id INTEGER NOT NULL, board_id INTEGER NOT NULL, "
           "sensor VARCHAR(8) NOT NULL, axis VARCHAR(8) NOT NULL, tau_s DOUBLE PRECISION NOT "
           "NULL, dev DOUBLE PRECISION NOT NULL, lo DOUBLE PRECISION NOT NULL, hi DOUBLE "
           "PRECISION NOT NULL, FOREIGN KEY (session_id, board_id) REFERENCES "
           "session_boards(session_id, board_id))",
           "CREATE TABLE temperatures (session_id INTEGER NOT NULL, board_id INTEGER NOT NULL, "
           "t_s DOUBLE PRECISION NOT NULL, degc DOUBLE PRECISION NOT NULL, FOREIGN KEY "
           "(session_id, board_id) REFERENCES session_boards(session_id, board_id))",
           "CREATE TABLE weight_tables (id INTEGER NOT NULL PRIMARY KEY, batch_id INTEGER NOT "
           "NULL REFERENCES batches(id), version INTEGER NOT NULL, session_id INTEGER REFERENCES "
           "sessions(id), method VARCHAR(32) NOT NULL, created_utc VARCHAR(32) NOT NULL, file "
           "VARCHAR(2000) NOT NULL, body TEXT NOT NULL, UNIQUE (batch_id, version))",
       }},
      {2,
       "indexes for the history and report queries; a free-text note per board",
       {
           "CREATE INDEX noise_params_by_board ON noise_params (board_id, sensor, axis, term)",
           "CREATE INDEX allan_points_by_session ON allan_points (session_id, board_id)",
           "CREATE INDEX temperatures_by_session ON temperatures (session_id, board_id)",
           "CREATE INDEX session_boards_by_board ON session_boards (board_id)",
           "ALTER TABLE boards ADD COLUMN note VARCHAR(500) NOT NULL DEFAULT ''",
       }},
      {3,
       "calibration files (core/calib), versioned per cube, with the boards they calibrate",
       {
           // body: the file's exact text; bytes and sha256 let a reader prove
           // it gets the same bytes back (show-calibration).
           "CREATE TABLE calibrations (id INTEGER NOT NULL PRIMARY KEY, cube VARCHAR(100) NOT "
           "NULL, version INTEGER NOT NULL, session_id INTEGER REFERENCES sessions(id), "
           "calibrated_utc VARCHAR(32) NOT NULL, imported_utc VARCHAR(32) NOT NULL, reference "
           "VARCHAR(32) NOT NULL, source VARCHAR(2000) NOT NULL, file VARCHAR(2000) NOT NULL, "
           "bytes BIGINT NOT NULL, sha256 VARCHAR(64) NOT NULL, body TEXT NOT NULL, UNIQUE "
           "(cube, version))",
           "CREATE TABLE calibration_boards (calibration_id INTEGER NOT NULL REFERENCES "
           "calibrations(id), board VARCHAR(16) NOT NULL, kinds VARCHAR(64) NOT NULL, PRIMARY KEY "
           "(calibration_id, board))",
       }},
  };
  return m;
}

namespace {

std::atomic<int> gConnections{0};

QVariant nullDouble() { return QVariant(QMetaType::fromType<double>()); }
QVariant qs(const std::string& s) { return QString::fromStdString(s); }
std::string ss(const QVariant& v) { return v.toString().toStdString(); }

class Sql {
 public:
  Sql(const QString& connection, const QString& where)
      : db_(QSqlDatabase::database(connection, false)), where_(where.toStdString()) {}
  Result<QSqlQuery> run(const QString& sql, const QVariantList& args = {}) {
    QSqlQuery q(db_);
    q.setForwardOnly(true);
    if (!q.prepare(sql)) return err(q, sql);
    for (const QVariant& a : args) q.addBindValue(a);
    if (!q.exec()) return err(q, sql);
    return q;
  }
  Result<QSqlQuery> prepare(const QString& sql) {
    QSqlQuery q(db_);
    if (!q.prepare(sql)) return err(q, sql);
    return q;
  }
  Status exec(QSqlQuery& q, const QVariantList& args) {
    for (int i = 0; i < args.size(); ++i) q.bindValue(i, args[i]);
    if (!q.exec()) return Error{where_ + ": " + q.lastError().text().toStdString()};
    return okStatus();
  }
  // A single integer (0 when NULL or no row).
  Result<int64_t> scalar(const QString& sql, const QVariantList& args = {}) {
    auto q = run(sql, args);
    if (!q) return q.error();
    if (!q->next() || q->value(0).isNull()) return int64_t(0);
    return int64_t(q->value(0).toLongLong());
  }
  bool begin() { return db_.transaction(); }
  bool commit() { return db_.commit(); }
  void rollback() { db_.rollback(); }
  std::string lastError() const { return db_.lastError().text().toStdString(); }
  QSqlDatabase& db() { return db_; }
  const std::string& where() const { return where_; }

 private:
  Error err(const QSqlQuery& q, const QString& sql) {
    std::string what = q.lastError().text().toStdString();
    if (what.empty()) what = db_.lastError().text().toStdString();
    return Error{where_ + ": " + what + " (in: " + sql.left(60).toStdString() + "...)"};
  }
  QSqlDatabase db_;
  std::string where_;
};

// A transaction that rolls back unless committed.
class Txn {
 public:
  explicit Txn(Sql& s) : s_(s), ok_(s.begin()) {}
  ~Txn() {
    if (ok_ && !done_) s_.rollback();
  }
  bool started() const { return ok_; }
  Status commit() {
    done_ = true;
    if (!s_.commit()) {
      s_.rollback();
      return Error{s_.where() + ": commit failed: " + s_.lastError()};
    }
    return okStatus();
  }

 private:
  Sql& s_;
  bool ok_, done_ = false;
};

std::optional<TempStats> tempOf(const QSqlQuery& q, int first) {
  if (q.value(first).toLongLong() <= 0) return std::nullopt;
  TempStats t;
  t.n = uint64_t(q.value(first).toLongLong());
  t.min_degC = q.value(first + 1).toDouble();
  t.max_degC = q.value(first + 2).toDouble();
  t.mean_degC = q.value(first + 3).toDouble();
  t.std_degC = q.value(first + 4).toDouble();
  return t;
}
void bindTemp(QVariantList& a, const TempStats* t) {
  if (!t || t->n == 0) {
    a << qlonglong(0) << nullDouble() << nullDouble() << nullDouble() << nullDouble();
  } else {
    a << qlonglong(t->n) << t->min_degC << t->max_degC << t->mean_degC << t->std_degC;
  }
}

allan::Term termOf(const QString& s) {
  for (allan::Term t : allan::kAllTerms)
    if (s == QLatin1String(allan::termName(t))) return t;
  return allan::Term::N;
}

int slotIndex(const std::string& slot) {
  if (slot.size() < 2 || slot[0] != 'b') return -1;
  int v = 0;
  for (size_t i = 1; i < slot.size(); ++i) {
    if (slot[i] < '0' || slot[i] > '9' || v > 100000) return -1;
    v = v * 10 + (slot[i] - '0');
  }
  return v - 1;
}

// The id of batch `name`, created when missing.
Result<int64_t> ensureBatch(Sql& s, const std::string& name) {
  auto id = s.scalar(QStringLiteral("SELECT id FROM batches WHERE name = ?"), {qs(name)});
  if (!id || *id != 0) return id;
  auto last = s.scalar(QStringLiteral("SELECT MAX(id) FROM batches"));
  if (!last) return last.error();
  if (auto q = s.run(QStringLiteral("INSERT INTO batches (id, name, created_utc) VALUES (?, ?, ?)"),
                     {qlonglong(*last + 1), qs(name), qs(fusion::nowUtcIso8601())});
      !q)
    return q.error();
  return *last + 1;
}

// `select` (which joins batches as ba), restricted to one batch when given.
Result<QSqlQuery> runForBatch(Sql& s, QString select, const std::string& batch, const char* order) {
  QVariantList a;
  if (!batch.empty()) {
    select += QStringLiteral(" WHERE ba.name = ?");
    a << qs(batch);
  }
  select += QLatin1String(" ORDER BY ") + QLatin1String(order);
  return s.run(select, a);
}

}  // namespace

QString defaultLocation() {
  // The generic data directory + "rimu", not AppDataLocation: the same file
  // for `rimu` and for the station, whatever their application names.
  QString dir = QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation);
  dir = dir.isEmpty() ? QDir::homePath() + QStringLiteral("/.local/share/rimu")
                      : dir + QStringLiteral("/rimu");
  return QStringLiteral("sqlite:") + dir + QStringLiteral("/catalog.sqlite");
}

QString resolveLocation(const QString& db_option) {
  if (!db_option.isEmpty()) return db_option;
  const QString env = qEnvironmentVariable("RIMU_CATALOG");
  if (!env.isEmpty()) return env;
  return defaultLocation();
}

std::pair<double, double> medianAndRobustSigma(std::vector<double> v) {
  if (v.empty()) return {0, 0};
  auto med = [](std::vector<double>& x) {
    std::sort(x.begin(), x.end());
    const size_t n = x.size();
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
  };
  const double m = med(v);
  for (double& x : v) x = std::fabs(x - m);
  return {m, kMadToSigma * med(v)};
}

int BatchView::outliers() const {
  int n = 0;
  for (const auto& t : terms)
    for (const auto& v : t.values) n += v.outlier ? 1 : 0;
  return n;
}

Catalog::Catalog(QString location, QString connection)
    : location_(std::move(location)), connection_(std::move(connection)) {}

Catalog::Catalog(Catalog&& o) noexcept
    : location_(std::move(o.location_)),
      connection_(std::move(o.connection_)),
      version_(o.version_) {
  o.connection_.clear();
}

Catalog::~Catalog() {
  if (connection_.isEmpty()) return;
  {
    QSqlDatabase db = QSqlDatabase::database(connection_, false);
    db.close();
  }
  QSqlDatabase::removeDatabase(connection_);
}

Result<Catalog> Catalog::open(const QString& location) {
  const std::string where = "catalog " + location.toStdString();
  const QString conn = QStringLiteral("rimu-catalog-%1").arg(gConnections.fetch_add(1));
  const bool pg = location.startsWith(QLatin1String("postgresql://")) ||
                  location.startsWith(QLatin1String("postgres://"));
  if (pg) {
    if (!QSqlDatabase::isDriverAvailable(QStringLiteral("QPSQL")))
      return Error{where +
                   ": the Qt PostgreSQL driver QPSQL is not installed (Debian: libqt6sql6-psql)"};
    const QUrl u(location);
    QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QPSQL"), conn);
    db.setHostName(u.host());
    if (u.port() > 0) db.setPort(u.port());
    db.setUserName(u.userName());
    db.setPassword(u.password());
    db.setDatabaseName(u.path().mid(1));
  } else {
    QString path = location;
    if (path.startsWith(QLatin1String("sqlite://")))
      path = QUrl(path).path();
    else if (path.startsWith(QLatin1String("sqlite:")))
      path = path.mid(7);
    if (path.isEmpty()) return Error{where + ": expected a file path (sqlite:PATH or PATH)"};
    if (!QSqlDatabase::isDriverAvailable(QStringLiteral("QSQLITE")))
      return Error{where + ": the Qt SQLite driver is not installed (Debian: libqt6sql6-sqlite)"};
    const QFileInfo fi(path);
    if (fi.exists()) {
      if (fi.isDir()) return Error{where + ": is a directory, expected a catalog file"};
      QFile f(path);
      if (!f.open(QIODevice::ReadOnly))
        return Error{where + ": cannot open: " + f.errorString().toStdString()};
      const QByteArray head = f.read(16);
      // SQLite's file header: "SQLite format 3\0" (sqlite.org/fileformat.html 1.3.1).
      if (fi.size() > 0 && head != QByteArray("SQLite format 3\0", 16))
        return Error{where + ": not a catalog: the file is not an SQLite database"};
    } else if (!QDir().mkpath(fi.absolutePath())) {
      return Error{where + ": cannot create directory " + fi.absolutePath().toStdString()};
    }
    QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), conn);
    db.setDatabaseName(path);
  }
  Catalog c(location, conn);
  {
    QSqlDatabase db = QSqlDatabase::database(conn, false);
    if (!db.open()) return Error{where + ": cannot open: " + db.lastError().text().toStdString()};
  }
  Sql s(conn,
        location.isEmpty() ? QStringLiteral("catalog") : QStringLiteral("catalog ") + location);
  if (!pg) {
    if (auto r = s.run(QStringLiteral("PRAGMA foreign_keys = ON")); !r)
      return Error{where + ": corrupt or unreadable: " + r.error().message};
    // A truncated or damaged file: quick_check reads every page once.
    auto q = s.run(QStringLiteral("PRAGMA quick_check"));
    if (!q) return Error{where + ": corrupt or unreadable: " + q.error().message};
    if (q->next() && q->value(0).toString() != QLatin1String("ok"))
      return Error{where + ": corrupt: " + ss(q->value(0))};
  }
  if (auto m = c.migrate(); !m) return m.error();
  return c;
}

Status Catalog::migrate() {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  const QStringList tables = s.db().tables();
  int current = 0;
  if (!tables.contains(QStringLiteral("schema_version"))) {
    QStringList others;
    for (const QString& t : tables)
      if (!t.startsWith(QLatin1String("sqlite_"))) others << t;
    if (!others.isEmpty())
      return Error{s.where() + ": not a RIMU catalog (it has tables " +
                   others.join(", ").left(100).toStdString() + " but no schema_version)"};
    if (tables.isEmpty() && s.db().lastError().isValid())
      return Error{s.where() + ": corrupt or unreadable: " + s.lastError()};
  } else {
    auto v = s.scalar(QStringLiteral("SELECT MAX(version) FROM schema_version"));
    if (!v) return v.error();
    current = int(*v);
  }
  if (current > kSchemaVersion)
    return Error{s.where() + ": schema version " + std::to_string(current) +
                 " is newer than this program's (" + std::to_string(kSchemaVersion) +
                 "): use a newer rimu; the catalog was left unchanged"};
  for (const Migration& m : migrations()) {
    if (m.version <= current) continue;
    Txn t(s);
    if (!t.started()) return Error{s.where() + ": cannot start a transaction: " + s.lastError()};
    for (const char* sql : m.sql)
      if (auto r = s.run(QString::fromLatin1(sql)); !r)
        return Error{"migration to schema version " + std::to_string(m.version) +
                     " failed (nothing of it applied): " + r.error().message};
    if (auto r = s.run(QStringLiteral("INSERT INTO schema_version (version, applied_utc) VALUES "
                                      "(?, ?)"),
                       {m.version, qs(fusion::nowUtcIso8601())});
        !r)
      return r.error();
    if (auto c = t.commit(); !c) return c.error();
    current = m.version;
  }
  version_ = current;
  return okStatus();
}

Result<ImportSummary> Catalog::importAllan(const AllanResult& r, const ImportOptions& opt) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  if (opt.batch.empty()) return Error{"catalog import: a batch name is needed (--batch NAME)"};
  // Slots of the boards in the result, in board order.
  std::vector<std::string> boardSlots;
  for (const ChannelResult& c : r.channels)
    if (c.isBoard() && c.has_params &&
        std::find(boardSlots.begin(), boardSlots.end(), c.source) == boardSlots.end())
      boardSlots.push_back(c.source);
  std::sort(boardSlots.begin(), boardSlots.end(),
            [](const std::string& a, const std::string& b) { return slotIndex(a) < slotIndex(b); });
  if (boardSlots.empty())
    return Error{"catalog import: " + opt.file +
                 ": no board gyroscope or accelerometer channels (b<N>.gyr.*, b<N>.acc.*)"};

  Txn txn(s);
  if (!txn.started()) return Error{s.where() + ": cannot start a transaction: " + s.lastError()};
  const std::string now = fusion::nowUtcIso8601();
  auto batchId = ensureBatch(s, opt.batch);
  if (!batchId) return batchId.error();
  auto sid = s.scalar(QStringLiteral("SELECT MAX(id) FROM sessions"));
  if (!sid) return sid.error();
  ImportSummary sum;
  sum.session_id = *sid + 1;
  {
    QVariantList a;
    a << qlonglong(sum.session_id) << qlonglong(*batchId) << qs(opt.kind) << qs(opt.start_utc)
      << opt.duration_s << qs(opt.file) << qs(now);
    bindTemp(a, opt.scan ? &opt.scan->all : nullptr);
    if (auto q = s.run(QStringLiteral("INSERT INTO sessions (id, batch_id, kind, start_utc, "
                                      "duration_s, file, imported_utc, temp_n, temp_min_degc, "
                                      "temp_max_degc, temp_mean_degc, temp_std_degc) VALUES (?, ?, "
                                      "?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"),
                       a);
        !q)
      return q.error();
  }
  auto insNoise = s.prepare(QStringLiteral(
      "INSERT INTO noise_params (session_id, board_id, sensor, axis, term, determined, value_si, "
      "lo_si, hi_si, reason, readout_si, readout_tau_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
      "?)"));
  if (!insNoise) return insNoise.error();
  auto insPoint = s.prepare(QStringLiteral(
      "INSERT INTO allan_points (session_id, board_id, sensor, axis, tau_s, dev, lo, hi) VALUES "
      "(?, ?, ?, ?, ?, ?, ?, ?)"));
  if (!insPoint) return insPoint.error();
  auto insTemp = s.prepare(QStringLiteral(
      "INSERT INTO temperatures (session_id, board_id, t_s, degc) VALUES (?, ?, ?, ?)"));
  if (!insTemp) return insTemp.error();

  std::set<std::string> seenSerials;
  for (const std::string& slot : boardSlots) {
    const int idx = slotIndex(slot);
    std::string serial, face;
    if (auto it = opt.serial.find(slot); it != opt.serial.end()) serial = it->second;
    if (auto it = opt.face.find(slot); it != opt.face.end()) face = it->second;
    if (opt.scan && opt.scan->have_info && idx >= 0 && size_t(idx) < opt.scan->info.boards.size()) {
      const BoardInfo& bi = opt.scan->info.boards[size_t(idx)];
      if (serial.empty()) serial = bi.serial;
      if (face.empty()) face = faceName(bi.face);
    }
    if (serial.empty()) serial = opt.batch + "-" + slot;
    if (!seenSerials.insert(serial).second)
      return Error{"catalog import: serial '" + serial + "' given to two boards of one session"};
    auto row = s.run(QStringLiteral("SELECT bo.id, ba.name FROM boards bo JOIN batches ba ON "
                                    "ba.id = bo.batch_id WHERE bo.serial = ?"),
                     {qs(serial)});
    if (!row) return row.error();
    int64_t boardId = 0;
    if (row->next()) {
      boardId = row->value(0).toLongLong();
      if (ss(row->value(1)) != opt.batch)
        return Error{"catalog import: board " + serial + " belongs to batch '" + ss(row->value(1)) +
                     "', not '" + opt.batch + "'"};
      if (!face.empty())
        if (auto q = s.run(QStringLiteral("UPDATE boards SET face = ? WHERE id = ?"),
                           {qs(face), qlonglong(boardId)});
            !q)
          return q.error();
    } else {
      auto next = s.scalar(QStringLiteral("SELECT MAX(id) FROM boards"));
      if (!next) return next.error();
      boardId = *next + 1;
      if (auto q = s.run(QStringLiteral("INSERT INTO boards (id, serial, batch_id, face) VALUES "
                                        "(?, ?, ?, ?)"),
                         {qlonglong(boardId), qs(serial), qlonglong(*batchId), qs(face)});
          !q)
        return q.error();
    }
    {
      QVariantList a;
      a << qlonglong(sum.session_id) << qlonglong(boardId) << qs(slot);
      const TempStats* t = opt.scan && idx >= 0 && size_t(idx) < opt.scan->board.size()
                               ? &opt.scan->board[size_t(idx)]
                               : nullptr;
      bindTemp(a, t);
      if (auto q = s.run(QStringLiteral("INSERT INTO session_boards (session_id, board_id, slot, "
                                        "temp_n, temp_min_degc, temp_max_degc, temp_mean_degc, "
                                        "temp_std_degc) VALUES (?, ?, ?, ?, ?, ?, ?, ?)"),
                         a);
          !q)
        return q.error();
    }
    for (const ChannelResult& c : r.channels) {
      if (c.source != slot || !c.has_params) continue;
      for (allan::Term t : allan::kAllTerms) {
        const TermValue& v = c.params[size_t(t)];
        const TermReadout& ro = c.readout[size_t(t)];
        QVariantList a;
        a << qlonglong(sum.session_id) << qlonglong(boardId) << qs(c.sensor) << qs(c.axis)
          << QString::fromLatin1(allan::termName(t)) << (v.determined ? 1 : 0)
          << (v.determined ? QVariant(v.value_si) : nullDouble())
          << (v.determined ? QVariant(v.lo_si) : nullDouble())
          << (v.determined ? QVariant(v.hi_si) : nullDouble()) << qs(v.reason)
          << (ro.determined ? QVariant(ro.value_si) : nullDouble())
          << (ro.determined ? QVariant(ro.tau_s) : nullDouble());
        if (auto e = s.exec(*insNoise, a); !e)
          return Error{e.error().message + " (board " + serial + " " + c.name + ")"};
        sum.params += v.determined ? 1 : 0;
      }
      for (const CurvePoint& p : c.points) {
        if (auto e = s.exec(*insPoint, {qlonglong(sum.session_id), qlonglong(boardId), qs(c.sensor),
                                        qs(c.axis), p.tau_s, p.dev, p.lo, p.hi});
            !e)
          return e.error();
        ++sum.points;
      }
    }
    if (opt.scan && idx >= 0 && size_t(idx) < opt.scan->history.size())
      for (const TempPoint& p : opt.scan->history[size_t(idx)])
        if (auto e =
                s.exec(*insTemp, {qlonglong(sum.session_id), qlonglong(boardId), p.t_s, p.degC});
            !e)
          return e.error();
    sum.serials.push_back(serial);
    ++sum.boards;
  }
  if (auto c = txn.commit(); !c) return c.error();
  return sum;
}

Result<int> Catalog::importWeights(const fusion::WeightTable& t, const std::string& batch_in,
                                   int64_t session_id, const std::string& file) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  const std::string batch = batch_in.empty() ? t.batch : batch_in;
  if (batch.empty())
    return Error{"catalog import: " + file +
                 ": the weight table names no batch: give --batch NAME"};
  if (auto v = fusion::validate(t); !v)
    return Error{"catalog import: " + file + ": " + v.error().message};
  Txn txn(s);
  if (!txn.started()) return Error{s.where() + ": cannot start a transaction: " + s.lastError()};
  auto batchId = ensureBatch(s, batch);
  if (!batchId) return batchId.error();
  if (session_id != 0) {
    auto sb = s.scalar(QStringLiteral("SELECT batch_id FROM sessions WHERE id = ?"),
                       {qlonglong(session_id)});
    if (!sb) return sb.error();
    if (*sb == 0) return Error{"catalog import: no session " + std::to_string(session_id)};
    if (*sb != *batchId)
      return Error{"catalog import: session " + std::to_string(session_id) + " is not of batch '" +
                   batch + "'"};
  }
  auto ver = s.scalar(QStringLiteral("SELECT MAX(version) FROM weight_tables WHERE batch_id = ?"),
                      {qlonglong(*batchId)});
  if (!ver) return ver.error();
  auto id = s.scalar(QStringLiteral("SELECT MAX(id) FROM weight_tables"));
  if (!id) return id.error();
  const int version = int(*ver) + 1;
  if (auto q = s.run(QStringLiteral("INSERT INTO weight_tables (id, batch_id, version, session_id, "
                                    "method, created_utc, file, body) VALUES (?, ?, ?, ?, ?, ?, ?, "
                                    "?)"),
                     {qlonglong(*id + 1), qlonglong(*batchId), version,
                      session_id ? QVariant(qlonglong(session_id))
                                 : QVariant(QMetaType::fromType<qlonglong>()),
                      QString::fromLatin1(fusion::methodName(t.method)),
                      qs(t.created_utc.empty() ? fusion::nowUtcIso8601() : t.created_utc), qs(file),
                      qs(fusion::toJson(t))});
      !q)
    return q.error();
  if (auto c = txn.commit(); !c) return c.error();
  return version;
}

namespace {
std::string sha256Hex(const std::string& bytes) {
  return QCryptographicHash::hash(QByteArrayView(bytes.data(), qsizetype(bytes.size())),
                                  QCryptographicHash::Sha256)
      .toHex()
      .toStdString();
}
// What a board's calibration holds, in file order.
std::string kindsOf(const calib::BoardCal& b) {
  std::string k;
  auto add = [&](bool has, const char* name) {
    if (!has) return;
    if (!k.empty()) k += ',';
    k += name;
  };
  add(b.acc.has_value(), "acc");
  add(b.gyr.has_value(), "gyr");
  add(b.alignment_mrad.has_value(), "align");
  add(b.mag_alignment_mrad.has_value(), "mag_align");
  add(b.latency_ms.has_value(), "latency");
  add(b.thermal.has_value(), "thermal");
  return k;
}
}  // namespace

Result<CalibrationRow> Catalog::importCalibration(const std::string& bytes,
                                                  const CalibrationImport& in) {
  const std::string what = "catalog import-calibration: " + (in.file.empty() ? "" : in.file + ": ");
  if (in.cube.empty() || in.cube.size() > 100 ||
      std::any_of(in.cube.begin(), in.cube.end(), [](char c) { return uint8_t(c) < 0x20; }))
    return Error{"catalog import-calibration: cube id '" + in.cube +
                 "': expected 1 to 100 printable characters (--cube ID)"};
  auto cal = calib::parseCalibration(bytes);
  if (!cal) return Error{what + cal.error().message};
  // TEXT keeps characters, not bytes: refuse what would not come back identical.
  const QString text = QString::fromUtf8(bytes.data(), qsizetype(bytes.size()));
  if (text.toUtf8().toStdString() != bytes)
    return Error{what + "the file is not plain UTF-8 text (it would not come back byte-exact)"};
  std::string when = in.calibrated_utc;
  if (when.empty()) {
    when = fusion::nowUtcIso8601();
  } else if (!QDateTime::fromString(QString::fromStdString(when), Qt::ISODate).isValid()) {
    return Error{"catalog import-calibration: date '" + when +
                 "': expected ISO 8601 UTC, e.g. 2026-12-14T10:00:00Z"};
  }
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  Txn txn(s);
  if (!txn.started()) return Error{s.where() + ": cannot start a transaction: " + s.lastError()};
  if (in.session_id != 0) {
    auto n = s.scalar(QStringLiteral("SELECT COUNT(*) FROM sessions WHERE id = ?"),
                      {qlonglong(in.session_id)});
    if (!n) return n.error();
    if (*n == 0)
      return Error{"catalog import-calibration: no session " + std::to_string(in.session_id)};
  }
  auto last = s.scalar(QStringLiteral("SELECT MAX(version) FROM calibrations WHERE cube = ?"),
                       {qs(in.cube)});
  if (!last) return last.error();
  auto id = s.scalar(QStringLiteral("SELECT MAX(id) FROM calibrations"));
  if (!id) return id.error();
  CalibrationRow row;
  row.id = *id + 1;
  row.cube = in.cube;
  row.version = int(*last + 1);
  row.session_id = in.session_id;
  row.calibrated_utc = when;
  row.imported_utc = fusion::nowUtcIso8601();
  row.reference = cal->reference;
  row.source = cal->source;
  row.file = in.file;
  row.bytes = int64_t(bytes.size());
  row.sha256 = sha256Hex(bytes);
  if (auto q = s.run(QStringLiteral("INSERT INTO calibrations (id, cube, version, session_id, "
                                    "calibrated_utc, imported_utc, reference, source, file, bytes, "
                                    "sha256, body) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"),
                     {qlonglong(row.id), qs(row.cube), row.version,
                      row.session_id ? QVariant(qlonglong(row.session_id))
                                     : QVariant(QMetaType::fromType<qlonglong>()),
                      qs(row.calibrated_utc), qs(row.imported_utc), qs(row.reference),
                      qs(row.source), qs(row.file), qlonglong(row.bytes), qs(row.sha256), text});
      !q)
    return q.error();
  for (const calib::BoardCal& b : cal->boards) {
    row.boards.push_back({b.id, kindsOf(b)});
    if (auto q = s.run(QStringLiteral("INSERT INTO calibration_boards (calibration_id, board, "
                                      "kinds) VALUES (?, ?, ?)"),
                       {qlonglong(row.id), qs(b.id), qs(row.boards.back().kinds)});
        !q)
      return q.error();
  }
  if (auto c = txn.commit(); !c) return c.error();
  return row;
}

Result<std::vector<CalibrationRow>> Catalog::calibrations(const std::string& cube) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  QString sql = QStringLiteral(
      "SELECT id, cube, version, session_id, calibrated_utc, imported_utc, reference, source, "
      "file, bytes, sha256 FROM calibrations");
  QVariantList a;
  if (!cube.empty()) {
    sql += QStringLiteral(" WHERE cube = ?");
    a << qs(cube);
  }
  sql += QStringLiteral(" ORDER BY cube, version");
  auto q = s.run(sql, a);
  if (!q) return q.error();
  std::vector<CalibrationRow> out;
  std::map<int64_t, size_t> index;
  while (q->next()) {
    CalibrationRow r;
    r.id = q->value(0).toLongLong();
    r.cube = ss(q->value(1));
    r.version = q->value(2).toInt();
    r.session_id = q->value(3).isNull() ? 0 : q->value(3).toLongLong();
    r.calibrated_utc = ss(q->value(4));
    r.imported_utc = ss(q->value(5));
    r.reference = ss(q->value(6));
    r.source = ss(q->value(7));
    r.file = ss(q->value(8));
    r.bytes = q->value(9).toLongLong();
    r.sha256 = ss(q->value(10));
    index[r.id] = out.size();
    out.push_back(std::move(r));
  }
  auto b = s.run(QStringLiteral(
      "SELECT calibration_id, board, kinds FROM calibration_boards ORDER BY calibration_id"));
  if (!b) return b.error();
  while (b->next())
    if (auto it = index.find(b->value(0).toLongLong()); it != index.end())
      out[it->second].boards.push_back({ss(b->value(1)), ss(b->value(2))});
  return out;
}

Result<std::string> Catalog::calibrationBytes(int64_t id) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto q = s.run(QStringLiteral("SELECT body, bytes, sha256 FROM calibrations WHERE id = ?"),
                 {qlonglong(id)});
  if (!q) return q.error();
  if (!q->next()) return Error{"catalog: no calibration " + std::to_string(id)};
  std::string body = q->value(0).toString().toUtf8().toStdString();
  if (int64_t(body.size()) != q->value(1).toLongLong() || sha256Hex(body) != ss(q->value(2)))
    return Error{"catalog: calibration " + std::to_string(id) +
                 " is damaged: its text no longer matches the SHA-256 recorded at import"};
  return body;
}

Result<std::vector<BatchRow>> Catalog::batches() {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto q = s.run(QStringLiteral(
      "SELECT b.name, b.created_utc, (SELECT COUNT(*) FROM boards x WHERE x.batch_id = b.id), "
      "(SELECT COUNT(*) FROM sessions x WHERE x.batch_id = b.id), (SELECT COUNT(*) FROM "
      "weight_tables x WHERE x.batch_id = b.id) FROM batches b ORDER BY b.name"));
  if (!q) return q.error();
  std::vector<BatchRow> out;
  while (q->next())
    out.push_back({ss(q->value(0)), ss(q->value(1)), q->value(2).toInt(), q->value(3).toInt(),
                   q->value(4).toInt()});
  return out;
}

Result<std::vector<BoardRow>> Catalog::boards(const std::string& batch) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto q = runForBatch(
      s,
      QStringLiteral(
          "SELECT bo.serial, ba.name, bo.face, bo.note, (SELECT COUNT(*) FROM session_boards sb "
          "WHERE sb.board_id = bo.id) FROM boards bo JOIN batches ba ON ba.id = bo.batch_id"),
      batch, "ba.name, bo.serial");
  if (!q) return q.error();
  std::vector<BoardRow> out;
  while (q->next())
    out.push_back(
        {ss(q->value(0)), ss(q->value(1)), ss(q->value(2)), ss(q->value(3)), q->value(4).toInt()});
  return out;
}

Result<std::vector<SessionRow>> Catalog::sessions(const std::string& batch) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto q = runForBatch(
      s,
      QStringLiteral(
          "SELECT s.id, ba.name, s.kind, s.start_utc, s.duration_s, s.file, s.imported_utc, "
          "s.temp_n, s.temp_min_degc, s.temp_max_degc, s.temp_mean_degc, s.temp_std_degc, (SELECT "
          "COUNT(*) FROM session_boards sb WHERE sb.session_id = s.id) FROM sessions s JOIN "
          "batches "
          "ba ON ba.id = s.batch_id"),
      batch, "s.id");
  if (!q) return q.error();
  std::vector<SessionRow> out;
  while (q->next()) {
    SessionRow r;
    r.id = q->value(0).toLongLong();
    r.batch = ss(q->value(1));
    r.kind = ss(q->value(2));
    r.start_utc = ss(q->value(3));
    r.duration_s = q->value(4).toDouble();
    r.file = ss(q->value(5));
    r.imported_utc = ss(q->value(6));
    r.temp = tempOf(*q, 7);
    r.boards = q->value(12).toInt();
    out.push_back(std::move(r));
  }
  return out;
}

Result<BoardHistory> Catalog::boardHistory(const std::string& serial) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto all = boards();
  if (!all) return all.error();
  BoardHistory h;
  bool found = false;
  for (const BoardRow& b : *all)
    if (b.serial == serial) {
      h.board = b;
      found = true;
    }
  if (!found) return Error{"catalog: no board with serial '" + serial + "'"};
  auto q = s.run(
      QStringLiteral("SELECT s.id, s.kind, s.start_utc, s.duration_s, s.file, s.imported_utc, "
                     "sb.slot, sb.temp_n, sb.temp_min_degc, sb.temp_max_degc, sb.temp_mean_degc, "
                     "sb.temp_std_degc, sb.board_id FROM session_boards sb JOIN sessions s ON s.id "
                     "= sb.session_id JOIN boards bo ON bo.id = sb.board_id WHERE bo.serial = ? "
                     "ORDER BY s.id"),
      {qs(serial)});
  if (!q) return q.error();
  std::vector<int64_t> boardIds;
  while (q->next()) {
    BoardSession bs;
    bs.session.id = q->value(0).toLongLong();
    bs.session.batch = h.board.batch;
    bs.session.kind = ss(q->value(1));
    bs.session.start_utc = ss(q->value(2));
    bs.session.duration_s = q->value(3).toDouble();
    bs.session.file = ss(q->value(4));
    bs.session.imported_utc = ss(q->value(5));
    bs.slot = ss(q->value(6));
    bs.temp = tempOf(*q, 7);
    boardIds.push_back(q->value(12).toLongLong());
    h.sessions.push_back(std::move(bs));
  }
  for (size_t i = 0; i < h.sessions.size(); ++i) {
    auto n = s.run(QStringLiteral("SELECT sensor, axis, term, determined, value_si, lo_si, hi_si, "
                                  "reason, readout_si, readout_tau_s FROM noise_params WHERE "
                                  "session_id = ? AND board_id = ? ORDER BY sensor DESC, axis, "
                                  "term"),
                   {qlonglong(h.sessions[i].session.id), qlonglong(boardIds[i])});
    if (!n) return n.error();
    while (n->next()) {
      NoiseRow r;
      r.sensor = ss(n->value(0));
      r.axis = ss(n->value(1));
      r.term = termOf(n->value(2).toString());
      r.value.determined = n->value(3).toInt() != 0;
      r.value.value_si = n->value(4).toDouble();
      r.value.lo_si = n->value(5).toDouble();
      r.value.hi_si = n->value(6).toDouble();
      r.value.reason = ss(n->value(7));
      r.readout.determined = !n->value(8).isNull();
      r.readout.value_si = n->value(8).toDouble();
      r.readout.tau_s = n->value(9).toDouble();
      h.sessions[i].noise.push_back(std::move(r));
    }
    // Keep Q N B K R order within an axis.
    std::stable_sort(h.sessions[i].noise.begin(), h.sessions[i].noise.end(),
                     [](const NoiseRow& a, const NoiseRow& b) {
                       if (a.sensor != b.sensor) return a.sensor > b.sensor;  // gyr before acc
                       if (a.axis != b.axis) return a.axis < b.axis;
                       return int(a.term) < int(b.term);
                     });
  }
  return h;
}

Result<std::vector<std::pair<BoardRow, int64_t>>> Catalog::newestSessions(
    const std::string& batch) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto bs = boards(batch);
  if (!bs) return bs.error();
  std::vector<std::pair<BoardRow, int64_t>> out;
  for (const BoardRow& b : *bs) {
    auto id = s.scalar(QStringLiteral("SELECT MAX(sb.session_id) FROM session_boards sb JOIN "
                                      "boards bo ON bo.id = sb.board_id WHERE bo.serial = ?"),
                       {qs(b.serial)});
    if (!id) return id.error();
    out.emplace_back(b, *id);
  }
  return out;
}

namespace {
// Determined values of each board's newest session: (serial, sensor, axis, term, value).
struct Val {
  std::string serial, sensor, axis;
  allan::Term term;
  double v;
};
Result<std::vector<Val>> newestValues(Sql& s, const std::string& batch) {
  auto q = s.run(
      QStringLiteral("SELECT bo.serial, np.sensor, np.axis, np.term, np.value_si FROM noise_params "
                     "np JOIN boards bo ON bo.id = np.board_id JOIN batches ba ON ba.id = "
                     "bo.batch_id WHERE ba.name = ? AND np.determined = 1 AND np.session_id = "
                     "(SELECT MAX(sb.session_id) FROM session_boards sb WHERE sb.board_id = "
                     "bo.id) ORDER BY bo.serial"),
      {qs(batch)});
  if (!q) return q.error();
  std::vector<Val> out;
  while (q->next())
    out.push_back({ss(q->value(0)), ss(q->value(1)), ss(q->value(2)),
                   termOf(q->value(3).toString()), q->value(4).toDouble()});
  return out;
}
}  // namespace

Result<BatchView> Catalog::batch(const std::string& name, double k_sigma) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto all = batches();
  if (!all) return all.error();
  BatchView v;
  v.k_sigma = k_sigma;
  bool found = false;
  for (const BatchRow& b : *all)
    if (b.name == name) {
      v.batch = b;
      found = true;
    }
  if (!found) return Error{"catalog: no batch named '" + name + "'"};
  auto bs = boards(name);
  if (!bs) return bs.error();
  v.boards = *bs;
  auto vals = newestValues(s, name);
  if (!vals) return vals.error();
  std::map<std::tuple<int, std::string, int>, TermSpread> groups;  // (gyr first, axis, term)
  for (const Val& x : *vals) {
    auto key = std::make_tuple(x.sensor == "gyr" ? 0 : 1, x.axis, int(x.term));
    TermSpread& t = groups[key];
    t.sensor = x.sensor;
    t.axis = x.axis;
    t.term = x.term;
    t.values.push_back({x.serial, x.v, 0, false});
  }
  for (auto& [key, t] : groups) {
    std::vector<double> xs;
    for (const auto& x : t.values) xs.push_back(x.value_si);
    std::tie(t.median_si, t.sigma_si) = medianAndRobustSigma(xs);
    for (auto& x : t.values) {
      if (t.sigma_si > 0) x.z = (x.value_si - t.median_si) / t.sigma_si;
      x.outlier = t.values.size() >= 3 && t.sigma_si > 0 && std::fabs(x.z) > k_sigma;
    }
    v.terms.push_back(std::move(t));
  }
  return v;
}

Result<std::vector<TermComparison>> Catalog::compare(const std::string& a, const std::string& b) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto all = batches();
  if (!all) return all.error();
  for (const std::string& n : {a, b})
    if (std::none_of(all->begin(), all->end(), [&](const BatchRow& r) { return r.name == n; }))
      return Error{"catalog: no batch named '" + n + "'"};
  auto va = newestValues(s, a);
  if (!va) return va.error();
  auto vb = newestValues(s, b);
  if (!vb) return vb.error();
  std::map<std::pair<int, int>, std::pair<std::vector<double>, std::vector<double>>> g;
  for (const Val& x : *va) g[{x.sensor == "gyr" ? 0 : 1, int(x.term)}].first.push_back(x.v);
  for (const Val& x : *vb) g[{x.sensor == "gyr" ? 0 : 1, int(x.term)}].second.push_back(x.v);
  std::vector<TermComparison> out;
  for (auto& [key, vals] : g) {
    TermComparison c;
    c.sensor = key.first == 0 ? "gyr" : "acc";
    c.term = allan::Term(key.second);
    c.n_a = int(vals.first.size());
    c.n_b = int(vals.second.size());
    std::tie(c.median_a, c.sigma_a) = medianAndRobustSigma(vals.first);
    std::tie(c.median_b, c.sigma_b) = medianAndRobustSigma(vals.second);
    c.ratio = c.median_a != 0 ? c.median_b / c.median_a : 0;
    if (c.n_a > 0 && c.n_b > 0) {
      // Standard error of a median: sqrt(pi/2) sigma / sqrt(n) = 1.2533 sigma / sqrt(n).
      const double se =
          1.2533 * std::sqrt(c.sigma_a * c.sigma_a / c.n_a + c.sigma_b * c.sigma_b / c.n_b);
      c.differs = std::fabs(c.median_b - c.median_a) > 2 * se && se > 0;
    }
    out.push_back(c);
  }
  return out;
}

Result<std::vector<ChannelResult>> Catalog::sessionChannels(int64_t session_id) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto q = s.run(QStringLiteral("SELECT sb.slot, np.sensor, np.axis, np.term, np.determined, "
                                "np.value_si, np.lo_si, np.hi_si, np.reason, np.readout_si, "
                                "np.readout_tau_s FROM noise_params np JOIN session_boards sb ON "
                                "sb.session_id = np.session_id AND sb.board_id = np.board_id "
                                "WHERE np.session_id = ?"),
                 {qlonglong(session_id)});
  if (!q) return q.error();
  std::map<std::tuple<int, int, std::string>, ChannelResult> ch;
  auto get = [&](const std::string& slot, const std::string& sensor,
                 const std::string& axis) -> ChannelResult& {
    ChannelResult& c = ch[{slotIndex(slot), sensor == "gyr" ? 0 : 1, axis}];
    if (c.name.empty()) {
      c.name = slot + "." + sensor + "." + axis;
      c.source = slot;
      c.sensor = sensor;
      c.axis = axis;
      c.has_params = sensorKindOf(sensor, &c.kind);
      c.unit = c.kind == allan::SensorKind::Gyro ? "rad/s" : "m/s^2";
    }
    return c;
  };
  while (q->next()) {
    ChannelResult& c = get(ss(q->value(0)), ss(q->value(1)), ss(q->value(2)));
    const auto t = size_t(termOf(q->value(3).toString()));
    c.params[t].determined = q->value(4).toInt() != 0;
    c.params[t].value_si = q->value(5).toDouble();
    c.params[t].lo_si = q->value(6).toDouble();
    c.params[t].hi_si = q->value(7).toDouble();
    c.params[t].reason = ss(q->value(8));
    c.readout[t].determined = !q->value(9).isNull();
    c.readout[t].value_si = q->value(9).toDouble();
    c.readout[t].tau_s = q->value(10).toDouble();
  }
  auto p = s.run(QStringLiteral("SELECT sb.slot, p.sensor, p.axis, p.tau_s, p.dev, p.lo, p.hi "
                                "FROM allan_points p JOIN session_boards sb ON sb.session_id = "
                                "p.session_id AND sb.board_id = p.board_id WHERE p.session_id = ? "
                                "ORDER BY sb.slot, p.sensor, p.axis, p.tau_s"),
                 {qlonglong(session_id)});
  if (!p) return p.error();
  while (p->next())
    get(ss(p->value(0)), ss(p->value(1)), ss(p->value(2)))
        .points.push_back({p->value(3).toDouble(), p->value(4).toDouble(), p->value(5).toDouble(),
                           p->value(6).toDouble()});
  std::vector<ChannelResult> out;
  for (auto& [k, c] : ch) out.push_back(std::move(c));
  return out;
}

Result<std::vector<std::vector<TempPoint>>> Catalog::sessionTemperatures(int64_t session_id) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto q = s.run(QStringLiteral("SELECT sb.slot, t.t_s, t.degc FROM temperatures t JOIN "
                                "session_boards sb ON sb.session_id = t.session_id AND "
                                "sb.board_id = t.board_id WHERE t.session_id = ? ORDER BY "
                                "sb.slot, t.t_s"),
                 {qlonglong(session_id)});
  if (!q) return q.error();
  std::vector<std::vector<TempPoint>> out;
  while (q->next()) {
    const int i = slotIndex(ss(q->value(0)));
    if (i < 0 || i > 64) continue;
    if (out.size() <= size_t(i)) out.resize(size_t(i) + 1);
    out[size_t(i)].push_back({q->value(1).toDouble(), q->value(2).toDouble()});
  }
  return out;
}

Result<std::optional<std::pair<int, fusion::WeightTable>>> Catalog::latestWeights(
    const std::string& batch) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto q = s.run(QStringLiteral("SELECT w.version, w.body FROM weight_tables w JOIN batches ba ON "
                                "ba.id = w.batch_id WHERE ba.name = ? ORDER BY w.version DESC "
                                "LIMIT 1"),
                 {qs(batch)});
  if (!q) return q.error();
  if (!q->next()) return std::optional<std::pair<int, fusion::WeightTable>>{};
  const int version = q->value(0).toInt();
  auto t = fusion::parseWeightsJson(ss(q->value(1)));
  if (!t)
    return Error{"catalog: weight table " + std::to_string(version) + " of batch '" + batch +
                 "' is damaged: " + t.error().message};
  return std::optional<std::pair<int, fusion::WeightTable>>{std::make_pair(version, *t)};
}

}  // namespace rimu::catalog
