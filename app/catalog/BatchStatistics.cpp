// SPDX-License-Identifier: GPL-3.0-or-later
// A batch's spread and outliers, and two batches compared (median and
// robust sigma of each board's newest session).
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "catalog/Catalog.h"
#include "catalog/Sql.h"
#include "common/Statistics.h"

namespace rimu::catalog {

int BatchView::outliers() const {
  int n = 0;
  for (const auto& t : terms)
    for (const auto& v : t.values) n += v.outlier ? 1 : 0;
  return n;
}

namespace {
// Determined values of each board's newest session: (serial, sensor, axis, term, value).
struct Val {
  std::string serial, sensor, axis;
  allan::Term term;
  double v;
};
Result<std::vector<Val>> newestValues(Sql& s, const std::string& batch) {
  auto q = s.run(
      QStringLiteral("SELECT bo.serial, np.sensor, np.axis, np.term, np.value_si FROM noise_params "
                     "np JOIN boards bo ON bo.id = np.board_id JOIN batches ba ON ba.id = "
                     "bo.batch_id WHERE ba.name = ? AND np.determined = 1 AND np.session_id = "
                     "(SELECT MAX(sb.session_id) FROM session_boards sb WHERE sb.board_id = "
                     "bo.id) ORDER BY bo.serial"),
      {qs(batch)});
  if (!q) return q.error();
  std::vector<Val> out;
  while (q->next())
    out.push_back({ss(q->value(0)), ss(q->value(1)), ss(q->value(2)),
                   termOf(q->value(3).toString()), q->value(4).toDouble()});
  return out;
}
}  // namespace

Result<BatchView> Catalog::batch(const std::string& name, double k_sigma) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  auto row = batchRow(name);
  if (!row) return row.error();
  if (!*row) return Error{"catalog: no batch named '" + name + "'"};
  BatchView v;
  v.k_sigma = k_sigma;
  v.batch = **row;
  auto bs = boards(name);
  if (!bs) return bs.error();
  v.boards = *bs;
  auto vals = newestValues(s, name);
  if (!vals) return vals.error();
  std::map<std::tuple<int, std::string, int>, TermSpread> groups;  // (gyr first, axis, term)
  for (const Val& x : *vals) {
    auto key = std::make_tuple(x.sensor == "gyr" ? 0 : 1, x.axis, int(x.term));
    TermSpread& t = groups[key];
    t.sensor = x.sensor;
    t.axis = x.axis;
    t.term = x.term;
    t.values.push_back({x.serial, x.v, 0, false});
  }
  for (auto& [key, t] : groups) {
    std::vector<double> xs;
    for (const auto& x : t.values) xs.push_back(x.value_si);
    std::tie(t.median_si, t.sigma_si) = medianAndRobustSigma(xs);
    for (auto& x : t.values) {
      if (t.sigma_si > 0) x.z = (x.value_si - t.median_si) / t.sigma_si;
      x.outlier = t.values.size() >= 3 && t.sigma_si > 0 && std::fabs(x.z) > k_sigma;
    }
    v.terms.push_back(std::move(t));
  }
  return v;
}

Result<std::vector<TermComparison>> Catalog::compare(const std::string& a, const std::string& b) {
  Sql s(connection_, QStringLiteral("catalog ") + location_);
  for (const std::string& n : {a, b}) {
    auto row = batchRow(n);
    if (!row) return row.error();
    if (!*row) return Error{"catalog: no batch named '" + n + "'"};
  }
  auto va = newestValues(s, a);
  if (!va) return va.error();
  auto vb = newestValues(s, b);
  if (!vb) return vb.error();
  std::map<std::pair<int, int>, std::pair<std::vector<double>, std::vector<double>>> g;
  for (const Val& x : *va) g[{x.sensor == "gyr" ? 0 : 1, int(x.term)}].first.push_back(x.v);
  for (const Val& x : *vb) g[{x.sensor == "gyr" ? 0 : 1, int(x.term)}].second.push_back(x.v);
  std::vector<TermComparison> out;
  for (auto& [key, vals] : g) {
    TermComparison c;
    c.sensor = key.first == 0 ? "gyr" : "acc";
    c.term = allan::Term(key.second);
    c.n_a = int(vals.first.size());
    c.n_b = int(vals.second.size());
    std::tie(c.median_a, c.sigma_a) = medianAndRobustSigma(vals.first);
    std::tie(c.median_b, c.sigma_b) = medianAndRobustSigma(vals.second);
    c.ratio = c.median_a != 0 ? c.median_b / c.median_a : 0;
    if (c.n_a > 0 && c.n_b > 0) {
      // Standard error of a median: sqrt(pi/2) sigma / sqrt(n) = 1.2533 sigma / sqrt(n).
      const double se =
          1.2533 * std::sqrt(c.sigma_a * c.sigma_a / c.n_a + c.sigma_b * c.sigma_b / c.n_b);
      c.differs = std::fabs(c.median_b - c.median_a) > 2 * se && se > 0;
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace rimu::catalog
