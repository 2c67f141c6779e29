// SPDX-License-Identifier: GPL-3.0-or-later
// Comparison statistics and alignment (core/attitude/AttitudeCompare.h) and
// the numeric CSV table they read (ColumnTable.h).
#include <QtTest>
#include <cmath>

#include "attitude/AttitudeCompare.h"

using namespace rimu::attitude;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;
const double kNan = std::nan("");
Eigen::Quaterniond rot(double deg, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, axis.normalized()));
}
}  // namespace

class TestAttitudeCompare : public QObject {
  Q_OBJECT
 private slots:
  void statistics() {
    const auto s = diffStats({1, -1, 3, kNan, 1});
    QCOMPARE(s.n, size_t(4));
    QCOMPARE(s.mean, 1.0);
    QCOMPARE(s.rmse, std::sqrt(12.0 / 4));
    QCOMPARE(s.std, std::sqrt(8.0 / 4));
    QCOMPARE(s.max_abs, 3.0);
    QVERIFY(std::isnan(diffStats({kNan}).rmse));
  }

  void headingWrapsAndUnwraps() {
    QCOMPARE(wrap180(190.0), -170.0);
    QCOMPARE(wrap180(-190.0), 170.0);
    QCOMPARE(wrap180(180.0), 180.0);
    QCOMPARE(wrap180(359.5 - 0.5), -1.0);
    const auto u = unwrapDeg({350, 355, 2, 8, kNan, 15});
    QCOMPARE(u[2], 362.0);
    QCOMPARE(u[5], 375.0);
    QCOMPARE(circularMeanDeg({359, 1, 3}), 1.0);
  }

  void trendAndWindows() {
    std::vector<double> t, v;
    for (int i = 0; i <= 300; ++i) {
      t.push_back(i);
      v.push_back(235 + 0.0008 * i + (i % 2 ? 0.01 : -0.01));  // 0.8 mdeg/s, like Fig. 15a
    }
    QVERIFY(std::abs(linearTrend(t, v) * 1000 - 0.8) < 0.01);
    const std::vector<double> d(t.size(), 0.25);
    const auto w = windowStats(t, v, v, d, 60);
    QCOMPARE(w.size(), size_t(5));
    QCOMPARE(w[0].d.mean, 0.25);
    QVERIFY(std::abs(w[1].a.mean - (235 + 0.0008 * 89.5)) < 1e-3);
  }

  void broadDecomposition() {
    // A pure heading error of 10 deg and a pure tilt error of 4 deg.
    const Eigen::Quaterniond ref = rot(30, {1, 2, 3});
    auto e = errorAngles(rot(10, {0, 0, 1}) * ref, ref);
    QVERIFY(std::abs(e.total_deg - 10) < 1e-9 && std::abs(e.heading_deg - 10) < 1e-9);
    QVERIFY(e.inclination_deg < 1e-6);
    QVERIFY(std::abs(e.heading_signed_deg - 10) < 1e-9);
    e = errorAngles(rot(4, {1, 1, 0}) * ref, ref);
    QVERIFY(std::abs(e.inclination_deg - 4) < 1e-9 && e.heading_deg < 1e-9);
    // Both: heading and inclination of q_h (x) q_i.
    e = errorAngles(rot(-6, {0, 0, 1}) * rot(3, {0, 1, 0}) * ref, ref);
    QVERIFY(std::abs(e.heading_deg - 6) < 1e-9 && std::abs(e.inclination_deg - 3) < 1e-9);
    QVERIFY(std::abs(e.heading_signed_deg + 6) < 1e-9);
  }

  void timeOffsetByCrossCorrelation() {
    std::vector<double> ta, a, tb, b;
    for (int i = 0; i < 4000; ++i) {
      const double t = i * 0.01;
      ta.push_back(t);
      a.push_back(std::sin(0.7 * t) + std::sin(2.3 * t) * std::cos(0.31 * t));
    }
    // B's clock runs 0.237 s ahead: b(t) = a(t - 0.237).
    for (int i = 0; i < 3000; ++i) {
      const double t = 5 + i * 0.008;
      tb.push_back(t);
      const double x = t - 0.237;
      b.push_back(std::sin(0.7 * x) + std::sin(2.3 * x) * std::cos(0.31 * x));
    }
    auto off = estimateTimeOffset(ta, a, tb, b, 1.0);
    QVERIFY2(off.ok(), off.ok() ? "" : off.error().message.c_str());
    QVERIFY2(std::abs(*off + 0.237) < 0.002, qPrintable(QString::number(*off)));
    QVERIFY(!estimateTimeOffset(ta, a, {100, 101, 102, 103}, {1, 2, 3, 4}, 1).ok());
  }

  void interpolation() {
    const auto v = interpolate({0, 1, 2}, {0, 10, 30}, {-1, 0.5, 1.5, 2, 3});
    QVERIFY(std::isnan(v[0]) && std::isnan(v[4]));
    QCOMPARE(v[1], 5.0);
    QCOMPARE(v[2], 20.0);
    const auto q = interpolateQuat({0, 1}, {rot(0, {0, 0, 1}), rot(20, {0, 0, 1})}, {0.5});
    QVERIFY(std::abs(errorAngles(q[0], rot(10, {0, 0, 1})).total_deg) < 1e-6);
  }

  void columnTable() {
    auto t = parseColumnTable("t_s,qw,heading [deg]\n0,1,10\n0.5,nan,\n", "a.csv");
    QVERIFY2(t.ok(), t.ok() ? "" : t.error().message.c_str());
    QCOMPARE(t->rows(), size_t(2));
    QCOMPARE(t->find("HEADING"), 2);
    QVERIFY(std::isnan((*t->column("heading"))[1]));
    auto bad = parseColumnTable("t_s,x\n0,1\n1,2,3\n", "b.csv");
    QVERIFY(!bad.ok());
    QCOMPARE(bad.error().message, std::string("b.csv:3: 3 fields, expected 2 (as in the header)"));
    bad = parseColumnTable("t_s,x\n0,abc\n", "c.csv");
    QVERIFY(!bad.ok());
    QVERIFY(bad.error().message.find("c.csv:2: column \"x\": expected a number") == 0);
    QVERIFY(!parseColumnTable("", "d.csv").ok());
    QVERIFY(!parseColumnTable("1,2\n3,4\n", "e.csv").ok());
    QVERIFY(!parseColumnTable("t_s,x\n", "f.csv").ok());
    auto semi = parseColumnTable("t_s;x\n0;1,5\n", "g.csv");
    QVERIFY(semi.ok());
    QCOMPARE((*semi->column("x"))[0], 1.5);
  }

  void rateMagnitudeOfQuaternions() {
    std::vector<double> t;
    std::vector<Eigen::Quaterniond> q;
    for (int i = 0; i < 100; ++i) {
      t.push_back(i * 0.01);
      q.push_back(rot(45.0 * i * 0.01, {1, 0, 0}));
    }
    const auto r = rateMagnitude(t, q);
    QVERIFY(std::isnan(r[0]));
    QVERIFY(std::abs(r[50] - 45) < 1e-6);
  }
};

QTEST_GUILESS_MAIN(TestAttitudeCompare)
#include "TestAttitudeCompare.moc"
