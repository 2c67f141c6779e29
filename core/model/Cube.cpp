// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/Cube.h"

namespace rimu::model {

const CubeFace* cubeFace(const std::string& name) {
  for (const CubeFace& f : kCubeFaces)
    if (name == f.name) return &f;
  return nullptr;
}

const CubeFace* cubeFace(int code) {
  for (const CubeFace& f : kCubeFaces)
    if (code == f.code) return &f;
  return nullptr;
}

std::string faceName(int code) {
  const CubeFace* f = cubeFace(code);
  return f ? f->name : "";
}

std::uint8_t faceCode(const std::string& name) {
  const CubeFace* f = cubeFace(name);
  return f ? f->code : std::uint8_t(RIMU_FACE_UNKNOWN);
}

}  // namespace rimu::model
