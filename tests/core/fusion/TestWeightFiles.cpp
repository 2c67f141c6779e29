// SPDX-License-Identifier: GPL-3.0-or-later
// Weight files: round trips of every format, the blob byte by byte (every
// single-byte change rejected, by the C++ reader and the C99 firmware reader
// alike), the C header's CRC, Kalibr values and refusals, and every
// validation message.
#include <QTest>
#include <map>
#include <set>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "fusion/WeightFiles.h"
#include "protocol/Crc32.h"
#include "protocol/rimu_protocol.h"

using namespace rimu;
using namespace rimu::fusion;

namespace {

constexpr size_t G = 0, A = 1, M = 2;

// Six boards on the default cube, every term determined (SI).
NoiseSet cubeNoise(bool withK = true) {
  NoiseSet s;
  s.source = "allan.json (input run.rimu)";
  s.rate_hz = 125;
  s.present = {true, true, false};
  for (int b = 0; b < 6; ++b) {
    BoardSensorNoise bn;
    bn.id = "b" + std::to_string(b + 1);
    for (int a = 0; a < 3; ++a) {
      const double f = 1 + 0.1 * b + 0.03 * a;
      bn.axes[G][static_cast<size_t>(a)] = {
          3e-5 * f, 1.5e-5 / f, withK ? std::optional(2e-7 * f) : std::nullopt,
          "",       "",         withK ? "" : "its +1/2 slope region is not reached"};
      bn.axes[A][static_cast<size_t>(a)] = {3e-4 * f * f, 5e-4 * f, 2.5e-6 * f, "", "", ""};
    }
    s.boards.push_back(bn);
  }
  return s;
}

WeightTable table(Method m = Method::InverseVariance, bool withK = true) {
  Mounting cube = Mounting::defaultCube(6);
  cube.boards[2].serial = "ST-3";
  auto t = computeWeights(cubeNoise(withK), cube, m, "batch-7");
  if (!t) qFatal("%s", t.error().message.c_str());
  t->created_utc = "2025-03-01T10:00:00Z";
  return *t;
}

QString msg(const Error& e) { return QString::fromStdString(e.message); }
template <class T>
QString err(const Result<T>& r) {
  return r ? QString("<accepted>") : msg(r.error());
}

std::string str(const std::vector<uint8_t>& b) { return std::string(b.begin(), b.end()); }

}  // namespace

class TestWeightFiles : public QObject {
  Q_OBJECT
 private slots:
  void formatNames() {
    QCOMPARE(QString(formatName(WeightFormat::CHeader)), QString("c-header"));
    QVERIFY(*parseWeightFormat("kalibr") == WeightFormat::Kalibr);
    QCOMPARE(err(parseWeightFormat("yaml")),
             QString("format: expected json, c-header, blob or kalibr, got \"yaml\""));
    QCOMPARE(blobSize(6), size_t(232));
    QCOMPARE(blobSize(1), size_t(52));
    QCOMPARE(RIMU_WBLOB_SIZE(6), size_t(232));
  }

  void jsonRoundTripIsExact() {
    const WeightTable t = table();
    QVERIFY(validate(t));
    QCOMPARE(t.serials.size(), size_t(6));
    const std::string j = toJson(t);
    auto back = parseWeightsJson(j);
    QVERIFY2(back, err(back).toUtf8());
    QVERIFY(*back == t);
    QCOMPARE(toJson(*back), j);
    // Canonical: keys sorted, two-space indent, the units stated.
    QVERIFY(j.rfind("{\n  \"batch\": \"batch-7\",\n  \"boards\": [", 0) == 0);
    QVERIFY(j.find("\"gyr\": {\n      \"B\": \"rad/s\"") != std::string::npos);
    QVERIFY(j.find("\"serial\": \"ST-3\"") != std::string::npos);
    // Not-determined terms keep their reason through the file.
    const WeightTable nk = table(Method::InverseVariance, false);
    auto nkBack = parseWeightsJson(toJson(nk));
    QVERIFY(nkBack && *nkBack == nk);
    QCOMPARE(QString::fromStdString(nkBack->noise[G][0][0].K_why),
             QString("b1.gyr.z: its +1/2 slope region is not reached"));
    QVERIFY(readWeightTable(j));
  }

  void jsonRefusals_data() {
    QTest::addColumn<QString>("from");
    QTest::addColumn<QString>("to");
    QTest::addColumn<QString>("message");
    QTest::newRow("format") << "\"format\": \"rimu-weights\""
                            << "\"format\": \"x\""
                            << "weights JSON: format: expected \"rimu-weights\"";
    QTest::newRow("schema") << "\"schema_version\": 1"
                            << "\"schema_version\": 2"
                            << "weights JSON: schema_version: expected 1, got 2";
    QTest::newRow("unknown") << "\"batch\": \"batch-7\""
                             << "\"batch\": \"batch-7\", \"x\": 1"
                             << "weights JSON: x: unknown key (see docs/weights.schema.json)";
    QTest::newRow("missing") << "\"batch\": \"batch-7\","
                             << ""
                             << "weights JSON: batch: missing";
    QTest::newRow("method") << "\"method\": \"inverse-variance\""
                            << "\"method\": \"best\""
                            << "weights JSON: method: expected paper, inverse-variance or equal, "
                               "got \"best\"";
    QTest::newRow("units") << "\"K\": \"rad/s^2/sqrt(Hz)\""
                           << "\"K\": \"deg/h/sqrt(h)\""
                           << "weights JSON: units: expected ";
    QTest::newRow("rate") << "\"rate_hz\": 125.0"
                          << "\"rate_hz\": -1"
                          << "weights JSON: rate_hz: expected a non-negative number [Hz] (0 = "
                             "unknown)";
    QTest::newRow("id") << "\"id\": \"b2\""
                        << "\"id\": \"b1\""
                        << "weights JSON: boards[1].id: duplicate board id \"b1\"";
    QTest::newRow("sensor") << "\"mag\": {"
                            << "\"magn\": {"
                            << "weights JSON: sensors.magn: unknown key (see "
                               "docs/weights.schema.json)";
    QTest::newRow("note") << "\"note\": \"\""
                          << "\"note\": 1"
                          << "weights JSON: sensors.acc.note: expected a string";
    // A key with a newline (found by fuzz_weight_files in CI): still one line.
    QTest::newRow("newline in key") << "\"batch\": \"batch-7\""
                                    << "\"batch\": \"batch-7\", \"x\\ny\": 1"
                                    << "weights JSON: x\\ny: unknown key (see docs/weights.schema.json)";
    QTest::newRow("syntax") << "\"batch\": \"batch-7\","
                            << "\"batch\": \"batch-7\""
                            << "weights JSON: invalid JSON at line 3, column 10: syntax error "
                               "while parsing object - unexpected string literal; expected '}'";
  }
  void jsonRefusals() {
    QFETCH(QString, from);
    QFETCH(QString, to);
    QFETCH(QString, message);
    std::string j = toJson(table());
    const size_t at = j.find(from.toStdString());
    QVERIFY(at != std::string::npos);
    j.replace(at, static_cast<size_t>(from.size()), to.toStdString());
    const QString got = err(parseWeightsJson(j));
    QVERIFY2(got.startsWith(message), got.toUtf8());
    if (!message.endsWith(": ") && !message.endsWith("expected ")) QCOMPARE(got, message);
  }

  void jsonWeightAndNoiseRefusals() {
    nlohmann::json j = nlohmann::json::parse(toJson(table()));
    auto withEdit = [&](auto edit) {
      nlohmann::json c = j;
      edit(c);
      return err(parseWeightsJson(c.dump()));
    };
    QCOMPARE(
        withEdit([](auto& c) { c["sensors"]["gyr"]["weights"][2][1] = 0.5; }),
        QString("weights JSON: gyr body y: weights sum to ") +
            QString::number(0.5 + 1 - j["sensors"]["gyr"]["weights"][2][1].get<double>(), 'g', 9) +
            " over the boards, expected 1 within 1e-6");
    QCOMPARE(withEdit([](auto& c) { c["sensors"]["acc"]["weights"][0][0] = -0.1; }),
             QString("weights JSON: acc weights[0][0] (b1 body x): expected a finite positive "
                     "weight >= 1.17549435e-38 (the smallest normal float32), got -0.1"));
    QCOMPARE(withEdit([](auto& c) { c["sensors"]["acc"]["weights"][0][2] = "0.1"; }),
             QString("weights JSON: sensors.acc.weights[0][2]: expected a number, got \"0.1\""));
    QCOMPARE(withEdit([](auto& c) { c["sensors"]["acc"]["weights"].erase(5); }),
             QString("weights JSON: sensors.acc.weights: expected 6 rows (one per board) of 3 "
                     "weights, got 5 rows"));
    QCOMPARE(withEdit([](auto& c) { c["sensors"]["gyr"]["noise"][1][0]["N"] = -3; }),
             QString("weights JSON: gyr noise[1][0].N: expected a finite positive value, got -3"));
    QCOMPARE(withEdit([](auto& c) { c["sensors"]["gyr"]["noise"][1][0]["N"] = "a"; }),
             QString("weights JSON: sensors.gyr.noise[1][0].N: expected a number (SI) or null"));
    QCOMPARE(withEdit([](auto& c) {
               c["sensors"]["gyr"]["noise"][1][0]["not_determined"] = {{"N", "x"}};
             }),
             QString("weights JSON: sensors.gyr.noise[1][0].not_determined.N: given for a "
                     "determined term"));
    QCOMPARE(withEdit([](auto& c) { c["boards"] = nlohmann::json::array(); }),
             QString("weights JSON: boards: expected an array of 1..16 boards, got 0"));
    QCOMPARE(withEdit([](auto& c) { c["sensors"]["gyr"]["noise"][0][0].erase("B"); }),
             QString("weights JSON: sensors.gyr.noise[0][0].B: missing"));
    QCOMPARE(err(parseWeightsJson("[1]")),
             QString("weights JSON: expected an object (docs/weights.schema.json)"));
  }

  void validationMessages() {
    WeightTable t = table();
    QVERIFY(validate(t));
    auto v = [](const WeightTable& x) { return err(validate(x)); };
    WeightTable c = t;
    c.schema_version = 2;
    QCOMPARE(v(c), QString("schema_version 2, expected 1"));
    c = t;
    c.board_ids[4] = "b1";
    QCOMPARE(v(c), QString("boards[4].id: duplicate board id \"b1\""));
    c = t;
    c.board_ids[0].clear();
    QCOMPARE(v(c), QString("boards[0].id: empty"));
    c = WeightTable{};
    QCOMPARE(v(c), QString("boards: expected 1..16 boards, got 0"));
    c = t;
    c.weights[M][3][2] = std::nan("");
    QCOMPARE(v(c), QString("mag weights[3][2] (b4 body z): expected a finite positive weight "
                           ">= 1.17549435e-38 (the smallest normal float32), got nan"));
    c = t;
    c.weights[G][0][0] += 2e-6;
    QVERIFY(v(c).startsWith("gyr body x: weights sum to 1.000002"));
    c = t;
    c.weights[G][0][0] += 5e-7;  // within 1e-6: accepted
    QVERIFY(validate(c));
    c = t;
    c.serials.pop_back();
    QCOMPARE(v(c), QString("serials: 5 for 6 boards"));
    c = t;
    c.weights[A].pop_back();
    QCOMPARE(v(c), QString("acc weights: 5 boards, expected 6"));
    c = t;
    c.rate_hz = -1;
    QCOMPARE(v(c), QString("rate_hz: expected a finite non-negative number, got -1"));
  }

  void blobLayoutByteByByte() {
    const WeightTable t = table();
    auto b = toBlob(t);
    QVERIFY(b);
    QCOMPARE(b->size(), size_t(232));
    const uint8_t head[12] = {'R', 'I', 'M', 'W', 1, 0, 6, 0, 3, 0, 0, 0};
    QVERIFY(std::memcmp(b->data(), head, 12) == 0);
    // [sensor][board][axis]: acc board 2 axis y at 12 + 4 * ((1 * 6 + 2) * 3 + 1).
    const size_t off = 12 + 4 * ((1 * 6 + 2) * 3 + 1);
    float f;
    std::memcpy(&f, b->data() + off, 4);  // the test machine is little-endian
    QCOMPARE(f, static_cast<float>(t.weights[A][2][1]));
    const uint32_t crc = crc32(b->data(), 228);
    QCOMPARE(
        uint32_t((*b)[228] | ((*b)[229] << 8) | ((*b)[230] << 16) | (uint32_t((*b)[231]) << 24)),
        crc);
    QCOMPARE(*blobCrc(t), crc);
    // Round trip: the float-rounded weights, ids b1..bN.
    auto back = parseBlob(b->data(), b->size());
    QVERIFY2(back, err(back).toUtf8());
    for (size_t s = 0; s < 3; ++s)
      for (size_t i = 0; i < 6; ++i)
        for (size_t k = 0; k < 3; ++k)
          QCOMPARE(back->weights[s][i][k], double(static_cast<float>(t.weights[s][i][k])));
    QCOMPARE(QString::fromStdString(back->board_ids[5]), QString("b6"));
    QVERIFY(back->noise[G].empty());
    auto again = toBlob(*back);
    QVERIFY(again && *again == *b);
    // The C99 firmware reader agrees.
    rimu_weights w;
    QCOMPARE(rimu_weights_parse(b->data(), b->size(), &w), int(RIMU_WBLOB_OK));
    QCOMPARE(int(w.n_boards), 6);
    QCOMPARE(w.w[1][2][1], static_cast<float>(t.weights[A][2][1]));
    QCOMPARE(w.w[0][6][0], 0.0f);
    QCOMPARE(w.crc, crc);
  }

  void everySingleByteChangeIsRejected() {
    auto b = toBlob(table());
    QVERIFY(b);
    rimu_weights w;
    int rejected = 0;
    for (size_t i = 0; i < b->size(); ++i)
      for (uint8_t x : {uint8_t(0x01), uint8_t(0x80), uint8_t(0xFF), uint8_t(0x5A)}) {
        std::vector<uint8_t> c = *b;
        c[i] ^= x;
        const bool cpp = parseBlob(c.data(), c.size()).ok();
        const int cs = rimu_weights_parse(c.data(), c.size(), &w);
        QVERIFY2(!cpp, ("byte " + std::to_string(i)).c_str());
        QVERIFY2(cs != RIMU_WBLOB_OK, ("byte " + std::to_string(i)).c_str());
        ++rejected;
      }
    QCOMPARE(rejected, 232 * 4);
    // Truncated or extended by one byte.
    std::vector<uint8_t> c = *b;
    c.pop_back();
    QVERIFY(!parseBlob(c.data(), c.size()));
    QCOMPARE(rimu_weights_parse(c.data(), c.size(), &w), int(RIMU_WBLOB_ERR_LENGTH));
    c = *b;
    c.push_back(0);
    QCOMPARE(rimu_weights_parse(c.data(), c.size(), &w), int(RIMU_WBLOB_ERR_LENGTH));
  }

  void blobMessages() {
    const std::vector<uint8_t> good = *toBlob(table());
    auto bad = [&](size_t at, uint8_t v, bool fixCrc) {
      std::vector<uint8_t> c = good;
      c[at] = v;
      if (fixCrc) {
        const uint32_t crc = crc32(c.data(), c.size() - 4);
        for (int i = 0; i < 4; ++i)
          c[c.size() - 4 + static_cast<size_t>(i)] = uint8_t(crc >> (8 * i));
      }
      rimu_weights w;
      return std::pair{err(parseBlob(c.data(), c.size())),
                       rimu_weights_parse(c.data(), c.size(), &w)};
    };
    QCOMPARE(bad(0, 'X', false).first, QString("blob: bytes 0-3: expected the magic \"RIMW\""));
    QCOMPARE(bad(0, 'X', false).second, int(RIMU_WBLOB_ERR_MAGIC));
    QCOMPARE(bad(4, 2, false).first, QString("blob: bytes 4-5: version 2, expected 1"));
    QCOMPARE(bad(4, 2, false).second, int(RIMU_WBLOB_ERR_VERSION));
    QCOMPARE(bad(6, 0, false).first, QString("blob: bytes 6-7: board count 0, expected 1..16"));
    QCOMPARE(bad(7, 1, false).first, QString("blob: bytes 6-7: board count 262, expected 1..16"));
    QCOMPARE(bad(7, 1, false).second, int(RIMU_WBLOB_ERR_BOARDS));
    QCOMPARE(bad(6, 5, false).first, QString("blob: 232 bytes, expected 196 for 5 boards"));
    QCOMPARE(bad(6, 5, false).second, int(RIMU_WBLOB_ERR_LENGTH));
    QCOMPARE(bad(8, 2, false).first,
             QString("blob: byte 8: sensor count 2, expected 3 (gyr, acc, mag)"));
    QCOMPARE(bad(8, 2, false).second, int(RIMU_WBLOB_ERR_SENSORS));
    QCOMPARE(bad(10, 1, false).first, QString("blob: bytes 9-11: reserved, expected 0"));
    QCOMPARE(bad(10, 1, false).second, int(RIMU_WBLOB_ERR_RESERVED));
    const auto crcBad = bad(100, uint8_t(good[100] ^ 4), false);
    QVERIFY2(crcBad.first.startsWith("blob: CRC-32 0x") &&
                 crcBad.first.endsWith("): the blob is damaged") &&
                 crcBad.first.contains(" in bytes 228-231 does not match the content (0x"),
             crcBad.first.toUtf8());
    QCOMPARE(crcBad.second, int(RIMU_WBLOB_ERR_CRC));
    // A valid CRC over a bad value: the value check names it.
    float w00;
    std::memcpy(&w00, good.data() + 12, 4);
    char valMsg[200];
    std::snprintf(valMsg, sizeof valMsg,
                  "blob: gyr weight [board 0][axis x] at byte 12: expected a finite positive "
                  "normal float32 (or 0 for an excluded board), got %.9g",
                  -double(w00));
    QCOMPARE(bad(15, uint8_t(good[15] | 0x80), true).first, QString(valMsg));
    QCOMPARE(bad(15, uint8_t(good[15] | 0x80), true).second, int(RIMU_WBLOB_ERR_VALUE));
    {
      std::vector<uint8_t> c = good;
      const uint8_t inf[4] = {0x00, 0x00, 0x80, 0x7F};  // +inf
      std::memcpy(c.data() + 12 + 4 * 7, inf, 4);
      const uint32_t crc = crc32(c.data(), c.size() - 4);
      for (int i = 0; i < 4; ++i)
        c[c.size() - 4 + static_cast<size_t>(i)] = uint8_t(crc >> (8 * i));
      QCOMPARE(err(parseBlob(c.data(), c.size())),
               QString("blob: gyr weight [board 2][axis y] at byte 40: expected a finite positive "
                       "normal float32 (or 0 for an excluded board), got inf"));
      rimu_weights w;
      QCOMPARE(rimu_weights_parse(c.data(), c.size(), &w), int(RIMU_WBLOB_ERR_VALUE));
    }
    // Weights that do not sum to 1 (the exponent byte of one weight halved).
    const auto sum = bad(14, uint8_t(good[14] - 0x80), true);
    QVERIFY2(sum.first.startsWith("blob: gyr body x: weights sum to "), sum.first.toUtf8());
    QCOMPARE(sum.second, int(RIMU_WBLOB_ERR_SUM));
    QCOMPARE(
        err(parseBlob(good.data(), 10)),
        QString("blob: 10 bytes, shorter than the smallest blob (52 bytes: 16 + 36 per board)"));
  }

  void cHeaderRoundTripAndCrc() {
    const WeightTable t = table();
    auto h = toCHeader(t);
    QVERIFY(h);
    char def[64];
    std::snprintf(def, sizeof def, "#define RIMU_WEIGHTS_CRC32 0x%08Xu\n", *blobCrc(t));
    QVERIFY(h->find(def) != std::string::npos);
    QVERIFY(h->find("#define RIMU_WEIGHTS_N_BOARDS 6\n") != std::string::npos);
    QVERIFY(h->find("static const float rimu_w_gyr[RIMU_WEIGHTS_N_BOARDS][3] = {\n") !=
            std::string::npos);
    QVERIFY(h->find("boards (index: id serial): 0: b1, 1: b2, 2: b3 ST-3,") != std::string::npos);
    auto back = parseCHeader(*h);
    QVERIFY2(back, err(back).toUtf8());
    for (size_t s = 0; s < 3; ++s)
      for (size_t i = 0; i < 6; ++i)
        for (size_t k = 0; k < 3; ++k)
          QCOMPARE(back->weights[s][i][k], double(static_cast<float>(t.weights[s][i][k])));
    QCOMPARE(*blobCrc(*back), *blobCrc(t));
    QCOMPARE(*toCHeader(*back) == *h, false);        // metadata differs (batch, source) ...
    QCOMPARE(str(*toBlob(*back)), str(*toBlob(t)));  // ... the weights do not
    // A user string cannot end the comment or form a trigraph.
    WeightTable evil = t;
    evil.batch = "x */ int y; /* ?\?= \n";
    const std::string eh = *toCHeader(evil);
    QVERIFY(eh.find("x *_/ int y; /_* ?_?= _") != std::string::npos);
    QVERIFY(parseCHeader(eh));
  }

  // Issue #17 item 10: an excluded board (weight 0, the others renormalised) in every format,
  // and in the C99 firmware reader.
  void excludedBoardInEveryFormat() {
    Mounting cube = Mounting::defaultCube(6);
    cube.boards[2].serial = "ST-3";  // (all-empty serials read back as none)
    auto t = computeWeights(cubeNoise(), cube, Method::InverseVariance, "batch-7", {"b5"});
    QVERIFY2(t, err(t).toUtf8());
    QCOMPARE(t->excluded, std::vector<std::string>{"b5"});
    QVERIFY(validate(*t));
    const WeightTable all = table();
    for (size_t s = 0; s < 3; ++s)
      for (size_t k = 0; k < 3; ++k) {
        QCOMPARE(t->weights[s][4][k], 0.0);
        double sum = 0, rest = 0;
        for (size_t i = 0; i < 6; ++i) sum += t->weights[s][i][k];
        for (size_t i = 0; i < 6; ++i) rest += i == 4 ? 0 : all.weights[s][i][k];
        QVERIFY(std::abs(sum - 1) < 1e-12);
        // Renormalised over the rest: the same ratios as with every board in.
        for (size_t i = 0; i < 6; ++i)
          if (i != 4) QVERIFY(std::abs(t->weights[s][i][k] - all.weights[s][i][k] / rest) < 1e-12);
      }
    // excludeBoards on the full table gives the same weights.
    auto ex = excludeBoards(all, {"b5"});
    QVERIFY(ex);
    QCOMPARE(ex->excluded, t->excluded);
    for (size_t s = 0; s < 3; ++s)
      for (size_t k = 0; k < 3; ++k)
        for (size_t i = 0; i < 6; ++i)
          QVERIFY(std::abs(ex->weights[s][i][k] - t->weights[s][i][k]) < 1e-12);
    // The prediction leaves it out; so does the best single board.
    const auto fused = predictFused(*t);
    QVERIFY(fused[G][0].N.has_value());
    QVERIFY(bestSingleBoard(*t, Sensor::Gyr, 0).board != 4);
    // JSON: "excluded" only when there is one; the round trip is exact.
    const std::string j = toJson(*t);
    QVERIFY(j.find("\"excluded\": [\n    \"b5\"\n  ]") != std::string::npos);
    QVERIFY(toJson(all).find("excluded") == std::string::npos);
    auto jb = parseWeightsJson(j);
    QVERIFY2(jb, err(jb).toUtf8());
    QVERIFY(*jb == *t);
    // Blob: +0 weights, read back as excluded by both readers.
    auto b = toBlob(*t);
    QVERIFY2(b, err(b).toUtf8());
    auto bb = parseBlob(b->data(), b->size());
    QVERIFY2(bb, err(bb).toUtf8());
    QCOMPARE(bb->excluded, std::vector<std::string>{"b5"});
    rimu_weights w;
    QCOMPARE(rimu_weights_parse(b->data(), b->size(), &w), int(RIMU_WBLOB_OK));
    QCOMPARE(w.w[0][4][0], 0.0f);
    QVERIFY(w.w[0][3][0] > 0.0f);
    // Zero for part of a board only: refused by both.
    std::vector<uint8_t> part = *toBlob(all);
    for (size_t i = 0; i < 4; ++i) part[12 + i] = 0;  // gyr b1 x
    const uint32_t crc = crc32(part.data(), part.size() - 4);
    for (size_t i = 0; i < 4; ++i) part[part.size() - 4 + i] = uint8_t(crc >> (8 * i));
    QVERIFY(err(parseBlob(part.data(), part.size())).contains("b1 is not excluded"));
    QCOMPARE(rimu_weights_parse(part.data(), part.size(), &w), int(RIMU_WBLOB_ERR_VALUE));
    // C header: 0.0f rows, the comment names it, read back as excluded.
    auto h = toCHeader(*t);
    QVERIFY2(h, err(h).toUtf8());
    QVERIFY(h->find("{0.0f, 0.0f, 0.0f}, /* b5 */") != std::string::npos);
    QVERIFY(h->find(" * excluded (weight 0 for every sensor and axis): b5\n") != std::string::npos);
    auto hb = parseCHeader(*h);
    QVERIFY2(hb, err(hb).toUtf8());
    QCOMPARE(hb->excluded, std::vector<std::string>{"b5"});
    // Kalibr: the fused IMU without it.
    QVERIFY(kalibrFor(*t));
    // `rimu check` says so.
    auto c = checkWeightFile(str(*b));
    QVERIFY(c);
    QVERIFY2(c->summary.find("6 boards (excluded: b5)") != std::string::npos, c->summary.c_str());
    // Refusals.
    QCOMPARE(err(computeWeights(cubeNoise(), cube, Method::Equal, "", {"b9"})),
             QString("exclude b9: no such board (boards: b1, b2, b3, b4, b5, b6)"));
    QVERIFY(err(excludeBoards(all, {"b1", "b2", "b3", "b4", "b5", "b6"}))
                .contains("that is every board; at least one must remain"));
    WeightTable bad = *t;
    bad.weights[G][4][1] = 0.1;
    QVERIFY(err(validate(bad)).contains("expected 0 for an excluded board"));
    bad = *t;
    bad.excluded = {"b7"};
    QVERIFY(err(validate(bad)).contains("\"b7\" is not a board of the table"));
    QCOMPARE(*parseBoardList({"b5,b2", " b5 "}), (std::vector<std::string>{"b5", "b2"}));
    QVERIFY(!parseBoardList({"b5,,b2"}));
  }

  void cHeaderRefusals() {
    const std::string h = *toCHeader(table());
    auto edited = [&](const std::string& from, const std::string& to) {
      std::string c = h;
      const size_t at = c.find(from);
      if (at == std::string::npos) return QString("<pattern not found: %1>").arg(from.c_str());
      c.replace(at, from.size(), to);
      return err(parseCHeader(c));
    };
    const size_t first = h.find("rimu_w_gyr[RIMU_WEIGHTS_N_BOARDS][3] = {\n    {") + 46;
    const std::string w0 = h.substr(first, h.find(',', first) - first);
    const int crcLine = 19, firstRow = 22;
    QVERIFY2(h.find("#define RIMU_WEIGHTS_CRC32") != std::string::npos, h.c_str());
    char crcMsg[160];
    std::snprintf(crcMsg, sizeof crcMsg,
                  "c-header: line %d: RIMU_WEIGHTS_CRC32 0x%08X does not match the arrays", crcLine,
                  *blobCrc(table()));
    const std::string crcHex = h.substr(h.find("CRC32 0x") + 6, 10);
    QCOMPARE(edited("CRC32 " + crcHex, "CRC32 0x00000000"),
             QString("c-header: line %1: RIMU_WEIGHTS_CRC32 0x00000000 does not match the arrays "
                     "(%2): the header was edited or damaged")
                 .arg(crcLine)
                 .arg(QString::fromStdString(crcHex)));
    // Two weights of one axis swapped: the sums hold, the CRC does not.
    const size_t r2 = h.find("{", h.find("/* b1 */")) + 1;
    const std::string w1 = h.substr(r2, h.find(',', r2) - r2);
    std::string swapped = h;
    swapped.replace(r2, w1.size(), w0);
    swapped.replace(first, w0.size(), w1);
    QCOMPARE(err(parseCHeader(swapped)).section(" (0x", 0, 0), QString(crcMsg));
    QVERIFY(edited(w0 + ",", "0.5f,").startsWith("c-header: gyr body x: weights sum to "));
    QVERIFY(edited(w0 + ",", "-" + w0 + ",")
                .startsWith(QString("c-header: line %1: rimu_w_gyr[0][0]: expected a finite "
                                    "positive weight (or 0 for an excluded board), got -0.2")
                                .arg(firstRow)));
    QCOMPARE(edited(w0 + ",", "abc,"),
             QString("c-header: line %1: rimu_w_gyr[0][0]: expected a float literal, got \"abc\"")
                 .arg(firstRow));
    QCOMPARE(edited("#define RIMU_WEIGHTS_N_BOARDS 6", "#define RIMU_WEIGHTS_N_BOARDS 17"),
             QString("c-header: line 18: RIMU_WEIGHTS_N_BOARDS \"17\", expected 1..16"));
    QCOMPARE(edited("#define RIMU_WEIGHTS_N_BOARDS 6", "#define RIMU_WEIGHTS_N_BOARDS 5"),
             QString("c-header: line %1: rimu_w_gyr: more than RIMU_WEIGHTS_N_BOARDS = 5 rows")
                 .arg(firstRow + 5));
    QCOMPARE(
        edited("#define RIMU_WEIGHTS_FORMAT_VERSION 1", "#define RIMU_WEIGHTS_FORMAT_VERSION 2"),
        QString("c-header: line 17: RIMU_WEIGHTS_FORMAT_VERSION 2, expected 1"));
    QCOMPARE(edited("#define RIMU_WEIGHTS_CRC32 0x", "#define RIMU_WEIGHTS_CRC32 "),
             QString("c-header: line %1: RIMU_WEIGHTS_CRC32 \"").arg(crcLine) +
                 QString::fromStdString(h.substr(h.find("CRC32 0x") + 8, 9)) +
                 "\", expected a hexadecimal constant 0x........u");
    QCOMPARE(edited("#define RIMU_WEIGHTS_CRC32", "#define RIMU_WEIGHTS_CRC"),
             QString("c-header: #define RIMU_WEIGHTS_CRC32: missing"));
    QCOMPARE(edited("rimu_w_mag[", "rimu_w_magn["),
             QString("c-header: static const float rimu_w_mag[RIMU_WEIGHTS_N_BOARDS][3]: missing"));
    QCOMPARE(err(parseCHeader("/* x")), QString("c-header: line 1: unterminated comment"));
  }

  void kalibrValuesAndRoundTrip() {
    const WeightTable t = table();
    auto k = kalibrFor(t);
    QVERIFY2(k, err(k).toUtf8());
    const auto f = predictFused(t);
    double gn = 0, ak = 0;
    for (int a = 0; a < 3; ++a) {
      gn = std::max(gn, *f[G][static_cast<size_t>(a)].N);
      ak = std::max(ak, *f[A][static_cast<size_t>(a)].K);
    }
    QCOMPARE(k->gyroscope_noise_density, gn);
    QCOMPARE(k->accelerometer_random_walk, ak);
    QCOMPARE(k->update_rate, 125.0);
    QCOMPARE(kalibrFor(t, 200)->update_rate, 200.0);
    // Inverse variance on the cube: the fused density is below every board's.
    QVERIFY(k->gyroscope_noise_density < 3e-5);
    const std::string y = toKalibrYaml(*k, "from w.json");
    QVERIFY(y.find("\ngyroscope_noise_density: ") != std::string::npos);
    QVERIFY(y.find("  # [rad/s^2/sqrt(Hz)]\n") != std::string::npos);
    QVERIFY(y.find("\nrostopic: /imu0\n") != std::string::npos);
    auto back = parseKalibrYaml(y);
    QVERIFY2(back, err(back).toUtf8());
    QVERIFY(*back == *k);
    auto c = checkWeightFile(y);
    QVERIFY(c && c->format == WeightFormat::Kalibr && c->kalibr);
    QCOMPARE(err(readWeightTable(y)),
             QString("a Kalibr imu.yaml holds noise densities, not weights: give the weight JSON, "
                     "C header or blob"));
  }

  // Issue 16: the file is read by Kalibr, not only by us. Kalibr's imu.yaml
  // (ethz-asl/kalibr wiki, "YAML formats" and "IMU Noise Model") has exactly
  // these keys: accelerometer_noise_density [m/s^2/sqrt(Hz)],
  // accelerometer_random_walk [m/s^3/sqrt(Hz)], gyroscope_noise_density
  // [rad/s/sqrt(Hz)], gyroscope_random_walk [rad/s^2/sqrt(Hz)], rostopic and
  // update_rate [Hz]. The values are checked against a datasheet-style
  // specification converted here by hand, through an independent reader.
  void kalibrKeysAndUnitsAreKalibrs() {
    const double pi = 3.14159265358979323846;
    // ADIS16448-like (the example in Kalibr's issue 63): ARW 0.66 deg/sqrt(h),
    // RRW 10 deg/h/sqrt(h); VRW 0.11 m/s/sqrt(h), acceleration random walk
    // 0.02 m/s/h/sqrt(h).
    const double gN = 0.66 * pi / 180 / 60;          // rad/s/sqrt(Hz) = rad/sqrt(s)
    const double gK = 10.0 * pi / 180 / 3600 / 60;   // rad/s^2/sqrt(Hz)
    const double aN = 0.11 / 60;                     // m/s^2/sqrt(Hz)
    const double aK = 0.02 / 3600 / 60;              // m/s^3/sqrt(Hz)
    NoiseSet s = cubeNoise();
    for (BoardSensorNoise& b : s.boards)
      for (size_t a = 0; a < 3; ++a) {
        b.axes[G][a] = {gN, 1e-5, gK, "", "", ""};
        b.axes[A][a] = {aN, 1e-4, aK, "", "", ""};
      }
    auto t = computeWeights(s, Mounting::defaultCube(6), Method::Equal, "b");
    QVERIFY2(t, err(t).toUtf8());
    auto k = kalibrFor(*t);
    QVERIFY2(k, err(k).toUtf8());
    const std::string y = toKalibrYaml(*k, "spec");
    std::map<std::string, std::string> kv, unit;
    size_t at = 0;
    while (at < y.size()) {
      const size_t end = y.find('\n', at);
      std::string line = y.substr(at, end - at);
      at = end == std::string::npos ? y.size() : end + 1;
      if (line.empty() || line[0] == '#') continue;
      const size_t colon = line.find(':');
      QVERIFY2(colon != std::string::npos, line.c_str());
      std::string value = line.substr(colon + 1);
      const size_t hash = value.find('#');
      if (hash != std::string::npos) {
        unit[line.substr(0, colon)] = value.substr(hash + 1);
        value = value.substr(0, hash);
      }
      value.erase(0, value.find_first_not_of(' '));
      value.erase(value.find_last_not_of(' ') + 1);
      kv[line.substr(0, colon)] = value;
    }
    const std::set<std::string> keys{"accelerometer_noise_density", "accelerometer_random_walk",
                                     "gyroscope_noise_density",     "gyroscope_random_walk",
                                     "rostopic",                    "update_rate"};
    std::set<std::string> got;
    for (const auto& [key, v] : kv) got.insert(key);
    QVERIFY(got == keys);
    // Six equal boards with equal weights: each density divided by sqrt(6).
    auto near = [](const std::string& text, double want) {
      return std::abs(std::stod(text) / want - 1) < 1e-6;
    };
    QVERIFY2(near(kv["gyroscope_noise_density"], gN / std::sqrt(6.0)),
             kv["gyroscope_noise_density"].c_str());
    QVERIFY2(near(kv["gyroscope_random_walk"], gK / std::sqrt(6.0)),
             kv["gyroscope_random_walk"].c_str());
    QVERIFY2(near(kv["accelerometer_noise_density"], aN / std::sqrt(6.0)),
             kv["accelerometer_noise_density"].c_str());
    QVERIFY2(near(kv["accelerometer_random_walk"], aK / std::sqrt(6.0)),
             kv["accelerometer_random_walk"].c_str());
    QCOMPARE(std::stod(kv["update_rate"]), 125.0);
    QCOMPARE(kv["rostopic"], std::string("/imu0"));
    QCOMPARE(unit["gyroscope_noise_density"], std::string(" [rad/s/sqrt(Hz)]"));
    QCOMPARE(unit["gyroscope_random_walk"], std::string(" [rad/s^2/sqrt(Hz)]"));
    QCOMPARE(unit["accelerometer_noise_density"], std::string(" [m/s^2/sqrt(Hz)]"));
    QCOMPARE(unit["accelerometer_random_walk"], std::string(" [m/s^3/sqrt(Hz)]"));
    QCOMPARE(unit["update_rate"], std::string(" [Hz]"));
  }

  void kalibrRefusals() {
    QCOMPARE(err(kalibrFor(table(Method::InverseVariance, false))),
             QString("kalibr: gyroscope_random_walk needs the rate random walk K of every gyr body "
                     "axis: body x: K not determined (b1: b1.gyr.z: its +1/2 slope region is not "
                     "reached)"));
    WeightTable t = table();
    t.rate_hz = 0;
    QCOMPARE(err(kalibrFor(t)), QString("kalibr: update_rate unknown (the weight table has no "
                                        "sample rate): give --rate HZ"));
    const WeightTable blobOnly = *parseBlob(toBlob(t)->data(), blobSize(6));
    QCOMPARE(err(kalibrFor(blobOnly)),
             QString("kalibr: the weight table holds no noise parameters (a blob or C header has "
                     "only weights): export from the weight JSON"));
    const std::string y = toKalibrYaml(*kalibrFor(table()));
    auto edited = [&](const std::string& from, const std::string& to) {
      std::string c = y;
      const size_t at = c.find(from);
      if (at == std::string::npos) return QString("<pattern not found>");
      c.replace(at, from.size(), to);
      return err(parseKalibrYaml(c));
    };
    QCOMPARE(
        edited("update_rate: 125", "update_rate: -125"),
        QString("kalibr: line 9: update_rate: expected a finite positive number, got \"-125\""));
    QCOMPARE(edited("rostopic: /imu0", "T_i_b: 1"),
             QString("kalibr: line 8: T_i_b: unknown key (expected accelerometer_noise_density, "
                     "accelerometer_random_walk, gyroscope_noise_density, gyroscope_random_walk, "
                     "rostopic, update_rate)"));
    QCOMPARE(edited("rostopic: /imu0", "update_rate: 3"),
             QString("kalibr: line 9: update_rate: given twice"));
    QCOMPARE(edited("rostopic: /imu0\n", ""), QString("kalibr: rostopic: missing"));
    QCOMPARE(edited("rostopic: /imu0", "rostopic"),
             QString("kalibr: line 8: expected \"key: value\""));
  }

  void checkDetectsEveryFormat() {
    const WeightTable t = table();
    auto j = checkWeightFile(toJson(t));
    QVERIFY(j && j->format == WeightFormat::Json);
    char crc[16];
    std::snprintf(crc, sizeof crc, "0x%08X", *blobCrc(t));
    QCOMPARE(QString::fromStdString(j->summary),
             QString("valid weights JSON: 6 boards, CRC-32 %1, method inverse-variance, batch "
                     "batch-7")
                 .arg(crc));
    auto h = checkWeightFile(*toCHeader(t));
    QVERIFY(h && h->format == WeightFormat::CHeader);
    QCOMPARE(QString::fromStdString(h->summary),
             QString("valid C header: 6 boards, CRC-32 %1").arg(crc));
    auto b = checkWeightFile(str(*toBlob(t)));
    QVERIFY(b && b->format == WeightFormat::Blob);
    QCOMPARE(QString::fromStdString(b->summary),
             QString("valid RIMW blob: 6 boards, CRC-32 %1").arg(crc));
    QCOMPARE(err(checkWeightFile("hello")),
             QString("not a RIMU weight file: expected weights JSON ('{'), a C header, a RIMW blob "
                     "or a Kalibr imu.yaml"));
    QCOMPARE(err(checkWeightFile("")), err(checkWeightFile("hello")));
    QVERIFY(!checkWeightFile("RIMW"));
    QVERIFY(!checkWeightFile("{}"));
    // The codec table: one row per format in enum order, names and suffixes
    // unique, every row's detect accepting its own encoding and no other's.
    const auto codecTable = table();
    QCOMPARE(int(weightCodecs().size()), 4);
    for (const WeightCodec& c : weightCodecs()) {
      QCOMPARE(&weightCodec(c.format), &c);
      QCOMPARE(*parseWeightFormat(c.name), c.format);
      auto bytes = encodeWeights(codecTable, c.format, {125, "test"});
      QVERIFY2(bytes, c.name);
      for (const WeightCodec& d : weightCodecs())
        QVERIFY2(d.detect(*bytes) == (&d == &c), qPrintable(QString(c.name) + " by " + d.name));
      auto back = checkWeightFile(*bytes);
      QVERIFY2(back, c.name);
      QCOMPARE(back->format, c.format);
    }
    QCOMPARE(QString(weightCodec(WeightFormat::Blob).suffix), QString(".bin"));
    QVERIFY(weightCodec(WeightFormat::Blob).binary && !weightCodec(WeightFormat::Json).binary);
  }
};

QTEST_APPLESS_MAIN(TestWeightFiles)
#include "TestWeightFiles.moc"
