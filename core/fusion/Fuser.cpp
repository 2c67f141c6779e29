// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/Fuser.h"

#include <cmath>

namespace rimu::fusion {

namespace {
const char* const kSensorNames[3] = {"gyr", "acc", "mag"};
M33 toM33(const Eigen::Matrix3d& R) {
  M33 m{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.a[i][j] = R(i, j);
  m.perm = isSignedPermutation(R);
  for (int k = 0; m.perm && k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      if (R(k, j) != 0) {
        m.axis[k] = j;
        m.sign[k] = R(k, j) > 0 ? 1 : -1;
      }
  return m;
}
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
bool finite3(const Vec3& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
}  // namespace

Fuser::Fuser(const Mounting& m, const FuserOptions& opt, FrameSink* out)
    : m_(m), opt_(opt), out_(out) {}

Result<std::unique_ptr<Fuser>> Fuser::create(const Mounting& m, const WeightTable& w,
                                             const FuserOptions& opt, FrameSink* out) {
  if (m.boards.empty()) return Error{"fusion: the mounting has no boards"};
  if (m.boards.size() > size_t(kMaxBoards))
    return Error{"fusion: the mounting has " + std::to_string(m.boards.size()) +
                 " boards, at most " + std::to_string(kMaxBoards) + " are supported"};
  for (const auto& id : w.board_ids) {
    if (m.indexOf(id) < 0)
      return Error{"fusion: weight table board " + id + " is not in the mounting"};
  }
  std::unique_ptr<Fuser> f(new Fuser(m, opt, out));
  f->n_ = int(m.boards.size());
  f->tableRate_ = w.rate_hz;
  for (int s = 0; s < kSensors; ++s) {
    auto& ws = f->w_[size_t(s)];
    ws.assign(size_t(f->n_), {0, 0, 0});
    const auto& tw = w.weights[size_t(s)];
    std::array<double, 3> sum{};
    for (int b = 0; b < f->n_; ++b) {
      const std::string& id = m.boards[size_t(b)].id;
      size_t ti = w.board_ids.size();
      for (size_t i = 0; i < w.board_ids.size(); ++i)
        if (w.board_ids[i] == id) ti = i;
      if (ti == w.board_ids.size())
        return Error{"fusion: mounting board " + id + " has no weights in the table"};
      if (tw.empty()) {
        ws[size_t(b)] = {1, 1, 1};  // a table without this sensor: equal weights
      } else {
        if (ti >= tw.size())
          return Error{"fusion: weight table: " + std::string(kSensorNames[s]) +
                       " has weights for " + std::to_string(tw.size()) + " boards, expected " +
                       std::to_string(w.board_ids.size())};
        ws[size_t(b)] = tw[ti];
      }
      for (int k = 0; k < 3; ++k) {
        const double v = ws[size_t(b)][size_t(k)];
        if (!std::isfinite(v) || v < 0)
          return Error{"fusion: weight of " + id + " " + kSensorNames[s] + " body " + "xyz"[k] +
                       " is " + std::to_string(v) + ", expected a finite non-negative number"};
        sum[size_t(k)] += v;
      }
    }
    for (int k = 0; k < 3; ++k) {
      if (!(sum[size_t(k)] > 0))
        return Error{"fusion: the " + std::string(kSensorNames[s]) + " weights of body axis " +
                     "xyz"[k] + " sum to zero"};
      for (auto& wb : ws) wb[size_t(k)] /= sum[size_t(k)];
    }
  }
  f->R_.resize(size_t(f->n_));
  f->r_.resize(size_t(f->n_));
  f->bodyOf_.resize(size_t(f->n_));
  f->stuck_.resize(size_t(f->n_));
  for (int b = 0; b < f->n_; ++b) {
    const BoardMounting& bm = m.boards[size_t(b)];
    f->R_[size_t(b)][0] = toM33(bm.R_bs);
    f->R_[size_t(b)][1] = toM33(bm.R_bm);
    f->r_[size_t(b)] = {bm.r_m.x(), bm.r_m.y(), bm.r_m.z()};
    // A stuck sensor axis spoils the body axes it dominates (|R(k, a)| >= 0.5;
    // every column of a rotation has an entry >= 1/sqrt(3)).
    for (int j = 0; j < 2; ++j) {
      const Eigen::Matrix3d& R = j == 0 ? bm.R_bs : bm.R_bm;
      for (int a = 0; a < 3; ++a) {
        uint8_t mask = 0;
        for (int k = 0; k < 3; ++k)
          if (std::abs(R(k, a)) >= 0.5) mask = uint8_t(mask | (1u << k));
        f->bodyOf_[size_t(b)][size_t(j)][size_t(a)] = mask;
      }
    }
  }
  if (opt.rate_hz > 0) f->build(opt.rate_hz);
  return f;
}

void Fuser::build(double rate_hz) {
  rate_ = rate_hz;
  det_ = std::make_unique<FaultDetector>(w_, rate_, opt_.fdi);
}

const std::vector<FdiEvent>& Fuser::events() const { return det_ ? det_->events() : noEvents_; }

void Fuser::onDeviceInfo(const DeviceInfo& info) {
  if (info.rate_hz > 0 && infoRate_ == 0) infoRate_ = info.rate_hz;
  // The device repeats DEVICE_INFO (about once a second); one from before the
  // newest frame is a device that started again.
  if (haveLast_ && info.t_s < lastT_s_) restart();
}

void Fuser::restart() {
  ++restarts_;
  const double t_s = lastT_s_;
  finish();  // the held frame goes out, with a backward difference
  havePrev2_ = false;
  haveLast_ = false;
  for (auto& b : stuck_) b = {};
  if (det_) det_->restart(t_s);
}

void Fuser::onSensorFrame(const SensorFrame& f) {
  if (haveLast_ && det_) {
    const double dt = f.t_s - lastT_s_;
    const bool back = dt < 0 || int32_t(f.seq - lastSeq_) < 0;
    if (back || dt > opt_.fdi.restart_gap_s) restart();
  }
  haveLast_ = true;
  lastT_s_ = f.t_s;
  lastSeq_ = f.seq;
  if (!det_) {
    double rate = infoRate_ > 0 ? infoRate_ : tableRate_;
    if (rate <= 0) {
      if (!haveFirst_) {
        first_ = f;
        haveFirst_ = true;
        return;
      }
      const double dt = f.t_s - first_.t_s;
      rate = dt > 1e-6 && dt < 10 ? 1 / dt : 125;
    }
    build(rate);
    if (haveFirst_) {
      haveFirst_ = false;
      process(first_);
    }
  }
  process(f);
}

void Fuser::hardFlags(Sensor s, int b, const Vec3& raw, uint8_t status, bool fresh,
                      std::array<FaultReason, 3>& out) {
  out = {FaultReason::None, FaultReason::None, FaultReason::None};
  const int j = s == Sensor::Mag ? 1 : 0;
  const uint8_t clipBit = s == Sensor::Gyr ? kGyrClip : s == Sensor::Acc ? kAccClip : kMagClip;
  const uint8_t stuck = stuck_[size_t(b)][size_t(s)].update(raw, fresh, opt_.fdi.stuck_samples);
  if (status & kBoardError) {
    out = {FaultReason::Dropout, FaultReason::Dropout, FaultReason::Dropout};
    return;
  }
  if (status & clipBit) {
    out = {FaultReason::Clipping, FaultReason::Clipping, FaultReason::Clipping};
    return;
  }
  if (stuck) {
    for (int a = 0; a < 3; ++a)
      if (stuck & (1u << a))
        for (int k = 0; k < 3; ++k)
          if (bodyOf_[size_t(b)][size_t(j)][size_t(a)] & (1u << k))
            out[size_t(k)] = FaultReason::Stuck;
  }
}

void Fuser::process(const SensorFrame& f) {
  const int n = std::min(f.n_boards, n_);
  // Gyro of this frame.
  uint32_t fresh = 0;
  for (int b = 0; b < n_; ++b) {
    if (b < n) {
      const BoardSample& s = f.boards[size_t(b)];
      if (s.has(kGyrFresh)) fresh |= 1u << b;
      yb_[size_t(b)] = toBody(R_[size_t(b)][0], s.gyr_radps);
      hardFlags(Sensor::Gyr, b, s.gyr_radps, s.status, s.has(kGyrFresh), hard_[size_t(b)]);
    } else {
      yb_[size_t(b)] = kNaN3;
      hard_[size_t(b)] = {};
    }
  }
  Vec3 gyr;
  std::array<uint32_t, 3> used{};
  det_->process(Sensor::Gyr, f.t_s, yb_, hard_, gyr, used, fresh);

  // The held frame's accelerometer and magnetometer, now that the angular
  // acceleration around it is known.
  if (havePrev_) {
    Vec3 dw{0, 0, 0};
    const double dtc = havePrev2_ ? f.t_s - tPrev2_ : 0;
    if (havePrev2_ && dtc > 0 && dtc < 4.0 / rate_ && finite3(gyr) && finite3(gyrPrev2_)) {
      for (int k = 0; k < 3; ++k) dw[size_t(k)] = (gyr[size_t(k)] - gyrPrev2_[size_t(k)]) / dtc;
    } else {
      const double dtf = f.t_s - prev_.t_s;
      if (dtf > 0 && dtf < 2.0 / rate_ && finite3(gyr) && finite3(prev_.gyr))
        for (int k = 0; k < 3; ++k) dw[size_t(k)] = (gyr[size_t(k)] - prev_.gyr[size_t(k)]) / dtf;
    }
    complete(dw);
    gyrPrev2_ = prev_.gyr;
    tPrev2_ = prev_.t_s;
    havePrev2_ = true;
  }
  prev_.t_s = f.t_s;
  prev_.seq = f.seq;
  prev_.n = n;
  for (int b = 0; b < n; ++b) {
    const BoardSample& s = f.boards[size_t(b)];
    prev_.acc[size_t(b)] = s.acc_mps2;
    prev_.mag[size_t(b)] = s.mag_uT;
    prev_.status[size_t(b)] = s.status;
  }
  prev_.gyr = gyr;
  prev_.used = used;
  havePrev_ = true;
}

void Fuser::complete(const Vec3& dw) {
  FusedSample out;
  out.t_s = prev_.t_s;
  out.seq = prev_.seq;
  out.gyr_radps = prev_.gyr;
  out.used[0] = prev_.used;
  const Vec3& w = prev_.gyr;
  const bool comp = opt_.lever_arm && finite3(w);
  uint32_t accFresh = 0;
  for (int b = 0; b < n_; ++b) {
    if (b >= prev_.n) {
      yb_[size_t(b)] = kNaN3;
      hard_[size_t(b)] = {};
      continue;
    }
    const uint8_t st = prev_.status[size_t(b)];
    if (st & kAccFresh) accFresh |= 1u << b;
    Vec3 fb = toBody(R_[size_t(b)][0], prev_.acc[size_t(b)]);
    if (comp) {
      // f_i = f_0 + dw x r_i + w x (w x r_i)  (hardware.md 3.2)
      const Vec3& r = r_[size_t(b)];
      const Vec3 t = cross(dw, r), c = cross(w, cross(w, r));
      for (int k = 0; k < 3; ++k) fb[size_t(k)] -= t[size_t(k)] + c[size_t(k)];
    }
    yb_[size_t(b)] = fb;
    hardFlags(Sensor::Acc, b, prev_.acc[size_t(b)], st, (st & kAccFresh) != 0, hard_[size_t(b)]);
  }
  det_->process(Sensor::Acc, prev_.t_s, yb_, hard_, out.acc_mps2, out.used[1], accFresh);
  uint32_t magFresh = 0;
  for (int b = 0; b < n_; ++b) {
    if (b >= prev_.n) continue;
    const uint8_t st = prev_.status[size_t(b)];
    if (st & kMagFresh) magFresh |= 1u << b;
    yb_[size_t(b)] = toBody(R_[size_t(b)][1], prev_.mag[size_t(b)]);
    hardFlags(Sensor::Mag, b, prev_.mag[size_t(b)], st, (st & kMagFresh) != 0, hard_[size_t(b)]);
  }
  det_->process(Sensor::Mag, prev_.t_s, yb_, hard_, out.mag_uT, out.used[2], magFresh);
  ++samples_;
  if (out_) out_->onFusedSample(out);
}

void Fuser::finish() {
  if (!det_ && haveFirst_) {
    build(infoRate_ > 0 ? infoRate_ : tableRate_ > 0 ? tableRate_ : 125);
    haveFirst_ = false;
    process(first_);
  }
  if (!havePrev_) return;
  Vec3 dw{0, 0, 0};
  const double dt = prev_.t_s - tPrev2_;
  if (havePrev2_ && dt > 0 && dt < 2.0 / rate_ && finite3(prev_.gyr) && finite3(gyrPrev2_))
    for (int k = 0; k < 3; ++k) dw[size_t(k)] = (prev_.gyr[size_t(k)] - gyrPrev2_[size_t(k)]) / dt;
  complete(dw);
  havePrev_ = false;
}

}  // namespace rimu::fusion
