// SPDX-License-Identifier: GPL-3.0-or-later
// Reading the catalog: batches, boards, sessions, a board's history, and a
// session's curves, temperatures and weight table for the reports.
#include <algorithm>
#include <map>
#include <tuple>

#include "catalog/Catalog.h"
#include "catalog/Sql.h"
#include "record/AllanJson.h"
#include "fusion/WeightFiles.h"

namespace rimu::catalog {

namespace {

std::optional<record::TempStats> tempOf(const QSqlQuery& q, int first) {
  if (q.value(first).toLongLong() <= 0) return std::nullopt;
  record::TempStats t;
  t.n = uint64_t(q.value(first).toLongLong());
  t.min_degC = q.value(first + 1).toDouble();
  t.max_degC = q.value(first + 2).toDouble();
  t.mean_degC = q.value(first + 3).toDouble();
  t.std_degC = q.value(first + 4).toDouble();
  return t;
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

namespace {
// Every batch, or the one named, with its counts (each an index lookup:
// boards_by_batch, sessions_by_source, the weight tables' unique key).
Result<std::vector<BatchRow>> batchRows(Sql& s, const std::string* name) {
  const QString sql = QStringLiteral(
      "SELECT b.name, b.created_utc, (SELECT COUNT(*) FROM boards x WHERE x.batch_id = b.id), "
      "(SELECT COUNT(*) FROM sessions x WHERE x.batch_id = b.id), (SELECT COUNT(*) FROM "
      "weight_tables x WHERE x.batch_id = b.id) FROM batches b");
  auto q = name ? s.run(sql + QStringLiteral(" WHERE b.name = ?"), {qs(*name)})
                : s.run(sql + QStringLiteral(" ORDER BY b.name"));
  if (!q) return q.error();
  std::vector<BatchRow> out;
  while (q->next())
    out.push_back({ss(q->value(0)), ss(q->value(1)), q->value(2).toInt(), q->value(3).toInt(),
                   q->value(4).toInt()});
  return out;
}
}  // namespace

Result<std::vector<BatchRow>> Catalog::batches() {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  return batchRows(s, nullptr);
}

Result<std::optional<BatchRow>> Catalog::batchRow(const std::string& name) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto r = batchRows(s, &name);
  if (!r) return r.error();
  if (r->empty()) return std::optional<BatchRow>();
  return std::optional<BatchRow>(r->front());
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

Result<std::vector<record::ChannelResult>> Catalog::sessionChannels(int64_t session_id) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto q = s.run(QStringLiteral("SELECT sb.slot, np.sensor, np.axis, np.term, np.determined, "
                                "np.value_si, np.lo_si, np.hi_si, np.reason, np.readout_si, "
                                "np.readout_tau_s FROM noise_params np JOIN session_boards sb ON "
                                "sb.session_id = np.session_id AND sb.board_id = np.board_id "
                                "WHERE np.session_id = ?"),
                 {qlonglong(session_id)});
  if (!q) return q.error();
  std::map<std::tuple<int, int, std::string>, record::ChannelResult> ch;
  auto get = [&](const std::string& slot, const std::string& sensor,
                 const std::string& axis) -> record::ChannelResult& {
    record::ChannelResult& c = ch[{slotIndex(slot), sensor == "gyr" ? 0 : 1, axis}];
    if (c.name.empty()) {
      c.name = slot + "." + sensor + "." + axis;
      c.source = slot;
      c.sensor = sensor;
      c.axis = axis;
      c.has_params = record::sensorKindOf(sensor, &c.kind);
      c.unit = c.kind == allan::SensorKind::Gyro ? "rad/s" : "m/s^2";
    }
    return c;
  };
  while (q->next()) {
    record::ChannelResult& c = get(ss(q->value(0)), ss(q->value(1)), ss(q->value(2)));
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
  std::vector<record::ChannelResult> out;
  for (auto& [k, c] : ch) out.push_back(std::move(c));
  return out;
}

Result<std::vector<std::vector<record::TempPoint>>> Catalog::sessionTemperatures(int64_t session_id) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto q = s.run(QStringLiteral("SELECT sb.slot, t.t_s, t.degc FROM temperatures t JOIN "
                                "session_boards sb ON sb.session_id = t.session_id AND "
                                "sb.board_id = t.board_id WHERE t.session_id = ? ORDER BY "
                                "sb.slot, t.t_s"),
                 {qlonglong(session_id)});
  if (!q) return q.error();
  std::vector<std::vector<record::TempPoint>> out;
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
