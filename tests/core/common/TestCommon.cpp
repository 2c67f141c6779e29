// SPDX-License-Identifier: GPL-3.0-or-later
// core/common: the chi-squared distribution (Chi2), robust statistics
// (Statistics), ISO-8601 time (Time) and whole-file reads (Files), each
// tested once here for every library that uses them.
#include <QFile>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>
#include <string>
#include <vector>

#include "common/Chi2.h"
#include "common/Files.h"
#include "common/Statistics.h"
#include "common/Text.h"
#include "common/Time.h"

using namespace rimu;

namespace {
double rel(double a, double b) { return std::abs(a / b - 1.0); }
}  // namespace

class TestCommon : public QObject {
  Q_OBJECT
 private slots:
  // ----------------------------------------------------------- chi^2 -----
  void chi2QuantileKnownValues_data() {
    QTest::addColumn<double>("p");
    QTest::addColumn<double>("dof");
    QTest::addColumn<double>("q");
    QTest::addColumn<double>("tol");
    // Standard tables (e.g. NIST/SEMATECH e-Handbook 1.3.6.7.4), 5 digits.
    QTest::newRow("dof 5, 0.99") << 0.99 << 5.0 << 15.086 << 5e-4;
    QTest::newRow("dof 1, 0.999") << 0.999 << 1.0 << 10.828 << 5e-4;
    QTest::newRow("dof 15, 0.999") << 0.999 << 15.0 << 37.697 << 5e-4;
    QTest::newRow("dof 10, 0.05") << 0.05 << 10.0 << 3.940 << 5e-4;
    QTest::newRow("dof 10, 0.975") << 0.975 << 10.0 << 20.483 << 5e-4;
    QTest::newRow("dof 100, 0.10") << 0.10 << 100.0 << 82.358 << 5e-4;
    // Closed forms: dof 2 is exponential, q = -2 ln(1 - p); dof 1 is a
    // squared normal, q(0.95) = 1.959963985^2.
    QTest::newRow("dof 2, 0.1587") << 0.1587 << 2.0 << -2.0 * std::log(1 - 0.1587) << 1e-12;
    QTest::newRow("dof 2, 0.9999") << 0.9999 << 2.0 << -2.0 * std::log(1e-4) << 1e-12;
    QTest::newRow("dof 1, 0.95") << 0.95 << 1.0 << 1.959963985 * 1.959963985 << 1e-9;
  }
  void chi2QuantileKnownValues() {
    QFETCH(double, p);
    QFETCH(double, dof);
    QFETCH(double, q);
    QFETCH(double, tol);
    const double got = chi2Quantile(p, dof);
    QVERIFY2(rel(got, q) < tol,
             qPrintable(QString("q = %1, expected %2").arg(got, 0, 'g', 12).arg(q)));
    QVERIFY(std::abs(chi2Cdf(got, dof) - p) < 1e-12);
  }

  void chi2NonIntegerDof() {
    // dof 0.5: P(a, x) by an independent quadrature, P(a, x) =
    // 1/Gamma(a+1) int_0^{x^a} exp(-u^(1/a)) du (t = u^(1/a) removes the
    // t^(a-1) singularity), Simpson with 20000 panels.
    for (double p : {0.1585, 0.5, 0.8415, 0.99}) {
      const double dof = 0.5, a = 0.25;
      const double q = chi2Quantile(p, dof);
      QVERIFY(q > 0);
      const double upper = std::pow(0.5 * q, a);
      const int n = 20000;
      const double h = upper / n;
      double s = 0;
      for (int i = 0; i <= n; ++i) {
        const double u = i * h;
        const double f = std::exp(-std::pow(u, 1 / a));
        s += f * ((i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2));
      }
      const double P = s * h / 3 / std::tgamma(a + 1);
      QVERIFY2(std::abs(P - p) < 1e-9,
               qPrintable(QString("p %1: quadrature %2").arg(p).arg(P, 0, 'g', 12)));
    }
    // dof 1e5 and 1e7: Wilson-Hilferty is accurate to O(1/dof) in the normal
    // deviate; exact round trip through the incomplete gamma.
    for (double dof : {1e5, 1e7}) {
      for (double p : {0.1585, 0.8415, 0.999}) {
        const double q = chi2Quantile(p, dof);
        const double h = 2.0 / (9.0 * dof);
        const double z = p < 0.5 ? -1.00022 : (p < 0.9 ? 1.00022 : 3.090232);
        const double wh = dof * std::pow(1 - h + z * std::sqrt(h), 3);
        QVERIFY2(rel(q, wh) < 2e-6, qPrintable(QString("dof %1 p %2: %3 vs WH %4")
                                                   .arg(dof)
                                                   .arg(p)
                                                   .arg(q, 0, 'g', 12)
                                                   .arg(wh, 0, 'g', 12)));
        // The prefactor x^a e^-x / Gamma(a) carries ~a eps of rounding.
        QVERIFY(std::abs(chi2Cdf(q, dof) - p) < 1e-14 * dof);
      }
    }
    // Monotone in p and in dof.
    QVERIFY(chi2Quantile(0.2, 7.3) < chi2Quantile(0.21, 7.3));
    QVERIFY(chi2Quantile(0.2, 7.3) < chi2Quantile(0.2, 7.4));
  }

  void chi2BadInput() {
    QVERIFY(std::isnan(chi2Quantile(0, 5)));
    QVERIFY(std::isnan(chi2Quantile(1, 5)));
    QVERIFY(std::isnan(chi2Quantile(0.5, 0)));
    QVERIFY(std::isnan(chi2Quantile(0.5, -1)));
    QVERIFY(std::isnan(chi2Quantile(std::numeric_limits<double>::quiet_NaN(), 3)));
    QVERIFY(std::isnan(regularizedGammaP(-1, 1)));
    QCOMPARE(regularizedGammaP(2, 0), 0.0);
    QVERIFY(std::isnan(chi2UpperQuantile(1, 3)));
    QVERIFY(std::isnan(chi2Survival(1, 0)));
    QCOMPARE(regularizedGammaQ(2, 0), 1.0);
  }

  void gammaPAndQAreComplements() {
    for (double a : {0.25, 1.0, 2.5, 15.5, 400.0})
      for (double x : {0.01, 0.5, 1.0, 3.0, 20.0, 500.0}) {
        const double p = regularizedGammaP(a, x), q = regularizedGammaQ(a, x);
        QVERIFY2(std::abs(p + q - 1) < 1e-13, qPrintable(QString("a %1 x %2").arg(a).arg(x)));
      }
    // dof 2: the survival function is exp(-q/2) exactly, also deep in the tail
    // where 1 - P would have rounded to 0.
    QVERIFY(rel(chi2Survival(80, 2), std::exp(-40.0)) < 1e-12);
  }

  void chi2UpperQuantileTable() {
    // hardware.md 4.2 (exact quantiles, two decimals).
    const struct {
      double dof, p, x;
    } ref[] = {{5, 1e-2, 15.09},  {5, 1e-3, 20.52}, {5, 1e-6, 35.89}, {15, 1e-3, 37.70},
               {15, 1e-6, 56.49}, {1, 1e-2, 6.63},  {1, 1e-5, 19.51}, {3, 1e-4, 21.11}};
    for (const auto& r : ref) {
      const double x = chi2UpperQuantile(r.p, r.dof);
      QVERIFY2(std::abs(x - r.x) < 0.006,
               qPrintable(QString("dof %1 p %2: %3").arg(r.dof).arg(r.p).arg(x)));
      QVERIFY(std::abs(chi2Survival(x, r.dof) / r.p - 1) < 1e-6);
    }
    QCOMPARE(chi2Survival(0, 4), 1.0);
    QVERIFY(std::isnan(chi2UpperQuantile(0, 3)));
  }

  // ------------------------------------------------------- statistics -----
  void medianAndRobustSigmaByHand() {
    // 1 2 3 4 100: median 3, |x - 3| = 2 1 0 1 97, MAD 1.
    auto [m, s] = medianAndRobustSigma({100, 2, 1, 4, 3});
    QCOMPARE(m, 3.0);
    QCOMPARE(s, kMadToSigma * 1.0);
    // Even count: the middle pair averaged (2.5; |x - 2.5| = 1.5 .5 .5 1.5).
    std::tie(m, s) = medianAndRobustSigma({4, 1, 3, 2});
    QCOMPARE(m, 2.5);
    QCOMPARE(s, kMadToSigma * 1.0);
    std::tie(m, s) = medianAndRobustSigma({});
    QVERIFY(m == 0 && s == 0);
  }

  void medianPositiveStepIgnoresGapsAndRepeats() {
    // Steps 0.008 x 5, a repeat (0), a gap (0.5), one going back: 0.008.
    const std::vector<double> t = {0, 0.008, 0.016, 0.016, 0.024, 0.032, 0.532, 0.5, 0.54};
    QCOMPARE(medianPositiveStep(t), 0.008);
    QVERIFY(std::isnan(medianPositiveStep({1, 1, 1})));
    QVERIFY(std::isnan(medianPositiveStep({})));
  }

  void listWithOrJoinsChoices() {
    QCOMPARE(listWithOr({}), std::string());
    QCOMPARE(listWithOr({"a"}), std::string("a"));
    QCOMPARE(listWithOr({"a", "b"}), std::string("a or b"));
    QCOMPARE(listWithOr({"json", "c-header", "blob", "kalibr"}),
             std::string("json, c-header, blob or kalibr"));
  }

  // ------------------------------------------------------------- time -----
  void isoTimeFormatsAndRefuses() {
    QCOMPARE(isoTime(0), std::string("1970-01-01T00:00:00.000Z"));
    QCOMPARE(isoTime(0.5), std::string("1970-01-01T00:00:00.500Z"));
    QCOMPARE(isoTime(1797292800.1234, false), std::string("2026-12-15T00:00:00Z"));
    QCOMPARE(isoTime(1797292800.9999), std::string("2026-12-15T00:00:00.999Z"));
    QCOMPARE(isoTime(1e300), std::string());
    QCOMPARE(isoTime(std::nan("")), std::string());
    const std::string now = nowIso8601();
    QVERIFY(now.size() == 20 && now.back() == 'Z' && now[10] == 'T');
  }

  // ------------------------------------------------------------ files -----
  void readWholeFileAndAtomicWrite() {
    QTemporaryDir dir;
    const std::string p = dir.filePath("a.json").toStdString();
    QVERIFY(writeFileAtomically(p, std::string("{\"x\": 1}\n\0end", 14)).ok());
    auto text = readWholeFile(p);
    QVERIFY(text.ok());
    QCOMPARE(text->size(), size_t(14));  // binary-safe
    QVERIFY(writeFileAtomically(p, "second").ok());
    QCOMPARE(*readWholeFile(p), std::string("second"));
    QVERIFY(!QFile::exists(dir.filePath("a.json.tmp")));
    auto bad = writeFileAtomically(dir.filePath("no/such/dir/m.json").toStdString(), "x");
    QVERIFY(!bad.ok());
    QVERIFY(bad.error().message.rfind("cannot create ", 0) == 0);
    auto missing = readWholeFile(p + ".nope");
    QVERIFY(!missing.ok());
    QVERIFY(missing.error().message.rfind("cannot open " + p + ".nope: ", 0) == 0);
    QVERIFY(writeFileAtomically(p, std::string(3u << 20, 'x')).ok());
    auto big = readWholeFile(p, 1u << 20);
    QVERIFY(!big.ok());
    QCOMPARE(big.error().message, p + ": larger than 1 MiB");
  }
};

QTEST_APPLESS_MAIN(TestCommon)
#include "TestCommon.moc"
