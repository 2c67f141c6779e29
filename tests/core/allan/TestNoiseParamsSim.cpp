// SPDX-License-Identifier: GPL-3.0-or-later
// IEEE 952 noise parameters on simulated data: the simulator's true
// parameters recovered from a 6-hour static record (N within 3 %, B within
// 30 %, K/Q/R not determined). Label "unit;slow".
#include <QTest>
#include <cmath>
#include <vector>

#include "allan/Deviation.h"
#include "allan/NoiseParams.h"
#include "sim/Noise.h"
#include "sim/SimConfig.h"

using namespace rimu::allan;

namespace {
double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }
}  // namespace

class TestNoiseParamsSim : public QObject {
  Q_OBJECT

 private slots:
  // Simulated static record: the simulator's own noise model for board 1
  // (core/sim/Noise.h NoiseChannel with the default configuration's levels
  // and the simulator's stream ids), 6 h at 125 Hz = 2.7 M samples per axis,
  // OADEV octave with Greenhall intervals, then the fit. The noise model is
  // driven directly (the full simulator with six boards, encoding and
  // decoding takes minutes in a Debug+ASan build); it has no warm-up, the
  // e2e test covers the full path with --skip.
  void simulatedSixHourRunRecoversTheTruth() {
    const auto cfg = rimu::sim::defaultConfig();
    const auto& b = cfg.boards[0];
    const double rate = 125;
    const size_t n = static_cast<size_t>(6 * 3600 * rate);
    std::vector<double> y(n);
    double worstN = 0, worstB = 0;
    for (int sensor = 0; sensor < 2; ++sensor) {
      // Axes x and z (z has the strongest flicker of the default board:
      // the hardest case for N); y adds run time, not coverage.
      for (int axis = 0; axis < 3; axis += 2) {
        const SensorKind kind = sensor == 0 ? SensorKind::Gyro : SensorKind::Accel;
        const double Nt = sensor == 0 ? b.gyr.arw[axis] : b.acc.vrw[axis];
        const double Bt = sensor == 0 ? b.gyr.bi[axis] : b.acc.bi[axis];
        const double Kt = sensor == 0 ? b.gyr.rrw[axis] : b.acc.rrw[axis];
        rimu::sim::ChannelNoise cn{fromDisplay(kind, Term::N, Nt), fromDisplay(kind, Term::B, Bt),
                                   fromDisplay(kind, Term::K, Kt)};
        rimu::sim::NoiseChannel ch(cn, rate, 1, 0, static_cast<uint32_t>(sensor),
                                   static_cast<uint32_t>(axis));
        for (auto& v : y) v = ch.next().total();
        Options o;
        o.type = DevType::OADEV;
        auto dev = deviation(y, InputKind::Rate, 1.0 / rate, o);
        QVERIFY2(dev.ok(), dev.ok() ? "" : dev.error().message.c_str());
        auto p = estimateNoiseParams(*dev, kind);
        QVERIFY(p.ok());
        QVERIFY2((*p)[Term::N].determined, (*p)[Term::N].reason.c_str());
        QVERIFY2((*p)[Term::B].determined, (*p)[Term::B].reason.c_str());
        const double Nf = toDisplay(kind, Term::N, (*p)[Term::N].value);
        const double Bf = toDisplay(kind, Term::B, (*p)[Term::B].value);
        const double Nr = toDisplay(kind, Term::N, p->line(Term::N).value);
        const double Br = toDisplay(kind, Term::B, p->line(Term::B).value);
        qInfo(
            "%s %c: N fit %.5g (true %.5g, %+.2f %%) read-out %.5g; B fit %.5g (true %.5g, "
            "%+.1f %%) read-out %.5g at %.0f s; K %s",
            sensor == 0 ? "gyr" : "acc", "xyz"[axis], Nf, Nt, 100 * (Nf / Nt - 1), Nr, Bf, Bt,
            100 * (Bf / Bt - 1), Br, p -> line(Term::B).tau_s,
            (*p)[Term::K].determined ? "determined" : (*p)[Term::K].reason.c_str());
        QVERIFY(rel(Nf, Nt) < 0.03);
        QVERIFY(rel(Bf, Bt) < 0.30);
        worstN = std::max(worstN, rel(Nf, Nt));
        worstB = std::max(worstB, rel(Bf, Bt));
        // 6 h is far too short for K (+1/2 region from ~15 h on, SimConfig.cpp).
        if ((*p)[Term::K].determined) {
          const auto& k = (*p)[Term::K];
          qInfo("K %.4g [%.4g, %.4g] true %.4g", toDisplay(kind, Term::K, k.value),
                toDisplay(kind, Term::K, k.lo), toDisplay(kind, Term::K, k.hi), 0.0);
        }
        QVERIFY(!(*p)[Term::K].determined);
        QVERIFY(!(*p)[Term::Q].determined);
        QVERIFY(!(*p)[Term::R].determined);
      }
    }
    qInfo("worst |error| over 4 axes: N %.2f %%, B %.1f %%", 100 * worstN, 100 * worstB);
  }
};

QTEST_APPLESS_MAIN(TestNoiseParamsSim)
#include "TestNoiseParamsSim.moc"
