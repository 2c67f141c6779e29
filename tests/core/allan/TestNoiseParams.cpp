// SPDX-License-Identifier: GPL-3.0-or-later
// IEEE 952 noise parameters: the unit table, exact recovery from model
// curves, slope read-outs and their bias, "not determined" cases, errors.
// (The simulated 6-hour record is TestNoiseParamsSim.cpp, label slow.)
#include <QTest>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "allan/NoiseParams.h"
#include "FilteredAllan.h"

using namespace rimu::allan;

namespace {

// An exact model curve on log-spaced taus with a plausible edf (white FM of
// a record `record_s` long).
DevResult modelCurve(const std::array<double, kTerms>& c, double tau_lo, double tau_hi,
                     int per_decade, double record_s, double tau0 = 0.01) {
  DevResult r;
  r.type = DevType::OADEV;
  r.tau0_s = tau0;
  r.samples = static_cast<uint64_t>(record_s / tau0);
  for (double lt = std::log10(tau_lo); lt <= std::log10(tau_hi) + 1e-9; lt += 1.0 / per_decade) {
    DevPoint p;
    p.tau_s = std::pow(10.0, lt);
    p.m = std::llround(p.tau_s / tau0);
    p.dev = std::sqrt(modelAllanVariance(c, p.tau_s));
    p.edf = std::max(1.0, 1.5 * record_s / p.tau_s);
    p.n = static_cast<uint64_t>(record_s / tau0) - 2 * static_cast<uint64_t>(p.m);
    p.lo = p.dev * (1 - 1 / std::sqrt(2 * p.edf));
    p.hi = p.dev * (1 + 1 / std::sqrt(2 * p.edf));
    r.points.push_back(p);
  }
  return r;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

class TestNoiseParams : public QObject {
  Q_OBJECT

 private slots:
  void unitTableMatchesTheResearchNotes() {
    // allan-variance.md 5.2: 0.1 deg/sqrt(h) = 2.909e-5 rad/s/sqrt(Hz).
    QVERIFY(rel(fromDisplay(SensorKind::Gyro, Term::N, 0.1), 2.9088821e-5) < 1e-7);
    // 1 mg/sqrt(Hz) = 9.80665e-3 m/s^2/sqrt(Hz) = 0.5884 m/s/sqrt(h).
    QVERIFY(rel(toDisplay(SensorKind::Accel, Term::N, 9.80665e-3), 0.588399) < 1e-6);
    // deg/h = 3600 deg/s; 1 deg/s in rad/s.
    QVERIFY(rel(toDisplay(SensorKind::Gyro, Term::B, M_PI / 180), 3600.0) < 1e-12);
    // K[deg/h/sqrt(h)] = 216000 K[deg/s/sqrt(s)].
    QVERIFY(rel(toDisplay(SensorKind::Gyro, Term::K, M_PI / 180), 216000.0) < 1e-12);
    QVERIFY(rel(toDisplay(SensorKind::Accel, Term::B, 9.80665), 1000.0) < 1e-12);
    QVERIFY(rel(toDisplay(SensorKind::Accel, Term::K, 1.0), 60.0) < 1e-12);
    QCOMPARE(QString(termUnit(SensorKind::Gyro, Term::N).display), QString("deg/sqrt(h)"));
    QCOMPARE(QString(termUnit(SensorKind::Gyro, Term::B).display), QString("deg/h"));
    QCOMPARE(QString(termUnit(SensorKind::Gyro, Term::K).display), QString("deg/h/sqrt(h)"));
    QCOMPARE(QString(termUnit(SensorKind::Accel, Term::N).display), QString("m/s/sqrt(h)"));
    QCOMPARE(QString(termUnit(SensorKind::Accel, Term::B).display), QString("mg"));
    QCOMPARE(QString(termUnit(SensorKind::Accel, Term::K).display), QString("m/s^2/sqrt(h)"));
    QCOMPARE(QString(termUnit(SensorKind::Gyro, Term::N).si), QString("rad/s/sqrt(Hz)"));
    QVERIFY(std::abs(kFlickerFloor - std::sqrt(2 * std::log(2.0) / M_PI)) < 1e-15);
  }

  void modelFormulaMatchesTheStandard() {
    // Each term alone at its read-out tau gives sigma = the coefficient.
    QVERIFY(rel(std::sqrt(modelAllanVariance({2, 0, 0, 0, 0}, std::sqrt(3.0))), 2) < 1e-14);
    QVERIFY(rel(std::sqrt(modelAllanVariance({0, 2, 0, 0, 0}, 1.0)), 2) < 1e-14);
    QVERIFY(rel(std::sqrt(modelAllanVariance({0, 0, 2, 0, 0}, 77.0)), 2 * kFlickerFloor) < 1e-14);
    QVERIFY(rel(std::sqrt(modelAllanVariance({0, 0, 0, 2, 0}, 3.0)), 2) < 1e-14);
    QVERIFY(rel(std::sqrt(modelAllanVariance({0, 0, 0, 0, 2}, std::sqrt(2.0))), 2) < 1e-14);
  }

  void fitRecoversAllFiveTermsFromAnExactCurve() {
    const std::array<double, kTerms> c{1.8e-5, 1e-4, 1e-5, 1.15e-7, 3e-10};
    const DevResult r = modelCurve(c, 0.01, 1e6, 8, 4e6);
    auto p = estimateNoiseParams(r, SensorKind::Gyro);
    QVERIFY2(p.ok(), p.ok() ? "" : p.error().message.c_str());
    for (int j = 0; j < kTerms; ++j) {
      QVERIFY2(p->fit[j].determined, p->fit[j].reason.c_str());
      QVERIFY2(rel(p->fit[j].value, c[j]) < 1e-6, termName(kAllTerms[j]));
      QVERIFY(p->fit[j].lo <= p->fit[j].value && p->fit[j].value <= p->fit[j].hi);
      QVERIFY(p->fit[j].sigma > 0);
    }
    QVERIFY(p->chi2_per_dof < 1e-12);
    QCOMPARE(p->fit_points, 65);
    QVERIFY(p->require(Term::K).ok());
    QVERIFY(rel(p->require(Term::K).value(), c[3]) < 1e-6);
  }

  void readoutOfNIsBiasedByFlickerTheFitIsNot() {
    // Strong flicker, data from tau = 1 s (a 1 Hz log): the -1/2 line touches
    // at 1 s, where sigma^2 = N^2 + 0.441 B^2.
    const double N = 1e-4, B = 1e-4;
    const DevResult r = modelCurve({0, N, B, 0, 0}, 1.0, 1e5, 10, 1e6, 1.0);
    auto p = estimateNoiseParams(r, SensorKind::Gyro);
    QVERIFY(p.ok());
    const SlopeReadout& rn = p->line(Term::N);
    QVERIFY2(rn.determined, rn.reason.c_str());
    QCOMPARE(rn.tau_s, 1.0);
    QCOMPARE(rn.slope, -0.5);
    QVERIFY(rel(rn.value, std::sqrt(N * N + kFlickerFloor * kFlickerFloor * B * B)) < 1e-12);
    QVERIFY(rn.value > 1.19 * N);  // the read-out is 20 % high
    QVERIFY(rel((*p)[Term::N].value, N) < 1e-6);
    QVERIFY(rel((*p)[Term::B].value, B) < 1e-6);
    // The flat line touches at the curve's minimum, at the longest tau here
    // where the curve is flat to 1e-4.
    QVERIFY(p->line(Term::B).determined);
    QCOMPARE(p->line(Term::B).tau_s, r.points.back().tau_s);
    QVERIFY(rel(p->line(Term::B).value, B) < 1e-4);
  }

  void slopeLinesTouchWhereTheCurveHasTheirSlope() {
    // N, B, K: the flat line touches at tau* = sqrt(3) N / K-ish minimum; the
    // +1/2 line touches at the end where the slope approaches +1/2.
    const double N = 1e-4, B = 3e-6, K = 1e-7;
    const DevResult r = modelCurve({0, N, B, K, 0}, 0.01, 1e7, 10, 4e7);
    auto p = estimateNoiseParams(r, SensorKind::Gyro);
    QVERIFY(p.ok());
    // Minimum of a/tau + b + c tau at tau = sqrt(a/c), a = N^2, c = K^2/3.
    const double tauMin = std::sqrt(3.0) * N / K;
    const SlopeReadout& rb = p->line(Term::B);
    QVERIFY2(rb.determined, rb.reason.c_str());
    QVERIFY(std::abs(std::log10(rb.tau_s / tauMin)) <= 0.05 + 1e-9);
    double minDev = 1e300;
    for (const auto& pt : r.points) minDev = std::min(minDev, pt.dev);
    QVERIFY(rel(rb.value, minDev / kFlickerFloor) < 1e-12);
    const SlopeReadout& rk = p->line(Term::K);
    QVERIFY2(rk.determined, rk.reason.c_str());
    QCOMPARE(rk.tau_s, r.points.back().tau_s);
    QVERIFY(rk.value > K && rk.value < 1.1 * K);
    QVERIFY(!p->line(Term::Q).determined);
    QVERIFY(p->line(Term::Q).reason.find("shortest tau") != std::string::npos);
    QVERIFY(!p->line(Term::R).determined);
    QVERIFY(!(*p)[Term::Q].determined);
    QVERIFY(!(*p)[Term::R].determined);
    QVERIFY(rel((*p)[Term::K].value, K) < 1e-6);
  }

  void twoHourLogLeavesKNotDetermined() {
    // The default board 1 gyro x of the simulator: N 0.11 deg/sqrt(h),
    // B 3.1 deg/h, K 0.93 deg/h/sqrt(h); 2 h at 125 Hz, taus up to N/4.
    const SensorKind g = SensorKind::Gyro;
    const std::array<double, kTerms> c{0, fromDisplay(g, Term::N, 0.11),
                                       fromDisplay(g, Term::B, 3.1), fromDisplay(g, Term::K, 0.93),
                                       0};
    const DevResult r = modelCurve(c, 0.008, 1800, 10, 7200, 0.008);
    auto p = estimateNoiseParams(r, g);
    QVERIFY(p.ok());
    QVERIFY((*p)[Term::N].determined);
    QVERIFY((*p)[Term::B].determined);
    QVERIFY(rel(toDisplay(g, Term::N, (*p)[Term::N].value), 0.11) < 1e-6);
    QVERIFY(rel(toDisplay(g, Term::B, (*p)[Term::B].value), 3.1) < 1e-6);
    const FittedParam& k = (*p)[Term::K];
    QVERIFY(!k.determined);
    QCOMPARE(k.value, 0.0);
    QVERIFY2(k.reason.find("+1/2 slope region is not reached") != std::string::npos,
             k.reason.c_str());
    QVERIFY(!p->line(Term::K).determined);
    auto req = p->require(Term::K);
    QVERIFY(!req.ok());
    QVERIFY(req.error().message.rfind("K not determined: its +1/2 slope region", 0) == 0);
    QVERIFY(!(*p)[Term::Q].determined);
    QVERIFY((*p)[Term::Q].reason.find("zero") != std::string::npos);
  }

  void termTheDataDoNotRequireIsNotANumber() {
    // K carries ~40 % of the variance at the longest tau, but every point
    // beyond 100 s has half a degree of freedom (and they scatter): no point
    // is significantly above the fit without K.
    const double N = 1e-4, B = 1e-5, K = 9.5e-8;
    DevResult r = modelCurve({0, N, B, K, 0}, 0.01, 1e4, 5, 1e6);
    for (auto& p : r.points)
      if (p.tau_s > 100) p.edf = 0.5;
    r.points[r.points.size() - 1].dev *= 0.8;
    r.points[r.points.size() - 2].dev *= 1.1;
    auto p = estimateNoiseParams(r, SensorKind::Gyro);
    QVERIFY(p.ok());
    const FittedParam& k = (*p)[Term::K];
    QVERIFY(!k.determined);
    QCOMPARE(k.value, 0.0);
    QVERIFY2(
        k.reason.rfind("the data do not require it: at no tau with its share above 25 %", 0) == 0,
        k.reason.c_str());
    QVERIFY(k.reason.find("(closest at tau = 1e+04 s)") != std::string::npos);
    QVERIFY((*p)[Term::N].determined);
    QVERIFY(rel((*p)[Term::N].value, N) < 1e-3);
  }

  void uncertaintyLargerThanTheValueIsNotANumber() {
    // K carries 43 % of the variance at the last point (edf 20) but trades
    // off against B and a small rate ramp over the long taus. The nested-model
    // test (refit without K) sees that B and R absorb it; the uncertainty
    // check behind it would refuse it too. Either way K is no number.
    const double N = 1e-4, B = 1e-5, K = 1e-7, R = 1e-10;
    DevResult r = modelCurve({0, N, B, K, R}, 0.01, 1e4, 5, 1e6);
    for (auto& p : r.points) p.edf = p.tau_s > 100 ? 20 : 1e4;
    auto p = estimateNoiseParams(r, SensorKind::Gyro);
    QVERIFY(p.ok());
    const FittedParam& k = (*p)[Term::K];
    QVERIFY(!k.determined);
    QVERIFY2(k.reason.rfind("the data do not require it", 0) == 0 ||
                 k.reason.rfind("its fit uncertainty exceeds its value (K^2 = ", 0) == 0,
             k.reason.c_str());
    QVERIFY((*p)[Term::N].determined && (*p)[Term::B].determined);
    QVERIFY(!(*p)[Term::R].determined);
    QVERIFY(rel((*p)[Term::B].value, B) < 1e-6);
  }

  void refusesWhatItCannotFit() {
    DevResult r = modelCurve({0, 1e-4, 1e-5, 0, 0}, 0.01, 100, 2, 1e4);
    r.type = DevType::MDEV;
    auto p = estimateNoiseParams(r, SensorKind::Gyro);
    QVERIFY(!p.ok());
    QVERIFY(p.error().message.rfind("noise parameters need an Allan deviation (oadev or adev)",
                                    0) == 0);
    r.type = DevType::OADEV;
    r.points.resize(2);
    p = estimateNoiseParams(r, SensorKind::Gyro);
    QVERIFY(!p.ok());
    QCOMPARE(QString::fromStdString(p.error().message),
             QString("noise parameters need at least 3 points with a positive deviation, got 2"));
    r = modelCurve({0, 1e-4, 1e-5, 0, 0}, 0.01, 100, 2, 1e4);
    r.points[1].tau_s = std::nan("");
    p = estimateNoiseParams(r, SensorKind::Gyro);
    QVERIFY(!p.ok());
    QVERIFY(p.error().message.find("point 1") != std::string::npos);
  }

  // Issue 18: a 100 Hz, 2.8 h gyro whose digital filter correlates the
  // white noise over a few samples (slope shallower than -1/2 below ~0.1 s,
  // those points with edf 1e5..1e6), a flat floor and a rise at the end: the
  // curve of the issue's table (1180, 516, 135, 55, 36, 33.4, 33.5, 43
  // deg/h at its taus against 1213, 528, 137, 53.9, 33.1, 30.3, 30.3, 43.0).
  // Truth N 2.5 deg/sqrt(h), B 40 deg/h, K 135 deg/h/sqrt(h); two first-order
  // sections with pole 0.08 (time constant 4 ms each at 100 Hz).
  static rimu::test::FilteredCurveSpec kneeSpec() {
    const SensorKind g = SensorKind::Gyro;
    rimu::test::FilteredCurveSpec c;
    c.dt_s = 0.01;
    c.N = fromDisplay(g, Term::N, 2.5);
    c.B = fromDisplay(g, Term::B, 40.0);
    c.K = fromDisplay(g, Term::K, 135.0);
    c.pole = 0.08;
    c.stages = 2;
    return c;
  }
  static void printCurve(const char* what, const DevResult& r, const NoiseParams& p) {
    const SensorKind g = SensorKind::Gyro;
    std::string line;
    for (const DevPoint& pt : r.points) {
      char buf[96];
      std::snprintf(buf, sizeof buf, " %.3g:%.4g", pt.tau_s,
                    toDisplay(g, Term::B, pt.dev));
      line += buf;
    }
    qInfo("%s curve [tau s: OADEV deg/h]:%s", what, line.c_str());
    qInfo("%s: N %s %.4g [%.4g, %.4g] deg/sqrt(h); B %s %.4g [%.4g, %.4g] deg/h; B read-out "
          "%.4g deg/h at %.4g s; filter tau %.3g s T %.3g s; warning '%s'",
          what, p.fit[1].determined ? paramSourceName(p.fit[1].source) : "-",
          toDisplay(g, Term::N, p.fit[1].value), toDisplay(g, Term::N, p.fit[1].lo),
          toDisplay(g, Term::N, p.fit[1].hi),
          p.fit[2].determined ? paramSourceName(p.fit[2].source) : "-",
          toDisplay(g, Term::B, p.fit[2].value), toDisplay(g, Term::B, p.fit[2].lo),
          toDisplay(g, Term::B, p.fit[2].hi), toDisplay(g, Term::B, p.line(Term::B).value),
          p.line(Term::B).tau_s, p.filter_tau_s, p.filter_time_constant_s, p.warning.c_str());
  }

  void filterKneeReproducesTheIssueWithTheOldFit() {
    // The pre-issue-18 fit (all three guards off): B far above the floor's
    // read-out with a tight interval, and nothing says so.
    const DevResult r = rimu::test::filteredKneeCurve(kneeSpec());
    // The shape of the issue's curve: slope over the first octaves shallower
    // than -1/2, points there with edf above 1e5.
    QVERIFY(std::log(r.points[3].dev / r.points[0].dev) / std::log(8.0) > -0.45);
    QVERIFY(r.points[0].edf > 1e5);
    NoiseFitParams old;
    old.detect_filter = false;
    old.max_edf = 0;
    old.points_per_decade = 0;
    old.check_fit = false;
    auto p = estimateNoiseParams(r, SensorKind::Gyro, old);
    QVERIFY(p.ok());
    printCurve("before (old fit)", r, *p);
    QVERIFY((*p)[Term::B].determined);
    const double ratio = (*p)[Term::B].value / p->line(Term::B).value;
    qInfo("before: B fit / floor read-out = %.2f", ratio);
    QVERIFY2(ratio > 1.8, "the old fit no longer reproduces the issue's failure");
    QVERIFY((*p)[Term::B].lo > 1.3 * p->line(Term::B).value);  // a tight, wrong interval
    QVERIFY(p->warning.empty());
  }

  void filterKneeIsExcludedAndTheFitMatchesTheFloor() {
    const auto spec = kneeSpec();
    const DevResult r = rimu::test::filteredKneeCurve(spec);
    auto p = estimateNoiseParams(r, SensorKind::Gyro);
    QVERIFY(p.ok());
    printCurve("after", r, *p);
    // The filter's region is found and reported.
    QVERIFY(p->filter_tau_s > 0.01 && p->filter_tau_s <= 0.2);
    QVERIFY2(p->filter_note.find("shallower than -1/2") != std::string::npos,
             p->filter_note.c_str());
    QVERIFY(p->fit_tau_min_s >= p->filter_tau_s);
    QVERIFY(!(*p)[Term::Q].determined);
    QVERIFY((*p)[Term::Q].reason.find("output filter") != std::string::npos);
    // N and B from the fit, within 3 % and 10 % of the truth, and the B fit
    // agrees with the floor's read-out within their intervals.
    const FittedParam& n = (*p)[Term::N];
    const FittedParam& b = (*p)[Term::B];
    QVERIFY2(n.determined && b.determined, (n.reason + " / " + b.reason).c_str());
    QCOMPARE(b.source, ParamSource::Fit);
    QVERIFY2(rel(n.value, spec.N) < 0.03, std::to_string(n.value / spec.N).c_str());
    QVERIFY2(rel(b.value, spec.B) < 0.10, std::to_string(b.value / spec.B).c_str());
    const SlopeReadout& rb = p->line(Term::B);
    QVERIFY(rb.determined);
    QVERIFY(b.value <= rb.value * 1.05);  // the model cannot pass above the data's floor
    // Inside the data's 68 % band at every fitted point; no warning.
    QVERIFY2(p->consistent(), p->warning.c_str());
    QVERIFY(p->warning.empty());
  }

  void misfitIsTheFirstThingTheResultSays() {
    // Filter detection off but the goodness-of-fit check on: the fit bends
    // B up; the check sees the model leave the band, says so, and takes B
    // from the read-out with the read-out point's interval.
    const DevResult r = rimu::test::filteredKneeCurve(kneeSpec());
    NoiseFitParams o;
    o.detect_filter = false;
    o.max_edf = 0;
    o.points_per_decade = 0;
    auto p = estimateNoiseParams(r, SensorKind::Gyro, o);
    QVERIFY(p.ok());
    printCurve("check only", r, *p);
    QVERIFY(!p->consistent());
    QVERIFY2(p->warning.rfind("model does not fit: it leaves the data's 68.3 % band at tau = ",
                              0) == 0,
             p->warning.c_str());
    const FittedParam& b = (*p)[Term::B];
    QVERIFY(b.inconsistent);
    QVERIFY(b.determined);
    QCOMPARE(b.source, ParamSource::Readout);
    QCOMPARE(b.value, p->line(Term::B).value);
    QVERIFY(b.lo < b.value && b.value < b.hi);
    QVERIFY(b.note.find("from the flat read-out") != std::string::npos);
    QVERIFY(p->warning.find("B") != std::string::npos);
  }

  void edfMissingFallsBackToWhiteFm() {
    DevResult r = modelCurve({0, 1e-4, 1e-5, 0, 0}, 0.01, 1000, 5, 1e5);
    for (auto& p : r.points) p.edf = 0;
    auto p = estimateNoiseParams(r, SensorKind::Accel);
    QVERIFY(p.ok());
    QVERIFY(rel((*p)[Term::N].value, 1e-4) < 1e-6);
    QVERIFY(rel((*p)[Term::B].value, 1e-5) < 1e-6);
    QVERIFY((*p)[Term::N].sigma > 0);
  }
};

QTEST_APPLESS_MAIN(TestNoiseParams)
#include "TestNoiseParams.moc"
