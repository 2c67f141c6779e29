// SPDX-License-Identifier: GPL-3.0-or-later
// The slope lines of the IEEE 952 terms: a fit on a known curve reads the
// model's terms, a region without points is refused, and the line helpers
// agree with the fit (the term's value on its line at the read-out tau).
#include <QTest>
#include <cmath>

#include "allan/NoiseParams.h"
#include "ModelCurve.h"
#include "allan/SlopeFit.h"

using namespace rimu;

using test::modelCurve;

class TestSlopeFit : public QObject {
  Q_OBJECT
 private slots:
  void slopeFitReadsTheModelTerms() {
    const allan::DevResult c = modelCurve(2e-4, 0, 0);  // pure white noise
    const allan::SlopeFitResult n = allan::fitSlope(c, allan::regionAround(allan::Term::N, 1.0));
    QVERIFY(n.ok);
    QVERIFY2(std::abs(n.value_si / 2e-4 - 1) < 1e-9, qPrintable(QString::number(n.value_si)));
    QCOMPARE(n.points, 2);  // 0.512 and 1.024 s in [0.5, 2]
    QVERIFY(n.lo_si < n.value_si && n.hi_si > n.value_si);
    const allan::DevResult flat = modelCurve(0, 3e-5, 0);  // flicker floor only
    const allan::SlopeFitResult b = allan::fitSlope(flat, allan::regionAround(allan::Term::B, 100));
    QVERIFY(std::abs(b.value_si / 3e-5 - 1) < 1e-9);
    QVERIFY(!allan::fitSlope(c, {allan::Term::K, 1e6, 2e6}).ok);
  }

  void lineHelpersReadTheTermWhereIeee952Does() {
    for (allan::Term t : {allan::Term::Q, allan::Term::N, allan::Term::K, allan::Term::R}) {
      // sigma_line(readout tau) = the term's value.
      const double v = 3e-4;
      const double at = v * allan::lineCoeffPerValue(t) *
                        std::pow(allan::readoutTau(t), allan::termSlope(t));
      QVERIFY2(std::abs(at / v - 1) < 1e-12, allan::termName(t));
    }
    QCOMPARE(allan::readoutTau(allan::Term::B), 0.0);
    QCOMPARE(allan::lineCoeffPerValue(allan::Term::B), allan::kFlickerFloor);
    QCOMPARE(allan::termSlope(allan::Term::K), 0.5);
  }
};

QTEST_APPLESS_MAIN(TestSlopeFit)
#include "TestSlopeFit.moc"
