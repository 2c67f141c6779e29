// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// `--calibration CAL.json` for every command that reads board data (fuse,
// allan; attitude, compare and the station use the same): the option spec
// and the loader. The calibration is applied by a calib::Applier between
// the decoder and the consumer:
//   auto cal = loadCalibration("fuse", *args);            // before decoding
//   calib::Applier ap(*cal->value, mounting, &sink);      // if cal->value
//   input->decodeInto(ap);   // also calls ap.finish() (latency shift, see Applier)
#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "Args.h"
#include "calib/Calibration.h"
#include "common/Files.h"
#include "fusion/Mounting.h"

namespace rimu::cli {

inline OptionSpec calibrationOptionSpec() {
  return {"--calibration", "CAL",
          "apply the board calibration CAL.json from rimu calibrate (bias mg / deg/s, scale ppm, "
          "non-orthogonality and alignment mrad, thermal model, latency ms as a time shift) before "
          "anything else"};
}

// The file named by --calibration, parsed; nullopt without the option.
inline Result<std::optional<calib::Calibration>> loadCalibration(const std::string& command,
                                                                 const Args& args) {
  const auto path = args.get("--calibration");
  if (!path) return std::optional<calib::Calibration>{};
  auto text = readWholeFile(*path);
  if (!text) return Error{"rimu " + command + ": " + text.error().message};
  auto c = calib::parseCalibration(*text);
  if (!c) return Error{"rimu " + command + ": " + *path + ": " + c.error().message};
  return std::optional<calib::Calibration>(std::move(*c));
}

// The sink to decode into: an Applier in front of `sink` when there is a
// calibration (kept alive by `holder`), else `sink` itself.
inline FrameSink* withCalibration(const std::optional<calib::Calibration>& cal,
                                  const fusion::Mounting& m, FrameSink* sink,
                                  std::unique_ptr<calib::Applier>& holder) {
  if (!cal) return sink;
  holder = std::make_unique<calib::Applier>(*cal, m, sink);
  return holder.get();
}

}  // namespace rimu::cli
