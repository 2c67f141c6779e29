// SPDX-License-Identifier: GPL-3.0-or-later
// rimu fuse: a recording through the redundant-IMU fusion with fault
// detection and isolation (core/fusion/Fuser.h); fused CSV, FDI events and
// the paper's Figure 8 / Table 5 comparisons.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include "Args.h"
#include "BoardInputOptions.h"
#include "CalibrationOption.h"
#include "Commands.h"
#include "InputFile.h"
#include "common/Files.h"
#include "formats/FormatDetect.h"
#include "formats/FrameTable.h"
#include "fusion/Comparison.h"
#include "fusion/Fuser.h"
#include "fusion/WeightFiles.h"

namespace rimu::cli {
namespace {

const std::vector<OptionSpec> kSpecs = withInputOptions({
    {"--weights", "W", "weight table (JSON, C header or blob from rimu weights / rimu export)"},
    mountingOptionSpec(),
    {"--csv", "OUT", "write the fused samples as CSV (t_s,seq,fused.gyr.x ...; '-' = stdout)"},
    {"--events", "OUT", "write isolations/restorations as CSV t_s,board,sensor,axis,event,reason"},
    {"--distribution", "",
     "print the Figure 8 (weighted / plain mean / best board) and Table 5 (vs STIM300) "
     "comparisons"},
    {"--skip", "S", "leave the first S seconds out of --distribution (warm-up; default 0)"},
    {"--no-lever-arm", "", "do not compensate the accelerometer lever arm"},
    {"--no-fdi", "", "no consistency test (dropout, clipping and stuck values still excluded)"},
    {"--false-alarm", "P", "false-alarm probability of one window test (default 1e-9)"},
    {"--restore", "S", "seconds an isolated board axis must behave before it returns (default 5)"},
    calibrationOptionSpec(),
});

const char* const kSensorNames[3] = {"gyr", "acc", "mag"};

// Decoder output -> fusion and comparison.
struct InSink : FrameSink {
  fusion::Fuser* fuser = nullptr;
  fusion::Comparison* cmp = nullptr;
  uint64_t frames = 0;
  double t_first = kNaN, t_last = kNaN;
  void onDeviceInfo(const DeviceInfo& i) override {
    fuser->onDeviceInfo(i);
    if (cmp) cmp->onDeviceInfo(i);
  }
  void onSensorFrame(const SensorFrame& f) override {
    ++frames;
    if (frames == 1) t_first = f.t_s;
    t_last = f.t_s;
    fuser->onSensorFrame(f);
    if (cmp) cmp->onSensorFrame(f);
  }
  void onStimSample(const StimSample& s) override {
    if (cmp) cmp->onStimSample(s);
  }
};

// Fusion output -> CSV and comparison.
struct OutSink : FrameSink {
  formats::CsvFrameWriter* csv = nullptr;
  fusion::Comparison* cmp = nullptr;
  void onFusedSample(const FusedSample& s) override {
    if (csv) csv->onFusedSample(s);
    if (cmp) cmp->onFusedSample(s);
  }
};

}  // namespace

namespace {

int runFuse(const Args& args) {
  if (args.positional().size() != 1)
    return fail("rimu fuse: expected exactly one INPUT (see 'rimu fuse --help')", 2);
  const auto wPath = args.get("--weights");
  if (!wPath) return fail("rimu fuse: --weights W is required (make one with rimu weights)", 2);
  auto skip = args.number("--skip", 0, 0, 1e9);
  if (!skip) return fail(skip.error().message, 2);
  auto pfa = args.number("--false-alarm", 1e-9, 1e-300, 0.5);
  if (!pfa) return fail(pfa.error().message, 2);
  auto restore = args.number("--restore", 5, 0, 1e6);
  if (!restore) return fail(restore.error().message, 2);
  auto inOpt = inputOptions("fuse", args);
  if (!inOpt) return fail(inOpt.error().message, 2);

  auto wText = readWholeFile(*wPath);
  if (!wText) return fail("rimu fuse: " + wText.error().message);
  auto table = fusion::readWeightTable(*wText);
  if (!table) return fail("rimu fuse: " + *wPath + ": " + table.error().message);
  fusion::Mounting mounting = fusion::Mounting::defaultCube(int(table->boards()));
  auto mFile = loadMounting("fuse", args);
  if (!mFile) return fail(mFile.error().message);
  if (*mFile) mounting = **mFile;

  auto calibration = loadCalibration("fuse", args);
  if (!calibration) return fail(calibration.error().message);

  auto input = InputFile::open("fuse", args.positional()[0], *inOpt);
  if (!input) return fail(input.error().message);
  const std::string name = input->path();
  const formats::Format fmt = input->format();

  const auto csvPath = args.get("--csv");
  auto csvOut = OutputFile::open("fuse", csvPath);
  if (!csvOut) return fail(csvOut.error().message);
  // Opened before the run, so a bad path is reported before a long decode.
  const auto evPath = args.get("--events");
  auto evOut = OutputFile::open("fuse", evPath);
  if (!evOut) return fail(evOut.error().message);
  std::FILE* out = csvOut->get();
  formats::CsvFrameWriter writer(out);
  std::unique_ptr<fusion::Comparison> cmp;
  if (args.has("--distribution")) {
    fusion::ComparisonOptions co;
    co.skip_s = *skip;
    cmp = std::make_unique<fusion::Comparison>(mounting, co);
  }
  OutSink os;
  os.csv = csvPath ? &writer : nullptr;
  os.cmp = cmp.get();
  fusion::FuserOptions fo;
  fo.lever_arm = !args.has("--no-lever-arm");
  fo.fdi.enabled = !args.has("--no-fdi");
  fo.fdi.false_alarm = *pfa;
  fo.fdi.restore_s = *restore;
  auto fuser = fusion::Fuser::create(mounting, *table, fo, &os);
  if (!fuser) return fail("rimu fuse: " + fuser.error().message);
  InSink is;
  is.fuser = fuser->get();
  is.cmp = cmp.get();
  std::unique_ptr<calib::Applier> applier;
  FrameSink* decodeSink = withCalibration(*calibration, mounting, &is, applier);
  if (auto st = input->decodeInto(*decodeSink); !st) return fail(st.error().message);
  (*fuser)->finish();
  if (auto st = writer.flush(csvPath ? *csvPath : "output"); !st)
    return fail("rimu fuse: " + st.error().message);
  const DecodeStats& ds = input->decoder().stats();
  if (!ds.first_problem.empty())
    std::fprintf(stderr, "rimu fuse: warning: %s: %s\n", name.c_str(), ds.first_problem.c_str());
  if (is.frames == 0)
    return fail("rimu fuse: " + name + ": no sensor frames (is it a cube recording? format " +
                formats::formatName(fmt) + ")");

  const auto& ev = (*fuser)->events();
  if (std::FILE* f = evOut->get()) {
    std::fputs("t_s,board,sensor,axis,event,reason\n", f);
    for (const auto& e : ev) {
      const std::string id = size_t(e.board) < mounting.boards.size()
                                 ? mounting.boards[size_t(e.board)].id
                                 : "b" + std::to_string(e.board + 1);
      std::fprintf(f, "%.6f,%s,%s,%c,%s,%s\n", e.t_s, id.c_str(), kSensorNames[int(e.sensor)],
                   "xyz"[e.axis], e.isolated ? "isolated" : "restored",
                   fusion::faultReasonName(e.reason));
    }
    if (std::fflush(f) != 0 || std::ferror(f))
      return fail("rimu fuse: cannot write " + *evPath + ": " + std::strerror(errno));
  }
  // --skip past the end leaves the comparison nothing: a table of NaN would
  // look like a result.
  if (cmp && cmp->distribution().front().weighted.n == 0) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "--skip %g s leaves no sample for --distribution: the recording spans %.3f s "
                  "(%llu frames)",
                  *skip, is.t_last - is.t_first, (unsigned long long)is.frames);
    return fail("rimu fuse: " + name + ": " + buf);
  }
  std::FILE* so = out == stdout ? stderr : stdout;
  if (cmp) std::fputs(cmp->report().c_str(), so);
  size_t isolations = 0;
  for (const auto& e : ev) isolations += e.isolated ? 1 : 0;
  std::fprintf(so, "fused=%llu events=%zu isolations=%zu\n",
               (unsigned long long)(*fuser)->samples(), ev.size(), isolations);
  return 0;
}

}  // namespace

const CommandSpec kFuseCommand{
    "fuse",
    "fuse the boards into one IMU with fault detection; events, Fig. 8 / Table 5 comparisons",
    "rimu fuse INPUT --weights W [OPTIONS]",
    "Fuses the cube's boards into one body-frame IMU (source 'fused') "
    "with the weight table W, lever-arm compensation and fault detection "
    "and isolation (docs/fusion.md). Prints fused=N events=N; the "
    "events and the fused CSV on request.",
    kSpecs,
    "rimu fuse run.rimu --weights w.json --csv fused.csv --events ev.csv",
    runFuse};

}  // namespace rimu::cli
