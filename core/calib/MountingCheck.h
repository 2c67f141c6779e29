// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Mounting / axis-sign check of a cube (the station's wizard, issue #8 item 7).
//
// The user turns the cube about body +X, +Y and +Z (right hand, positive;
// docs/fusion.md body frame: x forward, y right, z down), resting still
// before and after each turn, in any order: the check finds each turn in the
// stream by itself (a turntable that starts turning before the user has
// read the instructions still counts). For every turn the check integrates
// each board's gyro (bias from the rest before), and keeps each board's mean
// accelerometer and magnetometer over the rests before and after.
//
// References are the consensus of the boards, so one wrong board cannot
// move them: the rotation of a step is the component-wise median over the
// boards of R_bs * (integrated gyro rotation vector); gravity per rest is the
// median of R_bs * mean acc; the field change of a step is the median of
// R_bm * (mean mag after - before), a difference so that every board's hard
// iron cancels. A step counts when that rotation is at least min_angle_deg and
// its axis is within max_axis_error_deg of body +X, +Y or +Z not found yet;
// the first such turn about each axis is kept, any other rotation is
// reported (e.g. "about -Y", or an axis already done) and ignored.
//
// Once all three axes have their turn every sensor of every board is matched against the 48
// signed permutations P of its axes: the sensor is read as R_expected * P,
// and the pattern with the smallest worst-vector angle wins. P = I within
// match_tolerance_deg is "OK"; otherwise P is named in the sensor's own axes
// ("axis y inverted", "x/y swapped", "turned 180 deg about z"), and for the
// magnetometer prefixed with "magnetometer axes not the LSM303AGR's expected
// mapping" (the SensorTile's LSM303AGR axes differ from the LSM6DSM's,
// hardware.md 2.4, Mounting.h). The measured rotation (orthogonal Procrustes,
// reflections allowed: a sign error is a reflection) is reported as well.
//
// Single-threaded (the station wraps it in a mutex); no Qt.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "fusion/Mounting.h"
#include "protocol/Frames.h"

namespace rimu::calib {

struct MountingCheckParams {
  double rest_rate_dps = 3.0;       // median board |w| below this: still
  double motion_rate_dps = 6.0;     // above this: a turn has started (the turntable: 10)
  double rest_hold_s = 1.0;         // still this long ends a turn
  double min_angle_deg = 45.0;      // a step needs a turn at least this large
  double max_axis_error_deg = 30.0; // turn axis within this of the asked axis
  double match_tolerance_deg = 15.0;  // every vector of a pattern within this
  double min_field_change_uT = 5.0;   // smaller field changes say nothing
};

struct SensorVerdict {
  bool checked = false;  // enough data to say anything
  bool ok = false;
  std::string text;      // "OK", "axis y inverted", ... or why it was not checked
  Eigen::Matrix3d expected = Eigen::Matrix3d::Identity();  // from the mounting
  Eigen::Matrix3d measured = Eigen::Matrix3d::Identity();  // sensor -> body, from the data
  Eigen::Matrix3d pattern = Eigen::Matrix3d::Identity();   // P: measured ~ expected * P
  double residual_deg = 0;  // worst vector angle of the best pattern
  bool unique = true;       // no other pattern fits within the tolerance
};

struct BoardVerdict {
  std::string id;  // "b1" ...
  SensorVerdict gyr, acc, mag;
  bool ok() const { return gyr.ok && acc.ok && (mag.ok || !mag.checked); }
  // "OK" or the problems, e.g. "gyro, accelerometer: axis y inverted".
  std::string summary() const;
};

struct MountingStep {
  int axis = 0;                  // asked: 0 = +X, 1 = +Y, 2 = +Z
  Eigen::Vector3d rotation_b = Eigen::Vector3d::Zero();  // consensus rotation vector [rad], body axes
  double angle_deg = 0;
};

class MountingCheck final : public FrameSink {
 public:
  enum class State {
    NoData,    // no DEVICE_INFO / frames yet
    Settling,  // waiting for the cube to be still before the step
    Ready,     // still: turn now
    Turning,   // a turn is in progress
    Finished,  // a turn about each axis: verdicts()
  };
  explicit MountingCheck(MountingCheckParams o = {});

  // The mounting the boards are checked against; without one, the check
  // takes Mounting::fromDeviceInfo (or defaultCube when the faces are unknown).
  void setMounting(const fusion::Mounting& m);
  // Forgets the turns found so far.
  void restart();

  void onDeviceInfo(const DeviceInfo& info) override;
  void onSensorFrame(const SensorFrame& f) override;

  State state() const { return state_; }
  // The turn found about body axis 0 (+X), 1 (+Y), 2 (+Z), if any.
  bool have(int axis) const { return axis >= 0 && axis < 3 && found_[size_t(axis)]; }
  const MountingStep& stepAbout(int axis) const { return steps_[size_t(axis)]; }
  int found() const { return int(found_[0]) + int(found_[1]) + int(found_[2]); }
  // The axes still wanted, e.g. "+Y or +Z" (empty when all are found).
  std::string wanted() const;
  // The latest remark (a turn kept or ignored, a missing board), empty if none.
  const std::string& message() const { return message_; }
  const fusion::Mounting& mounting() const { return mounting_; }
  // Per board, after the third step (empty before).
  const std::vector<BoardVerdict>& verdicts() const { return verdicts_; }
  // The rotation accumulated in the current turn, body axes [deg] (progress).
  Eigen::Vector3d currentTurn_deg() const;

 private:
  struct Acc3 {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    void add(const Eigen::Vector3d& v) {
      sum += v;
      ++n;
    }
    Eigen::Vector3d mean() const;
  };
  struct BoardState {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // start -> now, sensor axes
    Acc3 restGyr, restAcc, restMag;  // the current rest
    Acc3 tailGyr, tailAcc, tailMag;  // still frames at the end of a turn
    Eigen::Vector3d bias = Eigen::Vector3d::Zero();
    Eigen::Vector3d accBefore = Eigen::Vector3d::Zero(), magBefore = Eigen::Vector3d::Zero();
  };
  struct StepData {  // per board, sensor axes
    std::vector<Eigen::Vector3d> rot_s, accBefore, accAfter, magBefore, magAfter;
  };
  void endTurn();
  void evaluate();
  void resetBoards();

  MountingCheckParams o_;
  fusion::Mounting mounting_;
  bool mountingGiven_ = false, mountingFromInfo_ = false;
  State state_ = State::NoData;
  std::string message_;
  std::vector<BoardState> b_;
  std::array<MountingStep, 3> steps_{};  // per body axis, valid where found_
  std::array<StepData, 3> data_{};
  std::array<bool, 3> found_{};
  std::vector<BoardVerdict> verdicts_;
  double tPrev_ = 0;
  bool haveT_ = false;
  double stillFor_s_ = 0;
};

// All 48 signed permutation matrices (identity first).
const std::vector<Eigen::Matrix3d>& signedPermutations();
// A signed permutation named in the sensor's own axes: "OK" for I, "axis y
// inverted", "x/y swapped", "turned 180 deg about z", else "reads (y, -x, z)".
std::string describeAxisPattern(const Eigen::Matrix3d& P);
// The best signed permutation P with v_ref ~ R_expected * P * v_s over the
// pairs (angles), the Procrustes rotation (reflections allowed) and whether
// it is unique within `tol_deg`. Pairs with a zero vector are skipped.
SensorVerdict matchAxisPattern(const Eigen::Matrix3d& R_expected,
                               const std::vector<Eigen::Vector3d>& v_s,
                               const std::vector<Eigen::Vector3d>& v_ref, double tol_deg);

}  // namespace rimu::calib
