// SPDX-License-Identifier: GPL-3.0-or-later
// Weight files (docs/fusion.md "Weight files"): validation, the codec table
// and the reader of any format. One file per format beside it: WeightsJson,
// WeightsCHeader, WeightsBlob, WeightsKalibr.
#include "fusion/WeightFiles.h"

#include <vector>
#include <set>
#include <string>

#include "common/Text.h"
#include "fusion/WeightFilesDetail.h"

namespace rimu::fusion {

using namespace detail;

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

// --- The codec table -------------------------------------------------------

namespace {

std::string tableSummary(const WeightTable& t, const std::string& what) {
  std::string s = "valid " + what + ": " + std::to_string(t.boards()) + " boards";
  if (!t.excluded.empty()) {
    s += " (excluded:";
    for (const auto& id : t.excluded) s += " " + id;
    s += ")";
  }
  if (auto crc = blobCrc(t)) s += ", CRC-32 " + hex32(*crc);
  return s;
}

size_t firstText(const std::string& b) { return b.find_first_not_of(" \t\r\n"); }

// Detection, each exclusive of the ones before it in the table's order of
// trial (blob, json, c-header, kalibr: see checkWeightFile).
bool isBlob(const std::string& b) { return b.size() >= 4 && b.compare(0, 4, "RIMW") == 0; }
bool isJson(const std::string& b) {
  const size_t f = firstText(b);
  return !isBlob(b) && f != std::string::npos && b[f] == '{';
}
bool isCHeader(const std::string& b) {
  const size_t f = firstText(b);
  return !isBlob(b) && !isJson(b) && f != std::string::npos &&
         (b.compare(f, 2, "/*") == 0 || b.find("#define") != std::string::npos ||
          b.find("static const float") != std::string::npos);
}
bool isKalibr(const std::string& b) {
  return !isBlob(b) && !isJson(b) && !isCHeader(b) &&
         (b.find("noise_density") != std::string::npos ||
          b.find("random_walk") != std::string::npos || b.find("update_rate") != std::string::npos);
}

Result<std::string> encodeJson(const WeightTable& t, const WeightEncodeOptions&) {
  if (auto v = validate(t); !v) return Error{"json: " + v.error().message};
  return toJson(t);
}
Result<std::string> encodeCHeader(const WeightTable& t, const WeightEncodeOptions&) {
  return toCHeader(t);
}
Result<std::string> encodeBlob(const WeightTable& t, const WeightEncodeOptions&) {
  auto b = toBlob(t);
  if (!b) return b.error();
  return std::string(b->begin(), b->end());
}
Result<std::string> encodeKalibr(const WeightTable& t, const WeightEncodeOptions& o) {
  auto k = kalibrFor(t, o.rate_hz);
  if (!k) return k.error();
  return toKalibrYaml(*k, o.comment);
}

// A checked file holding a weight table: format, summary, the table.
Result<CheckedFile> tableFile(Result<WeightTable> t, WeightFormat f, const std::string& title,
                              const std::string& more = {}) {
  if (!t) return t.error();
  CheckedFile c;
  c.format = f;
  c.summary = tableSummary(*t, title) + more;
  c.table = std::move(*t);
  return c;
}
Result<CheckedFile> checkJson(const std::string& bytes) {
  auto t = parseWeightsJson(bytes);
  const std::string more = t ? ", method " + std::string(methodName(t->method)) +
                                   (t->batch.empty() ? "" : ", batch " + t->batch)
                             : "";
  return tableFile(std::move(t), WeightFormat::Json, "weights JSON", more);
}
Result<CheckedFile> checkCHeader(const std::string& bytes) {
  return tableFile(parseCHeader(bytes), WeightFormat::CHeader, "C header");
}
Result<CheckedFile> checkBlob(const std::string& bytes) {
  return tableFile(parseBlob(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()),
                   WeightFormat::Blob, "RIMW blob");
}
Result<CheckedFile> checkKalibr(const std::string& bytes) {
  auto k = parseKalibrYaml(bytes);
  if (!k) return k.error();
  CheckedFile c;
  c.format = WeightFormat::Kalibr;
  c.summary = "valid Kalibr imu.yaml: gyroscope_noise_density " +
              fmt(k->gyroscope_noise_density) + " rad/s/sqrt(Hz), update_rate " +
              fmt(k->update_rate) + " Hz";
  c.kalibr = *k;
  return c;
}

// In WeightFormat order.
const WeightCodec kCodecs[] = {
    {WeightFormat::Json, "json", ".json", "weights JSON", false, isJson, encodeJson, checkJson},
    {WeightFormat::CHeader, "c-header", ".h", "C header", false, isCHeader, encodeCHeader,
     checkCHeader},
    {WeightFormat::Blob, "blob", ".bin", "RIMW blob", true, isBlob, encodeBlob, checkBlob},
    {WeightFormat::Kalibr, "kalibr", ".yaml", "Kalibr imu.yaml", false, isKalibr, encodeKalibr,
     checkKalibr},
};

}  // namespace

std::span<const WeightCodec> weightCodecs() { return kCodecs; }

const WeightCodec& weightCodec(WeightFormat f) {
  for (const WeightCodec& c : kCodecs)
    if (c.format == f) return c;
  return kCodecs[0];  // unreachable: every enumerator has its row
}

const char* formatName(WeightFormat f) { return weightCodec(f).name; }

Result<WeightFormat> parseWeightFormat(const std::string& name) {
  std::vector<std::string> names;
  for (const WeightCodec& c : kCodecs) {
    if (name == c.name) return c.format;
    names.emplace_back(c.name);
  }
  return Error{"format: expected " + listWithOr(names) + ", got \"" + name + "\""};
}

Result<std::string> encodeWeights(const WeightTable& t, WeightFormat f,
                                  const WeightEncodeOptions& o) {
  return weightCodec(f).encode(t, o);
}

// --- Any format -------------------------------------------------------------

Result<CheckedFile> checkWeightFile(const std::string& bytes) {
  for (const WeightCodec& c : kCodecs)
    if (c.detect(bytes)) return c.check(bytes);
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

}  // namespace rimu::fusion
