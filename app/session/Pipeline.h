// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The pipeline thread's work: a Source's bytes into one RimuDecoder, its
// frames into the LiveStore and the health counters. Lives on the session's
// worker thread; everything but health() and annotations() is called there
// (Session queues the calls). The UI thread never decodes.
//
// Per frame, in this order (docs/station.md "Session features"):
//   decoder -> [calib::Applier, when a calibration is loaded] -> LiveStore
//           -> fusion::Fuser (the user's weight table, else equal weights)
//              -> LiveStore "fused" stream; its isolation events -> health
//           -> taps (characterization, PSD, weight upload)
// and, beside the decoder, the raw bytes as received to a Recorder while
// recording (exactly what `rimu record` writes). Annotations (flight notes)
// are stamped with the newest device time and the host time.
#include <QObject>
#include <QTimer>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "calib/Calibration.h"
#include "fusion/Fuser.h"
#include "fusion/WeightTable.h"
#include "link/Source.h"
#include "protocol/RimuDecoder.h"
#include "session/Health.h"
#include "session/LiveStore.h"

namespace rimu::record {
class Recorder;
}

namespace rimu::session {

class Pipeline final : public QObject, public link::ByteSink, public FrameSink {
  Q_OBJECT
 public:
  explicit Pipeline(LiveStore& store, QObject* parent = nullptr);
  ~Pipeline() override;  // finishes a recording cleanly

  void start(const link::SourceSpec& spec);  // stops a running source first
  void stop();
  void write(const QByteArray& bytes);  // to the device (commands)
  HealthSnapshot health() const;        // any thread
  // Extra consumers of the decoded frames (the station's characterization
  // and weight upload), called on this thread after the store; not owned.
  void addTap(FrameSink* tap);
  void removeTap(FrameSink* tap);

  // Fusion: the weight table to use (nullopt: equal weights). `name` says
  // where it came from, for the UI.
  void setWeightTable(const std::optional<fusion::WeightTable>& table, const QString& name);
  // Board calibration (nullopt: none), applied before everything else. With
  // apply_latency each board is shifted by its latency (calib::Applier's
  // interpolation): sensor frames, STIM300 and AHRS samples are then held by
  // the largest latency, in their order (health().calibration_delay_s);
  // without it latencies are ignored and nothing lags.
  void setCalibration(const std::optional<calib::Calibration>& cal, const QString& name,
                      bool apply_latency = true);
  // Recording: a new session directory `dir` (it must not hold a recording).
  // The result comes as recordingChanged().
  void startRecording(const QString& dir);
  void stopRecording(const QString& reason);
  // A note, stamped now (host time host_s, the newest device time).
  void annotate(const QString& text, double host_s);
  // Changes note `id` (Annotation::id): while its recording is open an
  // append-only correction goes into the manifest (annotation-edit /
  // annotation-delete), else it changes on screen only. The notes of a
  // replayed session directory are not changed (its manifest is not ours).
  void editAnnotation(uint64_t id, const QString& text, double host_s);
  void deleteAnnotation(uint64_t id, double host_s);
  // Any thread: the notes so far and a counter that changes with them.
  std::vector<Annotation> annotations() const;
  uint64_t annotationGeneration() const;
  // Replay controls (no-ops for other sources). Speed <= 0: as fast as possible.
  void replayPlay();
  void replayPause();
  void replaySetSpeed(double x);
  void replaySeek(double t_s);

  // ByteSink
  void onBytes(const uint8_t* p, size_t n) override;
  double deviceTime_s() const override { return live_.device_t_s; }

 signals:
  // Queued to the UI: the state and its one-line message.
  void stateChanged(int state, const QString& message);
  // Recording started (on) or ended (off); message: where, or why it ended.
  void recordingChanged(bool on, const QString& message, bool error);

 private:
  // FrameSink (from the decoder)
  void onDeviceInfo(const DeviceInfo& info) override;
  void onSensorFrame(const SensorFrame& f) override;
  void onStimSample(const StimSample& s) override;
  void onAhrsSample(const AhrsSample& a) override;
  void onEvent(const DeviceEvent& e) override;
  void onAck(const Ack& a) override;

  // After the calibration: the store, the fuser and the taps.
  void consumeFrame(const SensorFrame& f);
  void consumeStim(const StimSample& s);
  void consumeAhrs(const AhrsSample& a);
  struct Calibrated final : FrameSink {
    Pipeline* p = nullptr;
    void onSensorFrame(const SensorFrame& f) override { p->consumeFrame(f); }
    void onStimSample(const StimSample& s) override { p->consumeStim(s); }
    void onAhrsSample(const AhrsSample& a) override { p->consumeAhrs(a); }
  };
  void finishApplier();  // lets out what the latency shift still holds
  struct FusedOut final : FrameSink {
    Pipeline* p = nullptr;
    void onFusedSample(const FusedSample& s) override;
  };
  void rebuildChain();  // mounting, applier and fuser from the latest DEVICE_INFO
  void takeFusionEvents();
  void setState(HealthSnapshot::State s, const QString& message);
  void publish();
  void endSource();
  void onSeeked(double t_s);
  void pollRecorder();
  void finishRecording(const QString& reason, const QString& error);
  void loadRecordedAnnotations(const QString& path);
  static double hostNow_s();

  LiveStore& store_;
  std::vector<FrameSink*> taps_;
  std::unique_ptr<link::Source> source_;
  std::unique_ptr<Decoder> decoder_;  // a replay's: its file's format (ReplaySource::makeDecoder)
  HealthSnapshot live_;  // pipeline thread only
  double bytesHost_s_ = kNaN;  // host time of the chunk being decoded
  mutable std::mutex mu_;
  HealthSnapshot published_;

  // Calibration and fusion (pipeline thread).
  std::optional<DeviceInfo> info_;
  std::optional<calib::Calibration> cal_;
  bool calLatency_ = true;
  std::optional<fusion::WeightTable> table_;
  std::unique_ptr<calib::Applier> applier_;
  std::unique_ptr<fusion::Fuser> fuser_;
  Calibrated calibrated_;
  FusedOut fusedOut_;
  size_t eventsSeen_ = 0;
  double seekFloor_s_ = -std::numeric_limits<double>::infinity();  // after a seek: frames before it are not shown

  // Recording (pipeline thread).
  std::unique_ptr<record::Recorder> recorder_;
  QTimer recPoll_;

  // Annotations (any thread, under annMu_).
  mutable std::mutex annMu_;
  std::vector<Annotation> annotations_;
  uint64_t annGen_ = 0;
  uint64_t nextAnnId_ = 1;
};

}  // namespace rimu::session
