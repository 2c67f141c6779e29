// SPDX-License-Identifier: GPL-3.0-or-later
#include "data/Envelope.h"

#include <limits>

namespace rimu::widgets {

void Envelope::reset(double t0, double dt, size_t n) {
  t0_s = t0;
  dt_s = dt;
  lo.assign(n, std::numeric_limits<float>::quiet_NaN());
  hi.assign(n, std::numeric_limits<float>::quiet_NaN());
}

}  // namespace rimu::widgets
