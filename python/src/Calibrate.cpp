// SPDX-License-Identifier: GPL-3.0-or-later
// rimu.calibrate: per-board calibration of a recording as `rimu calibrate`
// runs it (core/calib/Calibrate.h, the run both share): the options, their
// order of checks and messages are the command's (app/cli/CalibrateCommand.cpp);
// the calibration comes back as the JSON text the command writes, parsed,
// with the report it prints; out= and header= write the command's files.
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "Bindings.h"
#include "Collector.h"
#include "Convert.h"
#include "calib/Calibrate.h"
#include "calib/Calibration.h"
#include "common/Files.h"
#include "record/RecordingReader.h"

namespace rimu::python {

namespace {

// `rimu calibrate`'s numeric option check (Args::number, Args::integer): in [min, max].
double inRange(const char* option, double v, double min, double max) {
  if (!std::isfinite(v) || v < min || v > max) raise(outOfRange("calibrate", option, v, min, max));
  return v;
}

// A path argument's text, "rimu calibrate: " before a read error.
std::string readText(const std::string& path) {
  return take(readWholeFile(path), "rimu calibrate: ");
}

// KIND[,KIND...]: a str as the command line's, or a sequence of kinds.
std::string kindList(const py::object& kinds) {
  if (py::isinstance<py::str>(kinds)) return kinds.cast<std::string>();
  std::string list;
  bool first = true;
  for (const auto& k : kinds) {
    list += (first ? "" : ",") + k.cast<std::string>();
    first = false;
  }
  return list;
}

// The command's writer: a file, or "-" for (Python's) stdout.
void writeOut(const std::string& path, const std::string& text) {
  if (path == "-") {
    py::module_::import("sys").attr("stdout").attr("write")(text);
    return;
  }
  if (auto st = writeWholeFile(path, text); !st) raise("rimu calibrate: " + st.error().message);
}

py::dict calibrate(const py::object& kindsArg, const py::object& inputPath,
                   const py::object& outPath, const py::object& inPath,
                   const std::string& reference, const py::object& latitude, double height,
                   int order, const py::object& mountingPath, const py::object& headerPath,
                   double rest_gyr, double rest_acc, double min_pose, bool turntable,
                   const py::object& ratesPath, const std::string& format, double rate,
                   const std::string& csv_columns, const std::string& csv_units,
                   int stim300_acc_range_g) {
  // The command's checks, in its order.
  const std::set<std::string> kinds =
      take(calib::parseKinds(kindList(kindsArg)), "rimu calibrate: ");
  const double lat =
      latitude.is_none() ? 40.85 : inRange("--latitude", latitude.cast<double>(), -90, 90);
  inRange("--height", height, -1000, 20000);
  inRange("--order", order, 1, 3);
  inRange("--rest-gyr", rest_gyr, 1e-6, 100);
  inRange("--rest-acc", rest_acc, 1e-6, 1000);
  inRange("--min-pose", min_pose, 0.1, 1e6);
  const auto [fmt, decoderOptions] =
      inputOptions("calibrate", format, rate, csv_columns, csv_units, stim300_acc_range_g);
  take(calib::checkReference(reference), "rimu calibrate: ");
  take(calib::checkKnownRateOptions(kinds, turntable, !ratesPath.is_none()), "rimu calibrate: ");
  calib::CalibrateOptions co;
  co.kinds = kinds;
  co.known_rates = turntable || !ratesPath.is_none();
  if (!ratesPath.is_none()) {
    const std::string p = fspath(ratesPath);
    co.rates = take(calib::parseKnownRates(readText(p)), "rimu calibrate: " + p + ": ");
  }
  if (!inPath.is_none()) {
    const std::string p = fspath(inPath);
    co.start = take(calib::parseCalibration(readText(p)), "rimu calibrate: " + p + ": ");
  }
  py::list warnings;  // what the command prints on stderr without failing
  if (const std::string note = calib::latitudeNote(kinds, !latitude.is_none()); !note.empty())
    warnings.append("rimu calibrate: " + note);
  co.fit.latitude_deg = lat;
  co.fit.height_m = height;
  co.fit.reference = reference;
  co.fit.thermal_order = order;
  co.rest.gyr_std_dps = rest_gyr;
  co.rest.acc_std_mg = rest_acc;
  co.rest.min_s = min_pose;
  if (!mountingPath.is_none()) {
    const std::string p = fspath(mountingPath);
    co.mounting_given = true;
    co.fit.mounting = take(fusion::Mounting::parse(readText(p)), "rimu calibrate: " + p + ": ");
  }
  const std::optional<std::string> out =
      outPath.is_none() ? std::nullopt : std::optional<std::string>(fspath(outPath));
  const std::optional<std::string> header =
      headerPath.is_none() ? std::nullopt : std::optional<std::string>(fspath(headerPath));

  const std::string path = fspath(inputPath);
  std::string error, report, json;
  std::optional<record::RecordingReader> reader;
  calib::Recording rec;
  std::optional<calib::CalibrateRun> run;
  {
    py::gil_scoped_release release;
    if (auto r = record::RecordingReader::open(path, fmt, decoderOptions); !r) {
      error = "rimu calibrate: " + r.error().message;
    } else {
      reader.emplace(std::move(*r));
      calib::Recorder recorder;
      if (auto st = reader->decodeInto(recorder); !st) {
        error = "rimu calibrate: " + st.error().message;
      } else {
        rec = recorder.take();
        auto done = calib::runCalibration(rec, reader->path(), co,
                                          [&report](const std::string& text) { report += text; });
        if (!done) {
          error = "rimu calibrate: " + done.error().message;
        } else {
          run.emplace(std::move(*done));
          json = calib::toJson(run->cal);
        }
      }
    }
  }
  // The decoder's warning comes before a refusal, as the command prints it.
  if (reader && !reader->decoder().stats().first_problem.empty())
    warnings.append("rimu calibrate: warning: " + reader->path() + ": " +
                    reader->decoder().stats().first_problem);
  if (!error.empty()) raise(error);

  const std::string cHeader = calib::toCHeader(run->cal);
  if (out) writeOut(*out, json);
  if (header) writeOut(*header, cHeader);
  if (out && *out != "-")
    report += "wrote " + *out + " (" + std::to_string(run->cal.boards.size()) + " boards)\n";

  py::dict result;
  result["path"] = reader->path();
  result["format"] = formats::formatName(reader->format());
  result["calibration"] = toPython(nlohmann::json::parse(json));
  result["json"] = json;
  result["c_header"] = cHeader;
  result["report"] = report;
  result["frames"] = rec.frames();
  result["rate_hz"] = rec.rate_hz;
  result["boards"] = rec.n_boards;
  result["stim300"] = rec.has_ref;
  py::list poses;
  for (const calib::Pose& p : run->poses) {
    py::dict d;
    d["t0_s"] = p.t0_s;
    d["t1_s"] = p.t1_s;
    d["first"] = p.first;
    d["last"] = p.last;
    const Vec3& f = p.acc[0];
    const double n = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    d["b1_up"] = py::make_tuple(f[0] / n, f[1] / n, f[2] / n);
    poses.append(d);
  }
  result["poses"] = poses;
  result["plateaus"] =
      run->plateaus ? py::object(py::int_(*run->plateaus)) : py::object(py::none());
  py::dict fits;
  for (const auto& [kind, text] : run->fits) fits[py::str(kind)] = text;
  result["fits"] = fits;
  result["warnings"] = warnings;
  return result;
}

}  // namespace

void bindCalibrate(py::module_& m) {
  m.def("calibrate", &calibrate, py::arg("kinds"), py::arg("path"), py::arg("out") = py::none(),
        py::arg("in_") = py::none(), py::arg("reference") = "stim",
        py::arg("latitude") = py::none(), py::arg("height") = 0.0, py::arg("order") = 1,
        py::arg("mounting") = py::none(), py::arg("header") = py::none(), py::arg("rest_gyr") = 0.3,
        py::arg("rest_acc") = 6.0, py::arg("min_pose") = 3.0, py::arg("turntable") = false,
        py::arg("rates") = py::none(), py::arg("format") = "auto", py::arg("rate") = 0.0,
        py::arg("csv_columns") = "", py::arg("csv_units") = "", py::arg("stim300_acc_range_g") = 10,
        R"doc(Per-board calibration of a cube recording (rimu calibrate KIND[,KIND...] INPUT).

kinds        "accel,align" or ["accel", "align"]: any of accel (bias mg, scale ppm,
             non-orthogonality mrad from >= 9 static poses, e.g. a tumble), gyro (bias deg/s
             from rest; scale ppm, non-orthogonality and alignment mrad against the reference
             during rotations, or from known rates with turntable / rates), align (board-to-body
             rotation mrad; needs accel, now or in in_), mag (magnetometer-to-body rotation mrad),
             latency (ms against the reference), thermal (bias per degC); they run in that order
path         the recording (a file, a session directory; any format rimu.read reads)
out          write the calibration JSON here, byte for byte the command's --out ("-": stdout)
in_          start from this calibration JSON (--in): kinds fitted now replace its items
reference    "stim" (the STIM300, default), "bN" (a master board) or "none": the reference of
             gyro scale / alignment, align, mag and latency
latitude     degrees, -90..90, for WGS-84 gravity and the Earth rate (default 40.85, Naples,
             with a note in warnings when accel, gyro or thermal use it)
height       metres above the ellipsoid, -1000..20000 (default 0)
order        thermal polynomial order 1..3 (default 1)
mounting     mounting JSON (docs/fusion.md; default: the reference cube of the recording's boards)
header       also write the firmware C header (rimu_calibration.h) here (--header)
rest_gyr     rest detector: gyro standard deviation limit, deg/s (1e-6..100, default 0.3)
rest_acc     rest detector: accelerometer standard deviation limit, mg (1e-6..1000, default 6)
min_pose     shortest static pose (and constant-rate plateau), s (0.1..1e6, default 3)
turntable    gyro without a reference from the built-in turntable rates (body x, y, z at +-10,
             +-50, +-150 deg/s, as rimu.simulate(profile="turntable")), matched in order to the
             constant-rate plateaus
rates        gyro as turntable, with your procedure's known rates from this CSV
             (wx_dps,wy_dps,wz_dps[,duration_s], docs/file-formats.md)
format, rate, csv_columns, csv_units, stim300_acc_range_g   as rimu.read

Returns a dict: calibration (the JSON document as dicts and lists), json (its text, what out
gets), c_header (the C header's text, what header gets), report (what the command prints on
stdout: the summary line, the static poses, the plateaus and each fit with its residuals, and
"wrote OUT (N boards)" when out is a file), fits ({kind: its report}), poses (t0_s, t1_s, first,
last frame, b1_up: board 1's unit up vector in sensor axes), plateaus (their number with
turntable / rates, else None), frames, rate_hz, boards, stim300, path, format, warnings (the
command's stderr notes). Runs without the GIL. Raises rimu.Error with the message
`rimu calibrate` prints for the same input (a recording without enough poses, motion or
temperature change is refused with what is missing).)doc");
}

}  // namespace rimu::python
