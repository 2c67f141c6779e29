// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The throwaway PostgreSQL cluster of the tests (tests/support/pg-cluster,
// the ctest fixture "postgresql"): its admin URL comes in RIMU_TEST_PG
// (postgresql://rimu_admin@/rimu?host=SOCKETDIR); these run raw statements
// as the cluster's superuser and empty the database between tests.
#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QStringList>
#include <QUrl>
#include <QUrlQuery>

namespace rimu::test {

// Statements as the cluster's superuser ("postgres") in the URL's database.
inline bool pgSuperuser(const QString& url, const QStringList& sql) {
  const QUrl u(url);
  bool ok = true;
  {
    QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QPSQL"), "pg-superuser");
    db.setHostName(QUrlQuery(u).queryItemValue(QStringLiteral("host")));
    db.setUserName(QStringLiteral("postgres"));
    db.setDatabaseName(u.path().mid(1));
    ok = db.open();
    if (!ok) qWarning("%s: %s", qPrintable(url), qPrintable(db.lastError().text()));
    QSqlQuery q(db);
    for (const QString& x : sql)
      if (ok && !q.exec(x)) {
        qWarning("%s: %s", qPrintable(x), qPrintable(q.lastError().text()));
        ok = false;
      }
    db.close();
  }
  QSqlDatabase::removeDatabase(QStringLiteral("pg-superuser"));
  return ok;
}

// The database emptied and set up again as docs/catalog.md "A lab server"
// does: the schema owned by rimu_admin, benches (rimu_writer) reading and
// writing, analysts (rimu_reader) reading what rimu_admin's migrations create.
inline bool pgResetSchema(const QString& url) {
  return pgSuperuser(url, {"DROP SCHEMA IF EXISTS public CASCADE",
                           "CREATE SCHEMA public AUTHORIZATION rimu_admin",
                           "GRANT USAGE ON SCHEMA public TO rimu_writer, rimu_reader",
                           "ALTER DEFAULT PRIVILEGES FOR ROLE rimu_admin IN SCHEMA public "
                           "GRANT SELECT, INSERT, UPDATE, DELETE ON TABLES TO rimu_writer",
                           "ALTER DEFAULT PRIVILEGES FOR ROLE rimu_admin IN SCHEMA public "
                           "GRANT SELECT ON TABLES TO rimu_reader"});
}

}  // namespace rimu::test
