// SPDX-License-Identifier: GPL-3.0-or-later
#include "session/Pipeline.h"

#include <QLoggingCategory>
#include <algorithm>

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

Pipeline::Pipeline(LiveStore& store, QObject* parent) : QObject(parent), store_(store) {}

Pipeline::~Pipeline() { endSource(); }

void Pipeline::start(const link::SourceSpec& spec) {
  endSource();
  store_.clear();
  decoder_ = std::make_unique<RimuDecoder>();
  source_ = link::makeSource(spec);
  live_ = HealthSnapshot{};
  live_.source = source_->describe();
  source_->setSink(this);
  connect(source_.get(), &link::Source::opened, this,
          [this] { setState(HealthSnapshot::Streaming, tr("connected to %1").arg(live_.source)); });
  connect(source_.get(), &link::Source::failed, this, [this](const QString& m) {
    if (decoder_) decoder_->finish(*this);
    setState(HealthSnapshot::Failed, m);
    // Not endSource(): we are inside the source's signal. Close it now, delete it later.
    source_->close();
    source_.release()->deleteLater();
  });
  connect(source_.get(), &link::Source::reconnecting, this,
          [this](const QString& m) { setState(HealthSnapshot::Connecting, m); });
  connect(source_.get(), &link::Source::finished, this, [this](const QString& m) {
    if (decoder_) decoder_->finish(*this);
    setState(HealthSnapshot::Finished, m);
  });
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
  setState(HealthSnapshot::Idle, tr("disconnected from %1").arg(live_.source));
}

void Pipeline::write(const QByteArray& bytes) {
  if (source_) source_->write(bytes);
}

void Pipeline::onBytes(const uint8_t* p, size_t n) {
  if (!decoder_) return;
  live_.bytes += n;
  decoder_->feed(p, n, *this);
  publish();
}

void Pipeline::publish() {
  if (decoder_) live_.stats = decoder_->stats();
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
  for (FrameSink* t : taps_) t->onDeviceInfo(info);
}

void Pipeline::onSensorFrame(const SensorFrame& f) {
  live_.device_t_s = f.t_s;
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
    if (!std::isnan(s.temp_degC)) h.temp_degC = s.temp_degC;
  }
  store_.addFrame(f);
  for (FrameSink* t : taps_) t->onSensorFrame(f);
}

void Pipeline::onStimSample(const StimSample& s) {
  ++live_.stim_samples;
  store_.addStim(s);
}

void Pipeline::onAhrsSample(const AhrsSample& a) {
  ++live_.ahrs_samples;
  store_.addAhrs(a);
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

}  // namespace rimu::session
