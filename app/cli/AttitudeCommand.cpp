// SPDX-License-Identifier: GPL-3.0-or-later
// rimu attitude: one IMU of a recording (or the fused cube, fused on the fly)
// through the ESKF (core/attitude/Eskf.h); one estimate per input sample.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "Args.h"
#include "CalibrationOption.h"
#include "Commands.h"
#include "InputFile.h"
#include "NumberList.h"
#include "attitude/AttitudeFeeder.h"
#include "common/Files.h"
#include "formats/FormatDetect.h"
#include "fusion/Fuser.h"
#include "fusion/WeightFiles.h"

namespace rimu::cli {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// The filter's default gyro noise (attitude::EskfParams) as --noise takes
// it, "ARW,BI,RRW" in deg/sqrt(h), deg/h, deg/h/sqrt(h): the help says what
// the command then prints (rad/sqrt(s) -> deg/sqrt(h): x 60 / kDeg; rad/s ->
// deg/h: x 3600 / kDeg; rad/s/sqrt(s) -> deg/h/sqrt(h): x 3600 x 60 / kDeg).
std::string defaultNoiseText() {
  const attitude::EskfParams d;
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.4g,%.4g,%.4g", d.gyr_arw_radps_rthz / kDeg * 60,
                d.gyr_bi_radps / kDeg * 3600, d.gyr_rrw_radps2_rthz / kDeg * 3600 * 60);
  return buf;
}

const std::vector<OptionSpec> kSpecs = withInputOptions({
    calibrationOptionSpec(),
    {"--input", "FILE", "recording or CSV to read (any format the decoders read)"},
    {"--output", "OUT",
     "estimates as CSV t_s,qw,qx,qy,qz,heading,pitch,roll,bgx,bgy,bgz "
     "(angles deg, bias rad/s; '-' = stdout)"},
    {"--source", "S",
     "fused | bN | imu | stim (default: fused with --weights, else the only IMU in the input)"},
    {"--weights", "W", "weight table: fuse the cube's boards on the fly (source fused)"},
    {"--mounting", "M", "mounting JSON for fused / bN (default: the reference cube)"},
    {"--latitude", "DEG", "latitude [deg, -90..90]: Earth-rate compensation and WGS-84 gravity"},
    {"--height", "M", "height above the ellipsoid [m] for gravity (default 0)"},
    {"--declination", "DEG", "magnetic declination [deg, east positive] (default 0)"},
    {"--mag-cal", "CAL", "magnetometer calibration JSON from rimu magcal"},
    {"--frame", "F", "output quaternion frame: ned (body->NED, default) or enu (body->ENU)"},
    {"--noise", "ARW,BI,RRW",
     "gyro Allan parameters: ARW [deg/sqrt(h)], BI [deg/h], RRW [deg/h/sqrt(h)] (default: from "
     "--allan, else from --weights' noise, else " +
         defaultNoiseText() + ": a consumer MEMS gyro)"},
    {"--allan", "A.json",
     "per-board Allan result (rimu allan --json): the gyro noise of the source (board bN, or the "
     "fused cube predicted with --weights) sets the filter's process noise"},
    {"--acc-noise", "D", "gravity-update noise density [m/s^2/sqrt(Hz)] (default 0.5)"},
    {"--mag-noise", "D", "heading-update noise density [rad/sqrt(Hz)] (default 0.5)"},
    {"--smooth", "",
     "offline: Rauch-Tung-Striebel smoother (forward filter, then a backward pass), so every "
     "sample's attitude uses the samples after it too; runs longer than --smooth-window + 600 s "
     "are smoothed in overlapping blocks"},
    {"--smooth-window", "S",
     "with --smooth: block length [s] (default 1800; each block also sees the next 600 s or a "
     "third of S, whichever is less; memory about 1 KB per sample held)"},
    {"--set", "NAME=VALUE",
     "set any filter parameter of docs/attitude.md (SI; repeatable), e.g. --set "
     "mag_noise_rad_rthz=0.3",
     true},
    {"--scale-noise", "K", "rate-proportional gyro noise [1/sqrt(Hz)] (default 0.005)"},
});

}  // namespace

namespace {

// --set NAME=VALUE, repeatable: any numeric EskfParams field, after every other option.
Status applySets(const Args& args, attitude::EskfParams& p) {
  for (const auto& kv : args.all("--set")) {
    const auto eq = kv.find('=');
    const std::string value = eq == std::string::npos ? std::string() : kv.substr(eq + 1);
    char* end = nullptr;
    const double v = value.empty() ? 0 : std::strtod(value.c_str(), &end);
    if (value.empty() || end == nullptr || *end != '\0')
      return Error{"rimu attitude: --set \"" + kv + "\": expected NAME=NUMBER"};
    if (auto st = p.set(kv.substr(0, eq), v); !st)
      return Error{"rimu attitude: --set: " + st.error().message};
  }
  return okStatus();
}

int runAttitude(const Args& args) {
  if (!args.positional().empty())
    return fail("rimu attitude: unexpected argument \"" + args.positional()[0] +
                    "\" (the input is --input FILE; see 'rimu attitude --help')",
                2);
  const auto inPath = args.get("--input");
  if (!inPath) return fail("rimu attitude: --input FILE is required", 2);
  const auto outPath = args.get("--output");
  if (!outPath) return fail("rimu attitude: --output OUT is required ('-' = stdout)", 2);
  auto frame = args.choice("--frame", "ned", {"ned", "enu"});
  if (!frame) return fail(frame.error().message, 2);
  auto inOpt = inputOptions("attitude", args);
  if (!inOpt) return fail(inOpt.error().message, 2);
  auto lat = args.number("--latitude", std::nan(""), -90, 90);
  if (!lat) return fail(lat.error().message, 2);
  auto height = args.number("--height", 0, -1e4, 1e5);
  if (!height) return fail(height.error().message, 2);
  auto decl = args.number("--declination", 0, -180, 180);
  if (!decl) return fail(decl.error().message, 2);

  attitude::EskfParams p;
  const bool noiseGiven = args.has("--noise");
  if (const auto n = args.get("--noise")) {
    auto v = parseNumberList("--noise", *n, 3, "ARW,BI,RRW");
    if (!v) return fail("rimu attitude: " + v.error().message, 2);
    if (!((*v)[0] > 0) || (*v)[1] < 0 || (*v)[2] < 0)
      return fail("rimu attitude: --noise: expected ARW > 0, BI >= 0, RRW >= 0", 2);
    // deg/sqrt(h) -> rad/sqrt(s); deg/h -> rad/s; deg/h/sqrt(h) -> rad/s/sqrt(s).
    p = attitude::EskfParams::fromNoise((*v)[0] / 60 * kDeg, (*v)[1] / 3600 * kDeg,
                                        (*v)[2] / 3600 / 60 * kDeg);
  }
  auto accN = args.number("--acc-noise", p.acc_noise_mps2_rthz, 1e-6, 1e3);
  if (!accN) return fail(accN.error().message, 2);
  auto magN = args.number("--mag-noise", p.mag_noise_rad_rthz, 1e-6, 1e3);
  if (!magN) return fail(magN.error().message, 2);
  auto scN = args.number("--scale-noise", p.gyr_motion_noise_rthz, 0, 10);
  if (!scN) return fail(scN.error().message, 2);
  p.acc_noise_mps2_rthz = *accN;
  p.mag_noise_rad_rthz = *magN;
  p.gyr_motion_noise_rthz = *scN;
  p.declination_rad = *decl * kDeg;
  p.height_m = *height;
  if (std::isfinite(*lat)) {
    p.latitude_rad = *lat * kDeg;
    p.earth_rate = true;
  }
  if (auto st = applySets(args, p); !st) return fail(st.error().message, 2);
  if (auto st = p.validate(); !st) return fail("rimu attitude: " + st.error().message, 2);

  const auto wPath = args.get("--weights");
  std::string source = wPath ? "fused" : "auto";
  if (const auto s = args.get("--source")) source = *s;
  if (auto s = attitude::AttitudeFeeder::checkSource(source); !s)
    return fail("rimu attitude: --source: " + s.error().message, 2);
  if (source == "fused" && !wPath)
    return fail("rimu attitude: --source fused needs --weights W (the fusion weights)", 2);

  fusion::Mounting mounting = fusion::Mounting::defaultCube(6);
  if (const auto mPath = args.get("--mounting")) {
    auto mText = readWholeFile(*mPath);
    if (!mText) return fail("rimu attitude: " + mText.error().message);
    auto m = fusion::Mounting::parse(*mText);
    if (!m) return fail("rimu attitude: " + *mPath + ": " + m.error().message);
    mounting = *m;
  }
  std::unique_ptr<attitude::AttitudeFeeder> feeder;
  std::unique_ptr<fusion::Fuser> fuser;
  std::optional<fusion::WeightTable> table;
  if (wPath) {
    auto wText = readWholeFile(*wPath);
    if (!wText) return fail("rimu attitude: " + wText.error().message);
    auto t = fusion::readWeightTable(*wText);
    if (!t) return fail("rimu attitude: " + *wPath + ": " + t.error().message);
    table = std::move(*t);
    if (!args.get("--mounting")) mounting = fusion::Mounting::defaultCube(int(table->boards()));
  }
  // The gyro process noise: --noise, else the Allan parameters of the source
  // (--allan, or the noise the weight table carries), else the defaults.
  std::string noiseFrom = noiseGiven ? "--noise" : "the defaults (a consumer MEMS gyro)";
  if (!noiseGiven) {
    std::optional<attitude::GyroNoise> gn;
    if (const auto aPath = args.get("--allan")) {
      auto aText = readWholeFile(*aPath);
      if (!aText) return fail("rimu attitude: " + aText.error().message);
      auto set = fusion::parseAllanJson(*aText, *aPath);
      if (!set) return fail("rimu attitude: " + set.error().message);
      auto n = attitude::gyroNoiseOfAllan(*set, source, mounting, table ? &*table : nullptr);
      if (!n) return fail("rimu attitude: --allan: " + n.error().message, 2);
      gn = *n;
    } else if (table) {
      gn = attitude::gyroNoiseOfSource(*table, source, *wPath);
    }
    noiseFrom = attitude::applyGyroNoiseFrom(p, gn, noiseFrom);
    if (auto st = applySets(args, p); !st) return fail(st.error().message, 2);
    if (auto st = p.validate(); !st) return fail("rimu attitude: " + st.error().message, 2);
  } else if (args.has("--allan")) {
    return fail("rimu attitude: give either --noise or --allan, not both", 2);
  }
  feeder = std::make_unique<attitude::AttitudeFeeder>(p, source, mounting);
  if (args.has("--smooth-window") && !args.has("--smooth"))
    return fail("rimu attitude: --smooth-window needs --smooth", 2);
  auto smoothWin = args.number("--smooth-window", 1800, 1, 1e7);
  if (!smoothWin) return fail(smoothWin.error().message, 2);
  feeder->setSmoothing(args.has("--smooth"), *smoothWin, std::min(600.0, *smoothWin / 3));
  if (table && source == "fused") {
    auto f = fusion::Fuser::create(mounting, *table, {}, feeder.get());
    if (!f) return fail("rimu attitude: " + f.error().message);
    fuser = std::move(*f);
  }
  if (const auto cPath = args.get("--mag-cal")) {
    auto cText = readWholeFile(*cPath);
    if (!cText) return fail("rimu attitude: " + cText.error().message);
    auto cal = attitude::MagCalibration::fromJson(*cText);
    if (!cal) return fail("rimu attitude: " + *cPath + ": " + cal.error().message);
    feeder->setMagCalibration(*cal);
  }
  // --calibration (core/calib) acts on the boards' frames before fusion; a
  // correction of the samples themselves would go into feeder->setCorrection().

  auto boardCal = loadCalibration("attitude", args);
  if (!boardCal) return fail(boardCal.error().message);
  auto input = InputFile::open("attitude", *inPath, *inOpt);
  if (!input) return fail(input.error().message);
  auto out = OutputFile::open("attitude", outPath);
  if (!out) return fail(out.error().message);
  std::FILE* f = out->get();
  {
    std::FILE* so = out->isStdout() ? stderr : stdout;
    // rad/sqrt(s) -> deg/sqrt(h); rad/s -> deg/h; rad/s/sqrt(s) -> deg/h/sqrt(h).
    std::fprintf(
        so, "gyro noise: ARW %.4g deg/sqrt(h), BI %.4g deg/h, RRW %.4g deg/h/sqrt(h) from %s\n",
        p.gyr_arw_radps_rthz / kDeg * 60, p.gyr_bi_radps / kDeg * 3600,
        p.gyr_rrw_radps2_rthz / kDeg * 3600 * 60, noiseFrom.c_str());
  }
  std::fputs("t_s,qw,qx,qy,qz,heading,pitch,roll,bgx,bgy,bgz\n", f);
  const bool enu = *frame == "enu";
  feeder->setEstimateCallback([f, enu](const attitude::AttitudeEstimate& e) {
    if (!e.valid) {
      std::fprintf(f, "%.6f,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan\n", e.t_s);
      return;
    }
    Eigen::Quaterniond q = enu ? attitude::nedToEnu(e.q_nb) : e.q_nb;
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    Eigen::Vector3d hpr = attitude::headingPitchRoll(e.q_nb) / kDeg;
    if (hpr[0] < 0) hpr[0] += 360;
    std::fprintf(f, "%.6f,%.9f,%.9f,%.9f,%.9f,%.6f,%.6f,%.6f,%.9e,%.9e,%.9e\n", e.t_s, q.w(), q.x(),
                 q.y(), q.z(), hpr[0], hpr[1], hpr[2], e.bias_radps[0], e.bias_radps[1],
                 e.bias_radps[2]);
  });
  attitude::FeederInput is(fuser.get(), feeder.get());
  // Board calibration (core/calib) between the decoder and everything else.
  std::unique_ptr<calib::Applier> calHolder;
  FrameSink* sink = withCalibration(*boardCal, mounting, &is, calHolder);
  if (auto st = input->decodeInto(*sink); !st) return fail(st.error().message);
  if (fuser) fuser->finish();
  feeder->finish();
  if (std::fflush(f) != 0 || std::ferror(f))
    return fail("rimu attitude: cannot write " + *outPath + ": " + std::strerror(errno));
  const std::string name = input->path();
  const DecodeStats& ds = input->decoder().stats();
  if (!ds.first_problem.empty())
    std::fprintf(stderr, "rimu attitude: warning: %s: %s\n", name.c_str(),
                 ds.first_problem.c_str());
  if (!feeder->error().empty()) return fail("rimu attitude: " + name + ": " + feeder->error());
  if (feeder->samples() == 0)
    return fail("rimu attitude: " + name + ": no samples of source " + feeder->source() +
                " (format " + formats::formatName(input->format()) + ")");
  if (feeder->timeErrors() > 0)
    std::fprintf(stderr,
                 "rimu attitude: warning: %s: %llu samples whose time did not increase "
                 "(not propagated)\n",
                 name.c_str(), (unsigned long long)feeder->timeErrors());
  const auto& c = feeder->filter().counters();
  const Eigen::Vector3d b = feeder->filter().gyroBias() / kDeg;
  std::FILE* so = out->isStdout() ? stderr : stdout;
  std::fprintf(so,
               "samples=%llu source=%s gravity_updates=%llu gravity_rejected=%llu "
               "mag_updates=%llu mag_rejected=%llu rest_updates=%llu bias_dps=%.4f,%.4f,%.4f\n",
               (unsigned long long)feeder->samples(), feeder->source().c_str(),
               (unsigned long long)c.gravity_updates, (unsigned long long)c.gravity_rejected,
               (unsigned long long)c.mag_updates, (unsigned long long)c.mag_rejected,
               (unsigned long long)c.rest_updates, b[0], b[1], b[2]);
  return 0;
}

}  // namespace

const CommandSpec kAttitudeCommand{
    "attitude",
    "attitude (ESKF) of the fused cube or one IMU: quaternion, heading/pitch/roll, gyro bias",
    "rimu attitude --input FILE --output EST.csv [OPTIONS]",
    "Estimates the attitude (body->NED quaternion, heading/pitch/roll, gyro bias) "
    "with the error-state Kalman filter of docs/attitude.md: one row per input "
    "sample. Heading in [0, 360) deg, ZYX Euler angles of the body->NED "
    "quaternion whatever --frame says.",
    kSpecs,
    "rimu attitude --input run.rimu --weights w.json --allan allan.json "
    "--latitude 40.85 --output est.csv",
    runAttitude};

}  // namespace rimu::cli
