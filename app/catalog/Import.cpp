// SPDX-License-Identifier: GPL-3.0-or-later
// Importing an Allan result (its session, boards, noise parameters, curves
// and temperatures) and a weight table.
#include <algorithm>
#include <set>

#include "catalog/Catalog.h"
#include "catalog/Sql.h"
#include "common/Time.h"
#include "fusion/WeightFiles.h"
#include "model/Cube.h"

namespace rimu::catalog {

namespace {

void bindTemp(QVariantList& a, const record::TempStats* t) {
  if (!t || t->n == 0) {
    a << qlonglong(0) << nullDouble() << nullDouble() << nullDouble() << nullDouble();
  } else {
    a << qlonglong(t->n) << t->min_degC << t->max_degC << t->mean_degC << t->std_degC;
  }
}

// The id of batch `name`, created when missing.
Result<int64_t> ensureBatch(Sql& s, const std::string& name) {
  auto id = s.scalar(QStringLiteral("SELECT id FROM batches WHERE name = ?"), {qs(name)});
  if (!id || *id != 0) return id;
  auto last = s.scalar(QStringLiteral("SELECT MAX(id) FROM batches"));
  if (!last) return last.error();
  if (auto q = s.run(QStringLiteral("INSERT INTO batches (id, name, created_utc) VALUES (?, ?, ?)"),
                     {qlonglong(*last + 1), qs(name), qs(nowIso8601())});
      !q)
    return q.error();
  return *last + 1;
}

}  // namespace

Result<ImportSummary> Catalog::importAllan(const record::AllanResult& r, const ImportOptions& opt) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  if (opt.batch.empty()) return Error{"catalog import: a batch name is needed (--batch NAME)"};
  // Slots of the boards in the result, in board order.
  std::vector<std::string> boardSlots;
  for (const record::ChannelResult& c : r.channels)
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
  const std::string now = nowIso8601();
  if (!opt.source_sha256.empty()) {
    // Under the write lock: a second bench importing the same recording at
    // the same moment waits and finds the first's session here.
    auto had = s.scalar(QStringLiteral("SELECT s.id FROM sessions s JOIN batches b ON b.id = "
                                       "s.batch_id WHERE s.source_sha256 = ? AND b.name = ?"),
                        {qs(opt.source_sha256), qs(opt.batch)});
    if (!had) return had.error();
    if (*had > 0) {
      ImportSummary same;
      same.session_id = *had;
      same.already = true;
      return same;
    }
  }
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
    a << (opt.source_sha256.empty() ? QVariant(QMetaType::fromType<QString>())
                                    : qs(opt.source_sha256));
    if (auto q = s.run(QStringLiteral("INSERT INTO sessions (id, batch_id, kind, start_utc, "
                                      "duration_s, file, imported_utc, temp_n, temp_min_degc, "
                                      "temp_max_degc, temp_mean_degc, temp_std_degc, "
                                      "source_sha256) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                                      "?)"),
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
      if (face.empty()) face = model::faceName(bi.face);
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
      const record::TempStats* t = opt.scan && idx >= 0 && size_t(idx) < opt.scan->board.size()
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
    for (const record::ChannelResult& c : r.channels) {
      if (c.source != slot || !c.has_params) continue;
      for (allan::Term t : allan::kAllTerms) {
        const record::TermValue& v = c.params[size_t(t)];
        const record::TermReadout& ro = c.readout[size_t(t)];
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
      for (const record::CurvePoint& p : c.points) {
        if (auto e = s.exec(*insPoint, {qlonglong(sum.session_id), qlonglong(boardId), qs(c.sensor),
                                        qs(c.axis), p.tau_s, p.dev, p.lo, p.hi});
            !e)
          return e.error();
        ++sum.points;
      }
    }
    if (opt.scan && idx >= 0 && size_t(idx) < opt.scan->history.size())
      for (const record::TempPoint& p : opt.scan->history[size_t(idx)])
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
                      qs(t.created_utc.empty() ? nowIso8601() : t.created_utc), qs(file),
                      qs(fusion::toJson(t))});
      !q)
    return q.error();
  if (auto c = txn.commit(); !c) return c.error();
  return version;
}

}  // namespace rimu::catalog
