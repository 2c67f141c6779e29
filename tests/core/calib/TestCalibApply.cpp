// SPDX-License-Identifier: GPL-3.0-or-later
// The calibration file (round trip, strict errors, firmware header), the
// Applier's arithmetic (it inverts the simulator's error model exactly) and
// the end result of issue #10: after calibration the fused accelerometer of a
// static run agrees with the STIM300 within 1 mg (tens of mg before).
#include <QtTest>
#include <cmath>

#include "../fusion/FusionSim.h"
#include "CalibSim.h"
#include "calib/Calibration.h"
#include "calib/Fits.h"
#include "fusion/Comparison.h"
#include "fusion/Fuser.h"

using namespace rimu;

namespace {

calib::Calibration sample() {
  calib::Calibration c;
  c.reference = "stim";
  c.latitude_deg = 40.85;
  c.gravity_mps2 = 9.8024559;
  c.source = "tumble.rimu";
  calib::BoardCal& b = c.board("b1");
  b.acc = calib::AccCal{};
  b.acc->bias_mg = {12.5, -3.25, 30};
  b.acc->scale_ppm = {1200, -800, 2100};
  b.acc->nonorth_mrad = {0.8, -1.2, 0.5};
  b.acc->bias_sigma_mg = {0.01, 0.02, 0.03};
  b.acc->temp_degC = 39;
  b.acc->poses = 22;
  b.acc->residual_mg = 0.02;
  b.gyr = calib::GyrCal{};
  b.gyr->bias_dps = {0.35, -0.2, 0.1};
  b.gyr->scale_ppm = {1500, 20, -300};
  b.gyr->has_scale = true;
  b.gyr->temp_degC = 39;
  b.alignment_mrad = Vec3{2, -1.5, 3};
  b.alignment_residual_mrad = 0.1;
  b.alignment_vectors = 22;
  b.latency_ms = 3.5;
  b.latency_sigma_ms = 0.02;
  b.thermal = calib::ThermalCal{};
  b.thermal->ref_degC = 35;
  b.thermal->order = 2;
  b.thermal->span_degC = 14;
  for (size_t k = 0; k < 3; ++k) {
    b.thermal->acc_mg[k] = {0.1 * double(k + 1), 0.001};
    b.thermal->gyr_dps[k] = {0.002, -1e-5};
  }
  c.board("b2").gyr = calib::GyrCal{};
  return c;
}

}  // namespace

class TestCalibApply : public QObject {
  Q_OBJECT

 private slots:
  void fileRoundTrips() {
    const calib::Calibration c = sample();
    const std::string j = calib::toJson(c);
    auto back = calib::parseCalibration(j);
    QVERIFY2(back.ok(), back.ok() ? "" : back.error().message.c_str());
    QCOMPARE(calib::toJson(*back), j);
    QCOMPARE(back->boards.size(), size_t(2));
    QVERIFY(!back->find("b2")->gyr->has_scale);
    QVERIFY(back->find("b1")->gyr->has_scale);
    QCOMPARE(*back->find("b1")->latency_ms, 3.5);
    const std::string h = calib::toCHeader(c);
    QVERIFY(h.find("#define RIMU_CALIBRATION_BOARDS 2") != std::string::npos);
    QVERIFY(h.find("{\"b1\", {12.5f, -3.25f, 30.0f}") != std::string::npos);  // 30f would not compile
  }

  void fileErrorsNameThePath_data() {
    QTest::addColumn<QString>("json");
    QTest::addColumn<QString>("error");
    QTest::newRow("not json") << "{"
                              << "calibration: invalid JSON";
    QTest::newRow("overflow") << R"json({"version":1e999,"boards":[]})json"
                              << "calibration: invalid JSON";
    QTest::newRow("version") << R"json({"version":4,"boards":[]})json"
                             << "calibration.version: expected 1, 2 or 3, got 4";
    QTest::newRow("references")
        << R"json({"version":3,"references":{"ahrs":{}},"boards":[]})json"
        << "calibration.references.ahrs: unknown key";
    QTest::newRow("stim300 latency")
        << R"json({"version":3,"references":{"stim300":{"latency_ms":70}},"boards":[]})json"
        << "calibration.references.stim300.latency_ms: expected a number in [0, 65.535], got 70";
    QTest::newRow("stim300 missing latency")
        << R"json({"version":3,"references":{"stim300":{"drift_ppm":1}},"boards":[]})json"
        << "calibration.references.stim300.latency_ms: missing";
    QTest::newRow("no boards") << R"json({"version":1})json"
                               << "calibration.boards: missing";
    QTest::newRow("unknown key") << R"json({"version":1,"boards":[{"id":"b1","acc2":{}}]})json"
                                 << "calibration.boards[0].acc2: unknown key";
    QTest::newRow("short vector")
        << R"json({"version":1,"boards":[{"id":"b1","acc":{"bias_mg":[1,2],"scale_ppm":[0,0,0],"nonorth_mrad":[0,0,0]}}]})json"
        << "calibration.boards[0].acc.bias_mg: expected an array of 3 numbers";
    QTest::newRow("missing scale")
        << R"json({"version":1,"boards":[{"id":"b1","acc":{"bias_mg":[1,2,3],"nonorth_mrad":[0,0,0]}}]})json"
        << "calibration.boards[0].acc.scale_ppm: missing";
    QTest::newRow("duplicate") << R"json({"version":1,"boards":[{"id":"b1"},{"id":"b1"}]})json"
                               << "calibration.boards[1].id: duplicate board id \"b1\"";
    QTest::newRow("bad id") << R"json({"version":1,"boards":[{"id":"b 1"}]})json"
                            << "calibration.boards[0].id: expected 1-15 letters";
    QTest::newRow("thermal order")
        << R"json({"version":1,"boards":[{"id":"b1","thermal":{"ref_degC":30,"order":2,"acc_mg":[[1],[2],[3]]}}]})json"
        << "calibration.boards[0].thermal.acc_mg[0]: expected 3 arrays (x, y, z) of 2 coefficients";
    QTest::newRow("range")
        << R"json({"version":1,"boards":[{"id":"b1","latency_ms":5000}]})json"
        << "calibration.boards[0].latency_ms: expected a number in [-1000, 1000]";
  }
  void fileErrorsNameThePath() {
    QFETCH(QString, json);
    QFETCH(QString, error);
    auto r = calib::parseCalibration(json.toStdString());
    QVERIFY(!r.ok());
    QVERIFY2(QString::fromStdString(r.error().message).startsWith(error),
             r.error().message.c_str());
  }

  // y = S T^-1 R^T Exp(m)^T... the simulator's model; apply() must give back
  // the nominal-axes value R_nom^T v_b.
  void applierInvertsTheErrorModel() {
    calib::Calibration c = sample();
    c.board("b1").thermal.reset();
    const calib::BoardCal& b = *c.find("b1");
    const Eigen::Matrix3d Rnom = fusion::faceMounting("+X")->R_bs;
    const Eigen::Vector3d fb(0.3, -9.1, 2.2), wb(0.5, -0.2, 1.1);  // body axes, SI
    const Eigen::Matrix3d Rtrue =
        calib::expRotation(Eigen::Vector3d(2, -1.5, 3) * 1e-3) * Rnom;  // sensor -> body
    Eigen::Matrix3d T;
    T << 1, -0.8e-3, -1.2e-3, 0, 1, -0.5e-3, 0, 0, 1;
    const Eigen::Vector3d fs = Rtrue.transpose() * fb, ws = Rtrue.transpose() * wb;
    const Eigen::Vector3d ua = T.inverse() * fs;
    BoardSample s;
    s.temp_degC = 39;
    for (int k = 0; k < 3; ++k) {
      s.acc_mps2[size_t(k)] =
          (1 + 1e-6 * b.acc->scale_ppm[size_t(k)]) * ua[k] + b.acc->bias_mg[size_t(k)] * 9.80665e-3;
      s.gyr_radps[size_t(k)] = (1 + 1e-6 * b.gyr->scale_ppm[size_t(k)]) * ws[k] +
                               b.gyr->bias_dps[size_t(k)] * 3.14159265358979323846 / 180;
    }
    const calib::BoardCorrection corr = calib::correctionFor(b, Rnom);
    calib::apply(corr, s);
    const Eigen::Vector3d fa = Rnom * Eigen::Vector3d(s.acc_mps2[0], s.acc_mps2[1], s.acc_mps2[2]);
    const Eigen::Vector3d wa =
        Rnom * Eigen::Vector3d(s.gyr_radps[0], s.gyr_radps[1], s.gyr_radps[2]);
    QVERIFY2((fa - fb).norm() < 1e-9, qPrintable(QString::number((fa - fb).norm())));
    QVERIFY((wa - wb).norm() < 1e-12);
    // NaN stays NaN.
    BoardSample n;
    calib::apply(corr, n);
    QVERIFY(std::isnan(n.acc_mps2[0]) && std::isnan(n.gyr_radps[2]));
  }

  void thermalTermIsRelativeToTheCalibrationTemperature() {
    calib::Calibration c = sample();
    calib::BoardCal& b = c.board("b1");
    b.alignment_mrad.reset();
    b.acc->scale_ppm = {};
    b.acc->nonorth_mrad = {};
    const calib::BoardCorrection corr = calib::correctionFor(b, Eigen::Matrix3d::Identity());
    BoardSample s;
    s.acc_mps2 = {b.acc->bias_mg[0] * 9.80665e-3, 0, 0};
    s.gyr_radps = {0, 0, 0};
    s.temp_degC = 39;  // = acc.temp_degC: no thermal change
    BoardSample s2 = s;
    calib::apply(corr, s);
    QVERIFY(std::abs(s.acc_mps2[0]) < 1e-12);
    s2.temp_degC = 41;  // 2 degC warmer: p(41) - p(39) with p = 0.1 dT + 0.001 dT^2, ref 35
    s2.acc_mps2[0] += (0.1 * 6 + 0.001 * 36 - 0.1 * 4 - 0.001 * 16) * 9.80665e-3;
    calib::apply(corr, s2);
    QVERIFY2(std::abs(s2.acc_mps2[0]) < 1e-12, qPrintable(QString::number(s2.acc_mps2[0])));
  }

  // The gyro's own non-orthogonality and alignment (file version 2, from the
  // turntable) invert the simulator's model y = S T^-1 R_true^T w.
  void gyroNonorthAndOwnAlignmentInverted() {
    calib::BoardCal b;
    b.id = "b1";
    b.gyr = calib::GyrCal{};
    b.gyr->bias_dps = {0.3, -0.1, 0.2};
    b.gyr->scale_ppm = {900, -400, 1500};
    b.gyr->has_scale = true;
    b.gyr->nonorth_mrad = Vec3{0.7, -0.4, 1.1};
    b.gyr->alignment_mrad = Vec3{1.5, -2, 0.5};
    b.alignment_mrad = Vec3{9, 9, 9};  // the board's: not the gyro's when it has its own
    const Eigen::Matrix3d Rnom = fusion::faceMounting("-Y")->R_bs;
    const Eigen::Matrix3d Rtrue = calib::expRotation(Eigen::Vector3d(1.5, -2, 0.5) * 1e-3) * Rnom;
    Eigen::Matrix3d T;
    T << 1, -0.7e-3, -0.4e-3, 0, 1, -1.1e-3, 0, 0, 1;
    const Eigen::Vector3d wb(0.5, -0.2, 1.1);
    const Eigen::Vector3d u = T.inverse() * (Rtrue.transpose() * wb);
    BoardSample s;
    for (int k = 0; k < 3; ++k)
      s.gyr_radps[size_t(k)] = (1 + 1e-6 * b.gyr->scale_ppm[size_t(k)]) * u[k] +
                               b.gyr->bias_dps[size_t(k)] * 3.14159265358979323846 / 180;
    calib::apply(calib::correctionFor(b, Rnom), s);
    const Eigen::Vector3d wa = Rnom * Eigen::Vector3d(s.gyr_radps[0], s.gyr_radps[1], s.gyr_radps[2]);
    QVERIFY2((wa - wb).norm() < 1e-12, qPrintable(QString::number((wa - wb).norm())));
    // Version 2 round trip; version 1 files still read.
    calib::Calibration c;
    c.boards.push_back(b);
    auto back = calib::parseCalibration(calib::toJson(c));
    QVERIFY2(back.ok(), back.ok() ? "" : back.error().message.c_str());
    QCOMPARE(*back->boards[0].gyr->nonorth_mrad, *b.gyr->nonorth_mrad);
    QVERIFY(calib::toJson(c).find("\"version\": 3") != std::string::npos);
    QVERIFY(calib::parseCalibration(R"json({"version":1,"boards":[{"id":"b1","latency_ms":2}]})json")
                .ok());
  }

  // The STIM300's own timing (version 3, references.stim300) round-trips and
  // merges; version 2 files are still read.
  void referenceTimingRoundTrips() {
    calib::Calibration c = sample();
    calib::ReferenceTiming t;
    t.latency_ms = 0.25;
    t.latency_std_ms = 0.001;
    t.latency_min_ms = 0.249;
    t.latency_max_ms = 0.251;
    t.drift_ppm = -1.5;
    t.jitter_rms_ms = 0.002;
    t.datagrams = 38875;
    t.gaps = 2;
    c.stim300 = t;
    const std::string j = calib::toJson(c);
    QVERIFY(j.find("\"references\": {") != std::string::npos);
    auto back = calib::parseCalibration(j);
    QVERIFY2(back.ok(), back.ok() ? "" : back.error().message.c_str());
    QVERIFY(back->stim300.has_value());
    QCOMPARE(*back->stim300, t);
    QCOMPARE(calib::toJson(*back), j);
    calib::Calibration other;
    other.merge(*back);
    QCOMPARE(*other.stim300, t);
    QVERIFY(calib::parseCalibration(R"json({"version":2,"boards":[{"id":"b1","latency_ms":2}]})json")
                .ok());
  }

  // The magnetometer alignment (mag_alignment_mrad from rimu calibrate mag)
  // is applied by the Applier built from a mounting: a field sensed through
  // the simulator's R_m = Exp(m) R_bm (improper R_bm of the LSM303AGR
  // included) comes out in the nominal magnetometer axes, R_bm^T m_b.
  void magnetometerAlignmentApplied() {
    const fusion::Mounting mounting = fusion::Mounting::defaultCube(6);
    calib::Calibration c;
    const Eigen::Vector3d mis(4, -2.5, 1.5);  // mrad
    for (const auto& bm : mounting.boards)
      c.board(bm.id).mag_alignment_mrad = Vec3{mis[0], mis[1], mis[2]};
    c.board("b2").mag_alignment_mrad.reset();  // b2: none, its field passes unchanged
    struct Last : FrameSink {
      SensorFrame f;
      void onSensorFrame(const SensorFrame& x) override { f = x; }
    } last;
    calib::Applier ap(c, mounting, &last);
    QCOMPARE(ap.calibratedBoards(), 5);
    const Eigen::Vector3d mb(22.0, 3.5, 38.0);  // body axes, uT
    SensorFrame f;
    f.n_boards = 6;
    for (size_t b = 0; b < 6; ++b) {
      const Eigen::Matrix3d Rm = calib::expRotation(mis * 1e-3) * mounting.boards[b].R_bm;
      const Eigen::Vector3d m = Rm.transpose() * mb;  // R_m^T = R_m^-1, det +-1
      f.boards[b].mag_uT = {m[0], m[1], m[2]};
      f.boards[b].gyr_radps = {0.1, 0.2, 0.3};
      f.boards[b].acc_mps2 = {0, 0, -9.8};
    }
    ap.onSensorFrame(f);
    ap.finish();
    double worst = 0, before = 0;
    for (size_t b = 0; b < 6; ++b) {
      const Vec3& o = last.f.boards[b].mag_uT;
      const Eigen::Vector3d body = mounting.boards[b].R_bm * Eigen::Vector3d(o[0], o[1], o[2]);
      if (b == 1) {
        QCOMPARE(o, f.boards[b].mag_uT);  // untouched
        before = (body - mb).norm();
        continue;
      }
      worst = std::max(worst, (body - mb).norm());
      // Gyro and accelerometer of a board without acc/gyr items pass unchanged.
      QCOMPARE(last.f.boards[b].gyr_radps, f.boards[b].gyr_radps);
    }
    qInfo("field error after applying %.2e uT (uncorrected %.3f uT)", worst, before);
    QVERIFY(worst < 1e-9);
    QVERIFY(before > 0.1);  // 5 mrad of 46 uT: 0.22 uT, what the correction removes
    // The ids/R_nom form has no R_bm: it leaves the field as it is.
    calib::Applier noMag(c, std::vector<std::string>{"b1"}, {mounting.boards[0].R_bs}, &last);
    f.n_boards = 1;
    noMag.onSensorFrame(f);
    QCOMPARE(last.f.boards[0].mag_uT, f.boards[0].mag_uT);
  }

  // A ramp in, the shifted ramp out; other frames keep their place.
  void latencyShiftInterpolates() {
    calib::Calibration c;
    c.board("b1").latency_ms = 12;  // 1.5 frames at 125 Hz: held back
    c.board("b2").latency_ms = -4;  // half a frame: from the past
    struct Log : FrameSink {
      std::vector<SensorFrame> frames;
      std::vector<char> order;
      void onSensorFrame(const SensorFrame& f) override {
        frames.push_back(f);
        order.push_back('F');
      }
      void onStimSample(const StimSample&) override { order.push_back('S'); }
    } log;
    calib::Applier ap(c, std::vector<std::string>{"b1", "b2"},
                      {Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity()}, &log);
    QCOMPARE(ap.delay_s(), 0.012);
    for (int i = 0; i < 50; ++i) {
      SensorFrame f;
      f.t_s = i * 0.008;
      f.n_boards = 2;
      for (size_t b = 0; b < 2; ++b) {
        f.boards[b].gyr_radps = {f.t_s, 2 * f.t_s, 0};
        f.boards[b].acc_mps2 = {0, 0, -f.t_s};
      }
      ap.onSensorFrame(f);
      ap.onStimSample(StimSample{});
    }
    QVERIFY(log.frames.size() < 50);  // held back for b1's 12 ms
    ap.finish();
    QCOMPARE(log.frames.size(), size_t(50));
    for (size_t i = 0; i < log.order.size(); ++i) QCOMPARE(log.order[i], i % 2 ? 'S' : 'F');
    for (size_t i = 1; i + 2 < 50; ++i) {
      const SensorFrame& f = log.frames[i];
      QVERIFY(std::abs(f.boards[0].gyr_radps[0] - (f.t_s + 0.012)) < 1e-12);
      QVERIFY(std::abs(f.boards[0].acc_mps2[2] + (f.t_s + 0.012)) < 1e-12);
      QVERIFY(std::abs(f.boards[1].gyr_radps[1] - 2 * (f.t_s - 0.004)) < 1e-12);
    }
    // The end: no frame after it, the sample stays as it was.
    QCOMPARE(log.frames.back().boards[0].gyr_radps[0], log.frames.back().t_s);
  }

  // A latency of exactly one frame step (8 ms at 125 Hz) lands on the next
  // frame, which is the newest held when the frame is let out: its values,
  // not the unshifted ones.
  void latencyOfWholeFrameStepsTakesThatFrame() {
    calib::Calibration c;
    c.board("b1").latency_ms = 8;
    struct Log : FrameSink {
      std::vector<SensorFrame> frames;
      void onSensorFrame(const SensorFrame& f) override { frames.push_back(f); }
    } log;
    calib::Applier ap(c, std::vector<std::string>{"b1"}, {Eigen::Matrix3d::Identity()}, &log);
    for (int i = 0; i < 20; ++i) {
      SensorFrame f;
      f.t_s = i * 0.008;
      f.n_boards = 1;
      f.boards[0].gyr_radps = {double(i * i), 0, 0};  // not linear: a wrong bracket shows
      ap.onSensorFrame(f);
    }
    ap.finish();
    QCOMPARE(log.frames.size(), size_t(20));
    for (int i = 0; i + 1 < 20; ++i)
      QCOMPARE(log.frames[size_t(i)].boards[0].gyr_radps[0], double((i + 1) * (i + 1)));
    QCOMPARE(log.frames.back().boards[0].gyr_radps[0], 19.0 * 19.0);  // nothing after the end
  }

  // Issue #10 item 5: after applying the fitted latency, the cross-correlation
  // latency of every board is ~0 (3, 11 and 20 ms before).
  void appliedLatencyLeavesNone() {
    sim::SimConfig cfg = sim::defaultConfig();
    cfg.temperature.warmup_amplitude_degC = 0;
    cfg.boards[0].latency_ms = 3;
    cfg.boards[1].latency_ms = 11;
    cfg.boards[3].latency_ms = 20;
    const calib::Recording r = test::record(cfg, "turntable", 0, 5);
    calib::Calibration cal;
    QVERIFY(calib::fitLatency(r, calib::FitOptions{}, cal).ok());
    calib::Recorder rec;
    calib::Applier ap(cal, fusion::Mounting::defaultCube(6), &rec);
    QVERIFY(ap.delay_s() > 0.019);
    QVERIFY(test::simulateInto(cfg, "turntable", 0, 5, ap).ok());
    ap.finish();
    const calib::Recording r2 = rec.take();
    QCOMPARE(r2.frames(), r.frames());
    QVERIFY(r2.has_ref);
    calib::Calibration after;
    auto rep = calib::fitLatency(r2, calib::FitOptions{}, after);
    QVERIFY2(rep.ok(), rep.ok() ? "" : rep.error().message.c_str());
    qInfo("after applying: %s", rep->c_str());
    for (const auto& b : after.boards) {
      QVERIFY(b.latency_ms);
      QVERIFY2(std::abs(*b.latency_ms) < 0.5, b.id.c_str());
    }
  }

  // Issue #10: after calibration the fused accelerometer of a static test
  // differs from the STIM300 by < 1 mg mean on every body axis.
  void fusedAgreesWithStimAfterCalibration() {
    sim::SimConfig cfg = sim::defaultConfig();
    cfg.temperature.warmup_amplitude_degC = 0;  // calibrated and used warm
    for (size_t b = 0; b < cfg.boards.size(); ++b)
      cfg.boards[b].acc.nonorth_mrad = {0.5 * double(b % 3) - 0.4, 0.9 - 0.3 * double(b), 0.6};
    const calib::Recording tumble = test::record(cfg, "tumble", 0, 21);
    auto poses = calib::detectPoses(tumble, calib::StaticParams{});
    QVERIFY(poses.ok());
    calib::Calibration cal;
    calib::FitOptions fo;
    fo.mounting = test::mountingOf(cfg);
    QVERIFY(calib::fitAccel(tumble, *poses, fo, cal).ok());
    QVERIFY(calib::fitAlign(tumble, *poses, fo, cal).ok());
    // Round trip through the file, as a consumer would read it.
    auto fileCal = calib::parseCalibration(calib::toJson(cal));
    QVERIFY(fileCal.ok());

    auto meanDiff = [&](const calib::Calibration* c) {
      const fusion::Mounting m = test::mountingOf(cfg);
      fusion::Comparison cmp(m, fusion::ComparisonOptions{});
      test::FusedCollector col;
      std::vector<FusedSample> fused;
      col.out = &fused;
      col.also = &cmp;
      auto fuser = fusion::Fuser::create(m, test::weightsOf(cfg, test::W::InverseVariance),
                                         fusion::FuserOptions{}, &col);
      test::Tap tap;
      tap.a = fuser->get();
      tap.b = &cmp;
      std::unique_ptr<calib::Applier> ap;
      FrameSink* in = &tap;
      if (c) {
        ap = std::make_unique<calib::Applier>(*c, m, &tap);
        in = ap.get();
      }
      (void)test::simulateInto(cfg, "static", 60, 99, *in);
      (*fuser)->finish();
      Vec3 d{kNaN, kNaN, kNaN};
      for (const auto& r : cmp.reference())
        if (r.sensor == fusion::Sensor::Acc) d[size_t(r.axis)] = r.mean / 9.80665e-3;  // mg
      return d;
    };
    const Vec3 before = meanDiff(nullptr);
    const Vec3 after = meanDiff(&*fileCal);
    qInfo("fused - STIM300 mean (mg): before [%.3f %.3f %.3f], after [%.4f %.4f %.4f]", before[0],
          before[1], before[2], after[0], after[1], after[2]);
    double worstBefore = 0;
    for (size_t k = 0; k < 3; ++k) {
      QVERIFY(std::isfinite(after[k]));
      QVERIFY(std::abs(after[k]) < 1.0);
      worstBefore = std::max(worstBefore, std::abs(before[k]));
    }
    QVERIFY(worstBefore > 5.0);
  }
};

QTEST_GUILESS_MAIN(TestCalibApply)
#include "TestCalibApply.moc"
