// SPDX-License-Identifier: GPL-3.0-or-later
#include "model/Turntable.h"

namespace rimu::model {

std::vector<TurntablePlateau> turntablePlateaus() {
  std::vector<TurntablePlateau> out;
  for (int axis = 0; axis < 3; ++axis) {
    for (double r : {10.0, -10.0, 50.0, -50.0, 150.0, -150.0}) out.push_back({axis, r});
  }
  return out;
}

}  // namespace rimu::model
