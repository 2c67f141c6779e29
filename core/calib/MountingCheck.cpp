// SPDX-License-Identifier: GPL-3.0-or-later
// Mounting / axis-sign check: turn detection from the boards' gyros, the
// consensus references and the signed-permutation match (MountingCheck.h).
#include "calib/MountingCheck.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace rimu::calib {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// A gap in the device time longer than this interrupts a turn (the
// integration would miss part of it).
constexpr double kMaxGap_s = 0.5;

Eigen::Vector3d v3(const Vec3& v) { return {v[0], v[1], v[2]}; }

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) / kDeg;
}

Eigen::Vector3d median3(std::vector<Eigen::Vector3d> v) {
  Eigen::Vector3d m = Eigen::Vector3d::Constant(kNaN);
  std::erase_if(v, [](const Eigen::Vector3d& x) { return !x.allFinite(); });
  if (v.empty()) return m;
  for (int k = 0; k < 3; ++k) {
    std::vector<double> c;
    for (const auto& x : v) c.push_back(x[k]);
    std::sort(c.begin(), c.end());
    const size_t n = c.size();
    m[k] = n % 2 ? c[n / 2] : 0.5 * (c[n / 2 - 1] + c[n / 2]);
  }
  return m;
}

double medianOf(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string fmt0(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", v);
  return buf;
}

// "+X" etc. for the body axis a rotation vector is closest to.
std::string axisName(const Eigen::Vector3d& v) {
  Eigen::Index k = 0;
  v.cwiseAbs().maxCoeff(&k);
  return std::string(v[k] < 0 ? "-" : "+") + char('X' + k);
}

Eigen::Quaterniond expRot(const Eigen::Vector3d& theta) {
  const double a = theta.norm();
  if (a < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, theta / a));
}

const char* const kSensorName[3] = {"gyro", "accelerometer", "magnetometer"};

}  // namespace

const std::vector<Eigen::Matrix3d>& signedPermutations() {
  static const std::vector<Eigen::Matrix3d> all = [] {
    std::vector<Eigen::Matrix3d> out;
    std::array<int, 3> perm{0, 1, 2};
    do {
      for (int s = 0; s < 8; ++s) {
        Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
        for (int i = 0; i < 3; ++i) P(i, perm[size_t(i)]) = (s >> i) & 1 ? -1.0 : 1.0;
        out.push_back(P);
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
    return out;  // the first is the identity (perm 012, signs +++)
  }();
  return all;
}

std::string describeAxisPattern(const Eigen::Matrix3d& P) {
  if (P.isIdentity(1e-9)) return "OK";
  const char ax[3] = {'x', 'y', 'z'};
  const double det = P.determinant();
  const bool diagonal = (P - Eigen::Matrix3d(P.diagonal().asDiagonal())).cwiseAbs().maxCoeff() < 1e-9;
  if (diagonal) {
    std::string inv;
    int n = 0, keep = -1;
    for (int i = 0; i < 3; ++i) {
      if (P(i, i) < 0) {
        inv += (n++ ? ", " : "") + std::string(1, ax[i]);
      } else {
        keep = i;
      }
    }
    if (n == 1) return "axis " + inv + " inverted";
    if (n == 3) return "all axes inverted";
    if (n == 2 && keep >= 0) return std::string("turned 180 deg about ") + ax[keep];
  }
  // One positive swap of two axes, the third kept: "x/y swapped".
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    if (P(k, k) == 1 && P(i, j) == 1 && P(j, i) == 1)
      return std::string(1, ax[std::min(i, j)]) + "/" + ax[std::max(i, j)] + " swapped";
  }
  if (det > 0) {
    const Eigen::AngleAxisd aa{Eigen::Matrix3d(P)};
    Eigen::Index k = 0;
    const double m = aa.axis().cwiseAbs().maxCoeff(&k);
    if (m > 1 - 1e-9)
      return "turned " + fmt0(aa.angle() / kDeg) + " deg about " + (aa.axis()[k] < 0 ? "-" : "+") +
             ax[k];
  }
  // General: the expected axis i is the sensor's axis j (with the sign).
  std::string s = "axes read as (";
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      if (P(i, j) != 0) s += std::string(i ? ", " : "") + (P(i, j) < 0 ? "-" : "") + ax[j];
  }
  return s + ")";
}

SensorVerdict matchAxisPattern(const Eigen::Matrix3d& R_expected,
                               const std::vector<Eigen::Vector3d>& v_s,
                               const std::vector<Eigen::Vector3d>& v_ref, double tol_deg) {
  SensorVerdict v;
  v.expected = R_expected;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pairs;
  for (size_t i = 0; i < std::min(v_s.size(), v_ref.size()); ++i)
    if (v_s[i].allFinite() && v_ref[i].allFinite() && v_s[i].norm() > 1e-9 &&
        v_ref[i].norm() > 1e-9)
      pairs.emplace_back(v_s[i].normalized(), v_ref[i].normalized());
  if (pairs.empty()) {
    v.text = "not checked: no usable data";
    return v;
  }
  v.checked = true;
  // Orthogonal Procrustes (reflections allowed): measured = U V^T of
  // sum v_ref v_s^T (Kabsch without the det correction).
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (const auto& [s, r] : pairs) H += r * s.transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  v.measured = svd.matrixU() * svd.matrixV().transpose();
  double best = 1e9, identity = 1e9;
  int fitting = 0;
  for (const Eigen::Matrix3d& P : signedPermutations()) {
    const Eigen::Matrix3d R = R_expected * P;
    double worst = 0;
    for (const auto& [s, r] : pairs) worst = std::max(worst, angleDeg(R * s, r));
    if (worst <= tol_deg) ++fitting;
    if (P.isIdentity()) identity = worst;
    if (worst < best) {
      best = worst;
      v.pattern = P;
    }
  }
  // The expected mapping wins every tie within the tolerance.
  if (identity <= tol_deg) {
    v.pattern = Eigen::Matrix3d::Identity();
    best = identity;
  }
  v.residual_deg = best;
  v.unique = fitting <= 1;
  if (best > tol_deg) {
    v.text = "matches no axis pattern (nearest: " + describeAxisPattern(v.pattern) + ", off by " +
             fmt0(best) + " deg)";
    return v;
  }
  v.ok = v.pattern.isIdentity();
  v.text = describeAxisPattern(v.pattern);
  if (!v.unique) v.text += " (not fully determined: turn in more poses)";
  return v;
}

std::string BoardVerdict::summary() const {
  std::vector<std::string> out;
  const SensorVerdict* s[3] = {&gyr, &acc, &mag};
  if (!gyr.ok && !acc.ok && gyr.checked && acc.checked && gyr.text == acc.text) {
    out.push_back("gyro, accelerometer: " + gyr.text);
  } else {
    for (int i = 0; i < 2; ++i)
      if (!s[i]->ok) out.push_back(std::string(kSensorName[i]) + ": " + s[i]->text);
  }
  if (mag.checked && !mag.ok) out.push_back(mag.text);
  if (out.empty()) return mag.checked ? "OK" : "OK (magnetometer " + mag.text + ")";
  std::string r;
  for (const auto& t : out) r += (r.empty() ? "" : "; ") + t;
  return r;
}

Eigen::Vector3d MountingCheck::Acc3::mean() const {
  return n > 0 ? Eigen::Vector3d(sum / n) : Eigen::Vector3d::Constant(kNaN);
}

MountingCheck::MountingCheck(MountingCheckParams o) : o_(o) {}

void MountingCheck::setMounting(const fusion::Mounting& m) {
  mounting_ = m;
  mountingGiven_ = true;
  restart();
}

std::string MountingCheck::wanted() const {
  std::vector<std::string> w;
  for (int k = 0; k < 3; ++k)
    if (!found_[size_t(k)]) w.push_back(std::string("+") + char('X' + k));
  std::string s;
  for (size_t i = 0; i < w.size(); ++i)
    s += (i == 0 ? "" : i + 1 == w.size() ? " or " : ", ") + w[i];
  return s;
}

void MountingCheck::restart() {
  steps_ = {};
  data_ = {};
  found_ = {};
  verdicts_.clear();
  message_.clear();
  resetBoards();
  state_ = b_.empty() ? State::NoData : State::Settling;
}

void MountingCheck::resetBoards() {
  for (auto& b : b_) b = BoardState{};
  stillFor_s_ = 0;
  haveT_ = false;
}

void MountingCheck::onDeviceInfo(const DeviceInfo& info) {
  if (mountingGiven_ || info.boards.empty()) return;
  if (mountingFromInfo_ && mounting_.boards.size() == info.boards.size()) return;
  auto m = fusion::Mounting::fromDeviceInfo(info);
  mounting_ = m ? *m : fusion::Mounting::defaultCube(int(info.boards.size()));
  mountingFromInfo_ = true;
}

Eigen::Vector3d MountingCheck::currentTurn_deg() const {
  std::vector<Eigen::Vector3d> r;
  for (size_t i = 0; i < b_.size() && i < mounting_.boards.size(); ++i) {
    const Eigen::AngleAxisd aa(b_[i].q);
    r.push_back(mounting_.boards[i].R_bs * aa.axis() * aa.angle() / kDeg);
  }
  const Eigen::Vector3d m = median3(r);
  return m.allFinite() ? m : Eigen::Vector3d::Zero();
}

void MountingCheck::onSensorFrame(const SensorFrame& f) {
  if (f.n_boards <= 0 || state_ == State::Finished) return;
  const size_t n = size_t(f.n_boards);
  if (b_.size() != n) {
    if (!mountingGiven_ && mounting_.boards.size() != n)
      mounting_ = fusion::Mounting::defaultCube(int(n));
    b_.assign(n, BoardState{});
    steps_ = {};
    data_ = {};
    found_ = {};
    haveT_ = false;
    stillFor_s_ = 0;
    state_ = State::Settling;
  }
  if (mounting_.boards.size() < n) {
    message_ = "the mounting has " + std::to_string(mounting_.boards.size()) +
               " boards, the device sends " + std::to_string(n);
    return;
  }
  double dt = 0;
  if (haveT_) dt = f.t_s - tPrev_;
  tPrev_ = f.t_s;
  const bool first = !haveT_;
  haveT_ = true;
  if (!first && (dt <= 0 || dt > kMaxGap_s)) {
    if (state_ == State::Turning) message_ = "data gap during the turn: turn again";
    for (auto& b : b_) b = BoardState{};
    stillFor_s_ = 0;
    state_ = State::Settling;
    return;
  }
  std::vector<double> rates;
  for (size_t i = 0; i < n; ++i) {
    const BoardSample& s = f.boards[i];
    if (s.has(kBoardError) || !v3(s.gyr_radps).allFinite()) continue;
    rates.push_back(v3(s.gyr_radps).norm() / kDeg);
  }
  if (rates.empty()) return;
  const double rate = medianOf(rates);
  const bool still = rate < o_.rest_rate_dps;
  const bool moving = rate > o_.motion_rate_dps;

  auto integrate = [&] {
    for (size_t i = 0; i < n; ++i) {
      const BoardSample& s = f.boards[i];
      const Eigen::Vector3d w = v3(s.gyr_radps);
      if (s.has(kBoardError) || !w.allFinite()) continue;
      b_[i].q = (b_[i].q * expRot((w - b_[i].bias) * dt)).normalized();
    }
  };
  auto addStill = [&](bool tail) {
    for (size_t i = 0; i < n; ++i) {
      const BoardSample& s = f.boards[i];
      if (s.has(kBoardError)) continue;
      BoardState& b = b_[i];
      const Eigen::Vector3d w = v3(s.gyr_radps), a = v3(s.acc_mps2), m = v3(s.mag_uT);
      if (w.allFinite()) (tail ? b.tailGyr : b.restGyr).add(w);
      if (a.allFinite()) (tail ? b.tailAcc : b.restAcc).add(a);
      if (s.has(kMagFresh) && m.allFinite()) (tail ? b.tailMag : b.restMag).add(m);
    }
  };

  switch (state_) {
    case State::NoData:
    case State::Settling:
      state_ = State::Settling;
      if (still) {
        addStill(false);
        stillFor_s_ += dt;
        if (stillFor_s_ >= o_.rest_hold_s) {
          for (auto& b : b_) {
            b.bias = b.restGyr.n ? b.restGyr.mean() : Eigen::Vector3d::Zero();
            b.q = Eigen::Quaterniond::Identity();
          }
          state_ = State::Ready;
        }
      } else {
        for (auto& b : b_) b.restGyr = b.restAcc = b.restMag = Acc3{};
        stillFor_s_ = 0;
      }
      break;
    case State::Ready:
      if (still) {
        addStill(false);
        for (auto& b : b_) b.q = Eigen::Quaterniond::Identity();
      } else {
        integrate();
        if (moving) {
          for (auto& b : b_) {
            b.accBefore = b.restAcc.mean();
            b.magBefore = b.restMag.mean();
            b.tailGyr = b.tailAcc = b.tailMag = Acc3{};
          }
          stillFor_s_ = 0;
          state_ = State::Turning;
        }
      }
      break;
    case State::Turning:
      integrate();
      if (still) {
        addStill(true);
        stillFor_s_ += dt;
        if (stillFor_s_ >= o_.rest_hold_s) endTurn();
      } else {
        for (auto& b : b_) b.tailGyr = b.tailAcc = b.tailMag = Acc3{};
        stillFor_s_ = 0;
      }
      break;
    case State::Finished:
      break;
  }
}

void MountingCheck::endTurn() {
  const size_t n = b_.size();
  std::vector<Eigen::Vector3d> rot_s(n), rot_b(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::AngleAxisd aa(b_[i].q);
    rot_s[i] = aa.axis() * aa.angle();
    rot_b[i] = mounting_.boards[i].R_bs * rot_s[i];
  }
  const Eigen::Vector3d ref = median3(rot_b);
  const double angle = ref.allFinite() ? ref.norm() / kDeg : 0;
  // The body axis the turn is about (the nearest of +X, +Y, +Z), if close enough.
  int axis = -1;
  for (int k = 0; k < 3 && angle > 0; ++k)
    if (angleDeg(ref, Eigen::Vector3d::Unit(k)) <= o_.max_axis_error_deg) axis = k;
  const std::string want = wanted();
  if (angle < o_.min_angle_deg) {
    message_ = "turn of " + fmt0(angle) + " deg ignored: turn at least " +
               fmt0(o_.min_angle_deg) + " deg about " + want;
  } else if (axis < 0) {
    message_ = "turn of " + fmt0(angle) + " deg about " + axisName(ref) + " ignored: turn about " +
               want + " (right hand, positive)";
  } else if (found_[size_t(axis)]) {
    message_ = "turn of " + fmt0(angle) + " deg about " + axisName(ref) + " ignored: +" +
               char('X' + axis) + " is done, turn about " + want;
  } else {
    MountingStep st;
    st.axis = axis;
    st.rotation_b = ref;
    st.angle_deg = angle;
    steps_[size_t(axis)] = st;
    StepData d;
    for (size_t i = 0; i < n; ++i) {
      const bool seen = b_[i].tailGyr.n > 0;
      d.rot_s.push_back(seen ? rot_s[i] : Eigen::Vector3d::Constant(kNaN));
      d.accBefore.push_back(b_[i].accBefore);
      d.accAfter.push_back(b_[i].tailAcc.mean());
      d.magBefore.push_back(b_[i].magBefore);
      d.magAfter.push_back(b_[i].tailMag.mean());
    }
    data_[size_t(axis)] = std::move(d);
    found_[size_t(axis)] = true;
    message_ = "turn about +" + std::string(1, char('X' + axis)) + ": " + fmt0(angle) + " deg (" +
               std::to_string(found()) + " of 3)";
  }
  // The cube is still now: this rest is the next step's "before".
  for (auto& b : b_) {
    b.restGyr = b.tailGyr;
    b.restAcc = b.tailAcc;
    b.restMag = b.tailMag;
    if (b.restGyr.n) b.bias = b.restGyr.mean();
    b.q = Eigen::Quaterniond::Identity();
  }
  state_ = State::Ready;
  if (found() == 3) {
    evaluate();
    state_ = State::Finished;
  }
}

void MountingCheck::evaluate() {
  const size_t n = b_.size();
  verdicts_.clear();
  // References per step: the boards' consensus in body axes.
  std::vector<Eigen::Vector3d> gBefore, gAfter, dmRef;
  for (const StepData& d : data_) {
    std::vector<Eigen::Vector3d> gb, ga, dm;
    for (size_t i = 0; i < n; ++i) {
      gb.push_back(mounting_.boards[i].R_bs * d.accBefore[i]);
      ga.push_back(mounting_.boards[i].R_bs * d.accAfter[i]);
      dm.push_back(mounting_.boards[i].R_bm * (d.magAfter[i] - d.magBefore[i]));
    }
    gBefore.push_back(median3(gb));
    gAfter.push_back(median3(ga));
    const Eigen::Vector3d m = median3(dm);
    dmRef.push_back(m.allFinite() && m.norm() >= o_.min_field_change_uT
                        ? m
                        : Eigen::Vector3d::Constant(kNaN));
  }
  for (size_t i = 0; i < n; ++i) {
    const fusion::BoardMounting& bm = mounting_.boards[i];
    BoardVerdict v;
    v.id = bm.id.empty() ? "b" + std::to_string(i + 1) : bm.id;
    std::vector<Eigen::Vector3d> gs, gr, as, ar, ms, mr;
    for (size_t k = 0; k < data_.size(); ++k) {
      const StepData& d = data_[k];
      gs.push_back(d.rot_s[i]);
      gr.push_back(steps_[k].rotation_b);
      as.push_back(d.accBefore[i]);
      ar.push_back(gBefore[k]);
      as.push_back(d.accAfter[i]);
      ar.push_back(gAfter[k]);
      ms.push_back(d.magAfter[i] - d.magBefore[i]);
      mr.push_back(dmRef[k]);
    }
    const double tol = o_.match_tolerance_deg;
    v.gyr = matchAxisPattern(bm.R_bs, gs, gr, tol);
    v.acc = matchAxisPattern(bm.R_bs, as, ar, tol);
    v.mag = matchAxisPattern(bm.R_bm, ms, mr, tol);
    if (!v.mag.checked)
      v.mag.text = "not checked: no field change above " + fmt0(o_.min_field_change_uT) + " uT";
    else if (!v.mag.ok)
      v.mag.text = "magnetometer axes not the LSM303AGR's expected mapping: " + v.mag.text;
    verdicts_.push_back(std::move(v));
  }
}

}  // namespace rimu::calib
