// SPDX-License-Identifier: GPL-3.0-or-later
#include "attitude/AttitudeFeeder.h"

#include <cmath>
#include <cstdlib>
#include <optional>

namespace rimu::attitude {

namespace {

Eigen::Vector3d v3(const Vec3& v) { return {v[0], v[1], v[2]}; }
const Eigen::Vector3d kNanV(kNaN, kNaN, kNaN);

int boardIndex(const std::string& s) {
  if (s.size() < 2 || s[0] != 'b') return -1;
  for (size_t i = 1; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9') return -1;
  const long n = std::strtol(s.c_str() + 1, nullptr, 10);
  return n >= 1 && n <= kMaxBoards ? int(n - 1) : -1;
}

}  // namespace

Result<std::string> AttitudeFeeder::checkSource(const std::string& s) {
  if (s == "auto" || s == "fused" || s == "imu" || s == "stim" || boardIndex(s) >= 0) return s;
  return Error{"unknown source \"" + s + "\": expected auto, fused, imu, stim or b1..b" +
               std::to_string(kMaxBoards)};
}

AttitudeFeeder::AttitudeFeeder(const EskfParams& p, std::string source, fusion::Mounting m)
    : p_(p), eskf_(p), source_(std::move(source)), m_(std::move(m)) {
  board_ = boardIndex(source_);
}

bool AttitudeFeeder::accept(const std::string& kind, int n_boards, bool stim) {
  if (!error_.empty()) return false;
  if (source_ == "auto") {
    if (kind == "cube" && (n_boards + (stim ? 1 : 0)) > 1) {
      std::string list;
      for (int b = 0; b < n_boards; ++b) list += (b ? ", b" : "b") + std::to_string(b + 1);
      if (stim) list += ", stim";
      error_ = "the input holds several IMUs (" + list +
               "); choose one with --source, or give --weights to fuse them (source fused)";
      return false;
    }
    source_ = kind == "cube" ? (n_boards == 1 ? "b1" : "stim") : kind;
    board_ = boardIndex(source_);
  }
  return true;
}

void AttitudeFeeder::onDeviceInfo(const DeviceInfo& info) {
  if (source_ == "auto") accept("cube", int(info.boards.size()), info.hasStim());
}

void AttitudeFeeder::onSensorFrame(const SensorFrame& f) {
  if (source_ == "auto" && !accept("cube", f.n_boards, false)) return;
  if (board_ < 0 || !error_.empty()) return;
  if (board_ >= f.n_boards) {
    error_ = "source " + source_ + ": the recording has " + std::to_string(f.n_boards) + " boards";
    return;
  }
  const BoardSample& b = f.boards[size_t(board_)];
  Eigen::Matrix3d Rs = Eigen::Matrix3d::Identity(), Rm = Eigen::Matrix3d::Identity();
  if (size_t(board_) < m_.boards.size()) {
    Rs = m_.boards[size_t(board_)].R_bs;
    Rm = m_.boards[size_t(board_)].R_bm;
  }
  MotionSample s;
  s.t_s = f.t_s;
  s.gyr_radps = Rs * v3(b.gyr_radps);
  s.acc_mps2 = Rs * v3(b.acc_mps2);
  // Held (not fresh) magnetometer values are repeats of the last sample: skip them.
  s.mag_uT = b.has(kMagFresh) ? Eigen::Vector3d(Rm * v3(b.mag_uT)) : kNanV;
  process(s);
}

void AttitudeFeeder::onStimSample(const StimSample& st) {
  if (source_ == "auto" && !accept("stim", 0, true)) return;
  if (source_ != "stim" || !error_.empty()) return;
  MotionSample s;
  s.t_s = st.t_s;
  s.gyr_radps = v3(st.gyr);
  s.acc_mps2 = v3(st.acc);
  s.mag_uT = kNanV;
  // Increment outputs are per sample: divide by the interval.
  if (haveT_ && st.t_s > tPrev_) {
    const double dt = st.t_s - tPrev_;
    if (st.gyr_output == StimOutput::Increment) s.gyr_radps /= dt;
    if (st.acc_output == StimOutput::Increment) s.acc_mps2 /= dt;
  } else if (st.gyr_output == StimOutput::Increment) {
    s.gyr_radps = kNanV;
  }
  if (!st.gyr_valid) s.gyr_radps = kNanV;
  if (!st.acc_valid) s.acc_mps2 = kNanV;
  process(s);
}

void AttitudeFeeder::onImuSample(const ImuSample& i) {
  if (source_ == "auto" && !accept("imu", 0, false)) return;
  if (source_ != "imu" || !error_.empty()) return;
  process({i.t_s, v3(i.gyr_radps), v3(i.acc_mps2), v3(i.mag_uT)});
}

void AttitudeFeeder::onFusedSample(const FusedSample& f) {
  if (source_ == "auto" && !accept("fused", 0, false)) return;
  if (source_ != "fused" || !error_.empty()) return;
  process({f.t_s, v3(f.gyr_radps), v3(f.acc_mps2), v3(f.mag_uT)});
}

void AttitudeFeeder::setSmoothing(bool on, double window_s, double overlap_s) {
  smoother_ = on ? std::make_unique<RtsSmoother>() : nullptr;
  smoothWindow_s_ = window_s;
  smoothOverlap_s_ = overlap_s;
  eskf_.setTrace(on);
}

void AttitudeFeeder::emitSmoothed(size_t n) {
  for (size_t i = 0; i < n; ++i) {
    AttitudeEstimate e;
    e.t_s = smoother_->t_s(i);
    e.q_nb = smoother_->q_nb(i);
    e.bias_radps = smoother_->gyroBias(i);
    e.valid = smoother_->valid(i);
    onEstimate_(e);
  }
  smoother_->dropFront(n);
}

void AttitudeFeeder::finish() {
  if (!smoother_ || !onEstimate_) return;
  smoother_->smooth();
  emitSmoothed(smoother_->size());
}

void AttitudeFeeder::prepare(MotionSample& s) const {
  if (magCal_ && s.mag_uT.allFinite()) s.mag_uT = magCal_->apply(s.mag_uT);
  if (correction_) correction_(s);  // core/calib's --calibration goes here
}

void AttitudeFeeder::process(MotionSample s) {
  prepare(s);
  ++samples_;
  if (onSample_) onSample_(s);
  if (!onEstimate_) return;
  double dt = 0;
  if (haveT_) {
    dt = s.t_s - tPrev_;
    if (!(dt > 0)) ++timeErrors_;
  }
  if (!haveT_ || dt > 0) {
    tPrev_ = s.t_s;
    haveT_ = true;
  }
  if (!eskf_.initialised()) {
    eskf_.step(0, s.gyr_radps, s.acc_mps2, s.mag_uT);
  } else if (dt > 0) {
    eskf_.step(dt, s.gyr_radps, s.acc_mps2, s.mag_uT);
  }
  if (smoother_) {
    smoother_->record(s.t_s, eskf_);
    const double t0 = smoother_->t_s(0);
    if (s.t_s - t0 >= smoothWindow_s_ + smoothOverlap_s_) {
      smoother_->smooth();
      size_t n = 0;
      while (n < smoother_->size() && smoother_->t_s(n) < t0 + smoothWindow_s_) ++n;
      emitSmoothed(n);
    }
    return;
  }
  AttitudeEstimate e;
  e.t_s = s.t_s;
  e.q_nb = eskf_.q_nb();
  e.bias_radps = eskf_.gyroBias();
  e.valid = eskf_.initialised();
  onEstimate_(e);
}

namespace {
// RMS of one term over three axes; 0 when an axis lacks it.
double rmsTerm(const std::array<fusion::AxisNoise, 3>& ax,
               std::optional<double> fusion::AxisNoise::*term) {
  double s2 = 0;
  for (const auto& a : ax) {
    const auto& v = a.*term;
    if (!v || !std::isfinite(*v) || !(*v > 0)) return 0;
    s2 += *v * *v;
  }
  return std::sqrt(s2 / 3);
}
}  // namespace

GyroNoise gyroNoiseOf(const std::array<fusion::AxisNoise, 3>& ax, std::string from) {
  GyroNoise n;
  n.arw_rad_rts = rmsTerm(ax, &fusion::AxisNoise::N);
  n.bi_radps = rmsTerm(ax, &fusion::AxisNoise::B);
  n.rrw_radps_rts = rmsTerm(ax, &fusion::AxisNoise::K);
  n.from = std::move(from);
  return n;
}

GyroNoise gyroNoiseOfTable(const fusion::WeightTable& t, const std::string& from) {
  return gyroNoiseOf(fusion::predictFused(t)[size_t(fusion::Sensor::Gyr)],
                     "the predicted fused gyro noise of " + from);
}

Result<GyroNoise> gyroNoiseOfAllan(const fusion::NoiseSet& set, const std::string& source,
                                   const fusion::Mounting& m, const fusion::WeightTable* w) {
  constexpr size_t G = size_t(fusion::Sensor::Gyr);
  if (!set.present[G]) return Error{set.source + ": no gyro channels (b<N>.gyr.x ...)"};
  auto boardNoise = [&](const std::string& id) -> Result<std::array<fusion::AxisNoise, 3>> {
    const fusion::BoardSensorNoise* bn = nullptr;
    for (const auto& b : set.boards)
      if (b.id == id) bn = &b;
    const fusion::BoardMounting* bm = nullptr;
    for (const auto& b : m.boards)
      if (b.id == id) bm = &b;
    if (!bn) return Error{set.source + ": no channels of board " + id};
    if (!bm) return Error{"board " + id + " is not in the mounting"};
    std::array<fusion::AxisNoise, 3> out;
    for (int k = 0; k < 3; ++k) out[size_t(k)] = fusion::bodyAxisNoise(bn->axes[G], bm->R_bs, k);
    return out;
  };
  if (boardIndex(source) >= 0) {
    auto ax = boardNoise(source);
    if (!ax) return ax.error();
    return gyroNoiseOf(*ax, "board " + source + " of " + set.source);
  }
  if (source != "fused")
    return Error{
        "an Allan result holds board channels: it gives the noise of sources b1..bN "
        "and fused, not " +
        source};
  if (!w) return Error{"source fused: the Allan result needs the weight table (--weights)"};
  std::array<fusion::AxisNoise, 3> fused;
  for (int k = 0; k < 3; ++k) {
    std::vector<double> wk;
    std::vector<fusion::AxisNoise> nk;
    for (size_t b = 0; b < w->boards(); ++b) {
      auto ax = boardNoise(w->board_ids[b]);
      if (!ax) return ax.error();
      wk.push_back(w->weights[G][b][size_t(k)]);
      nk.push_back((*ax)[size_t(k)]);
    }
    fused[size_t(k)] = fusion::predictFused(wk, nk, w->board_ids);
  }
  return gyroNoiseOf(fused, "the fused gyro predicted from " + set.source + " and the weights");
}

std::optional<GyroNoise> gyroNoiseOfSource(const fusion::WeightTable& t, const std::string& source,
                                           const std::string& name) {
  if (source == "fused") return gyroNoiseOfTable(t, name);
  for (size_t b = 0; b < t.boards(); ++b)
    if (t.board_ids[b] == source)
      return gyroNoiseOf(t.noise[size_t(fusion::Sensor::Gyr)][b],
                         "board " + source + " of " + name);
  return std::nullopt;
}

std::string applyGyroNoiseFrom(EskfParams& p, const std::optional<GyroNoise>& n,
                               const std::string& fallback) {
  if (!n) return fallback;
  if (!(n->arw_rad_rts > 0)) return "the defaults (" + n->from + " has no gyro ARW)";
  applyGyroNoise(p, *n);
  if (!(n->bi_radps > 0) || !(n->rrw_radps_rts > 0))
    return n->from + " (a term it does not determine keeps its default)";
  return n->from;
}

void applyGyroNoise(EskfParams& p, const GyroNoise& n) {
  if (n.arw_rad_rts > 0) p.gyr_arw_radps_rthz = n.arw_rad_rts;
  if (n.bi_radps > 0) p.gyr_bi_radps = n.bi_radps;
  if (n.rrw_radps_rts > 0) p.gyr_rrw_radps2_rthz = n.rrw_radps_rts;
}

}  // namespace rimu::attitude
