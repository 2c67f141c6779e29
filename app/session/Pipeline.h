// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The pipeline thread's work: a Source's bytes into one RimuDecoder, its
// frames into the LiveStore and the health counters. Lives on the session's
// worker thread; everything but health() is called there (Session queues the
// calls). The UI thread never decodes.
#include <QObject>
#include <memory>
#include <mutex>

#include "link/Source.h"
#include "protocol/RimuDecoder.h"
#include "session/Health.h"
#include "session/LiveStore.h"

namespace rimu::session {

class Pipeline final : public QObject, public link::ByteSink, public FrameSink {
  Q_OBJECT
 public:
  explicit Pipeline(LiveStore& store, QObject* parent = nullptr);
  ~Pipeline() override;

  void start(const link::SourceSpec& spec);  // stops a running source first
  void stop();
  void write(const QByteArray& bytes);  // to the device (commands)
  HealthSnapshot health() const;        // any thread
  // Extra consumers of the decoded frames (the station's characterization
  // and weight upload), called on this thread after the store; not owned.
  void addTap(FrameSink* tap);
  void removeTap(FrameSink* tap);

  // ByteSink
  void onBytes(const uint8_t* p, size_t n) override;
  double deviceTime_s() const override { return live_.device_t_s; }

 signals:
  // Queued to the UI: the state and its one-line message.
  void stateChanged(int state, const QString& message);

 private:
  // FrameSink
  void onDeviceInfo(const DeviceInfo& info) override;
  void onSensorFrame(const SensorFrame& f) override;
  void onStimSample(const StimSample& s) override;
  void onAhrsSample(const AhrsSample& a) override;
  void onEvent(const DeviceEvent& e) override;
  void onAck(const Ack& a) override;

  void setState(HealthSnapshot::State s, const QString& message);
  void publish();
  void endSource();

  LiveStore& store_;
  std::vector<FrameSink*> taps_;
  std::unique_ptr<link::Source> source_;
  std::unique_ptr<RimuDecoder> decoder_;
  HealthSnapshot live_;  // pipeline thread only
  mutable std::mutex mu_;
  HealthSnapshot published_;
};

}  // namespace rimu::session
