// SPDX-License-Identifier: GPL-3.0-or-later
#include "catalog/Catalog.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSqlError>
#include <QStandardPaths>
#include <QUrl>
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
  qCInfo(lcCatalog, "%s: open, schema version %d", qPrintable(location), c.version_);
  return c;
}

}  // namespace rimu::catalog
