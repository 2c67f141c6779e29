// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Collects magnetometer samples for the calibration view and fits them off
// the UI thread. A tap on the session's pipeline (or any caller acting as
// the pipeline thread) copies every fresh board magnetometer sample, rotated
// to body axes with the board's R_bm (Mounting::fromDeviceInfo, else
// defaultCube: the axes `rimu magcal --source bN` calibrates in), and the
// AHRS's field, into bounded per-source point sets (a point closer than
// kMinSpacing_uT to the last kept one is skipped; a full set is thinned by
// half). A worker thread rebuilds a MagCalSnapshot twice a second when points
// arrived (coverage cells, display subset) and fits every source with
// core/attitude/MagCalibration every 2 s while points arrive, or at once on
// requestFit(). The UI pulls snapshot() on its tick.
#include <QObject>
#include <QThread>
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "attitude/MagCalibration.h"
#include "fusion/Mounting.h"
#include "data/MagCalData.h"
#include "protocol/Frames.h"

namespace rimu::station {

class MagCalCollector final : public QObject, public FrameSink {
  Q_OBJECT
 public:
  explicit MagCalCollector(QObject* parent = nullptr);
  ~MagCalCollector() override;

  // Pipeline thread.
  void onDeviceInfo(const DeviceInfo& info) override;
  void onSensorFrame(const SensorFrame& f) override;
  void onAhrsSample(const AhrsSample& s) override;

  // Any thread.
  void requestFit();
  void clear();
  widgets::MagCalSnapshot snapshot() const;
  void setThresholds(const attitude::MagCalThresholds& th);

  static constexpr size_t kMaxPoints = 6000;    // per source, for the fit
  static constexpr size_t kMaxDisplay = 1500;   // per source, in the snapshot
  static constexpr double kMinSpacing_uT = 0.5;  // ~ the LSM303AGR's noise (1.5 mG/LSB)

 private:
  struct Source {
    std::string name;
    std::vector<Eigen::Vector3d> pts;
    size_t added = 0;  // points ever kept (changes when new ones arrive)
  };
  void add(size_t index, const std::string& name, const Eigen::Vector3d& v);
  void work(bool fitNow);  // worker thread

  mutable std::mutex mu_;  // sources_, mounting_, th_
  std::vector<Source> sources_;
  fusion::Mounting mounting_;
  attitude::MagCalThresholds th_;
  struct Fit {
    bool have = false;
    attitude::MagCalibration cal;
    std::string error;
    size_t at = 0;  // `added` when fitted
  };
  std::vector<Fit> fits_;  // worker thread only
  std::atomic<bool> fitRequested_{false};
  int64_t lastFit_ms_ = 0;
  uint64_t version_ = 0;
  std::vector<size_t> shownAt_;  // `added` in the last snapshot

  mutable std::mutex snapMu_;
  widgets::MagCalSnapshot snap_;

  QThread thread_;
  QObject* worker_ = nullptr;
};

}  // namespace rimu::station
