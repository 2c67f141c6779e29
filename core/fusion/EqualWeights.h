// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Equal weights 1/n for every board, sensor and body axis (method "equal",
// docs/fusion.md), with no noise figures: the fusion before the user has a
// table (the station's live fuser, the attitude view's simple mean).
#include <string>

#include "fusion/WeightTable.h"

namespace rimu::fusion {

WeightTable equalWeightTable(const Mounting& m, std::string source);

}  // namespace rimu::fusion
