// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/SimConfig.h"

#include "common/JsonDescribe.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "model/Cube.h"
#include "protocol/Stim300.h"

namespace rimu::sim {

using Json = nlohmann::ordered_json;

double gyrMdpsPerLsb(int fs) {
  // LSM6DSM (hardware.md 2.1, ST lsm6dsm_reg.h)
  switch (fs) {
    case 125:
      return 4.375;
    case 250:
      return 8.75;
    case 500:
      return 17.5;
    case 1000:
      return 35;
    case 2000:
      return 70;
    default:
      return 0;
  }
}

double accMgPerLsb(int fs) {
  switch (fs) {
    case 2:
      return 0.061;
    case 4:
      return 0.122;
    case 8:
      return 0.244;
    case 16:
      return 0.488;
    default:
      return 0;
  }
}

// ---------------------------------------------------------------------------
// Defaults

namespace {

// prefix + n (built by appending: gcc 12 warns falsely on "literal" + string).
std::string numbered(const char* prefix, size_t n) {
  std::string s(prefix);
  s += std::to_string(n);
  return s;
}

Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}

struct Levels {
  Vec3 arw, bi, rrw, vrw, abi, arrw;
  Vec3 gbias, abias, gscale, ascale, mis, gtc, atc, gstc, astc;
  double toff;
};

// Fixed levels of the six default boards: around the LSM6DSM datasheet
// (gyro ~3.8 mdps/sqrt(Hz) = 0.23 deg/sqrt(h); hardware.md 2.1) and the paper's
// Tables 1-2 (gyro ARW 0.11-0.12 deg/sqrt(h), BI 1.8-3.1 deg/h; acc VRW
// 0.01-0.02 m/s/sqrt(h), BI 0.02-0.03 mg), spread the way boards of one batch
// differ. RRW = 0.3 x BI per sqrt(h), so the Allan curves turn up after ~15 h.
const Levels kBoardLevels[6] = {
    {{0.11, 0.12, 0.13},
     {3.1, 3.4, 2.6},
     {0.93, 1.02, 0.78},
     {0.012, 0.018, 0.011},
     {0.021, 0.022, 0.031},
     {6.2e-05, 6.5e-05, 9.1e-05},
     {0.35, -0.21, 0.12},
     {18, -25, 31},
     {1200, -800, 2100},
     {-1500, 900, 2500},
     {2.1, -1.4, 3.0},
     {0.002, -0.0015, 0.001},
     {0.12, -0.08, 0.15},
     {60, 45, -30},
     {-40, 25, 55},
     14.0},
    {{0.16, 0.15, 0.18},
     {4.2, 5.0, 3.8},
     {1.26, 1.5, 1.14},
     {0.021, 0.024, 0.019},
     {0.035, 0.040, 0.033},
     {1.0e-04, 1.2e-04, 9.7e-05},
     {-0.42, 0.18, 0.27},
     {-32, 14, -22},
     {-2300, 1500, 600},
     {2200, -1800, 700},
     {-3.2, 2.5, -1.1},
     {-0.003, 0.0025, 0.0012},
     {-0.1, 0.14, 0.09},
     {-55, 70, 40},
     {35, -60, 20},
     13.6},
    {{0.21, 0.19, 0.23},
     {6.5, 5.8, 7.2},
     {1.95, 1.74, 2.16},
     {0.033, 0.029, 0.036},
     {0.052, 0.060, 0.047},
     {1.5e-04, 1.8e-04, 1.4e-04},
     {0.15, 0.44, -0.33},
     {27, -36, 12},
     {900, 3100, -1700},
     {-700, 2600, -2100},
     {1.6, 3.8, -2.7},
     {0.0018, 0.0035, -0.002},
     {0.16, -0.11, 0.07},
     {80, -35, 65},
     {-25, 45, -70},
     14.4},
    {{0.13, 0.14, 0.12},
     {2.2, 2.5, 2.0},
     {0.66, 0.75, 0.6},
     {0.015, 0.014, 0.017},
     {0.024, 0.027, 0.020},
     {7.1e-05, 7.9e-05, 5.9e-05},
     {-0.28, -0.37, 0.21},
     {-15, 29, -38},
     {-1100, -2500, 1900},
     {1300, 500, -2900},
     {-2.4, -0.9, 4.1},
     {-0.0012, -0.0028, 0.0022},
     {-0.13, 0.06, -0.12},
     {-40, 55, -75},
     {50, -30, 40},
     13.8},
    {{0.27, 0.29, 0.25},
     {9.1, 8.4, 9.8},
     {2.73, 2.52, 2.94},
     {0.045, 0.048, 0.041},
     {0.088, 0.095, 0.081},
     {2.6e-04, 2.8e-04, 2.4e-04},
     {0.48, -0.12, -0.4},
     {36, 21, -17},
     {2700, -1300, -2200},
     {-2400, -1200, 1600},
     {3.5, -2.8, 1.9},
     {0.004, -0.001, -0.0032},
     {0.18, 0.1, -0.16},
     {90, -60, 50},
     {-65, 75, -35},
     14.9},
    {{0.18, 0.17, 0.20},
     {3.9, 4.4, 5.1},
     {1.17, 1.32, 1.53},
     {0.026, 0.023, 0.030},
     {0.041, 0.038, 0.045},
     {1.2e-04, 1.1e-04, 1.3e-04},
     {-0.19, 0.31, 0.38},
     {-24, -33, 26},
     {-600, 2000, -2800},
     {1900, -2300, -400},
     {-1.8, 1.2, -3.6},
     {-0.0022, 0.0014, 0.0026},
     {0.09, -0.15, 0.11},
     {-70, 30, 85},
     {45, -50, -60},
     14.2},
};

}  // namespace

Result<BoardConfig> typicalBoard(const std::string& face) {
  const model::CubeFace* f = model::cubeFace(face);
  if (f || face == "none") {
    BoardConfig b;
    b.face = f ? f->name : "none";
    b.rotation = kIdentity3;
    if (f)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) b.rotation[size_t(r)][size_t(c)] = f->R_bs[r][c];
    Mat3 swap{};  // the SensorTile's magnetometer axes (det -1)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) swap[size_t(r)][size_t(c)] = model::kSensorTileMagSwap[r][c];
    b.mag_rotation = mul(b.rotation, swap);
    for (int k = 0; k < 3; ++k)
      b.position_m[size_t(k)] = f ? model::kBoardOffset_m * f->normal[k] : 0.0;
    b.gyr.arw = {0.2, 0.2, 0.2};
    b.gyr.bi = {5, 5, 5};
    b.gyr.rrw = {1.5, 1.5, 1.5};
    b.acc.vrw = {0.03, 0.03, 0.03};
    b.acc.bi = {0.05, 0.05, 0.05};
    b.acc.rrw = {1.5e-4, 1.5e-4, 1.5e-4};
    b.mag.noise_uT = {0.3, 0.3, 0.3};  // LSM303AGR RMS noise ~3 mgauss (hardware.md 2.2)
    b.temp.offset_degC = 14;           // paper Fig. 9: ~39 degC at 25 degC ambient
    b.temp.noise_degC = 0.02;
    return b;
  }
  return Error{"expected one of +X, -X, +Y, -Y, +Z, -Z, none, got \"" + face + "\""};
}

SimConfig defaultConfig() {
  SimConfig c;
  for (int i = 0; i < 6; ++i) {
    BoardConfig b = typicalBoard(model::kCubeFaces[i].name).value();
    const Levels& l = kBoardLevels[i];
    b.id = numbered("b", static_cast<size_t>(i) + 1);
    b.serial = numbered("SIM-B", static_cast<size_t>(i) + 1);
    b.gyr.arw = l.arw;
    b.gyr.bi = l.bi;
    b.gyr.rrw = l.rrw;
    b.acc.vrw = l.vrw;
    b.acc.bi = l.abi;
    b.acc.rrw = l.arrw;
    b.gyr.bias = l.gbias;
    b.acc.bias = l.abias;
    b.gyr.scale_ppm = l.gscale;
    b.acc.scale_ppm = l.ascale;
    b.misalignment_mrad = l.mis;
    b.gyr.bias_per_degC = l.gtc;
    b.acc.bias_per_degC = l.atc;
    b.gyr.scale_ppm_per_degC = l.gstc;
    b.acc.scale_ppm_per_degC = l.astc;
    b.temp.offset_degC = l.toff;
    c.boards.push_back(b);
  }
  return c;
}

// ---------------------------------------------------------------------------
// One description of every key, walked by the reader and by the writer.

namespace {

std::string fmtNum(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string describe(const Json& j) { return describeJson(j); }

enum class VecKind { Any, NonNeg };

// Reads a JSON tree onto a configuration; the first error wins.
class Reader {
 public:
  explicit Reader(const Json& root) { stack_.push_back({&root, "", {}}); }
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  void fail(const std::string& path, const std::string& why) {
    if (error_.empty())
      error_ = oneLine((path.empty() ? std::string("config") : path) + ": " + why);
  }
  std::string path(const char* key) const {
    const std::string& p = stack_.back().path;
    return p.empty() ? std::string(key) : p + "." + key;
  }

  void section(const char* key, const std::function<void()>& body) {
    const Json* j = find(key);
    if (!j || failed()) return;
    if (!j->is_object()) return fail(path(key), "expected an object, got " + describe(*j));
    stack_.push_back({j, path(key), {}});
    body();
    finishObject();
    stack_.pop_back();
  }
  void num(const char* key, double& v, double lo, double hi) {
    const Json* j = find(key);
    if (!j || failed()) return;
    if (!j->is_number() || !std::isfinite(j->get<double>()) || j->get<double>() < lo ||
        j->get<double>() > hi)
      return fail(path(key), "expected a number in [" + fmtNum(lo) + ", " + fmtNum(hi) + "], got " +
                                 describe(*j));
    v = j->get<double>();
  }
  void integer(const char* key, int& v, const std::vector<int>& allowed) {
    const Json* j = find(key);
    if (!j || failed()) return;
    bool ok = j->is_number_integer();
    if (ok) ok = std::find(allowed.begin(), allowed.end(), j->get<int64_t>()) != allowed.end();
    if (!ok) {
      std::string list;
      for (int a : allowed) list += (list.empty() ? "" : ", ") + std::to_string(a);
      return fail(path(key), "expected one of " + list + ", got " + describe(*j));
    }
    v = j->get<int>();
  }
  void intRange(const char* key, int& v, int lo, int hi) {
    const Json* j = find(key);
    if (!j || failed()) return;
    if (!j->is_number_integer() || j->get<int64_t>() < lo || j->get<int64_t>() > hi)
      return fail(path(key), "expected an integer in [" + std::to_string(lo) + ", " +
                                 std::to_string(hi) + "], got " + describe(*j));
    v = j->get<int>();
  }
  void boolean(const char* key, bool& v) {
    const Json* j = find(key);
    if (!j || failed()) return;
    if (!j->is_boolean()) return fail(path(key), "expected true or false, got " + describe(*j));
    v = j->get<bool>();
  }
  void str(const char* key, std::string& v, size_t max_len, bool ident) {
    const Json* j = find(key);
    if (!j || failed()) return;
    const char* what = ident ? "expected a string of 1-15 letters, digits or '_'"
                             : "expected a string of at most 15 printable ASCII characters";
    if (!j->is_string()) return fail(path(key), std::string(what) + ", got " + describe(*j));
    const std::string s = j->get<std::string>();
    bool ok = s.size() <= max_len && (!ident || !s.empty());
    for (unsigned char ch : s) {
      if (ident ? !(std::isalnum(ch) || ch == '_') : (ch < 0x20 || ch > 0x7E)) ok = false;
    }
    if (!ok) return fail(path(key), std::string(what) + ", got " + describe(*j));
    v = s;
  }
  void vec3(const char* key, Vec3& v, VecKind kind) {
    const Json* j = find(key);
    if (!j || failed()) return;
    const std::string what = kind == VecKind::NonNeg ? "expected an array of 3 non-negative numbers"
                                                     : "expected an array of 3 numbers";
    if (!j->is_array()) return fail(path(key), what + ", got " + describe(*j));
    if (j->size() != 3)
      return fail(path(key), what + ", got " + std::to_string(j->size()) + " elements");
    Vec3 out{};
    for (size_t i = 0; i < 3; ++i) {
      const Json& e = (*j)[i];
      if (!e.is_number() || !std::isfinite(e.get<double>()) ||
          (kind == VecKind::NonNeg && e.get<double>() < 0))
        return fail(path(key), what + ", got " + describe(e) + " at index " + std::to_string(i));
      out[i] = e.get<double>();
    }
    v = out;
  }
  void mat3(const char* key, Mat3& m) {
    const Json* j = find(key);
    if (!j || failed()) return;
    const std::string what = "expected a 3x3 matrix (an array of 3 rows of 3 numbers)";
    if (!j->is_array() || j->size() != 3) return fail(path(key), what + ", got " + describe(*j));
    Mat3 out{};
    for (size_t r = 0; r < 3; ++r) {
      const Json& row = (*j)[r];
      if (!row.is_array() || row.size() != 3)
        return fail(path(key), what + ", got " + describe(row) + " as row " + std::to_string(r));
      for (size_t c = 0; c < 3; ++c) {
        const Json& e = row[c];
        if (!e.is_number() || !std::isfinite(e.get<double>()))
          return fail(path(key), what + ", got " + describe(e) + " at [" + std::to_string(r) +
                                     "][" + std::to_string(c) + "]");
        out[r][c] = e.get<double>();
      }
    }
    m = out;
  }
  void hexByte(const char* key, int& v) {
    const Json* j = find(key);
    if (!j || failed()) return;
    int value = -1;
    if (j->is_string()) {
      const std::string s = j->get<std::string>();
      if (s.size() == 4 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X') &&
          std::isxdigit(static_cast<unsigned char>(s[2])) &&
          std::isxdigit(static_cast<unsigned char>(s[3])))
        value = static_cast<int>(std::stoi(s.substr(2), nullptr, 16));
    }
    if (value < 0 || !stim300::layoutFor(static_cast<uint8_t>(value)).valid ||
        !stim300::layoutFor(static_cast<uint8_t>(value)).acc)
      return fail(path(key),
                  "expected a STIM300 normal-mode datagram id with accelerometers as a string "
                  "like \"0xA7\", got " +
                      describe(*j));
    v = value;
  }
  // boards: replaces the default list.
  void boards(const char* key, std::vector<BoardConfig>& out,
              const std::function<void(BoardConfig&)>& body) {
    const Json* j = find(key);
    if (!j || failed()) return;
    if (!j->is_array() || j->empty() || j->size() > kMaxBoards)
      return fail(path(key), "expected an array of 1.." + std::to_string(kMaxBoards) +
                                 " board objects, got " + describe(*j));
    std::vector<BoardConfig> list;
    for (size_t i = 0; i < j->size() && !failed(); ++i) {
      const Json& e = (*j)[i];
      const std::string p = path(key) + "[" + std::to_string(i) + "]";
      if (!e.is_object()) return fail(p, "expected an object, got " + describe(e));
      std::string face = "none";
      if (e.contains("face")) {
        if (!e["face"].is_string())
          return fail(p + ".face",
                      "expected one of +X, -X, +Y, -Y, +Z, -Z, none, got " + describe(e["face"]));
        face = e["face"].get<std::string>();
      }
      auto b = typicalBoard(face);
      if (!b) return fail(p + ".face", b.error().message);
      b->id = numbered("b", i + 1);
      b->serial = numbered("SIM-B", i + 1);
      stack_.push_back({&e, p, {"face"}});
      body(*b);
      finishObject();
      stack_.pop_back();
      list.push_back(*b);
    }
    if (!failed()) out = std::move(list);
  }

 private:
  struct Frame {
    const Json* j;
    std::string path;
    std::set<std::string> seen;
  };
  const Json* find(const char* key) {
    Frame& f = stack_.back();
    f.seen.insert(key);
    auto it = f.j->find(key);
    return it == f.j->end() ? nullptr : &*it;
  }
  void finishObject() {
    if (failed()) return;
    const Frame& f = stack_.back();
    for (auto it = f.j->begin(); it != f.j->end(); ++it)
      if (!f.seen.count(it.key()))
        return fail(f.path.empty() ? it.key() : f.path + "." + it.key(),
                    "unknown key (see docs/sim-config.md)");
  }
  std::vector<Frame> stack_;
  std::string error_;
};

// Writes a configuration as JSON.
class Writer {
 public:
  Json root = Json::object();
  Writer() { stack_.push_back(&root); }
  void section(const char* key, const std::function<void()>& body) {
    Json& j = (*stack_.back())[key] = Json::object();
    stack_.push_back(&j);
    body();
    stack_.pop_back();
  }
  void num(const char* key, double& v, double, double) { (*stack_.back())[key] = v; }
  void integer(const char* key, int& v, const std::vector<int>&) { (*stack_.back())[key] = v; }
  void intRange(const char* key, int& v, int, int) { (*stack_.back())[key] = v; }
  void boolean(const char* key, bool& v) { (*stack_.back())[key] = v; }
  void str(const char* key, std::string& v, size_t, bool) { (*stack_.back())[key] = v; }
  void vec3(const char* key, Vec3& v, VecKind) {
    (*stack_.back())[key] = Json::array({v[0], v[1], v[2]});
  }
  void mat3(const char* key, Mat3& m) {
    Json a = Json::array();
    for (const auto& r : m) a.push_back(Json::array({r[0], r[1], r[2]}));
    (*stack_.back())[key] = a;
  }
  void hexByte(const char* key, int& v) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "0x%02X", v & 0xFF);
    (*stack_.back())[key] = buf;
  }
  void boards(const char* key, std::vector<BoardConfig>& list,
              const std::function<void(BoardConfig&)>& body) {
    Json& arr = (*stack_.back())[key] = Json::array();
    for (auto& b : list) {
      Json e = Json::object();
      e["face"] = b.face;  // first: the reader needs it before the rest
      stack_.push_back(&e);
      body(b);
      stack_.pop_back();
      arr.push_back(std::move(e));
    }
  }

 private:
  std::vector<Json*> stack_;
};

constexpr double kBig = 1e9;

template <class V>
void walk(V& v, SimConfig& c) {
  v.section("device", [&] {
    v.str("firmware_version", c.device.firmware_version, 15, false);
    v.str("firmware_build", c.device.firmware_build, 15, false);
    v.str("serial", c.device.serial, 15, false);
  });
  v.section("sensors", [&] {
    v.integer("gyr_fs_dps", c.sensors.gyr_fs_dps, {125, 250, 500, 1000, 2000});
    v.integer("acc_fs_g", c.sensors.acc_fs_g, {2, 4, 8, 16});
    v.num("mag_rate_hz", c.sensors.mag_rate_hz, 1, 255);
    v.num("temp_rate_hz", c.sensors.temp_rate_hz, 1, 255);
    v.intRange("filter_code", c.sensors.filter_code, 0, 255);
    v.section("filter_chain", [&] {
      v.boolean("enabled", c.sensors.filters);
      v.num("odr_hz", c.sensors.odr_hz, 12.5, 6664);
      v.integer("acc_lpf2_div", c.sensors.acc_lpf2_div, {0, 9, 50, 100, 400});
    });
  });
  v.section("temperature", [&] {
    v.num("ambient_degC", c.temperature.ambient_degC, -40, 85);
    v.section("warmup", [&] {
      v.num("amplitude_degC", c.temperature.warmup_amplitude_degC, -50, 50);
      v.num("tau_s", c.temperature.warmup_tau_s, 1e-3, 1e6);
    });
    v.section("sweep", [&] {
      v.num("amplitude_degC", c.temperature.sweep_amplitude_degC, -50, 50);
      v.num("period_s", c.temperature.sweep_period_s, 1, 1e6);
    });
  });
  v.section("earth", [&] {
    v.num("latitude_deg", c.earth.latitude_deg, -90, 90);
    v.num("height_m", c.earth.height_m, -1000, 20000);
    v.num("field_uT", c.earth.field_uT, 0, 100);
    v.num("inclination_deg", c.earth.inclination_deg, -90, 90);
    v.num("declination_deg", c.earth.declination_deg, -180, 180);
  });
  v.boards("boards", c.boards, [&](BoardConfig& b) {
    v.str("id", b.id, 15, true);
    v.str("serial", b.serial, 15, false);
    v.mat3("rotation", b.rotation);
    v.vec3("position_m", b.position_m, VecKind::Any);
    v.mat3("mag_rotation", b.mag_rotation);
    v.vec3("misalignment_mrad", b.misalignment_mrad, VecKind::Any);
    v.num("latency_ms", b.latency_ms, 0, 100);
    v.section("gyr", [&] {
      v.vec3("arw", b.gyr.arw, VecKind::NonNeg);
      v.vec3("bi", b.gyr.bi, VecKind::NonNeg);
      v.vec3("rrw", b.gyr.rrw, VecKind::NonNeg);
      v.vec3("bias", b.gyr.bias, VecKind::Any);
      v.vec3("scale_ppm", b.gyr.scale_ppm, VecKind::Any);
      v.vec3("bias_per_degC", b.gyr.bias_per_degC, VecKind::Any);
      v.vec3("scale_ppm_per_degC", b.gyr.scale_ppm_per_degC, VecKind::Any);
      v.vec3("nonorth_mrad", b.gyr.nonorth_mrad, VecKind::Any);
    });
    v.section("acc", [&] {
      v.vec3("vrw", b.acc.vrw, VecKind::NonNeg);
      v.vec3("bi", b.acc.bi, VecKind::NonNeg);
      v.vec3("rrw", b.acc.rrw, VecKind::NonNeg);
      v.vec3("bias", b.acc.bias, VecKind::Any);
      v.vec3("scale_ppm", b.acc.scale_ppm, VecKind::Any);
      v.vec3("bias_per_degC", b.acc.bias_per_degC, VecKind::Any);
      v.vec3("scale_ppm_per_degC", b.acc.scale_ppm_per_degC, VecKind::Any);
      v.vec3("nonorth_mrad", b.acc.nonorth_mrad, VecKind::Any);
    });
    v.section("mag", [&] {
      v.vec3("hard_iron_uT", b.mag.hard_iron_uT, VecKind::Any);
      v.mat3("soft_iron", b.mag.soft_iron);
      v.vec3("noise_uT", b.mag.noise_uT, VecKind::NonNeg);
    });
    v.section("temp", [&] {
      v.num("offset_degC", b.temp.offset_degC, -50, 50);
      v.num("noise_degC", b.temp.noise_degC, 0, 10);
    });
  });
  v.section("stim300", [&] {
    v.boolean("enabled", c.stim300.enabled);
    v.section("gyr", [&] {
      v.num("arw", c.stim300.gyr_arw, 0, kBig);
      v.num("bi", c.stim300.gyr_bi, 0, kBig);
    });
    v.section("acc", [&] {
      v.num("vrw", c.stim300.acc_vrw, 0, kBig);
      v.num("bi", c.stim300.acc_bi, 0, kBig);
    });
    v.section("incl", [&] {
      v.num("vrw", c.stim300.incl_vrw, 0, kBig);
      v.num("bi", c.stim300.incl_bi, 0, kBig);
    });
    v.mat3("rotation", c.stim300.rotation);
    v.vec3("position_m", c.stim300.position_m, VecKind::Any);
    v.hexByte("datagram_id", c.stim300.datagram_id);
    v.integer("acc_range_g", c.stim300.acc_range_g, {5, 10, 30, 80});
    v.intRange("latency_us", c.stim300.latency_us, 0, 65535);
    v.num("temp_degC", c.stim300.temp_degC, -40, 85);
    v.integer("lpf_hz", c.stim300.lpf_hz, {0, 16, 33, 66, 131, 262});
  });
  v.section("ahrs", [&] {
    v.boolean("enabled", c.ahrs.enabled);
    v.num("rate_hz", c.ahrs.rate_hz, 1, 255);
    v.vec3("error_deg", c.ahrs.error_deg, VecKind::Any);
    v.vec3("noise_deg", c.ahrs.noise_deg, VecKind::NonNeg);
    v.num("mag_noise_uT", c.ahrs.mag_noise_uT, 0, kBig);
    v.num("latency_ms", c.ahrs.latency_ms, 0, 1000);
  });
}

// Checks that need more than one key.
std::string checkRotation(const Mat3& m, bool allow_reflection) {
  double worst = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double d = 0;
      for (int k = 0; k < 3; ++k) d += m[i][k] * m[j][k];
      worst = std::max(worst, std::abs(d - (i == j ? 1.0 : 0.0)));
    }
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  const std::string want = allow_reflection
                               ? "expected an orthonormal matrix with det +1 or -1 (within 1e-6)"
                               : "expected an orthonormal matrix with det +1 (within 1e-6)";
  if (worst > 1e-6) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", worst);
    return want + ", got max |R R^T - I| = " + buf;
  }
  if (std::abs(det - 1) > 1e-6 && !(allow_reflection && std::abs(det + 1) <= 1e-6))
    return want + ", got det " + fmtNum(det);
  return {};
}

// The LSM6DSM's ODRs (datasheet Table 3, LA_ODR / G_ODR) and, per ODR, the
// corner of the gyro's fixed digital low-pass. The LSM6DSM datasheet's own
// bandwidth table (Table 69) was not available here: these corners are the
// ODR column that ST's tables give for this sensor family (ASM330LHH Table 53,
// LSM6DSR Table 18: 4.3 Hz at 12.5 Hz ... 33 Hz at 104 Hz), ~ODR/3
// (unverified for the LSM6DSM itself; docs/simulator.md says so).
constexpr double kLsm6dsmOdr[] = {12.5, 26, 52, 104, 208, 416, 833, 1666, 3332, 6664};
constexpr double kGyroCorner[] = {4.3, 8.3, 16.7, 33, 67, 133, 222, 274, 292, 297};

std::optional<int> lsm6dsmOdrIndex(double odr_hz) {
  for (int i = 0; i < 10; ++i)
    if (std::abs(odr_hz - kLsm6dsmOdr[i]) < 1e-6) return i;
  return std::nullopt;
}

Status crossChecks(const SimConfig& c) {
  if (c.boards.empty() || c.boards.size() > static_cast<size_t>(kMaxBoards))
    return Error{"boards: expected an array of 1.." + std::to_string(kMaxBoards) +
                 " board objects, got " + std::to_string(c.boards.size())};
  {
    int a, b, p;
    char tail;
    if (std::sscanf(c.device.firmware_version.c_str(), "%d.%d.%d%c", &a, &b, &p, &tail) != 3 ||
        a < 0 || a > 255 || b < 0 || b > 255 || p < 0 || p > 255)
      return Error{"device.firmware_version: expected MAJOR.MINOR.PATCH with each 0..255, got \"" +
                   c.device.firmware_version + "\""};
  }
  std::set<std::string> ids;
  for (size_t i = 0; i < c.boards.size(); ++i) {
    const BoardConfig& b = c.boards[i];
    const std::string p = "boards[" + std::to_string(i) + "]";
    if (!ids.insert(b.id).second) return Error{p + ".id: duplicate board id \"" + b.id + "\""};
    std::string e = checkRotation(b.rotation, false);
    if (!e.empty()) return Error{p + ".rotation: " + e};
    e = checkRotation(b.mag_rotation, true);
    if (!e.empty()) return Error{p + ".mag_rotation: " + e};
    const auto& m = b.misalignment_mrad;
    if (std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]) > 100)
      return Error{p + ".misalignment_mrad: expected a small rotation vector (norm <= 100 mrad)"};
    for (double a : b.acc.nonorth_mrad)
      if (std::abs(a) > 100)
        return Error{p + ".acc.nonorth_mrad: expected angles of at most 100 mrad, got " +
                     fmtNum(a)};
  }
  const std::string e = checkRotation(c.stim300.rotation, false);
  if (!e.empty()) return Error{"stim300.rotation: " + e};
  if (!lsm6dsmOdrIndex(c.sensors.odr_hz))
    return Error{"sensors.filter_chain.odr_hz: expected an LSM6DSM ODR (12.5, 26, 52, 104, 208, "
                 "416, 833, 1666, 3332, 6664), got " + fmtNum(c.sensors.odr_hz)};
  return okStatus();
}

}  // namespace

Result<SimConfig> parseConfig(const std::string& text) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::parse_error& e) {
    // what(): "[json.exception.parse_error.101] parse error at line L, column C: why"
    std::string why = e.what();
    const size_t at = why.find("parse error ");
    why = at == std::string::npos ? why : why.substr(at + 12);
    if (why.size() > 200) why = why.substr(0, 200) + "...";
    return Error{"config: invalid JSON " + why};
  } catch (const Json::exception& e) {  // out_of_range: a number like 1e999 (found by fuzzing)
    std::string why = e.what();
    const size_t at = why.find("] ");
    why = at == std::string::npos ? why : why.substr(at + 2);
    return Error{"config: invalid JSON: " + why};
  }
  if (!root.is_object()) return Error{"config: expected a JSON object, got " + describe(root)};
  SimConfig c = defaultConfig();
  Reader r(root);
  try {
    walk(r, c);
  } catch (const std::exception& ex) {  // not expected: every access is type-checked
    return Error{std::string("config: ") + ex.what()};
  }
  if (!r.failed()) {
    // unknown top-level keys
    static const std::set<std::string> top = {"device", "sensors", "temperature", "earth",
                                              "boards", "stim300", "ahrs"};
    for (auto it = root.begin(); it != root.end(); ++it)
      if (!top.count(it.key())) r.fail(it.key(), "unknown key (see docs/sim-config.md)");
  }
  if (r.failed()) return Error{r.error()};
  Status s = crossChecks(c);
  if (!s) return s.error();
  return c;
}

Status validateConfig(const SimConfig& cfg) {
  auto r = parseConfig(toJson(cfg));
  if (!r) return r.error();
  return okStatus();
}

FilterChain lsm6dsmFilterChain(const SensorConfig& s) {
  FilterChain f;
  const auto i = lsm6dsmOdrIndex(s.odr_hz);
  if (!s.filters || !i) return f;
  f.gyr_hz = kGyroCorner[*i];
  // Accelerometer chain (section 5.4.2, Figure 8): analog anti-aliasing, the
  // digital LPF1 at ODR/2 (LPF1_BW_SEL = 0), then the composite filter's
  // LPF2 at ODR/9, /50, /100 or /400 when enabled (CTRL8_XL; the register
  // values of ST's lsm6dsm_reg.h, XL_LOW_NOISE_LP_ODR_DIV_50 etc.).
  f.acc_lpf1_hz = s.odr_hz / 2.0;
  if (s.acc_lpf2_div > 0) f.acc_lpf2_hz = s.odr_hz / s.acc_lpf2_div;
  return f;
}

std::string toJson(const SimConfig& cfg) {
  SimConfig c = cfg;
  Writer w;
  walk(w, c);
  return w.root.dump(2) + "\n";
}

}  // namespace rimu::sim
