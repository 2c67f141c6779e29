// SPDX-License-Identifier: GPL-3.0-or-later
// rimu allan: Allan deviations with confidence intervals and IEEE 952 noise
// parameters of any recording the decoders read (docs/allan-json.md).
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include <span>
#include <string>
#include <vector>
#include "record/AllanJson.h"

#include "Args.h"
#include "CalibrationOption.h"
#include "Commands.h"
#include "InputFile.h"
#include "allan/Deviation.h"
#include "allan/NoiseParams.h"
#include "formats/ChannelCollector.h"
#include "formats/FormatDetect.h"

namespace rimu::cli {
namespace {

using namespace rimu::allan;

const std::vector<OptionSpec> kSpecs = withInputOptions(
    {
        {"--channels", "GLOB",
         "channels to analyse, comma-separated globs (default *.gyr.*,*.acc.*,*.dang.*,*.dvel.*), "
         "e.g. b*.gyr.*,stim.gyr.z"},
        {"--skip", "S", "drop the first S seconds (warm-up; default 0)"},
        {"--input-kind", "K",
         "rate, integrated (angle / velocity) or increments (dtheta, dv per sample); default: "
         "increments for stim.dang / stim.dvel, rate otherwise"},
        {"--taus", "SET",
         "octave (default), decade, log:N (N per decade), all, or a list of tau in seconds "
         "t1,t2,..."},
        {"--dev", "D", "oadev (default), adev, mdev or hdev (overlapping Hadamard)"},
        {"--confidence", "P", "confidence level of the intervals, 0 < P < 1 (default 0.683)"},
        {"--csv", "OUT", "write channel,tau,dev,dev_lo,dev_hi,edf,n to OUT ('-' = stdout)"},
        {"--json", "OUT", "write curves and noise parameters as JSON to OUT ('-' = stdout)"},
        {"--params", "", "print the noise parameter table (IEEE 952 fit, with units)"},
        calibrationOptionSpec(),
    },
    "sample rate in Hz (default: the stream's DEVICE_INFO, else the time stamps; needed for a "
    "CSV without a time column)");

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string sig(double v, int digits = 5) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// The unit of a deviation: the rate's unit.
std::string devUnit(const formats::Column& c, InputKind k) {
  if (k == InputKind::Rate) return c.unit;
  if (c.unit == "rad") return "rad/s";
  if (c.unit == "m/s") return "m/s^2";
  return c.unit + "/s";
}

// One channel's result: the record format's own channel object
// (core/record/AllanJson.h), so the JSON written here and by the station's
// characterization sessions is one writer's.
using ChannelResult = record::AllanChannel;

class Output {
 public:
  Status open(const std::string& path) {
    if (path == "-") {
      f_ = stdout;
      return okStatus();
    }
    owned_.reset(std::fopen(path.c_str(), "wb"));
    if (!owned_) return Error{"rimu allan: cannot create " + path + ": " + std::strerror(errno)};
    f_ = owned_.get();
    path_ = path;
    return okStatus();
  }
  void write(const std::string& s) {
    if (std::fwrite(s.data(), 1, s.size(), f_) != s.size()) failed_ = true;
  }
  Status close() {
    if (std::fflush(f_) != 0 || failed_ || std::ferror(f_))
      return Error{"rimu allan: cannot write " + (path_.empty() ? "stdout" : path_) + ": " +
                   std::strerror(errno)};
    return okStatus();
  }

 private:
  std::FILE* f_ = nullptr;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> owned_{nullptr, std::fclose};
  std::string path_;
  bool failed_ = false;
};

}  // namespace

namespace {

int runAllan(const Args& args) {
  if (args.positional().size() != 1)
    return fail("rimu allan: expected exactly one INPUT (see 'rimu allan --help')", 2);
  auto skip = args.number("--skip", 0, 0, 1e9);
  if (!skip) return fail(skip.error().message, 2);
  auto inOpt = inputOptions("allan", args);
  if (!inOpt) return fail(inOpt.error().message, 2);
  const double* rate = &inOpt->rate_hz;
  auto kindArg = args.choice("--input-kind", "auto", {"auto", "rate", "integrated", "increments"});
  if (!kindArg) return fail(kindArg.error().message, 2);
  auto taus = parseTauSpec(args.get("--taus").value_or("octave"));
  if (!taus) return fail("rimu allan: --taus " + taus.error().message, 2);
  auto devArg = args.choice("--dev", "oadev", {"oadev", "adev", "mdev", "hdev"});
  if (!devArg) return fail(devArg.error().message, 2);
  auto conf = args.number("--confidence", 0.683, 0, 1);
  if (!conf) return fail(conf.error().message, 2);
  if (!(*conf > 0 && *conf < 1))
    return fail("rimu allan: --confidence " + *args.get("--confidence") +
                    " is out of range (expected a probability strictly between 0 and 1, e.g. "
                    "0.683 or 0.95)",
                2);
  const auto csvPath = args.get("--csv"), jsonPath = args.get("--json");
  if (csvPath && jsonPath && *csvPath == "-" && *jsonPath == "-")
    return fail("rimu allan: --csv and --json cannot both write to stdout ('-')", 2);
  auto globs = formats::parseGlobs(args.get("--channels").value_or(formats::kDefaultRateChannels));
  if (!globs) return fail("rimu allan: --channels: " + globs.error().message, 2);

  DeviationOptions opt;
  opt.type = *devArg == "oadev"  ? DevType::OADEV
             : *devArg == "adev" ? DevType::ADEV
             : *devArg == "mdev" ? DevType::MDEV
                                 : DevType::OHDEV;
  opt.taus = *taus;
  opt.confidence = *conf;

  auto calibration = loadCalibration("allan", args);
  if (!calibration) return fail(calibration.error().message);

  // Decode.
  auto input = InputFile::open("allan", args.positional()[0], *inOpt);
  if (!input) return fail(input.error().message);
  const std::string name = input->path();
  const formats::Format fmt = input->format();
  formats::CollectorOptions copt;
  copt.channels = args.get("--channels").value_or(formats::kDefaultRateChannels);
  copt.skip_s = *skip;
  copt.rate_hz = *rate;
  formats::ChannelCollector collector(copt);
  std::unique_ptr<calib::Applier> applier;
  FrameSink* decodeSink =
      withCalibration(*calibration, fusion::Mounting::defaultCube(kMaxBoards), &collector, applier);
  if (auto st = input->decodeInto(*decodeSink); !st) return fail(st.error().message);
  const DecodeStats& st = input->decoder().stats();
  if (!st.first_problem.empty())
    std::fprintf(stderr, "rimu allan: warning: %s: %s\n", name.c_str(), st.first_problem.c_str());
  if (auto s = collector.finish(); !s) {
    if (st.frames == 0)
      return fail("rimu allan: " + name + ": no frames decoded (is it really " +
                  formats::formatName(fmt) + "?)");
    return fail("rimu allan: " + name + ": " + s.error().message);
  }
  for (const auto& w : collector.warnings())
    std::fprintf(stderr, "rimu allan: warning: %s: %s\n", name.c_str(), w.c_str());

  // Deviations: one computeMany per (tau0, input kind) group.
  const auto& cols = collector.columns();
  std::vector<ChannelResult> results(cols.size());
  std::map<std::pair<double, int>, std::vector<size_t>> groups;
  for (size_t i = 0; i < cols.size(); ++i) {
    ChannelResult& r = results[i];
    r.name = cols[i].name;
    r.rate_hz = cols[i].rate_hz;
    r.t0_s = cols[i].t0_s;
    r.samples = cols[i].values.size();
    if (*kindArg == "rate")
      r.kind = InputKind::Rate;
    else if (*kindArg == "integrated")
      r.kind = InputKind::Integrated;
    else if (*kindArg == "increments")
      r.kind = InputKind::Increments;
    else
      r.kind = (cols[i].name.find(".dang.") != std::string::npos ||
                cols[i].name.find(".dvel.") != std::string::npos)
                   ? InputKind::Increments
                   : InputKind::Rate;
    r.unit = devUnit(cols[i], r.kind);
    groups[{1.0 / cols[i].rate_hz, static_cast<int>(r.kind)}].push_back(i);
  }
  for (const auto& [key, idx] : groups) {
    const double tau0 = key.first;
    uint64_t longest = 0;
    for (size_t i : idx) longest = std::max<uint64_t>(longest, cols[i].values.size());
    if (auto f = averagingFactors(opt.taus, longest, tau0, opt.type); !f)
      return fail("rimu allan: --taus: " + f.error().message, 2);
    // Each worker decodes its channel's compact samples into its own phase
    // buffer: the channels never exist as doubles all at once.
    std::vector<ChannelSource> data;
    for (size_t i : idx)
      data.push_back(
          {cols[i].values.size(), [&v = cols[i].values](double* out) { v.copyTo(out); }});
    auto devs = computeMany(data, static_cast<InputKind>(key.second), tau0, opt);
    for (size_t j = 0; j < idx.size(); ++j) results[idx[j]].dev = std::move(devs[j]);
  }
  size_t withPoints = 0;
  for (ChannelResult& r : results) {
    if (r.dev.points.empty()) {
      std::fprintf(stderr, "rimu allan: warning: %s: no tau could be computed (%llu samples)\n",
                   r.name.c_str(), static_cast<unsigned long long>(r.samples));
      continue;
    }
    ++withPoints;
    record::estimateParams(r);
  }
  // Is the record static? (record/MotionCheck.h) Motion or bumps make K and
  // R out of the motion: the result says so instead of giving tight intervals.
  // One channel at a time through one reused buffer: the compact columns'
  // doubles never exist all at once.
  std::vector<double> samples;
  for (size_t i = 0; i < cols.size(); ++i)
    if (!results[i].dev.points.empty() && results[i].kind == InputKind::Rate) {
      samples.resize(size_t(cols[i].values.size()));
      cols[i].values.copyTo(samples.data());
      record::applyMotion(results[i], record::checkMotion(samples, cols[i].rate_hz, cols[i].t0_s));
    }
  for (const ChannelResult& r : results)
    if (r.motion && !r.motion->is_static)
      std::fprintf(stderr, "rimu allan: warning: %s: %s\n", r.name.c_str(), r.motion->text.c_str());
  if (withPoints == 0)
    return fail("rimu allan: " + name + ": no channel is long enough for any tau (after --skip)");

  // Outputs.
  const bool toStdout = !csvPath && !jsonPath && !args.has("--params");
  if (csvPath || toStdout) {
    Output out;
    if (auto s = out.open(csvPath.value_or("-")); !s) return fail(s.error().message);
    out.write("channel,tau,dev,dev_lo,dev_hi,edf,n\n");
    for (const ChannelResult& r : results)
      for (const DevPoint& p : r.dev.points)
        out.write(r.name + "," + num(p.tau_s) + "," + num(p.dev) + "," + num(p.lo) + "," +
                  num(p.hi) + "," + num(p.edf) + "," + std::to_string(p.n) + "\n");
    if (auto s = out.close(); !s) return fail(s.error().message);
  }
  if (jsonPath) {
    const auto doc = record::allanDocument(name, formats::formatName(fmt), opt.type, opt.confidence,
                                           *skip, results);
    Output out;
    if (auto s = out.open(*jsonPath); !s) return fail(s.error().message);
    out.write(doc.dump(1) + "\n");
    if (auto s = out.close(); !s) return fail(s.error().message);
  }
  if (args.has("--params")) {
    const bool stdoutTaken = (csvPath && *csvPath == "-") || (jsonPath && *jsonPath == "-");
    std::FILE* f = stdoutTaken ? stderr : stdout;
    // First what the user must not miss: where the model does not fit (the
    // affected terms then come from the read-out or are not determined), then
    // the short-tau region the output filter shaped and that was left out.
    for (const ChannelResult& r : results)
      if (!r.dev.points.empty() && r.haveParams && !r.params.warning.empty())
        std::fprintf(f, "warning: %s: %s\n", r.name.c_str(), r.params.warning.c_str());
    for (const ChannelResult& r : results)
      if (!r.dev.points.empty() && r.haveParams && !r.params.filter_note.empty())
        std::fprintf(f, "note: %s: %s\n", r.name.c_str(), r.params.filter_note.c_str());
    std::fprintf(f, "%-14s %-4s %-12s %-12s %-12s %-15s %-8s %-12s %-10s %s\n", "channel", "term",
                 "value", "lo", "hi", "unit", "from", "readout", "tau_s", "note");
    for (const ChannelResult& r : results) {
      if (r.dev.points.empty()) continue;
      for (Term t : kAllTerms) {
        if (!r.haveParams) {
          std::fprintf(f, "%-14s %-4s %-12s %-12s %-12s %-15s %-8s %-12s %-10s %s\n",
                       r.name.c_str(), termName(t), "-", "-", "-", "-", "-", "-", "-",
                       ("not determined: " + r.paramsError).c_str());
          continue;
        }
        const TermUnit& u = termUnit(r.sensor, t);
        const FittedParam& p = r.params[t];
        const SlopeReadout& l = r.params.line(t);
        const std::string ro = l.determined ? sig(l.value * u.display_per_si) : "-";
        const std::string rt = l.determined ? sig(l.tau_s, 4) : "-";
        if (p.determined)
          std::fprintf(f, "%-14s %-4s %-12s %-12s %-12s %-15s %-8s %-12s %-10s %s\n",
                       r.name.c_str(), termName(t), sig(p.value * u.display_per_si).c_str(),
                       sig(p.lo * u.display_per_si).c_str(), sig(p.hi * u.display_per_si).c_str(),
                       u.display, paramSourceName(p.source), ro.c_str(), rt.c_str(),
                       p.inconsistent ? ("fit rejected: " + p.note).c_str() : "");
        else
          std::fprintf(f, "%-14s %-4s %-12s %-12s %-12s %-15s %-8s %-12s %-10s %s\n",
                       r.name.c_str(), termName(t), "-", "-", "-", u.display, "-", ro.c_str(),
                       rt.c_str(), ("not determined: " + p.reason).c_str());
      }
    }
    if (std::fflush(f) != 0) return fail("rimu allan: cannot write the parameter table");
  }
  return 0;
}

}  // namespace

const CommandSpec kAllanCommand{
    "allan",
    "Allan deviations with confidence intervals and IEEE 952 noise parameters",
    "rimu allan INPUT [OPTIONS]",
    "Allan deviation (overlapping by default) of every selected channel "
    "of a recording (RIMU, STIM300, ST DataLog, CSV), with chi-squared "
    "confidence intervals (Greenhall edf) and the IEEE 952 noise "
    "parameters Q, N, B, K, R (fit, with slope-line read-outs). "
    "Deviations are in the rate's SI unit (rad/s, m/s^2), tau in s. "
    "Without --csv, --json or --params the CSV goes to stdout.",
    kSpecs,
    "rimu allan run.rimu --skip 1800 --channels 'b*.gyr.*' --params",
    runAllan};

}  // namespace rimu::cli
