// SPDX-License-Identifier: GPL-3.0-or-later
// Mounting geometry: the default cube (hardware.md 3.1), the magnetometer
// swap, signed-permutation look-ups, DEVICE_INFO faces and the JSON file with
// every refusal.
#include <Eigen/LU>  // determinant() is defined in the LU module
#include <QTest>

#include "fusion/Mounting.h"

using namespace rimu;
using namespace rimu::fusion;

namespace {
Eigen::Matrix3d rows(std::initializer_list<std::initializer_list<double>> r) {
  Eigen::Matrix3d m;
  int i = 0;
  for (auto row : r) {
    int j = 0;
    for (double v : row) m(i, j++) = v;
    ++i;
  }
  return m;
}
QString err(const Result<Mounting>& r) {
  return r ? QString("<accepted>") : QString::fromStdString(r.error().message);
}
}  // namespace

class TestMounting : public QObject {
  Q_OBJECT
 private slots:
  void defaultCubeFacesRotationsAndPositions() {
    const Mounting m = Mounting::defaultCube();
    QCOMPARE(m.boards.size(), size_t(6));
    const char* faces[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
    for (size_t i = 0; i < 6; ++i) {
      QCOMPARE(QString::fromStdString(m.boards[i].id), QString("b%1").arg(i + 1));
      QCOMPARE(QString::fromStdString(m.boards[i].face), QString(faces[i]));
      // Orthonormal, det +1; the magnetometer swap has det -1.
      QVERIFY((m.boards[i].R_bs * m.boards[i].R_bs.transpose()).isIdentity(1e-15));
      QCOMPARE(m.boards[i].R_bs.determinant(), 1.0);
      QCOMPARE(m.boards[i].R_bm.determinant(), -1.0);
      QVERIFY(m.boards[i].R_bm.isApprox(m.boards[i].R_bs * sensorTileMagSwap()));
      // Sensor z points outward: R_bs e_z is the face normal, 27 mm out.
      const Eigen::Vector3d outward = m.boards[i].R_bs.col(2);
      QVERIFY(outward.isApprox(m.boards[i].r_m / 0.027));
      QCOMPARE(m.boards[i].r_m.norm(), 0.027);
    }
    QVERIFY(m.boards[0].R_bs == rows({{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}}));
    QVERIFY(m.boards[3].R_bs == rows({{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}));
    QVERIFY(m.boards[5].R_bs == rows({{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}));
    QVERIFY(m.boards[0].R_bm == rows({{0, 0, 1}, {1, 0, 0}, {0, -1, 0}}));
  }

  void bodyAxisFollowsThePermutation() {
    const Mounting m = Mounting::defaultCube();
    // Body x on the +X board is its sensor z (hardware.md 3.1 example).
    auto a = m.sensorAxisFor(0, 0);
    QVERIFY(a);
    QCOMPARE(a->first, 2);
    QCOMPARE(a->second, 1);
    a = m.sensorAxisFor(0, 2);  // body z = -sensor x on +X
    QCOMPARE(a->first, 0);
    QCOMPARE(a->second, -1);
    a = m.sensorAxisFor(1, 0);  // body x = -sensor z on -X
    QCOMPARE(a->first, 2);
    QCOMPARE(a->second, -1);
    a = m.sensorAxisFor(5, 1);  // body y = -sensor y on -Z
    QCOMPARE(a->first, 1);
    QCOMPARE(a->second, -1);
    // Magnetometer on +X: body y = mag x (R_bm row 1 = (1, 0, 0)).
    a = m.magAxisFor(0, 1);
    QCOMPARE(a->first, 0);
    QCOMPARE(a->second, 1);
    // For every board and axis the look-up reproduces v_b = R_bs y_s.
    const Eigen::Vector3d v_b(1.5, -2.25, 3.125);
    for (size_t b = 0; b < 6; ++b) {
      const Eigen::Vector3d y_s = m.boards[b].R_bs.transpose() * v_b;
      const Eigen::Vector3d y_m = m.boards[b].R_bm.transpose() * v_b;
      for (int k = 0; k < 3; ++k) {
        auto s = m.sensorAxisFor(b, k);
        auto g = m.magAxisFor(b, k);
        QVERIFY(s && g);
        QCOMPARE(s->second * y_s[s->first], v_b[k]);
        QCOMPARE(g->second * y_m[g->first], v_b[k]);
      }
    }
    QCOMPARE(QString::fromStdString(m.sensorAxisFor(6, 0).error().message),
             QString("mounting: board index 6 out of range (6 boards)"));
    QCOMPARE(QString::fromStdString(m.sensorAxisFor(0, 3).error().message),
             QString("mounting: board b1: R_bs body axis 3 out of range 0..2"));
  }

  void generalRotationIsNotAPermutation() {
    Mounting m = Mounting::defaultCube(1);
    const double c = std::sqrt(0.5);
    m.boards[0].R_bs = rows({{c, -c, 0}, {c, c, 0}, {0, 0, 1}});
    QVERIFY(!isSignedPermutation(m.boards[0].R_bs));
    QCOMPARE(QString::fromStdString(m.sensorAxisFor(0, 0).error().message),
             QString("mounting: board b1: R_bs is not a signed permutation"));
    QVERIFY(isSignedPermutation(rows({{0, -1, 0}, {0, 0, 1}, {-1, 0, 0}})));
    QVERIFY(!isSignedPermutation(rows({{0, 1, 0}, {0, 1, 0}, {1, 0, 0}})));
    QVERIFY(!isSignedPermutation(rows({{1e-3, 1, 0}, {1, 0, 0}, {0, 0, 1}})));
  }

  void cubeSizes() {
    QCOMPARE(Mounting::defaultCube(0).boards.size(), size_t(1));
    QCOMPARE(Mounting::defaultCube(3).boards.size(), size_t(3));
    const Mounting m8 = Mounting::defaultCube(8);
    QCOMPARE(m8.boards.size(), size_t(8));
    QCOMPARE(QString::fromStdString(m8.boards[7].id), QString("b8"));
    QVERIFY(m8.boards[6].R_bs.isIdentity());
    QVERIFY(m8.boards[6].r_m.isZero());
    QCOMPARE(Mounting::defaultCube(99).boards.size(), size_t(kMaxBoards));
    QCOMPARE(m8.indexOf("b8"), 7);
    QCOMPARE(m8.indexOf("b9"), -1);
  }

  void fromDeviceInfoFaces() {
    DeviceInfo info;
    info.boards.resize(2);
    info.boards[0].face = RIMU_FACE_NZ;
    info.boards[0].serial = "ST-0001";
    info.boards[1].face = RIMU_FACE_PY;
    auto m = Mounting::fromDeviceInfo(info);
    QVERIFY(m);
    QCOMPARE(QString::fromStdString(m->boards[0].face), QString("-Z"));
    QCOMPARE(QString::fromStdString(m->boards[0].serial), QString("ST-0001"));
    QVERIFY(m->boards[1].R_bs == rows({{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}));
    info.boards[1].face = RIMU_FACE_UNKNOWN;
    info.boards[1].serial = "ST-0002";
    QCOMPARE(err(Mounting::fromDeviceInfo(info)),
             QString("DEVICE_INFO: board b2 (serial \"ST-0002\"): face code 0 is not a cube face "
                     "(expected 1..6 = +X, -X, +Y, -Y, +Z, -Z); give a mounting file"));
    info.boards.clear();
    QCOMPARE(err(Mounting::fromDeviceInfo(info)),
             QString("DEVICE_INFO: expected 1..16 boards, got 0"));
  }

  void fileDefaultsAndRoundTrip() {
    auto m = Mounting::parse(
        R"({"boards": [{"face": "+X"}, {"id": "top", "face": "-Z", "serial": "S2",
            "position_m": [0.001, -0.002, -0.03]},
            {"rotation": [[0, 1, 0], [-1, 0, 0], [0, 0, 1]]}]})");
    QVERIFY2(m, err(m).toUtf8());
    QCOMPARE(m->boards.size(), size_t(3));
    QCOMPARE(QString::fromStdString(m->boards[0].id), QString("b1"));
    QVERIFY(m->boards[0].R_bs == Mounting::defaultCube().boards[0].R_bs);
    QCOMPARE(m->boards[0].r_m.x(), 0.027);
    QCOMPARE(QString::fromStdString(m->boards[1].id), QString("top"));
    QCOMPARE(QString::fromStdString(m->boards[1].serial), QString("S2"));
    QCOMPARE(m->boards[1].r_m.z(), -0.03);
    // A given rotation without mag_rotation: the magnetometer follows, R_bs P.
    QVERIFY(m->boards[2].R_bm == m->boards[2].R_bs * sensorTileMagSwap());
    QVERIFY(m->boards[2].r_m.isZero());
    const std::string j = m->toJson();
    auto back = Mounting::parse(j);
    QVERIFY2(back, err(back).toUtf8());
    QCOMPARE(back->toJson(), j);
    for (size_t i = 0; i < 3; ++i) {
      QVERIFY(back->boards[i].R_bs == m->boards[i].R_bs);
      QVERIFY(back->boards[i].R_bm == m->boards[i].R_bm);
      QVERIFY(back->boards[i].r_m == m->boards[i].r_m);
      QVERIFY(back->boards[i].face == m->boards[i].face);
    }
    QVERIFY(Mounting::parse(Mounting::defaultCube().toJson()));
  }

  void fileRefusals_data() {
    QTest::addColumn<QString>("json");
    QTest::addColumn<QString>("message");
    QTest::newRow("syntax") << "{\"boards\": ["
                            << "mounting: invalid JSON: ";
    QTest::newRow("not object") << "[1]"
                                << "mounting: expected a JSON object {\"boards\": [...]}";
    QTest::newRow("unknown top") << "{\"boards\": [{}], \"cube\": 1}"
                                 << "mounting: cube: unknown key (see docs/fusion.md)";
    QTest::newRow("format") << "{\"format\": \"x\", \"boards\": [{}]}"
                            << "mounting: format: expected \"rimu-mounting\"";
    QTest::newRow("version") << "{\"version\": 2, \"boards\": [{}]}"
                             << "mounting: version: expected 1";
    QTest::newRow("no boards") << "{}"
                               << "mounting: boards: missing (expected an array)";
    QTest::newRow("empty") << "{\"boards\": []}"
                           << "mounting: boards: expected an array of 1..16 board objects";
    QTest::newRow("unknown key") << "{\"boards\": [{\"colour\": 1}]}"
                                 << "mounting: boards[0].colour: unknown key (see docs/fusion.md)";
    // A key with a newline (found by fuzz_weight_files): still one line.
    QTest::newRow("newline in key") << "{\"boards\": [{\"col\\nour\": 1}]}"
                                    << "mounting: boards[0].col\\nour: unknown key (see docs/fusion.md)";
    QTest::newRow("face") << "{\"boards\": [{}, {\"face\": \"+W\"}]}"
                          << "mounting: boards[1].face: expected a face +X, -X, +Y, -Y, +Z, -Z or "
                             "none, got \"+W\"";
    QTest::newRow("dup") << "{\"boards\": [{}, {\"id\": \"b1\"}]}"
                         << "mounting: boards[1].id: duplicate board id \"b1\"";
    QTest::newRow("rot shape") << "{\"boards\": [{\"rotation\": [[1, 0, 0], [0, 1, 0]]}]}"
                               << "mounting: boards[0].rotation: expected a 3x3 array of numbers "
                                  "(rows)";
    QTest::newRow("rot det") << "{\"boards\": [{\"rotation\": [[0,1,0],[1,0,0],[0,0,1]]}]}"
                             << "mounting: boards[0].rotation: expected an orthonormal matrix with "
                                "det +1 (within 1e-6), got det -1";
    QTest::newRow("rot scale") << "{\"boards\": [{\"rotation\": [[2,0,0],[0,1,0],[0,0,1]]}]}"
                               << "mounting: boards[0].rotation: expected an orthonormal matrix "
                                  "with det +1 (within 1e-6), got max |R R^T - I| = 3";
    QTest::newRow("mag") << "{\"boards\": [{\"mag_rotation\": [[1,0,0],[0,1,0],[0,0,0.5]]}]}"
                         << "mounting: boards[0].mag_rotation: expected an orthonormal matrix "
                            "with det +1 or -1 (within 1e-6), got max |R R^T - I| = 0.75";
    QTest::newRow("rot num") << "{\"boards\": [{\"rotation\": [[1,0,0],[0,1,0],[0,0,\"1\"]]}]}"
                             << "mounting: boards[0].rotation[2][2]: expected a finite number";
    QTest::newRow("pos") << "{\"boards\": [{\"position_m\": [0, 0, 27]}]}"
                         << "mounting: boards[0].position_m[2]: expected a number within +-1 m";
    QTest::newRow("pos len") << "{\"boards\": [{\"position_m\": [0, 0]}]}"
                             << "mounting: boards[0].position_m: expected an array of 3 numbers "
                                "[m]";
    QTest::newRow("id type") << "{\"boards\": [{\"id\": 3}]}"
                             << "mounting: boards[0].id: expected a string";
  }
  void fileRefusals() {
    QFETCH(QString, json);
    QFETCH(QString, message);
    const QString got = err(Mounting::parse(json.toStdString()));
    QVERIFY2(got.startsWith(message), got.toUtf8());
    if (!message.endsWith(": ")) QCOMPARE(got, message);
    // A mag rotation with det -1 is accepted (the SensorTile swap).
    QVERIFY(Mounting::parse("{\"boards\": [{\"mag_rotation\": [[0,1,0],[1,0,0],[0,0,1]]}]}"));
  }
};

QTEST_APPLESS_MAIN(TestMounting)
#include "TestMounting.moc"
