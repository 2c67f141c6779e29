// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The station's attitude engine, off the UI thread (the pattern of
// CharacterizationRunner): a tap on the session's pipeline queues the
// decoded frames; a worker thread drains them every 50 ms into the ESKFs of
// core/attitude (AttitudeFeeder, with a Fuser in front for the fused
// sources) and pairs every AHRS sample of the stream with the estimates
// interpolated at its time stamp. Once a second it computes the comparison
// (core/attitude/AttitudeCompare: RMSE/mean/STD, trends, windows, heading
// offset, distributions) into an AttitudeSnapshot the UI pulls on its tick.
//
// Filters: the chosen source (the primary estimate) and, for the
// distribution comparison, the weighted-fused cube (when a weight table is
// given), the simple-mean fused cube (equal weights) and every single board.
// "Best board": with a weight table the board of the lowest gyro white noise
// N (mean over the body axes, from the table's Allan parameters: an a-priori
// choice); without one the board whose heading RMSE against the AHRS is
// lowest so far (a-posteriori, the single board at its best).
#include <QObject>
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "attitude/MagCalibration.h"
#include "common/Result.h"
#include "data/AttitudeData.h"
#include "fusion/WeightTable.h"
#include "station/PollingWorker.h"

namespace rimu::session {
class Session;
}
namespace rimu::widgets {
class AttitudeView;
}  // namespace rimu::widgets

namespace rimu::station {

class AttitudeRunner final : public QObject {
  Q_OBJECT
 public:
  explicit AttitudeRunner(session::Session& session, QObject* parent = nullptr);
  ~AttitudeRunner() override;

  // Restarts every filter with this configuration and weight table (nullopt:
  // equal weights for "fused"). Errors: an unknown source.
  Status configure(const widgets::AttitudeRequest& r,
                   std::optional<fusion::WeightTable> table = std::nullopt);
  // Restarts every filter with this configuration, weight table kept.
  Status setRequest(const widgets::AttitudeRequest& r);
  // The weight table the fused source uses (nullopt: equal weights) and its
  // name as the device panel shows it: the table the pipeline fuses with,
  // handed over by the station whenever it changes (SessionControls), so the
  // attitude view and the device panel never disagree. A different table
  // restarts the filters; the same one again changes nothing.
  void setWeightTable(const std::optional<fusion::WeightTable>& table, const QString& name);
  // Restarts every filter, configuration kept.
  void reset();
  // Plot span only (no restart).
  void setPlotSpan(double span_s);
  // Time alignment on or off (no restart: the kept pairs are re-aligned).
  void setAlignTime(bool on);
  // Reads a magnetometer calibration (`rimu magcal --out` JSON) and restarts
  // the filters with it; empty path clears it. Error names the file.
  Status loadMagCalibration(const QString& path);
  // The file the session replays (empty: a live source). Offers smoothReplay().
  void setReplayFile(const QString& path);
  // Smooths the replayed file offline on a thread of its own: the primary
  // source as configured now (weights, magnetometer calibration, latitude,
  // declination), online and with the RTS smoother (core/attitude/Smoother,
  // rimu attitude --smooth), both against the file's AHRS at the current
  // lag; the result is the snapshot's `smoothed`. A running job is cancelled
  // by a new one and by the destructor. Error when no file is replayed.
  Status smoothReplay();
  widgets::AttitudeSnapshot snapshot() const;  // any thread
  // Wires the view's requests to this runner (the weight table comes from
  // setWeightTable()). The view must outlive the runner's use of it.
  void attach(widgets::AttitudeView* view);

  // Bounds: frames queued for the worker, AHRS pairs kept per filter (at
  // the AHRS's 50 Hz about 87 min), points per plot curve.
  static constexpr size_t kMaxQueued = size_t(1) << 20;
  static constexpr size_t kMaxPairs = size_t(1) << 18;
  static constexpr size_t kMaxPlotPoints = 1500;
  // Time alignment: the delay is searched within +-kMaxDelay_s, over the
  // newest kAlignSpan_s of pairs, every kAlignEvery_ms, when the
  // estimate's angle rates reach kAlignMinRate_dps (RMS): static data
  // carries no timing.
  static constexpr double kMaxDelay_s = 1.0;
  static constexpr double kAlignSpan_s = 120.0;
  static constexpr int64_t kAlignEvery_ms = 5000;
  static constexpr double kAlignMinRate_dps = 2.0;

 private:
  class Tap;
  struct Engine;
  Status configureWith(const widgets::AttitudeRequest& r, bool setTable,
                       std::optional<fusion::WeightTable> table);
  void drain();                 // worker thread
  void rebuild();               // worker thread, under mu_
  void publish(bool force);     // worker thread
  void align();                 // worker thread, under mu_: re-estimates the delay
  void applyLag(double lag_s);  // worker thread, under mu_

  session::Session& session_;
  std::unique_ptr<Tap> tap_;
  std::unique_ptr<PollingWorker> work_;  // drain() every 50 ms on its thread
  QObject* worker_ = nullptr;            // work_->object(): the jobs go there

  mutable std::mutex mu_;  // everything below but the snapshot
  widgets::AttitudeRequest request_;
  std::optional<fusion::WeightTable> table_;
  std::string tableName_;  // as the device panel says it; empty: "weights view table (method)"
  std::optional<attitude::MagCalibration> magCal_;
  std::string magCalName_;
  std::string errors_;  // filters that could not be made (e.g. a table of other boards)
  std::optional<DeviceInfo> info_;
  std::vector<std::unique_ptr<Engine>> engines_;
  int primary_ = -1, weighted_ = -1, mean_ = -1;
  std::vector<int> boards_;  // engine index of each board
  bool haveData_ = false, haveAhrs_ = false;
  double lastT_ = widgets::kNoAngle, lastAhrsT_ = widgets::kNoAngle;
  std::array<double, 3> lastRef_{widgets::kNoAngle, widgets::kNoAngle, widgets::kNoAngle};
  // The reference is compared with the estimate at its time stamp + lag_
  // (lag_ = -delay); it outlives a restart (the delay belongs to the link).
  double lag_s_ = 0;
  bool lagKnown_ = false;
  std::string alignNote_;
  int64_t lastAlign_ms_ = 0;

  // The offline smoothing job (its own thread; smoothMu_ guards these).
  void smoothJob(std::string file, widgets::AttitudeRequest r,
                 std::optional<fusion::WeightTable> table,
                 std::optional<attitude::MagCalibration> magCal, double lag_s);
  mutable std::mutex smoothMu_;
  std::string replayFile_;
  widgets::SmoothedReplay smoothed_;
  std::thread smoothThread_;
  std::atomic<bool> smoothCancel_{false};

  mutable std::mutex snapMu_;
  widgets::AttitudeSnapshot snap_;
  int64_t lastPublish_ms_ = 0;
};

}  // namespace rimu::station
