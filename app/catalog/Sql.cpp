// SPDX-License-Identifier: GPL-3.0-or-later
#include "catalog/Sql.h"

#include <QSqlError>

namespace rimu::catalog {

// PostgreSQL's messages come on several lines ("ERROR: ... LINE 1: ... ^");
// runs of white space become one space.
std::string flatMessage(const std::string& m) {
  std::string out;
  bool space = false;
  for (char c : m) {
    if (c == '\n' || c == '\r' || c == '\t' || c == ' ') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += c;
  }
  return out;
}

QVariant nullDouble() { return QVariant(QMetaType::fromType<double>()); }
QVariant qs(const std::string& s) { return QString::fromStdString(s); }
std::string ss(const QVariant& v) { return v.toString().toStdString(); }

Sql::Sql(const QString& connection, const QString& where)
    : db_(QSqlDatabase::database(connection, false)), where_(where.toStdString()) {
  if (db_.driverName() == QLatin1String("QPSQL")) dialect_ = Dialect::PostgreSQL;
}

bool Sql::plain(const QString& sql) {
  QSqlQuery q(db_);
  if (q.exec(sql)) return true;
  error_ = q.lastError().text().toStdString();
  return false;
}

bool Sql::begin() {
  error_.clear();
  if (dialect_ == Dialect::SQLite) return inTxn_ = plain(QStringLiteral("BEGIN IMMEDIATE"));
  if (!db_.transaction()) {
    error_ = db_.lastError().text().toStdString();
    return false;
  }
  if (!plain(QStringLiteral("SELECT pg_advisory_xact_lock(%1)").arg(kWriteLockKey))) {
    db_.rollback();
    return false;
  }
  return inTxn_ = true;
}

bool Sql::commit() {
  error_.clear();
  if (!inTxn_) {
    error_ = "the transaction was rolled back after an error";
    return false;
  }
  inTxn_ = false;
  if (dialect_ == Dialect::SQLite) return plain(QStringLiteral("COMMIT"));
  if (db_.commit()) return true;
  error_ = db_.lastError().text().toStdString();
  return false;
}

void Sql::rollback() {
  if (!inTxn_) return;
  inTxn_ = false;
  if (dialect_ == Dialect::SQLite)
    plain(QStringLiteral("ROLLBACK"));
  else
    db_.rollback();
}

Result<QSqlQuery> Sql::run(const QString& sql, const QVariantList& args) {
  QSqlQuery q(db_);
  q.setForwardOnly(true);
  if (!q.prepare(sql)) return err(q, sql);
  for (const QVariant& a : args) q.addBindValue(a);
  if (!q.exec()) return err(q, sql);
  return q;
}

Status Sql::ddl(const char* sql) {
  QSqlQuery q(db_);
  if (!q.exec(QString::fromLatin1(sql))) return err(q, QString::fromLatin1(sql));
  return okStatus();
}

Result<QSqlQuery> Sql::prepare(const QString& sql) {
  QSqlQuery q(db_);
  if (!q.prepare(sql)) return err(q, sql);
  return q;
}

Status Sql::exec(QSqlQuery& q, const QVariantList& args) {
  for (int i = 0; i < args.size(); ++i) q.bindValue(i, args[i]);
  if (!q.exec()) return err(q, q.lastQuery());
  return okStatus();
}

Result<int64_t> Sql::scalar(const QString& sql, const QVariantList& args) {
  auto q = run(sql, args);
  if (!q) return q.error();
  if (!q->next() || q->value(0).isNull()) return int64_t(0);
  return int64_t(q->value(0).toLongLong());
}

std::string Sql::lastError() const {
  return flatMessage(!error_.empty() ? error_ : db_.lastError().text().toStdString());
}

Error Sql::err(const QSqlQuery& q, const QString& sql) {
  std::string what = q.lastError().text().toStdString();
  if (what.empty()) what = db_.lastError().text().toStdString();
  if (dialect_ == Dialect::PostgreSQL) rollback();  // the server aborted it already
  return Error{flatMessage(where_ + ": " + what + " (in: " + sql.left(60).toStdString() + "...)")};
}

Txn::~Txn() {
  if (ok_ && !done_) s_.rollback();
}

Status Txn::commit() {
  done_ = true;
  if (!s_.commit()) {
    s_.rollback();
    return Error{s_.where() + ": commit failed: " + s_.lastError()};
  }
  return okStatus();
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

}  // namespace rimu::catalog
