// SPDX-License-Identifier: GPL-3.0-or-later
// The station's attitude engine on the demo device flying the flight
// profile at high speed: the ESKF on the fused cube converges and its
// heading, pitch and roll stay within bounds of the demo's AHRS; a source
// change restarts the comparison on that board; a weight table gives the
// weighted-fused filter and the a-priori best board; reset starts again.
#include <QTest>
#include <cmath>

#include <QTemporaryDir>
#include <fstream>

#include "session/Session.h"
#include "sim/Simulator.h"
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
  // A replayed recording smoothed offline (the view's "Smooth the
  // recording"): the flight of the simulator written to a file, its primary
  // source online and smoothed against the file's AHRS; no file, a missing
  // file: one clear message.
  void smoothsTheReplayedRecording() {
    QTemporaryDir dir;
    const std::string path = dir.filePath("flight.rimu").toStdString();
    {
      sim::SimOptions opt;
      opt.profile = "flight";
      opt.seed = 4;
      auto simr = sim::Simulator::create(sim::defaultConfig(), opt);
      QVERIFY(simr.ok());
      std::vector<uint8_t> bytes;
      while ((*simr)->run((*simr)->time_s() + 10, bytes)) {
      }
      std::ofstream(path, std::ios::binary)
          .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    }
    session::Session session;
    AttitudeRunner runner(session);
    widgets::AttitudeRequest r;
    r.latitude_deg = 40.85;
    QVERIFY(runner.configure(r));
    QVERIFY(!runner.snapshot().replay);
    const Status none = runner.smoothReplay();
    QVERIFY(!none.ok() && none.error().message.find("replayed recording") != std::string::npos);

    runner.setReplayFile(QString::fromStdString(path));
    QVERIFY(runner.snapshot().replay);
    QVERIFY(runner.smoothReplay().ok());
    QTRY_VERIFY_WITH_TIMEOUT(runner.snapshot().smoothed.state != widgets::SmoothedReplay::Running,
                             120000);
    const widgets::SmoothedReplay m = runner.snapshot().smoothed;
    QVERIFY2(m.state == widgets::SmoothedReplay::Done, m.message.c_str());
    QCOMPARE(m.file, path);
    qInfo(
        "flight, fused (equal weights), %zu AHRS samples: RMSE smoothed heading %.3f pitch %.3f "
        "roll %.3f deg; online %.3f / %.3f / %.3f deg",
        m.pairs, m.smoothed[0].rmse, m.smoothed[1].rmse, m.smoothed[2].rmse, m.online[0].rmse,
        m.online[1].rmse, m.online[2].rmse);
    QVERIFY(m.pairs > 5000);  // 136 s at the AHRS's 50 Hz
    for (int k = 0; k < 3; ++k) {
      QVERIFY(std::isfinite(m.smoothed[size_t(k)].rmse) && std::isfinite(m.online[size_t(k)].rmse));
      QVERIFY(m.smoothed[size_t(k)].n == m.online[size_t(k)].n);
    }
    // Tilt: the smoother is at least as close to the AHRS as the filter.
    QVERIFY2(m.smoothed[1].rmse < m.online[1].rmse + 0.02 &&
                 m.smoothed[2].rmse < m.online[2].rmse + 0.02,
             "pitch/roll smoothed");
    QVERIFY(m.smoothed[1].rmse < 1.0 && m.smoothed[2].rmse < 1.0);

    runner.setReplayFile(dir.filePath("gone.rimu"));
    QVERIFY(runner.smoothReplay().ok());
    QTRY_VERIFY_WITH_TIMEOUT(runner.snapshot().smoothed.state != widgets::SmoothedReplay::Running,
                             60000);
    const widgets::SmoothedReplay g = runner.snapshot().smoothed;
    QCOMPARE(g.state, widgets::SmoothedReplay::Failed);
    QVERIFY2(g.message.find("gone.rimu") != std::string::npos, g.message.c_str());
  }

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
    QVERIFY(s.fused && s.weights.empty());  // equal weights: the view says so in its language
    qInfo(
        "fused, equal weights: %zu pairs over %.0f s; RMSE heading %.3f pitch %.3f roll %.3f deg; "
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
    // Converged: the newest differences (estimate at the reference's time
    // stamp: the last plot bucket's extremes) are small. Not est_deg against
    // ref_deg: those are the newest of each, at instants that differ by as
    // much as the pipeline's queues on a loaded machine (seen once in 15 runs
    // under load, in the middle of a turn).
    QVERIFY(s.plot_diff_deg[0].size() >= 2);
    for (size_t k : {size_t(0), size_t(1)})
      for (size_t i = s.plot_diff_deg[k].size() - 2; i < s.plot_diff_deg[k].size(); ++i)
        QVERIFY2(std::abs(s.plot_diff_deg[k][i]) < 3,
                 qPrintable(QString::number(s.plot_diff_deg[k][i])));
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
    QTRY_VERIFY_WITH_TIMEOUT(
        runner.snapshot().distributions.size() == 3 && runner.snapshot().stats[0].n > 200, 60000);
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

  // An AHRS that reports 80 ms late (the simulator's ahrs.latency_ms): the
  // runner finds the delay by cross-correlation and compares the reference
  // with the estimate of the instant it describes; with the alignment off
  // the same pairs show the delay as error in the turns.
  void alignsTheReferenceDelay() {
    session::Session session;
    AttitudeRunner runner(session);
    widgets::AttitudeRequest r;
    r.latitude_deg = 40.85;
    QVERIFY(runner.configure(r));
    link::SourceSpec spec = flight();
    spec.sim_config_json = R"({"ahrs": {"latency_ms": 80}})";
    // The flight's motion lasts 136 s of device time, then the cube rests, and
    // the delay is estimated on the newest 120 s: every step below must run
    // before device time passes ~250 s. At x20 that was 7.5 s of wall time
    // after the prefill, which a loaded machine missed (the re-enabled
    // estimate then saw only rest). At x1 the margin is 150 s of wall time,
    // more than every timeout below.
    spec.speed = 1;
    session.connectTo(spec);
    QTRY_VERIFY_WITH_TIMEOUT(
        runner.snapshot().stats[0].n > 4500 && std::isfinite(runner.snapshot().ref_delay_s),
        120000);
    // Within half the AHRS sample period (20 ms at 50 Hz); the estimate
    // settles on later passes (every 5 s on the newest 120 s).
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(runner.snapshot().ref_delay_s - 0.080) < 0.010, 30000);
    const AttitudeSnapshot on = runner.snapshot();
    QVERIFY(on.align_time);
    QVERIFY2(on.align_note.find("cross-correlation") == 0, on.align_note.c_str());
    runner.setAlignTime(false);
    QTRY_VERIFY_WITH_TIMEOUT(!runner.snapshot().align_time, 5000);
    const AttitudeSnapshot off = runner.snapshot();
    QVERIFY(!std::isfinite(off.ref_delay_s));
    qInfo(
        "reference delay %.1f ms; heading STD aligned %.3f deg, not aligned %.3f deg; pitch RMSE "
        "%.3f / %.3f deg; roll RMSE %.3f / %.3f deg",
        on.ref_delay_s * 1e3, on.stats[0].std, off.stats[0].std, on.stats[1].rmse,
        off.stats[1].rmse, on.stats[2].rmse, off.stats[2].rmse);
    QVERIFY(off.stats[0].std > 1.2 * on.stats[0].std);
    QVERIFY(off.stats[2].rmse > on.stats[2].rmse);
    // On again: found again.
    runner.setAlignTime(true);
    QTRY_VERIFY2_WITH_TIMEOUT(std::abs(runner.snapshot().ref_delay_s - 0.080) < 0.010,
                              runner.snapshot().align_note.c_str(), 30000);
    session.disconnect();
  }

  // At rest the delay cannot be seen: the runner says so and applies none.
  void aStaticCubeNeedsMotionToAlign() {
    session::Session session;
    AttitudeRunner runner(session);
    QVERIFY(runner.configure(widgets::AttitudeRequest{}));
    link::SourceSpec spec = flight();
    spec.profile = QStringLiteral("static");
    spec.prefill_s = 30;
    session.connectTo(spec);
    QTRY_VERIFY_WITH_TIMEOUT(runner.snapshot().align_note.find("needs motion") == 0, 60000);
    QVERIFY(!std::isfinite(runner.snapshot().ref_delay_s));
    session.disconnect();
  }

  // Beyond kMaxPlotPoints pairs the plots keep each bucket's extremes: a
  // single-sample spike in the difference survives the decimation.
  // (Checked on the plotted series against the full statistics.)
  void longPlotsKeepTheExtremes() {
    session::Session session;
    AttitudeRunner runner(session);
    widgets::AttitudeRequest r;
    r.plot_span_s = 0;  // all kept
    QVERIFY(runner.configure(r));
    session.connectTo(flight());
    QTRY_VERIFY_WITH_TIMEOUT(runner.snapshot().stats[0].n > 4000, 120000);
    const AttitudeSnapshot s = runner.snapshot();
    QVERIFY(s.plot_t_s.size() <= AttitudeRunner::kMaxPlotPoints);
    QVERIFY(s.plot_t_s.size() >= AttitudeRunner::kMaxPlotPoints - 2);
    for (size_t i = 1; i < s.plot_t_s.size(); ++i) QVERIFY(s.plot_t_s[i] >= s.plot_t_s[i - 1]);
    for (size_t k = 0; k < 3; ++k) {
      double maxAbs = 0;
      for (double d : s.plot_diff_deg[k]) maxAbs = std::max(maxAbs, std::abs(d));
      // The largest |difference| of everything kept is on the plot (the
      // snapshot's statistics cover the same pairs when the span is "all").
      QCOMPARE(maxAbs, s.stats[k].max_abs);
    }
  }
};

QTEST_GUILESS_MAIN(TestAttitudeRunner)
#include "TestAttitudeRunner.moc"
