// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Runs an Allan characterization session (core/record/Characterization) for
// the station, off the UI thread: a tap on the session's pipeline queues the
// decoded frames, a worker thread feeds them to the engine and, once a
// second, computes the curves, the noise parameters and the temperature
// history into a CharacterizationSnapshot the UI pulls on its tick. Neither
// the pipeline nor the UI thread ever computes a deviation.
#include <QObject>
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <variant>
#include <vector>

#include "data/CharacterizationData.h"
#include "common/Result.h"
#include "station/PollingWorker.h"
#include "protocol/Frames.h"

namespace rimu::record {
class Characterization;
}
namespace rimu::session {
class Session;
}

namespace rimu::station {

class CharacterizationRunner final : public QObject {
  Q_OBJECT
 public:
  explicit CharacterizationRunner(session::Session& session, QObject* parent = nullptr);
  ~CharacterizationRunner() override;

  // Starts a new session (stops a running one). Errors: bad options.
  Status start(const widgets::CharacterizationRequest& request);
  void stop();
  bool running() const;
  // The newest snapshot (version changes with each one); any thread.
  widgets::CharacterizationSnapshot snapshot() const;
  // The session's curves and parameters as `rimu allan --json` writes them
  // (docs/allan-json.md): what the weights are computed from. Error before
  // any curve exists. Slow (the engine's full noise analysis): call it off the
  // UI thread, or use requestAllanJson().
  Result<std::string> allanJson() const;
  // Computes allanJson() on the worker; allanJsonProgress() per channel, then
  // allanJsonReady() — or allanJsonCancelled() after cancelAllanJson().
  void requestAllanJson();
  // Any thread: stops every requested computation before its next channel
  // (a cancelled one emits no result at all, even if it had just finished).
  void cancelAllanJson();

 signals:
  // ok false: `text` is the reason.
  void allanJsonReady(bool ok, const QString& text);
  // Channels analysed so far of `total` (from the worker, queued to the UI).
  void allanJsonProgress(int done, int total);
  void allanJsonCancelled();

 public:
  // Frames queued but not yet fed (the worker drains every 50 ms).
  static constexpr size_t kMaxQueued = size_t(1) << 20;

 private:
  class Tap;
  void drain();              // worker thread
  void publish(bool force);  // worker thread
  static void fitAll(widgets::CharacterizationSnapshot& s);

  session::Session& session_;
  std::unique_ptr<Tap> tap_;
  std::unique_ptr<PollingWorker> work_;  // drain() every 50 ms on its thread
  QObject* worker_ = nullptr;             // work_->object(): the jobs go there

  mutable std::mutex engineMu_;  // engine_, request_
  std::unique_ptr<record::Characterization> engine_;
  widgets::CharacterizationRequest request_;
  bool stopped_ = false;
  // Temperature history (worker thread, under engineMu_).
  std::vector<double> tempT_;
  std::vector<std::vector<double>> temp_;
  double tempStep_s_ = 1, nextTemp_s_ = 0;
  double lastData_s_ = 0;
  int64_t lastWall_ms_ = 0;
  double speed_ = 1;

  mutable std::mutex snapMu_;
  widgets::CharacterizationSnapshot snap_;
  std::atomic<int64_t> lastPublish_ms_{0};
  // requestAllanJson() numbers its jobs; a job numbered <= cancelledJob_ stops.
  std::atomic<uint64_t> allanJob_{0}, cancelledJob_{0};
};

}  // namespace rimu::station
