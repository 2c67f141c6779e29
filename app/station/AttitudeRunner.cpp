// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/AttitudeRunner.h"

#include <QDateTime>
#include <QFile>
#include <QFileInfo>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <variant>

#include "attitude/AttitudeFeeder.h"
#include "attitude/AttitudeView.h"
#include "attitude/ReferencePairing.h"
#include "formats/FormatDetect.h"
#include "fusion/EqualWeights.h"
#include "fusion/Fuser.h"
#include "fusion/Mounting.h"
#include "record/RecordingReader.h"
#include "session/Session.h"

namespace rimu::station {

using widgets::AttitudeSnapshot;

namespace {
constexpr double kDeg = std::numbers::pi / 180;
int64_t nowMs() { return QDateTime::currentMSecsSinceEpoch(); }
// AHRS samples waiting for an estimate at or after their time stamp.
constexpr size_t kMaxPending = 4096;
// Pairs needed before the delay search runs.
constexpr size_t kAlignMinPairs = 100;
// Device seconds without an AHRS sample after which the stream "has none".
constexpr double kAhrsSilence_s = 3.0;
constexpr int kBins = 41;

// The filters' mounting: DEVICE_INFO's, else the reference cube of its board count.
fusion::Mounting mountingOf(const DeviceInfo& info) {
  if (auto fromDevice = fusion::Mounting::fromDeviceInfo(info)) return *fromDevice;
  return fusion::Mounting::defaultCube(std::max(1, int(info.boards.size())));
}

// The filters' parameters: the defaults with the request's declination and latitude.
attitude::EskfParams paramsOf(const widgets::AttitudeRequest& r) {
  attitude::EskfParams p;
  p.declination_rad = r.declination_deg * kDeg;
  if (std::isfinite(r.latitude_deg)) {
    p.latitude_rad = r.latitude_deg * kDeg;
    p.earth_rate = true;
  }
  return p;
}

}  // namespace

// On the pipeline thread: copies the frames the filters need, nothing more.
class AttitudeRunner::Tap final : public FrameSink {
 public:
  using Item = std::variant<DeviceInfo, SensorFrame, StimSample, AhrsSample>;
  template <class T>
  void push(const T& v) {
    std::lock_guard lock(mu);
    if (queue.size() >= kMaxQueued) {
      ++dropped;
      return;
    }
    queue.emplace_back(v);
  }
  void onDeviceInfo(const DeviceInfo& i) override { push(i); }
  void onSensorFrame(const SensorFrame& f) override { push(f); }
  void onStimSample(const StimSample& s) override { push(s); }
  void onAhrsSample(const AhrsSample& s) override { push(s); }
  std::mutex mu;
  std::vector<Item> queue;
  uint64_t dropped = 0;
};

// One filter and the pairing of its estimates with the reference.
struct AttitudeRunner::Engine {
  static constexpr attitude::ReferencePairing::Limits kLimits{
      .max_pairs = kMaxPairs, .max_pending = kMaxPending, .history_s = 5.0};
  std::string label;
  std::unique_ptr<attitude::AttitudeFeeder> feeder;
  std::unique_ptr<fusion::Fuser> fuser;
  std::unique_ptr<attitude::FeederInput> input;
  // The primary keeps every pair (plots, trends, the delay search), the
  // others only the differences.
  attitude::ReferencePairing pairing{false, kLimits};
};

AttitudeRunner::AttitudeRunner(session::Session& session, QObject* parent)
    : QObject(parent), session_(session), tap_(std::make_unique<Tap>()) {
  work_ = std::make_unique<PollingWorker>(
      QStringLiteral("rimu.attitude"), 50, [this] { drain(); }, [this] { publish(true); });
  worker_ = work_->object();
  session_.addTap(tap_.get());
}

AttitudeRunner::~AttitudeRunner() {
  smoothCancel_ = true;
  if (smoothThread_.joinable()) smoothThread_.join();
  session_.removeTap(tap_.get());  // blocks until the pipeline lets go
  work_->stop();                   // before the members its jobs use go
}

Status AttitudeRunner::configure(const widgets::AttitudeRequest& r,
                                 std::optional<fusion::WeightTable> table) {
  return configureWith(r, true, std::move(table));
}

Status AttitudeRunner::setRequest(const widgets::AttitudeRequest& r) {
  return configureWith(r, false, std::nullopt);
}

Status AttitudeRunner::configureWith(const widgets::AttitudeRequest& r, bool setTable,
                                     std::optional<fusion::WeightTable> table) {
  if (r.source != "fused" && r.source != "stim") {
    auto s = attitude::AttitudeFeeder::checkSource(r.source);
    if (!s || r.source == "imu" || r.source == "auto")
      return Error{"attitude: unknown source \"" + r.source + "\" (expected fused, bN or stim)"};
  }
  if (std::isfinite(r.latitude_deg) && std::abs(r.latitude_deg) > 90)
    return Error{"attitude: latitude " + std::to_string(r.latitude_deg) +
                 " deg out of range (expected -90..90)"};
  if (!(r.window_s > 0)) return Error{"attitude: the statistics window must be positive"};
  // On the worker, in order with setWeightTable(): a request keeps whatever
  // table the jobs before it left.
  QMetaObject::invokeMethod(worker_, [this, r, setTable, t = std::move(table)]() mutable {
    {
      std::lock_guard lock(mu_);
      request_ = r;
      if (setTable) {
        table_ = std::move(t);
        tableName_.clear();
      }
      rebuild();
    }
    publish(true);  // takes mu_ itself
  });
  return okStatus();
}

void AttitudeRunner::setWeightTable(const std::optional<fusion::WeightTable>& table,
                                    const QString& name) {
  QMetaObject::invokeMethod(worker_, [this, table, n = name.toStdString()] {
    {
      std::lock_guard lock(mu_);
      const bool same = table_.has_value() == table.has_value() && (!table || *table_ == *table);
      tableName_ = table ? n : std::string();
      if (!same) {
        table_ = table;
        rebuild();
      }
    }
    publish(true);
  });
}

void AttitudeRunner::reset() {
  QMetaObject::invokeMethod(worker_, [this] {
    {
      std::lock_guard lock(mu_);
      rebuild();
    }
    publish(true);
  });
}

void AttitudeRunner::setAlignTime(bool on) {
  QMetaObject::invokeMethod(worker_, [this, on] {
    {
      std::lock_guard lock(mu_);
      request_.align_time = on;
      if (!on) {
        applyLag(0);
        lagKnown_ = false;
        alignNote_.clear();
      } else {
        lastAlign_ms_ = 0;  // estimate at the next publish
      }
    }
    publish(true);
  });
}

void AttitudeRunner::applyLag(double lag_s) {
  lag_s_ = lag_s;
  for (auto& e : engines_) e->pairing.setLag(lag_s);
}

void AttitudeRunner::align() {
  if (!request_.align_time || primary_ < 0) return;
  const attitude::ReferencePairing& pairing = engines_[size_t(primary_)]->pairing;
  if (pairing.pairs().size() < kAlignMinPairs) return;
  const auto o = attitude::searchReferenceDelay(
      pairing.pairs(),
      {.max_delay_s = kMaxDelay_s, .span_s = kAlignSpan_s, .min_rate_dps = kAlignMinRate_dps});
  if (!o) {
    alignNote_ = o.error().message;
    return;
  }
  const double lag = std::clamp(lag_s_ + o->offset_s, -kMaxDelay_s, kMaxDelay_s);
  if (std::abs(lag - lag_s_) > 1e-4 || !lagKnown_) applyLag(lag);
  lagKnown_ = true;
  char buf[200];
  std::snprintf(buf, sizeof buf, "cross-correlation of the angle rates over the last %.0f s",
                o->span_s);
  alignNote_ = buf;
}

void AttitudeRunner::setPlotSpan(double span_s) {
  QMetaObject::invokeMethod(worker_, [this, span_s] {
    {
      std::lock_guard lock(mu_);
      request_.plot_span_s = std::max(0.0, span_s);
    }
    publish(true);
  });
}

Status AttitudeRunner::loadMagCalibration(const QString& path) {
  std::optional<attitude::MagCalibration> cal;
  std::string name;
  if (!path.isEmpty()) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
      return Error{"cannot read " + path.toStdString() + ": " + f.errorString().toStdString()};
    const QByteArray text = f.readAll();
    auto c = attitude::MagCalibration::fromJson(text.toStdString());
    if (!c) return Error{path.toStdString() + ": " + c.error().message};
    cal = *c;
    name = QFileInfo(path).fileName().toStdString();
  }
  QMetaObject::invokeMethod(worker_, [this, cal, name] {
    {
      std::lock_guard lock(mu_);
      magCal_ = cal;
      magCalName_ = name;
      rebuild();
    }
    publish(true);
  });
  return okStatus();
}

void AttitudeRunner::attach(widgets::AttitudeView* view) {
  const auto apply = [this, view] {
    if (const Status st = setRequest(view->request()); !st)
      view->showError(QString::fromStdString(st.error().message));
  };
  connect(view, &widgets::AttitudeView::requestChanged, this, apply);
  connect(view, &widgets::AttitudeView::resetRequested, this, apply);
  connect(view, &widgets::AttitudeView::plotSpanChanged, this,
          [this](double s) { setPlotSpan(s); });
  connect(view, &widgets::AttitudeView::alignTimeChanged, this,
          [this](bool on) { setAlignTime(on); });
  connect(view, &widgets::AttitudeView::smoothRequested, this, [this, view] {
    if (const Status st = smoothReplay(); !st)
      view->showError(QString::fromStdString(st.error().message));
  });
  connect(view, &widgets::AttitudeView::magCalibrationChosen, this,
          [this, view](const QString& path) {
            if (const Status st = loadMagCalibration(path); !st)
              view->showError(QString::fromStdString(st.error().message));
          });
  apply();
}

AttitudeSnapshot AttitudeRunner::snapshot() const {
  AttitudeSnapshot s;
  {
    std::lock_guard lock(snapMu_);
    s = snap_;
  }
  std::lock_guard lock(smoothMu_);
  s.replay = !replayFile_.empty();
  s.smoothed = smoothed_;
  return s;
}

void AttitudeRunner::setReplayFile(const QString& path) {
  std::lock_guard lock(smoothMu_);
  replayFile_ = path.toStdString();
}

Status AttitudeRunner::smoothReplay() {
  std::string file;
  {
    std::lock_guard lock(smoothMu_);
    file = replayFile_;
  }
  if (file.empty())
    return Error{"attitude: smoothing needs a replayed recording (Device: Replay a file)"};
  smoothCancel_ = true;
  if (smoothThread_.joinable()) smoothThread_.join();
  smoothCancel_ = false;
  widgets::AttitudeRequest r;
  std::optional<fusion::WeightTable> table;
  std::optional<attitude::MagCalibration> cal;
  double lag = 0;
  {
    std::lock_guard lock(mu_);
    r = request_;
    table = table_;
    cal = magCal_;
    lag = lag_s_;
  }
  {
    std::lock_guard lock(smoothMu_);
    smoothed_ = {};
    smoothed_.state = widgets::SmoothedReplay::Running;
    smoothed_.file = file;
  }
  smoothThread_ =
      std::thread([this, file, r, table, cal, lag] { smoothJob(file, r, table, cal, lag); });
  return okStatus();
}

namespace {

// The decoded recording into two filters of the same source (one online,
// one smoothing), built at the first DEVICE_INFO as the live view builds
// its primary filter; the AHRS samples kept as the reference.
class SmoothSink final : public FrameSink {
 public:
  SmoothSink(const widgets::AttitudeRequest& r, std::optional<fusion::WeightTable> table,
             std::optional<attitude::MagCalibration> cal, const std::atomic<bool>& cancel)
      : r_(r), table_(std::move(table)), cal_(std::move(cal)), cancel_(cancel) {}

  struct Run {
    std::unique_ptr<attitude::AttitudeFeeder> feeder;
    std::unique_ptr<fusion::Fuser> fuser;
    std::unique_ptr<attitude::FeederInput> input;
    std::vector<attitude::AttitudeEstimate> est;
  };
  Run online, smoothed;
  std::vector<std::pair<double, attitude::HprDeg>> refs;
  std::string error;

  void onDeviceInfo(const DeviceInfo& info) override {
    if (cancel_) return;
    if (!online.feeder && error.empty()) build(info);
    for (Run* run : {&online, &smoothed})
      if (run->input) run->input->onDeviceInfo(info);
  }
  void onSensorFrame(const SensorFrame& f) override {
    if (cancel_) return;
    for (Run* run : {&online, &smoothed})
      if (run->input) run->input->onSensorFrame(f);
  }
  void onStimSample(const StimSample& s) override {
    if (cancel_) return;
    for (Run* run : {&online, &smoothed})
      if (run->input) run->input->onStimSample(s);
  }
  void onAhrsSample(const AhrsSample& a) override {
    if (!cancel_) refs.push_back({a.t_s, {a.heading_deg, a.pitch_deg, a.roll_deg}});
  }
  void finish() {
    for (Run* run : {&online, &smoothed}) {
      if (run->fuser) run->fuser->finish();
      if (run->feeder) run->feeder->finish();
    }
  }

 private:
  void build(const DeviceInfo& info) {
    const fusion::Mounting m = mountingOf(info);
    const attitude::EskfParams p = paramsOf(r_);
    const bool fused = r_.source == "fused";
    const fusion::WeightTable w =
        table_ ? *table_ : fusion::equalWeightTable(m, "equal weights (station)");
    for (Run* run : {&online, &smoothed}) {
      run->feeder = std::make_unique<attitude::AttitudeFeeder>(p, r_.source, m);
      if (cal_) run->feeder->setMagCalibration(*cal_);
      run->feeder->setSmoothing(run == &smoothed);
      if (fused) {
        auto f = fusion::Fuser::create(m, w, {}, run->feeder.get());
        if (!f) {
          error = "the weight table does not fit the recording: " + f.error().message;
          online = {};
          smoothed = {};
          return;
        }
        run->fuser = std::move(*f);
      }
      std::vector<attitude::AttitudeEstimate>* out = &run->est;
      run->feeder->setEstimateCallback(
          [out](const attitude::AttitudeEstimate& e) { out->push_back(e); });
      run->input = std::make_unique<attitude::FeederInput>(run->fuser.get(), run->feeder.get());
    }
  }
  widgets::AttitudeRequest r_;
  std::optional<fusion::WeightTable> table_;
  std::optional<attitude::MagCalibration> cal_;
  const std::atomic<bool>& cancel_;
};

// The estimates and the references in time order through the live pairing
// (the reference compared with the estimate interpolated at its time + lag).
std::array<attitude::DiffStats, 3> compareWithReference(
    const std::vector<attitude::AttitudeEstimate>& est,
    const std::vector<std::pair<double, attitude::HprDeg>>& refs, double lag_s, size_t& pairs) {
  attitude::ReferencePairing::Limits lim;
  lim.max_pairs = std::max<size_t>(refs.size(), 1);
  attitude::ReferencePairing pairing(false, lim);
  pairing.setLag(lag_s);
  size_t i = 0;
  for (const auto& [t, hpr] : refs) {
    while (i < est.size() && est[i].t_s <= t + lag_s + 1.0) pairing.addEstimate(est[i++]);
    pairing.addReference(t, hpr);
  }
  while (i < est.size()) pairing.addEstimate(est[i++]);
  pairs = pairing.compared();
  const auto d = pairing.differences();
  return {attitude::diffStats(d[0]), attitude::diffStats(d[1]), attitude::diffStats(d[2])};
}

}  // namespace

void AttitudeRunner::smoothJob(std::string file, widgets::AttitudeRequest r,
                               std::optional<fusion::WeightTable> table,
                               std::optional<attitude::MagCalibration> magCal, double lag_s) {
  widgets::SmoothedReplay out;
  out.file = file;
  out.state = widgets::SmoothedReplay::Failed;
  auto reader = record::RecordingReader::open(file, formats::Format::Auto, {});
  if (!reader) {
    out.message = reader.error().message;
  } else {
    SmoothSink sink(r, std::move(table), std::move(magCal), smoothCancel_);
    const Status st = reader->decodeInto(sink);
    sink.finish();
    if (smoothCancel_) return;  // a newer job or the destructor: say nothing
    if (!st) {
      out.message = st.error().message;
    } else if (!sink.error.empty()) {
      out.message = sink.error;
    } else if (sink.online.est.empty()) {
      out.message = "no samples of source " + r.source + " in the recording";
    } else if (sink.refs.empty()) {
      out.message = "the recording has no AHRS reference to compare with";
    } else {
      size_t pOnline = 0, pSmoothed = 0;
      out.online = compareWithReference(sink.online.est, sink.refs, lag_s, pOnline);
      out.smoothed = compareWithReference(sink.smoothed.est, sink.refs, lag_s, pSmoothed);
      out.pairs = std::min(pOnline, pSmoothed);
      out.state = widgets::SmoothedReplay::Done;
    }
  }
  std::lock_guard lock(smoothMu_);
  smoothed_ = out;
}

void AttitudeRunner::rebuild() {
  engines_.clear();
  primary_ = weighted_ = mean_ = -1;
  boards_.clear();
  lastRef_ = {widgets::kNoAngle, widgets::kNoAngle, widgets::kNoAngle};
  if (!info_) return;
  const int n = int(info_->boards.size());
  const fusion::Mounting m = mountingOf(*info_);
  const attitude::EskfParams p = paramsOf(request_);
  errors_.clear();
  auto add = [&](const std::string& label, const std::string& source,
                 const fusion::WeightTable* table) -> int {
    auto e = std::make_unique<Engine>();
    e->label = label;
    e->feeder = std::make_unique<attitude::AttitudeFeeder>(p, source, m);
    if (table) {
      auto f = fusion::Fuser::create(m, *table, {}, e->feeder.get());
      if (!f) {
        errors_ += label + ": " + f.error().message + "; ";
        return -1;
      }
      e->fuser = std::move(*f);
    }
    Engine* raw = e.get();
    e->feeder->setEstimateCallback(
        [raw](const attitude::AttitudeEstimate& est) { raw->pairing.addEstimate(est); });
    e->input = std::make_unique<attitude::FeederInput>(e->fuser.get(), e->feeder.get());
    e->input->onDeviceInfo(*info_);
    e->pairing.setLag(lag_s_);
    engines_.push_back(std::move(e));
    return int(engines_.size()) - 1;
  };
  if (n > 0) {
    if (table_) weighted_ = add("weighted fused", "fused", &*table_);
    const fusion::WeightTable eq = fusion::equalWeightTable(m, "equal weights (station)");
    mean_ = add("mean fused", "fused", &eq);
    for (int b = 0; b < n; ++b)
      boards_.push_back(add("b" + std::to_string(b + 1), "b" + std::to_string(b + 1), nullptr));
  }
  int stim = -1;
  if (info_->hasStim()) stim = add("stim", "stim", nullptr);
  const std::string& s = request_.source;
  if (s == "fused")
    primary_ = weighted_ >= 0 ? weighted_ : mean_;
  else if (s == "stim")
    primary_ = stim;
  else if (const int b = std::atoi(s.c_str() + 1); b >= 1 && b <= int(boards_.size()))
    primary_ = boards_[size_t(b - 1)];
  if (primary_ >= 0) {
    Engine& e = *engines_[size_t(primary_)];
    e.pairing = attitude::ReferencePairing(true, Engine::kLimits);  // keeps every pair
    e.pairing.setLag(lag_s_);
    // The calibration belongs to the primary source's magnetometer (both
    // fused filters share the fused field).
    if (magCal_) {
      e.feeder->setMagCalibration(*magCal_);
      if (s == "fused")
        for (int i : {weighted_, mean_})
          if (i >= 0) engines_[size_t(i)]->feeder->setMagCalibration(*magCal_);
    }
  }
}

void AttitudeRunner::drain() {
  std::vector<Tap::Item> batch;
  {
    std::lock_guard lock(tap_->mu);
    batch.swap(tap_->queue);
  }
  {
    std::lock_guard lock(mu_);
    for (const Tap::Item& item : batch) {
      if (const auto* info = std::get_if<DeviceInfo>(&item)) {
        const bool changed = !info_ || info_->boards.size() != info->boards.size() ||
                             info_->hasStim() != info->hasStim();
        info_ = *info;
        if (changed)
          rebuild();
        else
          for (auto& e : engines_) e->input->onDeviceInfo(*info);
      } else if (const auto* f = std::get_if<SensorFrame>(&item)) {
        haveData_ = true;
        lastT_ = f->t_s;
        for (auto& e : engines_) e->input->onSensorFrame(*f);
      } else if (const auto* st = std::get_if<StimSample>(&item)) {
        for (auto& e : engines_) e->input->onStimSample(*st);
      } else if (const auto* a = std::get_if<AhrsSample>(&item)) {
        if (!(a->status & 1u) || !std::isfinite(a->heading_deg) || !std::isfinite(a->pitch_deg) ||
            !std::isfinite(a->roll_deg))
          continue;
        haveAhrs_ = true;
        lastAhrsT_ = a->t_s;
        lastRef_ = {attitude::wrap180(a->heading_deg), a->pitch_deg, a->roll_deg};
        for (auto& e : engines_) e->pairing.addReference(a->t_s, lastRef_);
      }
    }
  }
  publish(false);
}

void AttitudeRunner::publish(bool force) {
  const int64_t now = nowMs();
  if (!force && now - lastPublish_ms_ < 1000) return;
  lastPublish_ms_ = now;
  AttitudeSnapshot s;
  std::array<std::vector<double>, 3> primaryDiff;
  std::vector<double> t, est[3], ref[3];
  {
    std::lock_guard lock(mu_);
    if (request_.align_time && (force || now - lastAlign_ms_ >= kAlignEvery_ms)) {
      lastAlign_ms_ = now;
      align();
    }
    s.align_time = request_.align_time;
    s.ref_delay_s = request_.align_time && lagKnown_ ? -lag_s_ : widgets::kNoAngle;
    s.align_note = alignNote_;
    s.source = request_.source;
    s.window_s = request_.window_s;
    s.mag_cal = magCalName_;
    s.error = errors_;
    s.have_data = haveData_;
    s.t_s = lastT_;
    s.have_ahrs = haveAhrs_ && std::isfinite(lastT_) && lastT_ - lastAhrsT_ < kAhrsSilence_s;
    s.ref_deg = lastRef_;
    s.sources.push_back("fused");
    for (size_t b = 0; b < boards_.size(); ++b) s.sources.push_back("b" + std::to_string(b + 1));
    if (info_ && info_->hasStim()) s.sources.push_back("stim");
    s.fused = request_.source == "fused";
    s.weights = !s.fused || weighted_ < 0 ? std::string()
                : !tableName_.empty()     ? tableName_
                                          : "weights view table (" +
                                            std::string(fusion::methodName(table_->method)) + ")";
    s.source_missing = info_ && primary_ < 0;
    if (primary_ >= 0) {
      const Engine& e = *engines_[size_t(primary_)];
      s.initialised = e.feeder->filter().initialised();
      if (e.pairing.last().valid) {
        const Eigen::Vector3d v = attitude::headingPitchRoll(e.pairing.last().q_nb) / kDeg;
        s.est_deg = {v[0], v[1], v[2]};
        const Eigen::Vector3d b = e.pairing.last().bias_radps / kDeg;
        s.bias_dps = {b[0], b[1], b[2]};
      }
      const auto& pairs = e.pairing.pairs();
      const size_t n = pairs.size();
      t.reserve(n);
      for (auto& v : est) v.reserve(n);
      for (auto& v : ref) v.reserve(n);
      for (const attitude::PairedAttitude& p : pairs) {
        t.push_back(p.t_s);
        for (size_t k = 0; k < 3; ++k) {
          est[k].push_back(p.est_deg[k]);
          ref[k].push_back(p.ref_deg[k]);
        }
      }
      primaryDiff = e.pairing.differences();
    }
    // Distribution comparison.
    auto addDist = [&](int i, AttitudeSnapshot::Distribution::Kind kind) {
      if (i < 0) return;
      AttitudeSnapshot::Distribution d;
      d.kind = kind;
      const auto diff = engines_[size_t(i)]->pairing.differences();
      for (size_t k = 0; k < 3; ++k) {
        d.stats[k] = attitude::diffStats(diff[k]);
        d.density_pct[k] = diff[k];  // raw for now: binned below
      }
      s.distributions.push_back(std::move(d));
    };
    addDist(weighted_, AttitudeSnapshot::Distribution::Weighted);
    addDist(mean_, AttitudeSnapshot::Distribution::Mean);
    int best = -1;
    if (weighted_ >= 0 && table_) {
      // A priori: the lowest gyro white noise N (mean over body axes).
      double bestN = std::numeric_limits<double>::infinity();
      for (size_t b = 0; b < boards_.size() && b < table_->noise[0].size(); ++b) {
        double sum = 0;
        int k = 0;
        for (const auto& ax : table_->noise[0][b])
          if (ax.N) sum += *ax.N, ++k;
        if (k == 3 && sum / 3 < bestN) {
          bestN = sum / 3;
          best = int(b);
        }
      }
      if (best >= 0) {
        s.best_by_noise = true;
        // rad/s/sqrt(Hz) -> deg/sqrt(h): x (180/pi) x 60 (IEEE 952 ARW units).
        s.best_arw_deg_rth = bestN / kDeg * 60;
      }
    }
    if (best < 0) {
      double bestRmse = std::numeric_limits<double>::infinity();
      for (size_t b = 0; b < boards_.size(); ++b) {
        if (boards_[b] < 0) continue;
        const auto diff = engines_[size_t(boards_[b])]->pairing.differences();
        const attitude::DiffStats st = attitude::diffStats(diff[0]);
        if (st.n > 0 && st.rmse < bestRmse) {
          bestRmse = st.rmse;
          best = int(b);
        }
      }
    }
    if (best >= 0) {
      s.best_board = "b" + std::to_string(best + 1);
      addDist(boards_[size_t(best)], AttitudeSnapshot::Distribution::BestBoard);
    }
  }
  // The rest outside the lock (the worker's own data now).
  for (size_t k = 0; k < 3; ++k) {
    s.stats[k] = attitude::diffStats(primaryDiff[k]);
    double half = 0.05;
    for (const auto& d : s.distributions)
      if (d.stats[k].n > 0) half = std::max(half, std::abs(d.stats[k].mean) + 4 * d.stats[k].std);
    half = std::min(half, 45.0);
    s.bin_center_deg[k].resize(kBins);
    for (int i = 0; i < kBins; ++i)
      s.bin_center_deg[k][size_t(i)] = -half + (i + 0.5) * 2 * half / kBins;
    for (auto& d : s.distributions)
      d.density_pct[k] = attitude::centredHistogram(d.density_pct[k], half, kBins);
  }
  if (!t.empty()) {
    s.kept_s = t.back() - t.front();
    const std::vector<double> he = attitude::unwrapDeg(est[0]), hr = attitude::unwrapDeg(ref[0]);
    s.trend_est_mdegps[0] = attitude::linearTrend(t, he) * 1000;
    s.trend_ref_mdegps[0] = attitude::linearTrend(t, hr) * 1000;
    for (size_t k = 1; k < 3; ++k) {
      s.trend_est_mdegps[k] = attitude::linearTrend(t, est[k]) * 1000;
      s.trend_ref_mdegps[k] = attitude::linearTrend(t, ref[k]) * 1000;
    }
    s.heading_offset_deg = attitude::circularMeanDeg(primaryDiff[0]);
    for (size_t k = 0; k < 3; ++k)
      s.windows[k] = attitude::windowStats(t, est[k], ref[k], primaryDiff[k], s.window_s);
    // Plots: the newest plot span. Up to kMaxPlotPoints pairs as they are;
    // beyond, buckets of consecutive pairs, each drawn as its two extremes
    // in the order they occurred (at the bucket's first and last time), so
    // that a spike shows however long the span (min/max decimation).
    double span = 0;
    {
      std::lock_guard lock(mu_);
      span = request_.plot_span_s;
    }
    size_t first = 0;
    if (span > 0) first = size_t(std::lower_bound(t.begin(), t.end(), t.back() - span) - t.begin());
    const size_t count = t.size() - first;
    const std::vector<double>* cols[9] = {&est[0],         &est[1],         &est[2],
                                          &ref[0],         &ref[1],         &ref[2],
                                          &primaryDiff[0], &primaryDiff[1], &primaryDiff[2]};
    std::vector<double>* outs[9] = {&s.plot_est_deg[0],  &s.plot_est_deg[1],  &s.plot_est_deg[2],
                                    &s.plot_ref_deg[0],  &s.plot_ref_deg[1],  &s.plot_ref_deg[2],
                                    &s.plot_diff_deg[0], &s.plot_diff_deg[1], &s.plot_diff_deg[2]};
    if (count <= kMaxPlotPoints) {
      s.plot_t_s.assign(t.begin() + long(first), t.end());
      for (int c = 0; c < 9; ++c) outs[c]->assign(cols[c]->begin() + long(first), cols[c]->end());
    } else {
      const size_t buckets = kMaxPlotPoints / 2;
      for (size_t b = 0; b < buckets; ++b) {
        const size_t i0 = first + b * count / buckets, i1 = first + (b + 1) * count / buckets;
        if (i1 <= i0) continue;
        s.plot_t_s.push_back(t[i0]);
        s.plot_t_s.push_back(t[i1 - 1]);
        for (int c = 0; c < 9; ++c) {
          const std::vector<double>& v = *cols[c];
          size_t lo = i0, hi = i0;
          for (size_t i = i0; i < i1; ++i) {
            if (v[i] < v[lo]) lo = i;
            if (v[i] > v[hi]) hi = i;
          }
          outs[c]->push_back(v[std::min(lo, hi)]);
          outs[c]->push_back(v[std::max(lo, hi)]);
        }
      }
    }
  }
  std::lock_guard lock(snapMu_);
  s.version = snap_.version + 1;
  snap_ = std::move(s);
}

}  // namespace rimu::station
