// SPDX-License-Identifier: GPL-3.0-or-later
// rimu.simulate: the virtual cube (core/sim) writing the bytes its firmware
// would, as `rimu simulate --out` does (same options, checks and messages;
// same seed, same bytes), to a file or into Python bytes.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "Bindings.h"
#include "Convert.h"
#include "common/Files.h"
#include "sim/Motion.h"
#include "sim/Simulator.h"
#include "sim/Truth.h"
#include "sim/VirtualDevice.h"

namespace rimu::python {

namespace {

py::object simulate(const py::object& outPath, const std::string& profile,
                    const std::optional<double>& duration, double rate,
                    const std::optional<double>& latitude, long long seed,
                    const std::vector<std::string>& faults, const py::object& configPath,
                    const py::object& truthPath) {
  // `rimu simulate`'s checks, in its order, with its messages.
  sim::SimConfig cfg = sim::defaultConfig();
  if (!configPath.is_none()) {
    const std::string path = fspath(configPath);
    const std::string text = take(readWholeFile(path), "rimu simulate: ");
    cfg = take(sim::parseConfig(text), "rimu simulate: " + path + ": ");
  }
  sim::SimOptions opt;
  const auto profiles = sim::motionProfileNames();
  if (std::find(profiles.begin(), profiles.end(), profile) == profiles.end())
    raise(notOneOf("simulate", "--profile", profile, profiles));
  opt.profile = profile;
  if (duration && !(*duration >= 1e-3 && *duration <= 1e7))
    raise(outOfRange("simulate", "--duration", *duration, 1e-3, 1e7));
  opt.duration_s = duration.value_or(0.0);  // 0: the profile's own length
  if (!(rate >= 1 && rate <= 2000)) raise(outOfRange("simulate", "--rate", rate, 1, 2000));
  opt.rate_hz = rate;
  if (latitude) {
    if (!(*latitude >= -90 && *latitude <= 90))
      raise(outOfRange("simulate", "--latitude", *latitude, -90, 90));
    opt.latitude_deg = *latitude;
  }
  if (seed < 0)
    raise("rimu simulate: --seed " + std::to_string(seed) + " is out of range (expected 0 to " +
          std::to_string(std::numeric_limits<long long>::max()) + ")");
  opt.seed = static_cast<uint64_t>(seed);
  opt.faults = faults;
  auto simulator = take(sim::Simulator::create(cfg, opt), "rimu simulate: ");
  std::unique_ptr<sim::TruthWriter> truth;
  if (!truthPath.is_none()) {
    truth = take(sim::TruthWriter::open(fspath(truthPath)), "rimu simulate: ");
    simulator->setTruthCallback(
        [t = truth.get()](double t_s, const sim::Kinematics& k) { t->write(t_s, k); });
  }
  const std::string path = outPath.is_none() ? std::string() : fspath(outPath);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(nullptr, std::fclose);
  if (!path.empty()) {
    file.reset(std::fopen(path.c_str(), "wb"));
    if (!file) raise("rimu simulate: cannot create " + path + ": " + std::strerror(errno));
  }
  sim::VirtualDevice dev(std::move(simulator), cfg, opt);

  std::vector<uint8_t> all, buf;  // all: the stream, when it goes to Python
  std::string error;
  uint64_t bytes = 0;
  {
    py::gil_scoped_release release;
    buf.reserve(1 << 21);
    for (bool more = true; more;) {
      buf.clear();
      more = dev.produce(dev.time_s() + 10.0, buf);
      bytes += buf.size();
      if (!file) {
        all.insert(all.end(), buf.begin(), buf.end());
      } else if (std::fwrite(buf.data(), 1, buf.size(), file.get()) != buf.size()) {
        error = "rimu simulate: cannot write " + path + ": " + std::strerror(errno);
        break;
      }
    }
    if (error.empty() && file && std::fflush(file.get()) != 0)
      error = "rimu simulate: cannot write " + path + ": " + std::strerror(errno);
    if (error.empty() && truth)
      if (auto st = truth->close(); !st) error = "rimu simulate: " + st.error().message;
  }
  if (!error.empty()) raise(error);
  if (!file) return py::bytes(reinterpret_cast<const char*>(all.data()), all.size());
  py::dict out;
  out["path"] = path;
  out["bytes"] = bytes;
  out["duration_s"] = dev.simulator().duration_s();
  out["rate_hz"] = dev.simulator().rate_hz();
  return out;
}

}  // namespace

void bindSimulate(py::module_& m) {
  m.def("simulate", &simulate, py::arg("out") = py::none(), py::arg("profile") = "static",
        py::arg("duration") = py::none(), py::arg("rate") = 125.0,
        py::arg("latitude") = py::none(), py::arg("seed") = 1,
        py::arg("faults") = std::vector<std::string>{}, py::arg("config") = py::none(),
        py::arg("truth") = py::none(),
        R"doc(Run the virtual cube and write the bytes its firmware would (rimu simulate --out).

out       path of the recording to write; None: the stream is returned as bytes
profile   motion: "static" (default), "turntable", "tumble", "flight"
duration  simulated seconds; None: the profile's own length (static 120 s)
rate      frame rate in Hz (default 125)
latitude  degrees, for gravity and Earth rate; None: the configuration's
seed      random seed (default 1); same seed, same bytes as the command line
faults    fault specs BOARD[.SENSOR[.AXIS]]:KIND@T_S[+DUR_S][:VALUE], e.g. ["b3.gyr.z:stuck@600"]
config    path of a simulator configuration (JSON, docs/sim-config.md); None: built in
truth     path to write the true attitude to (t_s,qw,qx,qy,qz,heading,pitch,roll)

Returns {path, bytes, duration_s, rate_hz} (or the stream as bytes when out is None). Runs
without the GIL. Raises rimu.Error with the message `rimu simulate` prints for the same
options.)doc");
}

}  // namespace rimu::python
