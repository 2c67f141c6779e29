// SPDX-License-Identifier: GPL-3.0-or-later
// rimu calibrate: per-board accelerometer, gyro, alignment, latency and
// thermal calibration of a recording (core/calib, docs/calibration.md).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "Args.h"
#include "BoardInputOptions.h"
#include "Commands.h"
#include "InputFile.h"
#include "calib/Calibration.h"
#include "calib/Fits.h"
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

const std::vector<std::string> kKinds = {"accel", "gyro", "align", "mag", "latency", "thermal"};

Status writeAll(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::fputs(text.c_str(), stdout);
    return okStatus();
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return Error{"cannot write " + path + ": " + std::strerror(errno)};
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) return Error{"cannot write " + path + ": " + std::strerror(errno)};
  return okStatus();
}

}  // namespace

namespace {

int runCalibrate(const Args& args) {
  if (args.positional().size() != 2)
    return fail(
        "rimu calibrate: expected KIND[,KIND...] and INPUT, e.g. 'rimu calibrate accel "
        "tumble.rimu --out cal.json' (see 'rimu calibrate --help')",
        2);
  std::set<std::string> kinds;
  {
    const std::string& ks = args.positional()[0];
    size_t start = 0;
    while (start <= ks.size()) {
      const size_t comma = std::min(ks.find(',', start), ks.size());
      const std::string k = ks.substr(start, comma - start);
      bool known = false;
      for (const auto& n : kKinds) known = known || n == k;
      if (!known)
        return fail("rimu calibrate: unknown kind '" + k +
                        "' (expected accel, gyro, align, mag, latency or thermal, comma-separated)",
                    2);
      kinds.insert(k);
      start = comma + 1;
    }
  }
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
  if (!(refName == "stim" || refName == "none" ||
        (refName.size() >= 2 && refName[0] == 'b' &&
         refName.find_first_not_of("0123456789", 1) == std::string::npos)))
    return fail(
        "rimu calibrate: --reference '" + refName + "' is not stim, none or a board id like b1", 2);

  const bool turntable = args.has("--turntable") || args.has("--rates");
  if (args.has("--turntable") && args.has("--rates"))
    return fail(
        "rimu calibrate: --turntable and --rates FILE exclude each other (--turntable is "
        "the built-in rate list, --rates your own)",
        2);
  if (turntable && !kinds.count("gyro"))
    return fail(
        "rimu calibrate: --turntable and --rates are for the gyro kind (rimu calibrate "
        "gyro INPUT --turntable, or --rates FILE)",
        2);
  std::vector<calib::KnownRate> knownRates = calib::turntableRates();
  if (const auto ratesPath = args.get("--rates")) {
    auto text = readWholeFile(*ratesPath);
    if (!text) return fail("rimu calibrate: " + text.error().message);
    auto rates = calib::parseKnownRates(*text);
    if (!rates) return fail("rimu calibrate: " + *ratesPath + ": " + rates.error().message);
    knownRates = std::move(*rates);
  }
  calib::Calibration cal;
  if (const auto inPath = args.get("--in")) {
    auto text = readWholeFile(*inPath);
    if (!text) return fail("rimu calibrate: " + text.error().message);
    auto c = calib::parseCalibration(*text);
    if (!c) return fail("rimu calibrate: " + *inPath + ": " + c.error().message);
    cal = *c;
  }
  // accel (gravity), gyro (Earth rate) and thermal (both) depend on the site.
  if (!args.has("--latitude") &&
      (kinds.count("accel") || kinds.count("gyro") || kinds.count("thermal")))
    std::fprintf(stderr,
                 "rimu calibrate: note: --latitude not given: using 40.85 deg (Naples) for "
                 "WGS-84 gravity and the Earth rate; give --latitude DEG for your site\n");
  calib::FitOptions fo;
  fo.latitude_deg = *lat;
  fo.height_m = *height;
  fo.reference = refName;
  fo.thermal_order = int(*order);
  auto mFile = loadMounting("calibrate", args);
  if (!mFile) return fail(mFile.error().message);
  const bool haveMounting = mFile->has_value();
  if (haveMounting) fo.mounting = **mFile;

  auto input = InputFile::open("calibrate", args.positional()[1], *inOpt);
  if (!input) return fail(input.error().message);
  const std::string name = input->path();
  calib::Recorder rec;
  if (auto st = input->decodeInto(rec); !st) return fail(st.error().message);
  const DecodeStats& ds = input->decoder().stats();
  if (!ds.first_problem.empty())
    std::fprintf(stderr, "rimu calibrate: warning: %s: %s\n", name.c_str(),
                 ds.first_problem.c_str());
  const calib::Recording r = rec.take();
  if (r.frames() == 0)
    return fail("rimu calibrate: " + name + ": no sensor frames (is it a cube recording?)");
  if (!haveMounting) fo.mounting = fusion::Mounting::defaultCube(r.n_boards);

  calib::StaticParams so;
  so.gyr_std_dps = *restG;
  so.acc_std_mg = *restA;
  so.min_s = *minPose;
  auto poses = calib::detectPoses(r, so);
  if (!poses) return fail("rimu calibrate: " + name + ": " + poses.error().message);
  std::printf("%s: %zu frames at %.3f Hz, %d boards%s; %zu static poses\n", name.c_str(),
              r.frames(), r.rate_hz, r.n_boards, r.has_ref ? ", STIM300" : "", poses->size());
  for (size_t k = 0; k < poses->size(); ++k) {
    const calib::Pose& p = (*poses)[k];
    const Vec3& f = p.acc[0];
    const double n = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    std::printf("  pose %2zu  t %8.2f..%8.2f s  b1 up (sensor) [% .3f % .3f % .3f]\n", k + 1,
                p.t0_s, p.t1_s, f[0] / n, f[1] / n, f[2] / n);
  }

  calib::Calibration fresh = cal;  // earlier items feed later kinds
  for (const auto& k : kKinds) {
    if (!kinds.count(k)) continue;
    Result<std::string> rep = Error{""};
    if (k == "accel") rep = calib::fitAccel(r, *poses, fo, fresh);
    if (k == "gyro" && !turntable) rep = calib::fitGyro(r, *poses, fo, fresh);
    if (k == "gyro" && turntable) {
      calib::PlateauParams po;
      po.gyr_std_dps = *restG;
      po.min_s = *minPose;
      auto plateaus = calib::detectPlateaus(r, po);
      if (!plateaus) return fail("rimu calibrate: " + name + ": " + plateaus.error().message);
      std::printf("%zu constant-rate plateaus\n", plateaus->size());
      rep = calib::fitGyroRates(r, *poses, *plateaus, knownRates, fo, fresh);
    }
    if (k == "align") rep = calib::fitAlign(r, *poses, fo, fresh);
    if (k == "mag") rep = calib::fitMagAlign(r, *poses, fo, fresh);
    if (k == "latency") rep = calib::fitLatency(r, fo, fresh);
    if (k == "thermal") rep = calib::fitThermal(r, *poses, fo, fresh);
    if (!rep) return fail("rimu calibrate: " + name + ": " + rep.error().message);
    std::fputs(rep->c_str(), stdout);
  }
  fresh.source = fresh.source.empty() ? name : fresh.source + "; " + name;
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
