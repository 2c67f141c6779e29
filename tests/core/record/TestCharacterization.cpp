// SPDX-License-Identifier: GPL-3.0-or-later
// The characterization engine: warm-up detection on the simulator's
// exponential warm-up (settles where the drift crosses the threshold),
// temperature excursions beyond the band warned once each, lost frames
// counted as missing samples, progress and autosave, the final document in
// the `rimu allan --json` format, the same results when the recording is fed
// again (resume).
#include <QTest>
#include <cmath>
#include <random>

#include "protocol/RimuDecoder.h"
#include "record/Characterization.h"
#include "sim/Simulator.h"

using namespace rimu;
using namespace rimu::record;
using Phase = CharacterizationProgress::Phase;

namespace {
DeviceInfo info(int boards, double rate) {
  DeviceInfo d;
  d.rate_hz = rate;
  d.boards.resize(size_t(boards));
  return d;
}

// Frames of `boards` boards at `rate`: white gyro/acc noise, temperature temp(t).
template <class Temp>
void feed(Characterization& c, int boards, double rate, double t0, double t1, Temp temp,
          std::mt19937& rng, int skipEvery = 0) {
  std::normal_distribution<double> n(0, 1e-3);
  SensorFrame f;
  f.n_boards = boards;
  int64_t k = 0;
  for (double t = t0; t < t1; t += 1.0 / rate, ++k) {
    if (skipEvery > 0 && k % skipEvery == skipEvery - 1) continue;  // a lost frame
    f.t_s = t;
    for (int b = 0; b < boards; ++b) {
      auto& s = f.boards[size_t(b)];
      s.status = kGyrFresh | kAccFresh | kTempFresh;
      s.gyr_radps = {n(rng), n(rng), n(rng)};
      s.acc_mps2 = {n(rng), n(rng), 9.81 + n(rng)};
      s.temp_degC = temp(t, b);
    }
    c.onSensorFrame(f);
  }
}
}  // namespace

class TestCharacterization : public QObject {
  Q_OBJECT
 private slots:
  void optionsAreChecked() {
    CharacterizationOptions o;
    o.duration_s = 0;
    QVERIFY(!Characterization::create(o));
    o = {};
    o.boards = {17};
    QVERIFY(!Characterization::create(o));
    o = {};
    o.stability_band_degC = -1;
    QVERIFY(!Characterization::create(o));
    o = {};
    o.boards = {3};
    auto c = Characterization::create(o);
    QVERIFY(c);
    (*c)->onDeviceInfo(info(2, 10));
    QVERIFY(QString::fromStdString((*c)->error()).contains("has 2 boards"));
  }

  void settlesOnTheSimulatorsWarmUp() {
    // T = ambient + offset - 8 exp(-t / 30): drift = 16 exp(-t/30) degC/min,
    // below 0.05 degC/min after 30 ln(320) = 173 s; the 10 s windows lag ~10 s.
    sim::SimConfig cfg = sim::defaultConfig();
    cfg.temperature.warmup_tau_s = 30;
    cfg.stim300.enabled = false;
    sim::SimOptions so;
    so.profile = "static";
    so.duration_s = 260;
    auto s = sim::Simulator::create(cfg, so);
    QVERIFY(s);
    CharacterizationOptions o;
    o.warmup_window_s = 10;
    o.warmup_threshold_degC_per_min = 0.05;
    o.duration_s = 60;
    o.autosave_interval_s = 20;
    auto c = Characterization::create(o);
    QVERIFY(c);
    RimuDecoder dec;
    std::vector<uint8_t> bytes;
    int autosaves = 0;
    struct Tee final : FrameSink {
      Characterization* c;
      int* saves;
      void onDeviceInfo(const DeviceInfo& i) override { c->onDeviceInfo(i); }
      void onSensorFrame(const SensorFrame& f) override {
        c->onSensorFrame(f);
        if (c->takeAutosaveDue()) ++*saves;
      }
    } tee;
    tee.c = c->get();
    tee.saves = &autosaves;
    while ((*s)->run((*s)->time_s() + 10, bytes)) {
      dec.feed(bytes.data(), bytes.size(), tee);
      bytes.clear();
      if ((*c)->progress().phase == Phase::WarmingUp) {
        QVERIFY((*c)->curves().empty());
      }
    }
    dec.feed(bytes.data(), bytes.size(), tee);
    dec.finish(tee);
    const auto p = (*c)->progress();
    QVERIFY2((*c)->error().empty(), (*c)->error().c_str());
    QCOMPARE(int(p.phase), int(Phase::Done));
    QVERIFY2(p.warmup_s > 170 && p.warmup_s < 200, qPrintable(QString::number(p.warmup_s)));
    QCOMPARE(p.fraction, 1.0);
    QCOMPARE(p.remaining_s, 0.0);
    QVERIFY2(autosaves == 3, qPrintable(QString::number(autosaves)));  // 20, 40, 60 (done) s
    QVERIFY((*c)->warnings().empty());  // settled: well inside +-1 degC
    for (const auto& t : (*c)->temperatureStats()) {
      QVERIFY(t.max_degC - t.min_degC < 0.3);
      QVERIFY(std::abs(t.settled_degC - t.mean_degC) < 0.2);
    }
    const auto doc = (*c)->allanJson("x.rimu");
    QCOMPARE(doc["dev"].get<std::string>(), std::string("oadev"));
    QCOMPARE(doc["channels"].size(), size_t(36));
    const auto& ch = doc["channels"][0];
    QCOMPARE(ch["name"].get<std::string>(), std::string("b1.gyr.x"));
    QCOMPARE(ch["unit"].get<std::string>(), std::string("rad/s"));
    QCOMPARE(ch["samples"].get<uint64_t>(), uint64_t(60 * 125));
    QVERIFY(ch["points"].size() >= 10);
    QVERIFY(ch.contains("params") && ch.contains("readout") && ch.contains("not_determined"));
    QVERIFY(!ch["params"]["N"].is_null());  // white noise is there in 60 s
    // skip_s: the device seconds before the measurement began (the warm-up).
    QVERIFY(std::abs(doc["skip_s"].get<double>() - p.warmup_s) < 0.05);
    const auto sum = (*c)->summaryJson();
    QCOMPARE(sum["phase"].get<std::string>(), std::string("done"));
    QVERIFY(sum["warmup"]["note"].get<std::string>().find("drifts less") != std::string::npos);
  }

  void excursionsAreWarnedOnceEach() {
    CharacterizationOptions o;
    o.warmup_window_s = 5;
    o.duration_s = 100;
    auto c = Characterization::create(o);
    QVERIFY(c);
    (*c)->onDeviceInfo(info(2, 20));
    std::mt19937 rng(1);
    const auto flat = [](double, int) { return 30.0; };
    feed(**c, 2, 20, 0, 12, flat, rng);
    QCOMPARE(int((*c)->progress().phase), int(Phase::Measuring));
    // Board 2 leaves the band, jitters at its edge, comes back, leaves again.
    const auto hot = [](double t, int b) {
      if (b == 0) return 30.0;
      if (t < 20) return 31.5 + 0.3 * std::sin(t * 7);
      if (t < 30) return 30.2;
      return 28.7;
    };
    feed(**c, 2, 20, 12, 40, hot, rng);
    const auto& w = (*c)->warnings();
    QCOMPARE(w.size(), size_t(2));
    QCOMPARE(w[0].board, 2);
    QVERIFY(QString::fromStdString(w[0].text).contains("+-1 degC"));
    QVERIFY(w[1].temp_degC < 29);
    QVERIFY(w[0].t_s > 12 && w[0].t_s < 14);
    QVERIFY(w[1].t_s > 30 && w[1].t_s < 32);
    const auto st = (*c)->temperatureStats();
    QCOMPARE(st[1].settled_degC, 30.0);
    QVERIFY(st[1].max_degC > 31.4 && st[1].min_degC < 28.8);
  }

  void lostFramesAreMissingSamplesAndResumeIsExact() {
    CharacterizationOptions o;
    o.skip_warmup = true;
    o.duration_s = 30;
    o.boards = {2};
    auto a = Characterization::create(o), b = Characterization::create(o);
    QVERIFY(a && b);
    for (auto* c : {a->get(), b->get()}) {
      c->onDeviceInfo(info(3, 50));
      std::mt19937 rng(5);
      feed(
          *c, 3, 50, 0, 40, [](double, int) { return 25.0; }, rng, 10);
    }
    const auto p = (*a)->progress();
    QCOMPARE(int(p.phase), int(Phase::Done));
    QVERIFY2(p.missing_frames > 140 && p.missing_frames < 160,
             qPrintable(QString::number(p.missing_frames)));  // one in ten of 30 s at 50 Hz
    QCOMPARE((*a)->channelNames().front(), std::string("b2.gyr.x"));
    QCOMPARE((*a)->channelNames().size(), size_t(6));
    const auto ja = (*a)->allanJson("in"), jb = (*b)->allanJson("in");
    QCOMPARE(ja.dump(), jb.dump());  // the state is a function of the frames
    QVERIFY(ja["channels"][0]["gaps"].get<uint64_t>() > 140);
    QVERIFY((*a)->memoryBytes() < 2u << 20);
  }

  // The cancellable form: asked before each channel and at the end; false
  // stops the work there and nothing is returned; never asked to stop it is
  // the same document as the plain form.
  void allanJsonCanBeCancelledBetweenChannels() {
    CharacterizationOptions o;
    o.skip_warmup = true;
    o.duration_s = 20;
    auto c = Characterization::create(o);
    QVERIFY(c);
    (*c)->onDeviceInfo(info(2, 50));
    std::mt19937 rng(3);
    feed(
        **c, 2, 50, 0, 25, [](double, int) { return 25.0; }, rng);
    const size_t n = (*c)->curves().size();
    QCOMPARE(n, size_t(12));
    std::vector<std::pair<size_t, size_t>> asked;
    auto stopAt = [&](size_t k) {
      return [&asked, k](size_t done, size_t total) {
        asked.push_back({done, total});
        return done < k;
      };
    };
    QVERIFY(!(*c)->allanJson("in", stopAt(3)));
    QCOMPARE(asked.size(), size_t(4));  // channels 0, 1, 2 analysed, stopped before 3
    QCOMPARE(asked.back(), std::make_pair(size_t(3), n));
    asked.clear();
    QVERIFY(!(*c)->allanJson("in", stopAt(n)));  // the last question, at the end
    QCOMPARE(asked.size(), n + 1);
    asked.clear();
    const auto full = (*c)->allanJson("in", stopAt(n + 1));
    QVERIFY(full);
    QCOMPARE(full->dump(), (*c)->allanJson("in").dump());
  }

  void csvWithoutDeviceInfoOrTemperaturesIsCharacterized() {
    // Issue 18 item 4: an SI CSV (rimu decode --csv) has no DEVICE_INFO and,
    // from a foreign IMU, no temperatures. The board count comes from the
    // frames, the rate from the time stamps, and warm-up detection says it
    // could not run instead of waiting forever.
    CharacterizationOptions o;
    o.duration_s = 20;
    auto c = Characterization::create(o);
    QVERIFY(c);
    std::mt19937 rng(7);
    feed(**c, 2, 50, 0, 30, [](double, int) { return kNaN; }, rng);
    QVERIFY2((*c)->error().empty(), (*c)->error().c_str());
    QVERIFY((*c)->done());
    const auto p = (*c)->progress();
    QVERIFY(std::abs(p.measured_s - 20) < 0.05);
    QCOMPARE((*c)->channelNames().size(), size_t{12});
    const auto sum = (*c)->summaryJson();
    QCOMPARE(sum["rate_hz"].get<double>(), 50.0);
    const std::string note = sum["warmup"]["note"].get<std::string>();
    QVERIFY2(note.rfind("warm-up detection could not run: the recording has no board temperatures "
                        "and no DEVICE_INFO",
                        0) == 0,
             note.c_str());
    const auto doc = (*c)->allanJson("x.csv");
    QCOMPARE(doc["channels"].size(), size_t{12});
    QVERIFY(!doc["channels"][0]["points"].empty());
  }

  void skippedWarmUpStillChecksTheBand() {
    // Issue 17 item 5: with the warm-up skipped the band had no reference,
    // so a 4 degC rise gave "No temperature warnings". The reference is now
    // the first measured second.
    CharacterizationOptions o;
    o.duration_s = 100;
    o.skip_warmup = true;
    auto c = Characterization::create(o);
    QVERIFY(c);
    (*c)->onDeviceInfo(info(1, 20));
    std::mt19937 rng(5);
    feed(**c, 1, 20, 0, 101, [](double t, int) { return 30 + 0.04 * t; }, rng);
    QVERIFY((*c)->done());
    QCOMPARE((*c)->settleNote(), std::string("warm-up skipped"));
    QVERIFY(!(*c)->warnings().empty());
    QCOMPARE((*c)->warnings().front().board, 1);
    QVERIFY(std::abs((*c)->warnings().front().ref_degC - 30.02) < 0.05);
  }

  void motionIsDetectedAndMarksTheParameters() {
    // Issue 17 item 5: a static characterization with bumps says when and
    // how much, the Allan JSON marks the parameters inconsistent.
    CharacterizationOptions o;
    o.duration_s = 300;
    o.skip_warmup = true;
    auto c = Characterization::create(o);
    QVERIFY(c);
    (*c)->onDeviceInfo(info(1, 50));
    std::mt19937 rng(9);
    std::normal_distribution<double> n(0, 1e-3);
    SensorFrame f;
    f.n_boards = 1;
    for (int k = 0; k < 50 * 301; ++k) {
      f.t_s = k / 50.0;
      auto& s = f.boards[0];
      s.status = kGyrFresh | kAccFresh;
      const bool bump = (k / 50) % 40 == 39;  // one second in 40: a knock
      const double a = bump ? 0.2 * std::sin(k * 0.7) : 0.0;
      s.gyr_radps = {n(rng) + a, n(rng), n(rng)};
      s.acc_mps2 = {n(rng), n(rng), 9.81 + n(rng)};
      s.temp_degC = 30;
      (*c)->onSensorFrame(f);
    }
    QVERIFY((*c)->done());
    const auto reps = (*c)->motionReports();
    QCOMPARE(reps.size(), size_t{6});
    QVERIFY(!reps[0].is_static);  // b1.gyr.x
    qInfo("b1.gyr.x: %s", reps[0].text.c_str());
    QVERIFY2(reps[0].moving >= 7 && reps[0].moving <= 16, std::to_string(reps[0].moving).c_str());
    QVERIFY(std::abs(reps[0].first_t_s - 39) < 0.5);
    QVERIFY2(reps[0].text.rfind("not static: ", 0) == 0, reps[0].text.c_str());
    QVERIFY(reps[1].is_static && reps[5].is_static);
    const auto sum = (*c)->summaryJson();
    QCOMPARE(sum["motion"]["static"].get<bool>(), false);
    QCOMPARE(sum["motion"]["channels"][0]["channel"].get<std::string>(), std::string("b1.gyr.x"));
    const auto doc = (*c)->allanJson("x");
    const auto& ch = doc["channels"][0];
    QVERIFY(ch["motion"]["static"] == false);
    QVERIFY(ch["fit"]["warning"].get<std::string>().rfind("not static", 0) == 0);
    QVERIFY(ch["params"]["N"].is_null() || ch["params"]["N"]["inconsistent"] == true);
    QVERIFY(doc["channels"][1]["motion"]["static"] == true);
  }

  void genericImuSamplesAreOneSensor() {
    CharacterizationOptions o;
    o.duration_s = 10;
    o.skip_warmup = true;
    auto c = Characterization::create(o);
    QVERIFY(c);
    std::normal_distribution<double> n(0, 1e-3);
    std::mt19937 rng(3);
    for (int k = 0; k < 1500; ++k) {
      ImuSample s;
      s.t_s = k * 0.01;
      s.index = uint64_t(k);
      s.gyr_radps = {n(rng), n(rng), n(rng)};
      s.acc_mps2 = {n(rng), n(rng), 9.81 + n(rng)};
      (*c)->onImuSample(s);
    }
    QVERIFY2((*c)->error().empty(), (*c)->error().c_str());
    QVERIFY((*c)->done());
    QCOMPARE((*c)->channelNames().front(), std::string("imu.gyr.x"));
    QCOMPARE((*c)->channelNames().size(), size_t{6});
  }

  void deviceChangesStopTheSession() {
    CharacterizationOptions o;
    o.skip_warmup = true;
    auto c = Characterization::create(o);
    QVERIFY(c);
    (*c)->onDeviceInfo(info(6, 125));
    (*c)->onDeviceInfo(info(6, 125));
    QVERIFY((*c)->error().empty());
    (*c)->onDeviceInfo(info(6, 250));
    QVERIFY(QString::fromStdString((*c)->error()).contains("frame rate changed"));
  }
};

QTEST_GUILESS_MAIN(TestCharacterization)
#include "TestCharacterization.moc"
