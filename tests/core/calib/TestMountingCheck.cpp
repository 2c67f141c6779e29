// SPDX-License-Identifier: GPL-3.0-or-later
// The mounting / axis-sign check (core/calib/MountingCheck): the simulated
// cube on the turntable profile (turns about body x, then y, then z), right
// mounting passes; a board turned on its face, an inverted axis, swapped
// axes, a magnetometer without the SensorTile swap and a tilted board are
// each named; wrong turns are refused with the reason.
#include <Eigen/LU>
#include <QTest>
#include <functional>

#include "calib/MountingCheck.h"
#include "SimFeed.h"

using namespace rimu;
using namespace rimu::calib;

namespace {

using Modifier = std::function<void(SensorFrame&)>;

struct Run {
  MountingCheck check;
  std::vector<std::string> messages;
};

// The turntable profile (core/sim/Motion.h) through the decoder into the
// check, each frame optionally changed first (a wiring error the simulator's
// det +1 rotations cannot express).
void runTurntable(Run& run, const sim::SimConfig& cfg, const Modifier& mod = {}) {
  struct Sink : FrameSink {
    Run* run;
    const Modifier* mod;
    std::string last;
    void onDeviceInfo(const DeviceInfo& i) override { run->check.onDeviceInfo(i); }
    void onSensorFrame(const SensorFrame& f) override {
      SensorFrame g = f;
      if (*mod) (*mod)(g);
      run->check.onSensorFrame(g);
      if (run->check.message() != last) {
        last = run->check.message();
        run->messages.push_back(last);
      }
    }
  } sink;
  sink.run = &run;
  sink.mod = &mod;
  const Status st = test::feedSimulation(cfg, "turntable", sink, [&run] {
    return run.check.state() == MountingCheck::State::Finished;
  });
  QVERIFY2(st, st ? "" : st.error().message.c_str());
}

const BoardVerdict& board(const Run& r, const char* id) {
  for (const auto& v : r.check.verdicts())
    if (v.id == id) return v;
  static BoardVerdict none;
  return none;
}

QString str(const std::string& s) { return QString::fromStdString(s); }

}  // namespace

class TestMountingCheck : public QObject {
  Q_OBJECT
 private slots:
  void patternsAreNamedInTheSensorsAxes() {
    QCOMPARE(signedPermutations().size(), size_t(48));
    QVERIFY(signedPermutations()[0].isIdentity());
    QCOMPARE(str(describeAxisPattern(Eigen::Matrix3d::Identity())), QString("OK"));
    QCOMPARE(str(describeAxisPattern(Eigen::Vector3d(1, -1, 1).asDiagonal().toDenseMatrix())),
             QString("axis y inverted"));
    QCOMPARE(str(describeAxisPattern(Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix())),
             QString("turned 180 deg about z"));
    Eigen::Matrix3d swap;
    swap << 0, 1, 0, 1, 0, 0, 0, 0, 1;
    QCOMPARE(str(describeAxisPattern(swap)), QString("x/y swapped"));
    Eigen::Matrix3d rz;  // +90 deg about z: expected x = -sensor y
    rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;
    QCOMPARE(str(describeAxisPattern(rz)), QString("turned 90 deg about +z"));
    Eigen::Matrix3d odd;  // a swap with an inversion
    odd << 0, -1, 0, -1, 0, 0, 0, 0, 1;
    QCOMPARE(str(describeAxisPattern(odd)), QString("axes read as (-y, -x, z)"));
  }

  void matchNeedsEnoughDirections() {
    const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    // One vector along x: the y and z signs are free, so not unique, but OK.
    auto v = matchAxisPattern(R, {{1, 0, 0}}, {{1, 0, 0}}, 10);
    QVERIFY(v.checked);
    QVERIFY(v.ok);
    QVERIFY(!v.unique);
    QVERIFY(str(v.text).contains("not fully determined"));
    // Three directions pin the pattern: y inverted.
    v = matchAxisPattern(R, {{1, 0, 0}, {0, -1, 0}, {0, 0, 1}}, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                         10);
    QVERIFY(v.unique);
    QVERIFY(!v.ok);
    QCOMPARE(str(v.text), QString("axis y inverted"));
    QVERIFY(v.measured.isApprox(Eigen::Vector3d(1, -1, 1).asDiagonal().toDenseMatrix(), 1e-9));
    v = matchAxisPattern(R, {}, {}, 10);
    QVERIFY(!v.checked);
  }

  void rightMountingPasses() {
    Run r;
    runTurntable(r, sim::defaultConfig());
    QCOMPARE(int(r.check.state()), int(MountingCheck::State::Finished));
    QCOMPARE(r.check.found(), 3);
    for (int k = 0; k < 3; ++k) {
      QVERIFY(r.check.have(k));
      const MountingStep& s = r.check.stepAbout(k);
      QCOMPARE(s.axis, k);
      // The first plateau of each axis: +10 deg/s for 10 s plus the ramps.
      QVERIFY2(std::abs(s.angle_deg - 110) < 5,
               qPrintable(QString("step %1: %2 deg").arg(k).arg(s.angle_deg)));
    }
    // Between the axes the turntable turns back and on at other rates: those
    // turns are reported and ignored.
    bool ignored = false;
    for (const auto& m : r.messages)
      if (m.find("about -X ignored: turn about +Y or +Z (right hand") != std::string::npos)
        ignored = true;
    QVERIFY(ignored);
    QCOMPARE(r.check.verdicts().size(), size_t(6));
    for (const auto& v : r.check.verdicts()) {
      QVERIFY2(v.ok(), (v.id + ": " + v.summary()).c_str());
      QCOMPARE(str(v.summary()), QString("OK"));
      QVERIFY(v.gyr.unique && v.acc.unique && v.mag.unique);
      QVERIFY(v.gyr.measured.isApprox(v.gyr.expected, 0.05));
      QVERIFY(v.mag.measured.determinant() < 0);  // the LSM303AGR swap
    }
  }

  void boardTurnedOnItsFaceIsNamed() {
    // b3 (+Y face) mounted turned 180 deg about its own z; DEVICE_INFO still
    // says +Y. The simulator expresses it as a rotation (det +1).
    const sim::SimConfig cfg = test::turnedBoardConfig(2);
    Eigen::Matrix3d Rt;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Rt(i, j) = cfg.boards[2].rotation[size_t(i)][size_t(j)];
    Run r;
    runTurntable(r, cfg);
    QCOMPARE(int(r.check.state()), int(MountingCheck::State::Finished));
    const BoardVerdict& b3 = board(r, "b3");
    QVERIFY(!b3.ok());
    QCOMPARE(str(b3.gyr.text), QString("turned 180 deg about z"));
    QCOMPARE(str(b3.acc.text), QString("turned 180 deg about z"));
    QVERIFY(b3.gyr.measured.isApprox(Rt, 0.05));
    QVERIFY(str(b3.summary()).startsWith("gyro, accelerometer: turned 180 deg about z"));
    QCOMPARE(str(b3.mag.text),
             QString("magnetometer axes not the LSM303AGR's expected mapping: turned 180 deg "
                     "about z"));
    for (const char* id : {"b1", "b2", "b4", "b5", "b6"})
      QVERIFY2(board(r, id).ok(), (std::string(id) + ": " + board(r, id).summary()).c_str());
  }

  void invertedAxisIsNamed() {
    Run r;
    runTurntable(r, sim::defaultConfig(), [](SensorFrame& f) {
      f.boards[1].gyr_radps[1] = -f.boards[1].gyr_radps[1];
      f.boards[1].acc_mps2[1] = -f.boards[1].acc_mps2[1];
    });
    const BoardVerdict& b2 = board(r, "b2");
    QCOMPARE(str(b2.gyr.text), QString("axis y inverted"));
    QCOMPARE(str(b2.acc.text), QString("axis y inverted"));
    QVERIFY(b2.mag.ok);
    QVERIFY(b2.gyr.measured.determinant() < 0);
    QVERIFY(board(r, "b1").ok());
  }

  void swappedAxesAreNamed() {
    Run r;
    // Only b5's gyro: its accelerometer stays right.
    runTurntable(r, sim::defaultConfig(),
                 [](SensorFrame& f) { std::swap(f.boards[4].gyr_radps[0], f.boards[4].gyr_radps[1]); });
    const BoardVerdict& b5 = board(r, "b5");
    QCOMPARE(str(b5.gyr.text), QString("x/y swapped"));
    QVERIFY(b5.acc.ok);
    QCOMPARE(str(b5.summary()), QString("gyro: x/y swapped"));
  }

  void magnetometerWithoutTheSwapIsNamed() {
    Run r;
    // Firmware that forgot the LSM303AGR's axes: b6 sends its magnetometer in
    // the LSM6DSM's axes.
    runTurntable(r, sim::defaultConfig(),
                 [](SensorFrame& f) { std::swap(f.boards[5].mag_uT[0], f.boards[5].mag_uT[1]); });
    const BoardVerdict& b6 = board(r, "b6");
    QVERIFY(b6.gyr.ok && b6.acc.ok);
    QVERIFY(!b6.mag.ok);
    QCOMPARE(str(b6.mag.text),
             QString("magnetometer axes not the LSM303AGR's expected mapping: x/y swapped"));
  }

  void tiltedBoardMatchesNoPattern() {
    // b4's gyro and accelerometer tilted by 30 deg about its x: no signed
    // permutation fits.
    const Eigen::Matrix3d T = Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
    Run r;
    runTurntable(r, sim::defaultConfig(), [&T](SensorFrame& f) {
      for (Vec3* v : {&f.boards[3].gyr_radps, &f.boards[3].acc_mps2}) {
        const Eigen::Vector3d x = T * Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
        *v = {x[0], x[1], x[2]};
      }
    });
    const BoardVerdict& b4 = board(r, "b4");
    QVERIFY(!b4.ok());
    QVERIFY2(str(b4.gyr.text).startsWith("matches no axis pattern"), b4.gyr.text.c_str());
    QVERIFY(b4.gyr.residual_deg > 20);
  }

  void wrongTurnsAreRefused() {
    MountingCheck c;
    c.setMounting(fusion::Mounting::defaultCube(1));
    const fusion::BoardMounting& m = c.mounting().boards[0];
    SensorFrame f;
    f.n_boards = 1;
    f.boards[0].status = kMagFresh;
    double t = 0;
    auto feed = [&](const Eigen::Vector3d& w_b_dps, double seconds) {
      const Eigen::Vector3d w_s = m.R_bs.transpose() * w_b_dps * (M_PI / 180);
      for (int i = 0; i < int(seconds * 125); ++i) {
        f.t_s = t += 0.008;
        for (int k = 0; k < 3; ++k) {
          f.boards[0].gyr_radps[size_t(k)] = w_s[k];
          f.boards[0].acc_mps2[size_t(k)] = k == 2 ? -9.81 : 0.0;
          f.boards[0].mag_uT[size_t(k)] = 20.0 + k;
        }
        c.onSensorFrame(f);
      }
    };
    QCOMPARE(int(c.state()), int(MountingCheck::State::NoData));
    feed({0, 0, 0}, 2);
    QCOMPARE(int(c.state()), int(MountingCheck::State::Ready));
    QCOMPARE(str(c.wanted()), QString("+X, +Y or +Z"));
    // Any order: 90 deg about +Z first is kept for +Z.
    feed({0, 0, 45}, 2);
    QCOMPARE(int(c.state()), int(MountingCheck::State::Turning));
    feed({0, 0, 0}, 2);
    QCOMPARE(str(c.message()), QString("turn about +Z: 90 deg (1 of 3)"));
    QVERIFY(c.have(2) && !c.have(0) && !c.have(1));
    QCOMPARE(c.found(), 1);
    feed({-45, 0, 0}, 2);  // the wrong way
    feed({0, 0, 0}, 2);
    QCOMPARE(str(c.message()),
             QString("turn of 90 deg about -X ignored: turn about +X or +Y (right hand, positive)"));
    feed({15, 0, 0}, 2);  // too small
    feed({0, 0, 0}, 2);
    QCOMPARE(str(c.message()), QString("turn of 30 deg ignored: turn at least 45 deg about +X or +Y"));
    feed({45, 0, 0}, 2);
    feed({0, 0, 0}, 2);
    QCOMPARE(c.found(), 2);
    QCOMPARE(str(c.message()), QString("turn about +X: 90 deg (2 of 3)"));
    QCOMPARE(c.stepAbout(0).axis, 0);
    QVERIFY(std::abs(c.stepAbout(0).angle_deg - 90) < 1);
    feed({0, 0, 45}, 2);  // +Z again: already done
    feed({0, 0, 0}, 2);
    QCOMPARE(str(c.message()), QString("turn of 90 deg about +Z ignored: +Z is done, turn about +Y"));
    // A gap in the device time interrupts a turn.
    feed({0, 45, 0}, 1);
    t += 2;
    feed({0, 0, 0}, 2);
    QCOMPARE(c.found(), 2);
    QVERIFY(!c.have(1));
    feed({0, 45, 0}, 2);
    feed({0, 0, 0}, 2);
    QCOMPARE(c.found(), 3);
    QCOMPARE(int(c.state()), int(MountingCheck::State::Finished));
    QCOMPARE(c.verdicts().size(), size_t(1));
  }
};

QTEST_GUILESS_MAIN(TestMountingCheck)
#include "TestMountingCheck.moc"
