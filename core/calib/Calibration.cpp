// SPDX-License-Identifier: GPL-3.0-or-later
#include "calib/Calibration.h"

#include "common/JsonDescribe.h"
#include "fusion/WeightFiles.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <type_traits>

namespace rimu::calib {

namespace {

using Json = nlohmann::ordered_json;
constexpr double kG0 = 9.80665;  // standard gravity (CGPM 1901): mg <-> m/s^2
constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string describe(const Json& j) { return describeJson(j); }

// Strict reader: every key known, every value checked; the first error wins.
class Reader {
 public:
  std::string error;
  bool failed() const { return !error.empty(); }
  void fail(const std::string& path, const std::string& why) {
    if (error.empty()) error = oneLine(path + ": " + why);
  }
  // Unknown keys of an object.
  void keys(const Json& j, const std::string& path, const std::set<std::string>& allowed) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!allowed.count(it.key())) return fail(path + "." + it.key(), "unknown key");
  }
  bool num(const Json& o, const char* key, const std::string& path, double& v, double lo, double hi,
           bool required) {
    if (failed()) return false;
    auto it = o.find(key);
    const std::string p = path + "." + key;
    if (it == o.end()) {
      if (required) fail(p, "missing (expected a number in [" + fmt(lo) + ", " + fmt(hi) + "])");
      return false;
    }
    if (!it->is_number() || !std::isfinite(it->get<double>()) || it->get<double>() < lo ||
        it->get<double>() > hi) {
      fail(p, "expected a number in [" + fmt(lo) + ", " + fmt(hi) + "], got " + describe(*it));
      return false;
    }
    v = it->get<double>();
    return true;
  }
  bool vec3(const Json& o, const char* key, const std::string& path, Vec3& v, double lim,
            bool required) {
    if (failed()) return false;
    auto it = o.find(key);
    const std::string p = path + "." + key;
    const std::string want =
        "expected an array of 3 numbers in [-" + fmt(lim) + ", " + fmt(lim) + "]";
    if (it == o.end()) {
      if (required) fail(p, "missing (" + want + ")");
      return false;
    }
    if (!it->is_array() || it->size() != 3) {
      fail(p, want + ", got " + describe(*it));
      return false;
    }
    for (size_t k = 0; k < 3; ++k) {
      const Json& e = (*it)[k];
      if (!e.is_number() || !std::isfinite(e.get<double>()) || std::abs(e.get<double>()) > lim) {
        fail(p + "[" + std::to_string(k) + "]", want + ", got " + describe(e));
        return false;
      }
      v[k] = e.get<double>();
    }
    return true;
  }
  void temp(const Json& o, const std::string& path, double& v) {
    auto it = o.find("temp_degC");
    if (it != o.end() && it->is_null()) return;  // unknown
    num(o, "temp_degC", path, v, -60, 150, false);
  }
};

void readAcc(Reader& r, const Json& j, const std::string& p, AccCal& a) {
  if (!j.is_object()) return r.fail(p, "expected an object, got " + describe(j));
  r.keys(j, p,
         {"bias_mg", "scale_ppm", "nonorth_mrad", "bias_sigma_mg", "scale_sigma_ppm",
          "nonorth_sigma_mrad", "temp_degC", "poses", "residual_mg"});
  r.vec3(j, "bias_mg", p, a.bias_mg, 2000, true);
  r.vec3(j, "scale_ppm", p, a.scale_ppm, 1e5, true);
  r.vec3(j, "nonorth_mrad", p, a.nonorth_mrad, 100, true);
  r.vec3(j, "bias_sigma_mg", p, a.bias_sigma_mg, 2000, false);
  r.vec3(j, "scale_sigma_ppm", p, a.scale_sigma_ppm, 1e5, false);
  r.vec3(j, "nonorth_sigma_mrad", p, a.nonorth_sigma_mrad, 100, false);
  r.temp(j, p, a.temp_degC);
  double n = 0;
  if (r.num(j, "poses", p, n, 0, 1e6, false)) {
    if (n != std::floor(n)) r.fail(p + ".poses", "expected a whole number, got " + fmt(n));
    a.poses = static_cast<int>(n);
  }
  r.num(j, "residual_mg", p, a.residual_mg, 0, 1e4, false);
}

void readGyr(Reader& r, const Json& j, const std::string& p, GyrCal& g) {
  if (!j.is_object()) return r.fail(p, "expected an object, got " + describe(j));
  r.keys(j, p,
         {"bias_dps", "scale_ppm", "bias_sigma_dps", "scale_sigma_ppm", "temp_degC", "residual_dps",
          "nonorth_mrad", "nonorth_sigma_mrad", "alignment_mrad", "alignment_sigma_mrad",
          "plateaus"});
  r.vec3(j, "bias_dps", p, g.bias_dps, 100, true);
  g.has_scale = r.vec3(j, "scale_ppm", p, g.scale_ppm, 1e5, false);
  r.vec3(j, "bias_sigma_dps", p, g.bias_sigma_dps, 100, false);
  r.vec3(j, "scale_sigma_ppm", p, g.scale_sigma_ppm, 1e5, false);
  r.temp(j, p, g.temp_degC);
  r.num(j, "residual_dps", p, g.residual_dps, 0, 1e4, false);
  Vec3 v{};
  if (r.vec3(j, "nonorth_mrad", p, v, 100, false)) g.nonorth_mrad = v;
  if (r.vec3(j, "alignment_mrad", p, v, 200, false)) g.alignment_mrad = v;
  r.vec3(j, "nonorth_sigma_mrad", p, g.nonorth_sigma_mrad, 100, false);
  r.vec3(j, "alignment_sigma_mrad", p, g.alignment_sigma_mrad, 200, false);
  double n = 0;
  if (r.num(j, "plateaus", p, n, 0, 1e6, false)) {
    if (n != std::floor(n)) r.fail(p + ".plateaus", "expected a whole number, got " + fmt(n));
    g.plateaus = static_cast<int>(n);
  }
}

void readPoly(Reader& r, const Json& j, const char* key, const std::string& path, int order,
              double lim, std::array<std::vector<double>, 3>& c) {
  auto it = j.find(key);
  const std::string p = path + "." + key;
  if (it == j.end()) return;
  const std::string want = "expected 3 arrays (x, y, z) of " + std::to_string(order) +
                           " coefficients (order) in [-" + fmt(lim) + ", " + fmt(lim) + "]";
  if (!it->is_array() || it->size() != 3) return r.fail(p, want + ", got " + describe(*it));
  for (size_t k = 0; k < 3; ++k) {
    const Json& a = (*it)[k];
    const std::string pk = p + "[" + std::to_string(k) + "]";
    if (!a.is_array() || a.size() != size_t(order))
      return r.fail(pk, want + ", got " + describe(a));
    c[k].clear();
    for (size_t i = 0; i < a.size(); ++i) {
      if (!a[i].is_number() || !std::isfinite(a[i].get<double>()) ||
          std::abs(a[i].get<double>()) > lim)
        return r.fail(pk + "[" + std::to_string(i) + "]", want + ", got " + describe(a[i]));
      c[k].push_back(a[i].get<double>());
    }
  }
}

void readThermal(Reader& r, const Json& j, const std::string& p, ThermalCal& t) {
  if (!j.is_object()) return r.fail(p, "expected an object, got " + describe(j));
  r.keys(j, p,
         {"ref_degC", "order", "span_degC", "acc_mg", "gyr_dps", "acc_residual_mg",
          "gyr_residual_dps", "acc_sigma_mg", "gyr_sigma_dps"});
  r.num(j, "ref_degC", p, t.ref_degC, -60, 150, true);
  double order = 1;
  if (r.num(j, "order", p, order, 1, 3, true) && order != std::floor(order))
    r.fail(p + ".order", "expected 1, 2 or 3, got " + fmt(order));
  t.order = static_cast<int>(order);
  r.num(j, "span_degC", p, t.span_degC, 0, 300, false);
  if (r.failed()) return;
  if (!j.contains("acc_mg") && !j.contains("gyr_dps"))
    return r.fail(p, "expected acc_mg or gyr_dps (or both)");
  readPoly(r, j, "acc_mg", p, t.order, 1e3, t.acc_mg);
  readPoly(r, j, "gyr_dps", p, t.order, 10, t.gyr_dps);
  r.vec3(j, "acc_residual_mg", p, t.acc_residual_mg, 1e4, false);
  r.vec3(j, "gyr_residual_dps", p, t.gyr_residual_dps, 1e4, false);
  r.vec3(j, "acc_sigma_mg", p, t.acc_sigma_mg, 1e3, false);
  r.vec3(j, "gyr_sigma_dps", p, t.gyr_sigma_dps, 10, false);
}

void readReferences(Reader& r, const Json& j, const std::string& p, Calibration& c) {
  if (!j.is_object()) return r.fail(p, "expected an object, got " + describe(j));
  r.keys(j, p, {"stim300"});
  auto it = j.find("stim300");
  if (it == j.end() || r.failed()) return;
  const std::string q = p + ".stim300";
  if (!it->is_object()) return r.fail(q, "expected an object, got " + describe(*it));
  r.keys(*it, q,
         {"latency_ms", "latency_std_ms", "latency_min_ms", "latency_max_ms", "drift_ppm",
          "jitter_rms_ms", "datagrams", "gaps"});
  ReferenceTiming t;
  // The latency field is 16 bits of 1 us (TS1524): 0..65.535 ms.
  r.num(*it, "latency_ms", q, t.latency_ms, 0, 65.535, true);
  r.num(*it, "latency_std_ms", q, t.latency_std_ms, 0, 65.535, false);
  r.num(*it, "latency_min_ms", q, t.latency_min_ms, 0, 65.535, false);
  r.num(*it, "latency_max_ms", q, t.latency_max_ms, 0, 65.535, false);
  r.num(*it, "drift_ppm", q, t.drift_ppm, -1e6, 1e6, false);
  r.num(*it, "jitter_rms_ms", q, t.jitter_rms_ms, 0, 1e6, false);
  for (const char* key : {"datagrams", "gaps"}) {
    double n = 0;
    if (r.num(*it, key, q, n, 0, 2e9, false)) {
      if (n != std::floor(n)) r.fail(q + "." + key, "expected a whole number, got " + fmt(n));
      (std::string(key) == "datagrams" ? t.datagrams : t.gaps) = static_cast<int>(n);
    }
  }
  if (!r.failed()) c.stim300 = t;
}

bool validId(const std::string& s) {
  if (s.empty() || s.size() > 15) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'))
      return false;
  return true;
}

Json arr(const Vec3& v) { return Json::array({v[0], v[1], v[2]}); }

}  // namespace

double ThermalCal::eval(const std::vector<double>& c, double dT) {
  double p = 0, x = dT;
  for (double ck : c) {
    p += ck * x;
    x *= dT;
  }
  return p;
}

BoardCal& Calibration::board(const std::string& id) {
  for (auto& b : boards)
    if (b.id == id) return b;
  boards.push_back(BoardCal{});
  boards.back().id = id;
  return boards.back();
}

const BoardCal* Calibration::find(const std::string& id) const {
  for (const auto& b : boards)
    if (b.id == id) return &b;
  return nullptr;
}

void Calibration::merge(const Calibration& o) {
  if (!o.reference.empty()) reference = o.reference;
  if (!std::isnan(o.latitude_deg)) latitude_deg = o.latitude_deg;
  if (!std::isnan(o.gravity_mps2)) gravity_mps2 = o.gravity_mps2;
  if (!o.source.empty()) source = source.empty() ? o.source : source + "; " + o.source;
  for (const auto& ob : o.boards) {
    BoardCal& b = board(ob.id);
    if (ob.acc) b.acc = ob.acc;
    if (ob.gyr) b.gyr = ob.gyr;
    if (ob.alignment_mrad) {
      b.alignment_mrad = ob.alignment_mrad;
      b.alignment_residual_mrad = ob.alignment_residual_mrad;
      b.alignment_vectors = ob.alignment_vectors;
    }
    if (ob.mag_alignment_mrad) {
      b.mag_alignment_mrad = ob.mag_alignment_mrad;
      b.mag_alignment_residual_mrad = ob.mag_alignment_residual_mrad;
      b.mag_alignment_poses = ob.mag_alignment_poses;
    }
    if (ob.latency_ms) {
      b.latency_ms = ob.latency_ms;
      b.latency_sigma_ms = ob.latency_sigma_ms;
    }
    if (ob.thermal) b.thermal = ob.thermal;
  }
  if (o.stim300) stim300 = o.stim300;
}

Result<Calibration> parseCalibration(const std::string& text) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::exception& e) {  // parse_error, or out_of_range for 1e999
    std::string why = e.what();
    const size_t at = why.find("parse error ");
    why = at == std::string::npos ? why : why.substr(at + 12);
    if (why.size() > 200) why = why.substr(0, 200) + "...";
    return Error{"calibration: invalid JSON " + why};
  }
  Reader r;
  const std::string P = "calibration";
  if (!root.is_object()) return Error{P + ": expected an object, got " + describe(root)};
  r.keys(root, P,
         {"format", "version", "reference", "latitude_deg", "gravity_mps2", "source", "boards",
          "references"});
  if (auto it = root.find("format");
      it != root.end() && !(it->is_string() && it->get<std::string>() == "rimu-calibration"))
    r.fail(P + ".format", "expected \"rimu-calibration\", got " + describe(*it));
  double version = Calibration::kVersion;
  r.num(root, "version", P, version, 1, 1e6, true);
  if (!r.failed() && version != 1 && version != 2 && version != Calibration::kVersion)
    r.fail(P + ".version",
           "expected 1, 2 or " + std::to_string(Calibration::kVersion) + ", got " + fmt(version));
  Calibration c;
  for (const char* key : {"reference", "source"}) {
    auto it = root.find(key);
    if (it == root.end() || r.failed()) continue;
    if (!it->is_string()) {
      r.fail(P + "." + key, "expected a string, got " + describe(*it));
      continue;
    }
    (std::string(key) == "reference" ? c.reference : c.source) = it->get<std::string>();
  }
  r.num(root, "latitude_deg", P, c.latitude_deg, -90, 90, false);
  r.num(root, "gravity_mps2", P, c.gravity_mps2, 9.7, 9.9, false);
  if (auto it = root.find("references"); it != root.end() && !r.failed())
    readReferences(r, *it, P + ".references", c);
  if (r.failed()) return Error{r.error};
  auto bit = root.find("boards");
  if (bit == root.end()) return Error{P + ".boards: missing (expected an array of board objects)"};
  if (!bit->is_array() || bit->size() > size_t(kMaxBoards))
    return Error{P + ".boards: expected an array of at most " + std::to_string(kMaxBoards) +
                 " board objects, got " + describe(*bit)};
  std::set<std::string> ids;
  for (size_t i = 0; i < bit->size() && !r.failed(); ++i) {
    const Json& j = (*bit)[i];
    const std::string p = P + ".boards[" + std::to_string(i) + "]";
    if (!j.is_object()) return Error{p + ": expected an object, got " + describe(j)};
    r.keys(j, p,
           {"id", "acc", "gyr", "alignment_mrad", "alignment_residual_mrad", "alignment_vectors",
            "latency_ms", "latency_sigma_ms", "thermal", "mag_alignment_mrad",
            "mag_alignment_residual_mrad", "mag_alignment_poses"});
    if (r.failed()) break;
    BoardCal b;
    auto id = j.find("id");
    if (id == j.end() || !id->is_string() || !validId(id->get<std::string>()))
      return Error{p + ".id: expected 1-15 letters, digits or '_', got " +
                   (id == j.end() ? std::string("nothing") : describe(*id))};
    b.id = id->get<std::string>();
    if (!ids.insert(b.id).second) return Error{p + ".id: duplicate board id \"" + b.id + "\""};
    if (auto a = j.find("acc"); a != j.end()) readAcc(r, *a, p + ".acc", b.acc.emplace());
    if (auto g = j.find("gyr"); g != j.end()) readGyr(r, *g, p + ".gyr", b.gyr.emplace());
    Vec3 m{};
    if (r.vec3(j, "alignment_mrad", p, m, 200, false)) b.alignment_mrad = m;
    r.num(j, "alignment_residual_mrad", p, b.alignment_residual_mrad, 0, 1e4, false);
    double nv = 0;
    if (r.num(j, "alignment_vectors", p, nv, 0, 1e9, false)) {
      if (nv != std::floor(nv))
        r.fail(p + ".alignment_vectors", "expected a whole number, got " + fmt(nv));
      b.alignment_vectors = static_cast<int>(nv);
    }
    if (r.vec3(j, "mag_alignment_mrad", p, m, 200, false)) b.mag_alignment_mrad = m;
    r.num(j, "mag_alignment_residual_mrad", p, b.mag_alignment_residual_mrad, 0, 1e4, false);
    if (r.num(j, "mag_alignment_poses", p, nv, 0, 1e9, false)) {
      if (nv != std::floor(nv))
        r.fail(p + ".mag_alignment_poses", "expected a whole number, got " + fmt(nv));
      b.mag_alignment_poses = static_cast<int>(nv);
    }
    double lat = 0;
    if (r.num(j, "latency_ms", p, lat, -1000, 1000, false)) b.latency_ms = lat;
    r.num(j, "latency_sigma_ms", p, b.latency_sigma_ms, 0, 1000, false);
    if (auto t = j.find("thermal"); t != j.end())
      readThermal(r, *t, p + ".thermal", b.thermal.emplace());
    c.boards.push_back(std::move(b));
  }
  if (r.failed()) return Error{r.error};
  return c;
}

std::string toJson(const Calibration& c) {
  Json root;
  root["format"] = "rimu-calibration";
  root["version"] = Calibration::kVersion;
  if (!c.reference.empty()) root["reference"] = c.reference;
  if (!std::isnan(c.latitude_deg)) root["latitude_deg"] = c.latitude_deg;
  if (!std::isnan(c.gravity_mps2)) root["gravity_mps2"] = c.gravity_mps2;
  if (!c.source.empty()) root["source"] = c.source;
  if (c.stim300) {
    const ReferenceTiming& t = *c.stim300;
    Json o;
    o["latency_ms"] = t.latency_ms;
    o["latency_std_ms"] = t.latency_std_ms;
    o["latency_min_ms"] = t.latency_min_ms;
    o["latency_max_ms"] = t.latency_max_ms;
    o["drift_ppm"] = t.drift_ppm;
    o["jitter_rms_ms"] = t.jitter_rms_ms;
    o["datagrams"] = t.datagrams;
    o["gaps"] = t.gaps;
    root["references"]["stim300"] = o;
  }
  root["boards"] = Json::array();
  for (const auto& b : c.boards) {
    Json j;
    j["id"] = b.id;
    if (b.acc) {
      const AccCal& a = *b.acc;
      Json o;
      o["bias_mg"] = arr(a.bias_mg);
      o["scale_ppm"] = arr(a.scale_ppm);
      o["nonorth_mrad"] = arr(a.nonorth_mrad);
      o["bias_sigma_mg"] = arr(a.bias_sigma_mg);
      o["scale_sigma_ppm"] = arr(a.scale_sigma_ppm);
      o["nonorth_sigma_mrad"] = arr(a.nonorth_sigma_mrad);
      if (!std::isnan(a.temp_degC)) o["temp_degC"] = a.temp_degC;
      o["poses"] = a.poses;
      o["residual_mg"] = a.residual_mg;
      j["acc"] = o;
    }
    if (b.gyr) {
      const GyrCal& g = *b.gyr;
      Json o;
      o["bias_dps"] = arr(g.bias_dps);
      if (g.has_scale) o["scale_ppm"] = arr(g.scale_ppm);
      o["bias_sigma_dps"] = arr(g.bias_sigma_dps);
      if (g.has_scale) o["scale_sigma_ppm"] = arr(g.scale_sigma_ppm);
      if (!std::isnan(g.temp_degC)) o["temp_degC"] = g.temp_degC;
      o["residual_dps"] = g.residual_dps;
      if (g.nonorth_mrad) {
        o["nonorth_mrad"] = arr(*g.nonorth_mrad);
        o["nonorth_sigma_mrad"] = arr(g.nonorth_sigma_mrad);
      }
      if (g.alignment_mrad) {
        o["alignment_mrad"] = arr(*g.alignment_mrad);
        o["alignment_sigma_mrad"] = arr(g.alignment_sigma_mrad);
      }
      if (g.plateaus > 0) o["plateaus"] = g.plateaus;
      j["gyr"] = o;
    }
    if (b.alignment_mrad) {
      j["alignment_mrad"] = arr(*b.alignment_mrad);
      j["alignment_residual_mrad"] = b.alignment_residual_mrad;
      j["alignment_vectors"] = b.alignment_vectors;
    }
    if (b.mag_alignment_mrad) {
      j["mag_alignment_mrad"] = arr(*b.mag_alignment_mrad);
      j["mag_alignment_residual_mrad"] = b.mag_alignment_residual_mrad;
      j["mag_alignment_poses"] = b.mag_alignment_poses;
    }
    if (b.latency_ms) {
      j["latency_ms"] = *b.latency_ms;
      j["latency_sigma_ms"] = b.latency_sigma_ms;
    }
    if (b.thermal) {
      const ThermalCal& t = *b.thermal;
      Json o;
      o["ref_degC"] = t.ref_degC;
      o["order"] = t.order;
      o["span_degC"] = t.span_degC;
      auto poly = [&](const std::array<std::vector<double>, 3>& p) {
        Json a = Json::array();
        for (const auto& v : p) a.push_back(v);
        return a;
      };
      if (!t.acc_mg[0].empty()) o["acc_mg"] = poly(t.acc_mg);
      if (!t.gyr_dps[0].empty()) o["gyr_dps"] = poly(t.gyr_dps);
      o["acc_residual_mg"] = arr(t.acc_residual_mg);
      o["gyr_residual_dps"] = arr(t.gyr_residual_dps);
      o["acc_sigma_mg"] = arr(t.acc_sigma_mg);
      o["gyr_sigma_dps"] = arr(t.gyr_sigma_dps);
      j["thermal"] = o;
    }
    root["boards"].push_back(j);
  }
  return root.dump(2) + "\n";
}

std::string toCHeader(const Calibration& c) {
  std::string s =
      // No licence line: the file is the user's data, not RIMU's source (issue #17 item 8).
      "/* Board calibration generated by `rimu calibrate` (docs/calibration.md).\n"
      " * Per board: f = T diag(1/(1+s)) (y - b), T = [[1,-a0,a1],[0,1,-a2],[0,0,1]],\n"
      " * units as in the JSON (mg, ppm, mrad, deg/s, ms). */\n"
      "#ifndef RIMU_CALIBRATION_H\n#define RIMU_CALIBRATION_H\n\n"
      "typedef struct {\n  const char *id;\n  float acc_bias_mg[3], acc_scale_ppm[3], "
      "acc_nonorth_mrad[3];\n  float gyr_bias_dps[3], gyr_scale_ppm[3];\n  float "
      "alignment_mrad[3];\n  float latency_ms;\n  float temp_cal_degC;\n  float "
      "acc_mg_per_degC[3], gyr_dps_per_degC[3];\n} rimu_board_calibration;\n\n";
  s += "#define RIMU_CALIBRATION_BOARDS " + std::to_string(c.boards.size()) + "\n";
  s += "static const rimu_board_calibration rimu_calibration[" +
       std::to_string(c.boards.empty() ? 1 : c.boards.size()) + "] = {\n";
  // float literals that compile (a value without a fraction is "30.0f", not "30f")
  auto lit = [](double v) { return fusion::cFloatLiteral(static_cast<float>(v)); };
  auto f3 = [&](const Vec3& v) {
    return "{" + lit(v[0]) + ", " + lit(v[1]) + ", " + lit(v[2]) + "}";
  };
  for (const auto& b : c.boards) {
    const AccCal a = b.acc.value_or(AccCal{});
    const GyrCal g = b.gyr.value_or(GyrCal{});
    Vec3 ta{}, tg{};
    if (b.thermal)
      for (int k = 0; k < 3; ++k) {
        if (!b.thermal->acc_mg[size_t(k)].empty()) ta[size_t(k)] = b.thermal->acc_mg[size_t(k)][0];
        if (!b.thermal->gyr_dps[size_t(k)].empty())
          tg[size_t(k)] = b.thermal->gyr_dps[size_t(k)][0];
      }
    const std::string lat_temp = lit(b.latency_ms.value_or(0.0)) + ", " +
                                 lit(std::isnan(a.temp_degC) ? 25.0 : a.temp_degC);
    s += "  {\"" + b.id + "\", " + f3(a.bias_mg) + ", " + f3(a.scale_ppm) + ", " +
         f3(a.nonorth_mrad) + ", " + f3(g.bias_dps) + ", " + f3(g.scale_ppm) + ", " +
         f3(b.alignment_mrad.value_or(Vec3{})) + ", " + lat_temp + ", " + f3(ta) + ", " + f3(tg) +
         "},\n";
  }
  if (c.boards.empty()) s += "  {0}\n";
  s += "};\n\n#endif /* RIMU_CALIBRATION_H */\n";
  return s;
}

Eigen::Matrix3d expRotation(const Eigen::Vector3d& v) {
  const double a = v.norm();
  if (a < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, v / a).toRotationMatrix();
}

Eigen::Vector3d logRotation(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

BoardCorrection correctionFor(const BoardCal& c, const Eigen::Matrix3d& R_nom,
                              const Eigen::Matrix3d& R_bm) {
  BoardCorrection k = correctionFor(c, R_nom);
  if (c.mag_alignment_mrad) {
    const Vec3& m = *c.mag_alignment_mrad;
    k.mag = true;
    k.active = true;
    // R_bm may be improper (det -1): R_bm^T = R_bm^-1 still, and the product is a rotation.
    k.mag_M = R_bm.transpose() * expRotation(Eigen::Vector3d(m[0], m[1], m[2]) * 1e-3) * R_bm;
  }
  return k;
}

BoardCorrection correctionFor(const BoardCal& c, const Eigen::Matrix3d& R_nom) {
  BoardCorrection k;
  k.active = c.acc || c.gyr || c.alignment_mrad || c.thermal || c.latency_ms;
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  if (c.alignment_mrad) {
    const Vec3& m = *c.alignment_mrad;
    rot = R_nom.transpose() * expRotation(Eigen::Vector3d(m[0], m[1], m[2]) * 1e-3) * R_nom;
  }
  Eigen::Matrix3d rotG = rot;
  if (c.gyr && c.gyr->alignment_mrad) {
    const Vec3& m = *c.gyr->alignment_mrad;
    rotG = R_nom.transpose() * expRotation(Eigen::Vector3d(m[0], m[1], m[2]) * 1e-3) * R_nom;
  }
  Eigen::Matrix3d Ta = Eigen::Matrix3d::Identity(), Sa = Eigen::Matrix3d::Identity(),
                  Sg = Eigen::Matrix3d::Identity(), Tg = Eigen::Matrix3d::Identity();
  if (c.acc) {
    const AccCal& a = *c.acc;
    Ta << 1, -a.nonorth_mrad[0] * 1e-3, a.nonorth_mrad[1] * 1e-3, 0, 1, -a.nonorth_mrad[2] * 1e-3,
        0, 0, 1;
    for (int i = 0; i < 3; ++i) {
      Sa(i, i) = 1.0 / (1.0 + 1e-6 * a.scale_ppm[size_t(i)]);
      k.acc_b[i] = a.bias_mg[size_t(i)] * 1e-3 * kG0;
    }
    k.acc_Tcal = a.temp_degC;
  }
  if (c.gyr) {
    const GyrCal& g = *c.gyr;
    for (int i = 0; i < 3; ++i) {
      Sg(i, i) = 1.0 / (1.0 + 1e-6 * g.scale_ppm[size_t(i)]);
      k.gyr_b[i] = g.bias_dps[size_t(i)] * kDeg;
    }
    k.gyr_Tcal = g.temp_degC;
    if (g.nonorth_mrad) {
      const Vec3& a = *g.nonorth_mrad;
      Tg << 1, -a[0] * 1e-3, a[1] * 1e-3, 0, 1, -a[2] * 1e-3, 0, 0, 1;
    }
  }
  k.acc_M = rot * Ta * Sa;
  k.gyr_M = rotG * Tg * Sg;
  if (c.latency_ms) k.latency_s = *c.latency_ms * 1e-3;
  if (c.thermal) {
    k.thermal = true;
    k.th = *c.thermal;
  }
  return k;
}

void apply(const BoardCorrection& c, BoardSample& s) {
  if (!c.active) return;
  Eigen::Vector3d ba = c.acc_b, bg = c.gyr_b;
  if (c.thermal && std::isfinite(s.temp_degC)) {
    // b(T) = b + p(T) - p(T_cal); T_cal unknown: the thermal model's reference.
    const double dT = s.temp_degC - c.th.ref_degC;
    const double dA = (std::isnan(c.acc_Tcal) ? c.th.ref_degC : c.acc_Tcal) - c.th.ref_degC;
    const double dG = (std::isnan(c.gyr_Tcal) ? c.th.ref_degC : c.gyr_Tcal) - c.th.ref_degC;
    for (int k = 0; k < 3; ++k) {
      const auto& pa = c.th.acc_mg[size_t(k)];
      const auto& pg = c.th.gyr_dps[size_t(k)];
      if (!pa.empty()) ba[k] += (ThermalCal::eval(pa, dT) - ThermalCal::eval(pa, dA)) * 1e-3 * kG0;
      if (!pg.empty()) bg[k] += (ThermalCal::eval(pg, dT) - ThermalCal::eval(pg, dG)) * kDeg;
    }
  }
  auto fix = [](const Eigen::Matrix3d& M, const Eigen::Vector3d& b, Vec3& v) {
    if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]))) return;
    const Eigen::Vector3d out = M * (Eigen::Vector3d(v[0], v[1], v[2]) - b);
    v = {out[0], out[1], out[2]};
  };
  fix(c.acc_M, ba, s.acc_mps2);
  fix(c.gyr_M, bg, s.gyr_radps);
  if (c.mag) fix(c.mag_M, Eigen::Vector3d::Zero(), s.mag_uT);
}

Applier::Applier(const Calibration& c, const std::vector<std::string>& ids,
                 const std::vector<Eigen::Matrix3d>& R_nom, FrameSink* out)
    : out_(out) {
  for (size_t b = 0; b < ids.size(); ++b) {
    const BoardCal* bc = c.find(ids[b]);
    corr_.push_back(bc && b < R_nom.size() ? correctionFor(*bc, R_nom[b]) : BoardCorrection{});
  }
  setupLatency();
}

Applier::Applier(const Calibration& c, const fusion::Mounting& m, FrameSink* out) : out_(out) {
  for (const auto& bm : m.boards) {
    const BoardCal* bc = c.find(bm.id);
    corr_.push_back(bc ? correctionFor(*bc, bm.R_bs, bm.R_bm) : BoardCorrection{});
  }
  setupLatency();
}

Applier::Applier(const Calibration& c, const fusion::Mounting& m, FrameSink* out, NoLatency)
    : Applier(c, m, out) {
  shift_ = false;
  lead_s_ = lag_s_ = 0;
}

void Applier::setupLatency() {
  for (const auto& k : corr_) {
    if (!k.active || k.latency_s == 0) continue;
    shift_ = true;
    lead_s_ = std::max(lead_s_, k.latency_s);
    lag_s_ = std::max(lag_s_, -k.latency_s);
  }
}

int Applier::calibratedBoards() const {
  int n = 0;
  for (const auto& c : corr_) n += c.active ? 1 : 0;
  return n;
}

void Applier::emitOther(const Other& o) {
  std::visit(
      [this](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, DeviceInfo>) out_->onDeviceInfo(v);
        if constexpr (std::is_same_v<T, StimSample>) out_->onStimSample(v);
        if constexpr (std::is_same_v<T, AhrsSample>) out_->onAhrsSample(v);
        if constexpr (std::is_same_v<T, ImuSample>) out_->onImuSample(v);
        if constexpr (std::is_same_v<T, Ack>) out_->onAck(v);
        if constexpr (std::is_same_v<T, DeviceEvent>) out_->onEvent(v);
        if constexpr (std::is_same_v<T, FusedSample>) out_->onFusedSample(v);
      },
      o);
}

void Applier::onSensorFrame(const SensorFrame& f) {
  work_ = f;
  const int n = std::min(f.n_boards, static_cast<int>(corr_.size()));
  for (int b = 0; b < n; ++b) apply(corr_[size_t(b)], work_.boards[size_t(b)]);
  if (!shift_) return out_->onSensorFrame(work_);
  if (!win_.empty()) {
    const double step = f.t_s - win_.back().t_s;
    if (step > 0 && (dt_ == 0 || step < dt_)) dt_ = step;
  }
  win_.push_back(work_);
  ++received_;
  ++held_;
  release(false);
}

void Applier::finish() { release(true); }

// Emits the held frames whose shifted values are available (all of them at
// the end), each after the other frames that came before it, and drops the
// frames no later frame can need.
void Applier::release(bool all) {
  constexpr size_t kMaxHeld = 4096;  // bound: a stream whose time stops moving
  constexpr double kEps = 1e-9;
  while (held_ > 0) {
    const size_t k = emitted_ - base_;  // the next frame to emit, in win_
    if (!all && win_.back().t_s < win_[k].t_s + lead_s_ - kEps && held_ < kMaxHeld) break;
    while (!others_.empty() && others_.front().first <= emitted_) {
      emitOther(others_.front().second);
      others_.pop_front();
    }
    emitFrame(k);
    ++emitted_;
    --held_;
  }
  if (held_ == 0)
    while (!others_.empty()) {
      emitOther(others_.front().second);
      others_.pop_front();
    }
  // Drop the emitted frames that no later frame can read: older than the next
  // frame to emit minus the largest negative latency and a bracket.
  if (win_.empty()) return;
  const double ref = emitted_ < received_ ? win_[emitted_ - base_].t_s : win_.back().t_s;
  while (base_ < emitted_ &&
         (win_.front().t_s < ref - lag_s_ - 2 * dt_ - kEps || win_.size() > kMaxHeld)) {
    win_.pop_front();
    ++base_;
  }
}

void Applier::emitFrame(size_t k) {
  SensorFrame out = win_[k];
  const double t = out.t_s;
  const int n = std::min(out.n_boards, static_cast<int>(corr_.size()));
  const double maxGap = dt_ > 0 ? 1.5 * dt_ : 0;
  for (int b = 0; b < n; ++b) {
    const double L = corr_[size_t(b)].latency_s;
    if (L == 0 || !corr_[size_t(b)].active || maxGap == 0) continue;
    const double target = t + L;
    // The two frames around `target` (frame stamps increase along win_).
    size_t j = k;
    if (L > 0) {
      while (j + 1 < win_.size() && win_[j + 1].t_s <= target) ++j;
    } else {
      while (j > 0 && win_[j].t_s > target) --j;
    }
    // A latency of whole frame steps lands on a frame: that frame, even when
    // it is the newest held (release() lets a frame out as soon as the frame
    // at t + L is in, so there is no later one to bracket it with).
    const bool exact = std::abs(win_[j].t_s - target) <= 1e-9;
    if (!exact && (j + 1 >= win_.size() || win_[j].t_s > target)) continue;
    const SensorFrame& a = win_[j];
    const SensorFrame& c = exact ? a : win_[j + 1];
    const double span = c.t_s - a.t_s;
    if (!exact && (!(span > 0) || span > maxGap)) continue;
    if (b >= a.n_boards || b >= c.n_boards) continue;
    const BoardSample& sa = a.boards[size_t(b)];
    const BoardSample& sc = c.boards[size_t(b)];
    if (sa.has(kBoardError) || sc.has(kBoardError)) continue;
    const double w = exact ? 0.0 : (target - a.t_s) / span;
    BoardSample& o = out.boards[size_t(b)];
    for (size_t ax = 0; ax < 3; ++ax) {
      o.gyr_radps[ax] = (1 - w) * sa.gyr_radps[ax] + w * sc.gyr_radps[ax];
      o.acc_mps2[ax] = (1 - w) * sa.acc_mps2[ax] + w * sc.acc_mps2[ax];
    }
  }
  out_->onSensorFrame(out);
}

}  // namespace rimu::calib
