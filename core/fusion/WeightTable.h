// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Fusion weights per board x sensor (gyr, acc, mag) x BODY axis, normalised
// per axis (sum over boards = 1), with where they came from. Computed from
// Allan noise parameters (core/allan/NoiseParams.h, or `rimu allan --json`)
// by a method:
//   paper            w ~ 1 / (B * N), the paper's Equation (4)
//   inverse-variance w ~ 1 / N^2, minimum variance for independent white noise
//   equal            w = 1 / n
// A method whose inputs are not determined (paper without a B) is refused
// with the reason. The predicted fused noise per method and axis is reported
// (inverse-variance: N_fused = (sum N_i^-2)^-1/2; any weights:
// N_fused = sqrt(sum w_i^2 N_i^2) for independent white noise).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/Result.h"
#include "fusion/Mounting.h"

namespace rimu::fusion {

enum class Sensor { Gyr = 0, Acc = 1, Mag = 2 };
inline constexpr int kSensors = 3;
const char* sensorName(Sensor s);  // "gyr", "acc", "mag"

enum class Method { Paper, InverseVariance, Equal };
const char* methodName(Method m);  // "paper", "inverse-variance", "equal"
Result<Method> parseMethod(const std::string& name);

// Noise parameters of one board axis in SI: N [rad/s/sqrt(Hz) or
// m/s^2/sqrt(Hz)], B [rad/s or m/s^2], K [rad/s^2/sqrt(Hz) or m/s^3/sqrt(Hz)];
// nullopt = not determined.
struct AxisNoise {
  std::optional<double> N, B, K;
  // Why a term is not determined (the Allan engine's reason); empty otherwise.
  std::string N_why, B_why, K_why;
  bool operator==(const AxisNoise&) const = default;
};

struct WeightTable {
  int schema_version = 1;
  Method method = Method::InverseVariance;
  std::string batch;                   // user's batch name, may be empty
  std::vector<std::string> board_ids;  // "b1" ...
  std::vector<std::string> serials;    // from DEVICE_INFO, may be empty
  // weights[sensor][board][body axis]; each axis sums to 1 over boards.
  std::array<std::vector<std::array<double, 3>>, kSensors> weights;
  // The noise parameters the weights came from, per sensor, board, BODY axis.
  std::array<std::vector<std::array<AxisNoise, 3>>, kSensors> noise;
  std::string source;       // the Allan result / session the parameters came from
  std::string created_utc;  // ISO 8601
  std::string tool_version = RIMU_VERSION;
  // The method each sensor actually got: `method`, except the magnetometer
  // (the Allan engine gives no magnetometer parameters), which falls back to
  // equal weights with a note saying why.
  std::array<Method, kSensors> sensor_method{Method::InverseVariance, Method::InverseVariance,
                                             Method::InverseVariance};
  std::array<std::string, kSensors> note;
  double rate_hz = 0;  // sample rate of the characterised data (0 = unknown)
  // Boards left out of the fusion (a bad board; `rimu weights --exclude`):
  // weight 0 for every sensor and axis, the others renormalised over the
  // rest. Their noise parameters stay in the table. In table board order.
  std::vector<std::string> excluded;

  size_t boards() const { return board_ids.size(); }
  bool isExcluded(size_t board) const;
  bool operator==(const WeightTable&) const = default;
};

// --- Noise parameters per board SENSOR axis, as the Allan engine gives them --

struct BoardSensorNoise {
  std::string id;  // "b1"
  // axes[sensor][sensor axis x, y, z]
  std::array<std::array<AxisNoise, 3>, kSensors> axes{};
};

struct NoiseSet {
  std::string source;  // e.g. "allan.json (input run.rimu, skip 1800 s)"
  double rate_hz = 0;
  std::vector<BoardSensorNoise> boards;  // sorted by board number
  // The input had channels of this sensor (all boards, all axes).
  std::array<bool, kSensors> present{};
};

// Reads `rimu allan --json` output (docs/allan-json.md): channels named
// b<N>.<gyr|acc|mag>.<x|y|z>; others (stim.*, fused.*) are ignored. A
// parameter's SI value is "value_si" or "value" in the unit of its "unit"
// (display or SI); null = not determined, the reason from "not_determined".
// Errors name `source` and the JSON path; a sensor whose channels cover some
// but not all boards and axes is an error.
Result<NoiseSet> parseAllanJson(const std::string& text, const std::string& source);

// One body axis of board b for sensor s from its sensor axes: with a signed
// permutation R (R_bs; R_bm for the magnetometer) body axis k is the one
// sensor axis j with R(k, j) = +-1, and takes its parameters unchanged. For a
// general rotation v_b,k = sum_j R(k,j) y_s,j of independent sensor axes, so
// each term's variance adds: X_k^2 = sum_j R(k,j)^2 X_j^2 for X = N, B, K (the
// Allan variance of a sum of independent noises is the sum of their Allan
// variances); X_k is not determined if any axis with R(k,j)^2 > 1e-12 lacks X.
AxisNoise bodyAxisNoise(const std::array<AxisNoise, 3>& sensor_axes, const Eigen::Matrix3d& R,
                        int body_axis);

// Weights of one sensor's body axis over the boards by `method`; `noise[i]`
// is board i's body-axis parameters, `what` names the axis for errors
// ("gyr body x"), `ids` the boards. Refused with the reason when a needed term
// is not determined or not positive.
Result<std::vector<double>> axisWeights(Method method, const std::vector<AxisNoise>& noise,
                                        const std::vector<std::string>& ids,
                                        const std::string& what);

// The weight table of `method` for the boards of `noise` mounted as `m`
// (every board of the noise set must be in the mounting and vice versa, by
// id). Gyroscope and accelerometer need the method's inputs (refused with the
// reason otherwise); the magnetometer falls back to equal weights when its
// parameters are missing (note says so).
// `excluded` boards (ids) get weight 0 for every sensor and axis and the
// method runs over the others (so a bad board's missing terms do not refuse
// it); an unknown id or every board excluded is an Error.
Result<WeightTable> computeWeights(const NoiseSet& noise, const Mounting& m, Method method,
                                   const std::string& batch = {},
                                   const std::vector<std::string>& excluded = {});

// `t` with the boards `ids` excluded as well: their weights become 0 and every
// sensor's body axis is renormalised over the boards left (for the inverse-
// variance, paper and equal methods this is the same as computing over them).
// An unknown id or no board left is an Error.
Result<WeightTable> excludeBoards(WeightTable t, const std::vector<std::string>& ids);

// "b5,b2" or repeated options -> ids, in order, without duplicates; empty
// items are an Error.
Result<std::vector<std::string>> parseBoardList(const std::vector<std::string>& items);

// Predicted noise of the weighted sum of independent boards, per term:
// X_fused = sqrt(sum_i w_i^2 X_i^2) for X = N (white noise), B (flicker: the
// Allan variance floor is linear in B^2) and K (rate random walk). With
// inverse-variance weights N_fused = (sum N_i^-2)^-1/2. A term is not
// determined (with the first board's reason) if any board of weight > 0
// lacks it (an excluded board adds nothing).
AxisNoise predictFused(const std::vector<double>& w, const std::vector<AxisNoise>& noise,
                       const std::vector<std::string>& ids);
// For every sensor and body axis of a table.
std::array<std::array<AxisNoise, 3>, kSensors> predictFused(const WeightTable& t);

// The best single board of one body axis for a term (0 = N, 1 = B, 2 = K):
// the board with the lowest value (-1 if no board has it), and the sqrt(n)
// bound X_best / sqrt(n): no weighting of n independent boards gets below it
// (sum w_i = 1 gives sum w_i^2 >= 1/n, so sum w_i^2 X_i^2 >= X_best^2 / n).
struct SingleBest {
  int board = -1;
  AxisNoise noise;
  std::optional<double> value;         // the board's value of the term
  std::optional<double> sqrt_n_bound;  // value / sqrt(n)
};
SingleBest bestSingleBoard(const std::vector<AxisNoise>& noise, int term = 0);
// The same over the boards of `t` that are not excluded (board = index in t).
SingleBest bestSingleBoard(const WeightTable& t, Sensor s, int axis, int term = 0);

// The body-axis noise of every board of one sensor and axis of a table.
std::vector<AxisNoise> axisNoise(const WeightTable& t, Sensor s, int axis);

// --- What the weights rest on (docs/fusion.md "What the weights rest on") --

// Where a board channel's N, B and K come from: "fit", "readout" or "-" (not
// determined), and whether the term is marked inconsistent (the fitted model
// leaves the data's band where the term matters; Allan JSON "inconsistent",
// docs/allan-json.md), with its note.
struct ParamProvenance {
  std::string channel;  // b1.gyr.x
  std::string from[3];  // N, B, K
  bool inconsistent[3] = {false, false, false};
  std::string note[3];
};
// Every board gyroscope and accelerometer channel of a `rimu allan --json`
// document, in its order; nothing for text that is not such a document.
std::vector<ParamProvenance> parameterProvenance(const std::string& allan_json);
// The terms a method's weights rest on (0 = N, 1 = B, 2 = K): paper N and B,
// inverse-variance N, equal none.
bool methodNeeds(Method m, int term);
// "" when no term `method` rests on is marked inconsistent; else the sentence
// "the paper weights rest on 2 parameter(s) marked inconsistent: b1.gyr.x N
// (readout: ...); ..." that `rimu weights` refuses with (or warns with, given
// --accept-readout).
std::string inconsistentInputs(const std::vector<ParamProvenance>& p, Method method);

}  // namespace rimu::fusion
