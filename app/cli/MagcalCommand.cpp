// SPDX-License-Identifier: GPL-3.0-or-later
// rimu magcal: hard- and soft-iron calibration of one magnetometer of a
// recording (core/attitude/MagCalibration.h), with its quality and verdict.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "Args.h"
#include "CalibrationOption.h"
#include "Commands.h"
#include "InputFile.h"
#include "attitude/AttitudeFeeder.h"
#include "common/Files.h"
#include "formats/FormatDetect.h"
#include "fusion/Fuser.h"
#include "fusion/WeightFiles.h"

namespace rimu::cli {
namespace {

const std::vector<OptionSpec> kSpecs = withInputOptions({
    calibrationOptionSpec(),
    {"--out", "CAL", "write the calibration JSON (for rimu attitude --mag-cal; '-' = stdout)"},
    {"--source", "S",
     "fused | bN | imu (default: fused with --weights, else the only IMU in the input)"},
    {"--weights", "W", "weight table: calibrate the fused magnetometer"},
    {"--mounting", "M", "mounting JSON for fused / bN (default: the reference cube)"},
    {"--max-fit-error", "PCT", "pass threshold: RMS residual [% of the field] (default 2)"},
    {"--min-coverage", "PCT", "pass threshold: sphere cells visited [%] (default 50)"},
    {"--max-gap", "DEG", "pass threshold: largest unvisited cap [deg] (default 60)"},
});

}  // namespace

namespace {

int runMagcal(const Args& args) {
  if (args.positional().size() != 1)
    return fail("rimu magcal: expected exactly one INPUT (see 'rimu magcal --help')", 2);
  const auto outPath = args.get("--out");
  if (!outPath) return fail("rimu magcal: --out CAL.json is required ('-' = stdout)", 2);
  attitude::MagCalThresholds th;
  auto fe = args.number("--max-fit-error", th.max_fit_error_pct, 0, 100);
  if (!fe) return fail(fe.error().message, 2);
  auto cov = args.number("--min-coverage", th.min_coverage_pct, 0, 100);
  if (!cov) return fail(cov.error().message, 2);
  auto gap = args.number("--max-gap", th.max_gap_deg, 0, 180);
  if (!gap) return fail(gap.error().message, 2);
  th.max_fit_error_pct = *fe;
  th.min_coverage_pct = *cov;
  th.max_gap_deg = *gap;
  auto inOpt = inputOptions("magcal", args);
  if (!inOpt) return fail(inOpt.error().message, 2);

  const auto wPath = args.get("--weights");
  std::string source = wPath ? "fused" : "auto";
  if (const auto s = args.get("--source")) source = *s;
  if (auto s = attitude::AttitudeFeeder::checkSource(source); !s)
    return fail("rimu magcal: --source: " + s.error().message, 2);
  if (source == "stim") return fail("rimu magcal: the STIM300 has no magnetometer", 2);
  if (source == "fused" && !wPath)
    return fail("rimu magcal: --source fused needs --weights W (the fusion weights)", 2);
  fusion::Mounting mounting = fusion::Mounting::defaultCube(6);
  if (const auto mPath = args.get("--mounting")) {
    auto mText = readWholeFile(*mPath);
    if (!mText) return fail("rimu magcal: " + mText.error().message);
    auto m = fusion::Mounting::parse(*mText);
    if (!m) return fail("rimu magcal: " + *mPath + ": " + m.error().message);
    mounting = *m;
  }
  attitude::AttitudeFeeder feeder({}, source, mounting);
  std::unique_ptr<fusion::Fuser> fuser;
  if (wPath && source == "fused") {
    auto wText = readWholeFile(*wPath);
    if (!wText) return fail("rimu magcal: " + wText.error().message);
    auto table = fusion::readWeightTable(*wText);
    if (!table) return fail("rimu magcal: " + *wPath + ": " + table.error().message);
    if (!args.get("--mounting")) mounting = fusion::Mounting::defaultCube(int(table->boards()));
    auto f = fusion::Fuser::create(mounting, *table, {}, &feeder);
    if (!f) return fail("rimu magcal: " + f.error().message);
    fuser = std::move(*f);
  }
  std::vector<Eigen::Vector3d> mag;
  feeder.setSampleCallback([&mag](const attitude::MotionSample& s) {
    if (s.mag_uT.allFinite() && (mag.empty() || s.mag_uT != mag.back())) mag.push_back(s.mag_uT);
  });
  auto boardCal = loadCalibration("magcal", args);
  if (!boardCal) return fail(boardCal.error().message);
  auto input = InputFile::open("magcal", args.positional()[0], *inOpt);
  if (!input) return fail(input.error().message);
  auto out = OutputFile::open("magcal", outPath);
  if (!out) return fail(out.error().message);
  attitude::FeederInput is(fuser.get(), &feeder);
  // Board calibration (core/calib) between the decoder and everything else.
  std::unique_ptr<calib::Applier> calHolder;
  FrameSink* sink = withCalibration(*boardCal, mounting, &is, calHolder);
  if (auto st = input->decodeInto(*sink); !st) return fail(st.error().message);
  if (fuser) fuser->finish();
  const std::string name = input->path();
  if (!feeder.error().empty()) return fail("rimu magcal: " + name + ": " + feeder.error());
  auto cal = attitude::fitMagCalibration(mag, th);
  if (!cal) return fail("rimu magcal: " + name + ": " + cal.error().message);
  std::FILE* f = out->get();
  std::fputs(cal->toJson().c_str(), f);
  if (std::fflush(f) != 0 || std::ferror(f))
    return fail("rimu magcal: cannot write " + *outPath + ": " + std::strerror(errno));
  std::FILE* so = out->isStdout() ? stderr : stdout;
  const auto& c = *cal;
  std::fprintf(so, "source %s, %zu magnetometer samples\n", feeder.source().c_str(), c.samples);
  std::fprintf(so, "hard iron [uT]: %.3f %.3f %.3f\n", c.hard_iron_uT[0], c.hard_iron_uT[1],
               c.hard_iron_uT[2]);
  std::fprintf(so, "soft iron:\n");
  for (int i = 0; i < 3; ++i)
    std::fprintf(so, "  %9.6f %9.6f %9.6f\n", c.soft_iron(i, 0), c.soft_iron(i, 1),
                 c.soft_iron(i, 2));
  std::fprintf(so,
               "field %.2f uT, fit error %.3f %% (max %.2f), direction noise %.2f deg (max "
               "%.1f), coverage %.1f %% (min %.1f), "
               "largest gap %.1f deg (max %.1f)\n",
               c.field_uT, c.fit_error_pct, th.max_fit_error_pct, c.direction_noise_deg,
               th.max_direction_noise_deg, c.coverage_pct, th.min_coverage_pct, c.max_gap_deg,
               th.max_gap_deg);
  std::fprintf(so, "verdict: %s\n", c.verdict.c_str());
  return c.pass ? 0 : 3;
}

}  // namespace

const CommandSpec kMagcalCommand{
    "magcal",
    "magnetometer hard/soft-iron calibration with its quality",
    "rimu magcal INPUT --out CAL.json [OPTIONS]",
    "Fits an ellipsoid (Li & Griffiths 2004) to the magnetometer samples "
    "of INPUT (rotate the sensor through as many orientations as "
    "possible): hard-iron offset [uT], soft-iron matrix, field [uT], fit "
    "error [%], sphere coverage [%] and largest gap [deg], and a "
    "pass/fail verdict. Exit 0 on a pass, 3 on a fit that fails a "
    "threshold (the file is written either way).",
    kSpecs,
    "rimu magcal tumble.rimu --source b1 --out b1-mag.json",
    runMagcal};

}  // namespace rimu::cli
