// SPDX-License-Identifier: GPL-3.0-or-later
// Weight tables from Allan noise parameters: reading `rimu allan --json`,
// mapping board sensor axes to body axes, the three methods and the predicted
// fused noise (docs/fusion.md "Weights").
#include "fusion/WeightTable.h"

#include "common/JsonDescribe.h"

#include "fusion/EqualWeights.h"
#include "fusion/WeightFiles.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "allan/NoiseParams.h"

namespace rimu::fusion {
namespace {

using nlohmann::json;

constexpr const char* kAxisNames[3] = {"x", "y", "z"};
// Terms a weight table keeps (Q and R do not enter any method).
constexpr const char* kTermNames[3] = {"N", "B", "K"};

std::optional<double>& termOf(AxisNoise& a, int t) { return t == 0 ? a.N : t == 1 ? a.B : a.K; }
const std::optional<double>& termOf(const AxisNoise& a, int t) {
  return t == 0 ? a.N : t == 1 ? a.B : a.K;
}
std::string& whyOf(AxisNoise& a, int t) { return t == 0 ? a.N_why : t == 1 ? a.B_why : a.K_why; }
const std::string& whyOf(const AxisNoise& a, int t) {
  return t == 0 ? a.N_why : t == 1 ? a.B_why : a.K_why;
}
allan::Term allanTerm(int t) {
  return t == 0 ? allan::Term::N : t == 1 ? allan::Term::B : allan::Term::K;
}

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// "b12" -> 12; 0 if not a board id.
int boardNumber(const std::string& s) {
  if (s.size() < 2 || s.size() > 3 || s[0] != 'b') return 0;
  int n = 0;
  for (size_t i = 1; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return 0;
    n = n * 10 + (s[i] - '0');
  }
  return (n >= 1 && n <= kMaxBoards && s[1] != '0') ? n : 0;
}

int sensorIndex(const std::string& s) {
  for (int i = 0; i < kSensors; ++i)
    if (s == sensorName(static_cast<Sensor>(i))) return i;
  return -1;
}

std::string termReason(const json& ch, const char* term) {
  if (ch.contains("not_determined") && ch["not_determined"].is_object() &&
      ch["not_determined"].contains(term) && ch["not_determined"][term].is_string())
    return ch["not_determined"][term].get<std::string>();
  return "not determined by the Allan fit";
}

}  // namespace

const char* sensorName(Sensor s) {
  switch (s) {
    case Sensor::Gyr:
      return "gyr";
    case Sensor::Acc:
      return "acc";
    default:
      return "mag";
  }
}

const char* methodName(Method m) {
  switch (m) {
    case Method::Paper:
      return "paper";
    case Method::InverseVariance:
      return "inverse-variance";
    default:
      return "equal";
  }
}

Result<Method> parseMethod(const std::string& name) {
  for (Method m : {Method::Paper, Method::InverseVariance, Method::Equal})
    if (name == methodName(m)) return m;
  return Error{"method: expected paper, inverse-variance or equal, got \"" + name + "\""};
}

Result<NoiseSet> parseAllanJson(const std::string& text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    return Error{source + ": not JSON, expected rimu allan --json output (docs/allan-json.md): " +
                 jsonParseWhy(e)};
  }
  if (!doc.is_object() || !doc.contains("channels") || !doc["channels"].is_array())
    return Error{source +
                 ": expected rimu allan --json output, an object with a \"channels\" "
                 "array (docs/allan-json.md)"};
  NoiseSet set;
  set.source = source;
  if (doc.contains("input") && doc["input"].is_string()) {
    set.source += " (input " + doc["input"].get<std::string>();
    if (doc.contains("skip_s") && doc["skip_s"].is_number())
      set.source += ", skip " + fmt(doc["skip_s"].get<double>()) + " s";
    set.source += ")";
  }
  // board number -> parameters; seen[sensor][board][axis]
  std::map<int, BoardSensorNoise> boards;
  std::map<int, std::array<std::array<bool, 3>, kSensors>> seen;
  const json& chans = doc["channels"];
  for (size_t i = 0; i < chans.size(); ++i) {
    const std::string p = source + ": channels[" + std::to_string(i) + "]";
    const json& ch = chans[i];
    if (!ch.is_object() || !ch.contains("name") || !ch["name"].is_string())
      return Error{p + ".name: expected a string"};
    const std::string name = ch["name"].get<std::string>();
    const size_t d1 = name.find('.'), d2 = name.find('.', d1 == std::string::npos ? d1 : d1 + 1);
    if (d1 == std::string::npos || d2 == std::string::npos) continue;
    const int b = boardNumber(name.substr(0, d1));
    const int s = sensorIndex(name.substr(d1 + 1, d2 - d1 - 1));
    const std::string ax = name.substr(d2 + 1);
    const int a = ax == "x" ? 0 : ax == "y" ? 1 : ax == "z" ? 2 : -1;
    if (b == 0 || s < 0 || a < 0) continue;  // stim.*, fused.*, b1.temp ...
    auto& sn = seen[b];
    if (sn[static_cast<size_t>(s)][static_cast<size_t>(a)])
      return Error{p + ": duplicate channel " + name};
    sn[static_cast<size_t>(s)][static_cast<size_t>(a)] = true;
    BoardSensorNoise& bn = boards[b];
    bn.id = name.substr(0, d1);
    if (set.rate_hz == 0 && ch.contains("rate_hz") && ch["rate_hz"].is_number()) {
      const double r = ch["rate_hz"].get<double>();
      if (std::isfinite(r) && r > 0) set.rate_hz = r;
    }
    if (!ch.contains("params") || !ch["params"].is_object())
      return Error{p + " (" + name + ").params: expected an object (docs/allan-json.md)"};
    const json& params = ch["params"];
    AxisNoise& out = bn.axes[static_cast<size_t>(s)][static_cast<size_t>(a)];
    for (int t = 0; t < 3; ++t) {
      const char* term = kTermNames[t];
      const std::string pt = p + " (" + name + ").params." + term;
      if (!params.contains(term) || params[term].is_null()) {
        whyOf(out, t) = termReason(ch, term);
        continue;
      }
      const json& v = params[term];
      if (!v.is_object()) return Error{pt + ": expected an object or null"};
      double si = 0;
      if (v.contains("value_si")) {
        if (!v["value_si"].is_number()) return Error{pt + ".value_si: expected a number"};
        si = v["value_si"].get<double>();
      } else {
        if (!v.contains("value") || !v["value"].is_number())
          return Error{pt + ".value: expected a number"};
        if (s == static_cast<int>(Sensor::Mag))
          return Error{pt + ": magnetometer parameters need value_si"};
        const auto kind = s == 0 ? allan::SensorKind::Gyro : allan::SensorKind::Accel;
        const allan::TermUnit& u = allan::termUnit(kind, allanTerm(t));
        const std::string unit = v.contains("unit") && v["unit"].is_string()
                                     ? v["unit"].get<std::string>()
                                     : std::string(u.display);
        if (unit == u.display)
          si = v["value"].get<double>() / u.display_per_si;
        else if (unit == u.si)
          si = v["value"].get<double>();
        else
          return Error{pt + ".unit: expected \"" + u.display + "\" or \"" + u.si + "\", got \"" +
                       unit + "\""};
      }
      if (!std::isfinite(si) || !(si > 0))
        return Error{pt + ": expected a finite positive value, got " + fmt(si)};
      termOf(out, t) = si;
    }
  }
  if (boards.empty())
    return Error{source + ": no board channels (b<N>.gyr.x ...) in the Allan result"};
  for (int s = 0; s < kSensors; ++s) {
    int have = 0;
    for (const auto& [b, sn] : seen)
      for (int a = 0; a < 3; ++a) have += sn[static_cast<size_t>(s)][static_cast<size_t>(a)];
    if (have == 0) continue;
    for (const auto& [b, sn] : seen)
      for (int a = 0; a < 3; ++a)
        if (!sn[static_cast<size_t>(s)][static_cast<size_t>(a)])
          return Error{source + ": channel b" + std::to_string(b) + "." +
                       sensorName(static_cast<Sensor>(s)) + "." + kAxisNames[a] +
                       " missing (the result has " + std::to_string(have) + " of " +
                       std::to_string(3 * seen.size()) + " " + sensorName(static_cast<Sensor>(s)) +
                       " channels)"};
    set.present[static_cast<size_t>(s)] = true;
  }
  for (auto& [b, bn] : boards) set.boards.push_back(std::move(bn));
  return set;
}

AxisNoise bodyAxisNoise(const std::array<AxisNoise, 3>& sensor_axes, const Eigen::Matrix3d& R,
                        int body_axis) {
  if (auto p = signedPermutationAxis(R, body_axis))
    return sensor_axes[static_cast<size_t>(p->first)];
  AxisNoise out;
  for (int t = 0; t < 3; ++t) {
    double var = 0;
    bool ok = true;
    for (int j = 0; j < 3 && ok; ++j) {
      const double c2 = R(body_axis, j) * R(body_axis, j);
      if (!(c2 > 1e-12)) continue;
      const auto& x = termOf(sensor_axes[static_cast<size_t>(j)], t);
      if (!x) {
        ok = false;
        whyOf(out, t) = std::string("sensor ") + kAxisNames[j] + ": " +
                        whyOf(sensor_axes[static_cast<size_t>(j)], t);
      } else {
        var += c2 * *x * *x;
      }
    }
    if (ok) termOf(out, t) = std::sqrt(var);
  }
  return out;
}

Result<std::vector<double>> axisWeights(Method method, const std::vector<AxisNoise>& noise,
                                        const std::vector<std::string>& ids,
                                        const std::string& what) {
  const size_t n = noise.size();
  if (n == 0) return Error{std::string(methodName(method)) + " weights: no boards"};
  std::vector<double> w(n, 1.0);
  for (size_t i = 0; i < n && method != Method::Equal; ++i) {
    const std::string id = i < ids.size() ? ids[i] : "b" + std::to_string(i + 1);
    const bool paper = method == Method::Paper;
    for (int t : paper ? std::vector<int>{1, 0} : std::vector<int>{0}) {
      const auto& x = termOf(noise[i], t);
      const std::string need = std::string(methodName(method)) + " weights need " +
                               (paper ? "B and N" : "N") + " of every board: " + id + " " + what +
                               ": " + kTermNames[t];
      if (!x) return Error{need + " not determined (" + whyOf(noise[i], t) + ")"};
      if (!std::isfinite(*x) || !(*x > 0))
        return Error{need + " = " + fmt(*x) + " is not a finite positive value"};
    }
    // paper: the paper's Equation (4), w ~ (BI RW)^-1; inverse variance
    // (hardware.md 4.1): w ~ N^-2.
    w[i] = paper ? 1.0 / (*noise[i].B * *noise[i].N) : 1.0 / (*noise[i].N * *noise[i].N);
  }
  double sum = 0;
  for (double v : w) sum += v;
  if (!std::isfinite(sum) || !(sum > 0))
    return Error{std::string(methodName(method)) + " weights: " + what +
                 ": the weights do not normalise (sum " + fmt(sum) + ")"};
  for (double& v : w) v /= sum;
  return w;
}

bool WeightTable::isExcluded(size_t board) const {
  return board < board_ids.size() &&
         std::find(excluded.begin(), excluded.end(), board_ids[board]) != excluded.end();
}

Result<std::vector<std::string>> parseBoardList(const std::vector<std::string>& items) {
  std::vector<std::string> out;
  for (const std::string& item : items) {
    size_t start = 0;
    for (;;) {
      const size_t end = item.find(',', start);
      std::string id = item.substr(start, end == std::string::npos ? std::string::npos
                                                                    : end - start);
      while (!id.empty() && id.front() == ' ') id.erase(id.begin());
      while (!id.empty() && id.back() == ' ') id.pop_back();
      if (id.empty())
        return Error{"board list \"" + item + "\": an empty board id (expected e.g. b5 or b2,b5)"};
      if (std::find(out.begin(), out.end(), id) == out.end()) out.push_back(id);
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  return out;
}

namespace {

std::string idList(const std::vector<std::string>& ids) {
  std::string s;
  for (const auto& id : ids) s += (s.empty() ? "" : ", ") + id;
  return s;
}

// Every id of `ids` is a board of `boards`, and not all of them are named.
Status checkExcluded(const std::vector<std::string>& boards, const std::vector<std::string>& ids) {
  for (const auto& id : ids)
    if (std::find(boards.begin(), boards.end(), id) == boards.end())
      return Error{"exclude " + id + ": no such board (boards: " + idList(boards) + ")"};
  size_t left = 0;
  for (const auto& b : boards) left += std::find(ids.begin(), ids.end(), b) == ids.end() ? 1 : 0;
  if (left == 0)
    return Error{"exclude " + idList(ids) + ": that is every board; at least one must remain"};
  return okStatus();
}

}  // namespace

Result<WeightTable> excludeBoards(WeightTable t, const std::vector<std::string>& ids) {
  std::vector<std::string> all = t.excluded;
  for (const auto& id : ids)
    if (std::find(all.begin(), all.end(), id) == all.end()) all.push_back(id);
  if (auto st = checkExcluded(t.board_ids, all); !st) return st.error();
  // Kept in table board order.
  t.excluded.clear();
  for (const auto& b : t.board_ids)
    if (std::find(all.begin(), all.end(), b) != all.end()) t.excluded.push_back(b);
  for (int s = 0; s < kSensors; ++s) {
    auto& w = t.weights[static_cast<size_t>(s)];
    for (size_t k = 0; k < 3; ++k) {
      double sum = 0;
      for (size_t i = 0; i < w.size(); ++i) {
        if (t.isExcluded(i)) w[i][k] = 0;
        sum += w[i][k];
      }
      if (!(sum > 0) || !std::isfinite(sum))
        return Error{std::string("exclude: the ") + sensorName(static_cast<Sensor>(s)) +
                     " weights of body " + kAxisNames[k] + " left sum to " + fmt(sum)};
      for (auto& row : w) row[k] /= sum;
    }
  }
  return t;
}

Result<WeightTable> computeWeights(const NoiseSet& noise, const Mounting& m, Method method,
                                   const std::string& batch,
                                   const std::vector<std::string>& excluded) {
  const size_t n = noise.boards.size();
  if (n == 0 || n > static_cast<size_t>(kMaxBoards))
    return Error{"weights: expected 1.." + std::to_string(kMaxBoards) + " boards, got " +
                 std::to_string(n)};
  for (const BoardSensorNoise& b : noise.boards)
    if (m.indexOf(b.id) < 0)
      return Error{"mounting: no board " + b.id + " (" + noise.source +
                   " has channels for it; the mounting has " + std::to_string(m.boards.size()) +
                   " boards)"};
  for (const BoardMounting& b : m.boards) {
    bool found = false;
    for (const BoardSensorNoise& nb : noise.boards) found = found || nb.id == b.id;
    if (!found)
      return Error{"mounting: board " + b.id + " has no channels in " + noise.source +
                   " (board counts: mounting " + std::to_string(m.boards.size()) + ", noise " +
                   std::to_string(n) + ")"};
  }
  WeightTable t;
  t.method = method;
  t.batch = batch;
  t.source = noise.source;
  t.rate_hz = noise.rate_hz;
  for (const BoardSensorNoise& b : noise.boards) {
    t.board_ids.push_back(b.id);
    t.serials.push_back(m.boards[static_cast<size_t>(m.indexOf(b.id))].serial);
  }
  if (auto st = checkExcluded(t.board_ids, excluded); !st) return st.error();
  for (const auto& b : t.board_ids)
    if (std::find(excluded.begin(), excluded.end(), b) != excluded.end()) t.excluded.push_back(b);
  // The method runs over the boards that stay.
  std::vector<size_t> kept;
  std::vector<std::string> keptIds;
  for (size_t i = 0; i < n; ++i)
    if (!t.isExcluded(i)) {
      kept.push_back(i);
      keptIds.push_back(t.board_ids[i]);
    }
  const double nKept = static_cast<double>(kept.size());
  for (int s = 0; s < kSensors; ++s) {
    const auto su = static_cast<size_t>(s);
    const Sensor sensor = static_cast<Sensor>(s);
    t.weights[su].assign(n, {});
    t.noise[su].assign(n, {});
    for (size_t i = 0; i < n; ++i) {
      const BoardMounting& bm = m.boards[static_cast<size_t>(m.indexOf(t.board_ids[i]))];
      const Eigen::Matrix3d& R = sensor == Sensor::Mag ? bm.R_bm : bm.R_bs;
      for (int k = 0; k < 3; ++k) {
        AxisNoise a;
        if (noise.present[su]) {
          a = bodyAxisNoise(noise.boards[i].axes[su], R, k);
          // Name the channel a reason came from.
          auto p = signedPermutationAxis(R, k);
          const std::string from = t.board_ids[i] + "." + sensorName(sensor) +
                                   (p ? std::string(".") + kAxisNames[p->first] : " (rotated)");
          for (int term = 0; term < 3; ++term)
            if (!termOf(a, term) && !whyOf(a, term).empty())
              whyOf(a, term) = from + ": " + whyOf(a, term);
        } else {
          for (int term = 0; term < 3; ++term)
            whyOf(a, term) =
                std::string("no ") + sensorName(sensor) + " channels in " + noise.source;
        }
        t.noise[su][i][static_cast<size_t>(k)] = a;
      }
    }
    t.sensor_method[su] = method;
    for (int k = 0; k < 3; ++k) {
      const auto all = axisNoise(t, sensor, k);
      std::vector<AxisNoise> axisNoiseK;
      for (size_t i : kept) axisNoiseK.push_back(all[i]);
      const std::string what = std::string(sensorName(sensor)) + " body " + kAxisNames[k];
      auto w = axisWeights(method, axisNoiseK, keptIds, what);
      if (!w && sensor == Sensor::Mag) {
        // The Allan engine gives no magnetometer parameters: equal weights.
        t.sensor_method[su] = Method::Equal;
        t.note[su] = "equal weights: " + w.error().message;
        break;
      }
      if (!w) return w.error();
      for (size_t j = 0; j < kept.size(); ++j)
        t.weights[su][kept[j]][static_cast<size_t>(k)] = (*w)[j];
    }
    if (t.sensor_method[su] == Method::Equal)
      for (size_t i = 0; i < n; ++i) {
        const double w = t.isExcluded(i) ? 0.0 : 1.0 / nKept;
        t.weights[su][i] = {w, w, w};
      }
  }
  // A board whose noise dwarfs the others' (a broken board, a corrupt Allan
  // file) gets a weight below float32's smallest normal, the type of the
  // firmware and of every weight file: refused here, so that no file is
  // written that no reader accepts (found by fuzz_weight_files in CI).
  if (auto st = validate(t); !st)
    return Error{std::string("weights: the ") + methodName(method) +
                 " weights cannot be stored: " + st.error().message +
                 "; exclude that board (--exclude ID) or check its Allan parameters"};
  return t;
}

AxisNoise predictFused(const std::vector<double>& w, const std::vector<AxisNoise>& noise,
                       const std::vector<std::string>& ids) {
  AxisNoise out;
  for (int t = 0; t < 3; ++t) {
    double var = 0;
    bool ok = !noise.empty() && w.size() == noise.size();
    for (size_t i = 0; i < noise.size() && ok; ++i) {
      if (w[i] == 0) continue;  // an excluded board adds nothing
      const auto& x = termOf(noise[i], t);
      if (!x) {
        ok = false;
        const std::string id = i < ids.size() ? ids[i] : "b" + std::to_string(i + 1);
        whyOf(out, t) = id + ": " + whyOf(noise[i], t);
      } else {
        var += w[i] * w[i] * *x * *x;
      }
    }
    if (ok) termOf(out, t) = std::sqrt(var);
  }
  return out;
}

std::vector<AxisNoise> axisNoise(const WeightTable& t, Sensor s, int axis) {
  std::vector<AxisNoise> v;
  for (const auto& b : t.noise[static_cast<size_t>(s)]) v.push_back(b[static_cast<size_t>(axis)]);
  return v;
}

std::array<std::array<AxisNoise, 3>, kSensors> predictFused(const WeightTable& t) {
  std::array<std::array<AxisNoise, 3>, kSensors> out;  // (not "out{}": clang 14 crashes on it)
  for (int s = 0; s < kSensors; ++s)
    for (int k = 0; k < 3; ++k) {
      std::vector<double> w;
      for (const auto& b : t.weights[static_cast<size_t>(s)])
        w.push_back(b[static_cast<size_t>(k)]);
      out[static_cast<size_t>(s)][static_cast<size_t>(k)] =
          predictFused(w, axisNoise(t, static_cast<Sensor>(s), k), t.board_ids);
    }
  return out;
}

SingleBest bestSingleBoard(const std::vector<AxisNoise>& noise, int term) {
  SingleBest best;
  if (term < 0 || term > 2) return best;
  for (size_t i = 0; i < noise.size(); ++i) {
    const auto& x = termOf(noise[i], term);
    if (x && (!best.value || *x < *best.value)) {
      best.board = static_cast<int>(i);
      best.noise = noise[i];
      best.value = *x;
    }
  }
  if (best.value) best.sqrt_n_bound = *best.value / std::sqrt(static_cast<double>(noise.size()));
  return best;
}

SingleBest bestSingleBoard(const WeightTable& t, Sensor s, int axis, int term) {
  const auto all = axisNoise(t, s, axis);
  std::vector<AxisNoise> kept;
  std::vector<int> index;
  for (size_t i = 0; i < all.size(); ++i)
    if (!t.isExcluded(i)) {
      kept.push_back(all[i]);
      index.push_back(static_cast<int>(i));
    }
  SingleBest b = bestSingleBoard(kept, term);
  if (b.board >= 0) b.board = index[static_cast<size_t>(b.board)];
  return b;
}

WeightTable equalWeightTable(const Mounting& m, std::string source) {
  WeightTable t;
  t.method = Method::Equal;
  t.sensor_method = {Method::Equal, Method::Equal, Method::Equal};
  const size_t n = m.boards.size();
  for (const auto& b : m.boards) t.board_ids.push_back(b.id);
  for (auto& w : t.weights) w.assign(n, {1.0 / double(n), 1.0 / double(n), 1.0 / double(n)});
  for (auto& v : t.noise) v.assign(n, {});
  t.source = std::move(source);
  return t;
}

namespace {
const char* const kProvTerms[3] = {"N", "B", "K"};
}  // namespace

std::vector<ParamProvenance> parameterProvenance(const std::string& text) {
  std::vector<ParamProvenance> out;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("channels") || !j["channels"].is_array()) return out;
  for (const auto& c : j["channels"]) {
    if (!c.is_object() || !c.contains("name") || !c["name"].is_string()) continue;
    const std::string name = c["name"].get<std::string>();
    if (name.empty() || name[0] != 'b' ||
        (name.find(".gyr.") == std::string::npos && name.find(".acc.") == std::string::npos))
      continue;
    ParamProvenance p;
    p.channel = name;
    const auto params =
        c.contains("params") && c["params"].is_object() ? c["params"] : nlohmann::json::object();
    for (int t = 0; t < 3; ++t) {
      const auto it = params.find(kProvTerms[t]);
      if (it == params.end() || !it->is_object()) {
        p.from[t] = "-";
        continue;
      }
      p.from[t] = it->contains("source") && (*it)["source"].is_string()
                      ? (*it)["source"].get<std::string>()
                      : "fit";  // files from before issue 18: the fit was the only source
      p.inconsistent[t] = it->contains("inconsistent") && (*it)["inconsistent"] == true;
      if (it->contains("note") && (*it)["note"].is_string())
        p.note[t] = (*it)["note"].get<std::string>();
    }
    out.push_back(std::move(p));
  }
  return out;
}

bool methodNeeds(Method m, int term) {
  if (m == Method::Paper) return term == 0 || term == 1;
  if (m == Method::InverseVariance) return term == 0;
  return false;
}

std::string inconsistentInputs(const std::vector<ParamProvenance>& prov, Method method) {
  std::vector<std::string> blocking;
  for (const auto& p : prov)
    for (int t = 0; t < 3; ++t)
      if (p.inconsistent[t] && methodNeeds(method, t))
        blocking.push_back(p.channel + " " + kProvTerms[t] + " (" + p.from[t] + ": " + p.note[t] +
                           ")");
  if (blocking.empty()) return {};
  std::string list;
  for (const auto& b : blocking) list += (list.empty() ? " " : "; ") + b;
  return std::string("the ") + methodName(method) + " weights rest on " +
         std::to_string(blocking.size()) + " parameter(s) marked inconsistent:" + list;
}

}  // namespace rimu::fusion
