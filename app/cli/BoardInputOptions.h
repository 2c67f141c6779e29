// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The option every command that reads a cube recording with its mounting
// shares (fuse, calibrate): --mounting M, with one loader. The input options
// (--format, --csv-units, ...) are InputFile.h's withInputOptions().
//   {..., mountingOptionSpec(), ...}
//   auto m = loadMounting("fuse", *args);          // optional Mounting or Error
#include <optional>
#include <string>

#include "Args.h"
#include "common/Files.h"
#include "formats/FormatDetect.h"
#include "fusion/Mounting.h"

namespace rimu::cli {

inline OptionSpec mountingOptionSpec() {
  return {"--mounting", "M", "mounting JSON (docs/fusion.md); default: the reference cube"};
}

// The mounting named by --mounting, parsed; nullopt without the option. The
// Error starts with "rimu <command>: " and names the file.
inline Result<std::optional<fusion::Mounting>> loadMounting(const std::string& command,
                                                            const Args& args) {
  const auto path = args.get("--mounting");
  if (!path) return std::optional<fusion::Mounting>{};
  auto text = readWholeFile(*path);
  if (!text) return Error{"rimu " + command + ": " + text.error().message};
  auto m = fusion::Mounting::parse(*text);
  if (!m) return Error{"rimu " + command + ": " + *path + ": " + m.error().message};
  return std::optional<fusion::Mounting>(std::move(*m));
}

}  // namespace rimu::cli
