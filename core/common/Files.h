// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Whole files, for every reader and writer of small files (JSON documents,
// weight tables, manifests, CSV tables): reading one into a string, and
// replacing one so that a crash or a power loss at any moment leaves either
// the old or the new content, never a mix: write PATH.tmp, fsync it, rename(2)
// it over PATH (atomic on POSIX file systems), fsync the directory so the
// rename itself is durable. POSIX only.
#include <cstddef>
#include <string>

#include "common/Result.h"

namespace rimu {

Status writeFileAtomically(const std::string& path, const std::string& content);
// Creates or truncates PATH and writes `content` (no temporary file: for
// outputs the user names, which may be a device or a FIFO). Error: "cannot
// write PATH: reason".
Status writeWholeFile(const std::string& path, const std::string& content);
// The whole file as a string. Error: "cannot open PATH: reason", "cannot read
// PATH: reason" or "PATH: larger than N MiB".
Result<std::string> readWholeFile(const std::string& path, std::size_t max_bytes = 64u << 20);

}  // namespace rimu
