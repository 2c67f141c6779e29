// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A session: the pipeline on its own worker thread, and the live buffers.
// The UI calls connectTo()/disconnect() (queued to the worker) and pulls
// health() and the store on its own tick.
#include <QObject>
#include <QThread>
#include <optional>
#include <vector>

#include "calib/Calibration.h"
#include "fusion/WeightTable.h"

#include "link/Source.h"
#include "session/Health.h"
#include "session/LiveStore.h"

namespace rimu::session {

class Pipeline;

class Session final : public QObject {
  Q_OBJECT
 public:
  explicit Session(LiveStore::Options opt = {}, QObject* parent = nullptr);
  ~Session() override;  // stops the source and the thread

  void connectTo(const link::SourceSpec& spec);
  void disconnect();
  void write(const QByteArray& bytes);
  // A consumer of the decoded frames on the pipeline thread (Pipeline::addTap);
  // removeTap() returns once the pipeline no longer calls it.
  void addTap(FrameSink* tap);
  void removeTap(FrameSink* tap);
  HealthSnapshot health() const;
  // Session features (docs/station.md), each queued to the pipeline thread:
  // the fusion's weight table (nullopt: equal weights), the board
  // calibration (nullopt: none), recording to a new session directory
  // (recordingChanged() tells the outcome), a flight annotation, replay.
  void setWeightTable(const std::optional<fusion::WeightTable>& table, const QString& name);
  // apply_latency: shift each board by its latency_ms (the output lags by the
  // largest one; Pipeline::setCalibration).
  void setCalibration(const std::optional<calib::Calibration>& cal, const QString& name,
                      bool apply_latency = true);
  void startRecording(const QString& dir);
  void stopRecording();
  void annotate(const QString& text);  // stamped with the host time now
  void editAnnotation(uint64_t id, const QString& text);  // Pipeline::editAnnotation
  void deleteAnnotation(uint64_t id);
  std::vector<Annotation> annotations() const;  // any thread
  uint64_t annotationGeneration() const;
  void replayPlay();
  void replayPause();
  void replaySetSpeed(double x);  // <= 0: as fast as possible
  void replaySeek(double t_s);
  LiveStore& store() { return store_; }
  const LiveStore& store() const { return store_; }

 signals:
  void stateChanged(int state, const QString& message);  // HealthSnapshot::State
  void recordingChanged(bool on, const QString& message, bool error);

 private:
  LiveStore store_;
  QThread thread_;
  Pipeline* pipeline_;  // lives on thread_
};

}  // namespace rimu::session
