// SPDX-License-Identifier: GPL-3.0-or-later
// rimu calibrate: per-board accelerometer, gyro, alignment, latency and
// thermal calibration of a recording (core/calib, docs/calibration.md).
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "Args.h"
#include "BoardInputOptions.h"
#include "Commands.h"
#include "InputFile.h"
#include "calib/Calibrate.h"
#include "calib/Calibration.h"
#include "calib/KnownRates.h"
#include "calib/Recording.h"
#include "common/Files.h"
#include "formats/FormatDetect.h"

namespace rimu::cli {
namespace {

const std::vector<OptionSpec> kSpecs = withInputOptions({
    {"--out", "CAL",
     "write the calibration JSON to CAL (docs/calibration.schema.json; '-' = stdout)"},
    {"--in", "CAL",
     "start from this calibration (kinds fitted now replace its items; e.g. align needs accel)"},
    {"--reference", "R",
     "reference for gyro scale / non-orthogonality / alignment, align and latency: stim "
     "(STIM300, default), bN (a master board) or none"},
    {"--latitude", "DEG",
     "latitude in degrees for WGS-84 gravity and the Earth rate (default 40.85, Naples; "
     "without it a note says so: give your site's)"},
    {"--height", "M", "height above the ellipsoid in metres (default 0)"},
    {"--order", "N", "thermal polynomial order 1..3 (default 1)"},
    mountingOptionSpec(),
    {"--header", "OUT", "also write the firmware C header (rimu_calibration.h) to OUT"},
    {"--rest-gyr", "DPS", "rest detector: gyro standard deviation limit in deg/s (default 0.3)"},
    {"--rest-acc", "MG", "rest detector: accelerometer standard deviation limit in mg (default 6)"},
    {"--min-pose", "S", "shortest static pose in seconds (default 3)"},
    {"--turntable", "",
     "gyro without a reference: scale ppm, non-orthogonality and alignment mrad from the known "
     "rates of the turntable procedure (body x, y, z at +10, -10, +50, -50, +150, -150 deg/s, "
     "as rimu simulate --profile turntable), matched in order to the constant-rate plateaus"},
    {"--rates", "FILE",
     "gyro as --turntable, with the known body rates of your own procedure from FILE: CSV with "
     "the header wx_dps,wy_dps,wz_dps[,duration_s], one row per plateau in deg/s (and its "
     "nominal length in s), # comments (docs/file-formats.md)"},
});

// The calibration JSON or the C header to OUT, or to stdout for "-".
Status writeAll(const std::string& path, const std::string& text) {
  if (path != "-") return writeWholeFile(path, text);
  std::fputs(text.c_str(), stdout);
  return okStatus();
}

int runCalibrate(const Args& args) {
  if (args.positional().size() != 2)
    return fail(
        "rimu calibrate: expected KIND[,KIND...] and INPUT, e.g. 'rimu calibrate accel "
        "tumble.rimu --out cal.json' (see 'rimu calibrate --help')",
        2);
  auto kinds = calib::parseKinds(args.positional()[0]);
  if (!kinds) return fail("rimu calibrate: " + kinds.error().message, 2);
  const auto outPath = args.get("--out");
  if (!outPath) return fail("rimu calibrate: --out CAL.json is required", 2);
  auto lat = args.number("--latitude", 40.85, -90, 90);
  if (!lat) return fail(lat.error().message, 2);
  auto height = args.number("--height", 0, -1000, 20000);
  if (!height) return fail(height.error().message, 2);
  auto order = args.integer("--order", 1, 1, 3);
  if (!order) return fail(order.error().message, 2);
  auto restG = args.number("--rest-gyr", 0.3, 1e-6, 100);
  if (!restG) return fail(restG.error().message, 2);
  auto restA = args.number("--rest-acc", 6, 1e-6, 1000);
  if (!restA) return fail(restA.error().message, 2);
  auto minPose = args.number("--min-pose", 3, 0.1, 1e6);
  if (!minPose) return fail(minPose.error().message, 2);
  auto inOpt = inputOptions("calibrate", args);
  if (!inOpt) return fail(inOpt.error().message, 2);
  const std::string refName = args.get("--reference").value_or("stim");
  if (auto st = calib::checkReference(refName); !st)
    return fail("rimu calibrate: " + st.error().message, 2);
  if (auto st = calib::checkKnownRateOptions(*kinds, args.has("--turntable"), args.has("--rates"));
      !st)
    return fail("rimu calibrate: " + st.error().message, 2);
  calib::CalibrateOptions co;
  co.kinds = *kinds;
  co.known_rates = args.has("--turntable") || args.has("--rates");
  if (const auto ratesPath = args.get("--rates")) {
    auto text = readWholeFile(*ratesPath);
    if (!text) return fail("rimu calibrate: " + text.error().message);
    auto rates = calib::parseKnownRates(*text);
    if (!rates) return fail("rimu calibrate: " + *ratesPath + ": " + rates.error().message);
    co.rates = std::move(*rates);
  }
  if (const auto inPath = args.get("--in")) {
    auto text = readWholeFile(*inPath);
    if (!text) return fail("rimu calibrate: " + text.error().message);
    auto c = calib::parseCalibration(*text);
    if (!c) return fail("rimu calibrate: " + *inPath + ": " + c.error().message);
    co.start = std::move(*c);
  }
  if (const std::string note = calib::latitudeNote(*kinds, args.has("--latitude")); !note.empty())
    std::fprintf(stderr, "rimu calibrate: %s\n", note.c_str());
  co.fit.latitude_deg = *lat;
  co.fit.height_m = *height;
  co.fit.reference = refName;
  co.fit.thermal_order = int(*order);
  co.rest.gyr_std_dps = *restG;
  co.rest.acc_std_mg = *restA;
  co.rest.min_s = *minPose;
  auto mFile = loadMounting("calibrate", args);
  if (!mFile) return fail(mFile.error().message);
  co.mounting_given = mFile->has_value();
  if (co.mounting_given) co.fit.mounting = **mFile;

  auto input = InputFile::open("calibrate", args.positional()[1], *inOpt);
  if (!input) return fail(input.error().message);
  const std::string name = input->path();
  calib::Recorder rec;
  if (auto st = input->decodeInto(rec); !st) return fail(st.error().message);
  const DecodeStats& ds = input->decoder().stats();
  if (!ds.first_problem.empty())
    std::fprintf(stderr, "rimu calibrate: warning: %s: %s\n", name.c_str(),
                 ds.first_problem.c_str());
  auto run = calib::runCalibration(
      rec.take(), name, co, [](const std::string& text) { std::fputs(text.c_str(), stdout); });
  if (!run) return fail("rimu calibrate: " + run.error().message);
  const calib::Calibration& fresh = run->cal;
  if (auto st = writeAll(*outPath, calib::toJson(fresh)); !st)
    return fail("rimu calibrate: " + st.error().message);
  if (const auto h = args.get("--header"))
    if (auto st = writeAll(*h, calib::toCHeader(fresh)); !st)
      return fail("rimu calibrate: " + st.error().message);
  if (*outPath != "-")
    std::printf("wrote %s (%zu boards)\n", outPath->c_str(), fresh.boards.size());
  return 0;
}

}  // namespace

const CommandSpec kCalibrateCommand{
    "calibrate",
    "per-board accel / gyro / alignment / latency / thermal calibration (CAL.json)",
    "rimu calibrate KIND[,KIND...] INPUT --out CAL.json [OPTIONS]",
    "Calibrates every board of a recording. KIND: accel (bias mg, scale ppm, "
    "non-orthogonality mrad from >= 9 static poses, e.g. a tumble), gyro (bias deg/s "
    "from rest; scale ppm, non-orthogonality and the gyro's own alignment mrad against "
    "the reference during rotations about all three axes, or with --turntable or "
    "--rates FILE the same from known rates without a reference), "
    "align (board-to-body rotation in mrad by Wahba/SVD; needs accel), mag "
    "(magnetometer-to-body rotation in mrad against the AHRS field, or a master "
    "board's with --reference bN, at the static poses), latency (ms, "
    "cross-correlation of rates against the reference; consumers shift each board by "
    "it; with a STIM300 also its own latency ms against the device clock from its "
    "datagrams' latency field, stored as references.stim300) and thermal (bias per degC from a "
    "warm-up or a temperature sweep, with its "
    "sigma). Several kinds run in that order on the same recording and go "
    "into one file. Prints the static poses found and each fit with its residuals; "
    "a recording without enough poses, motion or temperature change is refused with "
    "what is missing (docs/calibration.md).",
    kSpecs,
    "rimu calibrate accel,align tumble.rimu --out cal.json\n"
    "  rimu calibrate gyro turntable.rimu --turntable --in cal.json --out cal.json\n"
    "  rimu calibrate gyro bench.rimu --rates bench-rates.csv --out cal.json",
    runCalibrate};

}  // namespace rimu::cli
