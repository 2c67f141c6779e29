// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The catalog's query wrapper, shared by its files (not a public header):
// Sql runs prepared statements on one connection and turns a failure into
// one Error line naming the catalog; Txn is a write transaction that rolls
// back unless committed; and the column conversions every part of the
// catalog uses.
//
// The two dialects differ only here and in Catalog::open (docs/catalog.md
// "Dialects"): a write transaction is SQLite's BEGIN IMMEDIATE (the file's
// write lock at once, so two writers wait for each other instead of one
// failing on the lock upgrade) and, on PostgreSQL, BEGIN plus the catalog's
// transaction-scoped advisory lock (pg_advisory_xact_lock), so two benches'
// writers run one after the other and MAX(id) + 1 ids, duplicate checks and
// migrations never race. Statements are always prepared with bound values.
#include <QLoggingCategory>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QString>
#include <QVariant>
#include <cstdint>
#include <string>

#include "allan/NoiseParams.h"
#include "common/Result.h"

namespace rimu::catalog {

// The catalog's logging category, "rimu.catalog" (opening, migrations).
Q_DECLARE_LOGGING_CATEGORY(lcCatalog)

// A driver's message on one line (PostgreSQL's span several).
std::string flatMessage(const std::string& m);
QVariant nullDouble();
QVariant qs(const std::string& s);
std::string ss(const QVariant& v);
// A term's letter ("N") as stored; Term::N when unknown.
allan::Term termOf(const QString& s);
// "b3" -> 2; -1 when not a board slot.
int slotIndex(const std::string& slot);

enum class Dialect { SQLite, PostgreSQL };
// The advisory lock key of the catalog's writers ("RIMU" in ASCII).
inline constexpr qint64 kWriteLockKey = 0x52494d55;

class Sql {
 public:
  Sql(const QString& connection, const QString& where);
  Dialect dialect() const { return dialect_; }
  Result<QSqlQuery> run(const QString& sql, const QVariantList& args = {});
  // A constant statement of the schema (CREATE, ALTER): not prepared, as
  // PostgreSQL prepares no DDL. Never with values from outside.
  Status ddl(const char* sql);
  Result<QSqlQuery> prepare(const QString& sql);
  Status exec(QSqlQuery& q, const QVariantList& args);
  // A single integer (0 when NULL or no row).
  Result<int64_t> scalar(const QString& sql, const QVariantList& args = {});
  // A write transaction (see the top of this file); false on failure (lastError()).
  bool begin();
  bool commit();
  void rollback();
  std::string lastError() const;
  QSqlDatabase& db() { return db_; }
  const std::string& where() const { return where_; }

 private:
  Error err(const QSqlQuery& q, const QString& sql);
  bool plain(const QString& sql);  // a statement without results; false on failure
  QSqlDatabase db_;
  std::string where_;
  Dialect dialect_ = Dialect::SQLite;
  std::string error_;  // of the last begin/commit/rollback
  // In a write transaction. On PostgreSQL a failed statement aborts it: it is
  // rolled back at once, so that the statements still open free cleanly.
  bool inTxn_ = false;
};

// A transaction that rolls back unless committed.
class Txn {
 public:
  explicit Txn(Sql& s) : s_(s), ok_(s.begin()) {}
  ~Txn();
  bool started() const { return ok_; }
  Status commit();

 private:
  Sql& s_;
  bool ok_, done_ = false;
};

}  // namespace rimu::catalog
