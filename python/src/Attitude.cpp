// SPDX-License-Identifier: GPL-3.0-or-later
// rimu.attitude: one IMU of a recording (or the cube fused on the fly)
// through the ESKF, as `rimu attitude` runs it (core/attitude/AttitudeFeeder.h):
// the options, their order of checks and messages are the command's
// (app/cli/AttitudeCommand.cpp); the estimates come back as NumPy arrays.
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "Bindings.h"
#include "Collector.h"
#include "Convert.h"
#include "NumberList.h"  // app/cli: the CLI's own parser of --noise
#include "attitude/AttitudeFeeder.h"
#include "calib/Calibration.h"
#include "common/Files.h"
#include "fusion/Fuser.h"
#include "fusion/WeightFiles.h"
#include "record/RecordingReader.h"

namespace rimu::python {

namespace {

constexpr double kDeg = std::numbers::pi / 180;

// `rimu attitude`'s numeric option check (Args::number): in [min, max].
double inRange(const char* option, double v, double min, double max) {
  if (!std::isfinite(v) || v < min || v > max) raise(outOfRange("attitude", option, v, min, max));
  return v;
}

// A path argument's text, "rimu attitude: " before a read error.
std::string readText(const py::object& path) {
  return take(readWholeFile(fspath(path)), "rimu attitude: ");
}

// --noise as the CLI parses it (app/cli/NumberList.h): "a,b,c", or a sequence of three numbers.
std::vector<double> noiseTriple(const py::object& noise) {
  std::string text;
  if (py::isinstance<py::str>(noise)) {
    text = noise.cast<std::string>();
  } else {
    for (const auto& v : noise) text += (text.empty() ? "" : ",") + shortest(v.cast<double>());
  }
  return take(cli::parseNumberList("--noise", text, 3, "ARW,BI,RRW"), "rimu attitude: ");
}

struct Estimates {
  std::vector<double> t, q, heading, pitch, roll, bias;
  std::vector<uint8_t> valid;
};

py::dict attitude(const py::object& inputPath, const py::object& weightsPath,
                  const py::object& sourceArg, const py::object& mountingPath,
                  const py::object& latitude, double height, double declination,
                  const py::object& magCalPath, const std::string& frame, const py::object& noise,
                  const py::object& allanPath, const py::object& accNoise,
                  const py::object& magNoise, const py::object& scaleNoise,
                  const py::object& calibrationPath, const std::string& format, double rate,
                  const std::string& csv_columns, const std::string& csv_units,
                  int stim300_acc_range_g, bool smooth, const py::object& smoothWindow,
                  const py::object& sets) {
  // The command's checks, in its order.
  if (frame != "ned" && frame != "enu") raise(notOneOf("attitude", "--frame", frame, {"ned", "enu"}));
  const auto [fmt, decoderOptions] =
      inputOptions("attitude", format, rate, csv_columns, csv_units, stim300_acc_range_g);
  const double lat =
      latitude.is_none() ? std::nan("") : inRange("--latitude", latitude.cast<double>(), -90, 90);
  inRange("--height", height, -1e4, 1e5);
  inRange("--declination", declination, -180, 180);

  attitude::EskfParams p;
  const bool noiseGiven = !noise.is_none();
  if (noiseGiven) {
    const std::vector<double> v = noiseTriple(noise);
    if (!(v[0] > 0) || v[1] < 0 || v[2] < 0)
      raise("rimu attitude: --noise: expected ARW > 0, BI >= 0, RRW >= 0");
    p = attitude::EskfParams::fromNoise(v[0] / 60 * kDeg, v[1] / 3600 * kDeg, v[2] / 3600 / 60 * kDeg);
  }
  auto orDefault = [](const py::object& o, double d) { return o.is_none() ? d : o.cast<double>(); };
  p.acc_noise_mps2_rthz = inRange("--acc-noise", orDefault(accNoise, p.acc_noise_mps2_rthz), 1e-6, 1e3);
  p.mag_noise_rad_rthz = inRange("--mag-noise", orDefault(magNoise, p.mag_noise_rad_rthz), 1e-6, 1e3);
  p.gyr_motion_noise_rthz =
      inRange("--scale-noise", orDefault(scaleNoise, p.gyr_motion_noise_rthz), 0, 10);
  p.declination_rad = declination * kDeg;
  p.height_m = height;
  if (std::isfinite(lat)) {
    p.latitude_rad = lat * kDeg;
    p.earth_rate = true;
  }
  // --set NAME=VALUE: any filter parameter, after every other option (as the command).
  auto applySets = [&sets](attitude::EskfParams& q) {
    if (sets.is_none()) return;
    for (const auto& [k, v] : sets.cast<py::dict>()) {
      const std::string name = py::str(k);
      if (auto st = q.set(name, v.cast<double>()); !st) raise("rimu attitude: --set: " + st.error().message);
    }
  };
  applySets(p);
  if (auto st = p.validate(); !st) raise("rimu attitude: " + st.error().message);

  const bool haveWeights = !weightsPath.is_none();
  std::string source = haveWeights ? "fused" : "auto";
  if (!sourceArg.is_none()) source = sourceArg.cast<std::string>();
  take(attitude::AttitudeFeeder::checkSource(source), "rimu attitude: --source: ");
  if (source == "fused" && !haveWeights)
    raise("rimu attitude: --source fused needs --weights W (the fusion weights)");

  fusion::Mounting mounting = fusion::Mounting::defaultCube(6);
  if (!mountingPath.is_none())
    mounting = take(fusion::Mounting::parse(readText(mountingPath)),
                    "rimu attitude: " + fspath(mountingPath) + ": ");
  std::optional<fusion::WeightTable> table;
  std::string wPath;
  if (haveWeights) {
    wPath = fspath(weightsPath);
    table = take(fusion::readWeightTable(readText(weightsPath)), "rimu attitude: " + wPath + ": ");
    if (mountingPath.is_none()) mounting = fusion::Mounting::defaultCube(int(table->boards()));
  }
  // The gyro process noise: noise, else the source's Allan parameters, else the defaults.
  std::string noiseFrom = noiseGiven ? "--noise" : "the defaults (a consumer MEMS gyro)";
  if (!noiseGiven) {
    std::optional<attitude::GyroNoise> gn;
    if (!allanPath.is_none()) {
      const std::string aPath = fspath(allanPath);
      const auto set = take(fusion::parseAllanJson(readText(allanPath), aPath), "rimu attitude: ");
      gn = take(attitude::gyroNoiseOfAllan(set, source, mounting, table ? &*table : nullptr),
                "rimu attitude: --allan: ");
    } else if (table) {
      gn = attitude::gyroNoiseOfSource(*table, source, wPath);
    }
    noiseFrom = attitude::applyGyroNoiseFrom(p, gn, noiseFrom);
    applySets(p);
    if (auto st = p.validate(); !st) raise("rimu attitude: " + st.error().message);
  } else if (!allanPath.is_none()) {
    raise("rimu attitude: give either --noise or --allan, not both");
  }
  attitude::AttitudeFeeder feeder(p, source, mounting);
  if (!smoothWindow.is_none() && !smooth) raise("rimu attitude: --smooth-window needs --smooth");
  const double window =
      inRange("--smooth-window", smoothWindow.is_none() ? 1800.0 : smoothWindow.cast<double>(), 1, 1e7);
  feeder.setSmoothing(smooth, window, std::min(600.0, window / 3));
  std::unique_ptr<fusion::Fuser> fuser;
  if (table && source == "fused")
    fuser = take(fusion::Fuser::create(mounting, *table, {}, &feeder), "rimu attitude: ");
  if (!magCalPath.is_none())
    feeder.setMagCalibration(take(attitude::MagCalibration::fromJson(readText(magCalPath)),
                                  "rimu attitude: " + fspath(magCalPath) + ": "));
  std::optional<calib::Calibration> boardCal;
  if (!calibrationPath.is_none())
    boardCal = take(calib::parseCalibration(readText(calibrationPath)),
                    "rimu attitude: " + fspath(calibrationPath) + ": ");

  // The estimates as the command writes them: a positive scalar part, heading in [0, 360).
  Estimates est;
  const bool enu = frame == "enu";
  feeder.setEstimateCallback([&est, enu](const attitude::AttitudeEstimate& e) {
    est.t.push_back(e.t_s);
    est.valid.push_back(e.valid ? 1 : 0);
    if (!e.valid) {
      const double nan = std::nan("");
      est.q.insert(est.q.end(), {nan, nan, nan, nan});
      est.bias.insert(est.bias.end(), {nan, nan, nan});
      est.heading.push_back(nan);
      est.pitch.push_back(nan);
      est.roll.push_back(nan);
      return;
    }
    Eigen::Quaterniond q = enu ? attitude::nedToEnu(e.q_nb) : e.q_nb;
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    Eigen::Vector3d hpr = attitude::headingPitchRoll(e.q_nb) / kDeg;
    if (hpr[0] < 0) hpr[0] += 360;
    est.q.insert(est.q.end(), {q.w(), q.x(), q.y(), q.z()});
    est.heading.push_back(hpr[0]);
    est.pitch.push_back(hpr[1]);
    est.roll.push_back(hpr[2]);
    est.bias.insert(est.bias.end(), {e.bias_radps[0], e.bias_radps[1], e.bias_radps[2]});
  });

  const std::string path = fspath(inputPath);
  std::string error;
  std::optional<record::RecordingReader> reader;
  {
    py::gil_scoped_release release;
    attitude::FeederInput in(fuser.get(), &feeder);
    std::unique_ptr<calib::Applier> applier;
    FrameSink* sink = &in;
    if (boardCal) {
      applier = std::make_unique<calib::Applier>(*boardCal, mounting, &in);
      sink = applier.get();
    }
    if (auto r = record::RecordingReader::open(path, fmt, decoderOptions); !r) {
      error = "rimu attitude: " + r.error().message;
    } else {
      reader.emplace(std::move(*r));
      if (auto st = reader->decodeInto(*sink); !st) error = "rimu attitude: " + st.error().message;
      if (fuser) fuser->finish();
      feeder.finish();
    }
  }
  if (!error.empty()) raise(error);
  const std::string name = reader->path();
  if (!feeder.error().empty()) raise("rimu attitude: " + name + ": " + feeder.error());
  if (feeder.samples() == 0)
    raise("rimu attitude: " + name + ": no samples of source " + feeder.source() + " (format " +
          formats::formatName(reader->format()) + ")");

  const auto n = static_cast<py::ssize_t>(est.t.size());
  py::dict out;
  out["path"] = name;
  out["format"] = formats::formatName(reader->format());
  out["source"] = feeder.source();
  out["frame"] = frame;
  out["t_s"] = toArray(std::move(est.t));
  out["q"] = toArray(std::move(est.q), {n, 4});
  out["heading_deg"] = toArray(std::move(est.heading));
  out["pitch_deg"] = toArray(std::move(est.pitch));
  out["roll_deg"] = toArray(std::move(est.roll));
  out["bias_radps"] = toArray(std::move(est.bias), {n, 3});
  out["valid"] = toArray(std::move(est.valid)).attr("astype")("bool");
  // The command's summary lines.
  py::dict gyro;
  gyro["arw_deg_rth"] = p.gyr_arw_radps_rthz / kDeg * 60;
  gyro["bi_deg_h"] = p.gyr_bi_radps / kDeg * 3600;
  gyro["rrw_deg_h_rth"] = p.gyr_rrw_radps2_rthz / kDeg * 3600 * 60;
  gyro["from"] = noiseFrom;
  out["gyro_noise"] = gyro;
  const auto& c = feeder.filter().counters();
  const Eigen::Vector3d b = feeder.filter().gyroBias() / kDeg;
  out["samples"] = feeder.samples();
  out["gravity_updates"] = c.gravity_updates;
  out["gravity_rejected"] = c.gravity_rejected;
  out["mag_updates"] = c.mag_updates;
  out["mag_rejected"] = c.mag_rejected;
  out["rest_updates"] = c.rest_updates;
  out["bias_dps"] = py::make_tuple(b[0], b[1], b[2]);
  out["time_errors"] = feeder.timeErrors();
  py::list warnings;
  const DecodeStats& ds = reader->decoder().stats();
  if (!ds.first_problem.empty())
    warnings.append("rimu attitude: warning: " + name + ": " + ds.first_problem);
  if (feeder.timeErrors() > 0)
    warnings.append("rimu attitude: warning: " + name + ": " + std::to_string(feeder.timeErrors()) +
                    " samples whose time did not increase (not propagated)");
  out["warnings"] = warnings;
  return out;
}

}  // namespace

void bindAttitude(py::module_& m) {
  m.def("attitude", &attitude, py::arg("path"), py::arg("weights") = py::none(),
        py::arg("source") = py::none(), py::arg("mounting") = py::none(),
        py::arg("latitude") = py::none(), py::arg("height") = 0.0, py::arg("declination") = 0.0,
        py::arg("mag_cal") = py::none(), py::arg("frame") = "ned", py::arg("noise") = py::none(),
        py::arg("allan") = py::none(), py::arg("acc_noise") = py::none(),
        py::arg("mag_noise") = py::none(), py::arg("scale_noise") = py::none(),
        py::arg("calibration") = py::none(), py::arg("format") = "auto", py::arg("rate") = 0.0,
        py::arg("csv_columns") = "", py::arg("csv_units") = "",
        py::arg("stim300_acc_range_g") = 10, py::arg("smooth") = false,
        py::arg("smooth_window") = py::none(), py::arg("set") = py::none(),
        R"doc(Attitude of the fused cube or one IMU with the error-state Kalman filter (rimu attitude).

path         the recording or CSV (the CLI's --input; any format rimu.read reads)
weights      weight table: fuse the cube's boards on the fly (source "fused")
source       "fused", "bN", "imu" or "stim" (default: fused with weights, else the only IMU)
mounting     mounting JSON for fused / bN (default: the reference cube)
latitude     degrees, -90..90: Earth-rate compensation and WGS-84 gravity (default: none)
height       metres above the ellipsoid for gravity (default 0)
declination  magnetic declination in degrees, east positive (default 0)
mag_cal      magnetometer calibration JSON from rimu magcal
frame        output quaternion frame: "ned" (body->NED, default) or "enu"
noise        gyro Allan parameters "ARW,BI,RRW" or (ARW, BI, RRW) in deg/sqrt(h), deg/h,
             deg/h/sqrt(h) (default: from allan, else from the weights' noise, else a consumer
             MEMS gyro's)
allan        per-board Allan result (rimu allan --json): the source's gyro noise
acc_noise    gravity-update noise density, m/s^2/sqrt(Hz) (default 0.5)
mag_noise    heading-update noise density, rad/sqrt(Hz) (default 0.5)
scale_noise  rate-proportional gyro noise, 1/sqrt(Hz) (default 0.005)
calibration  board calibration JSON from rimu calibrate, applied before anything else
format, rate, csv_columns, csv_units, stim300_acc_range_g   as rimu.read
smooth       offline: the Rauch-Tung-Striebel smoother over the run (rimu attitude --smooth)
smooth_window  with smooth: block length in s (default 1800; each block sees the next
             min(600 s, a third of it))
set          {name: value}: any filter parameter of docs/attitude.md in SI (--set NAME=VALUE),
             e.g. {"mag_noise_rad_rthz": 0.3}

Returns a dict, one row per input sample as the CLI's CSV: t_s, q (N, 4: qw, qx, qy, qz, qw >= 0),
heading_deg ([0, 360)), pitch_deg, roll_deg (ZYX angles of body->NED whatever the frame),
bias_radps (N, 3), valid (False before the filter is initialised: NaN rows); and the command's
summary: gyro_noise (arw_deg_rth, bi_deg_h, rrw_deg_h_rth, from), samples, gravity_updates,
gravity_rejected, mag_updates, mag_rejected, rest_updates, bias_dps, time_errors, warnings,
source, frame, path, format. Runs without the GIL. Raises rimu.Error with the message
`rimu attitude` prints for the same input.)doc");
}

}  // namespace rimu::python
