// SPDX-License-Identifier: GPL-3.0-or-later
// IEEE 952 noise parameters on simulated data: the simulator's true
// parameters recovered from a 6-hour static record of every default board,
// gyro and accelerometer, every axis, with the LSM6DSM's digital filter chain
// on as the simulator has it by default (issue 18): N within 3 %, B within
// 30 %, K/Q/R not determined, and the fitted model inside the data's band
// (no misfit range; every point within its 95 % interval, Bonferroni-
// corrected for the number of points; at least half within the 68 % one). Also a board
// with the accelerometer's strong composite LPF2 (ODR/50 = 2.08 Hz), whose
// filter bends the curve up to ~1 s. Label "unit;slow".
#include <QTest>
#include <cmath>
#include <vector>

#include "allan/Confidence.h"
#include "common/Chi2.h"
#include "allan/Deviation.h"
#include "allan/NoiseParams.h"
#include "sim/Noise.h"
#include "sim/SimConfig.h"

using namespace rimu::allan;

namespace {
double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

struct Worst {
  double N = 0, B = 0;
};

// One simulated channel through the board's filter chain (the simulator's
// own NoiseChannel and OutputFilter with the simulator's stream ids; driven
// directly because the full simulator with encoding and decoding takes
// minutes under ASan; it has no warm-up, the e2e test covers that path).
void checkChannel(const rimu::sim::SensorConfig& s, const rimu::sim::BoardConfig& b,
                  uint32_t board, int sensor, int axis, double hours, Worst& worst,
                  bool expectFilterRegion) {
  const double rate = 125;
  const size_t n = static_cast<size_t>(hours * 3600 * rate);
  const SensorKind kind = sensor == 0 ? SensorKind::Gyro : SensorKind::Accel;
  const double Nt = sensor == 0 ? b.gyr.arw[axis] : b.acc.vrw[axis];
  const double Bt = sensor == 0 ? b.gyr.bi[axis] : b.acc.bi[axis];
  const double Kt = sensor == 0 ? b.gyr.rrw[axis] : b.acc.rrw[axis];
  rimu::sim::ChannelNoise cn{fromDisplay(kind, Term::N, Nt), fromDisplay(kind, Term::B, Bt),
                             fromDisplay(kind, Term::K, Kt)};
  rimu::sim::NoiseChannel ch(cn, rate, 1, board, static_cast<uint32_t>(sensor),
                             static_cast<uint32_t>(axis));
  const rimu::sim::FilterChain fc = rimu::sim::lsm6dsmFilterChain(s);
  rimu::sim::OutputFilter f1(sensor == 0 ? fc.gyr_hz : fc.acc_lpf1_hz, rate);
  rimu::sim::OutputFilter f2(sensor == 0 ? 0.0 : fc.acc_lpf2_hz, rate);
  QVERIFY(f1.active());
  std::vector<double> y(n);
  for (auto& v : y) v = f2.step(f1.step(ch.next().total()));
  DeviationOptions o;
  o.type = DevType::OADEV;
  auto dev = deviation(y, InputKind::Rate, 1.0 / rate, o);
  QVERIFY2(dev.ok(), dev.ok() ? "" : dev.error().message.c_str());
  auto p = estimateNoiseParams(*dev, kind);
  QVERIFY(p.ok());
  const char* name = sensor == 0 ? "gyr" : "acc";
  QVERIFY2((*p)[Term::N].determined, (*p)[Term::N].reason.c_str());
  QVERIFY2((*p)[Term::B].determined, (*p)[Term::B].reason.c_str());
  const double Nf = toDisplay(kind, Term::N, (*p)[Term::N].value);
  const double Bf = toDisplay(kind, Term::B, (*p)[Term::B].value);
  const double Br = toDisplay(kind, Term::B, p->line(Term::B).value);
  // The fitted model against each fitted point's band.
  int inside68 = 0, fitted = 0;
  bool all95 = true;
  for (const DevPoint& pt : dev->points) {
    if (pt.tau_s < p->fit_tau_min_s || !(pt.dev > 0)) continue;
    ++fitted;
    const double m = p->modelDeviation(pt.tau_s);
    const double e = std::min(pt.edf, 2000.0);
    // The check's "far" level: 95 % Bonferroni-corrected for the points.
    const double a = 0.05 / static_cast<double>(p->fit_points);
    const double lo95 = pt.dev * std::sqrt(e / rimu::chi2Quantile(1 - a / 2, e));
    const double hi95 = pt.dev * std::sqrt(e / rimu::chi2Quantile(a / 2, e));
    const double lo68 = std::min(pt.lo, pt.dev * std::sqrt(e / rimu::chi2Quantile(0.8415, e)));
    const double hi68 = std::max(pt.hi, pt.dev * std::sqrt(e / rimu::chi2Quantile(0.1585, e)));
    inside68 += m >= lo68 && m <= hi68;
    all95 = all95 && m >= lo95 && m <= hi95;
  }
  qInfo("b%u %s %c: N fit %.5g (true %.5g, %+.2f %%); B %s %.5g (true %.5g, %+.1f %%) read-out "
        "%.5g; filter region below %.3g s (T %.3g s); model inside 68 %%: %d of %d; %s",
        board + 1, name, "xyz"[axis], Nf, Nt, 100 * (Nf / Nt - 1),
        paramSourceName((*p)[Term::B].source), Bf, Bt, 100 * (Bf / Bt - 1), Br, p->filter_tau_s,
        p->filter_time_constant_s, inside68, fitted,
        p->warning.empty() ? "consistent" : p->warning.c_str());
  QVERIFY(rel(Nf, Nt) < 0.03);
  QVERIFY(rel(Bf, Bt) < 0.30);
  QVERIFY2(p->consistent(), p->warning.c_str());
  QCOMPARE((*p)[Term::B].source, ParamSource::Fit);
  QVERIFY(all95);
  QVERIFY(2 * inside68 >= fitted);
  if (expectFilterRegion) QVERIFY(p->filter_tau_s > 0);
  worst.N = std::max(worst.N, rel(Nf, Nt));
  worst.B = std::max(worst.B, rel(Bf, Bt));
  // 6 h is far too short for K (+1/2 region from ~15 h on, SimConfig.cpp).
  QVERIFY(!(*p)[Term::K].determined);
  QVERIFY(!(*p)[Term::Q].determined);
  QVERIFY(!(*p)[Term::R].determined);
}
}  // namespace

class TestNoiseParamsSim : public QObject {
  Q_OBJECT

 private slots:
  void everyDefaultBoardWithItsFiltersRecoversTheTruth() {
    auto cfg = rimu::sim::defaultConfig();
    cfg.sensors.filters = true;  // the boards' own filter chain, as on the real boards
    Worst w;
    for (size_t b = 0; b < cfg.boards.size(); ++b)
      for (int sensor = 0; sensor < 2; ++sensor)
        for (int axis = 0; axis < 3; ++axis) {
          checkChannel(cfg.sensors, cfg.boards[b], static_cast<uint32_t>(b), sensor, axis, 6, w,
                       false);
          if (QTest::currentTestFailed()) return;
        }
    qInfo("worst |error| over %zu boards x 6 axes: N %.2f %%, B %.1f %%", cfg.boards.size(),
          100 * w.N, 100 * w.B);
  }

  void strongAccelerometerLowPassIsFoundAndLeftOut() {
    auto cfg = rimu::sim::defaultConfig();
    cfg.sensors.filters = true;
    cfg.sensors.acc_lpf2_div = 50;  // 104 Hz / 50 = 2.08 Hz
    Worst w;
    for (int axis = 0; axis < 3; ++axis) {
      checkChannel(cfg.sensors, cfg.boards[0], 0, 1, axis, 6, w, true);
      if (QTest::currentTestFailed()) return;
    }
  }
};

QTEST_APPLESS_MAIN(TestNoiseParamsSim)
#include "TestNoiseParamsSim.moc"
