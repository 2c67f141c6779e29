// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Replacing a small file so that a crash or a power loss at any moment leaves
// either the old or the new content, never a mix: write PATH.tmp, fsync it,
// rename(2) it over PATH (atomic on POSIX file systems), fsync the directory
// so the rename itself is durable. POSIX only.
#include <string>

#include "common/Result.h"

namespace rimu::record {

Status writeFileAtomically(const std::string& path, const std::string& content);
// The whole file as a string; Error names the file and the reason.
Result<std::string> readWholeFile(const std::string& path, size_t max_bytes = 64u << 20);
// Host wall-clock time, Unix seconds.
double hostNow_s();
// "2026-12-14T19:26:02.123Z", or without the milliseconds
// "2026-12-14T19:26:02Z"; "" outside the years 0001..9999.
std::string isoTime(double unix_s, bool milliseconds = true);

}  // namespace rimu::record
