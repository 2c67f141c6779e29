// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/CharacterizationRunner.h"

#include <QDateTime>
#include <atomic>
#include <cmath>

#include "record/Characterization.h"
#include "session/Session.h"
#include "station/Log.h"

namespace rimu::station {

using widgets::CharacterizationSnapshot;

// On the pipeline thread: copies the frames into a queue, nothing more.
class CharacterizationRunner::Tap final : public FrameSink {
 public:
  void onDeviceInfo(const DeviceInfo& info) override {
    if (!active.load(std::memory_order_relaxed)) return;
    std::lock_guard lock(mu);
    queue.emplace_back(info);
  }
  void onSensorFrame(const SensorFrame& f) override {
    if (!active.load(std::memory_order_relaxed)) return;
    std::lock_guard lock(mu);
    if (queue.size() >= kMaxQueued) {
      ++dropped;
      return;
    }
    queue.emplace_back(f);
  }
  std::mutex mu;
  std::vector<std::variant<DeviceInfo, SensorFrame>> queue;
  uint64_t dropped = 0;
  std::atomic<bool> active{false};  // queue only while a session runs
};

namespace {
int64_t nowMs() { return QDateTime::currentMSecsSinceEpoch(); }
constexpr size_t kMaxTempPoints = 4000;

CharacterizationSnapshot::Phase phaseOf(record::CharacterizationProgress::Phase p) {
  using In = record::CharacterizationProgress::Phase;
  using Out = CharacterizationSnapshot::Phase;
  switch (p) {
    case In::WaitingForDevice:
      return Out::WaitingForDevice;
    case In::WarmingUp:
      return Out::WarmingUp;
    case In::Measuring:
      return Out::Measuring;
    case In::Done:
      return Out::Done;
  }
  return Out::Idle;
}
}  // namespace

CharacterizationRunner::CharacterizationRunner(session::Session& session, QObject* parent)
    : QObject(parent), session_(session), tap_(std::make_unique<Tap>()) {
  work_ = std::make_unique<PollingWorker>(QStringLiteral("rimu.characterization"), 50,
                                          [this] { drain(); });
  worker_ = work_->object();
  session_.addTap(tap_.get());
}

CharacterizationRunner::~CharacterizationRunner() {
  session_.removeTap(tap_.get());  // blocks until the pipeline lets go
  work_->stop();                    // before the members its jobs use go
}

Status CharacterizationRunner::start(const widgets::CharacterizationRequest& request) {
  record::CharacterizationOptions opt;
  opt.duration_s = request.duration_s;
  opt.skip_warmup = request.skip_warmup;
  auto engine = record::Characterization::create(opt);
  if (!engine) return engine.error();
  {
    std::lock_guard lock(tap_->mu);
    tap_->queue.clear();
    tap_->dropped = 0;
    tap_->active = true;
  }
  {
    std::lock_guard lock(engineMu_);
    engine_ = std::move(*engine);
    request_ = request;
    stopped_ = false;
    tempT_.clear();
    temp_.clear();
    tempStep_s_ = std::max(1.0, (request.duration_s + opt.max_warmup_s) / double(kMaxTempPoints));
    nextTemp_s_ = 0;
    lastData_s_ = 0;
    lastWall_ms_ = nowMs();
    speed_ = 1;
  }
  qCInfo(lcCharacterization, "session started: %g s of Allan data, warm-up %s",
         request.duration_s, request.skip_warmup ? "skipped" : "detected");
  QMetaObject::invokeMethod(worker_, [this] { publish(true); });
  return okStatus();
}

void CharacterizationRunner::stop() {
  {
    std::lock_guard lock(engineMu_);
    stopped_ = true;
  }
  tap_->active = false;
  qCInfo(lcCharacterization, "session stopped by the user");
  QMetaObject::invokeMethod(worker_, [this] { publish(true); });
}

void CharacterizationRunner::requestAllanJson() {
  const uint64_t job = ++allanJob_;
  QMetaObject::invokeMethod(worker_, [this, job] {
    auto keepGoing = [this, job](size_t done, size_t total) {
      if (cancelledJob_.load() >= job) return false;
      emit allanJsonProgress(int(done), int(total));
      return true;
    };
    Result<std::string> r = Error{"no Allan curves yet: run a characterization session first"};
    bool cancelled = cancelledJob_.load() >= job;
    if (!cancelled) {
      std::lock_guard lock(engineMu_);
      if (engine_ && !engine_->curves().empty()) {
        auto doc = engine_->allanJson("station session", keepGoing);
        if (doc)
          r = doc->dump(2);
        else
          cancelled = true;
      }
    }
    if (cancelled || cancelledJob_.load() >= job) {
      qCInfo(lcCharacterization, "noise parameters for the weights: cancelled by the user");
      emit allanJsonCancelled();
      return;
    }
    if (!r) qCWarning(lcCharacterization, "no parameters: %s", r.error().message.c_str());
    emit allanJsonReady(bool(r),
                        r ? QString::fromStdString(*r) : QString::fromStdString(r.error().message));
  });
}

void CharacterizationRunner::cancelAllanJson() { cancelledJob_.store(allanJob_.load()); }

bool CharacterizationRunner::running() const {
  std::lock_guard lock(engineMu_);
  return engine_ && !stopped_ && !engine_->done() && engine_->error().empty();
}

CharacterizationSnapshot CharacterizationRunner::snapshot() const {
  std::lock_guard lock(snapMu_);
  return snap_;
}

Result<std::string> CharacterizationRunner::allanJson() const {
  std::lock_guard lock(engineMu_);
  if (!engine_ || engine_->curves().empty())
    return Error{"no Allan curves yet: run a characterization session first"};
  return engine_->allanJson("station session").dump(2);
}

void CharacterizationRunner::drain() {
  std::vector<std::variant<DeviceInfo, SensorFrame>> batch;
  {
    std::lock_guard lock(tap_->mu);
    batch.swap(tap_->queue);
  }
  {
    std::lock_guard lock(engineMu_);
    if (engine_ && !stopped_) {
      for (const auto& item : batch) {
        if (const auto* info = std::get_if<DeviceInfo>(&item)) {
          engine_->onDeviceInfo(*info);
          continue;
        }
        engine_->onSensorFrame(std::get<SensorFrame>(item));
        if (engine_->done()) {
          tap_->active = false;
          break;
        }
      }
      // Temperature history at most kMaxTempPoints points (the step doubles).
      const record::CharacterizationProgress p = engine_->progress();
      if (p.data_s >= nextTemp_s_ && !p.temp_degC.empty()) {
        if (tempT_.size() >= kMaxTempPoints) {
          for (size_t i = 0; 2 * i < tempT_.size(); ++i) tempT_[i] = tempT_[2 * i];
          tempT_.resize((tempT_.size() + 1) / 2);
          for (auto& b : temp_) {
            for (size_t i = 0; 2 * i < b.size(); ++i) b[i] = b[2 * i];
            b.resize((b.size() + 1) / 2);
          }
          tempStep_s_ *= 2;
        }
        temp_.resize(p.temp_degC.size());
        tempT_.push_back(p.data_s);
        for (size_t b = 0; b < p.temp_degC.size(); ++b) temp_[b].push_back(p.temp_degC[b]);
        nextTemp_s_ = p.data_s + tempStep_s_;
      }
    }
  }
  publish(false);
}

void CharacterizationRunner::publish(bool force) {
  const int64_t now = nowMs();
  if (!force && now - lastPublish_ms_ < 1000) return;
  lastPublish_ms_ = now;
  CharacterizationSnapshot s;
  {
    std::lock_guard lock(engineMu_);
    if (engine_) {
      const record::CharacterizationProgress p = engine_->progress();
      s.phase = phaseOf(p.phase);
      if (!engine_->error().empty()) {
        s.phase = CharacterizationSnapshot::Phase::Failed;
        s.error = engine_->error();
      } else if (stopped_ && s.phase != CharacterizationSnapshot::Phase::Done) {
        s.phase = CharacterizationSnapshot::Phase::Failed;
        s.error = "stopped by the user";
      }
      s.data_s = p.data_s;
      s.warmup_s = p.warmup_s;
      s.measured_s = p.measured_s;
      s.duration_s = request_.duration_s;
      s.fraction = p.fraction;
      s.remaining_s = p.remaining_s;
      s.frames = p.frames;
      s.missing_frames = p.missing_frames;
      s.drift_degC_per_min = p.drift_degC_per_min;
      const double dt_s = double(now - lastWall_ms_) / 1000.0;
      if (dt_s > 0.5) {
        const double inst = (p.data_s - lastData_s_) / dt_s;
        speed_ = inst > 0 ? inst : speed_;
        lastData_s_ = p.data_s;
        lastWall_ms_ = now;
      }
      s.speed = speed_;
      s.channels = engine_->channelNames();
      if (!stopped_) s.curves = engine_->curves();
      s.temp_t_s = tempT_;
      s.temp_degC = temp_;
      for (const auto& b : engine_->temperatureStats()) s.settled_degC.push_back(b.settled_degC);
      s.warmup_note = engine_->settleNote();
      // The static check (motion, bumps) is a warning of the session too.
      const auto reps = engine_->motionReports();
      for (size_t i = 0; i < reps.size() && i < s.channels.size(); ++i)
        if (!reps[i].is_static) s.warnings.push_back(s.channels[i] + ": " + reps[i].text);
      const auto& w = engine_->warnings();
      for (size_t i = w.size() > 20 ? w.size() - 20 : 0; i < w.size(); ++i)
        s.warnings.push_back(w[i].text);
    }
  }
  // A stopped session keeps its last curves; no new fit.
  if (s.curves.empty() && !s.channels.empty()) {
    std::lock_guard lock(snapMu_);
    s.curves = snap_.curves;
    s.params = snap_.params;
  } else {
    fitAll(s);
  }
  std::lock_guard lock(snapMu_);
  s.version = snap_.version + 1;
  snap_ = std::move(s);
}

void CharacterizationRunner::fitAll(widgets::CharacterizationSnapshot& s) {
  // The fits outside the engine's lock: the pipeline's frames keep queueing.
  s.params.resize(s.curves.size());
  for (size_t i = 0; i < s.curves.size() && i < s.channels.size(); ++i) {
    if (s.curves[i].points.size() < 3) continue;
    const auto kind = s.channels[i].find(".acc.") != std::string::npos ? allan::SensorKind::Accel
                                                                       : allan::SensorKind::Gyro;
    auto params = allan::estimateNoiseParams(s.curves[i], kind);
    if (params) s.params[i] = *params;
  }
}

}  // namespace rimu::station
