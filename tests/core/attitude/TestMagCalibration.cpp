// SPDX-License-Identifier: GPL-3.0-or-later
// Magnetometer ellipsoid fit (Li & Griffiths 2004) on synthetic data with a
// known hard iron and soft iron.
#include <Eigen/LU>
#include <QtTest>
#include <Eigen/LU>  // determinant()
#include <cmath>
#include <random>

#include "attitude/MagCalibration.h"

using namespace rimu::attitude;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

const Vector3d kHard(12.5, -30.0, 7.25);
Matrix3d softTrue() {
  Matrix3d A;
  A << 1.10, 0.05, -0.02, 0.05, 0.92, 0.03, -0.02, 0.03, 1.01;
  return A;
}

// Raw samples m_raw = A m + h + noise for field directions covering the sphere
// (all) or a band around the equator (one rotation axis only).
std::vector<Vector3d> samples(bool all, double noise_uT, size_t n = 3000) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vector3d> out;
  for (size_t i = 0; i < n; ++i) {
    Vector3d d(g(rng), g(rng), g(rng));
    if (!all) d.z() = 0.05 * u(rng);
    d.normalize();
    const Vector3d m = 45.0 * d;
    out.push_back(softTrue() * m + kHard + Vector3d(g(rng), g(rng), g(rng)) * noise_uT);
  }
  return out;
}

}  // namespace

class TestMagCalibration : public QObject {
  Q_OBJECT
 private slots:
  void recoversHardAndSoftIron() {
    auto cal = fitMagCalibration(samples(true, 0.2));
    QVERIFY2(cal.ok(), cal.ok() ? "" : cal.error().message.c_str());
    QVERIFY2((cal->hard_iron_uT - kHard).norm() < 0.1,
             qPrintable(QString::number((cal->hard_iron_uT - kHard).norm())));
    // The corrected field is a sphere: W A is a rotation times the scale
    // F / 45 (W is symmetric, so here W A ~ (F / 45) I up to the fit error).
    const Matrix3d WA = cal->soft_iron * softTrue();
    const Matrix3d S = WA.transpose() * WA / std::pow(cal->field_uT / 45.0, 2);
    QVERIFY2((S - Matrix3d::Identity()).cwiseAbs().maxCoeff() < 0.01,
             qPrintable(QString::number((S - Matrix3d::Identity()).cwiseAbs().maxCoeff())));
    // Geometric mean radius of the raw ellipsoid: 45 det(A)^(1/3).
    QVERIFY(std::abs(cal->field_uT - 45 * std::cbrt(softTrue().determinant())) < 0.1);
    QVERIFY(cal->fit_error_pct < 1.0);
    QVERIFY(cal->coverage_pct > 95);
    QVERIFY(cal->max_gap_deg < 20);
    QVERIFY(cal->pass);
    QCOMPARE(cal->verdict, std::string("pass"));
    const Vector3d m = cal->apply(samples(true, 0, 1)[0]);
    QVERIFY(std::abs(m.norm() - cal->field_uT) < 0.05);
  }

  // Issue 16: a test that asserts. Directions from one cap of the sphere
  // (a quarter of it, z > 0.5) determine an ellipsoid, but the coverage is
  // poor: the fit must be returned and fail on coverage, with a hint.
  void poorCoverageFails() {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> g(0, 1);
    std::vector<Vector3d> cap;
    while (cap.size() < 3000) {
      Vector3d d(g(rng), g(rng), g(rng));
      d.normalize();
      if (d.z() < 0.5) continue;
      cap.push_back(softTrue() * (45.0 * d) + kHard + Vector3d(g(rng), g(rng), g(rng)) * 0.2);
    }
    auto cal = fitMagCalibration(cap);
    QVERIFY2(cal.ok(), cal.ok() ? "" : cal.error().message.c_str());
    QVERIFY(!cal->pass);
    QVERIFY2(cal->verdict.find("coverage") != std::string::npos, cal->verdict.c_str());
    QVERIFY2(cal->coverage_pct < 50, qPrintable(QString::number(cal->coverage_pct)));
    QVERIFY2(cal->max_gap_deg > 45, qPrintable(QString::number(cal->max_gap_deg)));
  }

  // A rotation about one axis only (an equatorial band, |z| < 0.05): the
  // ellipsoid is fitted (the band's noise spans the third axis) but the
  // result must fail on coverage, not pass.
  void oneAxisRotationFailsOnCoverage() {
    auto cal = fitMagCalibration(samples(false, 0.2));
    QVERIFY2(cal.ok(), cal.ok() ? "" : cal.error().message.c_str());
    QVERIFY(!cal->pass);
    QVERIFY2(cal->verdict.find("coverage") != std::string::npos, cal->verdict.c_str());
    QVERIFY2(cal->coverage_pct < 50, qPrintable(QString::number(cal->coverage_pct)));
  }

  // Issue #17 item 6: a cube that never moved reported 99-100 % coverage and a 7.4 deg gap
  // (the fit makes a tiny sphere out of the noise blob). Its directions are not resolved:
  // coverage 0 %, gap 180 deg, and the verdict says why.
  void staticSensorCoversNothing() {
    std::mt19937_64 rng(9);
    std::normal_distribution<double> g(0, 1);
    std::vector<Vector3d> still;
    const Vector3d field = softTrue() * Vector3d(20, -35, 22) + kHard;
    for (int i = 0; i < 3000; ++i)
      still.push_back(field + Vector3d(g(rng), g(rng), g(rng)) * 0.3);
    auto cal = fitMagCalibration(still);
    QVERIFY2(cal.ok(), cal.ok() ? "" : cal.error().message.c_str());
    QVERIFY(!cal->directions_resolved);
    QVERIFY2(cal->direction_noise_deg > 5, qPrintable(QString::number(cal->direction_noise_deg)));
    QCOMPARE(cal->coverage_pct, 0.0);
    QCOMPARE(cal->max_gap_deg, 180.0);
    QVERIFY(!cal->pass);
    QVERIFY2(cal->verdict.find("directions not resolved") != std::string::npos,
             cal->verdict.c_str());
    QVERIFY2(cal->verdict.find("coverage 0.0 %") != std::string::npos, cal->verdict.c_str());
    // A real rotation is resolved to a fraction of a degree.
    auto good = fitMagCalibration(samples(true, 0.2));
    QVERIFY(good.ok() && good->directions_resolved && good->direction_noise_deg < 1);
  }

  void noisyFitIsFlagged() {
    MagCalThresholds th;
    th.max_fit_error_pct = 0.5;
    auto cal = fitMagCalibration(samples(true, 1.5), th);
    QVERIFY(cal.ok());
    QVERIFY(!cal->pass);
    QVERIFY2(cal->verdict.find("fit error") != std::string::npos, cal->verdict.c_str());
  }

  void refusesTooFewOrDegenerateSamples() {
    auto few = fitMagCalibration(std::vector<Vector3d>(20, Vector3d(1, 2, 3)));
    QVERIFY(!few.ok());
    QVERIFY(few.error().message.find("at least") != std::string::npos);
    std::vector<Vector3d> flat;
    for (int i = 0; i < 500; ++i) flat.push_back(Vector3d(std::cos(i * 0.1), std::sin(i * 0.1), 0));
    QVERIFY(!fitMagCalibration(flat).ok());
  }

  void jsonRoundTrip() {
    auto cal = fitMagCalibration(samples(true, 0.2));
    QVERIFY(cal.ok());
    auto back = MagCalibration::fromJson(cal->toJson());
    QVERIFY2(back.ok(), back.ok() ? "" : back.error().message.c_str());
    QVERIFY((back->hard_iron_uT - cal->hard_iron_uT).norm() < 1e-9);
    QVERIFY((back->soft_iron - cal->soft_iron).cwiseAbs().maxCoeff() < 1e-9);
    QCOMPARE(back->pass, cal->pass);
  }

  void badJsonSaysWhat() {
    QVERIFY(!MagCalibration::fromJson("not json").ok());
    auto e = MagCalibration::fromJson(
        R"json({"hard_iron_uT":[1,2],"soft_iron":[[1,0,0],[0,1,0],[0,0,1]]})json");
    QVERIFY(!e.ok());
    QVERIFY(e.error().message.find("hard_iron_uT") != std::string::npos);
    e = MagCalibration::fromJson(
        R"json({"hard_iron_uT":[1,2,3],"soft_iron":[[1,0,0],[0,1,0],[0,0,"x"]]})json");
    QVERIFY(!e.ok());
    QVERIFY(e.error().message.find("soft_iron") != std::string::npos);
    e = MagCalibration::fromJson(
        R"json({"hard_iron_uT":[1,2,3],"soft_iron":[[0,0,0],[0,1,0],[0,0,1]]})json");
    QVERIFY(!e.ok());
    QVERIFY(e.error().message.find("singular") != std::string::npos);
  }
};

QTEST_GUILESS_MAIN(TestMagCalibration)
#include "TestMagCalibration.moc"
