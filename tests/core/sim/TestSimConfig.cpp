// SPDX-License-Identifier: GPL-3.0-or-later
// The simulator configuration: defaults, round trip, merging and every
// validation message; fault-spec parsing.
#include <QTest>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>

#include "sim/Faults.h"
#include "sim/SimConfig.h"

using namespace rimu;
using namespace rimu::sim;
using Json = nlohmann::ordered_json;

namespace {

// Parses the default configuration with one change applied to its JSON.
std::string errorWith(const std::function<void(Json&)>& edit) {
  Json j = Json::parse(toJson(defaultConfig()));
  edit(j);
  auto r = parseConfig(j.dump());
  return r ? std::string("(accepted)") : r.error().message;
}

}  // namespace

class TestSimConfig : public QObject {
  Q_OBJECT
 private slots:
  void defaultsAreTheDocumentedCube() {
    const SimConfig c = defaultConfig();
    QCOMPARE(c.boards.size(), size_t{6});
    const char* faces[] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
    for (size_t i = 0; i < 6; ++i) {
      QCOMPARE(c.boards[i].id, "b" + std::to_string(i + 1));
      QCOMPARE(c.boards[i].face, std::string(faces[i]));
      for (int k = 0; k < 3; ++k) {
        QVERIFY(c.boards[i].gyr.arw[k] >= 0.1 && c.boards[i].gyr.arw[k] <= 0.3);
        QVERIFY(c.boards[i].gyr.bi[k] >= 2 && c.boards[i].gyr.bi[k] <= 10);
        QVERIFY(c.boards[i].acc.vrw[k] >= 0.01 && c.boards[i].acc.vrw[k] <= 0.05);
        QVERIFY(c.boards[i].acc.bi[k] >= 0.02 && c.boards[i].acc.bi[k] <= 0.1);
      }
    }
    // +X board: R_bs = [0 0 1; 0 1 0; -1 0 0] (hardware.md 3.1), 27 mm out.
    const Mat3 px{{{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}}};
    QVERIFY(c.boards[0].rotation == px);
    QVERIFY((c.boards[0].position_m == Vec3{0.027, 0, 0}));
    QVERIFY((c.boards[3].position_m == Vec3{0, -0.027, 0}));
    // mag axes: mag_x = acc_y, mag_y = acc_x -> R_bm = R_bs P.
    const Mat3 pxm{{{0, 0, 1}, {1, 0, 0}, {0, -1, 0}}};
    QVERIFY(c.boards[0].mag_rotation == pxm);
    // the boards differ (a batch, not copies)
    QVERIFY(c.boards[0].gyr.arw != c.boards[1].gyr.arw);
    QCOMPARE(c.sensors.gyr_fs_dps, 250);
    QCOMPARE(c.sensors.acc_fs_g, 4);
    QCOMPARE(gyrMdpsPerLsb(250), 8.75);
    QCOMPARE(accMgPerLsb(4), 0.122);
    QCOMPARE(c.stim300.gyr_arw, 0.15);
    QCOMPARE(c.stim300.gyr_bi, 0.3);
    QCOMPARE(c.stim300.acc_vrw, 0.07);
    QCOMPARE(c.stim300.acc_bi, 0.04);
    QCOMPARE(c.stim300.datagram_id, 0xA7);
    QCOMPARE(c.earth.latitude_deg, 40.85);
    QCOMPARE(c.earth.field_uT, 46.0);
    QCOMPARE(c.earth.inclination_deg, 56.0);
    QCOMPARE(c.earth.declination_deg, 0.0);
    QVERIFY(validateConfig(c).ok());
    // The filter chain (issue 18), off by default until the fault detector
    // handles correlated residuals (SimConfig.h); when on: LSM6DSM at ODR
    // 104 Hz, gyro chain 33 Hz, accelerometer LPF1 ODR/2, LPF2 off; STIM300 262 Hz.
    QVERIFY(!c.sensors.filters);
    QCOMPARE(lsm6dsmFilterChain(c.sensors).gyr_hz, 0.0);  // off: the identity
    SensorConfig on = c.sensors;
    on.filters = true;
    QCOMPARE(on.odr_hz, 104.0);
    QCOMPARE(on.acc_lpf2_div, 0);
    QCOMPARE(c.stim300.lpf_hz, 262);
    const FilterChain fc = lsm6dsmFilterChain(on);
    QCOMPARE(fc.gyr_hz, 33.0);
    QCOMPARE(fc.acc_lpf1_hz, 52.0);
    QCOMPARE(fc.acc_lpf2_hz, 0.0);
    SensorConfig s = on;
    s.acc_lpf2_div = 50;
    s.odr_hz = 208;
    QCOMPARE(lsm6dsmFilterChain(s).acc_lpf2_hz, 208.0 / 50);
    QCOMPARE(lsm6dsmFilterChain(s).gyr_hz, 67.0);
    s.filters = false;  // the pre-issue-18 simulator
    QCOMPARE(lsm6dsmFilterChain(s).gyr_hz, 0.0);
    QCOMPARE(lsm6dsmFilterChain(s).acc_lpf1_hz, 0.0);
  }

  void filterChainKeysAreChecked() {
    QCOMPARE(errorWith([](Json& j) { j["sensors"]["filter_chain"]["odr_hz"] = 100; }),
             std::string("sensors.filter_chain.odr_hz: expected an LSM6DSM ODR (12.5, 26, 52, 104, "
                         "208, 416, 833, 1666, 3332, 6664), got 100"));
    QVERIFY(errorWith([](Json& j) { j["sensors"]["filter_chain"]["acc_lpf2_div"] = 7; })
                .rfind("sensors.filter_chain.acc_lpf2_div", 0) == 0);
    QVERIFY(errorWith([](Json& j) { j["stim300"]["lpf_hz"] = 100; }).rfind("stim300.lpf_hz", 0) ==
            0);
    QCOMPARE(errorWith([](Json& j) { j["sensors"]["filter_chain"]["enabled"] = false; }),
             std::string("(accepted)"));
  }

  void roundTripIsExact() {
    const SimConfig c = defaultConfig();
    const std::string text = toJson(c);
    auto back = parseConfig(text);
    QVERIFY2(back.ok(), back ? "" : back.error().message.c_str());
    QVERIFY(*back == c);
    QCOMPARE(toJson(*back), text);
    // Stable and every key present.
    QCOMPARE(toJson(defaultConfig()), text);
    const Json j = Json::parse(text);
    QCOMPARE(j.begin().key(), std::string("device"));
    QVERIFY(j["boards"][2]["gyr"].contains("scale_ppm_per_degC"));
    QCOMPARE(j["stim300"]["datagram_id"].get<std::string>(), std::string("0xA7"));
    QCOMPARE(j["temperature"]["warmup"]["tau_s"].get<double>(), 300.0);
  }

  void roundTripOfUnusualValues() {
    SimConfig c = defaultConfig();
    c.boards[1].gyr.arw = {0.1 + 0.2, 1e-300, 0.12345678901234567};
    c.boards[1].mag.soft_iron = {{{1.01, 0.02, 0}, {0.02, 0.98, 0}, {0, 0, 1.0000001}}};
    c.stim300.datagram_id = 0x93;
    c.ahrs.enabled = false;
    auto back = parseConfig(toJson(c));
    QVERIFY(back.ok());
    QVERIFY(*back == c);
  }

  void partialConfigMergesOntoDefaults() {
    auto r = parseConfig(R"({"earth": {"latitude_deg": 10}, "ahrs": {"rate_hz": 20}})");
    QVERIFY(r.ok());
    SimConfig want = defaultConfig();
    want.earth.latitude_deg = 10;
    want.ahrs.rate_hz = 20;
    QVERIFY(*r == want);
    QVERIFY(parseConfig("{}").ok());
    QVERIFY(*parseConfig("{}") == defaultConfig());
  }

  void givenBoardsReplaceTheDefaults() {
    auto r = parseConfig(
        R"({"boards": [{"face": "+Z"}, {"id": "top2", "face": "-Z", "gyr": {"arw": [0.2, 0.3, 0.4]}}]})");
    QVERIFY2(r.ok(), r ? "" : r.error().message.c_str());
    QCOMPARE(r->boards.size(), size_t{2});
    QCOMPARE(r->boards[0].id, std::string("b1"));
    QCOMPARE(r->boards[1].id, std::string("top2"));
    const BoardConfig typ = typicalBoard("-Z").value();
    QVERIFY(r->boards[1].rotation == typ.rotation);
    QVERIFY((r->boards[1].position_m == Vec3{0, 0, -0.027}));
    QVERIFY((r->boards[1].gyr.arw == Vec3{0.2, 0.3, 0.4}));
    QVERIFY(r->boards[1].gyr.bi == typ.gyr.bi);
  }

  void validationMessages_data() {
    QTest::addColumn<int>("which");
    QTest::addColumn<QString>("message");
    const std::pair<int, const char*> cases[] = {
        {0, "boards[2].gyr.arw: expected an array of 3 non-negative numbers, got 2 elements"},
        {1, "boards[0].gyr.bi: expected an array of 3 non-negative numbers, got -1 at index 1"},
        {2, "boards[1].acc.vrw: expected an array of 3 non-negative numbers, got \"x\""},
        {3, "boards[0].gyr.colour: unknown key (see docs/sim-config.md)"},
        {4, "colour: unknown key (see docs/sim-config.md)"},
        {5,
         "boards[3].rotation: expected an orthonormal matrix with det +1 (within 1e-6), got det "
         "-1"},
        {6,
         "boards[3].rotation: expected an orthonormal matrix with det +1 (within 1e-6), got max "
         "|R R^T - I| = 0.1"},
        {7, "boards: expected an array of 1..16 board objects, got an array of 0 elements"},
        {8, "boards: expected an array of 1..16 board objects, got an array of 17 elements"},
        {9, "boards[4].id: duplicate board id \"b1\""},
        {10, "sensors.gyr_fs_dps: expected one of 125, 250, 500, 1000, 2000, got 300"},
        {11, "earth.latitude_deg: expected a number in [-90, 90], got 95"},
        {12, "boards[0].face: expected one of +X, -X, +Y, -Y, +Z, -Z, none, got \"+W\""},
        {13,
         "stim300.datagram_id: expected a STIM300 normal-mode datagram id with accelerometers "
         "as a string like \"0xA7\", got \"0x90\""},
        {14,
         "boards[1].mag_rotation: expected an orthonormal matrix with det +1 or -1 (within "
         "1e-6), got max |R R^T - I| = 1"},
        {15,
         "boards[0].mag.soft_iron: expected a 3x3 matrix (an array of 3 rows of 3 numbers), "
         "got an array of 2 elements as row 1"},
        {16, "boards[2].id: expected a string of 1-15 letters, digits or '_', got \"b.3\""},
        {17, "device.firmware_version: expected MAJOR.MINOR.PATCH with each 0..255, got \"1.x\""},
        {18, "stim300.enabled: expected true or false, got 1"},
        {19, "temperature.warmup: expected an object, got 5"},
        {20, "boards[0].misalignment_mrad: expected a small rotation vector (norm <= 100 mrad)"},
        {21, "stim300.acc_range_g: expected one of 5, 10, 30, 80, got 16"},
        {22, "temperature.warmup.tau_s: expected a number in [0.001, 1000000], got 0"},
        {23, "ahrs.noise_deg: expected an array of 3 non-negative numbers, got an object"},
    };
    for (const auto& [i, m] : cases)
      QTest::newRow(qPrintable(QString::number(i))) << i << QString(m);
  }

  void validationMessages() {
    QFETCH(int, which);
    QFETCH(QString, message);
    const std::function<void(Json&)> edits[] = {
        [](Json& j) {
          j["boards"][2]["gyr"]["arw"] = {0.1, 0.2};
        },
        [](Json& j) {
          j["boards"][0]["gyr"]["bi"] = {1, -1, 1};
        },
        [](Json& j) { j["boards"][1]["acc"]["vrw"] = "x"; },
        [](Json& j) { j["boards"][0]["gyr"]["colour"] = 1; },
        [](Json& j) { j["colour"] = "blue"; },
        [](Json& j) {
          j["boards"][3]["rotation"] = {{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        },
        [](Json& j) {
          j["boards"][3]["rotation"] = {{1, 0.1, 0}, {0, 1, 0}, {0, 0, 1}};
        },
        [](Json& j) { j["boards"] = Json::array(); },
        [](Json& j) {
          Json b = j["boards"][0];
          j["boards"] = Json::array();
          for (int i = 0; i < 17; ++i) {
            b["id"] = "b" + std::to_string(i);
            j["boards"].push_back(b);
          }
        },
        [](Json& j) { j["boards"][4]["id"] = "b1"; },
        [](Json& j) { j["sensors"]["gyr_fs_dps"] = 300; },
        [](Json& j) { j["earth"]["latitude_deg"] = 95; },
        [](Json& j) { j["boards"][0]["face"] = "+W"; },
        [](Json& j) { j["stim300"]["datagram_id"] = "0x90"; },
        [](Json& j) {
          j["boards"][1]["mag_rotation"] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 0}};
        },
        [](Json& j) {
          j["boards"][0]["mag"]["soft_iron"] = {{1, 0, 0}, {0, 1}, {0, 0, 1}};
        },
        [](Json& j) { j["boards"][2]["id"] = "b.3"; },
        [](Json& j) { j["device"]["firmware_version"] = "1.x"; },
        [](Json& j) { j["stim300"]["enabled"] = 1; },
        [](Json& j) { j["temperature"]["warmup"] = 5; },
        [](Json& j) {
          j["boards"][0]["misalignment_mrad"] = {100, 10, 0};
        },
        [](Json& j) { j["stim300"]["acc_range_g"] = 16; },
        [](Json& j) { j["temperature"]["warmup"]["tau_s"] = 0; },
        [](Json& j) { j["ahrs"]["noise_deg"] = Json::object(); },
    };
    QCOMPARE(QString::fromStdString(errorWith(edits[which])), message);
  }

  void mirroredMagRotationIsAccepted() {
    // det -1 is fine for the magnetometer (the SensorTile's axis swap).
    const std::string e = errorWith([](Json& j) {
      j["boards"][0]["mag_rotation"] = {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}};
    });
    QCOMPARE(e, std::string("(accepted)"));
  }

  void badJsonText() {
    auto r = parseConfig("{\"earth\": {");
    QVERIFY(!r.ok());
    QCOMPARE(r.error().message,
             std::string("config: invalid JSON at line 1, column 12: syntax error while parsing "
                         "object key - unexpected end of input; expected string literal"));
    auto r2 = parseConfig("[1, 2]");
    QCOMPARE(r2.error().message,
             std::string("config: expected a JSON object, got an array of 2 elements"));
  }

  void validateCatchesCodeBuiltConfigs() {
    SimConfig c = defaultConfig();
    c.boards[5].gyr.rrw[2] = -1;
    QCOMPARE(validateConfig(c).error().message,
             std::string("boards[5].gyr.rrw: expected an array of 3 non-negative numbers, got -1 "
                         "at index 2"));
  }

  // ---- fault specs -------------------------------------------------------
  void faultSpecsParse() {
    auto f = parseFault("b3.gyr.z:stuck@600");
    QVERIFY(f.ok());
    QCOMPARE(f->board, std::string("b3"));
    QCOMPARE(f->sensor, 0);
    QCOMPARE(f->axis, 2);
    QVERIFY(f->kind == FaultKind::Stuck);
    QCOMPARE(f->t_s, 600.0);
    QVERIFY(std::isinf(f->duration_s));
    f = parseFault("b2.acc.x:bias-step@300:0.2");
    QVERIFY(f.ok());
    QVERIFY(f->kind == FaultKind::BiasStep);
    QCOMPARE(f->value, 0.2);
    QCOMPARE(faultValueSI(*f), 0.2e-3 * 9.80665);
    f = parseFault("b1.gyr.y:spike@10+0.5:50");
    QVERIFY(f.ok());
    QCOMPARE(f->duration_s, 0.5);
    QVERIFY(f->has_duration);
    QCOMPARE(faultValueSI(*f), 50 * std::numbers::pi / 180);
    f = parseFault("b4:dropout@100+5");
    QVERIFY(f.ok());
    QCOMPARE(f->sensor, -1);
    QCOMPARE(f->duration_s, 5.0);
    f = parseFault("b5.acc.z:noise@60:10");
    QVERIFY(f.ok());
    QCOMPARE(f->value, 10.0);
    f = parseFault("b5.mag:noise@1e2:2");
    QVERIFY(f.ok());
    QCOMPARE(f->t_s, 100.0);
    QCOMPARE(f->axis, -1);
  }

  void faultSpecErrors_data() {
    QTest::addColumn<QString>("spec");
    QTest::addColumn<QString>("message");
    const char* tail = " (expected BOARD[.SENSOR[.AXIS]]:KIND@T_S[+DURATION_S][:VALUE])";
    const std::pair<const char*, const char*> cases[] = {
        {"b3.gyr.z", "missing ':' after the target"},
        {"b3.gyx.z:stuck@1", "unknown sensor \"gyx\" (expected gyr, acc or mag)"},
        {"b3.gyr.w:stuck@1", "unknown axis \"w\" (expected x, y or z)"},
        {"b3.gyr.z.q:stuck@1", "target \"b3.gyr.z.q\" has too many parts"},
        {":stuck@1", "missing board id"},
        {"b3.gyr.z:stuck", "missing '@' and the start time"},
        {"b3.gyr.z:melt@1",
         "unknown kind \"melt\" (expected stuck, bias-step, spike, noise or dropout)"},
        {"b3.gyr.z:stuck@-1", "start time \"-1\" is not a number of seconds >= 0"},
        {"b3.gyr.z:stuck@abc", "start time \"abc\" is not a number of seconds >= 0"},
        {"b3.gyr.z:stuck@5+0", "duration \"0\" is not a number of seconds > 0"},
        {"b3.gyr.z:spike@5", "spike needs a value (':VALUE')"},
        {"b3.gyr.z:stuck@5:1", "stuck takes no value"},
        {"b3.gyr.z:spike@5:x", "value \"x\" is not a number"},
        {"b3.gyr:noise@5:-2", "noise factor \"-2\" must be >= 0"},
        {"b3.gyr:dropout@5", "dropout applies to a whole board: give BOARD only"},
        {"b3:bias-step@5:1",
         "bias-step needs a sensor (gyr, acc or mag): its value has the sensor's unit"},
    };
    for (const auto& [s, m] : cases)
      QTest::newRow(s) << QString(s) << QString("fault \"%1\": %2%3").arg(s, m, tail);
  }

  void faultSpecErrors() {
    QFETCH(QString, spec);
    QFETCH(QString, message);
    auto f = parseFault(spec.toStdString());
    QVERIFY(!f.ok());
    QCOMPARE(QString::fromStdString(f.error().message), message);
  }

  void faultUnknownBoard() {
    auto r = parseFaults({"b1.gyr.x:stuck@1", "b9.gyr.x:stuck@1"}, {"b1", "b2"});
    QVERIFY(!r.ok());
    QCOMPARE(
        r.error().message,
        std::string(
            "fault \"b9.gyr.x:stuck@1\": unknown board \"b9\" (the configuration has b1, b2)"));
    QCOMPARE(parseFaults({"b2:dropout@3"}, {"b1", "b2"})->size(), size_t{1});
  }
};

QTEST_APPLESS_MAIN(TestSimConfig)
#include "TestSimConfig.moc"
