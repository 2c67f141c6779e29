// SPDX-License-Identifier: GPL-3.0-or-later
#include "protocol/Frames.h"

namespace rimu {

double StimSample::meanGyroTempDegC() const {
  double s = 0;
  int n = 0;
  for (int i = 0; i < 3; ++i)
    if (!std::isnan(temp_degC[i])) {
      s += temp_degC[i];
      ++n;
    }
  return n ? s / n : kNaN;
}

}  // namespace rimu
