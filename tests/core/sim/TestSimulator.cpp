// SPDX-License-Identifier: GPL-3.0-or-later
// The simulator end to end: bytes -> RimuDecoder -> frames; determinism,
// fault isolation and timing, frame counts, physics and sensor conventions.
#include <QTest>

#include "CollectingSink.h"
#include <cmath>
#include <numbers>
#include <vector>

#include "protocol/RimuDecoder.h"
#include "model/Earth.h"
#include "sim/SensorModels.h"
#include "sim/Simulator.h"

using namespace rimu;
using namespace rimu::sim;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

using Collect = rimu::test::CollectingSink;

std::vector<uint8_t> simulate(SimOptions opt, const SimConfig& cfg = defaultConfig()) {
  auto sim = Simulator::create(cfg, opt);
  if (!sim) qFatal("create: %s", sim.error().message.c_str());
  std::vector<uint8_t> out;
  while ((*sim)->run((*sim)->time_s() + 7.3, out)) {
  }
  return out;
}

struct Decoded {
  Collect c;
  DecodeStats stats;
};

Decoded decode(const std::vector<uint8_t>& bytes) {
  Decoded d;
  RimuDecoder dec;
  dec.feed(bytes.data(), bytes.size(), d.c);
  dec.finish(d.c);
  d.stats = dec.stats();
  return d;
}

SimOptions shortRun(double duration_s, std::vector<std::string> faults = {}, uint64_t seed = 1) {
  SimOptions o;
  o.duration_s = duration_s;
  o.seed = seed;
  o.faults = std::move(faults);
  return o;
}

bool sameBoard(const BoardSample& a, const BoardSample& b) {
  auto eq = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  for (int k = 0; k < 3; ++k)
    if (!eq(a.gyr_radps[k], b.gyr_radps[k]) || !eq(a.acc_mps2[k], b.acc_mps2[k]) ||
        !eq(a.mag_uT[k], b.mag_uT[k]))
      return false;
  return eq(a.temp_degC, b.temp_degC) && a.status == b.status;
}

void verifyClean(const Decoded& d) {
  QCOMPARE(d.stats.crc_errors, uint64_t{0});
  QCOMPARE(d.stats.malformed, uint64_t{0});
  QCOMPARE(d.stats.gaps, uint64_t{0});
  QCOMPARE(d.stats.skipped_bytes, uint64_t{0});
  QCOMPARE(d.stats.unknown_packets, uint64_t{0});
  QCOMPARE(d.stats.truncated, uint64_t{0});
}

const double kGyrLsb = 8.75e-3 * kDeg;      // rad/s, +-250 dps (LSM6DSM)
const double kAccLsb = 0.122e-3 * 9.80665;  // m/s^2, +-4 g

}  // namespace

class TestSimulator : public QObject {
  Q_OBJECT
 private slots:
  void staticRunOf120sDecodesToExactly15000Frames() {
    SimOptions opt;  // static, natural duration 120 s, 125 Hz
    auto sim = Simulator::create(defaultConfig(), opt);
    QVERIFY(sim.ok());
    QCOMPARE((*sim)->duration_s(), 120.0);
    int truth_calls = 0;
    double last_t = -1;
    (*sim)->setTruthCallback([&](double t, const Kinematics&) {
      ++truth_calls;
      last_t = t;
    });
    std::vector<uint8_t> bytes;
    QVERIFY((*sim)->run(60, bytes));
    QVERIFY(!(*sim)->run(1e9, bytes));
    QCOMPARE(truth_calls, 15000);
    QCOMPARE(last_t, 119.992);
    const Decoded d = decode(bytes);
    verifyClean(d);
    QCOMPARE(d.c.frames.size(), size_t{15000});
    QCOMPARE(d.stats.frames >= 15000u, true);
    QCOMPARE(d.c.stims.size(), size_t{15000});
    QCOMPARE(d.c.ahrs.size(), size_t{6000});  // 50 Hz
    QCOMPARE(d.c.infos.size(), size_t{120});  // at start and every second
    for (size_t i = 0; i < d.c.frames.size(); ++i) {
      QCOMPARE(d.c.frames[i].t_us, uint64_t{8000} * i);
      QCOMPARE(d.c.frames[i].n_boards, 6);
    }
    const DeviceInfo& info = d.c.infos.front();
    QCOMPARE(info.boards.size(), size_t{6});
    QCOMPARE(info.rate_hz, 125.0);
    QCOMPARE(info.flags,
             uint32_t{RIMU_INFO_HAS_STIM300 | RIMU_INFO_HAS_AHRS | RIMU_INFO_STREAMING});
    QCOMPARE(info.boards[0].gyr_mdps_per_lsb, 8.75);
    QCOMPARE(info.boards[0].face, int{RIMU_FACE_PX});
    QCOMPARE(info.boards[5].serial, std::string("SIM-B6"));
    QCOMPARE(info.stim_acc_range_g, 10);
    QCOMPARE(info.ahrs_rate_hz, 50.0);
    QCOMPARE(info.fw_major, 1);
    QCOMPARE(info.device_serial, std::string("SIM-0001"));
    // STIM300 counter advances by 2000 / 125 = 16 per frame; latency 250 us.
    for (size_t i = 1; i < 100; ++i)
      QCOMPARE(uint8_t(d.c.stims[i].counter - d.c.stims[i - 1].counter), uint8_t{16});
    QCOMPARE(d.c.stims[0].latency_s, 250e-6);
  }

  void sameSeedSameBytesOtherSeedOtherBytes() {
    const auto a = simulate(shortRun(5));
    const auto b = simulate(shortRun(5));
    const auto c = simulate(shortRun(5, {}, 2));
    QVERIFY(!a.empty());
    QVERIFY(a == b);
    QVERIFY(a != c);
    // chunking of run() does not matter
    auto sim = Simulator::create(defaultConfig(), shortRun(5));
    std::vector<uint8_t> d;
    QVERIFY((*sim)->run(0.0001, d));
    QVERIFY((*sim)->run(2.5, d));
    QVERIFY(!(*sim)->run(100, d));
    QVERIFY(d == a);
  }

  void faultOnOneBoardLeavesTheOthersIdentical() {
    const Decoded clean = decode(simulate(shortRun(10)));
    const Decoded faulty =
        decode(simulate(shortRun(10, {"b3.gyr.z:stuck@2", "b3.acc:noise@1:5", "b3:dropout@7+1",
                                      "b3.mag.x:bias-step@3:20"})));
    QCOMPARE(faulty.c.frames.size(), clean.c.frames.size());
    int b3_differs = 0;
    for (size_t i = 0; i < clean.c.frames.size(); ++i) {
      for (int b = 0; b < 6; ++b) {
        if (b == 2) continue;
        QVERIFY2(sameBoard(clean.c.frames[i].boards[b], faulty.c.frames[i].boards[b]),
                 qPrintable(QString("frame %1 board %2").arg(i).arg(b + 1)));
      }
      b3_differs += !sameBoard(clean.c.frames[i].boards[2], faulty.c.frames[i].boards[2]);
    }
    QVERIFY(b3_differs > 1000);
    // the references too
    for (size_t i = 0; i < clean.c.stims.size(); ++i)
      QCOMPARE(faulty.c.stims[i].gyr, clean.c.stims[i].gyr);
    // after the dropout (t >= 8) b3's gyro x/y are the fault-free values again
    for (size_t i = 1000; i < 1250; ++i) {
      QCOMPARE(faulty.c.frames[i].boards[2].gyr_radps[0], clean.c.frames[i].boards[2].gyr_radps[0]);
      QCOMPARE(faulty.c.frames[i].boards[2].gyr_radps[1], clean.c.frames[i].boards[2].gyr_radps[1]);
    }
  }

  void stuckHoldsTheValueFromItsStart() {
    const Decoded clean = decode(simulate(shortRun(4)));
    const Decoded f = decode(simulate(shortRun(4, {"b3.gyr.z:stuck@2"})));
    const size_t k0 = 250;  // t = 2.000 s
    for (size_t i = 0; i < k0; ++i)
      QCOMPARE(f.c.frames[i].boards[2].gyr_radps[2], clean.c.frames[i].boards[2].gyr_radps[2]);
    const double held = clean.c.frames[k0].boards[2].gyr_radps[2];
    int differs_clean = 0;
    for (size_t i = k0; i < f.c.frames.size(); ++i) {
      QCOMPARE(f.c.frames[i].boards[2].gyr_radps[2], held);
      differs_clean += clean.c.frames[i].boards[2].gyr_radps[2] != held;
      QCOMPARE(f.c.frames[i].boards[2].gyr_radps[0], clean.c.frames[i].boards[2].gyr_radps[0]);
    }
    QVERIFY(differs_clean > 200);
  }

  void biasStepAddsItsValueFromItsStart() {
    const Decoded clean = decode(simulate(shortRun(5)));
    const Decoded f = decode(simulate(shortRun(5, {"b2.acc.x:bias-step@3:50"})));  // 50 mg
    for (size_t i = 0; i < f.c.frames.size(); ++i) {
      const double d =
          f.c.frames[i].boards[1].acc_mps2[0] - clean.c.frames[i].boards[1].acc_mps2[0];
      if (i < 375) {
        QCOMPARE(d, 0.0);
      } else {
        QVERIFY2(std::abs(d - 50e-3 * 9.80665) <= 1.01 * kAccLsb, qPrintable(QString::number(d)));
      }
      QCOMPARE(f.c.frames[i].boards[1].acc_mps2[1], clean.c.frames[i].boards[1].acc_mps2[1]);
    }
  }

  void spikeLastsOneFrameOrItsDuration() {
    const Decoded clean = decode(simulate(shortRun(4)));
    const Decoded f =
        decode(simulate(shortRun(4, {"b1.gyr.y:spike@1:50", "b1.gyr.x:spike@2+0.1:20"})));
    std::vector<size_t> hit_y, hit_x;
    for (size_t i = 0; i < f.c.frames.size(); ++i) {
      const double dy =
          f.c.frames[i].boards[0].gyr_radps[1] - clean.c.frames[i].boards[0].gyr_radps[1];
      const double dx =
          f.c.frames[i].boards[0].gyr_radps[0] - clean.c.frames[i].boards[0].gyr_radps[0];
      if (dy != 0) {
        hit_y.push_back(i);
        QVERIFY(std::abs(dy - 50 * kDeg) <= 1.01 * kGyrLsb);
      }
      if (dx != 0) {
        hit_x.push_back(i);
        QVERIFY(std::abs(dx - 20 * kDeg) <= 1.01 * kGyrLsb);
      }
    }
    QCOMPARE(hit_y, std::vector<size_t>{125});
    QCOMPARE(hit_x.size(), size_t{13});  // frames 2.000 .. 2.096 s
    QCOMPARE(hit_x.front(), size_t{250});
  }

  void dropoutSetsTheErrorBitForItsDuration() {
    const Decoded clean = decode(simulate(shortRun(4)));
    const Decoded f = decode(simulate(shortRun(4, {"b4:dropout@1+1"})));
    verifyClean(f);
    int errors = 0;
    for (size_t i = 0; i < f.c.frames.size(); ++i) {
      const BoardSample& b = f.c.frames[i].boards[3];
      const bool in = i >= 125 && i < 250;
      QCOMPARE(b.has(kBoardError), in);
      errors += b.has(kBoardError);
      if (in) {
        QVERIFY(!b.has(kGyrFresh) && !b.has(kAccFresh) && !b.has(kMagFresh));
      } else {
        QVERIFY(sameBoard(b, clean.c.frames[i].boards[3]));
      }
    }
    QCOMPARE(errors, 125);
    // without a duration: to the end
    const Decoded g = decode(simulate(shortRun(2, {"b4:dropout@1.5"})));
    QVERIFY(g.c.frames.back().boards[3].has(kBoardError));
  }

  void noiseFaultMultipliesTheWhiteNoise() {
    const Decoded clean = decode(simulate(shortRun(12)));
    const Decoded f = decode(simulate(shortRun(12, {"b5.acc.z:noise@2:10"})));
    // b5 acc z: VRW 0.041 m/s/sqrt(h) -> sigma per sample = 0.041/60 sqrt(125)
    const double sigma = 0.041 / 60 * std::sqrt(125.0);
    double s2 = 0;
    int n = 0;
    for (size_t i = 0; i < f.c.frames.size(); ++i) {
      const double d =
          f.c.frames[i].boards[4].acc_mps2[2] - clean.c.frames[i].boards[4].acc_mps2[2];
      if (i < 250) {
        QCOMPARE(d, 0.0);
      } else {
        s2 += d * d;
        ++n;
      }
    }
    const double ratio = std::sqrt(s2 / n) / (9 * sigma);  // (10 - 1) x the white part
    QVERIFY2(std::abs(ratio - 1) < 0.08, qPrintable(QString::number(ratio)));
  }

  void saturationClipsAndFlags() {
    const Decoded f = decode(simulate(shortRun(2, {"b1.gyr.x:bias-step@1:400"})));
    QVERIFY(!f.c.frames[100].boards[0].has(kGyrClip));
    const BoardSample& b = f.c.frames[200].boards[0];
    QVERIFY(b.has(kGyrClip));
    QCOMPARE(b.gyr_radps[0], 32767 * kGyrLsb);
  }

  void staticLevelsFollowTheConventions() {
    // Static, level, heading north: f_b = (0, 0, -g), w = C_bn w_ie.
    SimConfig cfg = defaultConfig();
    const Decoded d = decode(simulate(shortRun(20), cfg));
    rimu::model::EarthModel e;
    const double g = e.gravity_mps2();
    const Eigen::Vector3d f_b(0, 0, -g), w_b = e.earthRate_n(), m_b = e.magneticField_n_uT();
    for (int b = 0; b < 6; ++b) {
      const BoardConfig& bc = cfg.boards[static_cast<size_t>(b)];
      const Eigen::Matrix3d R = toEigen(bc.rotation);
      const Eigen::Matrix3d Rm = toEigen(bc.mag_rotation);
      const Eigen::Vector3d fs = R.transpose() * f_b, ms = Rm.transpose() * m_b;
      Eigen::Vector3d acc = Eigen::Vector3d::Zero(), gyr = Eigen::Vector3d::Zero(),
                      mag = Eigen::Vector3d::Zero();
      for (const auto& fr : d.c.frames)
        for (int k = 0; k < 3; ++k) {
          acc[k] += fr.boards[b].acc_mps2[k] / double(d.c.frames.size());
          gyr[k] += fr.boards[b].gyr_radps[k] / double(d.c.frames.size());
          mag[k] += fr.boards[b].mag_uT[k] / double(d.c.frames.size());
        }
      for (int k = 0; k < 3; ++k) {
        // bias (at ~31.5 degC: warm-up) within 8 mg (misalignment, scale, temperature drift)
        const double want_acc = fs[k] + bc.acc.bias[k] * 1e-3 * 9.80665;
        QVERIFY2(std::abs(acc[k] - want_acc) < 8e-3 * 9.80665,
                 qPrintable(
                     QString("b%1 acc %2: %3 vs %4").arg(b + 1).arg(k).arg(acc[k]).arg(want_acc)));
        const double want_gyr = (R.transpose() * w_b)[k] + bc.gyr.bias[k] * kDeg;
        QVERIFY2(std::abs(gyr[k] - want_gyr) < 0.03 * kDeg,
                 qPrintable(
                     QString("b%1 gyr %2: %3 vs %4").arg(b + 1).arg(k).arg(gyr[k]).arg(want_gyr)));
        QVERIFY2(
            std::abs(mag[k] - ms[k]) < 0.5,
            qPrintable(QString("b%1 mag %2: %3 vs %4").arg(b + 1).arg(k).arg(mag[k]).arg(ms[k])));
      }
    }
    // Temperatures: 25 + offset - 8 exp(-t/300) with the LSB of 1/256 degC.
    const double t0 = 25 + cfg.boards[0].temp.offset_degC - 8;
    QVERIFY(std::abs(d.c.frames[0].boards[0].temp_degC - t0) < 0.1);
    // The STIM300 sees the Earth rate (11.38 deg/h north, -9.84 down at 40.85 deg).
    Eigen::Vector3d sg = Eigen::Vector3d::Zero(), sa = Eigen::Vector3d::Zero();
    for (const auto& s : d.c.stims)
      for (int k = 0; k < 3; ++k) {
        sg[k] += s.gyr[k] / double(d.c.stims.size());
        sa[k] += s.acc[k] / double(d.c.stims.size());
      }
    const double dph = kDeg / 3600;
    QVERIFY2(std::abs(sg[0] / dph - 11.38) < 5, qPrintable(QString::number(sg[0] / dph)));
    QVERIFY2(std::abs(sg[2] / dph + 9.84) < 5, qPrintable(QString::number(sg[2] / dph)));
    QVERIFY(std::abs(sa[2] + g) < 2e-3 * 9.80665);
    // AHRS: level, heading 0 plus its constant errors (0.3, 0.1, -0.1 deg).
    QVERIFY(std::abs(d.c.ahrs[10].heading_deg - 0.3) < 0.3);
    QVERIFY(std::abs(d.c.ahrs[10].pitch_deg - 0.1) < 0.1);
    QCOMPARE(d.c.ahrs[10].status, uint8_t{3});
  }

  void freshBitsFollowTheSensorRates() {
    const Decoded d = decode(simulate(shortRun(2)));
    int mag = 0, temp = 0;
    for (size_t i = 0; i < 125; ++i) {
      const BoardSample& b = d.c.frames[i].boards[0];
      QVERIFY(b.has(kGyrFresh) && b.has(kAccFresh));
      mag += b.has(kMagFresh);
      temp += b.has(kTempFresh);
    }
    QCOMPARE(mag, 100);
    QCOMPARE(temp, 52);
  }

  void streamingOffSendsOnlyDeviceInfo() {
    auto sim = Simulator::create(defaultConfig(), shortRun(3.5));
    QVERIFY(sim.ok());
    (*sim)->setStreaming(false);
    std::vector<uint8_t> out;
    (*sim)->run(100, out);
    const Decoded d = decode(out);
    QCOMPARE(d.c.frames.size(), size_t{0});
    QCOMPARE(d.c.infos.size(), size_t{4});
    QCOMPARE(d.c.infos[0].flags & RIMU_INFO_STREAMING, uint32_t{0});
  }

  void setRateChangesTheFrameSpacing() {
    auto sim = Simulator::create(defaultConfig(), shortRun(2));
    std::vector<uint8_t> out;
    (*sim)->run(1.0, out);
    QVERIFY(!(*sim)->setRate(5).ok());
    QCOMPARE((*sim)->setRate(5).error().message, std::string("rate: expected 10..1000 Hz, got 5"));
    QVERIFY((*sim)->setRate(250).ok());
    QCOMPARE((*sim)->rate_hz(), 250.0);
    (*sim)->appendAck(RIMU_CMD_SET_RATE, 77, RIMU_ACK_OK, nullptr, 0, out);
    (*sim)->run(100, out);
    const Decoded d = decode(out);
    verifyClean(d);
    QCOMPARE(d.c.frames.size(), size_t{125 + 250});
    QCOMPARE(d.c.frames[125].t_us, uint64_t{1000000});
    QCOMPARE(d.c.frames[126].t_us, uint64_t{1004000});
    QCOMPARE(d.c.acks.size(), size_t{1});
    QCOMPARE(d.c.acks[0].cmd_seq, uint32_t{77});
  }

  void createRefusesBadOptions() {
    SimOptions o;
    o.faults = {"b9.gyr.x:stuck@1"};
    auto r = Simulator::create(defaultConfig(), o);
    QVERIFY(!r.ok());
    QVERIFY(r.error().message.find("unknown board \"b9\"") != std::string::npos);
    SimOptions p;
    p.profile = "wobble";
    QVERIFY(!Simulator::create(defaultConfig(), p).ok());
    SimOptions q;
    q.rate_hz = 5000;
    QCOMPARE(Simulator::create(defaultConfig(), q).error().message,
             std::string("rate: expected 10..1000 Hz, got 5000"));
    SimConfig bad = defaultConfig();
    bad.boards[1].id = "b1";
    QCOMPARE(Simulator::create(bad, SimOptions{}).error().message,
             std::string("boards[1].id: duplicate board id \"b1\""));
  }
};

QTEST_APPLESS_MAIN(TestSimulator)
#include "TestSimulator.moc"
