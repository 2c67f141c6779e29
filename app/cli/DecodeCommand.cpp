// SPDX-License-Identifier: GPL-3.0-or-later
#include "Args.h"
#include "Commands.h"

namespace rimu::cli {
int runDecode(int, char**, int) { return fail("rimu decode: not built yet", 1); }
}  // namespace rimu::cli
