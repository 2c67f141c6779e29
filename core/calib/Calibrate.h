// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// `rimu calibrate` without its command line, shared by the command
// (app/cli/CalibrateCommand.cpp) and the Python module's rimu.calibrate
// (python/src/Calibrate.cpp), so both check the same way and give the same
// result and report: the kinds and the reference as the command names them,
// the known-rate options' checks, the site note, and the run from a decoded
// recording (Recorder) through the pose detector and the fits (Fits.h) to the
// calibration, with the report the command prints.
//
// Errors are one line without the "rimu calibrate: " prefix, which the caller
// adds.
#include <cstddef>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "calib/Calibration.h"
#include "calib/Fits.h"
#include "calib/KnownRates.h"
#include "calib/Recording.h"
#include "common/Result.h"

namespace rimu::calib {

// accel, gyro, align, mag, latency, thermal: the kinds in the order they run.
const std::vector<std::string>& calibrationKinds();
// "accel,align" -> {accel, align}. Error: "unknown kind 'K' (expected accel,
// gyro, align, mag, latency or thermal, comma-separated)".
Result<std::set<std::string>> parseKinds(const std::string& list);
// "stim", "none" or a board id "bN". Error: "--reference 'R' is not stim,
// none or a board id like b1".
Status checkReference(const std::string& name);
// --turntable (the built-in rates) and --rates FILE: not both, and only with the gyro kind.
Status checkKnownRateOptions(const std::set<std::string>& kinds, bool turntable, bool ratesFile);
// The note ("note: --latitude not given: ...") when a kind that depends on
// the site (accel: gravity, gyro: the Earth rate, thermal: both) runs with the
// default latitude; empty otherwise.
std::string latitudeNote(const std::set<std::string>& kinds, bool latitudeGiven);

struct CalibrateOptions {
  std::set<std::string> kinds;
  FitOptions fit;  // latitude, height, reference, thermal order, mounting
  // fit.mounting is the user's; else the reference cube of the recording's boards.
  bool mounting_given = false;
  StaticParams rest;         // the rest detector; its gyr_std_dps and min_s also find the plateaus
  bool known_rates = false;  // gyro from `rates` (--turntable, --rates) instead of a reference
  std::vector<KnownRate> rates = turntableRates();
  Calibration start;  // --in: kinds fitted now replace its items, earlier items feed later kinds
};

struct CalibrateRun {
  Calibration cal;  // start with the fitted items; source += the recording's name
  std::vector<Pose> poses;
  std::optional<size_t> plateaus;                         // with known_rates
  std::vector<std::pair<std::string, std::string>> fits;  // kind, its report, in run order
};

// The calibration of the recording `r` named `name` (its path, as reports
// and Calibration::source give it). `report` gets the text the command prints
// on stdout as it goes: the summary line, one line per static pose, the
// plateau count and each fit's report. Errors: "NAME: what is missing".
Result<CalibrateRun> runCalibration(const Recording& r, const std::string& name,
                                    const CalibrateOptions& o,
                                    const std::function<void(const std::string&)>& report);

}  // namespace rimu::calib
