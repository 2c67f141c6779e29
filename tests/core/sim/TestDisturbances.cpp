// SPDX-License-Identifier: GPL-3.0-or-later
// The environment's disturbances of the simulator (sim/Disturbances.h): the
// grammar with one clear message per mistake, and the physics each kind adds.
#include <QtTest>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "sim/Disturbances.h"

using namespace rimu::sim;
using Eigen::Vector3d;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.80665;

Disturbances of(const std::string& spec) {
  auto d = parseDisturbance(spec);
  if (!d) qFatal("%s", d.error().message.c_str());
  return Disturbances({*d});
}
}  // namespace

class TestDisturbances : public QObject {
  Q_OBJECT
 private slots:
  void grammar() {
    auto t = parseDisturbance("tap@20+60:6,1");
    QVERIFY(t.ok());
    QCOMPARE(t->kind, DisturbanceKind::Tap);
    QCOMPARE(t->t_s, 20.0);
    QCOMPARE(t->duration_s, 60.0);
    QCOMPARE(t->value, 6.0);
    QCOMPARE(t->value2, 1.0);
    QCOMPARE(parseDisturbance("tap@3:8")->value2, 2.0);  // default 2 taps/s
    QCOMPARE(parseDisturbance("vibration@1+2:0.5")->value2, 50.0);
    QVERIFY(parseDisturbance("field-drift@0+600:-3").ok());
    const struct {
      const char* spec;
      const char* says;
    } bad[] = {{"tap", "no @T_S"},
               {"shake@1:2", "unknown kind \"shake\""},
               {"tap@-1:2", "T_S \"-1\""},
               {"tap@x:2", "T_S \"x\""},
               {"magnet@5:3", "magnet needs +DURATION_S"},
               {"magnet@5+0:3", "DURATION_S \"0\""},
               {"magnet@5+2:3,4", "magnet takes one VALUE"},
               {"vibration@1+2:", "VALUE \"\""},
               {"tap@1:0", "peak"},
               {"tap@1+5:2,0", "taps per second"},
               {"vibration@1+5:1,-3", "frequency"},
               {"field-drift@0+10:200", "turn"},
               {"attached-magnet@0+10:1e9", "field"}};
    for (const auto& b : bad) {
      auto r = parseDisturbance(b.spec);
      QVERIFY2(!r.ok(), b.spec);
      const std::string m = r.error().message;
      QVERIFY2(m.find(b.says) != std::string::npos, m.c_str());
      QVERIFY2(m.find(std::string("--disturb \"") + b.spec + "\"") == 0, m.c_str());
      QVERIFY(m.find('\n') == std::string::npos);
    }
    QVERIFY(!parseDisturbances({"tap@1:2", "nope@1"}).ok());
  }

  void tapRingsAndLeavesTheCubeAtRest() {
    // A knock rings the mount: on a fine grid the acceleration peaks at the
    // given g along the body diagonal and integrates to no net velocity (the
    // cube is at rest again); nothing before the knock, nothing 0.1 s after.
    const Disturbances d = of("tap@1:10");
    const double dt = 1e-6;
    double v = 0, peak = 0;
    for (int k = 0; k < 300000; ++k) {  // 0.9 .. 1.2 s
      const double t = 0.9 + k * dt;
      Vector3d f = Vector3d::Zero(), m = Vector3d::Zero();
      d.apply(t, Eigen::Matrix3d::Identity(), f, m);
      QVERIFY(m.isZero());
      if (t < 1 || t > 1.1) QVERIFY(f.isZero());
      if (!f.isZero())
        QVERIFY(std::abs(f.normalized().dot(Vector3d(1, 1, 1).normalized())) > 1 - 1e-9);
      const double a = f.dot(Vector3d(1, 1, 1).normalized());
      v += a * dt;
      peak = std::max(peak, std::abs(a));
    }
    QVERIFY2(std::abs(peak - 10 * kG) < 0.01 * 10 * kG, qPrintable(QString::number(peak)));
    QVERIFY2(std::abs(v) < 1e-3, qPrintable(QString::number(v)));  // of a 0.16 m/s ring
    // A train at 2 taps/s over 10 s: 21 knocks, each as the first.
    const Disturbances train = of("tap@0+10:4");
    int knocks = 0;
    bool was = false;
    for (int k = 0; k < 12000; ++k) {
      Vector3d f = Vector3d::Zero(), m = Vector3d::Zero();
      train.apply(k * 1e-3, Eigen::Matrix3d::Identity(), f, m);
      const bool now = f.norm() > 3 * kG;
      knocks += now && !was;
      was = now;
    }
    QCOMPARE(knocks, 21);
  }

  void vibrationAndMagnets() {
    const Eigen::Matrix3d C =
        Eigen::AngleAxisd(0.7, Vector3d(0.2, 0.3, 0.9).normalized()).toRotationMatrix();
    // Vibration: 2 g at 50 Hz within its interval only.
    const Disturbances v = of("vibration@1+2:2,50");
    Vector3d f = Vector3d::Zero(), m = Vector3d::Zero();
    v.apply(1.005, C, f, m);  // a quarter period in: the crest
    QVERIFY(std::abs(f.norm() - 2 * kG) < 1e-9);
    f.setZero();
    v.apply(3.5, C, f, m);
    QVERIFY(f.isZero());
    // A stationary magnet: magnetic east in NED, turned into body axes, ramped.
    const Disturbances s = of("magnet@10+10:30");
    f.setZero();
    m.setZero();
    s.apply(15, C, f, m);
    QVERIFY((m - C * Vector3d(0, 30, 0)).norm() < 1e-12);
    m.setZero();
    s.apply(11, C, f, m);  // half way up the 2 s ramp
    QVERIFY((m - C * Vector3d(0, 15, 0)).norm() < 1e-12);
    m.setZero();
    s.apply(25, C, f, m);
    QVERIFY(m.isZero());
    // An attached magnet turns with the cube: body x whatever the attitude.
    const Disturbances a = of("attached-magnet@0+5:15");
    m.setZero();
    a.apply(2, C, f, m);
    QVERIFY((m - Vector3d(15, 0, 0)).norm() < 1e-12);
    // A drifting field turns about the vertical, then stays.
    const Disturbances dr = of("field-drift@10+100:5");
    const Vector3d mN(25, 0, 40);
    QVERIFY((dr.driftedField(5, mN) - mN).norm() < 1e-12);
    const Vector3d half = dr.driftedField(60, mN);
    QVERIFY(std::abs(std::atan2(half.y(), half.x()) * 180 / kPi - 2.5) < 1e-9);
    QVERIFY(std::abs(half.z() - 40) < 1e-12);
    const Vector3d end = dr.driftedField(500, mN);
    QVERIFY(std::abs(std::atan2(end.y(), end.x()) * 180 / kPi - 5) < 1e-9);
  }
};

QTEST_GUILESS_MAIN(TestDisturbances)
#include "TestDisturbances.moc"
