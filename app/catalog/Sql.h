// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The catalog's query wrapper, shared by its files (not a public header):
// Sql runs prepared statements on one connection and turns a failure into
// one Error line naming the catalog; Txn is a transaction that rolls back
// unless committed; and the column conversions every part of the catalog
// uses.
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

QVariant nullDouble();
QVariant qs(const std::string& s);
std::string ss(const QVariant& v);
// A term's letter ("N") as stored; Term::N when unknown.
allan::Term termOf(const QString& s);
// "b3" -> 2; -1 when not a board slot.
int slotIndex(const std::string& slot);

class Sql {
 public:
  Sql(const QString& connection, const QString& where)
      : db_(QSqlDatabase::database(connection, false)), where_(where.toStdString()) {}
  Result<QSqlQuery> run(const QString& sql, const QVariantList& args = {});
  Result<QSqlQuery> prepare(const QString& sql);
  Status exec(QSqlQuery& q, const QVariantList& args);
  // A single integer (0 when NULL or no row).
  Result<int64_t> scalar(const QString& sql, const QVariantList& args = {});
  bool begin() { return db_.transaction(); }
  bool commit() { return db_.commit(); }
  void rollback() { db_.rollback(); }
  std::string lastError() const;
  QSqlDatabase& db() { return db_; }
  const std::string& where() const { return where_; }

 private:
  Error err(const QSqlQuery& q, const QString& sql);
  QSqlDatabase db_;
  std::string where_;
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
