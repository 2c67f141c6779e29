// SPDX-License-Identifier: GPL-3.0-or-later
#include "catalog/Sql.h"

#include <QSqlError>

namespace rimu::catalog {

QVariant nullDouble() { return QVariant(QMetaType::fromType<double>()); }
QVariant qs(const std::string& s) { return QString::fromStdString(s); }
std::string ss(const QVariant& v) { return v.toString().toStdString(); }

Result<QSqlQuery> Sql::run(const QString& sql, const QVariantList& args) {
  QSqlQuery q(db_);
  q.setForwardOnly(true);
  if (!q.prepare(sql)) return err(q, sql);
  for (const QVariant& a : args) q.addBindValue(a);
  if (!q.exec()) return err(q, sql);
  return q;
}

Result<QSqlQuery> Sql::prepare(const QString& sql) {
  QSqlQuery q(db_);
  if (!q.prepare(sql)) return err(q, sql);
  return q;
}

Status Sql::exec(QSqlQuery& q, const QVariantList& args) {
  for (int i = 0; i < args.size(); ++i) q.bindValue(i, args[i]);
  if (!q.exec()) return Error{where_ + ": " + q.lastError().text().toStdString()};
  return okStatus();
}

Result<int64_t> Sql::scalar(const QString& sql, const QVariantList& args) {
  auto q = run(sql, args);
  if (!q) return q.error();
  if (!q->next() || q->value(0).isNull()) return int64_t(0);
  return int64_t(q->value(0).toLongLong());
}

std::string Sql::lastError() const { return db_.lastError().text().toStdString(); }

Error Sql::err(const QSqlQuery& q, const QString& sql) {
  std::string what = q.lastError().text().toStdString();
  if (what.empty()) what = db_.lastError().text().toStdString();
  return Error{where_ + ": " + what + " (in: " + sql.left(60).toStdString() + "...)"};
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
