// SPDX-License-Identifier: GPL-3.0-or-later
// WGS-84 normal gravity, Earth rate and the geomagnetic field vector of the
// simulator's Earth model against the values in hardware.md section 7.
#include <QTest>
#include <cmath>
#include <numbers>

#include "model/Earth.h"

using namespace rimu::model;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRadpsToDegph = 180.0 / std::numbers::pi * 3600.0;

EarthModel at(double lat_deg, double h_m = 0) {
  EarthModel e;
  e.latitude_deg = lat_deg;
  e.height_m = h_m;
  return e;
}
}  // namespace

class TestEarth : public QObject {
  Q_OBJECT
 private slots:
  void somiglianaGravity_data() {
    QTest::addColumn<double>("lat");
    QTest::addColumn<double>("h");
    QTest::addColumn<double>("g");
    // hardware.md section 7, computed from NIMA TR8350.2.
    QTest::newRow("equator") << 0.0 << 0.0 << 9.7803253;
    QTest::newRow("naples") << 40.85 << 0.0 << 9.8024559;
    QTest::newRow("45") << 45.0 << 0.0 << 9.8061978;
    QTest::newRow("pole") << 90.0 << 0.0 << 9.8321849;
    QTest::newRow("south pole") << -90.0 << 0.0 << 9.8321849;
    QTest::newRow("naples 100 m") << 40.85 << 100.0 << 9.8021473;
  }
  void somiglianaGravity() {
    QFETCH(double, lat);
    QFETCH(double, h);
    QFETCH(double, g);
    const EarthModel e = at(lat, h);
    QVERIFY2(std::abs(e.gravity_mps2() - g) < 1e-7,
             qPrintable(QString::number(e.gravity_mps2(), 'f', 9)));
    const Eigen::Vector3d gn = e.gravity_n();
    QCOMPARE(gn.x(), 0.0);
    QCOMPARE(gn.y(), 0.0);
    QCOMPARE(gn.z(), e.gravity_mps2());
  }
  void gravityDefaultsAreNaples() {
    QVERIFY(std::abs(EarthModel{}.gravity_mps2() - 9.8024559) < 1e-7);
    QCOMPARE(kStandardGravity_mps2, 9.80665);
  }
  void freeAirGradient() {
    // About -3.086e-6 m/s^2 per metre near the surface (hardware.md section 7).
    const double grad = (at(40.85, 100).gravity_mps2() - at(40.85, 0).gravity_mps2()) / 100.0;
    QVERIFY2(std::abs(grad - -3.086e-6) < 0.005e-6, qPrintable(QString::number(grad, 'e', 6)));
  }
  void earthRateNaples() {
    const Eigen::Vector3d w = at(40.85).earthRate_n();
    QVERIFY2(std::abs(w.x() * kRadpsToDegph - 11.38) < 0.005,
             qPrintable(QString::number(w.x() * kRadpsToDegph)));
    QCOMPARE(w.y(), 0.0);
    QVERIFY2(std::abs(w.z() * kRadpsToDegph - -9.84) < 0.005,
             qPrintable(QString::number(w.z() * kRadpsToDegph)));
    QVERIFY(std::abs(w.norm() - 7.292115e-5) < 1e-18);
    QVERIFY(std::abs(w.norm() * kRadpsToDegph - 15.041) < 0.001);
  }
  void earthRateEquatorAndPoles() {
    const Eigen::Vector3d eq = at(0).earthRate_n();
    QCOMPARE(eq.x(), kEarthRate_radps);
    QCOMPARE(eq.z(), -0.0);
    const Eigen::Vector3d np = at(90).earthRate_n();
    QVERIFY(std::abs(np.x()) < 1e-20);
    QCOMPARE(np.z(), -kEarthRate_radps);  // up at the north pole = -down
    const Eigen::Vector3d sp = at(-90).earthRate_n();
    QCOMPARE(sp.z(), kEarthRate_radps);
  }
  void magneticField() {
    EarthModel e;  // 46 uT, inclination 56 deg, declination 0
    Eigen::Vector3d b = e.magneticField_n_uT();
    QVERIFY(std::abs(b.x() - 46.0 * std::cos(56.0 * kDeg)) < 1e-12);
    QVERIFY(std::abs(b.y()) < 1e-15);
    QVERIFY(std::abs(b.z() - 46.0 * std::sin(56.0 * kDeg)) < 1e-12);
    QVERIFY(std::abs(b.z() - 38.1357) < 1e-4);
    QVERIFY(std::abs(b.norm() - 46.0) < 1e-12);

    e.declination_deg = 4.0;  // east of north
    b = e.magneticField_n_uT();
    const double h = 46.0 * std::cos(56.0 * kDeg);
    QVERIFY(std::abs(b.x() - h * std::cos(4.0 * kDeg)) < 1e-12);
    QVERIFY(std::abs(b.y() - h * std::sin(4.0 * kDeg)) < 1e-12);
    QVERIFY(b.y() > 0);
    QVERIFY(std::abs(std::atan2(b.y(), b.x()) / kDeg - 4.0) < 1e-12);

    e.inclination_deg = -30.0;  // southern hemisphere: field points up
    e.field_uT = 30.0;
    b = e.magneticField_n_uT();
    QVERIFY(std::abs(b.z() - -15.0) < 1e-12);
    QVERIFY(std::abs(b.norm() - 30.0) < 1e-12);
  }
};

QTEST_APPLESS_MAIN(TestEarth)
#include "TestEarth.moc"
