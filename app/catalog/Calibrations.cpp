// SPDX-License-Identifier: GPL-3.0-or-later
// Calibration files kept byte-exact, versioned per cube: import, list, read back.
#include <QCryptographicHash>
#include <QDateTime>
#include <algorithm>

#include "calib/Calibration.h"
#include "catalog/Catalog.h"
#include "catalog/Sql.h"
#include "common/Time.h"
#include "fusion/WeightFiles.h"

namespace rimu::catalog {

namespace {
std::string sha256Hex(const std::string& bytes) {
  return QCryptographicHash::hash(QByteArrayView(bytes.data(), qsizetype(bytes.size())),
                                  QCryptographicHash::Sha256)
      .toHex()
      .toStdString();
}
// What a board's calibration holds, in file order.
std::string kindsOf(const calib::BoardCal& b) {
  std::string k;
  auto add = [&](bool has, const char* name) {
    if (!has) return;
    if (!k.empty()) k += ',';
    k += name;
  };
  add(b.acc.has_value(), "acc");
  add(b.gyr.has_value(), "gyr");
  add(b.alignment_mrad.has_value(), "align");
  add(b.mag_alignment_mrad.has_value(), "mag_align");
  add(b.latency_ms.has_value(), "latency");
  add(b.thermal.has_value(), "thermal");
  return k;
}
}  // namespace

Result<CalibrationRow> Catalog::importCalibration(const std::string& bytes,
                                                  const CalibrationImport& in) {
  const std::string what = "catalog import-calibration: " + (in.file.empty() ? "" : in.file + ": ");
  if (in.cube.empty() || in.cube.size() > 100 ||
      std::any_of(in.cube.begin(), in.cube.end(), [](char c) { return uint8_t(c) < 0x20; }))
    return Error{"catalog import-calibration: cube id '" + in.cube +
                 "': expected 1 to 100 printable characters (--cube ID)"};
  auto cal = calib::parseCalibration(bytes);
  if (!cal) return Error{what + cal.error().message};
  // TEXT keeps characters, not bytes: refuse what would not come back identical.
  const QString text = QString::fromUtf8(bytes.data(), qsizetype(bytes.size()));
  if (text.toUtf8().toStdString() != bytes)
    return Error{what + "the file is not plain UTF-8 text (it would not come back byte-exact)"};
  std::string when = in.calibrated_utc;
  if (when.empty()) {
    when = nowIso8601();
  } else if (!QDateTime::fromString(QString::fromStdString(when), Qt::ISODate).isValid()) {
    return Error{"catalog import-calibration: date '" + when +
                 "': expected ISO 8601 UTC, e.g. 2026-12-14T10:00:00Z"};
  }
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  Txn txn(s);
  if (!txn.started()) return Error{s.where() + ": cannot start a transaction: " + s.lastError()};
  if (in.session_id != 0) {
    auto n = s.scalar(QStringLiteral("SELECT COUNT(*) FROM sessions WHERE id = ?"),
                      {qlonglong(in.session_id)});
    if (!n) return n.error();
    if (*n == 0)
      return Error{"catalog import-calibration: no session " + std::to_string(in.session_id)};
  }
  auto last = s.scalar(QStringLiteral("SELECT MAX(version) FROM calibrations WHERE cube = ?"),
                       {qs(in.cube)});
  if (!last) return last.error();
  auto id = s.scalar(QStringLiteral("SELECT MAX(id) FROM calibrations"));
  if (!id) return id.error();
  CalibrationRow row;
  row.id = *id + 1;
  row.cube = in.cube;
  row.version = int(*last + 1);
  row.session_id = in.session_id;
  row.calibrated_utc = when;
  row.imported_utc = nowIso8601();
  row.reference = cal->reference;
  row.source = cal->source;
  row.file = in.file;
  row.bytes = int64_t(bytes.size());
  row.sha256 = sha256Hex(bytes);
  if (auto q = s.run(QStringLiteral("INSERT INTO calibrations (id, cube, version, session_id, "
                                    "calibrated_utc, imported_utc, reference, source, file, bytes, "
                                    "sha256, body) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"),
                     {qlonglong(row.id), qs(row.cube), row.version,
                      row.session_id ? QVariant(qlonglong(row.session_id))
                                     : QVariant(QMetaType::fromType<qlonglong>()),
                      qs(row.calibrated_utc), qs(row.imported_utc), qs(row.reference),
                      qs(row.source), qs(row.file), qlonglong(row.bytes), qs(row.sha256), text});
      !q)
    return q.error();
  for (const calib::BoardCal& b : cal->boards) {
    row.boards.push_back({b.id, kindsOf(b)});
    if (auto q = s.run(QStringLiteral("INSERT INTO calibration_boards (calibration_id, board, "
                                      "kinds) VALUES (?, ?, ?)"),
                       {qlonglong(row.id), qs(b.id), qs(row.boards.back().kinds)});
        !q)
      return q.error();
  }
  if (auto c = txn.commit(); !c) return c.error();
  return row;
}

Result<std::vector<CalibrationRow>> Catalog::calibrations(const std::string& cube) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  QString sql = QStringLiteral(
      "SELECT id, cube, version, session_id, calibrated_utc, imported_utc, reference, source, "
      "file, bytes, sha256 FROM calibrations");
  QVariantList a;
  if (!cube.empty()) {
    sql += QStringLiteral(" WHERE cube = ?");
    a << qs(cube);
  }
  sql += QStringLiteral(" ORDER BY cube, version");
  auto q = s.run(sql, a);
  if (!q) return q.error();
  std::vector<CalibrationRow> out;
  std::map<int64_t, size_t> index;
  while (q->next()) {
    CalibrationRow r;
    r.id = q->value(0).toLongLong();
    r.cube = ss(q->value(1));
    r.version = q->value(2).toInt();
    r.session_id = q->value(3).isNull() ? 0 : q->value(3).toLongLong();
    r.calibrated_utc = ss(q->value(4));
    r.imported_utc = ss(q->value(5));
    r.reference = ss(q->value(6));
    r.source = ss(q->value(7));
    r.file = ss(q->value(8));
    r.bytes = q->value(9).toLongLong();
    r.sha256 = ss(q->value(10));
    index[r.id] = out.size();
    out.push_back(std::move(r));
  }
  auto b = s.run(QStringLiteral(
      "SELECT calibration_id, board, kinds FROM calibration_boards ORDER BY calibration_id"));
  if (!b) return b.error();
  while (b->next())
    if (auto it = index.find(b->value(0).toLongLong()); it != index.end())
      out[it->second].boards.push_back({ss(b->value(1)), ss(b->value(2))});
  return out;
}

Result<std::string> Catalog::calibrationBytes(int64_t id) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto q = s.run(QStringLiteral("SELECT body, bytes, sha256 FROM calibrations WHERE id = ?"),
                 {qlonglong(id)});
  if (!q) return q.error();
  if (!q->next()) return Error{"catalog: no calibration " + std::to_string(id)};
  std::string body = q->value(0).toString().toUtf8().toStdString();
  if (int64_t(body.size()) != q->value(1).toLongLong() || sha256Hex(body) != ss(q->value(2)))
    return Error{"catalog: calibration " + std::to_string(id) +
                 " is damaged: its text no longer matches the SHA-256 recorded at import"};
  return body;
}

}  // namespace rimu::catalog
