// SPDX-License-Identifier: GPL-3.0-or-later
// rimu catalog: the catalog of boards and batches (docs/catalog.md).
//   import FILE|DIR   an Allan JSON, a weight table, or a session directory
//   list batches|boards|sessions
//   show board SERIAL | show batch NAME (outliers flagged)
//   compare BATCH_A BATCH_B
//   import-calibration CAL.json --cube ID, calibrations, show-calibration ID
#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "Args.h"
#include "Commands.h"
#include "catalog/Catalog.h"
#include "catalog/SessionDir.h"
#include "common/Files.h"
#include "fusion/WeightFiles.h"
#include "record/AllanJson.h"

namespace rimu::cli {
namespace {

using namespace rimu::catalog;

const std::vector<OptionSpec> kSpecs = {
    {"--db", "PATH",
     "catalog location: an SQLite file, sqlite:PATH or postgresql://USER@HOST/DB (default: "
     "$RIMU_CATALOG, else the user's data directory)"},
    {"--batch", "NAME", "import: the batch the boards belong to; list: only this batch"},
    {"--serial", "b1=SN,...",
     "import: serial numbers of the board slots (default: DEVICE_INFO, else "
     "BATCH-b1 ...)"},
    {"--face", "b1=+X,...", "import: mounting faces +X -X +Y -Y +Z -Z (default: DEVICE_INFO)"},
    {"--kind", "K", "import: session kind (default: allan for a file, characterization for a DIR)"},
    {"--start", "UTC", "import: session start, ISO 8601 (default: the manifest's)"},
    {"--session", "ID", "import of a weight table or a calibration: the session it came from"},
    {"--sigma", "K", "show batch: outlier threshold in robust sigmas (default 2)"},
    {"--cube", "ID",
     "import-calibration: the cube the calibration belongs to (required); calibrations: only "
     "this cube"},
    {"--date", "UTC",
     "import-calibration: when the calibration was made, ISO 8601 (default: the time of import)"},
    {"--out", "FILE",
     "show-calibration: write the calibration's exact bytes here (default: stdout)"},
};

const char* kHelpText =
    "The catalog of boards, batches, sessions, noise parameters (with intervals) and versioned "
    "weight tables. SQLite by default; the SQL is portable (PostgreSQL via QPSQL).\n"
    "  import FILE|DIR      an Allan JSON (rimu allan --json), a weight table (rimu weights), or "
    "a session directory (manifest.json, stream.rimu for temperatures and DEVICE_INFO serials, "
    "its Allan and weight JSON files)\n"
    "  list batches|boards|sessions [--batch NAME]\n"
    "  show board SERIAL    a board's history: every session with its noise parameters\n"
    "  show batch NAME      the boards' newest parameters, median and robust sigma "
    "(1.4826 MAD); outliers (> K sigma) flagged\n"
    "  compare A B          two batches per sensor and term (display units: gyroscope N "
    "deg/sqrt(h), "
    "B deg/h, K deg/h/sqrt(h); accelerometer N m/s/sqrt(h), B mg, K m/s^2/sqrt(h))\n"
    "  import-calibration CAL.json --cube ID [--session ID] [--date UTC]\n"
    "                       a calibration file (rimu calibrate), checked by the calibration "
    "reader and kept byte-exact as the cube's next version\n"
    "  calibrations [--cube ID]  every calibration: id, cube, version, date, session, boards "
    "and what each board calibrates (acc gyr align mag_align latency thermal)\n"
    "  show-calibration ID [--out CAL.json]  the calibration's bytes as imported";

Result<std::map<std::string, std::string>> slotMap(const Args& a, const std::string& opt) {
  std::map<std::string, std::string> m;
  auto v = a.get(opt);
  if (!v) return m;
  std::stringstream in(*v);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size() || item[0] != 'b')
      return Error{"rimu catalog: " + opt + " '" + item +
                   "': expected SLOT=VALUE, e.g. b1=" + (opt == "--face" ? "+X" : "SN0001")};
    const std::string val = item.substr(eq + 1);
    if (opt == "--face" && val != "+X" && val != "-X" && val != "+Y" && val != "-Y" &&
        val != "+Z" && val != "-Z")
      return Error{"rimu catalog: --face '" + item + "': expected one of +X -X +Y -Y +Z -Z"};
    m[item.substr(0, eq)] = val;
  }
  return m;
}

std::string disp(const std::string& sensor, allan::Term t, double si) {
  allan::SensorKind k;
  if (!record::sensorKindOf(sensor, &k)) return std::to_string(si);
  char b[64];
  std::snprintf(b, sizeof b, "%.4g", allan::toDisplay(k, t, si));
  return b;
}
std::string unitOf(const std::string& sensor, allan::Term t) {
  allan::SensorKind k;
  if (!record::sensorKindOf(sensor, &k)) return "SI";
  return allan::termUnit(k, t).display;
}
std::string tempText(const std::optional<record::TempStats>& t) {
  if (!t) return "-";
  char b[96];
  std::snprintf(b, sizeof b, "%.2f..%.2f degC (mean %.2f, sd %.3f)", t->min_degC, t->max_degC,
                t->mean_degC, t->std_degC);
  return b;
}

int doImport(Catalog& cat, const Args& a) {
  if (a.positional().size() != 2)
    return fail("rimu catalog import: expected one FILE or DIR (see 'rimu catalog --help')", 2);
  const std::string in = a.positional()[1];
  auto serial = slotMap(a, "--serial");
  if (!serial) return fail(serial.error().message, 2);
  auto face = slotMap(a, "--face");
  if (!face) return fail(face.error().message, 2);
  ImportOptions opt;
  opt.batch = a.get("--batch").value_or("");
  opt.serial = *serial;
  opt.face = *face;
  opt.file = in;
  std::error_code ec;
  if (!std::filesystem::is_directory(in, ec)) {
    auto text = readWholeFile(in);
    if (!text) return fail("rimu catalog import: " + text.error().message);
    nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
    if (!(j.is_object() && j.contains("channels"))) {
      // Not an Allan JSON: it must be a weight table (JSON, C header or RIMW blob).
      auto t = fusion::readWeightTable(*text);
      if (!t)
        return fail(
            "rimu catalog import: " + in +
            ": neither an Allan JSON (\"channels\") nor a weight table: " + t.error().message);
      auto session = a.integer("--session", 0, 0, 1LL << 40);
      if (!session) return fail(session.error().message, 2);
      auto v = cat.importWeights(*t, opt.batch, *session, in);
      if (!v) return fail(v.error().message);
      std::printf("imported weight table version %d of batch %s\n", *v,
                  (opt.batch.empty() ? t->batch : opt.batch).c_str());
      return 0;
    }
  }
  // An Allan JSON or a session directory.
  auto s = loadSession(in);
  if (!s) return fail("rimu catalog import: " + s.error().message);
  if (!s->note.empty()) std::fprintf(stderr, "rimu catalog import: note: %s\n", s->note.c_str());
  opt.kind = a.get("--kind").value_or("");
  opt.start_utc = a.get("--start").value_or("");
  auto r = importSession(cat, *s, opt);
  if (!r) return fail(r.error().message);
  const ImportSummary& sum = r->session;
  if (sum.already) {
    // Idempotent: a scheduler's retry, a second bench or a re-run import nothing twice.
    std::printf("already imported as session %lld of batch %s (same source, SHA-256 %.12s...): "
                "nothing written\n",
                static_cast<long long>(sum.session_id), opt.batch.c_str(),
                s->source_sha256.c_str());
    return 0;
  }
  std::printf("imported session %lld: %d boards, %d parameters, %d curve points",
              static_cast<long long>(sum.session_id), sum.boards, sum.params, sum.points);
  if (s->scan) std::printf(", temperature %s", tempText(s->scan->all).c_str());
  std::printf("\n");
  for (const auto& [f, v] : r->weights)
    std::printf("imported weight table version %d of batch %s (%s)\n", v, opt.batch.c_str(),
                f.c_str());
  return 0;
}

int doList(Catalog& cat, const Args& a) {
  const std::string what = a.positional().size() > 1 ? a.positional()[1] : "";
  const std::string batch = a.get("--batch").value_or("");
  if (what == "batches") {
    auto r = cat.batches();
    if (!r) return fail(r.error().message);
    std::printf("%-20s %6s %8s %7s  %s\n", "batch", "boards", "sessions", "weights", "created");
    for (const auto& b : *r)
      std::printf("%-20s %6d %8d %7d  %s\n", b.name.c_str(), b.boards, b.sessions, b.weight_tables,
                  b.created_utc.c_str());
    return 0;
  }
  if (what == "boards") {
    auto r = cat.boards(batch);
    if (!r) return fail(r.error().message);
    std::printf("%-20s %-16s %-4s %8s\n", "serial", "batch", "face", "sessions");
    for (const auto& b : *r)
      std::printf("%-20s %-16s %-4s %8d\n", b.serial.c_str(), b.batch.c_str(),
                  b.face.empty() ? "-" : b.face.c_str(), b.sessions);
    return 0;
  }
  if (what == "sessions") {
    auto r = cat.sessions(batch);
    if (!r) return fail(r.error().message);
    std::printf("%5s %-16s %-16s %-20s %10s %6s  %s | %s\n", "id", "batch", "kind", "start",
                "duration_s", "boards", "temperature", "file");
    for (const auto& s : *r)
      std::printf("%5lld %-16s %-16s %-20s %10.1f %6d  %s | %s\n", static_cast<long long>(s.id),
                  s.batch.c_str(), s.kind.c_str(), s.start_utc.empty() ? "-" : s.start_utc.c_str(),
                  s.duration_s, s.boards, tempText(s.temp).c_str(), s.file.c_str());
    return 0;
  }
  return fail("rimu catalog list: expected batches, boards or sessions", 2);
}

int doShow(Catalog& cat, const Args& a) {
  if (a.positional().size() != 3)
    return fail("rimu catalog show: expected 'board SERIAL' or 'batch NAME'", 2);
  const std::string what = a.positional()[1], name = a.positional()[2];
  if (what == "board") {
    auto h = cat.boardHistory(name);
    if (!h) return fail(h.error().message);
    std::printf("board %s  batch %s  face %s  sessions %zu\n", h->board.serial.c_str(),
                h->board.batch.c_str(), h->board.face.empty() ? "-" : h->board.face.c_str(),
                h->sessions.size());
    for (const auto& s : h->sessions) {
      std::printf("\nsession %lld  %s  start %s  %.1f s  slot %s  temperature %s\n  file %s\n",
                  static_cast<long long>(s.session.id), s.session.kind.c_str(),
                  s.session.start_utc.empty() ? "-" : s.session.start_utc.c_str(),
                  s.session.duration_s, s.slot.c_str(), tempText(s.temp).c_str(),
                  s.session.file.c_str());
      std::printf("  %-6s %-4s %-4s %12s %12s %12s  %s\n", "sensor", "axis", "term", "value", "lo",
                  "hi", "unit");
      for (const auto& n : s.noise) {
        if (!n.value.determined) continue;
        std::printf("  %-6s %-4s %-4s %12s %12s %12s  %s\n", n.sensor.c_str(), n.axis.c_str(),
                    allan::termName(n.term), disp(n.sensor, n.term, n.value.value_si).c_str(),
                    disp(n.sensor, n.term, n.value.lo_si).c_str(),
                    disp(n.sensor, n.term, n.value.hi_si).c_str(),
                    unitOf(n.sensor, n.term).c_str());
      }
    }
    return 0;
  }
  if (what == "batch") {
    auto k = a.number("--sigma", 2, 0.1, 100);
    if (!k) return fail(k.error().message, 2);
    auto v = cat.batch(name, *k);
    if (!v) return fail(v.error().message);
    std::printf(
        "batch %s  boards %zu  sessions %d  weight tables %d  outliers %d (> %.3g robust "
        "sigma from the median; sigma = 1.4826 MAD)\n",
        v->batch.name.c_str(), v->boards.size(), v->batch.sessions, v->batch.weight_tables,
        v->outliers(), v->k_sigma);
    for (const auto& t : v->terms) {
      std::printf("\n%s.%s %s [%s]  median %s  sigma %s  n %zu\n", t.sensor.c_str(), t.axis.c_str(),
                  allan::termName(t.term), unitOf(t.sensor, t.term).c_str(),
                  disp(t.sensor, t.term, t.median_si).c_str(),
                  disp(t.sensor, t.term, t.sigma_si).c_str(), t.values.size());
      for (const auto& x : t.values)
        std::printf("  %-20s %12s  z %+6.2f%s\n", x.serial.c_str(),
                    disp(t.sensor, t.term, x.value_si).c_str(), x.z, x.outlier ? "  OUTLIER" : "");
    }
    // How to drop an outlier from the fusion: its slot in its newest session
    // and that session's Allan JSON, as a `rimu weights --exclude` command.
    std::vector<std::string> flagged;
    for (const auto& t : v->terms)
      for (const auto& x : t.values)
        if (x.outlier && std::find(flagged.begin(), flagged.end(), x.serial) == flagged.end())
          flagged.push_back(x.serial);
    if (!flagged.empty())
      std::printf("\nto leave an outlier out of the fusion (weight 0, the others renormalised):\n");
    for (const auto& serial : flagged) {
      auto h = cat.boardHistory(serial);
      if (!h || h->sessions.empty()) continue;
      const BoardSession& last = h->sessions.back();
      std::string allan = last.session.file;
      std::error_code ec;
      if (std::filesystem::is_directory(allan, ec))
        allan = (std::filesystem::path(allan) / "allan.json").string();
      std::printf(
          "  %s (%s in session %lld): rimu weights %s --method inverse-variance "
          "--exclude %s --out weights.json\n",
          serial.c_str(), last.slot.c_str(), static_cast<long long>(last.session.id),
          allan.empty() ? "ALLAN.json" : allan.c_str(), last.slot.c_str());
    }
    return 0;
  }
  return fail("rimu catalog show: expected 'board SERIAL' or 'batch NAME'", 2);
}

int doCompare(Catalog& cat, const Args& a) {
  if (a.positional().size() != 3) return fail("rimu catalog compare: expected two batch names", 2);
  const std::string A = a.positional()[1], B = a.positional()[2];
  auto c = cat.compare(A, B);
  if (!c) return fail(c.error().message);
  std::printf("%-6s %-4s %-14s %5s %12s %12s %5s %12s %12s %8s  %s\n", "sensor", "term", "unit",
              "n_A", "median_A", "sigma_A", "n_B", "median_B", "sigma_B", "B/A", "verdict");
  for (const auto& t : *c)
    std::printf("%-6s %-4s %-14s %5d %12s %12s %5d %12s %12s %8.3f  %s\n", t.sensor.c_str(),
                allan::termName(t.term), unitOf(t.sensor, t.term).c_str(), t.n_a,
                disp(t.sensor, t.term, t.median_a).c_str(),
                disp(t.sensor, t.term, t.sigma_a).c_str(), t.n_b,
                disp(t.sensor, t.term, t.median_b).c_str(),
                disp(t.sensor, t.term, t.sigma_b).c_str(), t.ratio,
                t.n_a == 0 || t.n_b == 0 ? "only one batch"
                : t.differs              ? "DIFFERS (> 2 SE of the medians)"
                                         : "same");
  return 0;
}

int doImportCalibration(Catalog& cat, const Args& a) {
  if (a.positional().size() != 2)
    return fail(
        "rimu catalog import-calibration: expected one CAL.json (see 'rimu catalog --help')", 2);
  const auto cube = a.get("--cube");
  if (!cube) return fail("rimu catalog import-calibration: --cube ID is required", 2);
  auto session = a.integer("--session", 0, 0, 1LL << 40);
  if (!session) return fail(session.error().message, 2);
  const std::string file = a.positional()[1];
  auto text = readWholeFile(file);
  if (!text) return fail("rimu catalog import-calibration: " + text.error().message);
  CalibrationImport in;
  in.cube = *cube;
  in.session_id = *session;
  in.calibrated_utc = a.get("--date").value_or("");
  in.file = file;
  auto r = cat.importCalibration(*text, in);
  if (!r) return fail("rimu " + r.error().message);
  std::printf("imported calibration %lld: cube %s version %d, %zu boards, %lld bytes\n",
              static_cast<long long>(r->id), r->cube.c_str(), r->version, r->boards.size(),
              static_cast<long long>(r->bytes));
  return 0;
}

std::string boardsText(const CalibrationRow& c) {
  std::string t;
  for (const auto& b : c.boards) {
    if (!t.empty()) t += ' ';
    t += b.board + "(" + b.kinds + ")";
  }
  return t.empty() ? "-" : t;
}

int doCalibrations(Catalog& cat, const Args& a) {
  if (a.positional().size() != 1)
    return fail("rimu catalog calibrations: takes no argument (--cube ID selects a cube)", 2);
  auto r = cat.calibrations(a.get("--cube").value_or(""));
  if (!r) return fail("rimu " + r.error().message);
  std::printf("%5s %-16s %7s %-20s %7s %-5s %s | %s\n", "id", "cube", "version", "calibrated",
              "session", "ref", "boards", "source");
  for (const auto& c : *r)
    std::printf("%5lld %-16s %7d %-20s %7s %-5s %s | %s\n", static_cast<long long>(c.id),
                c.cube.c_str(), c.version, c.calibrated_utc.c_str(),
                c.session_id ? std::to_string(c.session_id).c_str() : "-",
                c.reference.empty() ? "-" : c.reference.c_str(), boardsText(c).c_str(),
                c.source.empty() ? "-" : c.source.c_str());
  return 0;
}

int doShowCalibration(Catalog& cat, const Args& a) {
  if (a.positional().size() != 2)
    return fail(
        "rimu catalog show-calibration: expected one calibration ID (see 'rimu catalog "
        "calibrations')",
        2);
  const std::string idText = a.positional()[1];
  char* end = nullptr;
  errno = 0;
  const long long id = std::strtoll(idText.c_str(), &end, 10);
  if (idText.empty() || *end != '\0' || errno != 0 || id <= 0)
    return fail("rimu catalog show-calibration: '" + idText + "': expected a positive integer id",
                2);
  auto bytes = cat.calibrationBytes(id);
  if (!bytes) return fail("rimu " + bytes.error().message);
  if (auto out = a.get("--out")) {
    std::ofstream f(*out, std::ios::binary | std::ios::trunc);
    if (!f)
      return fail("rimu catalog show-calibration: cannot write " + *out + ": " +
                  std::strerror(errno));
    f.write(bytes->data(), std::streamsize(bytes->size()));
    f.close();
    if (!f) return fail("rimu catalog show-calibration: writing " + *out + " failed");
    std::fprintf(stderr, "wrote calibration %lld (%zu bytes) to %s\n", id, bytes->size(),
                 out->c_str());
    return 0;
  }
  std::fwrite(bytes->data(), 1, bytes->size(), stdout);
  return 0;
}

}  // namespace

namespace {

int runCatalog(const Args& args) {
  if (args.positional().empty())
    return fail(
        "rimu catalog: expected import, list, show, compare, import-calibration, calibrations or "
        "show-calibration (see 'rimu catalog --help')",
        2);
  const std::string sub = args.positional()[0];
  if (sub != "import" && sub != "list" && sub != "show" && sub != "compare" &&
      sub != "import-calibration" && sub != "calibrations" && sub != "show-calibration")
    return fail("rimu catalog: unknown action '" + sub +
                    "': expected import, list, show, compare, import-calibration, calibrations or "
                    "show-calibration",
                2);
  int qargc = 1;
  char* qargv[] = {const_cast<char*>("rimu"), nullptr};
  QCoreApplication app(qargc, qargv);
  QCoreApplication::setApplicationName(QStringLiteral("rimu"));
  auto cat = Catalog::open(resolveLocation(QString::fromStdString(args.get("--db").value_or(""))));
  if (!cat) return fail("rimu " + cat.error().message);
  if (sub == "import") return doImport(*cat, args);
  if (sub == "list") return doList(*cat, args);
  if (sub == "show") return doShow(*cat, args);
  if (sub == "import-calibration") return doImportCalibration(*cat, args);
  if (sub == "calibrations") return doCalibrations(*cat, args);
  if (sub == "show-calibration") return doShowCalibration(*cat, args);
  return doCompare(*cat, args);
}

}  // namespace

const CommandSpec kCatalogCommand{
    "catalog",
    "the catalog of boards and batches: import, list, show (outliers), compare",
    "rimu catalog import|list|show|compare|import-calibration|calibrations|"
    "show-calibration ... [--db PATH]",
    kHelpText,
    kSpecs,
    "rimu catalog import allan.json --batch B2025-03 --serial "
    "b1=ST0001,b2=ST0002",
    runCatalog};

}  // namespace rimu::cli
