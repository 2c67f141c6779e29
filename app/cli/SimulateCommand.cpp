// SPDX-License-Identifier: GPL-3.0-or-later
#include "Args.h"
#include "Commands.h"

namespace rimu::cli {
int runSimulate(int, char**, int) { return fail("rimu simulate: not built yet", 1); }
}  // namespace rimu::cli
