// SPDX-License-Identifier: GPL-3.0-or-later
// rimu.weights: fusion weights from the noise parameters of `rimu allan
// --json` (core/fusion/WeightTable.h), with the predicted fused noise of
// every method, the best single board and the sqrt(n) bound; the options,
// checks and messages of `rimu weights`.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "Bindings.h"
#include "Convert.h"
#include "common/Files.h"
#include "common/Time.h"
#include "fusion/Mounting.h"
#include "fusion/WeightFiles.h"
#include "fusion/WeightTable.h"

namespace rimu::python {

namespace {

using namespace rimu::fusion;

constexpr Method kMethods[3] = {Method::Paper, Method::InverseVariance, Method::Equal};
const char* const kTerms[3] = {"N", "B", "K"};

py::object opt(const std::optional<double>& v) {
  return v ? py::object(py::float_(*v)) : py::object(py::none());
}

// {gyr|acc|mag: {x|y|z: {N, B, K}}} in SI, None where not determined.
py::dict fusedDict(const WeightTable& t) {
  const auto f = predictFused(t);
  py::dict out;
  for (int s = 0; s < kSensors; ++s) {
    py::dict axes;
    for (int k = 0; k < 3; ++k) {
      const AxisNoise& a = f[static_cast<size_t>(s)][static_cast<size_t>(k)];
      py::dict terms;
      terms["N"] = opt(a.N);
      terms["B"] = opt(a.B);
      terms["K"] = opt(a.K);
      axes[py::str(std::string(1, "xyz"[k]))] = terms;
    }
    out[sensorName(static_cast<Sensor>(s))] = axes;
  }
  return out;
}

// {gyr|acc: {x|y|z: {N|B: {board, value, sqrt_n_bound}}}}
py::dict bestDict(const WeightTable& t) {
  py::dict out;
  for (Sensor s : {Sensor::Gyr, Sensor::Acc}) {
    py::dict axes;
    for (int k = 0; k < 3; ++k) {
      py::dict terms;
      for (int term = 0; term < 2; ++term) {
        const SingleBest b = bestSingleBoard(t, s, k, term);
        py::dict e;
        e["board"] = b.board >= 0 ? py::object(py::str(t.board_ids[static_cast<size_t>(b.board)]))
                                  : py::object(py::none());
        e["value"] = opt(b.value);
        e["sqrt_n_bound"] = opt(b.sqrt_n_bound);
        terms[kTerms[term]] = e;
      }
      axes[py::str(std::string(1, "xyz"[k]))] = terms;
    }
    out[sensorName(s)] = axes;
  }
  return out;
}

py::dict weights(const py::object& allan, const std::string& method,
                 const py::object& mountingPath, const std::string& batch,
                 const std::vector<std::string>& exclude, bool accept_readout) {
  // `rimu weights`'s checks, in its order, with its messages.
  const Method chosen = take(parseMethod(method), "rimu weights: --");
  // A path of a `rimu allan --json` document, or the document itself (a dict
  // of channels with their noise_params(), e.g.).
  const bool isDocument = py::isinstance<py::dict>(allan);
  const std::string path = isDocument ? "the document" : fspath(allan);
  const std::string text =
      isDocument ? py::module_::import("json").attr("dumps")(allan).cast<std::string>()
                 : take(readWholeFile(path), "rimu weights: ");
  NoiseSet noise = take(
      parseAllanJson(text, isDocument ? path : std::filesystem::path(path).filename().string()),
      "rimu weights: ");
  Mounting mounting = Mounting::defaultCube(static_cast<int>(noise.boards.size()));
  if (!mountingPath.is_none()) {
    const std::string mp = fspath(mountingPath);
    const std::string mt = take(readWholeFile(mp), "rimu weights: ");
    mounting = take(Mounting::parse(mt), "rimu weights: " + mp + ": ");
  } else if (noise.boards.size() > 6) {
    raise("rimu weights: " + std::to_string(noise.boards.size()) +
          " boards but the default cube has 6 faces: give --mounting");
  }
  const auto excluded = take(parseBoardList(exclude), "rimu weights: --exclude: ");
  for (const auto& id : excluded) {
    bool known = false;
    for (const auto& b : noise.boards) known = known || b.id == id;
    if (!known) {
      std::string ids;
      for (const auto& b : noise.boards) ids += (ids.empty() ? "" : ", ") + b.id;
      raise("rimu weights: --exclude " + id + ": no such board in " + path + " (boards: " + ids +
            ")");
    }
  }
  if (!excluded.empty() && excluded.size() >= noise.boards.size())
    raise("rimu weights: --exclude: that is every board; at least one must remain");

  std::optional<WeightTable> tables[3];
  std::string refused[3];
  {
    py::gil_scoped_release release;
    for (int i = 0; i < 3; ++i) {
      auto t = computeWeights(noise, mounting, kMethods[i], batch, excluded);
      if (t)
        tables[i] = std::move(*t);
      else
        refused[i] = t.error().message;
    }
  }
  if (!tables[0] && !tables[1] && !tables[2]) raise("rimu weights: " + refused[2]);
  std::string warning;
  if (std::string what = inconsistentInputs(parameterProvenance(text), chosen); !what.empty()) {
    if (!accept_readout)
      raise("rimu weights: refused: " + what +
            " (look at the curves; --accept-readout uses these values anyway)");
    warning = what;
  }
  const int c = chosen == Method::Paper ? 0 : chosen == Method::InverseVariance ? 1 : 2;
  if (!tables[c]) raise("rimu weights: " + refused[c]);
  WeightTable table = *tables[c];
  table.created_utc = nowIso8601();

  py::dict out;
  out["table"] = toPython(nlohmann::json::parse(toJson(table)));
  out["method"] = methodName(chosen);
  out["boards"] = table.board_ids;
  out["excluded"] = table.excluded;
  out["source"] = noise.source;
  py::dict predicted, refusals, best;
  for (int i = 0; i < 3; ++i) {
    if (tables[i]) {
      predicted[methodName(kMethods[i])] = fusedDict(*tables[i]);
      best = bestDict(*tables[i]);  // the same for every method: the boards' own noise
    } else {
      predicted[methodName(kMethods[i])] = py::none();
      refusals[methodName(kMethods[i])] = refused[i];
    }
  }
  out["predicted"] = predicted;
  out["refused"] = refusals;
  out["best_board"] = best;
  out["warning"] = warning;
  return out;
}

}  // namespace

void bindWeights(py::module_& m) {
  m.def("weights", &weights, py::arg("allan"), py::arg("method"), py::arg("mounting") = py::none(),
        py::arg("batch") = "", py::arg("exclude") = std::vector<std::string>{},
        py::arg("accept_readout") = false,
        R"doc(Fusion weights from Allan noise parameters (rimu weights).

allan           path of a `rimu allan --json` document (docs/allan-json.md), or such a
                document as a dict: {"channels": [{"name": "b1.gyr.x", "rate_hz": 125,
                **rimu.noise_params(...)}, ...]}
method          "paper" (w ~ 1/(B N)), "inverse-variance" (w ~ 1/N^2) or "equal"
mounting        path of a mounting file (docs/fusion.md); None: the reference cube
batch           batch name stored in the table
exclude         board ids to leave out (weight 0, the others renormalised), e.g. ["b5"]
accept_readout  use parameters marked inconsistent (then "warning" says which) instead of
                refusing them

Returns a dict: table (the weight table as `rimu weights --out` writes it, canonical JSON as
Python objects), method, boards, excluded, source, predicted ({method: {gyr|acc|mag: {x|y|z:
{N, B, K}}}} in SI - rad/s/sqrt(Hz), rad/s, ... - or None for a refused method), refused
({method: reason}), best_board ({gyr|acc: {axis: {N|B: {board, value, sqrt_n_bound}}}}),
warning. Raises rimu.Error with the message `rimu weights` prints for the same input.)doc");
}

}  // namespace rimu::python
