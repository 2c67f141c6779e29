// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A worker thread for the station's engines (AttitudeRunner,
// CharacterizationRunner): one QObject lives on it, jobs are posted to it
// with QMetaObject::invokeMethod(object(), ...), and a timer on it calls
// `tick` every interval (the engines drain their tap's queue there, so the
// pipeline thread never waits for them).
#include <QString>
#include <QThread>
#include <functional>

namespace rimu::station {

class PollingWorker {
 public:
  // Starts thread `name`; `first` (if any) runs on it once, before the first tick.
  PollingWorker(const QString& name, int interval_ms, std::function<void()> tick,
                std::function<void()> first = {});
  ~PollingWorker() { stop(); }
  PollingWorker(const PollingWorker&) = delete;
  PollingWorker& operator=(const PollingWorker&) = delete;

  QObject* object() const { return object_; }
  // Deletes the object on its thread (and its timer with it), then ends the
  // thread; jobs not run yet are dropped. Idempotent. The owner calls it in
  // its destructor before its own members go, since the jobs use them.
  void stop();

 private:
  QThread thread_;
  QObject* object_ = nullptr;
};

}  // namespace rimu::station
