// SPDX-License-Identifier: GPL-3.0-or-later
#include "record/Characterization.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/Statistics.h"

namespace rimu::record {

using nlohmann::json;
using Phase = CharacterizationProgress::Phase;

namespace {
constexpr size_t kMaxWarnings = 1000;
// Device time jumps longer than this are a restart, not lost frames.
constexpr double kMaxGap_s = 3600;
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
}  // namespace

const char* phaseName(Phase p) {
  switch (p) {
    case Phase::WaitingForDevice:
      return "waiting for the device";
    case Phase::WarmingUp:
      return "warming up";
    case Phase::Measuring:
      return "measuring";
    case Phase::Done:
      return "done";
  }
  return "";
}

Result<std::unique_ptr<Characterization>> Characterization::create(
    const CharacterizationOptions& opt) {
  if (!(opt.duration_s > 0) || !std::isfinite(opt.duration_s))
    return Error{"the duration must be a positive number of seconds"};
  if (!(opt.warmup_window_s >= 1) || opt.warmup_window_s > 3600)
    return Error{"the warm-up window must be 1 .. 3600 s"};
  if (!(opt.warmup_threshold_degC_per_min > 0))
    return Error{"the warm-up drift threshold must be a positive number of degC/min"};
  if (!(opt.max_warmup_s >= 0)) return Error{"the longest warm-up must not be negative"};
  if (!(opt.stability_band_degC > 0)) return Error{"the stability band must be positive (degC)"};
  if (!(opt.autosave_interval_s > 0)) return Error{"the autosave interval must be positive (s)"};
  if (!(opt.confidence >= 0 && opt.confidence < 1))
    return Error{"the confidence level must be in [0, 1)"};
  for (int b : opt.boards)
    if (b < 1 || b > kMaxBoards)
      return Error{"board " + std::to_string(b) + " does not exist (boards are 1 .. 16)"};
  return std::unique_ptr<Characterization>(new Characterization(opt));
}

void Characterization::onDeviceInfo(const DeviceInfo& info) {
  if (!error_.empty()) return;
  const int n = int(info.boards.size());
  have_info_ = true;
  if (n_boards_ == 0) {
    if (!(info.rate_hz > 0)) {
      error_ = "DEVICE_INFO has no frame rate";
      return;
    }
    start(n, info.rate_hz);
    return;
  }
  if (n != n_boards_)
    error_ = "the device changed from " + std::to_string(n_boards_) + " to " + std::to_string(n) +
             " boards during the session";
  else if (std::abs(info.rate_hz - rate_hz_) > 1e-9 * rate_hz_)
    error_ = "the frame rate changed from " + std::to_string(rate_hz_) + " Hz to " +
             std::to_string(info.rate_hz) + " Hz during the session";
}

void Characterization::start(int n, double rate_hz) {
  {
    n_boards_ = n;
    rate_hz_ = rate_hz;
    if (opt_.boards.empty()) {
      for (int b = 0; b < n; ++b) sel_.push_back(b);
    } else {
      for (int b : opt_.boards) {
        if (b > n) {
          error_ = "board " + std::to_string(b) + " was chosen but the device has " +
                   std::to_string(n) + " boards";
          return;
        }
        sel_.push_back(b - 1);
      }
    }
    const size_t nb = size_t(n);
    const size_t ring = size_t(2 * std::llround(opt_.warmup_window_s));
    sum_.assign(nb, 0);
    n_.assign(nb, 0);
    seconds_.assign(nb, std::vector<double>(ring, kNaN));
    latest_.assign(nb, kNaN);
    drift_.assign(nb, kNaN);
    ref_.assign(nb, kNaN);
    tmin_.assign(nb, kNaN);
    tmax_.assign(nb, kNaN);
    tsum_.assign(nb, 0);
    tcount_.assign(nb, 0);
    outside_.assign(nb, false);
    static const char* kSensors[] = {"gyr", "acc"};
    static const char* kAxes[] = {"x", "y", "z"};
    for (int b : sel_)
      for (const char* s : kSensors)
        for (const char* a : kAxes)
          names_.push_back((source_prefix_ == "b" ? "b" + std::to_string(b + 1) : source_prefix_) +
                           "." + s + "." + a);
    values_.assign(names_.size(), kNaN);
    allan::StreamingOptions so;
    so.tau0_s = 1.0 / rate_hz_;
    so.confidence = opt_.confidence;
    auto a = allan::StreamingAllan::create(int(names_.size()), so);
    if (!a) {
      error_ = a.error().message;
      return;
    }
    allan_ = std::make_unique<allan::StreamingAllan>(std::move(*a));
    phase_ = opt_.skip_warmup ? Phase::Measuring : Phase::WarmingUp;
  }
}

namespace {
constexpr size_t kProbeFrames = 32;
}

void Characterization::probe(const SensorFrame& f) {
  if (!probe_.empty() && f.t_s <= probe_.back().t_s) return;
  probe_.push_back(f);
  if (probe_.size() < kProbeFrames) return;
  std::vector<double> t;
  t.reserve(probe_.size());
  for (const auto& p : probe_) t.push_back(p.t_s);
  const double dt = medianPositiveStep(t);  // every step is positive: see above
  if (!(dt > 0) || !std::isfinite(dt)) {
    error_ = "the recording has no DEVICE_INFO and its time stamps give no rate";
    return;
  }
  start(f.n_boards, 1.0 / dt);
  if (!error_.empty()) return;
  std::vector<SensorFrame> held;
  held.swap(probe_);
  for (const SensorFrame& h : held) onSensorFrame(h);
}

void Characterization::onImuSample(const ImuSample& s) {
  if (!error_.empty() || phase_ == Phase::Done) return;
  if (n_boards_ > 0 && source_prefix_ != "imu") return;  // a cube's session: not its channels
  source_prefix_ = "imu";
  SensorFrame f;
  f.t_s = s.t_s;
  f.n_boards = 1;
  BoardSample& b = f.boards[0];
  b.gyr_radps = s.gyr_radps;
  b.acc_mps2 = s.acc_mps2;
  b.temp_degC = s.temp_degC;
  onSensorFrame(f);
}

void Characterization::onSensorFrame(const SensorFrame& f) {
  if (!error_.empty() || phase_ == Phase::Done) return;
  if (n_boards_ == 0) {
    // A recording without DEVICE_INFO (an SI CSV): learn the rate first.
    probe(f);
    return;
  }
  if (f.n_boards != n_boards_) {
    error_ = "a sensor frame has " + std::to_string(f.n_boards) + " boards, DEVICE_INFO " +
             std::to_string(n_boards_);
    return;
  }
  if (std::isfinite(last_t_s_) && f.t_s <= last_t_s_) return;  // duplicate or restart
  if (!std::isfinite(first_t_s_)) first_t_s_ = f.t_s;
  ++frames_;
  // Temperatures, per data second.
  const int64_t sec = int64_t(std::floor(f.t_s - first_t_s_));
  if (second_ >= 0 && sec != second_) secondDone(f.t_s);
  second_ = sec;
  for (int b = 0; b < n_boards_; ++b) {
    const BoardSample& s = f.boards[size_t(b)];
    if (!s.has(kBoardError) && std::isfinite(s.temp_degC)) {
      sum_[size_t(b)] += s.temp_degC;
      n_[size_t(b)] += 1;
      any_temperature_ = true;
    }
  }
  last_t_s_ = f.t_s;
  if (phase_ == Phase::WarmingUp && opt_.max_warmup_s > 0 &&
      f.t_s - first_t_s_ >= opt_.max_warmup_s)
    startMeasuring(f.t_s, "not settled after " + std::to_string(int(opt_.max_warmup_s)) +
                              " s: measuring anyway");
  if (phase_ == Phase::Measuring) measure(f);
}

void Characterization::secondDone(double t_s) {
  // Warm-up detection needs temperatures: a recording without them (a CSV
  // without temperature columns) is measured from the end of its first data
  // second, and the note says why.
  if (phase_ == Phase::WarmingUp && second_ == 0 && !any_temperature_) {
    startMeasuring(t_s, std::string("warm-up detection could not run: the recording has no board "
                                    "temperatures") +
                            (have_info_ ? "" : " and no DEVICE_INFO") +
                            "; measuring from its first second");
  }
  const size_t ring = seconds_.empty() ? 0 : seconds_[0].size();
  for (size_t b = 0; b < size_t(n_boards_); ++b) {
    const double mean = n_[b] > 0 ? sum_[b] / n_[b] : kNaN;
    sum_[b] = n_[b] = 0;
    latest_[b] = mean;
    seconds_[b][ring_head_] = mean;
    if (phase_ == Phase::Measuring && std::isfinite(mean)) {
      // Warm-up skipped (or no temperature when it ended): the band is
      // around the first measured second, so a drift still shows.
      if (!std::isfinite(ref_[b])) ref_[b] = mean;
      tmin_[b] = std::isfinite(tmin_[b]) ? std::min(tmin_[b], mean) : mean;
      tmax_[b] = std::isfinite(tmax_[b]) ? std::max(tmax_[b], mean) : mean;
      tsum_[b] += mean;
      tcount_[b] += 1;
      if (std::isfinite(ref_[b])) {
        const double d = mean - ref_[b];
        const bool out = std::abs(d) > opt_.stability_band_degC;
        if (out && !outside_[b]) {
          char buf[160];
          std::snprintf(buf, sizeof buf,
                        "board %zu at %.2f degC, %+.2f degC from its settled %.2f degC (limit "
                        "+-%.2g degC)",
                        b + 1, mean, d, ref_[b], opt_.stability_band_degC);
          if (warnings_.size() < kMaxWarnings)
            warnings_.push_back({t_s, int(b) + 1, mean, ref_[b], buf});
          else
            ++warnings_dropped_;
        }
        // Hysteresis: back inside at 80 % of the band, so noise at the edge is one warning.
        if (out)
          outside_[b] = true;
        else if (std::abs(d) < 0.8 * opt_.stability_band_degC)
          outside_[b] = false;
      }
    }
  }
  ring_head_ = (ring_head_ + 1) % std::max<size_t>(ring, 1);
  ring_filled_ = std::min(ring_filled_ + 1, ring);
  // Drift: mean of the newest window minus the one before, per minute.
  if (ring_filled_ == ring && ring > 0) {
    const size_t w = ring / 2;
    bool settled = true, any = false;
    for (size_t b = 0; b < size_t(n_boards_); ++b) {
      double newer = 0, older = 0;
      size_t nn = 0, no = 0;
      for (size_t i = 0; i < ring; ++i) {
        // ring_head_ is the oldest slot now.
        const double v = seconds_[b][(ring_head_ + i) % ring];
        if (!std::isfinite(v)) continue;
        if (i < w)
          older += v, ++no;
        else
          newer += v, ++nn;
      }
      if (nn == 0 || no == 0) {
        drift_[b] = kNaN;
        continue;
      }
      drift_[b] = (newer / double(nn) - older / double(no)) / double(w) * 60.0;
      any = true;
      if (std::abs(drift_[b]) >= opt_.warmup_threshold_degC_per_min) settled = false;
    }
    if (phase_ == Phase::WarmingUp && settled) {
      char buf[120];
      std::snprintf(buf, sizeof buf,
                    any ? "every board drifts less than %.3g degC/min"
                        : "no board reports a temperature: not waiting",
                    opt_.warmup_threshold_degC_per_min);
      startMeasuring(t_s, buf);
    }
  }
}

void Characterization::startMeasuring(double t_s, const std::string& why) {
  phase_ = Phase::Measuring;
  settle_t_s_ = t_s;
  settle_note_ = why;
  for (size_t b = 0; b < size_t(n_boards_); ++b) ref_[b] = latest_[b];
}

void Characterization::measure(const SensorFrame& f) {
  if (!std::isfinite(measure_t0_s_)) {
    measure_t0_s_ = f.t_s;
    if (!std::isfinite(settle_t_s_)) {
      settle_t_s_ = f.t_s;
      settle_note_ = "warm-up skipped";
    }
    next_autosave_s_ = opt_.autosave_interval_s;
  } else {
    const double step = (f.t_s - last_measured_t_s_) * rate_hz_;
    if (step > kMaxGap_s * rate_hz_) {
      error_ = "the device time jumped by " + std::to_string(f.t_s - last_measured_t_s_) +
               " s (device restarted?)";
      return;
    }
    const int64_t lost = std::llround(step) - 1;
    for (int64_t i = 0; i < lost; ++i) allan_->pushMissing();
    if (lost > 0) missing_ += uint64_t(lost);
  }
  size_t k = 0;
  for (int b : sel_) {
    const BoardSample& s = f.boards[size_t(b)];
    const bool bad = s.has(kBoardError);
    for (int i = 0; i < 3; ++i) values_[k++] = bad ? kNaN : s.gyr_radps[size_t(i)];
    for (int i = 0; i < 3; ++i) values_[k++] = bad ? kNaN : s.acc_mps2[size_t(i)];
  }
  allan_->push(values_.data());
  if (motion_.size() != values_.size()) motion_.assign(values_.size(), MotionChannel{});
  if (motion_frames_ == 0) motion_t0_s_ = f.t_s;  // the window's start
  for (size_t i = 0; i < values_.size(); ++i) motionSample(i, values_[i]);
  if (++motion_frames_ >= std::max<int64_t>(2, std::llround(rate_hz_))) {
    motionWindowDone(motion_t0_s_);
    motion_frames_ = 0;
  }
  ++measured_frames_;
  last_measured_t_s_ = f.t_s;
  const double measured = double(allan_->frames()) / rate_hz_;
  if (measured >= next_autosave_s_) {
    autosave_due_ = true;
    next_autosave_s_ += opt_.autosave_interval_s;
  }
  if (measured >= opt_.duration_s - 0.5 / rate_hz_) {
    phase_ = Phase::Done;
    autosave_due_ = true;
  }
}

namespace {
constexpr size_t kFloorWindows = 120;
}

void Characterization::motionSample(size_t k, double v) {
  if (!std::isfinite(v)) return;
  MotionChannel& m = motion_[k];
  m.s += v;
  m.s2 += v * v;
  ++m.n;
}

void Characterization::judgeWindow(MotionChannel& m, double mean, double sd, double t_s) {
  MotionReport& r = m.rep;
  ++r.windows;
  r.floor = m.floor;
  if (m.floor > 0) {
    double raw = sd / m.floor, ratio = raw / kMotionStd;
    if (std::isfinite(m.prev_mean)) {
      const double step = std::abs(mean - m.prev_mean) / m.floor;
      raw = std::max(raw, step);
      ratio = std::max(ratio, step / kMotionStep);
    }
    if (ratio > 1) {
      ++r.moving;
      if (!std::isfinite(r.first_t_s)) r.first_t_s = t_s;
      if (raw > r.worst_ratio) {
        r.worst_ratio = raw;
        r.worst_t_s = t_s;
      }
    }
  }
  m.prev_mean = mean;
  judgeMotion(r);
}

void Characterization::motionWindowDone(double t_s) {
  const double t = t_s - first_t_s_;  // data seconds, as the warnings
  for (MotionChannel& m : motion_) {
    const double mean = m.n > 0 ? m.s / m.n : kNaN;
    const double sd =
        m.n > 1 ? std::sqrt(std::max(0.0, (m.s2 - m.s * m.s / m.n) / (m.n - 1))) : kNaN;
    m.s = m.s2 = 0;
    m.n = 0;
    if (!std::isfinite(sd)) continue;
    if (!std::isfinite(m.floor)) {
      m.early.push_back({mean, sd});
      if (m.early.size() < kFloorWindows) continue;
      std::vector<double> sds;
      for (const auto& e : m.early) sds.push_back(e.second);
      std::nth_element(sds.begin(), sds.begin() + long(sds.size() / 10), sds.end());
      m.floor = sds[sds.size() / 10];
      const double t_first = t - double(m.early.size() - 1);
      for (size_t i = 0; i < m.early.size(); ++i)
        judgeWindow(m, m.early[i].first, m.early[i].second, t_first + double(i));
      m.early.clear();
      m.early.shrink_to_fit();
      continue;
    }
    judgeWindow(m, mean, sd, t);
  }
}

std::vector<MotionReport> Characterization::motionReports() const {
  std::vector<MotionReport> out;
  for (const MotionChannel& m : motion_) out.push_back(m.rep);
  return out;
}

bool Characterization::takeAutosaveDue() {
  const bool d = autosave_due_;
  autosave_due_ = false;
  return d;
}

CharacterizationProgress Characterization::progress() const {
  CharacterizationProgress p;
  p.phase = phase_;
  p.frames = frames_;
  p.missing_frames = missing_;
  if (std::isfinite(first_t_s_)) p.data_s = last_t_s_ - first_t_s_;
  p.warmup_s = std::isfinite(settle_t_s_) ? settle_t_s_ - first_t_s_ : p.data_s;
  p.measured_s = allan_ ? double(allan_->frames()) / rate_hz_ : 0;
  p.fraction = std::min(1.0, p.measured_s / opt_.duration_s);
  p.remaining_s = std::max(0.0, opt_.duration_s - p.measured_s);
  p.temp_degC = latest_;
  p.drift_degC_per_min = drift_;
  return p;
}

std::vector<BoardTemperatureStats> Characterization::temperatureStats() const {
  std::vector<BoardTemperatureStats> out;
  for (size_t b = 0; b < size_t(n_boards_); ++b)
    out.push_back(
        {int(b) + 1, ref_[b], tmin_[b], tmax_[b], tcount_[b] > 0 ? tsum_[b] / tcount_[b] : kNaN});
  return out;
}

std::vector<allan::DevResult> Characterization::curves() const {
  if (!allan_ || allan_->frames() == 0) return {};
  return allan_->curves();
}

json Characterization::allanJson(const std::string& input) const { return *allanJson(input, {}); }

std::optional<json> Characterization::allanJson(
    const std::string& input, const std::function<bool(size_t, size_t)>& keep_going) const {
  std::vector<AllanChannel> chans;
  const auto devs = curves();
  for (size_t i = 0; i < devs.size(); ++i) {
    if (keep_going && !keep_going(i, devs.size())) return std::nullopt;
    AllanChannel c;
    c.name = names_[i];
    c.unit = channelSensor(c.name) == ChannelSensor::Gyro ? "rad/s" : "m/s^2";
    c.rate_hz = rate_hz_;
    c.t0_s = measure_t0_s_;
    c.samples = allan_->frames();
    c.dev = devs[i];
    if (!c.dev.points.empty())
      estimateParams(c);
    else
      c.paramsError = "no tau could be computed yet";
    if (i < motion_.size() && motion_[i].rep.windows > 0) applyMotion(c, motion_[i].rep);
    chans.push_back(std::move(c));
  }
  if (keep_going && !keep_going(devs.size(), devs.size())) return std::nullopt;
  const double skip =
      std::isfinite(measure_t0_s_) && std::isfinite(first_t_s_) ? measure_t0_s_ - first_t_s_ : 0.0;
  return allanDocument(input, "rimu", allan::DevType::OADEV, opt_.confidence, skip, chans);
}

json Characterization::motionJson() const {
  // The rule (MotionCheck.h): a channel that is not static is listed; the
  // session is static when every channel is.
  json moving = json::array();
  bool all = true;
  for (size_t i = 0; i < motion_.size() && i < names_.size(); ++i) {
    const MotionReport& r = motion_[i].rep;
    if (r.is_static) continue;
    all = false;
    moving.push_back({{"channel", names_[i]},
                      {"moving", r.moving},
                      {"windows", r.windows},
                      {"first_t_s", num(r.first_t_s)},
                      {"worst_t_s", num(r.worst_t_s)},
                      {"worst_ratio", r.worst_ratio},
                      {"text", r.text}});
  }
  return json{{"static", all}, {"channels", moving}};
}

json Characterization::summaryJson() const {
  const CharacterizationProgress p = progress();
  json temps = json::array();
  for (const auto& t : temperatureStats())
    temps.push_back({{"board", t.board},
                     {"settled_degC", num(t.settled_degC)},
                     {"min_degC", num(t.min_degC)},
                     {"max_degC", num(t.max_degC)},
                     {"mean_degC", num(t.mean_degC)}});
  json warns = json::array();
  for (const auto& w : warnings_)
    warns.push_back({{"t_s", w.t_s},
                     {"board", w.board},
                     {"temp_degC", w.temp_degC},
                     {"ref_degC", w.ref_degC},
                     {"text", w.text}});
  json boards = json::array();
  for (int b : sel_) boards.push_back(b + 1);
  return json{{"phase", phaseName(p.phase)},
              {"complete", p.phase == Phase::Done},
              {"error", error_.empty() ? json(nullptr) : json(error_)},
              {"boards", boards},
              {"rate_hz", rate_hz_},
              {"duration_s", opt_.duration_s},
              {"data_s", p.data_s},
              {"measured_s", p.measured_s},
              {"remaining_s", p.remaining_s},
              {"frames", p.frames},
              {"missing_frames", p.missing_frames},
              {"warmup",
               {{"window_s", opt_.warmup_window_s},
                {"threshold_degC_per_min", opt_.warmup_threshold_degC_per_min},
                {"max_s", opt_.max_warmup_s},
                {"settled_at_s", std::isfinite(settle_t_s_) ? json(p.warmup_s) : json(nullptr)},
                {"note", settle_note_}}},
              {"stability_band_degC", opt_.stability_band_degC},
              {"temperatures", temps},
              {"warnings", warns},
              {"warnings_dropped", warnings_dropped_},
              {"motion", motionJson()}};
}

size_t Characterization::memoryBytes() const {
  size_t n = sizeof(*this) + (allan_ ? allan_->memoryBytes() : 0);
  for (const auto& s : seconds_) n += s.size() * sizeof(double);
  return n + warnings_.capacity() * sizeof(TemperatureWarning);
}

}  // namespace rimu::record
