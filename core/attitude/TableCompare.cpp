// SPDX-License-Identifier: GPL-3.0-or-later
#include "attitude/TableCompare.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

namespace rimu::attitude {

namespace {
std::string lower(const std::string& n) {
  std::string s;
  for (char c : n) s += char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
bool finiteQuat(const Eigen::Quaterniond& q) { return q.coeffs().allFinite(); }
}  // namespace

bool isAngleColumn(const std::string& name) {
  const std::string s = lower(name);
  for (const char* k : {"heading", "yaw", "pitch", "roll", "_deg", "[deg]"})
    if (s.find(k) != std::string::npos) return true;
  return false;
}

bool isHeadingColumn(const std::string& name) {
  const std::string s = lower(name);
  return s.find("heading") != std::string::npos || s.find("yaw") != std::string::npos;
}

bool isBookkeepingColumn(const std::string& name) {
  const std::string s = lower(name);
  for (const char* k : {"t_s", "t", "time", "timestamp", "seq", "qw", "qx", "qy", "qz", "movement"})
    if (s == k) return true;
  return false;
}

const std::vector<double>* timeColumn(const ColumnTable& t) {
  for (const char* n : {"t_s", "t", "time", "timestamp"})
    if (const auto* c = t.column(n)) return c;
  return nullptr;
}

Result<std::vector<ChannelPair>> channelPairs(const ColumnTable& a, const ColumnTable& b,
                                              const std::string* list, const std::string& name_a,
                                              const std::string& name_b) {
  std::vector<ChannelPair> pairs;
  if (!list) {
    for (const auto& n : a.names)
      if (!isBookkeepingColumn(n) && b.find(n) >= 0) pairs.push_back({n, n});
    return pairs;
  }
  size_t i = 0;
  while (i <= list->size()) {
    const size_t j = std::min(list->find(',', i), list->size());
    const std::string item = list->substr(i, j - i);
    const auto colon = item.find(':');
    ChannelPair p{item.substr(0, colon), colon == std::string::npos ? item : item.substr(colon + 1)};
    if (p.a.empty() || p.b.empty()) return Error{"\"" + *list + "\": expected a or a:b items"};
    if (a.find(p.a) < 0) return Error{name_a + " has no column \"" + p.a + "\""};
    if (b.find(p.b) < 0) return Error{name_b + " has no column \"" + p.b + "\""};
    pairs.push_back(p);
    i = j + 1;
  }
  return pairs;
}

TimeOffsetSearch searchTimeOffset(const ColumnTable& a, const ColumnTable& b,
                                  const std::vector<ChannelPair>& pairs, double max_lag_s) {
  TimeOffsetSearch r;
  const std::vector<double>* ta = timeColumn(a);
  const std::vector<double>* tb = timeColumn(b);
  if (!ta || !tb) {
    r.offset_s = Error{"no time column"};
    return r;
  }
  auto qa = quaternionsOf(a);
  auto qb = quaternionsOf(b);
  std::vector<double> sa, sb;
  if (qa && qb) {
    sa = rateMagnitude(*ta, *qa);
    sb = rateMagnitude(*tb, *qb);
    r.signal = "angular rate magnitude";
  } else if (const std::vector<double>*ca = pairs.empty() ? nullptr : a.column(pairs[0].a),
             *cb = pairs.empty() ? nullptr : b.column(pairs[0].b);
             ca && cb) {
    sa = *ca;
    sb = *cb;
    if (isAngleColumn(pairs[0].a)) sa = unwrapDeg(sa), sb = unwrapDeg(sb);
    r.signal = pairs[0].a;
  } else {
    r.offset_s = Error{"no channel to correlate"};
    return r;
  }
  r.offset_s = estimateTimeOffset(*ta, sa, *tb, sb, max_lag_s);
  return r;
}

Result<TableComparison> compareTables(const ColumnTable& a, const ColumnTable& b,
                                      const std::vector<ChannelPair>& pairs,
                                      const TableCompareOptions& o) {
  const std::vector<double>* taPtr = timeColumn(a);
  const std::vector<double>* tbPtr = timeColumn(b);
  if (!taPtr || !tbPtr) return Error{"no time column (expected t_s, t or time)"};
  for (const auto& p : pairs)
    if (!a.column(p.a) || !b.column(p.b)) return Error{"column pair " + p.label() + ": no such column"};
  const std::vector<double>& ta = *taPtr;
  std::vector<double> tb = *tbPtr;
  for (double& t : tb) t += o.b_time_offset_s;
  TableComparison r;

  // Rows of A used: in time, after skip_s, mask true.
  int maskFrom = -1;
  std::string maskName;
  if (o.mask) {
    maskName = *o.mask;
    if (b.find(maskName) >= 0)
      maskFrom = 1;
    else if (a.find(maskName) >= 0)
      maskFrom = 0;
    else
      return Error{"mask column \"" + maskName + "\": neither table has it"};
  } else {
    maskName = "movement";
    maskFrom = b.find(maskName) >= 0 ? 1 : a.find(maskName) >= 0 ? 0 : -1;
  }
  const std::vector<double>* mask = nullptr;
  std::vector<double> maskA;
  if (maskFrom == 0) mask = a.column(maskName);
  if (maskFrom == 1) {
    // B's mask at A's times: nearest-below (no interpolation of a flag).
    const auto& mb = *b.column(maskName);
    maskA.assign(ta.size(), 0);
    size_t k = 0;
    for (size_t i = 0; i < ta.size(); ++i) {
      while (k + 1 < tb.size() && tb[k + 1] <= ta[i]) ++k;
      if (!tb.empty() && ta[i] >= tb.front() && ta[i] <= tb.back()) maskA[i] = mb[k];
    }
    mask = &maskA;
  }
  if (maskFrom >= 0) {
    r.mask_name = maskName;
    r.mask_from = maskFrom ? 'B' : 'A';
  }
  const double t0 = ta.empty() ? 0 : ta.front();
  std::vector<char> use(ta.size(), 1);
  for (size_t i = 0; i < ta.size(); ++i) {
    if (!std::isfinite(ta[i]) || ta[i] < t0 + o.skip_s) use[i] = 0;
    if (mask && !((*mask)[i] != 0 && std::isfinite((*mask)[i]))) use[i] = 0;
  }

  // Quaternions: BROAD errors, the mounting and the heading offset.
  auto qa = quaternionsOf(a);
  auto qb = quaternionsOf(b);
  r.quaternions = qa.ok() && qb.ok();
  if (r.quaternions) {
    auto qbi = interpolateQuat(tb, *qb, ta);
    auto both = [&](size_t i) { return use[i] && finiteQuat((*qa)[i]) && finiteQuat(qbi[i]); };
    Eigen::Quaterniond qm = o.mounting, qh = Eigen::Quaterniond::Identity();
    {
      std::vector<Eigen::Quaterniond> ua, ub;
      for (size_t i = 0; i < ta.size(); ++i)
        if (both(i)) ua.push_back((*qa)[i]), ub.push_back(qbi[i]);
      // The mounting (body side) and the heading offset of the two earth
      // frames, jointly (Alignment.h).
      r.mounting = estimateMountingAndHeading(ua, ub);
      if (r.mounting && o.remove_mounting) qm = r.mounting->q_m, qh = r.mounting->q_h;
    }
    for (auto& q : qbi)
      if (finiteQuat(q)) q = qh * q * qm;
    std::vector<double> hs;
    for (size_t i = 0; i < ta.size(); ++i)
      if (both(i)) hs.push_back(errorAngles((*qa)[i], qbi[i]).heading_signed_deg);
    r.heading_offset_deg = circularMeanDeg(hs);
    const bool removeH = o.remove_heading_offset && std::isfinite(r.heading_offset_deg);
    const Eigen::Quaterniond undo(Eigen::AngleAxisd(
        removeH ? -r.heading_offset_deg * std::numbers::pi / 180 : 0, Eigen::Vector3d::UnitZ()));
    std::vector<double> tot, hd, inc;
    for (size_t i = 0; i < ta.size(); ++i) {
      if (!both(i)) continue;
      const auto e = errorAngles(undo * (*qa)[i], qbi[i]);
      tot.push_back(e.total_deg);
      hd.push_back(e.heading_deg);
      inc.push_back(e.inclination_deg);
    }
    r.total = diffStats(tot);
    r.heading = diffStats(hd);
    r.inclination = diffStats(inc);
  }

  // Channels.
  std::vector<double> tu;
  for (size_t i = 0; i < ta.size(); ++i)
    if (use[i]) tu.push_back(ta[i]);
  if (!tu.empty()) r.t_first_s = tu.front();
  for (const auto& p : pairs) {
    ChannelComparison c;
    c.pair = p;
    c.angle = isAngleColumn(p.a) || isAngleColumn(p.b);
    const std::vector<double>*ca = a.column(p.a), *cb = b.column(p.b);
    if (!ca || !cb) continue;  // checked above
    std::vector<double> va = *ca, vb = *cb;
    if (c.angle) va = unwrapDeg(va), vb = unwrapDeg(vb);
    const std::vector<double> bi = interpolate(tb, vb, ta);
    std::vector<double> d, au, bu;
    for (size_t i = 0; i < ta.size(); ++i) {
      if (!use[i]) continue;
      double x = va[i] - bi[i];
      if (c.angle) x = wrap180(x);
      d.push_back(x);
      au.push_back(va[i]);
      bu.push_back(bi[i]);
    }
    if (isHeadingColumn(p.a) && o.remove_heading_offset) {
      const double off = circularMeanDeg(d);
      c.removed_heading_offset_deg = off;
      for (double& x : d) x = wrap180(x - off);
    }
    c.diff = diffStats(d);
    c.trend_a = linearTrend(tu, au);
    c.trend_b = linearTrend(tu, bu);
    if (o.window_s > 0) c.windows = windowStats(tu, au, bu, d, o.window_s);
    r.channels.push_back(std::move(c));
  }
  return r;
}

}  // namespace rimu::attitude
