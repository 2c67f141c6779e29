// SPDX-License-Identifier: GPL-3.0-or-later
// Weight tables: exact weights of hand-made parameter sets for every method,
// the body-axis permutation (body x on the +X board is its sensor z), rotated
// boards, the prediction formulas, the best board and sqrt(n) bound, the
// refusals, and reading `rimu allan --json`.
#include <QTest>
#include <cmath>
#include <numbers>
#include <random>

#include "fusion/WeightTable.h"

using namespace rimu;
using namespace rimu::fusion;

namespace {

constexpr size_t G = 0, A = 1, M = 2;

// Three boards on +X, -X, +Y. Sensor-axis values differ per axis so that a
// wrong permutation shows. Units: 1e-4 (N), 1e-5 (B), 1e-6 (K), SI.
NoiseSet threeBoards() {
  NoiseSet s;
  s.source = "test";
  s.rate_hz = 125;
  s.present = {true, true, false};
  // Body x: +X board -> sensor z, -X -> sensor z, +Y -> sensor x.
  // Body y: +X -> y, -X -> y, +Y -> sensor z. Body z: +X -> x, -X -> x, +Y -> y.
  const double N[3][3] = {{7, 5, 1}, {9, 8, 2}, {2, 3, 4}};
  const double B[3][3] = {{6, 5, 1}, {9, 8, 0.5}, {1, 2, 3}};
  const double K[3][3] = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  for (int b = 0; b < 3; ++b) {
    BoardSensorNoise bn;
    bn.id = "b" + std::to_string(b + 1);
    for (int a = 0; a < 3; ++a)
      for (size_t sen : {G, A}) {
        AxisNoise& x = bn.axes[sen][static_cast<size_t>(a)];
        const double f = sen == G ? 1.0 : 10.0;  // acc = 10 x gyro numbers
        x.N = N[b][a] * 1e-4 * f;
        x.B = B[b][a] * 1e-5 * f;
        x.K = K[b][a] * 1e-6 * f;
      }
    s.boards.push_back(bn);
  }
  return s;
}

std::vector<double> col(const WeightTable& t, size_t s, int k) {
  std::vector<double> v;
  for (const auto& b : t.weights[s]) v.push_back(b[static_cast<size_t>(k)]);
  return v;
}

void near(double a, double b, double rel = 1e-12) {
  QVERIFY2(std::abs(a - b) <= rel * std::abs(b),
           (std::to_string(a) + " vs " + std::to_string(b)).c_str());
}

QString msg(const Error& e) { return QString::fromStdString(e.message); }

// JSON written with single quotes.
std::string q(const char* s) {
  std::string r(s);
  for (char& c : r)
    if (c == '\'') c = '"';
  return r;
}

AxisNoise onlyN(double n) {
  AxisNoise a;
  a.N = n;
  return a;
}

}  // namespace

class TestWeights : public QObject {
  Q_OBJECT
 private slots:
  void namesAndParse() {
    QCOMPARE(QString(methodName(Method::Paper)), QString("paper"));
    QCOMPARE(QString(methodName(Method::InverseVariance)), QString("inverse-variance"));
    QCOMPARE(QString(sensorName(Sensor::Mag)), QString("mag"));
    QVERIFY(*parseMethod("equal") == Method::Equal);
    QCOMPARE(msg(parseMethod("best").error()),
             QString("method: expected paper, inverse-variance or equal, got \"best\""));
  }

  void inverseVarianceExactWithPermutation() {
    auto t = computeWeights(threeBoards(), Mounting::defaultCube(3), Method::InverseVariance, "B7");
    QVERIFY2(t, t ? "" : t.error().message.c_str());
    QCOMPARE(QString::fromStdString(t->batch), QString("B7"));
    QCOMPARE(t->rate_hz, 125.0);
    // Body x: N = 1 (b1 sensor z), 2 (b2 sensor z), 2 (b3 sensor x):
    // w ~ 1, 1/4, 1/4 -> 2/3, 1/6, 1/6.
    auto w = col(*t, G, 0);
    near(w[0], 2.0 / 3);
    near(w[1], 1.0 / 6);
    near(w[2], 1.0 / 6);
    // Body y: b1 sensor y = 5, b2 sensor y = 8, b3 sensor z = 4.
    w = col(*t, G, 1);
    const double sy = 1 / 25.0 + 1 / 64.0 + 1 / 16.0;
    near(w[0], (1 / 25.0) / sy);
    near(w[1], (1 / 64.0) / sy);
    near(w[2], (1 / 16.0) / sy);
    // Body z: b1 sensor x = 7, b2 sensor x = 9, b3 sensor y = 3.
    w = col(*t, G, 2);
    const double sz = 1 / 49.0 + 1 / 81.0 + 1 / 9.0;
    near(w[2], (1 / 9.0) / sz);
    // The stored noise is in body axes.
    QCOMPARE(*t->noise[G][0][0].N, 1e-4);
    QCOMPARE(*t->noise[G][2][1].N, 4e-4);
    near(*t->noise[A][1][2].B, 9e-4);
    for (size_t s : {G, A})
      for (int k = 0; k < 3; ++k) {
        double sum = 0;
        for (double v : col(*t, s, k)) sum += v;
        QVERIFY(std::abs(sum - 1) < 1e-15);
      }
    // Accelerometer numbers are 10x the gyro's: the same weights.
    for (int k = 0; k < 3; ++k)
      for (size_t i = 0; i < 3; ++i) near(col(*t, A, k)[i], col(*t, G, k)[i]);
  }

  void paperAndEqualExact() {
    auto p = computeWeights(threeBoards(), Mounting::defaultCube(3), Method::Paper);
    QVERIFY(p);
    // Body x: (B, N) = (1, 1), (0.5, 2), (1, 2): w ~ 1, 1, 1/2 -> 0.4, 0.4, 0.2.
    auto w = col(*p, G, 0);
    near(w[0], 0.4);
    near(w[1], 0.4);
    near(w[2], 0.2);
    auto e = computeWeights(threeBoards(), Mounting::defaultCube(3), Method::Equal);
    QVERIFY(e);
    for (size_t s : {G, A, M})
      for (int k = 0; k < 3; ++k)
        for (double v : col(*e, s, k)) QCOMPARE(v, 1.0 / 3);
  }

  void predictionFormulas() {
    const Mounting cube = Mounting::defaultCube(3);
    auto iv = computeWeights(threeBoards(), cube, Method::InverseVariance);
    auto pa = computeWeights(threeBoards(), cube, Method::Paper);
    auto eq = computeWeights(threeBoards(), cube, Method::Equal);
    QVERIFY(iv && pa && eq);
    const auto fi = predictFused(*iv), fp = predictFused(*pa), fe = predictFused(*eq);
    // Inverse variance: N_fused = (sum N_i^-2)^-1/2 = (1 + 1/4 + 1/4)^-1/2.
    near(*fi[G][0].N, 1e-4 * std::sqrt(2.0 / 3));
    // Paper, w = (0.4, 0.4, 0.2): sqrt(0.16 + 0.16 * 4 + 0.04 * 4) = sqrt(0.96).
    near(*fp[G][0].N, 1e-4 * std::sqrt(0.96));
    // B and K with the same weights: sqrt(sum w^2 X^2).
    near(*fp[G][0].B, 1e-5 * std::sqrt(0.16 * 1 + 0.16 * 0.25 + 0.04 * 1));
    near(*fp[G][0].K, 1e-6 * std::sqrt(0.16 * 9 + 0.16 * 36 + 0.04 * 49));
    // Equal: sqrt(sum N^2) / n.
    near(*fe[G][0].N, 1e-4 * std::sqrt(1 + 4 + 4) / 3);
    // Magnetometer: no parameters -> equal weights and no prediction.
    QVERIFY(!fi[M][0].N);
    QCOMPARE(QString::fromStdString(fi[M][0].N_why), QString("b1: no mag channels in test"));
    // Best board and sqrt(n) bound.
    const SingleBest best = bestSingleBoard(axisNoise(*iv, Sensor::Gyr, 0));
    QCOMPARE(best.board, 0);
    QCOMPARE(*best.value, 1e-4);
    near(*best.sqrt_n_bound, 1e-4 / std::sqrt(3.0));
    const SingleBest bestB = bestSingleBoard(axisNoise(*iv, Sensor::Gyr, 0), 1);
    QCOMPARE(bestB.board, 1);  // B of body x: 1, 0.5, 1
    QCOMPARE(*bestB.value, 0.5e-5);
    QVERIFY(bestSingleBoard({}).board < 0);
    // The single-axis formula with explicit weights.
    const AxisNoise f = predictFused({0.5, 0.5}, {onlyN(3.0), onlyN(4.0)}, {"p", "q"});
    QCOMPARE(*f.N, 2.5);
    QVERIFY(!f.B);
    QCOMPARE(QString::fromStdString(f.B_why), QString("p: "));
  }

  // Inverse variance is the minimum-variance weighting for white noise: never
  // worse than paper or equal, never worse than the best board, never below
  // the sqrt(n) bound.
  void inverseVarianceIsOptimalOnWhiteNoise() {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.2, 5.0);
    for (int trial = 0; trial < 200; ++trial) {
      const size_t n = 2 + static_cast<size_t>(trial % 15);
      std::vector<AxisNoise> nz(n);
      std::vector<std::string> ids(n);
      for (auto& a : nz) {
        a.N = u(rng);
        a.B = u(rng);
      }
      const auto wi = axisWeights(Method::InverseVariance, nz, ids, "t");
      const auto wp = axisWeights(Method::Paper, nz, ids, "t");
      const auto we = axisWeights(Method::Equal, nz, ids, "t");
      QVERIFY(wi && wp && we);
      const double ni = *predictFused(*wi, nz, ids).N, np = *predictFused(*wp, nz, ids).N,
                   ne = *predictFused(*we, nz, ids).N;
      double inv = 0;
      for (const auto& a : nz) inv += 1 / (*a.N * *a.N);
      near(ni, 1 / std::sqrt(inv), 1e-12);
      QVERIFY(ni <= np * (1 + 1e-12));
      QVERIFY(ni <= ne * (1 + 1e-12));
      const SingleBest best = bestSingleBoard(nz);
      QVERIFY(ni <= *best.value);
      QVERIFY(ni >= *best.sqrt_n_bound * (1 - 1e-12));
    }
  }

  void rotatedBoardCombinesVariances() {
    Mounting m = Mounting::defaultCube(3);
    const double c = std::sqrt(0.5);
    m.boards[2].R_bs << c, -c, 0, c, c, 0, 0, 0, 1;  // b3 turned 45 deg about z
    m.boards[2].face.clear();
    NoiseSet s = threeBoards();
    // b3 sensor x: N 2, sensor y: N 3 -> body x: N^2 = 0.5 * 4 + 0.5 * 9 = 6.5.
    auto t = computeWeights(s, m, Method::InverseVariance);
    QVERIFY(t);
    near(*t->noise[G][2][0].N, 1e-4 * std::sqrt(6.5));
    near(*t->noise[G][2][1].N, 1e-4 * std::sqrt(6.5));
    near(*t->noise[G][2][2].N, 4e-4);  // body z = sensor z
    near(*t->noise[G][2][0].B, 1e-5 * std::sqrt(0.5 * 1 + 0.5 * 4));
    // A term missing on one contributing sensor axis: not determined, named.
    s.boards[2].axes[G][1].B.reset();
    s.boards[2].axes[G][1].B_why = "flat region not reached";
    t = computeWeights(s, m, Method::InverseVariance);
    QVERIFY(t);
    QVERIFY(!t->noise[G][2][0].B);
    QCOMPARE(QString::fromStdString(t->noise[G][2][0].B_why),
             QString("b3.gyr (rotated): sensor y: flat region not reached"));
    QVERIFY(t->noise[G][2][2].B);  // body z does not use sensor y
    auto p = computeWeights(s, m, Method::Paper);
    QCOMPARE(msg(p.error()),
             QString("paper weights need B and N of every board: b3 gyr body x: B not determined "
                     "(b3.gyr (rotated): sensor y: flat region not reached)"));
    const std::array<AxisNoise, 3> ax{onlyN(1.0), onlyN(2.0), onlyN(3.0)};
    QCOMPARE(*bodyAxisNoise(ax, Mounting::defaultCube().boards[0].R_bs, 0).N, 3.0);
  }

  void refusals() {
    const Mounting cube = Mounting::defaultCube(3);
    NoiseSet s = threeBoards();
    s.boards[1].axes[G][2].B.reset();  // b2 sensor z = body x
    s.boards[1].axes[G][2].B_why = "its flat slope region is not reached";
    QCOMPARE(msg(computeWeights(s, cube, Method::Paper).error()),
             QString("paper weights need B and N of every board: b2 gyr body x: B not determined "
                     "(b2.gyr.z: its flat slope region is not reached)"));
    QVERIFY(computeWeights(s, cube, Method::InverseVariance));
    s.boards[0].axes[A][1].N.reset();  // b1 sensor y = body y
    s.boards[0].axes[A][1].N_why = "no white noise";
    QCOMPARE(msg(computeWeights(s, cube, Method::InverseVariance).error()),
             QString("inverse-variance weights need N of every board: b1 acc body y: N not "
                     "determined (b1.acc.y: no white noise)"));
    QVERIFY(computeWeights(s, cube, Method::Equal));
    NoiseSet noAcc = threeBoards();
    noAcc.present[A] = false;
    QCOMPARE(msg(computeWeights(noAcc, cube, Method::InverseVariance).error()),
             QString("inverse-variance weights need N of every board: b1 acc body x: N not "
                     "determined (no acc channels in test)"));
    NoiseSet zero = threeBoards();
    zero.boards[2].axes[G][0].N = 0.0;
    QCOMPARE(msg(computeWeights(zero, cube, Method::InverseVariance).error()),
             QString("inverse-variance weights need N of every board: b3 gyr body x: N = 0 is "
                     "not a finite positive value"));
    // A board whose noise dwarfs the others' gets a weight float32 cannot
    // hold (found by fuzz_weight_files in CI: the file written was refused by
    // every reader): refused with the reason.
    NoiseSet huge = threeBoards();
    huge.boards[0].axes[G][0].N = 1e308;  // b1 sensor x = body z
    huge.boards[0].axes[G][0].B = 1e308;
    for (Method m : {Method::Paper, Method::InverseVariance}) {
      const auto r = computeWeights(huge, cube, m);
      QVERIFY(!r);
      QVERIFY2(msg(r.error()).contains("weights cannot be stored: gyr weights[0][2] (b1 body z)") &&
                   msg(r.error()).contains("the smallest normal float32") &&
                   msg(r.error()).endsWith("exclude that board (--exclude ID) or check its Allan "
                                           "parameters"),
               msg(r.error()).toUtf8());
    }
    QVERIFY(computeWeights(huge, cube, Method::Equal));
    QVERIFY(computeWeights(huge, cube, Method::Paper, "", {"b1"}));
    // Mounting and noise must cover the same boards.
    QCOMPARE(msg(computeWeights(threeBoards(), Mounting::defaultCube(2), Method::Equal).error()),
             QString("mounting: no board b3 (test has channels for it; the mounting has 2 "
                     "boards)"));
    QCOMPARE(msg(computeWeights(threeBoards(), Mounting::defaultCube(4), Method::Equal).error()),
             QString("mounting: board b4 has no channels in test (board counts: mounting 4, "
                     "noise 3)"));
    QCOMPARE(msg(computeWeights(NoiseSet{}, cube, Method::Equal).error()),
             QString("weights: expected 1..16 boards, got 0"));
    QCOMPARE(msg(axisWeights(Method::Equal, {}, {}, "x").error()),
             QString("equal weights: no boards"));
  }

  void magnetometerFallsBackToEqual() {
    NoiseSet s = threeBoards();
    auto t = computeWeights(s, Mounting::defaultCube(3), Method::InverseVariance);
    QVERIFY(t);
    QVERIFY(t->method == Method::InverseVariance);
    QVERIFY(t->sensor_method[G] == Method::InverseVariance);
    QVERIFY(t->sensor_method[M] == Method::Equal);
    QCOMPARE(QString::fromStdString(t->note[M]),
             QString("equal weights: inverse-variance weights need N of every board: b1 mag body "
                     "x: N not determined (no mag channels in test)"));
    for (int k = 0; k < 3; ++k)
      for (double v : col(*t, M, k)) QCOMPARE(v, 1.0 / 3);
    // With magnetometer parameters (R_bm: the SensorTile swap) the method applies:
    // body x on +X is mag z; body y on +X is mag x.
    s.present[M] = true;
    for (auto& b : s.boards)
      for (int a = 0; a < 3; ++a) b.axes[M][static_cast<size_t>(a)].N = 0.1 * (a + 1);
    s.boards[0].axes[M][0].N = 0.05;
    t = computeWeights(s, Mounting::defaultCube(3), Method::InverseVariance);
    QVERIFY(t);
    QVERIFY(t->sensor_method[M] == Method::InverseVariance);
    QVERIFY(t->note[M].empty());
    QCOMPARE(*t->noise[M][0][1].N, 0.05);
    QCOMPARE(*t->noise[M][0][0].N, 0.1 * 3);
  }

  void readsAllanJson() {
    const std::string j =
        q("{'input': 'run.rimu', 'skip_s': 1800, 'channels': ["
          "{'name': 'stim.gyr.x', 'params': {}},"
          "{'name': 'b2.gyr.x', 'rate_hz': 125, 'params': {"
          "  'N': {'value': 0.12, 'unit': 'deg/sqrt(h)'},"
          "  'B': {'value': 3.6, 'unit': 'deg/h', 'value_si': 1.5e-5},"
          "  'K': null}, 'not_determined': {'K': 'its +1/2 slope region is not reached'}},"
          "{'name': 'b1.gyr.x', 'params': {'N': {'value': 2e-5, 'unit': 'rad/s/sqrt(Hz)'}}},"
          "{'name': 'b1.acc.y', 'params': {'N': {'value': 0.03, 'unit': 'm/s/sqrt(h)'}}},"
          "{'name': 'b1.temp', 'params': {}}]}");
    auto s = parseAllanJson(j, "a.json");
    QVERIFY(!s);
    QCOMPARE(msg(s.error()),
             QString("a.json: channel b1.gyr.y missing (the result has 2 of 6 gyr channels)"));
    // A complete gyro set.
    std::string full = q("{'input': 'run.rimu', 'skip_s': 1800, 'channels': [");
    for (int b = 1; b <= 2; ++b)
      for (char a : {'x', 'y', 'z'})
        full += std::string(b == 1 && a == 'x' ? "" : ",") + q("{'name': 'b") + std::to_string(b) +
                ".gyr." + a +
                q("', 'rate_hz': 125, 'params': {'N': {'value': 0.12, 'unit': 'deg/sqrt(h)'},"
                  "'B': {'value': 3.6, 'unit': 'deg/h', 'value_si': 1.5e-5}, 'K': null},"
                  "'not_determined': {'K': 'its +1/2 slope region is not reached'}}");
    full += q(", {'name': 'stim.gyr.x', 'params': {}}]}");
    s = parseAllanJson(full, "a.json");
    QVERIFY2(s, s ? "" : s.error().message.c_str());
    QCOMPARE(s->boards.size(), size_t(2));
    QCOMPARE(QString::fromStdString(s->boards[1].id), QString("b2"));
    QCOMPARE(QString::fromStdString(s->source), QString("a.json (input run.rimu, skip 1800 s)"));
    QCOMPARE(s->rate_hz, 125.0);
    QVERIFY(s->present[G] && !s->present[A] && !s->present[M]);
    // deg/sqrt(h) -> rad/s/sqrt(Hz): / (60 * 180 / pi).
    near(*s->boards[0].axes[G][0].N, 0.12 / (60 * 180 / std::numbers::pi));
    QCOMPARE(*s->boards[0].axes[G][0].B, 1.5e-5);  // value_si preferred
    QVERIFY(!s->boards[0].axes[G][0].K);
    QCOMPARE(QString::fromStdString(s->boards[0].axes[G][0].K_why),
             QString("its +1/2 slope region is not reached"));
  }

  void allanJsonRefusals_data() {
    QTest::addColumn<QString>("json");
    QTest::addColumn<QString>("message");
    QTest::newRow("syntax") << "{"
                            << "a.json: not JSON, expected rimu allan --json output "
                               "(docs/allan-json.md): at line 1, column 2: syntax error while "
                               "parsing object key - unexpected end of input; expected string "
                               "literal";
    QTest::newRow("shape") << "{\"curves\": []}"
                           << "a.json: expected rimu allan --json output, an object with a "
                              "\"channels\" array (docs/allan-json.md)";
    QTest::newRow("no boards") << "{\"channels\": [{\"name\": \"stim.gyr.x\"}]}"
                               << "a.json: no board channels (b<N>.gyr.x ...) in the Allan result";
    QTest::newRow("name") << "{\"channels\": [{\"name\": 3}]}"
                          << "a.json: channels[0].name: expected a string";
    QTest::newRow("dup") << "{\"channels\": [{\"name\": \"b1.gyr.x\", \"params\": {}}, {\"name\": "
                            "\"b1.gyr.x\", \"params\": {}}]}"
                         << "a.json: channels[1]: duplicate channel b1.gyr.x";
    QTest::newRow("params") << "{\"channels\": [{\"name\": \"b1.gyr.x\"}]}"
                            << "a.json: channels[0] (b1.gyr.x).params: expected an object "
                               "(docs/allan-json.md)";
    QTest::newRow("unit") << "{\"channels\": [{\"name\": \"b1.gyr.x\", \"params\": {\"N\": "
                             "{\"value\": 1, \"unit\": \"deg/s\"}}}]}"
                          << "a.json: channels[0] (b1.gyr.x).params.N.unit: expected "
                             "\"deg/sqrt(h)\" or \"rad/s/sqrt(Hz)\", got \"deg/s\"";
    QTest::newRow("negative") << "{\"channels\": [{\"name\": \"b1.acc.z\", \"params\": {\"B\": "
                                 "{\"value_si\": -1}}}]}"
                              << "a.json: channels[0] (b1.acc.z).params.B: expected a finite "
                                 "positive value, got -1";
    QTest::newRow("value") << "{\"channels\": [{\"name\": \"b1.acc.z\", \"params\": {\"K\": "
                              "{\"unit\": \"mg\"}}}]}"
                           << "a.json: channels[0] (b1.acc.z).params.K.value: expected a number";
    QTest::newRow("mag") << "{\"channels\": [{\"name\": \"b1.mag.z\", \"params\": {\"N\": "
                            "{\"value\": 1}}}]}"
                         << "a.json: channels[0] (b1.mag.z).params.N: magnetometer parameters "
                            "need value_si";
  }
  void allanJsonRefusals() {
    QFETCH(QString, json);
    QFETCH(QString, message);
    auto s = parseAllanJson(json.toStdString(), "a.json");
    QVERIFY(!s);
    const QString got = msg(s.error());
    QVERIFY2(got.startsWith(message), got.toUtf8());
    if (!message.endsWith(": ")) QCOMPARE(got, message);
  }
};

QTEST_APPLESS_MAIN(TestWeights)
#include "TestWeights.moc"
