// SPDX-License-Identifier: GPL-3.0-or-later
// rimu weights: fusion weights from `rimu allan --json` noise parameters, with
// the predicted fused noise of every method beside the best single board and
// the sqrt(n) bound (docs/fusion.md "Weights").
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "Args.h"
#include "Commands.h"
#include "allan/NoiseParams.h"
#include "common/Files.h"
#include "common/Time.h"
#include "fusion/Mounting.h"
#include "fusion/WeightFiles.h"
#include "fusion/WeightTable.h"

namespace rimu::cli {
namespace {

using namespace rimu::fusion;

const std::vector<OptionSpec> kSpecs = {
    {"--method", "M",
     "paper (w ~ 1/(B N), the paper's Eq. 4), inverse-variance (w ~ 1/N^2) or equal"},
    {"--mounting", "M.json", "mounting file (docs/fusion.md); default: the reference cube"},
    {"--batch", "NAME", "batch name stored in the weight file"},
    {"--out", "W.json", "write the weight table (canonical JSON) to W.json"},
    {"--accept-readout", "",
     "use parameters marked inconsistent (taken from the slope read-out because the fitted "
     "model leaves the data's band) with a warning instead of refusing"},
    {"--exclude", "BOARD",
     "leave a bad board out: weight 0 for every sensor and axis, the others renormalised "
     "(repeat it or give a list: --exclude b5,b2)",
     true},
};

std::string cell(const std::optional<double>& v, double scale) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", *v * scale);
  return buf;
}

std::string pad(std::string s, size_t w) {
  if (s.size() < w) s.resize(w, ' ');
  return s + " ";
}

}  // namespace

namespace {

int runWeights(const Args& args) {
  if (args.positional().size() != 1)
    return fail("rimu weights: expected exactly one ALLAN.json (see 'rimu weights --help')", 2);
  if (!args.has("--method"))
    return fail("rimu weights: --method is required: paper, inverse-variance or equal", 2);
  auto method = parseMethod(*args.get("--method"));
  if (!method) return fail("rimu weights: --" + method.error().message, 2);

  const std::string allanPath = args.positional()[0];
  auto text = readWholeFile(allanPath);
  if (!text) return fail("rimu weights: " + text.error().message);
  auto noise = parseAllanJson(*text, std::filesystem::path(allanPath).filename().string());
  if (!noise) return fail("rimu weights: " + noise.error().message);

  Mounting mounting = Mounting::defaultCube(static_cast<int>(noise->boards.size()));
  if (auto mp = args.get("--mounting")) {
    auto mt = readWholeFile(*mp);
    if (!mt) return fail("rimu weights: " + mt.error().message);
    auto m = Mounting::parse(*mt);
    if (!m) return fail("rimu weights: " + *mp + ": " + m.error().message);
    mounting = std::move(*m);
  } else if (noise->boards.size() > 6) {
    return fail("rimu weights: " + std::to_string(noise->boards.size()) +
                " boards but the default cube has 6 faces: give --mounting");
  }

  auto excluded = parseBoardList(args.all("--exclude"));
  if (!excluded) return fail("rimu weights: --exclude: " + excluded.error().message, 2);
  for (const auto& id : *excluded) {
    bool known = false;
    for (const auto& b : noise->boards) known = known || b.id == id;
    if (!known) {
      std::string ids;
      for (const auto& b : noise->boards) ids += (ids.empty() ? "" : ", ") + b.id;
      return fail("rimu weights: --exclude " + id + ": no such board in " + allanPath +
                      " (boards: " + ids + ")",
                  2);
    }
  }
  if (!excluded->empty() && excluded->size() >= noise->boards.size())
    return fail("rimu weights: --exclude: that is every board; at least one must remain", 2);

  const Method methods[3] = {Method::Paper, Method::InverseVariance, Method::Equal};
  std::optional<WeightTable> tables[3];
  std::string refused[3];
  for (int i = 0; i < 3; ++i) {
    auto t =
        computeWeights(*noise, mounting, methods[i], args.get("--batch").value_or(""), *excluded);
    if (t)
      tables[i] = std::move(*t);
    else
      refused[i] = t.error().message;
  }
  // A mounting that does not fit the noise set fails every method alike.
  if (!tables[0] && !tables[1] && !tables[2]) return fail("rimu weights: " + refused[2]);

  const WeightTable& any = tables[2] ? *tables[2] : tables[1] ? *tables[1] : *tables[0];
  std::string out = "predicted fused noise per body axis (" +
                    std::to_string(any.boards() - any.excluded.size()) + " boards, " +
                    noise->source + "; * = --method)\n";
  if (!any.excluded.empty()) {
    out += "excluded:";
    for (const auto& id : any.excluded) out += " " + id;
    out += " (weight 0 for every sensor and axis; the other boards renormalised)\n";
  }
  for (int term = 0; term < 2; ++term) {
    out += term == 0 ? "white noise N\n" : "bias instability B\n";
    out += pad("sensor", 6) + pad("axis", 4);
    for (int i = 0; i < 3; ++i)
      out += pad(std::string(methodName(methods[i])) + (methods[i] == *method ? "*" : ""), 17);
    out += pad("best board", 16) + pad("sqrt(n) bound", 13) + "unit\n";
    for (Sensor s : {Sensor::Gyr, Sensor::Acc}) {
      const auto kind = s == Sensor::Gyr ? allan::SensorKind::Gyro : allan::SensorKind::Accel;
      const auto& u = allan::termUnit(kind, term == 0 ? allan::Term::N : allan::Term::B);
      for (int k = 0; k < 3; ++k) {
        out += pad(sensorName(s), 6) + pad(std::string(1, "xyz"[k]), 4);
        for (int i = 0; i < 3; ++i) {
          std::optional<double> v;
          if (tables[i]) {
            const auto f = predictFused(*tables[i])[static_cast<size_t>(s)][static_cast<size_t>(k)];
            v = term == 0 ? f.N : f.B;
          }
          out += pad(tables[i] ? cell(v, u.display_per_si) : "refused", 17);
        }
        const SingleBest best = bestSingleBoard(any, s, k, term);
        std::string bestCell = "-";
        if (best.board >= 0)
          bestCell = cell(best.value, u.display_per_si) + " (" +
                     any.board_ids[static_cast<size_t>(best.board)] + ")";
        out += pad(bestCell, 16) + pad(cell(best.sqrt_n_bound, u.display_per_si), 13) + u.display +
               "\n";
      }
    }
  }
  for (int i = 0; i < 3; ++i)
    if (!tables[i]) out += std::string("refused: ") + refused[i] + "\n";
  if (tables[1] && !tables[1]->note[static_cast<size_t>(Sensor::Mag)].empty())
    out += "mag: " + tables[1]->note[static_cast<size_t>(Sensor::Mag)] + "\n";
  std::fputs(out.c_str(), stdout);

  // What the weights rest on, per board and axis, and the rule for
  // inconsistent parameters: refused unless --accept-readout (then a warning).
  const auto prov = parameterProvenance(*text);
  std::string pt =
      "parameters per board and axis (fit, readout, - not determined; ! inconsistent: "
      "the fitted model leaves the data's band)\n" +
      pad("channel", 12) + pad("N", 9) + pad("B", 9) + "K\n";
  for (const auto& p : prov) {
    pt += pad(p.channel, 12);
    for (int t = 0; t < 3; ++t) {
      const std::string c = p.from[t] + (p.inconsistent[t] ? "!" : "");
      pt += t < 2 ? pad(c, 9) : c;
    }
    pt += "\n";
  }
  if (!prov.empty()) std::fputs(pt.c_str(), stdout);
  if (const std::string what = inconsistentInputs(prov, *method); !what.empty()) {
    if (!args.has("--accept-readout"))
      return fail("rimu weights: refused: " + what +
                  " (look at the curves; --accept-readout uses these values anyway)");
    std::fprintf(stderr, "rimu weights: warning: %s\n", what.c_str());
  }

  const int chosen = *method == Method::Paper ? 0 : *method == Method::InverseVariance ? 1 : 2;
  if (!tables[chosen]) return fail("rimu weights: " + refused[chosen]);
  if (auto outPath = args.get("--out")) {
    WeightTable t = *tables[chosen];
    t.created_utc = nowIso8601();
    std::ofstream f(*outPath, std::ios::binary);
    if (!f) return fail("rimu weights: cannot create " + *outPath + ": " + std::strerror(errno));
    f << toJson(t);
    f.close();
    if (!f) return fail("rimu weights: cannot write " + *outPath);
    std::printf(
        "wrote %s: %s weights, %zu boards%s\n", outPath->c_str(), methodName(t.method), t.boards(),
        t.excluded.empty() ? "" : (", " + std::to_string(t.excluded.size()) + " excluded").c_str());
  }
  return 0;
}

}  // namespace

const CommandSpec kWeightsCommand{
    "weights",
    "fusion weights from Allan noise parameters, with the predicted fused noise",
    "rimu weights ALLAN.json --method M [OPTIONS]",
    "Fusion weights per board, sensor and body axis from the noise parameters "
    "of `rimu allan --json` (board sensor axes mapped to body axes through the "
    "mounting). Prints the predicted fused white noise N and bias instability "
    "B of every method per body axis, the best single board and the sqrt(n) "
    "bound, in deg/sqrt(h), m/s/sqrt(h), deg/h and mg. A method whose inputs "
    "are not determined is refused with the reason.",
    kSpecs,
    "rimu weights allan.json --method inverse-variance --batch B7 --out w.json",
    runWeights};

}  // namespace rimu::cli
