// SPDX-License-Identifier: GPL-3.0-or-later
// Weight files: canonical JSON, C header, RIMW blob, Kalibr imu.yaml
// (docs/fusion.md "Weight files"). Writers validate first; readers validate
// everything and name the first problem.
#include "fusion/WeightFiles.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "common/JsonDescribe.h"
#include "protocol/Crc32.h"

namespace rimu::fusion {
namespace {

using nlohmann::json;

constexpr const char* kAxisNames[3] = {"x", "y", "z"};
constexpr size_t kBlobHeader = 12;  // magic 4, version 2, boards 2, sensors 1, reserved 3
constexpr size_t kBlobCrc = 4;

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string hex32(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", static_cast<unsigned>(v));
  return buf;
}

// Shortest text that reads back to the same double / float (locale-free).
std::string shortest(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
std::string floatLiteral(float f) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, f);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s + "f";
}

// Printable ASCII for a C comment: no "*/", no "/*" (-Wcomment), no trigraph "??".
std::string commentSafe(const std::string& in) {
  std::string s;
  for (char c : in) s += (c >= 0x20 && c <= 0x7E) ? c : '_';
  for (size_t p; (p = s.find("*/")) != std::string::npos;) s.replace(p, 2, "*_/");
  for (size_t p; (p = s.find("/*")) != std::string::npos;) s.replace(p, 2, "/_*");
  for (size_t p; (p = s.find("??")) != std::string::npos;) s.replace(p, 2, "?_?");
  return s;
}
// One line for a YAML comment.
std::string lineSafe(const std::string& in) {
  std::string s;
  for (char c : in) s += (c == '\n' || c == '\r') ? ' ' : c;
  return s;
}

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

Error jerr(const std::string& msg) { return Error{"weights JSON: " + msg}; }

uint16_t getU16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t getU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}
void putU16(std::vector<uint8_t>& b, uint16_t v) {
  b.push_back(static_cast<uint8_t>(v));
  b.push_back(static_cast<uint8_t>(v >> 8));
}
void putU32(std::vector<uint8_t>& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

// A weight table that holds only weights (blob, C header).
WeightTable weightsOnly(size_t n, const std::string& source) {
  WeightTable t;
  t.source = source;
  t.created_utc.clear();
  t.tool_version.clear();
  for (size_t i = 0; i < n; ++i) t.board_ids.push_back("b" + std::to_string(i + 1));
  for (int s = 0; s < kSensors; ++s) t.weights[static_cast<size_t>(s)].assign(n, {});
  return t;
}

bool finitePositive(double v) { return std::isfinite(v) && v > 0; }

// The blob and the C header carry no list: a board whose weights are all 0
// is an excluded one.
void excludedFromZeros(WeightTable& t) {
  t.excluded.clear();
  for (size_t i = 0; i < t.boards(); ++i) {
    bool zero = true;
    for (const auto& w : t.weights)
      for (double v : w[i]) zero = zero && v == 0;
    if (zero) t.excluded.push_back(t.board_ids[i]);
  }
}

}  // namespace

const char* formatName(WeightFormat f) {
  switch (f) {
    case WeightFormat::Json:
      return "json";
    case WeightFormat::CHeader:
      return "c-header";
    case WeightFormat::Blob:
      return "blob";
    default:
      return "kalibr";
  }
}

Result<WeightFormat> parseWeightFormat(const std::string& name) {
  for (WeightFormat f :
       {WeightFormat::Json, WeightFormat::CHeader, WeightFormat::Blob, WeightFormat::Kalibr})
    if (name == formatName(f)) return f;
  return Error{"format: expected json, c-header, blob or kalibr, got \"" + name + "\""};
}

Status validate(const WeightTable& t) {
  const size_t n = t.boards();
  if (t.schema_version != kWeightsSchemaVersion)
    return Error{"schema_version " + std::to_string(t.schema_version) + ", expected " +
                 std::to_string(kWeightsSchemaVersion)};
  if (n < 1 || n > static_cast<size_t>(kMaxBoards))
    return Error{"boards: expected 1.." + std::to_string(kMaxBoards) + " boards, got " +
                 std::to_string(n)};
  std::set<std::string> ids;
  for (size_t i = 0; i < n; ++i) {
    if (t.board_ids[i].empty()) return Error{"boards[" + std::to_string(i) + "].id: empty"};
    if (!ids.insert(t.board_ids[i]).second)
      return Error{"boards[" + std::to_string(i) + "].id: duplicate board id \"" + t.board_ids[i] +
                   "\""};
  }
  if (!t.serials.empty() && t.serials.size() != n)
    return Error{"serials: " + std::to_string(t.serials.size()) + " for " + std::to_string(n) +
                 " boards"};
  if (!(std::isfinite(t.rate_hz) && t.rate_hz >= 0))
    return Error{"rate_hz: expected a finite non-negative number, got " + fmt(t.rate_hz)};
  size_t excludedKnown = 0;
  for (size_t e = 0; e < t.excluded.size(); ++e) {
    if (!ids.count(t.excluded[e]))
      return Error{"excluded[" + std::to_string(e) + "]: \"" + t.excluded[e] +
                   "\" is not a board of the table"};
    for (size_t f = 0; f < e; ++f)
      if (t.excluded[f] == t.excluded[e])
        return Error{"excluded[" + std::to_string(e) + "]: " + t.excluded[e] + " given twice"};
    ++excludedKnown;
  }
  if (excludedKnown >= n) return Error{"excluded: every board is excluded; at least one must remain"};
  for (int s = 0; s < kSensors; ++s) {
    const auto su = static_cast<size_t>(s);
    const std::string sn = sensorName(static_cast<Sensor>(s));
    if (t.weights[su].size() != n)
      return Error{sn + " weights: " + std::to_string(t.weights[su].size()) + " boards, expected " +
                   std::to_string(n)};
    for (int k = 0; k < 3; ++k) {
      double sum = 0;
      for (size_t i = 0; i < n; ++i) {
        const double w = t.weights[su][i][static_cast<size_t>(k)];
        const std::string where = sn + " weights[" + std::to_string(i) + "][" +
                                  std::to_string(k) + "] (" + t.board_ids[i] + " body " +
                                  kAxisNames[k] + "): ";
        // An excluded board has weight 0 everywhere, any other at least the
        // smallest normal float32, so that the blob and the C header carry it
        // (the C99 reader refuses subnormals, and 0 but for a whole board).
        if (t.isExcluded(i)) {
          if (w != 0) return Error{where + "expected 0 for an excluded board, got " + fmt(w)};
          continue;
        }
        if (!std::isfinite(w) || !(w >= static_cast<double>(std::numeric_limits<float>::min())))
          return Error{where + (w == 0 ? "0, but " + t.board_ids[i] +
                                             " is not excluded: an excluded board has weight 0 "
                                             "for every sensor and axis, "
                                       : std::string()) +
                       "expected a finite positive weight >= 1.17549435e-38 (the smallest "
                       "normal float32), got " +
                       fmt(w)};
        sum += w;
      }
      if (!(std::abs(sum - 1) <= kWeightSumTolerance))
        return Error{sn + " body " + kAxisNames[k] + ": weights sum to " + fmt(sum) +
                     " over the boards, expected 1 within 1e-6"};
    }
    if (!t.noise[su].empty() && t.noise[su].size() != n)
      return Error{sn + " noise: " + std::to_string(t.noise[su].size()) + " boards, expected " +
                   std::to_string(n)};
    for (size_t i = 0; i < t.noise[su].size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const AxisNoise& a = t.noise[su][i][static_cast<size_t>(k)];
        for (const auto& [name, v] :
             {std::pair{"N", a.N}, std::pair{"B", a.B}, std::pair{"K", a.K}})
          if (v && !finitePositive(*v))
            return Error{sn + " noise[" + std::to_string(i) + "][" + std::to_string(k) + "]." +
                         name + ": expected a finite positive value, got " + fmt(*v)};
      }
  }
  return okStatus();
}

// --- JSON -------------------------------------------------------------------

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

// --- Blob -------------------------------------------------------------------

size_t blobSize(size_t boards) { return kBlobHeader + boards * 3 * 3 * 4 + kBlobCrc; }

Result<std::vector<uint8_t>> toBlob(const WeightTable& t) {
  if (auto v = validate(t); !v) return Error{"blob: " + v.error().message};
  const size_t n = t.boards();
  std::vector<uint8_t> b;
  b.reserve(blobSize(n));
  for (char c : {'R', 'I', 'M', 'W'}) b.push_back(static_cast<uint8_t>(c));
  putU16(b, kBlobVersion);
  putU16(b, static_cast<uint16_t>(n));
  b.push_back(static_cast<uint8_t>(kSensors));
  for (int i = 0; i < 3; ++i) b.push_back(0);
  for (int s = 0; s < kSensors; ++s)
    for (size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        const float f =
            static_cast<float>(t.weights[static_cast<size_t>(s)][i][static_cast<size_t>(k)]);
        uint32_t u;
        std::memcpy(&u, &f, 4);
        putU32(b, u);
      }
  putU32(b, crc32(b.data(), b.size()));
  return b;
}

Result<uint32_t> blobCrc(const WeightTable& t) {
  auto b = toBlob(t);
  if (!b) return b.error();
  return getU32(b->data() + b->size() - kBlobCrc);
}

Result<WeightTable> parseBlob(const uint8_t* p, size_t size) {
  const std::string e = "blob: ";
  if (size < blobSize(1))
    return Error{e + std::to_string(size) + " bytes, shorter than the smallest blob (" +
                 std::to_string(blobSize(1)) + " bytes: 16 + 36 per board)"};
  if (std::memcmp(p, "RIMW", 4) != 0) return Error{e + "bytes 0-3: expected the magic \"RIMW\""};
  if (const uint16_t v = getU16(p + 4); v != kBlobVersion)
    return Error{e + "bytes 4-5: version " + std::to_string(v) + ", expected " +
                 std::to_string(kBlobVersion)};
  const size_t n = getU16(p + 6);
  if (n < 1 || n > static_cast<size_t>(kMaxBoards))
    return Error{e + "bytes 6-7: board count " + std::to_string(n) + ", expected 1.." +
                 std::to_string(kMaxBoards)};
  if (p[8] != kSensors)
    return Error{e + "byte 8: sensor count " + std::to_string(p[8]) +
                 ", expected 3 (gyr, acc, mag)"};
  if (p[9] != 0 || p[10] != 0 || p[11] != 0) return Error{e + "bytes 9-11: reserved, expected 0"};
  if (size != blobSize(n))
    return Error{e + std::to_string(size) + " bytes, expected " + std::to_string(blobSize(n)) +
                 " for " + std::to_string(n) + " boards"};
  const uint32_t stored = getU32(p + size - kBlobCrc), computed = crc32(p, size - kBlobCrc);
  if (stored != computed)
    return Error{e + "CRC-32 " + hex32(stored) + " in bytes " + std::to_string(size - kBlobCrc) +
                 "-" + std::to_string(size - 1) + " does not match the content (" +
                 hex32(computed) + "): the blob is damaged"};
  WeightTable t = weightsOnly(n, "RIMW blob");
  size_t off = kBlobHeader;
  for (int s = 0; s < kSensors; ++s)
    for (size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k, off += 4) {
        const uint32_t u = getU32(p + off);
        float f;
        std::memcpy(&f, &u, 4);
        // +0 is an excluded board (all its weights are; validate() checks).
        if (u != 0 &&
            (!finitePositive(static_cast<double>(f)) || f < std::numeric_limits<float>::min()))
          return Error{e + sensorName(static_cast<Sensor>(s)) + " weight [board " +
                       std::to_string(i) + "][axis " + kAxisNames[k] + "] at byte " +
                       std::to_string(off) +
                       ": expected a finite positive normal float32 (or 0 for an excluded "
                       "board), got " +
                       fmt(static_cast<double>(f))};
        t.weights[static_cast<size_t>(s)][i][static_cast<size_t>(k)] = static_cast<double>(f);
      }
  excludedFromZeros(t);
  if (auto v = validate(t); !v) return Error{e + v.error().message};
  return t;
}

// --- C header ---------------------------------------------------------------

Result<std::string> toCHeader(const WeightTable& t) {
  if (auto v = validate(t); !v) return Error{"c-header: " + v.error().message};
  auto crc = blobCrc(t);
  if (!crc) return crc.error();
  const size_t n = t.boards();
  std::string h;
  h += "/* rimu_weights.h: RIMU fusion weights for firmware, generated by rimu " +
       commentSafe(RIMU_VERSION) + " (rimu export --format c-header).\n";
  h += " * Do not edit: regenerate it from the weight JSON. C99, no dependencies.\n *\n";
  h += " * batch \"" + commentSafe(t.batch) + "\", method " + methodName(t.method) + " (gyr " +
       methodName(t.sensor_method[0]) + ", acc " + methodName(t.sensor_method[1]) + ", mag " +
       methodName(t.sensor_method[2]) + ")\n";
  h += " * created " + commentSafe(t.created_utc) + " by rimu " + commentSafe(t.tool_version) +
       " from " + commentSafe(t.source) + "\n";
  h += " * boards (index: id serial):";
  for (size_t i = 0; i < n; ++i)
    h += " " + std::to_string(i) + ": " + commentSafe(t.board_ids[i]) +
         (i < t.serials.size() && !t.serials[i].empty() ? " " + commentSafe(t.serials[i]) : "") +
         (i + 1 < n ? "," : "");
  h += "\n";
  if (!t.excluded.empty()) {
    h += " * excluded (weight 0 for every sensor and axis):";
    for (const auto& id : t.excluded) h += " " + commentSafe(id);
    h += "\n";
  }
  h += " *\n";
  h += " * rimu_w_<sensor>[board][body axis x, y, z]: dimensionless weights (unit 1); each body\n";
  h += " * axis sums to 1 over the boards. Fused body axis k: sum_i w[i][k] * (R_bs,i y_i)[k],\n";
  h += " * y_i in board i's sensor axes (R_bm,i for the magnetometer; docs/fusion.md).\n";
  h += " * RIMU_WEIGHTS_CRC32: CRC-32/ISO-HDLC of the equivalent RIMW blob (rimu export\n";
  h += " * --format blob) over all bytes before its CRC field, i.e. that blob's CRC field.\n */\n";
  h += "#ifndef RIMU_WEIGHTS_H\n#define RIMU_WEIGHTS_H\n\n";
  h += "#define RIMU_WEIGHTS_FORMAT_VERSION " + std::to_string(kBlobVersion) + "\n";
  h += "#define RIMU_WEIGHTS_N_BOARDS " + std::to_string(n) + "\n";
  h += "#define RIMU_WEIGHTS_CRC32 " + hex32(*crc) + "u\n\n";
  for (int s = 0; s < kSensors; ++s) {
    const std::string sn = sensorName(static_cast<Sensor>(s));
    h += "static const float rimu_w_" + sn + "[RIMU_WEIGHTS_N_BOARDS][3] = {\n";
    for (size_t i = 0; i < n; ++i) {
      const auto& r = t.weights[static_cast<size_t>(s)][i];
      h += "    {" + floatLiteral(static_cast<float>(r[0])) + ", " +
           floatLiteral(static_cast<float>(r[1])) + ", " + floatLiteral(static_cast<float>(r[2])) +
           "}, /* " + commentSafe(t.board_ids[i]) + " */\n";
    }
    h += "};\n";
  }
  h += "\n/* Weight of sensor (0 gyr, 1 acc, 2 mag), board, body axis; 0 when out of range. */\n";
  h += "static inline float rimu_weight(unsigned sensor, unsigned board, unsigned axis) {\n";
  h += "  if (board >= (unsigned)RIMU_WEIGHTS_N_BOARDS || axis >= 3u) return 0.0f;\n";
  h += "  if (sensor == 0u) return rimu_w_gyr[board][axis];\n";
  h += "  if (sensor == 1u) return rimu_w_acc[board][axis];\n";
  h += "  if (sensor == 2u) return rimu_w_mag[board][axis];\n";
  h += "  return 0.0f;\n}\n\n#endif /* RIMU_WEIGHTS_H */\n";
  return h;
}

namespace {

struct Token {
  std::string text;
  int line;
};

}  // namespace

Result<WeightTable> parseCHeader(const std::string& text) {
  const std::string e = "c-header: ";
  // Comments out (newlines kept for line numbers), then #define lines apart.
  std::string code;
  int line = 1, comment_line = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text.compare(i, 2, "/*") == 0) {
      comment_line = line;
      const size_t end = text.find("*/", i + 2);
      if (end == std::string::npos)
        return Error{e + "line " + std::to_string(comment_line) + ": unterminated comment"};
      for (size_t j = i; j < end; ++j)
        if (text[j] == '\n') code += '\n', ++line;
      code += ' ';
      i = end + 1;
    } else if (text.compare(i, 2, "//") == 0) {
      while (i < text.size() && text[i] != '\n') ++i;
      --i;
    } else {
      if (text[i] == '\n') ++line;
      code += text[i];
    }
  }
  std::map<std::string, std::pair<std::string, int>> defines;
  std::vector<Token> tokens;
  line = 0;
  size_t pos = 0;
  while (pos <= code.size()) {
    size_t nl = code.find('\n', pos);
    if (nl == std::string::npos) nl = code.size();
    const std::string l = code.substr(pos, nl - pos);
    ++line;
    pos = nl + 1;
    const size_t first = l.find_first_not_of(" \t\r");
    if (first != std::string::npos && l[first] == '#') {
      char name[64] = {}, value[64] = {};
      if (std::sscanf(l.c_str() + first, "#define %63s %63s", name, value) == 2)
        defines[name] = {value, line};
      continue;
    }
    for (size_t i = 0; i < l.size();) {
      const char c = l[i];
      if (c == ' ' || c == '\t' || c == '\r') {
        ++i;
      } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_' ||
                 std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
        size_t j = i + 1;
        while (j < l.size() &&
               (std::isalnum(static_cast<unsigned char>(l[j])) || l[j] == '_' || l[j] == '.' ||
                ((l[j] == '+' || l[j] == '-') && (l[j - 1] == 'e' || l[j - 1] == 'E') &&
                 (std::isdigit(static_cast<unsigned char>(c)) || c == '.'))))
          ++j;
        tokens.push_back({l.substr(i, j - i), line});
        i = j;
      } else {
        tokens.push_back({std::string(1, c), line});
        ++i;
      }
    }
  }
  auto define = [&](const char* name) -> Result<std::pair<std::string, int>> {
    auto it = defines.find(name);
    if (it == defines.end()) return Error{e + "#define " + name + ": missing"};
    return it->second;
  };
  auto ver = define("RIMU_WEIGHTS_FORMAT_VERSION");
  if (!ver) return ver.error();
  if (ver->first != std::to_string(kBlobVersion))
    return Error{e + "line " + std::to_string(ver->second) + ": RIMU_WEIGHTS_FORMAT_VERSION " +
                 ver->first + ", expected " + std::to_string(kBlobVersion)};
  auto nb = define("RIMU_WEIGHTS_N_BOARDS");
  if (!nb) return nb.error();
  size_t n = 0;
  {
    const auto& s = nb->first;
    auto r = std::from_chars(s.data(), s.data() + s.size(), n);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || n < 1 ||
        n > static_cast<size_t>(kMaxBoards))
      return Error{e + "line " + std::to_string(nb->second) + ": RIMU_WEIGHTS_N_BOARDS \"" + s +
                   "\", expected 1.." + std::to_string(kMaxBoards)};
  }
  auto crcDef = define("RIMU_WEIGHTS_CRC32");
  if (!crcDef) return crcDef.error();
  uint32_t crc = 0;
  {
    std::string s = crcDef->first;
    if (!s.empty() && (s.back() == 'u' || s.back() == 'U')) s.pop_back();
    const bool hex = s.size() > 2 && s.size() <= 10 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
    std::from_chars_result r{s.data(), std::errc::invalid_argument};
    if (hex) r = std::from_chars(s.data() + 2, s.data() + s.size(), crc, 16);
    if (!hex || r.ec != std::errc() || r.ptr != s.data() + s.size())
      return Error{e + "line " + std::to_string(crcDef->second) + ": RIMU_WEIGHTS_CRC32 \"" +
                   crcDef->first + "\", expected a hexadecimal constant 0x........u"};
  }
  WeightTable t = weightsOnly(n, "C header");
  std::array<bool, kSensors> seen{};
  for (size_t i = 0; i + 4 < tokens.size(); ++i) {
    if (tokens[i].text != "static" || tokens[i + 1].text != "const" ||
        tokens[i + 2].text != "float")
      continue;
    const std::string name = tokens[i + 3].text;
    int s = -1;
    for (int k = 0; k < kSensors; ++k)
      if (name == std::string("rimu_w_") + sensorName(static_cast<Sensor>(k))) s = k;
    if (s < 0) continue;
    const auto su = static_cast<size_t>(s);
    const std::string at = e + "line " + std::to_string(tokens[i + 3].line) + ": " + name;
    if (seen[su]) return Error{at + ": defined twice"};
    seen[su] = true;
    size_t j = i + 4;
    auto expect = [&](const std::string& tok) -> bool {
      if (j < tokens.size() && tokens[j].text == tok) {
        ++j;
        return true;
      }
      return false;
    };
    auto where = [&]() {
      return e + "line " + std::to_string(j < tokens.size() ? tokens[j].line : line) + ": " + name;
    };
    if (!expect("[") || !(expect("RIMU_WEIGHTS_N_BOARDS") || expect(std::to_string(n))) ||
        !expect("]") || !expect("[") || !expect("3") || !expect("]") || !expect("=") ||
        !expect("{"))
      return Error{where() + ": expected [RIMU_WEIGHTS_N_BOARDS][3] = {"};
    size_t rows = 0;
    while (!expect("}")) {
      if (rows == n)
        return Error{where() + ": more than RIMU_WEIGHTS_N_BOARDS = " + std::to_string(n) +
                     " rows"};
      if (!expect("{")) return Error{where() + ": expected a row {wx, wy, wz}"};
      for (int k = 0; k < 3; ++k) {
        if (k > 0 && !expect(",")) return Error{where() + ": expected ',' between weights"};
        const bool neg = expect("-");
        if (j >= tokens.size()) return Error{where() + ": unexpected end"};
        std::string num = tokens[j].text;
        const int numLine = tokens[j].line;
        if (!num.empty() && (num.back() == 'f' || num.back() == 'F')) num.pop_back();
        float f = 0;
        auto r = std::from_chars(num.data(), num.data() + num.size(), f);
        if (num.empty() || r.ec != std::errc() || r.ptr != num.data() + num.size())
          return Error{where() + "[" + std::to_string(rows) + "][" + std::to_string(k) +
                       "]: expected a float literal, got \"" + tokens[j].text + "\""};
        ++j;
        if (neg) f = -f;
        if (!(finitePositive(static_cast<double>(f)) || (f == 0 && !neg)))
          return Error{e + "line " + std::to_string(numLine) + ": " + name + "[" +
                       std::to_string(rows) + "][" + std::to_string(k) +
                       "]: expected a finite positive weight (or 0 for an excluded board), got " +
                       fmt(static_cast<double>(f))};
        t.weights[su][rows][static_cast<size_t>(k)] = static_cast<double>(f);
      }
      if (!expect("}")) return Error{where() + ": expected '}' after 3 weights"};
      ++rows;
      if (!expect(",") && !(j < tokens.size() && tokens[j].text == "}"))
        return Error{where() + ": expected ',' or '}' after a row"};
    }
    if (!expect(";")) return Error{where() + ": expected ';'"};
    if (rows != n)
      return Error{at + ": " + std::to_string(rows) +
                   " rows, expected RIMU_WEIGHTS_N_BOARDS = " + std::to_string(n)};
  }
  for (int s = 0; s < kSensors; ++s)
    if (!seen[static_cast<size_t>(s)])
      return Error{e + "static const float rimu_w_" + sensorName(static_cast<Sensor>(s)) +
                   "[RIMU_WEIGHTS_N_BOARDS][3]: missing"};
  excludedFromZeros(t);
  if (auto v = validate(t); !v) return Error{e + v.error().message};
  auto computed = blobCrc(t);
  if (!computed) return computed.error();
  if (*computed != crc)
    return Error{e + "line " + std::to_string(crcDef->second) + ": RIMU_WEIGHTS_CRC32 " +
                 hex32(crc) + " does not match the arrays (" + hex32(*computed) +
                 "): the header was edited or damaged"};
  return t;
}

// --- Kalibr -----------------------------------------------------------------

Result<KalibrImu> kalibrFor(const WeightTable& t, double rate_hz) {
  if (auto v = validate(t); !v) return Error{"kalibr: " + v.error().message};
  if (t.noise[0].empty() || t.noise[1].empty())
    return Error{
        "kalibr: the weight table holds no noise parameters (a blob or C header has "
        "only weights): export from the weight JSON"};
  const auto fused = predictFused(t);
  KalibrImu k;
  struct Want {
    Sensor s;
    char term;
    const char* key;
    double* out;
  };
  const Want wants[] = {
      {Sensor::Acc, 'N', "accelerometer_noise_density", &k.accelerometer_noise_density},
      {Sensor::Acc, 'K', "accelerometer_random_walk", &k.accelerometer_random_walk},
      {Sensor::Gyr, 'N', "gyroscope_noise_density", &k.gyroscope_noise_density},
      {Sensor::Gyr, 'K', "gyroscope_random_walk", &k.gyroscope_random_walk},
  };
  for (const Want& w : wants) {
    double worst = 0;
    for (int a = 0; a < 3; ++a) {
      const AxisNoise& f = fused[static_cast<size_t>(w.s)][static_cast<size_t>(a)];
      const auto& v = w.term == 'N' ? f.N : f.K;
      if (!v)
        return Error{std::string("kalibr: ") + w.key + " needs " +
                     (w.term == 'N' ? "the white noise N" : "the rate random walk K") +
                     " of every " + sensorName(w.s) + " body axis: body " + kAxisNames[a] + ": " +
                     w.term + " not determined (" + (w.term == 'N' ? f.N_why : f.K_why) + ")"};
      worst = std::max(worst, *v);
    }
    if (!finitePositive(worst))
      return Error{std::string("kalibr: ") + w.key + " = " + fmt(worst) + " is not positive"};
    *w.out = worst;
  }
  k.update_rate = rate_hz > 0 ? rate_hz : t.rate_hz;
  if (!finitePositive(k.update_rate))
    return Error{
        "kalibr: update_rate unknown (the weight table has no sample rate): give --rate HZ"};
  return k;
}

std::string toKalibrYaml(const KalibrImu& k, const std::string& comment) {
  std::string y;
  y += "# Kalibr IMU noise model (imu.yaml) of the fused RIMU IMU, generated by rimu " +
       std::string(RIMU_VERSION) + ".\n";
  if (!comment.empty()) y += "# " + lineSafe(comment) + "\n";
  y += "# Continuous-time densities predicted from the fusion weights: for each sensor the\n";
  y += "# largest of the three body axes. Kalibr advises inflating them for real conditions.\n";
  y += "accelerometer_noise_density: " + shortest(k.accelerometer_noise_density) +
       "  # [m/s^2/sqrt(Hz)]\n";
  y += "accelerometer_random_walk: " + shortest(k.accelerometer_random_walk) +
       "  # [m/s^3/sqrt(Hz)]\n";
  y += "gyroscope_noise_density: " + shortest(k.gyroscope_noise_density) + "  # [rad/s/sqrt(Hz)]\n";
  y += "gyroscope_random_walk: " + shortest(k.gyroscope_random_walk) + "  # [rad/s^2/sqrt(Hz)]\n";
  y += "rostopic: " + k.rostopic + "\n";
  y += "update_rate: " + shortest(k.update_rate) + "  # [Hz]\n";
  return y;
}

Result<KalibrImu> parseKalibrYaml(const std::string& text) {
  const std::string e = "kalibr: ";
  KalibrImu k;
  std::map<std::string, double*> nums{
      {"accelerometer_noise_density", &k.accelerometer_noise_density},
      {"accelerometer_random_walk", &k.accelerometer_random_walk},
      {"gyroscope_noise_density", &k.gyroscope_noise_density},
      {"gyroscope_random_walk", &k.gyroscope_random_walk},
      {"update_rate", &k.update_rate}};
  std::set<std::string> seen;
  size_t pos = 0;
  int line = 0;
  while (pos < text.size()) {
    size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    std::string l = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line;
    const std::string at = e + "line " + std::to_string(line) + ": ";
    if (const size_t hash = l.find('#'); hash != std::string::npos) l.resize(hash);
    auto trim = [](std::string s) {
      const size_t a = s.find_first_not_of(" \t\r");
      if (a == std::string::npos) return std::string();
      return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
    };
    l = trim(l);
    if (l.empty()) continue;
    const size_t colon = l.find(':');
    if (colon == std::string::npos) return Error{at + "expected \"key: value\""};
    const std::string key = trim(l.substr(0, colon));
    std::string value = trim(l.substr(colon + 1));
    if (key != "rostopic" && !nums.count(key))
      return Error{
          at + key +
          ": unknown key (expected accelerometer_noise_density, accelerometer_random_walk, "
          "gyroscope_noise_density, gyroscope_random_walk, rostopic, update_rate)"};
    if (!seen.insert(key).second) return Error{at + key + ": given twice"};
    if (key == "rostopic") {
      if (value.size() >= 2 && (value[0] == '"' || value[0] == '\'') && value.back() == value[0])
        value = value.substr(1, value.size() - 2);
      if (value.empty()) return Error{at + "rostopic: expected a topic name"};
      k.rostopic = value;
      continue;
    }
    double v = 0;
    auto r = std::from_chars(value.data(), value.data() + value.size(), v);
    if (value.empty() || r.ec != std::errc() || r.ptr != value.data() + value.size() ||
        !finitePositive(v))
      return Error{at + key + ": expected a finite positive number, got \"" + value + "\""};
    *nums[key] = v;
  }
  for (const char* key :
       {"accelerometer_noise_density", "accelerometer_random_walk", "gyroscope_noise_density",
        "gyroscope_random_walk", "rostopic", "update_rate"})
    if (!seen.count(key)) return Error{e + key + ": missing"};
  return k;
}

// --- Any format -------------------------------------------------------------

Result<CheckedFile> checkWeightFile(const std::string& bytes) {
  CheckedFile c;
  auto summary = [](const WeightTable& t, const std::string& what) {
    std::string s = "valid " + what + ": " + std::to_string(t.boards()) + " boards";
    if (!t.excluded.empty()) {
      s += " (excluded:";
      for (const auto& id : t.excluded) s += " " + id;
      s += ")";
    }
    if (auto crc = blobCrc(t)) s += ", CRC-32 " + hex32(*crc);
    return s;
  };
  if (bytes.size() >= 4 && bytes.compare(0, 4, "RIMW") == 0) {
    c.format = WeightFormat::Blob;
    auto t = parseBlob(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    if (!t) return t.error();
    c.summary = summary(*t, "RIMW blob");
    c.table = std::move(*t);
    return c;
  }
  const size_t first = bytes.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && bytes[first] == '{') {
    c.format = WeightFormat::Json;
    auto t = parseWeightsJson(bytes);
    if (!t) return t.error();
    c.summary = summary(*t, "weights JSON") + ", method " + methodName(t->method) +
                (t->batch.empty() ? "" : ", batch " + t->batch);
    c.table = std::move(*t);
    return c;
  }
  if (first != std::string::npos &&
      (bytes.compare(first, 2, "/*") == 0 || bytes.find("#define") != std::string::npos ||
       bytes.find("static const float") != std::string::npos)) {
    c.format = WeightFormat::CHeader;
    auto t = parseCHeader(bytes);
    if (!t) return t.error();
    c.summary = summary(*t, "C header");
    c.table = std::move(*t);
    return c;
  }
  if (bytes.find("noise_density") != std::string::npos ||
      bytes.find("random_walk") != std::string::npos ||
      bytes.find("update_rate") != std::string::npos) {
    c.format = WeightFormat::Kalibr;
    auto k = parseKalibrYaml(bytes);
    if (!k) return k.error();
    c.summary = "valid Kalibr imu.yaml: gyroscope_noise_density " +
                fmt(k->gyroscope_noise_density) + " rad/s/sqrt(Hz), update_rate " +
                fmt(k->update_rate) + " Hz";
    c.kalibr = *k;
    return c;
  }
  return Error{
      "not a RIMU weight file: expected weights JSON ('{'), a C header, a RIMW blob or a "
      "Kalibr imu.yaml"};
}

Result<WeightTable> readWeightTable(const std::string& bytes) {
  auto c = checkWeightFile(bytes);
  if (!c) return c.error();
  if (!c->table)
    return Error{
        "a Kalibr imu.yaml holds noise densities, not weights: give the weight JSON, C "
        "header or blob"};
  return std::move(*c->table);
}

std::string nowUtcIso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace rimu::fusion
