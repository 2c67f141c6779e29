// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A recording held in memory for the calibration fits (a FrameSink), and the
// static-interval detector.
//
// Recorder keeps, per sensor frame, every board's gyro, accelerometer and
// temperature and the STIM300 sample of the same tick (paired by device
// time within half a frame period; increments become rates). Memory: about
// 430 bytes per frame with six boards, 190 MB per hour at 125 Hz — the
// calibration procedures take minutes, not hours.
//
// Static detection (docs/calibration.md): a frame is at rest when, over a
// centred window of window_s, every board's gyro and accelerometer axes have
// a standard deviation below gyr_std_dps / acc_std_mg and the mean rate of
// every board is below gyr_mean_dps (so a constant-rate turn about the
// vertical is not a rest); with a STIM300 its rate must also be below
// ref_rate_dps. Rest runs longer than min_s, trimmed by trim_s at both ends,
// are the poses.

#include <string>
#include <vector>

#include "attitude/Alignment.h"
#include "common/Result.h"
#include "protocol/Frames.h"

namespace rimu::calib {

struct Recording {
  double rate_hz = 0;  // DEVICE_INFO, else from the time stamps
  int n_boards = 0;
  std::vector<std::string> ids;  // b1..bN (DEVICE_INFO order)
  std::vector<double> t_s;
  // [board][frame]
  std::vector<std::vector<Vec3>> gyr, acc;
  std::vector<std::vector<double>> temp;
  std::vector<std::vector<Vec3>> mag;  // [board][frame], magnetometer axes, uT (held between updates)
  // The AHRS field (body axes, uT), the latest at each frame (NaN before the first).
  std::vector<Vec3> ahrs_mag;
  bool has_ahrs_mag = false;
  // STIM300 at each frame (NaN when none was paired); its latency field.
  std::vector<Vec3> ref_gyr, ref_acc;
  bool has_ref = false;
  double ref_latency_s = kNaN;  // mean datagram latency field
  // Every STIM300 datagram's time stamp, counter and latency field (paired or
  // not), for its own timing against the device clock (attitude::stimTiming).
  std::vector<attitude::StimTimingSample> stim_timing;
  size_t frames() const { return t_s.size(); }
};

class Recorder : public FrameSink {
 public:
  void onDeviceInfo(const DeviceInfo& i) override;
  void onSensorFrame(const SensorFrame& f) override;
  void onStimSample(const StimSample& s) override;
  void onAhrsSample(const AhrsSample& s) override;
  // Finishes the recording (rate from the time stamps when DEVICE_INFO had none).
  Recording take();

 private:
  Recording r_;
  double info_rate_ = 0, lat_sum_ = 0;
  uint64_t lat_n_ = 0;
  double prev_stim_t_ = kNaN;
  Vec3 last_ahrs_mag_ = kNaN3;
};

struct StaticParams {
  double window_s = 1.0;
  double gyr_std_dps = 0.3;
  double acc_std_mg = 6.0;
  double gyr_mean_dps = 3.0;
  double ref_rate_dps = 0.5;
  double min_s = 3.0;
  double trim_s = 0.5;
};

struct Pose {
  size_t first = 0, last = 0;  // frame range [first, last)
  double t0_s = 0, t1_s = 0;
  std::vector<Vec3> acc, gyr;  // per board, mean over the pose (sensor axes, SI)
  std::vector<double> temp;    // per board, mean (NaN: none)
  Vec3 ref_acc = kNaN3, ref_gyr = kNaN3;
  std::vector<Vec3> acc_std;  // per board, standard deviation of the mean (SI)
  std::vector<Vec3> mag;      // per board, mean field (magnetometer axes, uT; NaN: none)
  Vec3 ahrs_mag = kNaN3;      // mean AHRS field (body axes, uT)
};

// Constant-rate plateaus (a turntable): frames where, over a centred window,
// every board's gyro axes have a standard deviation below gyr_std_dps and the
// boards' mean rate is above min_rate_dps; runs longer than min_s, trimmed.
struct PlateauParams {
  double window_s = 1.0;
  double gyr_std_dps = 0.3;
  double min_rate_dps = 5.0;
  double min_s = 3.0;
  double trim_s = 0.5;
};

// Rest flag per frame.
std::vector<bool> restFrames(const Recording& r, const StaticParams& o);
// The poses; empty when none. Errors: an empty recording.
Result<std::vector<Pose>> detectPoses(const Recording& r, const StaticParams& o);
// The constant-rate plateaus as Poses (gyr: the mean rate of each board).
Result<std::vector<Pose>> detectPlateaus(const Recording& r, const PlateauParams& o);

}  // namespace rimu::calib
