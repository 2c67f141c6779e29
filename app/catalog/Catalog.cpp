// SPDX-License-Identifier: GPL-3.0-or-later
#include "catalog/Catalog.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSqlError>
#include <QStandardPaths>
#include <QUrl>
#include <QUrlQuery>
#include <atomic>

#include "catalog/Sql.h"

namespace rimu::catalog {

Q_LOGGING_CATEGORY(lcCatalog, "rimu.catalog", QtWarningMsg)

namespace {

std::atomic<int> gConnections{0};

}  // namespace

QString defaultLocation() {
  // The generic data directory + "rimu", not AppDataLocation: the same file
  // for `rimu` and for the station, whatever their application names.
  QString dir = QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation);
  dir = dir.isEmpty() ? QDir::homePath() + QStringLiteral("/.local/share/rimu")
                      : dir + QStringLiteral("/rimu");
  return QStringLiteral("sqlite:") + dir + QStringLiteral("/catalog.sqlite");
}

Result<PgConnection> pgConnection(const QString& location) {
  const QUrl u(location, QUrl::StrictMode);
  if (!u.isValid()) return Error{"not a valid URL: " + u.errorString().toStdString()};
  // A password in the URL would stand in the process list, the shell's
  // history and every log that names the catalog.
  if (!u.password().isEmpty())
    return Error{"a password in the URL is refused (it would show in process lists and logs): "
                 "put it in ~/.pgpass or the file $PGPASSFILE names, or use a service file "
                 "(?service=NAME, ~/.pg_service.conf)"};
  PgConnection c;
  c.host = u.host();
  c.port = u.port();
  c.user = u.userName();
  c.database = u.path().mid(1);
  if (c.database.contains(u'/')) return Error{"expected postgresql://USER@HOST[:PORT]/DB"};
  // libpq connection parameters passed through (www.postgresql.org/docs/15/
  // libpq-connect.html 34.1.2); host may be a Unix socket directory.
  static const QStringList kPassed = {"sslmode",     "sslrootcert",     "sslcert",
                                      "sslkey",      "sslcrl",          "service",
                                      "passfile",    "connect_timeout", "application_name",
                                      "target_session_attrs"};
  QStringList opts;
  for (const auto& [k, v] : QUrlQuery(u).queryItems(QUrl::FullyDecoded)) {
    if (k == QLatin1String("host")) {
      c.host = v;
    } else if (k == QLatin1String("port")) {
      bool ok = false;
      c.port = v.toInt(&ok);
      if (!ok || c.port <= 0 || c.port > 65535) return Error{"port '" + v.toStdString() + "': expected 1..65535"};
    } else if (k == QLatin1String("password")) {
      return Error{"a password in the URL is refused: put it in ~/.pgpass or $PGPASSFILE"};
    } else if (kPassed.contains(k)) {
      if (v.contains(u';') || v.contains(u' ') || v.contains(u'\''))
        return Error{"option " + k.toStdString() + ": spaces, quotes and ';' are not accepted"};
      opts << k + u'=' + v;
    } else {
      return Error{"unknown option '" + k.toStdString() + "' (accepted: host, port, " +
                   kPassed.join(", ").toStdString() + ")"};
    }
  }
  if (c.database.isEmpty() && !opts.join(u';').contains(QLatin1String("service=")))
    return Error{"no database: expected postgresql://USER@HOST[:PORT]/DB"};
  c.options = opts.join(u';');
  return c;
}

QString resolveLocation(const QString& db_option) {
  if (!db_option.isEmpty()) return db_option;
  const QString env = qEnvironmentVariable("RIMU_CATALOG");
  if (!env.isEmpty()) return env;
  return defaultLocation();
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
  const QString conn = QStringLiteral("rimu-catalog-%1").arg(gConnections.fetch_add(1));
  const bool pg = location.startsWith(QLatin1String("postgresql://")) ||
                  location.startsWith(QLatin1String("postgres://"));
  // Messages never repeat a password (one given in the URL is refused below).
  const std::string where =
      "catalog " +
      (pg ? QUrl(location).toString(QUrl::RemovePassword) : location).toStdString();
  if (pg) {
    if (!QSqlDatabase::isDriverAvailable(QStringLiteral("QPSQL")))
      return Error{where +
                   ": the Qt PostgreSQL driver QPSQL is not installed (Debian: libqt6sql6-psql)"};
    auto c = pgConnection(location);
    if (!c) return Error{where + ": " + c.error().message};
    QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QPSQL"), conn);
    if (!c->host.isEmpty()) db.setHostName(c->host);
    if (c->port > 0) db.setPort(c->port);
    db.setUserName(c->user);
    db.setDatabaseName(c->database);
    db.setConnectOptions(c->options);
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
    // Several writers at once (GNU parallel on one bench): wait for the
    // file's write lock instead of failing at once.
    db.setConnectOptions(QStringLiteral("QSQLITE_BUSY_TIMEOUT=60000"));
  }
  Catalog c(location, conn);
  {
    QSqlDatabase db = QSqlDatabase::database(conn, false);
    if (!db.open())
      return Error{where + ": cannot open: " + flatMessage(db.lastError().text().toStdString())};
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
  qCInfo(lcCatalog, "%s: open, schema version %d", qPrintable(location), c.version_);
  return c;
}

}  // namespace rimu::catalog
