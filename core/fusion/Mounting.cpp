// SPDX-License-Identifier: GPL-3.0-or-later
// Mounting geometry: the default cube, DEVICE_INFO faces, the documented JSON
// file (docs/fusion.md "Mounting file") and signed-permutation look-ups.
#include "fusion/Mounting.h"

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "common/JsonDescribe.h"
#include "model/Cube.h"

namespace rimu::fusion {
namespace {

using nlohmann::json;

// Largest plausible lever arm: the cube is 5 cm; a metre means a unit mix-up.
constexpr double kMaxPosition_m = 1.0;

std::string numbered(const char* prefix, size_t n) {
  std::string s(prefix);
  s += std::to_string(n);
  return s;
}

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Empty when R is orthonormal (within 1e-6) with det +1 (or -1 when allowed).
std::string checkRotation(const Eigen::Matrix3d& R, bool allow_reflection) {
  const std::string want = allow_reflection
                               ? "expected an orthonormal matrix with det +1 or -1 (within 1e-6)"
                               : "expected an orthonormal matrix with det +1 (within 1e-6)";
  const double worst = (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(worst <= 1e-6)) return want + ", got max |R R^T - I| = " + fmt(worst);
  const double det = R.determinant();
  if (std::abs(det - 1) > 1e-6 && !(allow_reflection && std::abs(det + 1) <= 1e-6))
    return want + ", got det " + fmt(det);
  return {};
}

Result<Eigen::Matrix3d> readMat3(const json& j, const std::string& path) {
  const std::string want = path + ": expected a 3x3 array of numbers (rows)";
  if (!j.is_array() || j.size() != 3) return Error{want};
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    const json& row = j[static_cast<size_t>(r)];
    if (!row.is_array() || row.size() != 3) return Error{want};
    for (int c = 0; c < 3; ++c) {
      const json& v = row[static_cast<size_t>(c)];
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        return Error{path + "[" + std::to_string(r) + "][" + std::to_string(c) +
                     "]: expected a finite number"};
      m(r, c) = v.get<double>();
    }
  }
  return m;
}

json mat3Json(const Eigen::Matrix3d& m) {
  json a = json::array();
  for (int r = 0; r < 3; ++r) a.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return a;
}

Result<std::pair<int, int>> axisFor(const std::vector<BoardMounting>& boards, size_t board,
                                    int body_axis, bool mag) {
  if (board >= boards.size())
    return Error{"mounting: board index " + std::to_string(board) + " out of range (" +
                 std::to_string(boards.size()) + " boards)"};
  const BoardMounting& b = boards[board];
  auto r = signedPermutationAxis(mag ? b.R_bm : b.R_bs, body_axis);
  if (!r)
    return Error{"mounting: board " + b.id + ": " + (mag ? "R_bm" : "R_bs") + " " +
                 r.error().message};
  return r;
}

}  // namespace

Eigen::Matrix3d sensorTileMagSwap() {
  Eigen::Matrix3d P;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) P(r, c) = model::kSensorTileMagSwap[r][c];
  return P;
}

Result<BoardMounting> faceMounting(const std::string& face) {
  BoardMounting b;
  if (face.empty() || face == "none") {
    b.R_bm = sensorTileMagSwap();
    return b;
  }
  if (const model::CubeFace* f = model::cubeFace(face)) {
    b.face = f->name;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) b.R_bs(r, c) = f->R_bs[r][c];
    b.R_bm = b.R_bs * sensorTileMagSwap();
    b.r_m = model::kBoardOffset_m * Eigen::Vector3d(f->normal[0], f->normal[1], f->normal[2]);
    return b;
  }
  return Error{"expected a face +X, -X, +Y, -Y, +Z, -Z or none, got \"" + face + "\""};
}

bool isSignedPermutation(const Eigen::Matrix3d& R) {
  for (int r = 0; r < 3; ++r) {
    int nonzero = 0;
    for (int c = 0; c < 3; ++c) {
      const double a = std::abs(R(r, c));
      if (std::abs(a - 1) <= 1e-9)
        ++nonzero;
      else if (!(a <= 1e-9))
        return false;
    }
    if (nonzero != 1) return false;
  }
  for (int c = 0; c < 3; ++c) {
    int nonzero = 0;
    for (int r = 0; r < 3; ++r) nonzero += std::abs(R(r, c)) > 0.5 ? 1 : 0;
    if (nonzero != 1) return false;
  }
  return true;
}

Result<std::pair<int, int>> signedPermutationAxis(const Eigen::Matrix3d& R, int body_axis) {
  if (body_axis < 0 || body_axis > 2)
    return Error{"body axis " + std::to_string(body_axis) + " out of range 0..2"};
  if (!isSignedPermutation(R)) return Error{"is not a signed permutation"};
  for (int c = 0; c < 3; ++c)
    if (std::abs(R(body_axis, c)) > 0.5)
      return std::pair<int, int>{c, R(body_axis, c) > 0 ? 1 : -1};
  return Error{"is not a signed permutation"};  // unreachable
}

Mounting Mounting::defaultCube(int n_boards) {
  if (n_boards < 1) n_boards = 1;
  if (n_boards > kMaxBoards) n_boards = kMaxBoards;
  Mounting m;
  for (int i = 0; i < n_boards; ++i) {
    // Boards beyond the six faces sit at the centre, unrotated, as in the
    // simulator's "none" face.
    BoardMounting b = *faceMounting(i < 6 ? model::kCubeFaces[i].name : "none");
    b.id = numbered("b", static_cast<size_t>(i) + 1);
    m.boards.push_back(std::move(b));
  }
  return m;
}

Result<Mounting> Mounting::fromDeviceInfo(const DeviceInfo& info) {
  if (info.boards.empty() || info.boards.size() > static_cast<size_t>(kMaxBoards))
    return Error{"DEVICE_INFO: expected 1.." + std::to_string(kMaxBoards) + " boards, got " +
                 std::to_string(info.boards.size())};
  Mounting m;
  for (size_t i = 0; i < info.boards.size(); ++i) {
    const BoardInfo& bi = info.boards[i];
    const model::CubeFace* face = model::cubeFace(int(bi.face));
    const std::string id = numbered("b", i + 1);
    if (!face)
      return Error{"DEVICE_INFO: board " + id + " (serial \"" + bi.serial + "\"): face code " +
                   std::to_string(bi.face) +
                   " is not a cube face (expected 1..6 = +X, -X, +Y, -Y, +Z, -Z); give a "
                   "mounting file"};
    BoardMounting b = *faceMounting(face->name);
    b.id = id;
    b.serial = bi.serial;
    m.boards.push_back(std::move(b));
  }
  return m;
}

int Mounting::indexOf(const std::string& id) const {
  for (size_t i = 0; i < boards.size(); ++i)
    if (boards[i].id == id) return static_cast<int>(i);
  return -1;
}

namespace {
Result<Mounting> parseMounting(const std::string& json_text);
}  // namespace

// Messages repeat keys and values of the file: one printable line, whatever
// they hold (a newline in a key, found by fuzz_weight_files).
Result<Mounting> Mounting::parse(const std::string& json_text) {
  auto m = parseMounting(json_text);
  if (!m) return Error{oneLine(m.error().message)};
  return m;
}

namespace {
Result<Mounting> parseMounting(const std::string& json_text) {
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::exception& e) {
    return Error{std::string("mounting: invalid JSON: ") + e.what()};
  }
  if (!doc.is_object()) return Error{"mounting: expected a JSON object {\"boards\": [...]}"};
  for (auto it = doc.begin(); it != doc.end(); ++it)
    if (it.key() != "format" && it.key() != "version" && it.key() != "boards")
      return Error{"mounting: " + it.key() + ": unknown key (see docs/fusion.md)"};
  if (doc.contains("format") && doc["format"] != "rimu-mounting")
    return Error{"mounting: format: expected \"rimu-mounting\""};
  if (doc.contains("version") && doc["version"] != 1) return Error{"mounting: version: expected 1"};
  if (!doc.contains("boards")) return Error{"mounting: boards: missing (expected an array)"};
  const json& arr = doc["boards"];
  if (!arr.is_array() || arr.empty() || arr.size() > static_cast<size_t>(kMaxBoards))
    return Error{"mounting: boards: expected an array of 1.." + std::to_string(kMaxBoards) +
                 " board objects"};
  Mounting m;
  std::set<std::string> ids;
  for (size_t i = 0; i < arr.size(); ++i) {
    const std::string p = "mounting: boards[" + std::to_string(i) + "]";
    const json& jb = arr[i];
    if (!jb.is_object()) return Error{p + ": expected an object"};
    for (auto it = jb.begin(); it != jb.end(); ++it) {
      static const std::set<std::string> kKeys{"id",       "serial",       "face",
                                               "rotation", "mag_rotation", "position_m"};
      if (!kKeys.count(it.key()))
        return Error{p + "." + it.key() + ": unknown key (see docs/fusion.md)"};
    }
    std::string face;
    if (jb.contains("face")) {
      if (!jb["face"].is_string()) return Error{p + ".face: expected a string"};
      face = jb["face"].get<std::string>();
    }
    auto fb = faceMounting(face);
    if (!fb) return Error{p + ".face: " + fb.error().message};
    BoardMounting b = std::move(*fb);
    b.id = numbered("b", i + 1);
    for (const char* key : {"id", "serial"}) {
      if (!jb.contains(key)) continue;
      if (!jb[key].is_string()) return Error{p + "." + key + ": expected a string"};
      (std::string(key) == "id" ? b.id : b.serial) = jb[key].get<std::string>();
    }
    if (b.id.empty()) return Error{p + ".id: expected a non-empty string"};
    if (!ids.insert(b.id).second) return Error{p + ".id: duplicate board id \"" + b.id + "\""};
    if (jb.contains("rotation")) {
      auto r = readMat3(jb["rotation"], p + ".rotation");
      if (!r) return r.error();
      if (auto e = checkRotation(*r, false); !e.empty()) return Error{p + ".rotation: " + e};
      b.R_bs = *r;
      // The magnetometer follows the board unless given: R_bm = R_bs P.
      if (!jb.contains("mag_rotation")) b.R_bm = b.R_bs * sensorTileMagSwap();
    }
    if (jb.contains("mag_rotation")) {
      auto r = readMat3(jb["mag_rotation"], p + ".mag_rotation");
      if (!r) return r.error();
      if (auto e = checkRotation(*r, true); !e.empty()) return Error{p + ".mag_rotation: " + e};
      b.R_bm = *r;
    }
    if (jb.contains("position_m")) {
      const json& v = jb["position_m"];
      if (!v.is_array() || v.size() != 3)
        return Error{p + ".position_m: expected an array of 3 numbers [m]"};
      for (int k = 0; k < 3; ++k) {
        const json& e = v[static_cast<size_t>(k)];
        if (!e.is_number() || !std::isfinite(e.get<double>()) ||
            std::abs(e.get<double>()) > kMaxPosition_m)
          return Error{p + ".position_m[" + std::to_string(k) +
                       "]: expected a number within +-1 m"};
        b.r_m[k] = e.get<double>();
      }
    }
    m.boards.push_back(std::move(b));
  }
  return m;
}
}  // namespace

std::string Mounting::toJson() const {
  json arr = json::array();
  for (const BoardMounting& b : boards) {
    json jb = json::object();
    jb["id"] = b.id;
    jb["serial"] = b.serial;
    jb["face"] = b.face.empty() ? "none" : b.face;
    jb["rotation"] = mat3Json(b.R_bs);
    jb["mag_rotation"] = mat3Json(b.R_bm);
    jb["position_m"] = {b.r_m[0], b.r_m[1], b.r_m[2]};
    arr.push_back(std::move(jb));
  }
  json doc = {{"format", "rimu-mounting"}, {"version", 1}, {"boards", arr}};
  return doc.dump(2) + "\n";
}

Result<std::pair<int, int>> Mounting::sensorAxisFor(size_t board, int body_axis) const {
  return axisFor(boards, board, body_axis, false);
}

Result<std::pair<int, int>> Mounting::magAxisFor(size_t board, int body_axis) const {
  return axisFor(boards, board, body_axis, true);
}

}  // namespace rimu::fusion
