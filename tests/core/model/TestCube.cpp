// SPDX-License-Identifier: GPL-3.0-or-later
// The cube's face table: six proper rotations with the sensor z axis along
// the outward normal, distinct DEVICE_INFO codes, names and codes that map
// both ways, and the SensorTile magnetometer swap (a reflection).
#include <QTest>
#include <cmath>
#include <set>
#include <string>

#include "model/Cube.h"

using namespace rimu::model;

class TestCube : public QObject {
  Q_OBJECT
 private slots:
  void facesAreProperRotationsWithZOutward() {
    std::set<int> codes;
    std::set<std::string> names;
    for (const CubeFace& f : kCubeFaces) {
      codes.insert(f.code);
      names.insert(f.name);
      const auto& R = f.R_bs;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          double dot = 0;
          for (int k = 0; k < 3; ++k) dot += R[i][k] * R[j][k];
          QCOMPARE(dot, i == j ? 1.0 : 0.0);
        }
      const double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                         R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                         R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
      QVERIFY2(det == 1.0, f.name);
      // Column 2 of R_bs is the sensor z axis in body axes: the outward normal.
      for (int i = 0; i < 3; ++i) QCOMPARE(R[i][2], f.normal[i]);
    }
    QCOMPARE(int(codes.size()), 6);
    QCOMPARE(int(names.size()), 6);
    QVERIFY(kBoardOffset_m > 0.025 && kBoardOffset_m < 0.028);  // hardware.md 3.1
  }

  void namesAndCodesMapBothWays() {
    for (const CubeFace& f : kCubeFaces) {
      QCOMPARE(faceCode(f.name), f.code);
      QCOMPARE(faceName(f.code), std::string(f.name));
      QCOMPARE(cubeFace(f.name), &f);
      QCOMPARE(cubeFace(int(f.code)), &f);
    }
    QCOMPARE(int(faceCode("none")), int(RIMU_FACE_UNKNOWN));
    QCOMPARE(int(faceCode("+x")), int(RIMU_FACE_UNKNOWN));
    QCOMPARE(faceName(RIMU_FACE_UNKNOWN), std::string());
    QCOMPARE(faceName(7), std::string());
    QVERIFY(cubeFace(std::string("none")) == nullptr);
    QCOMPARE(std::string(kCubeFaces[0].name), std::string("+X"));
    QCOMPARE(std::string(kCubeFaces[5].name), std::string("-Z"));
  }

  void magnetometerSwapIsAReflection() {
    const auto& P = kSensorTileMagSwap;
    QCOMPARE(P[0][1] * P[1][0] * P[2][2], 1.0);
    QCOMPARE(P[0][0] + P[1][1], 0.0);
  }
};

QTEST_APPLESS_MAIN(TestCube)
#include "TestCube.moc"
