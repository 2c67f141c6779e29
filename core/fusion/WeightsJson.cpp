// SPDX-License-Identifier: GPL-3.0-or-later
// Weight files, canonical JSON (docs/fusion.md "Weight files";
// docs/weights.schema.json): the writer and the strict reader.
#include "fusion/WeightFiles.h"

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "common/JsonDescribe.h"
#include "fusion/WeightFilesDetail.h"

namespace rimu::fusion {

using namespace detail;

namespace {

using nlohmann::json;

json unitsJson() {
  return {{"gyr", {{"N", "rad/s/sqrt(Hz)"}, {"B", "rad/s"}, {"K", "rad/s^2/sqrt(Hz)"}}},
          {"acc", {{"N", "m/s^2/sqrt(Hz)"}, {"B", "m/s^2"}, {"K", "m/s^3/sqrt(Hz)"}}},
          {"mag", {{"N", "uT/sqrt(Hz)"}, {"B", "uT"}, {"K", "uT/s/sqrt(Hz)"}}},
          {"weights", "1"}};
}

// Strict object: only `allowed` keys, all of `required` present.
std::string checkKeys(const json& o, const std::string& path,
                      const std::vector<const char*>& allowed,
                      const std::vector<const char*>& required) {
  if (!o.is_object()) return path + ": expected an object";
  for (auto it = o.begin(); it != o.end(); ++it) {
    bool ok = false;
    for (const char* k : allowed) ok = ok || it.key() == k;
    if (!ok)
      return (path.empty() ? "" : path + ".") + it.key() +
             ": unknown key (see docs/weights.schema.json)";
  }
  for (const char* k : required)
    if (!o.contains(k)) return (path.empty() ? "" : path + ".") + k + ": missing";
  return {};
}

// Messages repeat keys and values of the file: one printable line, whatever
// they hold (a newline in a key, found by fuzz_weight_files in CI).
Error jerr(const std::string& msg) { return Error{"weights JSON: " + oneLine(msg)}; }

}  // namespace

std::string toJson(const WeightTable& t) {
  json boards = json::array();
  for (size_t i = 0; i < t.boards(); ++i)
    boards.push_back(
        {{"id", t.board_ids[i]}, {"serial", i < t.serials.size() ? t.serials[i] : ""}});
  json sensors = json::object();
  for (int s = 0; s < kSensors; ++s) {
    const auto su = static_cast<size_t>(s);
    json w = json::array(), nz = json::array();
    for (const auto& b : t.weights[su]) w.push_back({b[0], b[1], b[2]});
    for (const auto& b : t.noise[su]) {
      json axes = json::array();
      for (const AxisNoise& a : b) {
        json e = json::object(), why = json::object();
        for (const auto& [name, v, r] :
             {std::tuple{"N", a.N, a.N_why}, std::tuple{"B", a.B, a.B_why},
              std::tuple{"K", a.K, a.K_why}}) {
          e[name] = v ? json(*v) : json(nullptr);
          if (!v) why[name] = r;
        }
        if (!why.empty()) e["not_determined"] = why;
        axes.push_back(e);
      }
      nz.push_back(axes);
    }
    sensors[sensorName(static_cast<Sensor>(s))] = {{"method", methodName(t.sensor_method[su])},
                                                   {"note", t.note[su]},
                                                   {"weights", w},
                                                   {"noise", nz}};
  }
  json doc = {{"format", "rimu-weights"},
              {"schema_version", t.schema_version},
              {"batch", t.batch},
              {"method", methodName(t.method)},
              {"boards", boards},
              {"sensors", sensors},
              {"source", t.source},
              {"created_utc", t.created_utc},
              {"tool_version", t.tool_version},
              {"rate_hz", t.rate_hz},
              {"units", unitsJson()}};
  // Only when a board is excluded, so that tables without one stay as before.
  if (!t.excluded.empty()) doc["excluded"] = t.excluded;
  return doc.dump(2) + "\n";
}

Result<WeightTable> parseWeightsJson(const std::string& text) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    return jerr("invalid JSON " + jsonParseWhy(e));
  }
  static const std::vector<const char*> kTop{
      "format", "schema_version", "batch",        "method",  "boards", "sensors",
      "source", "created_utc",    "tool_version", "rate_hz", "units"};
  static const std::vector<const char*> kTopAllowed{
      "format", "schema_version", "batch",   "method", "boards",  "sensors",
      "source", "created_utc",    "tool_version", "rate_hz", "units", "excluded"};
  if (!doc.is_object()) return jerr("expected an object (docs/weights.schema.json)");
  if (auto e = checkKeys(doc, "", kTopAllowed, kTop); !e.empty()) return jerr(e);
  if (doc["format"] != "rimu-weights") return jerr("format: expected \"rimu-weights\"");
  WeightTable t;
  if (!doc["schema_version"].is_number_integer() || doc["schema_version"] != kWeightsSchemaVersion)
    return jerr("schema_version: expected " + std::to_string(kWeightsSchemaVersion) + ", got " +
                doc["schema_version"].dump());
  for (const char* k : {"batch", "method", "source", "created_utc", "tool_version"})
    if (!doc[k].is_string()) return jerr(std::string(k) + ": expected a string");
  t.batch = doc["batch"].get<std::string>();
  t.source = doc["source"].get<std::string>();
  t.created_utc = doc["created_utc"].get<std::string>();
  t.tool_version = doc["tool_version"].get<std::string>();
  auto m = parseMethod(doc["method"].get<std::string>());
  if (!m) return jerr(m.error().message);
  t.method = *m;
  if (!doc["rate_hz"].is_number() || !std::isfinite(doc["rate_hz"].get<double>()) ||
      doc["rate_hz"].get<double>() < 0)
    return jerr("rate_hz: expected a non-negative number [Hz] (0 = unknown)");
  t.rate_hz = doc["rate_hz"].get<double>();
  if (doc["units"] != unitsJson())
    return jerr("units: expected " + unitsJson().dump() + " (values are SI)");
  const json& boards = doc["boards"];
  if (!boards.is_array() || boards.empty() || boards.size() > static_cast<size_t>(kMaxBoards))
    return jerr("boards: expected an array of 1.." + std::to_string(kMaxBoards) + " boards, got " +
                (boards.is_array() ? std::to_string(boards.size()) : boards.type_name()));
  const size_t n = boards.size();
  bool anySerial = false;
  for (size_t i = 0; i < n; ++i) {
    const std::string p = "boards[" + std::to_string(i) + "]";
    if (auto e = checkKeys(boards[i], p, {"id", "serial"}, {"id", "serial"}); !e.empty())
      return jerr(e);
    if (!boards[i]["id"].is_string() || !boards[i]["serial"].is_string())
      return jerr(p + ": id and serial must be strings");
    t.board_ids.push_back(boards[i]["id"].get<std::string>());
    t.serials.push_back(boards[i]["serial"].get<std::string>());
    anySerial = anySerial || !t.serials.back().empty();
  }
  if (!anySerial) t.serials.clear();
  if (doc.contains("excluded")) {
    const json& ex = doc["excluded"];
    if (!ex.is_array() || ex.empty())
      return jerr("excluded: expected a non-empty array of board ids (leave it out for none)");
    for (size_t i = 0; i < ex.size(); ++i) {
      if (!ex[i].is_string())
        return jerr("excluded[" + std::to_string(i) + "]: expected a board id string");
      t.excluded.push_back(ex[i].get<std::string>());
    }
  }
  const json& sensors = doc["sensors"];
  if (auto e = checkKeys(sensors, "sensors", {"gyr", "acc", "mag"}, {"gyr", "acc", "mag"});
      !e.empty())
    return jerr(e);
  for (int s = 0; s < kSensors; ++s) {
    const auto su = static_cast<size_t>(s);
    const std::string sn = sensorName(static_cast<Sensor>(s));
    const std::string p = "sensors." + sn;
    const json& js = sensors[sn];
    static const std::vector<const char*> kSensorKeys{"method", "note", "weights", "noise"};
    if (auto e = checkKeys(js, p, kSensorKeys, kSensorKeys); !e.empty()) return jerr(e);
    if (!js["method"].is_string()) return jerr(p + ".method: expected a string");
    auto sm = parseMethod(js["method"].get<std::string>());
    if (!sm) return jerr(p + "." + sm.error().message);
    t.sensor_method[su] = *sm;
    if (!js["note"].is_string()) return jerr(p + ".note: expected a string");
    t.note[su] = js["note"].get<std::string>();
    const json& w = js["weights"];
    if (!w.is_array() || w.size() != n)
      return jerr(p + ".weights: expected " + std::to_string(n) +
                  " rows (one per board) of 3 weights, got " +
                  (w.is_array() ? std::to_string(w.size()) + " rows" : w.type_name()));
    for (size_t i = 0; i < n; ++i) {
      const std::string pi = p + ".weights[" + std::to_string(i) + "]";
      if (!w[i].is_array() || w[i].size() != 3) return jerr(pi + ": expected 3 weights (x, y, z)");
      std::array<double, 3> row{};
      for (size_t k = 0; k < 3; ++k) {
        if (!w[i][k].is_number())
          return jerr(pi + "[" + std::to_string(k) + "]: expected a number, got " + w[i][k].dump());
        row[k] = w[i][k].get<double>();
      }
      t.weights[su].push_back(row);
    }
    const json& nz = js["noise"];
    if (!nz.is_array() || nz.size() != n)
      return jerr(p + ".noise: expected " + std::to_string(n) +
                  " rows (one per board) of 3 axis entries");
    for (size_t i = 0; i < n; ++i) {
      const std::string pi = p + ".noise[" + std::to_string(i) + "]";
      if (!nz[i].is_array() || nz[i].size() != 3) return jerr(pi + ": expected 3 axis entries");
      std::array<AxisNoise, 3> row{};
      for (size_t k = 0; k < 3; ++k) {
        const std::string pk = pi + "[" + std::to_string(k) + "]";
        const json& e = nz[i][k];
        if (auto err = checkKeys(e, pk, {"N", "B", "K", "not_determined"}, {"N", "B", "K"});
            !err.empty())
          return jerr(err);
        json why = e.contains("not_determined") ? e["not_determined"] : json::object();
        if (auto err = checkKeys(why, pk + ".not_determined", {"N", "B", "K"}, {}); !err.empty())
          return jerr(err);
        for (const char* term : {"N", "B", "K"}) {
          std::optional<double>& v = term[0] == 'N'   ? row[k].N
                                     : term[0] == 'B' ? row[k].B
                                                      : row[k].K;
          std::string& r = term[0] == 'N'   ? row[k].N_why
                           : term[0] == 'B' ? row[k].B_why
                                            : row[k].K_why;
          if (e[term].is_null()) {
            if (why.contains(term)) {
              if (!why[term].is_string())
                return jerr(pk + ".not_determined." + term + ": expected a string");
              r = why[term].get<std::string>();
            }
          } else if (e[term].is_number()) {
            if (why.contains(term))
              return jerr(pk + ".not_determined." + term + ": given for a determined term");
            v = e[term].get<double>();
          } else {
            return jerr(pk + "." + term + ": expected a number (SI) or null");
          }
        }
      }
      t.noise[su].push_back(row);
    }
  }
  if (auto v = validate(t); !v) return jerr(v.error().message);
  return t;
}

}  // namespace rimu::fusion
