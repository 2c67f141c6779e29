// SPDX-License-Identifier: GPL-3.0-or-later
// The paper's comparisons: moments and the Jarque-Bera test on known data,
// the Figure 8 comparison (weighted / plain mean / best single board) and the
// Table 5 comparison against the STIM300 on a simulated static run.
#include <QTest>
#include <cmath>
#include <random>

#include "FusionSim.h"
#include "fusion/Comparison.h"

using namespace rimu;
using namespace rimu::fusion;
using namespace rimu::test;

class TestComparison : public QObject {
  Q_OBJECT

 private slots:
  void momentsOfKnownData() {
    const auto s = statsOf(std::vector<double>{1, 2, 3, 4, 5, kNaN});
    QCOMPARE(s.n, uint64_t(5));
    QCOMPARE(s.mean, 3.0);
    QVERIFY(std::abs(s.stddev - std::sqrt(2.5)) < 1e-15);
    QVERIFY(std::abs(s.skewness) < 1e-15);
    QVERIFY(std::abs(s.excess_kurtosis - (-1.3)) < 1e-12);  // 5 * 34 / 10^2 - 3
    QVERIFY(std::abs(s.jarque_bera - 5.0 / 6 * (1.69 / 4)) < 1e-12);
    QVERIFY(std::abs(s.jb_p - std::exp(-s.jarque_bera / 2)) < 1e-15);
    const auto k = statsOf(std::vector<double>{0, 0, 0, 1});
    QVERIFY(std::abs(k.skewness - 0.75 / std::pow(0.75, 1.5)) < 1e-12);  // 1.1547
    QVERIFY(std::isnan(statsOf(std::vector<double>{2}).stddev));
  }

  void normalityTestSeparatesGaussianFromUniform() {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> g(5, 2);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> a(100000), b(100000);
    for (auto& v : a) v = g(rng);
    for (auto& v : b) v = u(rng);
    const auto sa = statsOf(a), sb = statsOf(b);
    QVERIFY(std::abs(sa.mean - 5) < 0.02);
    QVERIFY(std::abs(sa.stddev / 2 - 1) < 0.01);
    QVERIFY(std::abs(sa.skewness) < 0.02);
    QVERIFY(std::abs(sa.excess_kurtosis) < 0.05);
    QVERIFY(sa.jb_p > 0.01);
    QVERIFY(std::abs(sb.excess_kurtosis + 1.2) < 0.02);  // uniform: -6/5
    QVERIFY(sb.jb_p < 1e-100);
  }

  // 60 s static: the weighted average is the narrowest, the plain mean in
  // between, the best single board the widest; every fused sample finds its
  // STIM300 datagram and RMSE^2 = mean^2 + std^2 (population).
  void figure8AndTable5OnASimulatedStaticRun() {
    const sim::SimConfig cfg = sim::defaultConfig();
    const Mounting m = mountingOf(cfg);
    Comparison c(m, {});
    auto sim = sim::Simulator::create(cfg, [] {
      sim::SimOptions o;
      o.duration_s = 60;
      o.seed = 7;
      return o;
    }());
    QVERIFY(sim.ok());
    FusedCollector col;
    std::vector<FusedSample> fused;
    col.out = &fused;
    col.also = &c;
    auto fuser = Fuser::create(m, weightsOf(cfg, W::InverseVariance), {}, &col);
    QVERIFY(fuser.ok());
    RunResult res;
    Tee tee;
    tee.fuser = fuser->get();
    tee.cmp = &c;
    tee.res = &res;
    tee.m = &m;
    RimuDecoder dec;
    std::vector<uint8_t> bytes;
    while ((*sim)->run((*sim)->time_s() + 10, bytes)) {
      dec.feed(bytes.data(), bytes.size(), tee);
      bytes.clear();
    }
    dec.feed(bytes.data(), bytes.size(), tee);
    dec.finish(tee);
    (*fuser)->finish();
    QCOMPARE(fused.size(), size_t(7500));
    const auto dist = c.distribution();
    QCOMPARE(dist.size(), size_t(6));
    for (const auto& d : dist) {
      QCOMPARE(d.weighted.n, uint64_t(7500));
      QCOMPARE(d.plain_mean.n, uint64_t(7500));
      QVERIFY(d.best_board >= 0);
      QVERIFY(d.weighted.stddev < d.plain_mean.stddev);
      QVERIFY(d.plain_mean.stddev < d.best_single.stddev);
      QVERIFY(std::abs(d.weighted.skewness) < 0.2);
    }
    const std::string rep = c.report();
    QVERIFY(rep.find("fused - STIM300 (paper Table 5)") != std::string::npos);
    QVERIFY(rep.find("  best b1 ") != std::string::npos);
    const auto ref = c.reference();
    QCOMPARE(ref.size(), size_t(6));
    for (const auto& d : ref) {
      QCOMPARE(d.n, uint64_t(7500));
      const double pop = d.stddev * d.stddev * (7499.0 / 7500.0);
      QVERIFY(std::abs(d.rmse * d.rmse - (d.mean * d.mean + pop)) < 1e-9 * d.rmse * d.rmse + 1e-18);
    }
    // The gyro differences are dominated by the MEMS biases (weighted mean of
    // 0.1-0.5 deg/s turn-on biases), not by noise.
    QVERIFY(std::abs(ref[2].mean) > 5 * ref[2].stddev);
  }
};

QTEST_APPLESS_MAIN(TestComparison)
#include "TestComparison.moc"
