// SPDX-License-Identifier: GPL-3.0-or-later
// rimu characterize: an Allan characterization session, live from a port
// (recorded into the session directory as `rimu record` does) or from a
// recording. The engine is core's (record/Characterization.h), the one the
// station's characterization view drives.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <QString>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "Args.h"
#include "Commands.h"
#include "InputFile.h"
#include "LiveRecording.h"
#include "catalog/Catalog.h"
#include "catalog/SessionDir.h"
#include "common/Files.h"
#include "common/Time.h"
#include "record/Characterization.h"

namespace rimu::cli {
namespace {

const std::vector<OptionSpec> kSpecs = withInputOptions({
    {"--port", "PATH", "measure live from this serial port / pty (recorded into DIR)"},
    {"--input", "FILE", "measure a recording (a file or a session directory) instead"},
    {"--duration", "S", "data seconds of Allan measurement wanted after warm-up (required)"},
    {"--out", "DIR",
     "results: DIR/allan.json (as 'rimu allan --json'), DIR/characterization.json; with --port "
     "also the recording"},
    {"--boards", "LIST", "boards to characterize, 1-based, comma-separated (default: all)"},
    {"--warmup-window", "S", "warm-up drift compares two windows of S seconds (default 60)"},
    {"--warmup-threshold", "DEGC_PER_MIN",
     "settled when every board drifts less than this, degC/min (default 0.05)"},
    {"--max-warmup", "S", "measure anyway after S data seconds of warm-up (default 3600)"},
    {"--no-warmup", "", "measure from the first frame"},
    {"--band", "DEGC",
     "temperature stability band around the settled temperature, +-degC (default 1)"},
    {"--autosave", "S", "save the results every S data seconds (default 600)"},
    {"--resume", "",
     "with --port: continue DIR's session after a crash (the recording is replayed)"},
    {"--baud", "B", "with --port: baud rate in bit/s (default 115200)"},
    {"--quiet", "", "no progress lines"},
    {"--catalog", "DB",
     "when the session is complete, import DIR into this catalog (as 'rimu catalog import DIR "
     "--db DB'; an SQLite file or postgresql://USER@HOST/DB)"},
    {"--batch", "NAME", "with --catalog: the batch the boards belong to (required with it)"},
});

// Exit codes a scheduler (GNU parallel --retries, Slurm --requeue) can act
// on: 0 done, 1 failed for good (the input), 2 usage, 75 worth a retry
// (EX_TEMPFAIL of sysexits.h: the catalog was unreachable, DIR was in use).
constexpr int kRetry = 75;

// One job per DIR: an exclusive lock on DIR/.rimu-lock for the process's
// life (the kernel drops it when the process dies, however it dies).
Result<int> lockDir(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / ".rimu-lock").string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return Error{"cannot create " + path + ": " + std::strerror(errno)};
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return Error{dir + " is in use by another rimu characterize (give each job its own --out)"};
  }
  return fd;
}

// DIR's characterization.json says complete for this input and duration:
// a re-run (a retried or re-submitted job) measures nothing again.
bool alreadyComplete(const std::string& dir, const std::string& input, double duration_s) {
  auto text = readWholeFile((std::filesystem::path(dir) / "characterization.json").string());
  if (!text) return false;
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  return j.is_object() && j.value("complete", false) && j.value("input", std::string()) == input &&
         j.value("duration_s", -1.0) == duration_s &&
         std::filesystem::exists(std::filesystem::path(dir) / "allan.json");
}

// --catalog: DIR into the catalog. 0, or kRetry when the catalog cannot be
// reached, 1 when it refuses the session.
int importInto(const std::string& db, const std::string& batch, const std::string& dir, bool quiet) {
  auto files = catalog::loadSession(dir);
  if (!files) return fail("rimu characterize: --catalog: " + files.error().message);
  auto cat = catalog::Catalog::open(QString::fromStdString(db));
  if (!cat) {
    // Only a connection that failed is worth a retry; a refusal (a newer
    // schema, a password in the URL, not a catalog) stays one: exit 1, or a
    // scheduler would requeue the job for ever.
    const bool unreachable = cat.error().message.find(": cannot open: ") != std::string::npos;
    return fail("rimu characterize: --catalog: " + cat.error().message, unreachable ? kRetry : 1);
  }
  catalog::ImportOptions opt;
  opt.batch = batch;
  opt.kind = "characterization";
  auto r = catalog::importSession(*cat, *files, opt);
  if (!r) return fail("rimu characterize: --catalog: " + r.error().message);
  if (!quiet)
    std::fprintf(stderr, "rimu characterize: %s session %lld of batch %s in %s\n",
                 r->session.already ? "already in the catalog as" : "imported as",
                 static_cast<long long>(r->session.session_id), batch.c_str(), db.c_str());
  return 0;
}

Result<std::vector<int>> parseBoards(const std::string& s) {
  std::vector<int> out;
  size_t start = 0;
  while (start <= s.size()) {
    const size_t comma = std::min(s.find(',', start), s.size());
    const std::string item = s.substr(start, comma - start);
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || v < 1 || v > kMaxBoards)
      return Error{"rimu characterize: --boards: '" + item +
                   "' is not a board number 1 .. 16 (e.g. --boards 1,2,5)"};
    out.push_back(int(v));
    start = comma + 1;
  }
  return out;
}

// Feeds the engine and saves its results when an autosave is due.
class Saver final : public FrameSink {
 public:
  Saver(record::Characterization& c, std::string dir, std::string input)
      : c_(c), dir_(std::move(dir)), input_(std::move(input)) {}
  void onDeviceInfo(const DeviceInfo& i) override { c_.onDeviceInfo(i); }
  void onImuSample(const ImuSample& s) override {
    c_.onImuSample(s);
    if (c_.takeAutosaveDue()) (void)save();
  }
  void onSensorFrame(const SensorFrame& f) override {
    c_.onSensorFrame(f);
    if (c_.takeAutosaveDue()) (void)save();
  }
  Status save() {
    namespace fs = std::filesystem;
    nlohmann::json summary = c_.summaryJson();
    summary["input"] = input_;
    summary["saved_utc"] = isoTime(hostNow_s());
    auto s = writeFileAtomically((fs::path(dir_) / "allan.json").string(),
                                 c_.allanJson(input_).dump(1) + "\n");
    if (s)
      s = writeFileAtomically((fs::path(dir_) / "characterization.json").string(),
                              summary.dump(1) + "\n");
    if (!s && error_.empty()) error_ = s.error().message;
    return s;
  }
  const std::string& error() const { return error_; }

 private:
  record::Characterization& c_;
  std::string dir_, input_;
  std::string error_;
};

std::string progressLine(const record::Characterization& c) {
  const auto p = c.progress();
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: data %.0f s, measured %.0f of %.0f s (%.1f %%), %.0f s to go",
                record::phaseName(p.phase), p.data_s, p.measured_s, p.measured_s + p.remaining_s,
                100 * p.fraction, p.remaining_s);
  std::string s = buf;
  for (size_t b = 0; b < p.temp_degC.size(); ++b)
    if (std::isfinite(p.temp_degC[b])) {
      std::snprintf(buf, sizeof buf, "; b%zu %.2f degC", b + 1, p.temp_degC[b]);
      s += buf;
      if (p.phase == record::CharacterizationProgress::Phase::WarmingUp &&
          std::isfinite(p.drift_degC_per_min[b])) {
        std::snprintf(buf, sizeof buf, " (%+.3f degC/min)", p.drift_degC_per_min[b]);
        s += buf;
      }
    }
  return s;
}

}  // namespace

namespace {

int runCharacterize(const Args& args) {
  if (!args.positional().empty())
    return fail("rimu characterize: unexpected argument '" + args.positional()[0] + "'", 2);
  const auto port = args.get("--port"), input = args.get("--input"), out = args.get("--out");
  if (bool(port) == bool(input))
    return fail("rimu characterize: give exactly one of --port PATH or --input FILE", 2);
  if (!out) return fail("rimu characterize: --out DIR is required", 2);
  if (!args.has("--duration"))
    return fail("rimu characterize: --duration S (data seconds) is required", 2);
  if (args.has("--resume") && !port) return fail("rimu characterize: --resume needs --port", 2);
  const auto catalogDb = args.get("--catalog"), batch = args.get("--batch");
  if (bool(catalogDb) != bool(batch))
    return fail("rimu characterize: --catalog DB and --batch NAME go together", 2);

  record::CharacterizationOptions co;
  auto duration = args.number("--duration", 0, 1e-3, 1e8);
  if (!duration) return fail(duration.error().message, 2);
  co.duration_s = *duration;
  auto win = args.number("--warmup-window", 60, 1, 3600);
  if (!win) return fail(win.error().message, 2);
  co.warmup_window_s = *win;
  auto thr = args.number("--warmup-threshold", 0.05, 1e-6, 100);
  if (!thr) return fail(thr.error().message, 2);
  co.warmup_threshold_degC_per_min = *thr;
  auto maxw = args.number("--max-warmup", 3600, 0, 1e7);
  if (!maxw) return fail(maxw.error().message, 2);
  co.max_warmup_s = *maxw;
  co.skip_warmup = args.has("--no-warmup");
  auto band = args.number("--band", 1, 1e-3, 100);
  if (!band) return fail(band.error().message, 2);
  co.stability_band_degC = *band;
  auto autosave = args.number("--autosave", 600, 1, 1e7);
  if (!autosave) return fail(autosave.error().message, 2);
  co.autosave_interval_s = *autosave;
  if (auto b = args.get("--boards")) {
    auto boards = parseBoards(*b);
    if (!boards) return fail(boards.error().message, 2);
    co.boards = *boards;
  }
  auto engine = record::Characterization::create(co);
  if (!engine) return fail("rimu characterize: " + engine.error().message, 2);
  record::Characterization& c = **engine;
  const bool quiet = args.has("--quiet");

  std::error_code ec;
  std::filesystem::create_directories(*out, ec);
  if (!std::filesystem::is_directory(*out, ec))
    return fail("rimu characterize: cannot create " + *out + ": " + ec.message());
  auto lock = lockDir(*out);
  if (!lock) return fail("rimu characterize: " + lock.error().message, kRetry);
  auto imported = [&](int rc) {
    return rc == 0 && catalogDb ? importInto(*catalogDb, *batch, *out, quiet) : rc;
  };

  int rc = 0;
  std::unique_ptr<Saver> saver;
  if (input) {
    // Any format `rimu decode` reads: a RIMU recording, or an SI CSV (`rimu
    // decode --csv`, a generic IMU CSV) without DEVICE_INFO or temperatures.
    auto inOpt = inputOptions("characterize", args);
    if (!inOpt) return fail(inOpt.error().message, 2);
    auto in = InputFile::open("characterize", *input, *inOpt);
    if (!in) return fail(in.error().message);
    if (alreadyComplete(*out, in->path(), co.duration_s)) {
      if (!quiet)
        std::fprintf(stderr,
                     "rimu characterize: %s already holds the complete results for %s "
                     "(nothing measured again; remove it to measure anew)\n",
                     out->c_str(), in->path().c_str());
      return imported(0);
    }
    saver = std::make_unique<Saver>(c, *out, in->path());
    if (auto s = in->decodeInto(*saver); !s) return fail(s.error().message);
  } else {
    auto baud = args.integer("--baud", 115200, 50, 20000000);
    if (!baud) return fail(baud.error().message, 2);
    saver =
        std::make_unique<Saver>(c, *out, (std::filesystem::path(*out) / "stream.rimu").string());
    LiveOptions lo;
    lo.command = "characterize";
    lo.port = *port;
    lo.baud = int(*baud);
    lo.dir = *out;
    lo.resume = args.has("--resume");
    lo.quiet = quiet;
    lo.frames = saver.get();
    lo.configuration = {{"command", "characterize"}, {"duration_s", co.duration_s}};
    lo.tickStopReason = "characterization complete";
    double lastPrint = hostNow_s();
    lo.tick = [&](double now) {
      if (!quiet && now - lastPrint >= 10) {
        lastPrint = now;
        std::fprintf(stderr, "rimu characterize: %s\n", progressLine(c).c_str());
      }
      return c.done() || !c.error().empty();
    };
    rc = runLive(lo);
  }
  if (!c.error().empty()) {
    (void)saver->save();
    return fail("rimu characterize: " + c.error());
  }
  // How the warm-up ended (settled, skipped, not settled in time, could not
  // run for want of temperatures) is part of the result, not only of
  // characterization.json.
  {
    const nlohmann::json wu = c.summaryJson()["warmup"];
    const std::string note = wu["note"].is_string() ? wu["note"].get<std::string>() : "";
    if (wu["settled_at_s"].is_number() && !note.empty())
      std::fprintf(stderr, "rimu characterize: warm-up: %s (measuring from t = %.0f s)\n",
                   note.c_str(), wu["settled_at_s"].get<double>());
    else if (c.progress().phase == record::CharacterizationProgress::Phase::WarmingUp)
      std::fprintf(stderr, "rimu characterize: warm-up: not settled when the data ended\n");
  }
  {
    const auto reps = c.motionReports();
    const auto& names = c.channelNames();
    for (size_t i = 0; i < reps.size() && i < names.size(); ++i)
      if (!reps[i].is_static)
        std::fprintf(stderr, "rimu characterize: warning: %s: %s\n", names[i].c_str(),
                     reps[i].text.c_str());
  }
  for (const auto& w : c.warnings())
    std::fprintf(stderr, "rimu characterize: warning: t = %.0f s: %s\n", w.t_s, w.text.c_str());
  bool anyTemp = false;
  for (const auto& t : c.temperatureStats()) anyTemp = anyTemp || std::isfinite(t.mean_degC);
  if (c.warnings().empty() && anyTemp)
    std::fprintf(stderr,
                 "rimu characterize: temperatures stayed within +-%.2g degC of the settled "
                 "values\n",
                 co.stability_band_degC);
  if (auto s = saver->save(); !s) return fail("rimu characterize: " + s.error().message);
  if (!quiet) std::fprintf(stderr, "rimu characterize: %s\n", progressLine(c).c_str());
  if (!c.done() && input) {
    const auto p = c.progress();
    return fail("rimu characterize: " + *input + " ends after " +
                std::to_string(int(p.measured_s)) + " s of measurement (wanted " +
                std::to_string(int(co.duration_s)) + " s); the results so far are in " + *out);
  }
  return imported(rc);
}

}  // namespace

const CommandSpec kCharacterizeCommand{
    "characterize",
    "Allan characterization session: warm-up, temperature check, noise parameters",
    "rimu characterize (--port PATH | --input FILE) --duration S --out DIR [OPTIONS]",
    "An Allan characterization session: waits for warm-up (every board's temperature "
    "drift below the threshold), checks the temperature against +-band around the "
    "settled value (warnings), runs the streaming Allan deviation of every gyroscope and "
    "accelerometer axis, shows progress and the time to go, autosaves, and stores the "
    "final IEEE 952 noise parameters as 'rimu allan --json' does (docs/allan-json.md). "
    "Exit 0 when the duration was measured (or SIGINT/SIGTERM with --port); 1 when the "
    "recording ends first (the results so far are saved) or the input is bad; 2 for a usage "
    "error; 75 when a retry may succeed (the --catalog server unreachable, DIR in use by "
    "another job). Safe to run many at once, one --out DIR each (docs/catalog.md, batch "
    "characterization): results are written atomically, a DIR that already holds the complete "
    "results for the same input and duration is not measured again, and --catalog imports "
    "each session once.",
    kSpecs,
    "rimu characterize --port /dev/ttyACM0 --duration 172800 --out batch7-cube3",
    runCharacterize};

}  // namespace rimu::cli
