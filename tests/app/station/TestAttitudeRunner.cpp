// SPDX-License-Identifier: GPL-3.0-or-later
// The station's attitude engine on the demo device flying the flight
// profile at high speed: the ESKF on the fused cube converges and its
// heading, pitch and roll stay within bounds of the demo's AHRS; a source
// change restarts the comparison on that board; a weight table gives the
// weighted-fused filter and the a-priori best board; reset starts again.
#include <QTest>

#include "session/Session.h"
#include "station/AttitudeRunner.h"

using namespace rimu;
using station::AttitudeRunner;
using widgets::AttitudeSnapshot;

namespace {
link::SourceSpec flight() {
  link::SourceSpec spec;
  spec.kind = link::SourceSpec::Demo;
  spec.profile = QStringLiteral("flight");
  spec.speed = 20;
  spec.prefill_s = 100;  // device seconds produced at once
  spec.seed = 4;
  return spec;
}
// Equal weights with gyro white noise N per board: board 4 the quietest.
fusion::WeightTable tableWithBest(int best) {
  fusion::WeightTable t;
  t.method = fusion::Method::InverseVariance;
  for (int b = 0; b < 6; ++b) t.board_ids.push_back("b" + std::to_string(b + 1));
  for (size_t s = 0; s < 3; ++s) {
    t.weights[s].assign(6, {1 / 6.0, 1 / 6.0, 1 / 6.0});
    t.noise[s].assign(6, {});
  }
  for (int b = 0; b < 6; ++b)
    for (auto& ax : t.noise[0][size_t(b)]) ax.N = b + 1 == best ? 5e-5 : 8e-5;
  return t;
}
}  // namespace

class TestAttitudeRunner : public QObject {
  Q_OBJECT

 private slots:
  void convergesOnTheFlightAndFollowsTheControls() {
    session::Session session;
    AttitudeRunner runner(session);
    QCOMPARE(runner.snapshot().have_data, false);
    widgets::AttitudeRequest r;  // fused, no table: equal weights
    r.latitude_deg = 40.85;      // the demo's (core/sim EarthConfig)
    QVERIFY(runner.configure(r));
    session.connectTo(flight());
    // 100 s of device time at the AHRS's 50 Hz, the first seconds initialising.
    QTRY_VERIFY_WITH_TIMEOUT(runner.snapshot().stats[0].n > 4500, 120000);
    AttitudeSnapshot s = runner.snapshot();
    QVERIFY(s.have_data && s.have_ahrs && s.initialised);
    QCOMPARE(s.source, std::string("fused"));
    QCOMPARE(s.weights, std::string("equal weights"));
    qInfo("fused, equal weights: %zu pairs over %.0f s; RMSE heading %.3f pitch %.3f roll %.3f deg; "
          "heading offset %.3f deg; best board %s",
          s.stats[0].n, s.kept_s, s.stats[0].rmse, s.stats[1].rmse, s.stats[2].rmse,
          s.heading_offset_deg, s.best_board.c_str());
    qInfo("heading STD %.3f deg", s.stats[0].std);
    // The heading error is mostly the constant offset between the demo
    // AHRS's heading and the ESKF's (reported, as in the paper's Table 6);
    // what varies about it is small.
    QVERIFY2(std::abs(s.heading_offset_deg) < 3, "constant heading offset");
    QVERIFY2(s.stats[0].std < 0.5, "heading STD against the AHRS");
    QVERIFY2(s.stats[0].rmse < 3, "heading RMSE against the AHRS");
    QVERIFY2(s.stats[1].rmse < 1.0 && s.stats[2].rmse < 1.0, "pitch/roll RMSE against the AHRS");
    // Converged: the newest estimate is near the reference.
    QVERIFY(std::abs(attitude::wrap180(s.est_deg[0] - s.ref_deg[0])) < 3);
    QVERIFY(std::abs(s.est_deg[1] - s.ref_deg[1]) < 3);
    // Plots and distributions: mean fused and the best board (a posteriori).
    QVERIFY(!s.plot_t_s.empty() && s.plot_t_s.size() <= AttitudeRunner::kMaxPlotPoints);
    QCOMPARE(s.plot_est_deg[0].size(), s.plot_t_s.size());
    QCOMPARE(int(s.distributions.size()), 2);
    QCOMPARE(s.distributions[0].kind, AttitudeSnapshot::Distribution::Mean);
    QCOMPARE(s.distributions[1].kind, AttitudeSnapshot::Distribution::BestBoard);
    QVERIFY(!s.best_board.empty() && !s.best_by_noise);
    QCOMPARE(int(s.sources.size()), 8);  // fused, b1..b6, stim
    QVERIFY(!s.windows[0].empty());

    // Another source: the comparison starts again on board 3.
    r.source = "b3";
    QVERIFY(runner.configure(r));
    QTRY_VERIFY_WITH_TIMEOUT(runner.snapshot().source == "b3", 10000);
    QVERIFY(runner.snapshot().stats[0].n < s.stats[0].n);
    QTRY_VERIFY_WITH_TIMEOUT(runner.snapshot().stats[0].n > 500, 60000);
    s = runner.snapshot();
    qInfo("b3: RMSE heading %.3f pitch %.3f roll %.3f deg over %zu pairs", s.stats[0].rmse,
          s.stats[1].rmse, s.stats[2].rmse, s.stats[0].n);
    QVERIFY(s.initialised);
    QVERIFY(s.weights.empty());
    // Unknown source: refused at once with a reason.
    r.source = "b";
    const Status bad = runner.configure(r);
    QVERIFY(!bad);
    QVERIFY(bad.error().message.find("unknown source") != std::string::npos);

    // A weight table: the weighted filter and the best board by its noise.
    r.source = "fused";
    QVERIFY(runner.configure(r, tableWithBest(4)));
    QTRY_VERIFY_WITH_TIMEOUT(runner.snapshot().distributions.size() == 3 &&
                                 runner.snapshot().stats[0].n > 200,
                             60000);
    s = runner.snapshot();
    QCOMPARE(s.distributions[0].kind, AttitudeSnapshot::Distribution::Weighted);
    QCOMPARE(s.best_board, std::string("b4"));
    QVERIFY(s.best_by_noise);
    QVERIFY(std::abs(s.best_arw_deg_rth - 5e-5 * 180 / M_PI * 60) < 1e-9);
    QVERIFY(s.weights.find("weights view table") == 0);

    // Reset: everything starts again.
    const size_t before = s.stats[0].n;
    runner.reset();
    QTRY_VERIFY_WITH_TIMEOUT(runner.snapshot().stats[0].n < before, 10000);
    session.disconnect();
  }
};

QTEST_GUILESS_MAIN(TestAttitudeRunner)
#include "TestAttitudeRunner.moc"
