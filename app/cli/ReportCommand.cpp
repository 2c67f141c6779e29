// SPDX-License-Identifier: GPL-3.0-or-later
// rimu report: the PDF characterization report of a session (a session
// directory or an Allan JSON) or of a batch from the catalog
// (docs/reports.md).
#include <QGuiApplication>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "Args.h"
#include "Commands.h"
#include "catalog/Catalog.h"
#include "catalog/SessionDir.h"
#include "common/Files.h"
#include "fusion/WeightFiles.h"
#include "model/Cube.h"
#include "report/CatalogReport.h"
#include "report/Report.h"

namespace rimu::cli {
namespace {

using namespace rimu::catalog;

const std::vector<OptionSpec> kSpecs = {
    {"--pdf", "OUT", "the PDF to write"},
    {"--batch", "NAME", "report a batch from the catalog (each board's newest session)"},
    {"--db", "PATH", "catalog location for --batch (as `rimu catalog --db`)"},
    {"--weights", "FILE", "a weight table to include (session reports; default: the session's)"},
    {"--thresholds", "FILE",
     "pass/fail limits, JSON in display units, e.g. {\"gyr\": {\"N\": 0.3, \"B\": 10}, \"acc\": "
     "{\"N\": 0.06}} (N deg/sqrt(h) or m/s/sqrt(h), B deg/h or mg; default: LSM6DSM datasheet N)"},
    {"--title", "TEXT", "report title (default: the session path or batch name)"},
};

// v with `decimals` decimals, or in 3 significant digits when decimals < 0.
std::string fmt(double v, int decimals) {
  char b[64];
  if (decimals < 0)
    std::snprintf(b, sizeof b, "%.3g", v);
  else
    std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

Result<report::ReportInput> fromSession(const std::string& path) {
  auto s = loadSession(path);
  if (!s) return s.error();
  report::ReportInput in;
  in.title = "Session " + path;
  in.boards = report::reportBoards(s->allan.channels);
  if (in.boards.empty())
    return Error{path + ": no board gyroscope or accelerometer channels (b<N>.gyr.*, b<N>.acc.*)"};
  in.info.push_back({"session", path});
  if (!s->allan.input.empty()) in.info.push_back({"recording", s->allan.input});
  if (!s->start_utc.empty()) in.info.push_back({"start", s->start_utc});
  if (s->duration_s > 0) in.info.push_back({"duration", fmt(s->duration_s, 1) + " s"});
  in.info.push_back({"Allan deviation", (s->allan.dev.empty() ? "oadev" : s->allan.dev) +
                                            ", confidence " + fmt(s->allan.confidence, -1) +
                                            ", skip " + fmt(s->allan.skip_s, 0) + " s"});
  // A `rimu characterize --input FILE` directory holds no stream.rimu: the
  // recording is the Allan JSON's "input" (absolute, or relative to the
  // working directory or the session directory). Its DEVICE_INFO and frames
  // give the faces and temperatures of the board pages.
  if (!s->scan && !s->allan.input.empty()) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path rec(s->allan.input);
    if (!fs::is_regular_file(rec, ec) && s->is_dir) rec = fs::path(path) / s->allan.input;
    if (fs::is_regular_file(rec, ec))
      if (auto scan = record::scanRecording(rec.string())) s->scan = std::move(*scan);
  }
  if (s->scan) {
    const record::RecordingScan& sc = *s->scan;
    for (auto& b : in.boards) {
      const int i = std::stoi(b.slot.substr(1)) - 1;
      if (sc.have_info && i >= 0 && size_t(i) < sc.info.boards.size()) {
        b.serial = sc.info.boards[size_t(i)].serial;
        b.face = model::faceName(sc.info.boards[size_t(i)].face);
      }
      if (i >= 0 && size_t(i) < sc.board.size()) b.temp = sc.board[size_t(i)];
      if (i >= 0 && size_t(i) < sc.history.size()) b.temperature = sc.history[size_t(i)];
    }
    if (sc.all.n > 0)
      in.info.push_back({"temperature (all boards)", fmt(sc.all.min_degC, 2) + " .. " +
                                                         fmt(sc.all.max_degC, 2) + " degC, mean " +
                                                         fmt(sc.all.mean_degC, 2) + ", sd " +
                                                         fmt(sc.all.std_degC, 3)});
    if (sc.have_info && !sc.info.device_serial.empty())
      in.info.push_back({"device", sc.info.device_serial});
  }
  if (!s->weights.empty()) {
    in.weights = s->weights.back().second;
    in.weights_label = s->weights.back().first;
  }
  return in;
}

Result<report::ReportInput> fromBatch(const std::string& name, const QString& db) {
  auto cat = Catalog::open(resolveLocation(db));
  if (!cat) return cat.error();
  return report::batchReport(*cat, name);
}

}  // namespace

namespace {

int runReport(const Args& args) {
  const auto pdf = args.get("--pdf");
  if (!pdf || pdf->empty()) return fail("rimu report: --pdf OUT is required", 2);
  const bool batch = args.has("--batch");
  if (batch == (args.positional().size() == 1) || args.positional().size() > 1)
    return fail(
        "rimu report: expected either one SESSION or --batch NAME (see 'rimu report "
        "--help')",
        2);
  report::Thresholds th = report::defaultThresholds();
  if (auto f = args.get("--thresholds")) {
    auto text = readWholeFile(*f);
    if (!text) return fail("rimu report: " + text.error().message);
    auto t = report::parseThresholds(*text, *f);
    if (!t) return fail("rimu report: " + t.error().message);
    th = *t;
  }
  // QPdfWriter needs a QGuiApplication; without a display, the offscreen platform.
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && qEnvironmentVariableIsEmpty("DISPLAY") &&
      qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY"))
    qputenv("QT_QPA_PLATFORM", "offscreen");
  // A headless lab PC often has no XDG_RUNTIME_DIR; Qt's warning about it
  // would be noise around our one line.
  static QtMessageHandler previous = nullptr;
  previous = qInstallMessageHandler([](QtMsgType t, const QMessageLogContext& c, const QString& m) {
    if (t == QtWarningMsg && m.contains(QLatin1String("XDG_RUNTIME_DIR"))) return;
    if (previous) previous(t, c, m);
  });
  int qargc = 1;
  char* qargv[] = {const_cast<char*>("rimu"), nullptr};
  QGuiApplication app(qargc, qargv);
  QGuiApplication::setApplicationName(QStringLiteral("rimu"));
  auto in =
      batch ? fromBatch(*args.get("--batch"), QString::fromStdString(args.get("--db").value_or("")))
            : fromSession(args.positional()[0]);
  if (!in) return fail("rimu report: " + in.error().message);
  in->thresholds = th;
  if (auto t = args.get("--title")) in->title = *t;
  if (auto wf = args.get("--weights")) {
    auto text = readWholeFile(*wf);
    if (!text) return fail("rimu report: " + text.error().message);
    auto t = fusion::readWeightTable(*text);
    if (!t) return fail("rimu report: " + *wf + ": " + t.error().message);
    in->weights = *t;
    in->weights_label = *wf;
  }
  auto pages = report::writeReport(*in, QString::fromStdString(*pdf));
  if (!pages) return fail("rimu report: " + pages.error().message);
  int pass = 0, judged = 0;
  for (const auto& b : in->boards) {
    int n = 0;
    const bool ok = report::passes(b, in->thresholds, &n);
    if (n > 0) {
      ++judged;
      pass += ok ? 1 : 0;
    }
  }
  std::printf("%s: %d pages, %zu boards, %d of %d judged boards pass\n", pdf->c_str(), *pages,
              in->boards.size(), pass, judged);
  return 0;
}

}  // namespace

const CommandSpec kReportCommand{
    "report",
    "PDF characterization report of a session or a batch",
    "rimu report SESSION|--batch NAME --pdf OUT [--thresholds FILE]",
    "Writes a PDF characterization report: a summary with pass/fail per "
    "board, one page per board (Allan deviation plots of gyroscope "
    "[deg/h] and accelerometer [mg] axes with confidence bands, slope "
    "lines and read-out points; parameter table with intervals and "
    "units), the weight table, the temperature history. SESSION is a "
    "session directory (manifest.json, stream.rimu, Allan and weight "
    "JSON) or an Allan JSON; --batch takes each board's newest session "
    "from the catalog. Runs without a display (offscreen).",
    kSpecs,
    "rimu report runs/cube-0412 --pdf cube-0412.pdf",
    runReport};

}  // namespace rimu::cli
