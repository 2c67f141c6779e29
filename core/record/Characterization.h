// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An Allan characterization session (issue 7 part 4), without Qt, so the
// CLI (`rimu characterize`) and the station's characterization view drive
// the same engine. Frames go in as they are decoded (live or from a
// recording); the engine
//  * waits for warm-up: the board temperatures are averaged per data second;
//    the drift of a board is the difference of the means of the last two
//    windows (warmup_window_s each) divided by the window, in degC/min; the
//    cube is settled when every board's |drift| is below the threshold (the
//    paper's cube took about 15 min to settle at 39 degC: de Alteriis et al.,
//    Sensors 2023, 23, 2508, Fig. 9);
//  * then checks temperature stability against +-stability_band_degC around
//    each board's settled temperature (the paper's 25 +- 1 degC climatic
//    chamber requirement, section 3), with one warning per excursion;
//  * feeds every selected board's gyroscope and accelerometer axes into the
//    streaming OADEV (allan/Streaming.h, bounded memory), lost frames (from
//    the device time stamps) as missing samples;
//  * reports progress and the remaining data seconds, says when an autosave
//    is due, and produces the final `rimu allan` JSON document
//    (docs/allan-json.md) with IEEE 952 noise parameters.
// Resuming after a crash is feeding the recording again: the engine's state
// is a function of the frames alone.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "allan/Streaming.h"
#include "common/Result.h"
#include "protocol/Frames.h"
#include "record/AllanJson.h"
#include "record/MotionCheck.h"

namespace rimu::record {

struct CharacterizationOptions {
  double duration_s = 48 * 3600.0;  // data seconds of Allan data wanted after warm-up
  double warmup_window_s = 60;      // the drift compares two windows of this length
  double warmup_threshold_degC_per_min = 0.05;
  double max_warmup_s = 3600;  // start measuring anyway (with a warning) after this
  bool skip_warmup = false;    // measure from the first frame
  double stability_band_degC = 1.0;
  double autosave_interval_s = 600;  // data seconds between autosaves
  std::vector<int> boards;           // 1-based board numbers; empty: all
  double confidence = 0.683;
};

struct TemperatureWarning {
  double t_s = 0;  // device time
  int board = 0;   // 1-based
  double temp_degC = 0, ref_degC = 0;
  std::string text;
};

struct CharacterizationProgress {
  enum class Phase { WaitingForDevice, WarmingUp, Measuring, Done };
  Phase phase = Phase::WaitingForDevice;
  double data_s = 0;       // device seconds seen since the first frame
  double warmup_s = 0;     // how long warm-up took (so far)
  double measured_s = 0;   // device seconds in the Allan engine
  double fraction = 0;     // measured_s / duration_s
  double remaining_s = 0;  // data seconds still wanted (ETA at 1x)
  uint64_t frames = 0, missing_frames = 0;
  std::vector<double> temp_degC;           // per board, latest second's mean
  std::vector<double> drift_degC_per_min;  // per board, NaN until two windows exist
};
const char* phaseName(CharacterizationProgress::Phase p);

struct BoardTemperatureStats {
  int board = 0;
  double settled_degC = kNaN, min_degC = kNaN, max_degC = kNaN, mean_degC = kNaN;
};

class Characterization final : public FrameSink {
 public:
  // Errors: a non-positive duration, window or threshold; a board number out of 1..16.
  static Result<std::unique_ptr<Characterization>> create(const CharacterizationOptions& opt);

  void onDeviceInfo(const DeviceInfo& info) override;
  void onSensorFrame(const SensorFrame& f) override;
  // A generic IMU's samples (a foreign CSV, `rimu decode` of it): one
  // sensor, channels imu.gyr.* / imu.acc.*.
  void onImuSample(const ImuSample& s) override;

  CharacterizationProgress progress() const;
  bool done() const { return phase_ == CharacterizationProgress::Phase::Done; }
  // A reason the session cannot go on (board count or rate changed, no DEVICE_INFO).
  const std::string& error() const { return error_; }
  const std::vector<TemperatureWarning>& warnings() const { return warnings_; }
  // How the warm-up ended (summaryJson "warmup.note"); "" while warming up.
  const std::string& settleNote() const { return settle_note_; }
  std::vector<BoardTemperatureStats> temperatureStats() const;
  const std::vector<std::string>& channelNames() const { return names_; }
  // The live curves (octave taus), one per channel; empty before measuring.
  std::vector<allan::DevResult> curves() const;
  // True once every autosave_interval_s of measured data; the caller saves.
  bool takeAutosaveDue();

  // Curves and noise parameters as `rimu allan --json` writes them.
  nlohmann::json allanJson(const std::string& input) const;
  // The same, asking keep_going(done, total) before each channel's noise
  // analysis (the slow part) and once more at the end (done == total); when it
  // returns false the work stops there and the result is nullopt: nothing
  // half made (the station's cancellable "Compute weights").
  std::optional<nlohmann::json> allanJson(
      const std::string& input,
      const std::function<bool(size_t done, size_t total)>& keep_going) const;
  // The session's own record: options, phase, warm-up, temperatures, warnings.
  nlohmann::json summaryJson() const;
  // {"static": bool, "channels": [the channels that moved, when and how much]}.
  nlohmann::json motionJson() const;
  size_t memoryBytes() const;

 private:
  explicit Characterization(const CharacterizationOptions& opt) : opt_(opt) {}
  // Without DEVICE_INFO (a CSV): the board count from the frames, the rate
  // from the median step of the first kProbeFrames time stamps.
  void probe(const SensorFrame& f);
  void start(int n_boards, double rate_hz);
  void secondDone(double t_s);
  void startMeasuring(double t_s, const std::string& why);
  void measure(const SensorFrame& f);

  CharacterizationOptions opt_;
  std::string error_;
  CharacterizationProgress::Phase phase_ = CharacterizationProgress::Phase::WaitingForDevice;
  double rate_hz_ = 0;
  int n_boards_ = 0;
  std::vector<int> sel_;  // 0-based boards measured
  double first_t_s_ = kNaN, last_t_s_ = kNaN;
  double settle_t_s_ = kNaN, measure_t0_s_ = kNaN, last_measured_t_s_ = kNaN;
  std::string settle_note_;
  uint64_t frames_ = 0, missing_ = 0, measured_frames_ = 0;
  double next_autosave_s_ = 0;
  bool autosave_due_ = false;
  // Temperatures: the current data second's sums, then a ring of second means.
  int64_t second_ = -1;
  std::vector<double> sum_, n_;
  std::vector<std::vector<double>> seconds_;  // per board, ring of 2 windows
  size_t ring_head_ = 0, ring_filled_ = 0;
  std::vector<double> latest_, drift_;
  std::vector<double> ref_, tmin_, tmax_, tsum_, tcount_;
  std::vector<bool> outside_;
  std::vector<TemperatureWarning> warnings_;
  uint64_t warnings_dropped_ = 0;
  std::vector<std::string> names_;
  std::vector<double> values_;
  std::unique_ptr<allan::StreamingAllan> allan_;
  // The static check while measuring (record/MotionCheck.h, streaming): per
  // channel the current 1 s window's sums, the previous window's mean; the
  // noise floor from the first kFloorWindows windows (10th percentile of
  // their standard deviations; those windows are judged once it is known).
  struct MotionChannel {
    double s = 0, s2 = 0;
    int n = 0;
    double prev_mean = kNaN, floor = kNaN;
    std::vector<std::pair<double, double>> early;  // (mean, sd) until the floor is known
    MotionReport rep;
  };
  void motionSample(size_t k, double v);
  void motionWindowDone(double t_s);
  void judgeWindow(MotionChannel& m, double mean, double sd, double t_s);
  std::vector<MotionChannel> motion_;
  int64_t motion_frames_ = 0;
  double motion_t0_s_ = kNaN;

 public:
  // Per channel (channelNames order): the static check so far.
  std::vector<MotionReport> motionReports() const;

 private:
  bool have_info_ = false;           // a DEVICE_INFO was seen
  std::string source_prefix_ = "b";  // channel names: b<N>.* or imu.*
  std::vector<SensorFrame> probe_;   // frames held until the rate is known
  bool any_temperature_ = false;     // a board reported a temperature
};

}  // namespace rimu::record
