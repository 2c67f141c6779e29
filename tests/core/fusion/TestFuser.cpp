// SPDX-License-Identifier: GPL-3.0-or-later
// Fusion on the simulated cube: fused noise against the inverse-variance
// prediction and the best single board, paper vs inverse-variance weights,
// the accelerometer lever arm on the turntable with and without
// compensation, faults isolated without a step, the FusedSample CSV table.
#include <QTest>
#include <cmath>
#include <cstdio>

#include "FusionSim.h"
#include "allan/Deviation.h"
#include "formats/FrameTable.h"

using namespace rimu;
using namespace rimu::test;

namespace {
// White-noise sigma per sample from first differences (drift-free).
double diffSigma(const std::vector<double>& x, size_t from = 0) {
  double s = 0;
  size_t n = 0;
  for (size_t i = from + 1; i < x.size(); ++i) {
    const double d = x[i] - x[i - 1];
    if (!std::isfinite(d)) continue;
    s += d * d;
    ++n;
  }
  return std::sqrt(s / double(n) / 2);
}
std::vector<double> channel(const std::vector<FusedSample>& f, int c) {
  std::vector<double> v;
  v.reserve(f.size());
  for (const auto& s : f) v.push_back(c < 3 ? s.gyr_radps[size_t(c)] : s.acc_mps2[size_t(c - 3)]);
  return v;
}

// Feeds a simulated static run to `sink` through a decoder, the device time
// and sequence counter moved by (dt_s, dseq): a second power-on of the cube
// reaches the station with its clock from 0 (dt 0), a link that was away for
// a while with its clock gone on (dt > 0).
struct Shifted : FrameSink {
  fusion::Fuser* fuser = nullptr;
  double dt_s = 0;
  uint32_t dseq = 0;
  double last_t_s = 0;
  uint32_t last_seq = 0;
  void onDeviceInfo(const DeviceInfo& i) override {
    DeviceInfo c = i;
    c.t_s += dt_s;
    c.seq += dseq;
    fuser->onDeviceInfo(c);
  }
  void onSensorFrame(const SensorFrame& f) override {
    SensorFrame c = f;
    c.t_s += dt_s;
    c.seq += dseq;
    last_t_s = c.t_s;
    last_seq = c.seq;
    fuser->onSensorFrame(c);
  }
};
Status feedStatic(const sim::SimConfig& cfg, double duration_s, uint64_t seed, Shifted& sink) {
  sim::SimOptions opt;
  opt.profile = "static";
  opt.duration_s = duration_s;
  opt.seed = seed;
  auto sim = sim::Simulator::create(cfg, opt);
  if (!sim) return sim.error();
  RimuDecoder dec;
  std::vector<uint8_t> bytes;
  for (bool more = true; more;) {
    bytes.clear();
    more = (*sim)->run((*sim)->time_s() + 10, bytes);
    dec.feed(bytes.data(), bytes.size(), sink);
  }
  dec.finish(sink);
  return okStatus();
}
}  // namespace

class TestFuser : public QObject {
  Q_OBJECT

 private slots:
  void refusesTablesThatDoNotFit() {
    const auto cfg = sim::defaultConfig();
    auto w = weightsOf(cfg, W::InverseVariance);
    w.board_ids[2] = "b9";
    auto f = fusion::Fuser::create(mountingOf(cfg), w, {}, nullptr);
    QVERIFY(!f);
    QCOMPARE(QString::fromStdString(f.error().message),
             QString("fusion: weight table board b9 is not in the mounting"));
    w = weightsOf(cfg, W::InverseVariance);
    w.weights[1][3][2] = -0.1;
    f = fusion::Fuser::create(mountingOf(cfg), w, {}, nullptr);
    QVERIFY(!f);
    QVERIFY2(f.error().message.find("weight of b4 acc body z is -0.1") != std::string::npos,
             f.error().message.c_str());
  }

  void toBodyKeepsNaNOnItsAxis() {
    fusion::M33 R{{{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}}};  // +X face
    const Vec3 v = fusion::Fuser::toBody(R, {1, 2, kNaN});
    QVERIFY(std::isnan(v[0]));
    QCOMPARE(v[1], 2.0);
    QCOMPARE(v[2], -1.0);
  }

  // Static cube, default boards: fused white noise within 7 % of the
  // inverse-variance prediction (sum N_i^-2)^-1/2 and below every single
  // board, on gyro and accelerometer, every body axis; paper weights never
  // better than inverse-variance.
  void fusedNoiseMatchesInverseVariancePrediction() {
    RunSpec spec;
    spec.duration_s = 120;
    spec.keepBoards = true;
    auto r = runFusion(spec);
    QVERIFY(r.ok());
    QVERIFY2(r->events.empty(), eventsText(r->events).c_str());
    QCOMPARE(r->fused.size(), size_t(15000));
    spec.weights = W::Paper;
    spec.keepBoards = false;
    auto p = runFusion(spec);
    QVERIFY(p.ok());
    const auto wt = weightsOf(spec.cfg, W::InverseVariance);
    const size_t skip = 125;
    for (int c = 0; c < 6; ++c) {
      const int s = c / 3, k = c % 3;
      double sumInv = 0, best = 1e9;
      for (size_t b = 0; b < 6; ++b) {
        const double sb = diffSigma(r->board[b][size_t(c)], skip);
        sumInv += 1 / (sb * sb);
        best = std::min(best, sb);
      }
      // Prediction from the measured single-board noise (it includes the
      // quantisation the configuration's N does not).
      const double pred = 1 / std::sqrt(sumInv);
      double sumN = 0;
      for (size_t b = 0; b < 6; ++b) sumN += 1 / std::pow(*wt.noise[size_t(s)][b][size_t(k)].N, 2);
      const double predTrue = std::sqrt(125.0 / sumN);
      const double got = diffSigma(channel(r->fused, c), skip);
      const double paper = diffSigma(channel(p->fused, c), skip);
      qInfo(
          "%s %c: fused %.4g, IV prediction %.4g (%+.1f %%, from true N %.4g), best board %.4g, "
          "paper %.4g",
          s ? "acc" : "gyr", "xyz"[k], got, pred, 100 * (got / pred - 1), predTrue, best, paper);
      QVERIFY(std::abs(got / pred - 1) < 0.07);
      QVERIFY(std::abs(got / predTrue - 1) < 0.07);
      QVERIFY(got < best);
      QVERIFY(paper >= got * 0.99);
    }
  }

  // Turntable (ideal boards: no bias, scale or misalignment, little noise,
  // unequal weights): the uncompensated fused accelerometer sees
  // w x (w x r_w) + dw x r_w of the weighted mean position; compensation
  // removes it.
  void leverArmCompensationOnTheTurntable() {
    RunSpec spec;
    spec.profile = "turntable";
    spec.duration_s = 110;  // the six plateaus about body x, up to +-150 deg/s
    spec.truth = true;
    for (auto& b : spec.cfg.boards) {
      b.gyr.bias = b.gyr.scale_ppm = b.gyr.bias_per_degC = b.gyr.scale_ppm_per_degC = {};
      b.acc.bias = b.acc.scale_ppm = b.acc.bias_per_degC = b.acc.scale_ppm_per_degC = {};
      b.misalignment_mrad = {};
    }
    spec.cfg.stim300.enabled = false;
    spec.cfg.ahrs.enabled = false;
    double err[2] = {0, 0};
    for (int on = 0; on < 2; ++on) {
      spec.fuser.lever_arm = on == 1;
      // Uncompensated, the boards really disagree by the lever arm: no FDI.
      spec.fuser.fdi.enabled = on == 1;
      auto r = runFusion(spec);
      QVERIFY(r.ok());
      QVERIFY2(r->events.empty(), eventsText(r->events).c_str());
      QCOMPARE(r->fused.size(), r->truthF.size());
      double worst = 0;
      for (size_t i = 0; i < r->fused.size(); ++i) {
        QCOMPARE(r->fused[i].t_s, r->truthF[i][0]);
        for (int k = 0; k < 3; ++k)
          worst = std::max(worst,
                           std::abs(r->fused[i].acc_mps2[size_t(k)] - r->truthF[i][size_t(1 + k)]));
      }
      err[on] = worst;
    }
    qInfo(
        "turntable: worst fused accelerometer error %.4g m/s^2 without lever-arm compensation, "
        "%.4g m/s^2 with",
        err[0], err[1]);
    QVERIFY(err[0] > 0.04);
    QVERIFY(err[1] < 0.015);
    QVERIFY(err[1] < err[0] / 5);
  }

  // A stuck gyro axis (b3 sensor z = body y on the +Y face) and a spike on
  // b2 sensor x (= body z on the -X face): each isolated within a second,
  // the spiking board the very frame of the spike, and the fused output
  // stays with the fault-free one.
  void faultsAreIsolatedWithoutAStep() {
    RunSpec spec;
    spec.duration_s = 120;
    auto clean = runFusion(spec);
    QVERIFY(clean.ok());
    QVERIFY2(clean->events.empty(), eventsText(clean->events).c_str());
    spec.faults = {"b3.gyr.z:stuck@60", "b2.gyr.x:spike@30:50"};
    auto r = runFusion(spec);
    QVERIFY(r.ok());
    const auto& ev = r->events;
    QVERIFY2(ev.size() == 3, eventsText(ev).c_str());
    // spike at 30 s: isolated at once, back after restore_s of good behaviour
    QCOMPARE(ev[0].board, 1);
    QCOMPARE(ev[0].sensor, fusion::Sensor::Gyr);
    QCOMPARE(ev[0].axis, 2);
    QVERIFY(ev[0].isolated);
    QCOMPARE(ev[0].reason, fusion::FaultReason::Spike);
    QVERIFY(ev[0].t_s >= 30 && ev[0].t_s < 30.01);
    QCOMPARE(ev[1].board, 1);
    QVERIFY(!ev[1].isolated);
    QCOMPARE(ev[1].reason, fusion::FaultReason::Behaved);
    QVERIFY(ev[1].t_s > 35 && ev[1].t_s < 35.5);
    QCOMPARE(ev[2].board, 2);
    QCOMPARE(ev[2].axis, 1);
    QCOMPARE(ev[2].reason, fusion::FaultReason::Stuck);
    QVERIFY(ev[2].t_s >= 60 && ev[2].t_s < 61);
    QCOMPARE(r->fused.size(), clean->fused.size());
    // No step: the fused gyro differs from the fault-free one by noise only.
    const double sig = diffSigma(channel(clean->fused, 2), 125);
    double worst = 0;
    for (size_t i = 125; i < r->fused.size(); ++i)
      for (int k = 0; k < 3; ++k)
        worst = std::max(worst, std::abs(r->fused[i].gyr_radps[size_t(k)] -
                                         clean->fused[i].gyr_radps[size_t(k)]));
    qInfo("largest |fused - fault-free fused| %.3g rad/s (fused sigma %.3g rad/s)", worst, sig);
    QVERIFY(worst < 5 * sig);
    // The spike frame does not reach the output; the isolated axis is not used.
    for (const auto& s : r->fused) {
      if (s.t_s >= 30 && s.t_s < 35) QVERIFY((s.used[0][2] & 2u) == 0);
      if (s.t_s > 61) QVERIFY((s.used[0][1] & 4u) == 0);
      if (s.t_s < 29) QCOMPARE(s.used[0][1], 0x3fu);
    }
    // Allan curves of the fused gyro within 10 % of the fault-free ones.
    for (int k = 0; k < 3; ++k) {
      auto a = allan::deviation(channel(r->fused, k), allan::InputKind::Rate, 1.0 / 125, {});
      auto b = allan::deviation(channel(clean->fused, k), allan::InputKind::Rate, 1.0 / 125, {});
      QVERIFY(a.ok() && b.ok());
      QCOMPARE(a->points.size(), b->points.size());
      for (size_t i = 0; i < a->points.size(); ++i)
        QVERIFY2(std::abs(a->points[i].dev / b->points[i].dev - 1) < 0.10,
                 qPrintable(QString("axis %1 tau %2: %3 vs %4")
                                .arg(k)
                                .arg(a->points[i].tau_s)
                                .arg(a->points[i].dev)
                                .arg(b->points[i].dev)));
    }
  }

  // Issue #17 item 10: a board excluded from the table (weight 0) is out of the fusion and of
  // the fault detection: a dropout on it is no event and no fused sample uses it; with it in,
  // the same dropout is isolated.
  void excludedBoardIsLeftOut() {
    RunSpec spec;
    spec.duration_s = 20;
    spec.faults = {"b5:dropout@5+5"};
    auto in = runFusion(spec);
    QVERIFY(in.ok());
    QVERIFY2(!in->events.empty(), "the dropout of b5 is isolated when b5 is in the table");
    spec.exclude = {"b5"};
    auto out = runFusion(spec);
    QVERIFY2(out.ok(), out ? "" : out.error().message.c_str());
    QVERIFY2(out->events.empty(), eventsText(out->events).c_str());
    QCOMPARE(out->fused.size(), in->fused.size());
    for (const auto& f : out->fused)
      for (int s = 0; s < 3; ++s)
        for (int k = 0; k < 3; ++k) QCOMPARE(f.used[size_t(s)][size_t(k)] & 0x10u, 0u);
    // The rest fuse as before the dropout: every other board in use.
    QCOMPARE(out->fused[500].used[0][0], 0x2fu);
  }

  void csvWriterWritesTheFusedTable() {
    std::FILE* f = std::tmpfile();
    QVERIFY(f);
    formats::CsvFrameWriter w(f);
    FusedSample s;
    s.t_s = 0.008;
    s.seq = 1;
    s.gyr_radps = {0.5, -0.25, 0};
    s.acc_mps2 = {0, 0, -9.81};
    w.onFusedSample(s);
    QVERIFY(w.flush("tmp").ok());
    std::rewind(f);
    char buf[512] = {};
    const size_t n = std::fread(buf, 1, sizeof buf - 1, f);
    std::fclose(f);
    QCOMPARE(QString::fromUtf8(buf, int(n)),
             QString("t_s,seq,fused.gyr.x,fused.gyr.y,fused.gyr.z,fused.acc.x,fused.acc.y,"
                     "fused.acc.z,fused.mag.x,fused.mag.y,fused.mag.z\n"
                     "0.008,1,0.5,-0.25,0,0,0,-9.81,,,\n"));
    QCOMPARE(w.rows(), uint64_t(1));
  }

  // Issue 17 item 3: the station's Fuser lives across a reconnect. The cube
  // powers on again (every board's turn-on bias changes: bias repeatability)
  // and streams from t = 0, or the link comes back after a 5 s gap: the
  // detector must learn the new biases instead of isolating healthy boards
  // with the old ones. Each case once with the restart detection (the
  // default) and once with it defeated (restart_gap_s huge and the clock
  // moved forward instead of back), which is what the station did before.
  void streamRestartRelearnsTheBiases() {
    const sim::SimConfig a = sim::defaultConfig();
    sim::SimConfig b = a;
    const double sign[6] = {1, -1, 1, -1, -1, 1};
    for (size_t i = 0; i < b.boards.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        b.boards[i].gyr.bias[size_t(k)] += 0.4 * sign[i] * (k + 1) / 3;  // deg/s
        b.boards[i].acc.bias[size_t(k)] -= 15 * sign[(i + size_t(k)) % 6];  // mg
      }
    struct Case {
      const char* name;
      bool detect;
      bool clockBack;
    };
    for (const Case c : {Case{"power-on, clock from 0", true, true},
                         Case{"link back after a 5 s gap", true, false},
                         Case{"no restart (before the fix)", false, false}}) {
      std::vector<FusedSample> out;
      FusedCollector col;
      col.out = &out;
      fusion::FuserOptions opt;
      if (!c.detect) opt.fdi.restart_gap_s = 1e9;
      auto f = fusion::Fuser::create(mountingOf(a), weightsOf(a, W::InverseVariance), opt, &col);
      QVERIFY(f);
      Shifted sink;
      sink.fuser = f->get();
      QVERIFY(feedStatic(a, 30, 7, sink));
      QVERIFY2((*f)->events().empty(), eventsText((*f)->events()).c_str());
      const size_t first = out.size();
      if (c.clockBack) {
        sink.dt_s = 0;
        sink.dseq = 0;
      } else {
        sink.dt_s = sink.last_t_s + (c.detect ? 5.0 : 0.008);
        sink.dseq = sink.last_seq + 1000;
      }
      QVERIFY(feedStatic(b, 60, 8, sink));
      (*f)->finish();
      const auto& ev = (*f)->events();
      if (!c.detect) {
        QVERIFY2(!ev.empty(), c.name);  // healthy boards isolated by stale biases
        continue;
      }
      QVERIFY2(ev.empty(), (std::string(c.name) + ": " + eventsText(ev)).c_str());
      QCOMPARE((*f)->restarts(), uint64_t(1));
      QCOMPARE(out.size(), first + 1 + 7500);  // the held frame, then all of the second run
      for (size_t i = first + 250; i < out.size(); ++i)
        QCOMPARE(out[i].used[1][0], 0x3fu);
    }
  }
};

QTEST_APPLESS_MAIN(TestFuser)
#include "TestFuser.moc"
