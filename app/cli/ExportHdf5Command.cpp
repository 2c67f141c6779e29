// SPDX-License-Identifier: GPL-3.0-or-later
// rimu export-hdf5: a recording as HDF5 for MATLAB and Python users (HDF5 C
// API, Debian libhdf5-dev). Layout (docs/file-formats.md "HDF5 export"):
//   /                     attributes rimu_version, input, format; from DEVICE_INFO
//                         device_serial, firmware, device_rate_hz; from a session's
//                         manifest start_utc, start_unix_s
//   /boards/time_s        the cube boards' time grid [s]
//   /boards/b1            attributes serial, face (DEVICE_INFO)
//   /boards/b1/gyr.x ...  one float64 dataset per channel, attribute "units"
//   /stim/time_s, /stim/gyr.x ...   /ahrs/..., /imu/..., /fused/...
// Each group shares one regular time grid; missing samples are NaN.
#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "Args.h"
#include "Commands.h"
#include "InputFile.h"
#include "common/Files.h"
#include "common/Time.h"
#include "formats/ChannelCollector.h"
#include "formats/CsvDecoder.h"
#include "model/Cube.h"
#include "record/Manifest.h"

namespace rimu::cli {
namespace {

const std::vector<OptionSpec> kSpecs = withInputOptions(
    {
        {"--out", "FILE.h5", "the HDF5 file to write (replaced if it exists)"},
        {"--channels", "GLOBS", "channels to export, comma-separated globs (default: all, '*')"},
        {"--skip", "S", "drop the first S seconds of the recording (seconds, default 0)"},
    },
    "nominal sample rate in Hz of CSV inputs without DEVICE_INFO (default: from the data)");

// RAII for HDF5 ids.
struct H5 {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  H5(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~H5() {
    if (id >= 0 && close) close(id);
  }
  H5(const H5&) = delete;
  H5& operator=(const H5&) = delete;
  bool ok() const { return id >= 0; }
};

bool stringAttr(hid_t obj, const char* name, const std::string& value) {
  H5 type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.ok() || H5Tset_size(type.id, std::max<size_t>(1, value.size())) < 0) return false;
  H5Tset_strpad(type.id, H5T_STR_NULLTERM);
  H5 space(H5Screate(H5S_SCALAR), H5Sclose);
  H5 attr(H5Acreate2(obj, name, type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) return false;
  std::string v = value.empty() ? std::string(1, '\0') : value;
  return H5Awrite(attr.id, type.id, v.data()) >= 0;
}
bool doubleAttr(hid_t obj, const char* name, double value) {
  H5 space(H5Screate(H5S_SCALAR), H5Sclose);
  H5 attr(H5Acreate2(obj, name, H5T_IEEE_F64LE, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  return attr.ok() && H5Awrite(attr.id, H5T_NATIVE_DOUBLE, &value) >= 0;
}

bool dataset(hid_t group, const std::string& name, const std::vector<double>& v,
             const std::string& units, double rate_hz) {
  const hsize_t n = v.size();
  H5 space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  H5 dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (n > 0) {
    const hsize_t chunk = std::min<hsize_t>(n, 65536);
    H5Pset_chunk(dcpl.id, 1, &chunk);
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
      H5Pset_shuffle(dcpl.id);
      H5Pset_deflate(dcpl.id, 4);
    }
  }
  H5 ds(
      H5Dcreate2(group, name.c_str(), H5T_IEEE_F64LE, space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT),
      H5Dclose);
  if (!ds.ok()) return false;
  if (n > 0 && H5Dwrite(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    return false;
  return stringAttr(ds.id, "units", units) &&
         (rate_hz <= 0 || doubleAttr(ds.id, "rate_hz", rate_hz));
}

// "b3.gyr.x" -> group "boards/b3", dataset "gyr.x", time group "boards";
// "stim.gyr.x" -> "stim", "gyr.x", "stim".
void place(const std::string& channel, std::string* group, std::string* name,
           std::string* timeGroup) {
  const auto dot = channel.find('.');
  const std::string src = dot == std::string::npos ? channel : channel.substr(0, dot);
  *name = dot == std::string::npos ? "value" : channel.substr(dot + 1);
  bool board = src.size() >= 2 && src[0] == 'b';
  for (size_t i = 1; board && i < src.size(); ++i) board = src[i] >= '0' && src[i] <= '9';
  *timeGroup = board ? "boards" : src;
  *group = board ? "boards/" + src : src;
}

// The collector's input, keeping the newest DEVICE_INFO for the attributes.
struct InfoTee final : FrameSink {
  FrameSink* next = nullptr;
  std::optional<DeviceInfo> info;
  void onDeviceInfo(const DeviceInfo& i) override {
    info = i;
    next->onDeviceInfo(i);
  }
  void onSensorFrame(const SensorFrame& f) override { next->onSensorFrame(f); }
  void onStimSample(const StimSample& x) override { next->onStimSample(x); }
  void onAhrsSample(const AhrsSample& a) override { next->onAhrsSample(a); }
  void onImuSample(const ImuSample& x) override { next->onImuSample(x); }
  void onFusedSample(const FusedSample& x) override { next->onFusedSample(x); }
};

// The recorder's manifest of the session INPUT is (or whose stream it is).
std::optional<record::Manifest> sessionManifest(const std::string& arg) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path dir = fs::is_directory(arg, ec) ? fs::path(arg) : fs::path(arg).parent_path();
  if (dir.empty()) dir = ".";
  const fs::path m = dir / record::kManifestName;
  if (!fs::exists(m, ec)) return std::nullopt;
  auto text = readWholeFile(m.string(), 16u << 20);
  if (!text) return std::nullopt;
  auto parsed = record::parseManifest(*text, m.string());
  if (!parsed) return std::nullopt;
  if (!fs::is_directory(arg, ec) && !fs::equivalent(dir / parsed->stream, arg, ec))
    return std::nullopt;  // another file beside a session's stream
  return *parsed;
}

}  // namespace

namespace {

int runExportHdf5(const Args& args) {
  if (args.positional().size() != 1)
    return fail("rimu export-hdf5: expected exactly one INPUT (see 'rimu export-hdf5 --help')", 2);
  const auto out = args.get("--out");
  if (!out || out->empty()) return fail("rimu export-hdf5: --out FILE.h5 is required", 2);
  auto skip = args.number("--skip", 0, 0, 1e9);
  if (!skip) return fail(skip.error().message, 2);
  auto inOpt = inputOptions("export-hdf5", args);
  if (!inOpt) return fail(inOpt.error().message, 2);
  const double* rate = &inOpt->rate_hz;
  auto input = InputFile::open("export-hdf5", args.positional()[0], *inOpt);
  if (!input) return fail(input.error().message);
  formats::CollectorOptions copt;
  copt.channels = args.get("--channels").value_or("*");
  copt.skip_s = *skip;
  copt.rate_hz = *rate;
  formats::ChannelCollector collector(copt);
  InfoTee tee;
  tee.next = &collector;
  if (auto st = input->decodeInto(tee); !st) return fail(st.error().message);
  if (auto s = collector.finish(); !s)
    return fail("rimu export-hdf5: " + input->path() + ": " + s.error().message);
  for (const auto& w : collector.warnings())
    std::fprintf(stderr, "rimu export-hdf5: warning: %s: %s\n", input->path().c_str(), w.c_str());

  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are ours to report, in one line
  H5 file(H5Fcreate(out->c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) return fail("rimu export-hdf5: " + *out + ": cannot create the HDF5 file");
  const std::string what = "rimu export-hdf5: " + *out + ": write failed";
  if (!stringAttr(file.id, "rimu_version", RIMU_VERSION) ||
      !stringAttr(file.id, "input", input->path()) ||
      !stringAttr(file.id, "format", formats::formatName(input->format())))
    return fail(what + " (file attributes)");
  // Who and when (issue #17 item 12): DEVICE_INFO and the session's manifest.
  if (tee.info) {
    const DeviceInfo& d = *tee.info;
    const std::string fw = std::to_string(d.fw_major) + "." + std::to_string(d.fw_minor) + "." +
                           std::to_string(d.fw_patch) +
                           (d.fw_build.empty() ? "" : " (" + d.fw_build + ")");
    if (!stringAttr(file.id, "device_serial", d.device_serial) ||
        !stringAttr(file.id, "firmware", fw) || !doubleAttr(file.id, "device_rate_hz", d.rate_hz))
      return fail(what + " (device attributes)");
  }
  if (const auto m = sessionManifest(args.positional()[0]); m && m->start_s > 0) {
    if (!stringAttr(file.id, "start_utc", isoTime(m->start_s, false)) ||
        !doubleAttr(file.id, "start_unix_s", m->start_s))
      return fail(what + " (start attributes)");
  }
  std::map<std::string, bool> groups;
  auto ensure = [&](const std::string& g) {
    if (groups.count(g)) return true;
    const auto slash = g.find('/');
    if (slash != std::string::npos && !groups.count(g.substr(0, slash))) {
      H5 p(H5Gcreate2(file.id, g.substr(0, slash).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Gclose);
      if (!p.ok()) return false;
      groups[g.substr(0, slash)] = true;
    }
    H5 h(H5Gcreate2(file.id, g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!h.ok()) return false;
    groups[g] = true;
    // A board's group: its serial and face from DEVICE_INFO ("boards/b3" -> board 3).
    if (tee.info && g.rfind("boards/b", 0) == 0) {
      const int b = std::atoi(g.c_str() + 8);
      if (b >= 1 && size_t(b) <= tee.info->boards.size()) {
        const BoardInfo& bi = tee.info->boards[size_t(b - 1)];
        if (!stringAttr(h.id, "serial", bi.serial) ||
            !stringAttr(h.id, "face", model::faceName(bi.face)))
          return false;
      }
    }
    return true;
  };
  std::map<std::string, bool> timeWritten;
  size_t written = 0;
  uint64_t samples = 0;
  for (const formats::Column& c : collector.columns()) {
    std::string group, name, timeGroup;
    place(c.name, &group, &name, &timeGroup);
    if (!ensure(timeGroup) || !ensure(group)) return fail(what + " (group /" + group + ")");
    if (!timeWritten[timeGroup]) {
      std::vector<double> t(c.values.size());
      for (size_t i = 0; i < t.size(); ++i) t[i] = c.t0_s + double(i) / c.rate_hz;
      H5 g(H5Gopen2(file.id, timeGroup.c_str(), H5P_DEFAULT), H5Gclose);
      if (!g.ok() || !dataset(g.id, "time_s", t, "s", c.rate_hz))
        return fail(what + " (/" + timeGroup + "/time_s)");
      timeWritten[timeGroup] = true;
    }
    H5 g(H5Gopen2(file.id, group.c_str(), H5P_DEFAULT), H5Gclose);
    if (!g.ok() || !dataset(g.id, name, c.values.toVector(), c.unit, c.rate_hz))
      return fail(what + " (/" + group + "/" + name + ")");
    ++written;
    samples += c.values.size();
  }
  if (H5Fflush(file.id, H5F_SCOPE_GLOBAL) < 0) return fail(what + " (flush)");
  std::printf("%s: %zu channels, %llu samples in %zu groups\n", out->c_str(), written,
              static_cast<unsigned long long>(samples), groups.size());
  return 0;
}

}  // namespace

const CommandSpec kExportHdf5Command{
    "export-hdf5",
    "a recording as HDF5 (SI channels, units, time)",
    "rimu export-hdf5 INPUT --out FILE.h5 [--channels GLOBS] [--skip S]",
    "Writes a recording (anything `rimu decode` reads, or a session directory) "
    "as HDF5: one group per source (/boards/b1 ..., /stim, /ahrs, /imu, /fused), "
    "one float64 dataset per channel in SI units with a \"units\" attribute, a "
    "time_s vector per source group [s, device time]; missing samples are NaN. "
    "Datasets are chunked and deflate-compressed.",
    kSpecs,
    "rimu export-hdf5 session/ --out run.h5",
    runExportHdf5};

}  // namespace rimu::cli
