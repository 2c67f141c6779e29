// SPDX-License-Identifier: GPL-3.0-or-later
#include "calib/Calibrate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rimu::calib {

const std::vector<std::string>& calibrationKinds() {
  static const std::vector<std::string> kinds = {"accel", "gyro",    "align",
                                                 "mag",   "latency", "thermal"};
  return kinds;
}

Result<std::set<std::string>> parseKinds(const std::string& list) {
  std::set<std::string> kinds;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t comma = std::min(list.find(',', start), list.size());
    const std::string k = list.substr(start, comma - start);
    bool known = false;
    for (const auto& n : calibrationKinds()) known = known || n == k;
    if (!known)
      return Error{"unknown kind '" + k +
                   "' (expected accel, gyro, align, mag, latency or thermal, comma-separated)"};
    kinds.insert(k);
    start = comma + 1;
  }
  return kinds;
}

Status checkReference(const std::string& name) {
  if (name == "stim" || name == "none" ||
      (name.size() >= 2 && name[0] == 'b' &&
       name.find_first_not_of("0123456789", 1) == std::string::npos))
    return okStatus();
  return Error{"--reference '" + name + "' is not stim, none or a board id like b1"};
}

Status checkKnownRateOptions(const std::set<std::string>& kinds, bool turntable, bool ratesFile) {
  if (turntable && ratesFile)
    return Error{
        "--turntable and --rates FILE exclude each other (--turntable is the built-in rate list, "
        "--rates your own)"};
  if ((turntable || ratesFile) && !kinds.count("gyro"))
    return Error{
        "--turntable and --rates are for the gyro kind (rimu calibrate gyro INPUT --turntable, "
        "or --rates FILE)"};
  return okStatus();
}

std::string latitudeNote(const std::set<std::string>& kinds, bool latitudeGiven) {
  if (latitudeGiven || !(kinds.count("accel") || kinds.count("gyro") || kinds.count("thermal")))
    return "";
  return "note: --latitude not given: using 40.85 deg (Naples) for WGS-84 gravity and the Earth "
         "rate; give --latitude DEG for your site";
}

Result<CalibrateRun> runCalibration(const Recording& r, const std::string& name,
                                    const CalibrateOptions& o,
                                    const std::function<void(const std::string&)>& report) {
  if (r.frames() == 0) return Error{name + ": no sensor frames (is it a cube recording?)"};
  FitOptions fo = o.fit;
  if (!o.mounting_given) fo.mounting = fusion::Mounting::defaultCube(r.n_boards);

  CalibrateRun run;
  auto poses = detectPoses(r, o.rest);
  if (!poses) return Error{name + ": " + poses.error().message};
  run.poses = std::move(*poses);
  char line[256];
  std::snprintf(line, sizeof line, ": %zu frames at %.3f Hz, %d boards%s; %zu static poses\n",
                r.frames(), r.rate_hz, r.n_boards, r.has_ref ? ", STIM300" : "", run.poses.size());
  report(name + line);  // the name (a path, of any length) outside the buffer
  for (size_t k = 0; k < run.poses.size(); ++k) {
    const Pose& p = run.poses[k];
    const Vec3& f = p.acc[0];
    const double n = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    std::snprintf(line, sizeof line,
                  "  pose %2zu  t %8.2f..%8.2f s  b1 up (sensor) [% .3f % .3f % .3f]\n", k + 1,
                  p.t0_s, p.t1_s, f[0] / n, f[1] / n, f[2] / n);
    report(line);
  }

  run.cal = o.start;  // earlier items feed later kinds
  for (const auto& k : calibrationKinds()) {
    if (!o.kinds.count(k)) continue;
    Result<std::string> rep = Error{""};
    if (k == "accel") rep = fitAccel(r, run.poses, fo, run.cal);
    if (k == "gyro" && !o.known_rates) rep = fitGyro(r, run.poses, fo, run.cal);
    if (k == "gyro" && o.known_rates) {
      PlateauParams po;
      po.gyr_std_dps = o.rest.gyr_std_dps;
      po.min_s = o.rest.min_s;
      auto plateaus = detectPlateaus(r, po);
      if (!plateaus) return Error{name + ": " + plateaus.error().message};
      run.plateaus = plateaus->size();
      report(std::to_string(plateaus->size()) + " constant-rate plateaus\n");
      rep = fitGyroRates(r, run.poses, *plateaus, o.rates, fo, run.cal);
    }
    if (k == "align") rep = fitAlign(r, run.poses, fo, run.cal);
    if (k == "mag") rep = fitMagAlign(r, run.poses, fo, run.cal);
    if (k == "latency") rep = fitLatency(r, fo, run.cal);
    if (k == "thermal") rep = fitThermal(r, run.poses, fo, run.cal);
    if (!rep) return Error{name + ": " + rep.error().message};
    report(*rep);
    run.fits.emplace_back(k, std::move(*rep));
  }
  run.cal.source = run.cal.source.empty() ? name : run.cal.source + "; " + name;
  return run;
}

}  // namespace rimu::calib
