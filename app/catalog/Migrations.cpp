// SPDX-License-Identifier: GPL-3.0-or-later
// The schema's migrations and applying the missing ones at open.
#include <QSqlError>
#include <QStringList>

#include "catalog/Catalog.h"
#include "catalog/Sql.h"
#include "common/Time.h"
#include "fusion/WeightFiles.h"

namespace rimu::catalog {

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
      {4,
       "the source's SHA-256 per session: importing the same recording into its batch again is "
       "a no-op; boards indexed by batch",
       {
           // NULL for sessions imported before (both dialects let NULLs repeat
           // under a UNIQUE index).
           "ALTER TABLE sessions ADD COLUMN source_sha256 VARCHAR(64)",
           "CREATE UNIQUE INDEX sessions_by_source ON sessions (batch_id, source_sha256)",
           // A lab's catalog of thousands of batches: the batch list's
           // board counts (bench_catalog BM_LabBatchList).
           "CREATE INDEX boards_by_batch ON boards (batch_id)",
       }},
  };
  return m;
}

Status Catalog::migrate() {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  // The schema's version, read again inside each write transaction: a
  // client that waited for another's migration sees what it did.
  auto readVersion = [&]() -> Result<int> {
    const QStringList tables = s.db().tables();
    if (tables.contains(QStringLiteral("schema_version"))) {
      auto v = s.scalar(QStringLiteral("SELECT MAX(version) FROM schema_version"));
      if (!v) return v.error();
      return int(*v);
    }
    QStringList others;
    for (const QString& t : tables)
      if (!t.startsWith(QLatin1String("sqlite_"))) others << t;
    if (!others.isEmpty())
      return Error{s.where() + ": not a RIMU catalog (it has tables " +
                   others.join(", ").left(100).toStdString() + " but no schema_version)"};
    if (tables.isEmpty() && s.db().lastError().isValid())
      return Error{s.where() + ": corrupt or unreadable: " + s.lastError()};
    return 0;
  };
  auto newer = [&](int v) {
    return Error{s.where() + ": schema version " + std::to_string(v) +
                 " is newer than this program's (" + std::to_string(kSchemaVersion) +
                 "): use a newer rimu; the catalog was left unchanged"};
  };
  auto current = readVersion();
  if (!current) return current.error();
  if (*current > kSchemaVersion) return newer(*current);
  while (*current < kSchemaVersion) {
    Txn t(s);  // one migrating client at a time (Sql.h)
    if (!t.started()) return Error{s.where() + ": cannot start a transaction: " + s.lastError()};
    current = readVersion();
    if (!current) return current.error();
    if (*current > kSchemaVersion) return newer(*current);
    const Migration* m = nullptr;
    for (const Migration& x : migrations())
      if (x.version == *current + 1) m = &x;
    if (!m) break;
    for (const char* sql : m->sql)
      if (auto r = s.ddl(sql); !r)
        return Error{"migration to schema version " + std::to_string(m->version) +
                     " failed (nothing of it applied): " + r.error().message};
    if (auto r = s.run(QStringLiteral("INSERT INTO schema_version (version, applied_utc) VALUES "
                                      "(?, ?)"),
                       {m->version, qs(nowIso8601())});
        !r)
      return r.error();
    if (auto c = t.commit(); !c) return c.error();
    qCInfo(lcCatalog, "%s: migrated to schema version %d (%s)", qPrintable(location_), m->version,
           m->what);
    current = m->version;
  }
  version_ = *current;
  return okStatus();
}

}  // namespace rimu::catalog
