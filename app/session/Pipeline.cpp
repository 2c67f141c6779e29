// SPDX-License-Identifier: GPL-3.0-or-later
#include "session/Pipeline.h"

#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QLoggingCategory>
#include <algorithm>

#include "fusion/EqualWeights.h"
#include "link/ReplaySource.h"
#include "record/Manifest.h"
#include "record/Recorder.h"

namespace rimu::session {

// Dotted logging categories per area (QGroundControl style): rimu.link.*, rimu.session.*.
Q_LOGGING_CATEGORY(lcPipeline, "rimu.session.pipeline")

const char* stateName(HealthSnapshot::State s) {
  switch (s) {
    case HealthSnapshot::Idle:
      return "idle";
    case HealthSnapshot::Connecting:
      return "connecting";
    case HealthSnapshot::Streaming:
      return "streaming";
    case HealthSnapshot::Finished:
      return "finished";
    case HealthSnapshot::Failed:
      return "failed";
  }
  return "?";
}


Pipeline::Pipeline(LiveStore& store, QObject* parent) : QObject(parent), store_(store) {
  calibrated_.p = this;
  fusedOut_.p = this;
  // The recorder's writes, syncs and manifest are due at most every 0.25 s;
  // a 100 ms poll keeps them on time without a byte arriving (rimu record's).
  recPoll_.setInterval(100);
  connect(&recPoll_, &QTimer::timeout, this, &Pipeline::pollRecorder);
}

Pipeline::~Pipeline() {
  if (recorder_) finishRecording(tr("station closed"), {});
  endSource();
}

double Pipeline::hostNow_s() { return double(QDateTime::currentMSecsSinceEpoch()) * 1e-3; }

void Pipeline::start(const link::SourceSpec& spec) {
  endSource();
  store_.clear();
  decoder_ = std::make_unique<RimuDecoder>();
  source_ = link::makeSource(spec);
  const bool keepRecording = bool(recorder_);
  const QString recDir = live_.record_dir;
  const double recStart = live_.record_start_s;
  const QString weights = live_.weights, calibration = live_.calibration;
  live_ = HealthSnapshot{};
  live_.weights = weights;
  live_.calibration = calibration;
  live_.recording = keepRecording;
  live_.record_dir = recDir;
  live_.record_start_s = recStart;
  live_.record_bytes = recorder_ ? recorder_->bytes() : 0;
  live_.source = source_->describe();
  info_.reset();
  applier_.reset();
  fuser_.reset();
  eventsSeen_ = 0;
  seekFloor_s_ = -std::numeric_limits<double>::infinity();
  {
    std::lock_guard lock(annMu_);
    std::erase_if(annotations_, [](const Annotation& a) { return a.from_recording; });
    ++annGen_;
  }
  source_->setSink(this);
  connect(source_.get(), &link::Source::opened, this, [this] {
    // A replay knows its format once open: its decoder reads that format.
    if (auto* replay = qobject_cast<link::ReplaySource*>(source_.get()))
      decoder_ = replay->makeDecoder();
    if (recorder_) recorder_->linkBack(hostNow_s(), live_.source.toStdString());
    setState(HealthSnapshot::Streaming, tr("connected to %1").arg(live_.source));
  });
  connect(source_.get(), &link::Source::failed, this, [this](const QString& m) {
    if (decoder_) decoder_->finish(*this);
    if (recorder_) finishRecording(tr("the source failed: %1").arg(m), {});
    setState(HealthSnapshot::Failed, m);
    // Not endSource(): we are inside the source's signal. Close it now, delete it later.
    source_->close();
    source_.release()->deleteLater();
  });
  connect(source_.get(), &link::Source::reconnecting, this, [this](const QString& m) {
    // What comes after the reconnection does not continue what came before:
    // the packet the link was cut in is skipped input, not a CRC error.
    if (decoder_) decoder_->discontinuity();
    if (recorder_) recorder_->linkLost(hostNow_s(), m.toStdString());
    // The stream restarts when the link comes back (the device may have
    // restarted too, with new turn-on biases): the fault detector learns
    // again instead of judging the new stream by the old one. The held
    // frame goes out now; an isolation still on is restored ("restart").
    if (fuser_) {
      fuser_->restart();
      takeFusionEvents();
    }
    setState(HealthSnapshot::Connecting, m);
  });
  connect(source_.get(), &link::Source::finished, this, [this](const QString& m) {
    if (decoder_) decoder_->finish(*this);
    finishApplier();
    if (fuser_) fuser_->finish();
    if (recorder_) finishRecording(m, {});
    setState(HealthSnapshot::Finished, m);
  });
  if (auto* replay = qobject_cast<link::ReplaySource*>(source_.get())) {
    live_.replay = true;
    live_.replay_speed = spec.speed;
    connect(replay, &link::ReplaySource::seeked, this, &Pipeline::onSeeked);
    loadRecordedAnnotations(spec.path);
  }
  setState(HealthSnapshot::Connecting, tr("connecting to %1").arg(live_.source));
  source_->open();
}

void Pipeline::endSource() {
  if (source_) {
    source_->close();
    source_.reset();
  }
}

void Pipeline::stop() {
  if (!source_ && live_.state != HealthSnapshot::Finished && live_.state != HealthSnapshot::Failed)
    return;
  endSource();
  if (decoder_) decoder_->finish(*this);
  finishApplier();
  if (fuser_) fuser_->finish();
  if (recorder_) finishRecording(tr("disconnected"), {});
  setState(HealthSnapshot::Idle, tr("disconnected from %1").arg(live_.source));
}

void Pipeline::write(const QByteArray& bytes) {
  if (source_) source_->write(bytes);
}

void Pipeline::onBytes(const uint8_t* p, size_t n) {
  if (!decoder_) return;
  live_.bytes += n;
  // The recorder gets the bytes as received, before and whatever the decoder does.
  if (recorder_) {
    if (auto s = recorder_->append(p, n, hostNow_s()); !s)
      finishRecording({}, QString::fromStdString(s.error().message));
    else
      live_.record_bytes = recorder_->bytes();
  }
  bytesHost_s_ = hostNow_s();  // the frames of this chunk arrived now
  decoder_->feed(p, n, *this);
  publish();
}

void Pipeline::publish() {
  if (decoder_) live_.stats = decoder_->stats();
  if (const fusion::FaultDetector* d = fuser_ ? fuser_->detector() : nullptr) {
    for (int b = 0; b < std::min(d->boards(), kMaxBoards); ++b) {
      int n = 0;
      for (int s = 0; s < fusion::kSensors; ++s)
        for (int k = 0; k < 3; ++k) n += d->isolated(fusion::Sensor(s), b, k);
      live_.boards[size_t(b)].isolated_axes = n;
    }
  }
  if (auto* replay = qobject_cast<link::ReplaySource*>(source_.get())) {
    live_.replay_paused = replay->isPaused();
    live_.replay_speed = replay->speed();
    live_.replay_start_s = replay->start_s();
    live_.replay_end_s = replay->end_s();
  }
  std::lock_guard lock(mu_);
  published_ = live_;
}

HealthSnapshot Pipeline::health() const {
  std::lock_guard lock(mu_);
  return published_;
}

void Pipeline::setState(HealthSnapshot::State s, const QString& message) {
  live_.state = s;
  live_.message = message;
  qCInfo(lcPipeline, "%s: %s", stateName(s), qPrintable(message));
  publish();
  emit stateChanged(int(s), message);
}

void Pipeline::onDeviceInfo(const DeviceInfo& info) {
  live_.have_info = true;
  live_.info = info;
  store_.setLayout(info);
  const bool changed = !info_ || info_->boards.size() != info.boards.size() ||
                       !std::equal(info.boards.begin(), info.boards.end(), info_->boards.begin(),
                                   [](const BoardInfo& a, const BoardInfo& b) {
                                     return a.face == b.face && a.serial == b.serial;
                                   });
  info_ = info;
  if (changed || !fuser_) rebuildChain();
  if (fuser_) fuser_->onDeviceInfo(info);
  for (FrameSink* t : taps_) t->onDeviceInfo(info);
}

void Pipeline::rebuildChain() {
  if (!info_ || info_->boards.empty()) return;
  fusion::Mounting m = fusion::Mounting::defaultCube(int(info_->boards.size()));
  if (auto fromDevice = fusion::Mounting::fromDeviceInfo(*info_)) m = *fromDevice;
  finishApplier();  // the frames it still holds go out first, in order
  applier_.reset();
  live_.calibrated_boards = 0;
  live_.calibration_delay_s = 0;
  if (cal_) {
    // With latencies (the default) everything after the applier lags by the
    // largest one, as in rimu fuse --calibration (docs/calibration.md).
    applier_ = calLatency_ ? std::make_unique<calib::Applier>(*cal_, m, &calibrated_)
                           : std::make_unique<calib::Applier>(*cal_, m, &calibrated_,
                                                              calib::Applier::NoLatency{});
    live_.calibrated_boards = applier_->calibratedBoards();
    live_.calibration_delay_s = applier_->delay_s();
  }
  if (fuser_) takeFusionEvents();
  fuser_.reset();
  eventsSeen_ = 0;
  live_.fusion_error.clear();
  if (table_) {
    auto f = fusion::Fuser::create(m, *table_, {}, &fusedOut_);
    if (f) {
      fuser_ = std::move(*f);
      return;
    }
    live_.fusion_error = tr("the weight table does not fit this device (%1); equal weights")
                             .arg(QString::fromStdString(f.error().message));
  }
  auto f = fusion::Fuser::create(m, fusion::equalWeightTable(m, "equal weights (station)"), {},
                                 &fusedOut_);
  if (f)
    fuser_ = std::move(*f);
  else
    live_.fusion_error = QString::fromStdString(f.error().message);
}

void Pipeline::onSensorFrame(const SensorFrame& f) {
  if (f.t_s < seekFloor_s_) return;  // before the replay position sought
  if (!info_) {
    // A replayed file format without DEVICE_INFO (the CSV rimu decode
    // writes, an ST DataLog file): the boards the frame has, rate from the
    // data. (A RIMU stream's decoder holds frames until DEVICE_INFO.)
    DeviceInfo d;
    d.t_s = f.t_s;
    d.boards.resize(size_t(std::max(f.n_boards, 0)));
    onDeviceInfo(d);
  }
  if (applier_)
    applier_->onSensorFrame(f);  // -> calibrated_ -> consumeFrame()
  else
    consumeFrame(f);
}

void Pipeline::consumeFrame(const SensorFrame& f) {
  live_.device_t_s = f.t_s;
  live_.last_frame_host_s = bytesHost_s_;
  live_.n_boards = f.n_boards;
  for (int b = 0; b < f.n_boards; ++b) {
    const BoardSample& s = f.boards[size_t(b)];
    BoardHealth& h = live_.boards[size_t(b)];
    h.error_now = s.has(kBoardError);
    if (h.error_now) {
      ++h.errors;
      continue;
    }
    ++h.samples;
    h.last_sample_host_s = bytesHost_s_;
    if (!std::isnan(s.temp_degC)) h.temp_degC = s.temp_degC;
  }
  store_.addFrame(f);
  if (fuser_) {
    fuser_->onSensorFrame(f);
    takeFusionEvents();
  }
  for (FrameSink* t : taps_) t->onSensorFrame(f);
}

void Pipeline::FusedOut::onFusedSample(const FusedSample& s) {
  ++p->live_.fused_samples;
  p->store_.addFused(s);
}

void Pipeline::takeFusionEvents() {
  const auto& ev = fuser_->events();
  for (; eventsSeen_ < ev.size(); ++eventsSeen_) {
    const fusion::FdiEvent& e = ev[eventsSeen_];
    if (e.board < 0 || e.board >= kMaxBoards) continue;
    BoardHealth& h = live_.boards[size_t(e.board)];
    static const char* axes[] = {"x", "y", "z"};
    const QString what = QStringLiteral("%1.%2 %3")
                             .arg(QString::fromLatin1(fusion::sensorName(e.sensor)),
                                  QString::fromLatin1(axes[std::clamp(e.axis, 0, 2)]),
                                  QString::fromLatin1(fusion::faultReasonName(e.reason)));
    if (e.isolated) {
      ++h.isolations;
      h.last_isolation = what;
      ++live_.isolation_events;
    }
  }
}

void Pipeline::finishApplier() {
  if (applier_) applier_->finish();
}

void Pipeline::onStimSample(const StimSample& s) {
  if (s.t_s < seekFloor_s_) return;
  if (applier_)
    applier_->onStimSample(s);  // held in order with the frames while shifting
  else
    consumeStim(s);
}

void Pipeline::consumeStim(const StimSample& s) {
  ++live_.stim_samples;
  store_.addStim(s);
  for (FrameSink* t : taps_) t->onStimSample(s);
}

void Pipeline::onAhrsSample(const AhrsSample& a) {
  if (a.t_s < seekFloor_s_) return;
  if (applier_)
    applier_->onAhrsSample(a);
  else
    consumeAhrs(a);
}

void Pipeline::consumeAhrs(const AhrsSample& a) {
  ++live_.ahrs_samples;
  store_.addAhrs(a);
  for (FrameSink* t : taps_) t->onAhrsSample(a);  // the references (attitude, magnetometer)
}

void Pipeline::onEvent(const DeviceEvent& e) {
  ++live_.events;
  live_.last_event = QString::fromStdString(e.text);
  for (FrameSink* t : taps_) t->onEvent(e);
}

void Pipeline::onAck(const Ack& a) {
  for (FrameSink* t : taps_) t->onAck(a);
}

void Pipeline::addTap(FrameSink* tap) {
  if (std::find(taps_.begin(), taps_.end(), tap) == taps_.end()) taps_.push_back(tap);
}

void Pipeline::removeTap(FrameSink* tap) { std::erase(taps_, tap); }

// --- fusion table and calibration -------------------------------------------

void Pipeline::setWeightTable(const std::optional<fusion::WeightTable>& table,
                              const QString& name) {
  table_ = table;
  live_.weights = table ? name : QString();  // empty: equal weights (the panel says so)
  if (info_) rebuildChain();
  publish();
}

void Pipeline::setCalibration(const std::optional<calib::Calibration>& cal, const QString& name,
                              bool apply_latency) {
  cal_ = cal;
  calLatency_ = apply_latency;
  live_.calibration_delay_s = 0;
  live_.calibration = cal ? name : QString();
  live_.calibrated_boards = 0;
  if (info_) rebuildChain();
  publish();
}

// --- recording ----------------------------------------------------------------

void Pipeline::startRecording(const QString& dir) {
  if (recorder_) {
    emit recordingChanged(true, tr("already recording to %1").arg(live_.record_dir), true);
    return;
  }
  record::RecorderOptions opt;
  opt.dir = QDir::cleanPath(dir).toStdString();
  opt.source = {{"kind", "rimu-station"}, {"describe", live_.source.toStdString()}};
  opt.configuration = {{"tool", "rimu-station"}, {"tool_version", RIMU_VERSION}};
  const double now = hostNow_s();
  auto r = record::Recorder::create(opt, now);
  if (!r) {
    const QString why = QString::fromStdString(r.error().message);
    live_.record_error = why;
    publish();
    emit recordingChanged(false, tr("Cannot record: %1").arg(why), true);
    return;
  }
  recorder_ = std::move(*r);
  if (live_.state == HealthSnapshot::Streaming)
    recorder_->linkBack(now, live_.source.toStdString());
  live_.recording = true;
  live_.record_dir = QString::fromStdString(opt.dir);
  live_.record_start_s = now;
  live_.record_bytes = 0;
  live_.record_error.clear();
  recPoll_.start();
  publish();
  emit recordingChanged(true, tr("Recording to %1").arg(live_.record_dir), false);
}

void Pipeline::stopRecording(const QString& reason) {
  if (recorder_) finishRecording(reason.isEmpty() ? tr("stopped by the user") : reason, {});
}

void Pipeline::pollRecorder() {
  if (!recorder_) return;
  if (auto s = recorder_->poll(hostNow_s()); !s)
    finishRecording({}, QString::fromStdString(s.error().message));
}

void Pipeline::finishRecording(const QString& reason, const QString& error) {
  if (!recorder_) return;
  recPoll_.stop();
  const Status st = recorder_->close(hostNow_s(), reason.toStdString());
  QString failure = error;
  if (failure.isEmpty() && !st) failure = QString::fromStdString(st.error().message);
  live_.record_bytes = recorder_->bytes();
  recorder_.reset();
  {
    std::lock_guard lock(annMu_);  // its notes are in no open recording any more
    for (Annotation& a : annotations_) a.event = -1;
    ++annGen_;
  }
  live_.recording = false;
  live_.record_error = failure;
  publish();
  if (failure.isEmpty())
    emit recordingChanged(false, tr("Recording finished: %1 (%2)").arg(live_.record_dir, reason),
                          false);
  else
    emit recordingChanged(false, tr("Recording stopped: %1").arg(failure), true);
}

// --- annotations --------------------------------------------------------------

void Pipeline::annotate(const QString& text, double host_s) {
  Annotation a;
  a.device_t_s = live_.device_t_s;
  a.host_s = host_s;
  a.text = text;
  if (recorder_)
    if (auto ev = recorder_->annotate(host_s, a.device_t_s, text.toStdString()))
      a.event = int64_t(*ev);
  std::lock_guard lock(annMu_);
  a.id = nextAnnId_++;
  annotations_.push_back(a);
  ++annGen_;
}

void Pipeline::editAnnotation(uint64_t id, const QString& text, double host_s) {
  std::lock_guard lock(annMu_);
  for (Annotation& a : annotations_)
    if (a.id == id && !a.from_recording) {
      if (recorder_ && a.event >= 0)
        recorder_->editAnnotation(host_s, size_t(a.event), text.toStdString());
      a.text = text;
      a.edited = true;
      ++annGen_;
      return;
    }
}

void Pipeline::deleteAnnotation(uint64_t id, double host_s) {
  std::lock_guard lock(annMu_);
  for (size_t i = 0; i < annotations_.size(); ++i)
    if (annotations_[i].id == id && !annotations_[i].from_recording) {
      if (recorder_ && annotations_[i].event >= 0)
        recorder_->deleteAnnotation(host_s, size_t(annotations_[i].event));
      annotations_.erase(annotations_.begin() + std::ptrdiff_t(i));
      ++annGen_;
      return;
    }
}

std::vector<Annotation> Pipeline::annotations() const {
  std::lock_guard lock(annMu_);
  return annotations_;
}

uint64_t Pipeline::annotationGeneration() const {
  std::lock_guard lock(annMu_);
  return annGen_;
}

void Pipeline::loadRecordedAnnotations(const QString& path) {
  // A session directory (or its stream.rimu) has a manifest with the notes.
  const QFileInfo fi(path);
  const QString dir = fi.isDir() ? fi.absoluteFilePath() : fi.absolutePath();
  const QString manifest = QDir(dir).filePath(QString::fromLatin1(record::kManifestName));
  QFile f(manifest);
  if (!f.open(QIODevice::ReadOnly)) return;  // a plain recording: no notes
  auto m = record::parseManifest(f.readAll().toStdString(), manifest.toStdString());
  if (!m) {
    qCWarning(lcPipeline, "%s", m.error().message.c_str());
    return;
  }
  std::lock_guard lock(annMu_);
  for (const record::NoteView& n : record::currentNotes(*m)) {  // edits applied, deletions out
    Annotation a;
    a.device_t_s = n.note.device_t_s.value_or(kNaN);
    a.host_s = n.note.t_s;
    a.text = QString::fromStdString(n.note.text);
    a.from_recording = true;
    a.id = nextAnnId_++;
    a.edited = n.edited;
    annotations_.push_back(a);
  }
  ++annGen_;
}

// --- replay -------------------------------------------------------------------

void Pipeline::replayPlay() {
  if (auto* r = qobject_cast<link::ReplaySource*>(source_.get())) r->play();
  publish();
}

void Pipeline::replayPause() {
  if (auto* r = qobject_cast<link::ReplaySource*>(source_.get())) r->pause();
  publish();
}

void Pipeline::replaySetSpeed(double x) {
  if (auto* r = qobject_cast<link::ReplaySource*>(source_.get()))
    r->setSpeed(x > 0 ? x : std::numeric_limits<double>::infinity());
  publish();
}

void Pipeline::replaySeek(double t_s) {
  if (auto* r = qobject_cast<link::ReplaySource*>(source_.get())) r->seek(t_s);
}

void Pipeline::onSeeked(double t_s) {
  // The bytes continue from a packet boundary at or before t_s: a fresh
  // decoder (it waits for the next DEVICE_INFO, at least once a second),
  // empty plots, a fresh fuser, and nothing shown from before t_s.
  if (auto* replay = qobject_cast<link::ReplaySource*>(source_.get()))
    decoder_ = replay->makeDecoder();
  else
    decoder_ = std::make_unique<RimuDecoder>();
  store_.clear();
  if (fuser_) takeFusionEvents();
  fuser_.reset();
  applier_.reset();  // what it held is from before the seek; rebuilt at DEVICE_INFO
  info_.reset();
  eventsSeen_ = 0;
  seekFloor_s_ = t_s;
  live_.device_t_s = kNaN;
  publish();
  // A seek after the end of the file goes on playing.
  if (live_.state == HealthSnapshot::Finished)
    setState(HealthSnapshot::Streaming,
             tr("replaying %1 from %2 s").arg(live_.source).arg(t_s, 0, 'f', 1));
}

}  // namespace rimu::session
