// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Wall-clock time and its ISO-8601 text (UTC, "Z"), for manifests, catalog
// rows, weight tables and exports: one formatter for all of them.
#include <string>

namespace rimu {

// Host wall-clock time, Unix seconds.
double hostNow_s();
// "2026-12-14T19:26:02.123Z", or without the milliseconds
// "2026-12-14T19:26:02Z"; "" outside the years 0001..9999.
std::string isoTime(double unix_s, bool milliseconds = true);
// Now, to the second: isoTime(hostNow_s(), false).
std::string nowIso8601();

}  // namespace rimu
