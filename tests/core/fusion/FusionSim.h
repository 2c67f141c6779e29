// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Test helpers for the fusion tests: the simulator's cube as a Mounting and a
// WeightTable built from its TRUE noise (so tests do not depend on the weight
// engine), and a simulated run pushed through RimuDecoder -> Fuser.
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fusion/Comparison.h"
#include "fusion/Fuser.h"
#include "protocol/RimuDecoder.h"
#include "model/Earth.h"
#include "sim/SimConfig.h"
#include "sim/Simulator.h"

namespace rimu::test {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

inline fusion::Mounting mountingOf(const sim::SimConfig& cfg) {
  fusion::Mounting m;
  for (const auto& b : cfg.boards) {
    fusion::BoardMounting bm;
    bm.id = b.id;
    bm.face = b.face;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        bm.R_bs(i, j) = b.rotation[size_t(i)][size_t(j)];
        bm.R_bm(i, j) = b.mag_rotation[size_t(i)][size_t(j)];
      }
    bm.r_m = Eigen::Vector3d(b.position_m[0], b.position_m[1], b.position_m[2]);
    m.boards.push_back(bm);
  }
  return m;
}

// Sensor axis of board b feeding body axis k (signed permutation mountings).
inline int sensorAxis(const sim::Mat3& R, int k) {
  for (int a = 0; a < 3; ++a)
    if (std::abs(R[size_t(k)][size_t(a)]) > 0.5) return a;
  return k;
}

enum class W { InverseVariance, Paper, Equal };

// Weights from the configuration's true N (and B for "paper") in body axes.
inline fusion::WeightTable weightsOf(const sim::SimConfig& cfg, W method) {
  fusion::WeightTable t;
  for (const auto& b : cfg.boards) t.board_ids.push_back(b.id);
  for (int s = 0; s < 3; ++s) {
    t.weights[size_t(s)].resize(cfg.boards.size());
    t.noise[size_t(s)].resize(cfg.boards.size());
  }
  for (int k = 0; k < 3; ++k) {
    for (int s = 0; s < 3; ++s) {
      double sum = 0;
      for (size_t b = 0; b < cfg.boards.size(); ++b) {
        const auto& bc = cfg.boards[b];
        const int a = sensorAxis(s == 2 ? bc.mag_rotation : bc.rotation, k);
        double N = 1, B = 1;
        if (s == 0) {
          N = bc.gyr.arw[size_t(a)] / 60 * kDeg;   // deg/sqrt(h) -> rad/s/sqrt(Hz)
          B = bc.gyr.bi[size_t(a)] / 3600 * kDeg;  // deg/h -> rad/s
        } else if (s == 1) {
          N = bc.acc.vrw[size_t(a)] / 60;         // m/s/sqrt(h) -> m/s^2/sqrt(Hz)
          B = bc.acc.bi[size_t(a)] * 9.80665e-3;  // mg -> m/s^2
        } else {
          N = bc.mag.noise_uT[size_t(a)];
        }
        t.noise[size_t(s)][b][size_t(k)].N = N;
        t.noise[size_t(s)][b][size_t(k)].B = B;
        double w = 1;
        if (method == W::InverseVariance || s == 2) w = 1 / (N * N);
        if (method == W::Paper && s < 2) w = 1 / (B * N);
        if (method == W::Equal) w = 1;
        t.weights[size_t(s)][b][size_t(k)] = w;
        sum += w;
      }
      for (size_t b = 0; b < cfg.boards.size(); ++b) t.weights[size_t(s)][b][size_t(k)] /= sum;
    }
  }
  t.rate_hz = 125;
  return t;
}

// What a run produced. Per-board body-frame values are kept only when asked
// (board[b][c][i], c = gyr x,y,z, acc x,y,z).
struct RunResult {
  std::vector<FusedSample> fused;
  std::vector<fusion::FdiEvent> events;
  std::vector<std::array<std::vector<double>, 6>> board;
  std::vector<std::array<double, 4>> truthF;  // t, specific force at the centre, body
  std::string report;
  uint64_t frames = 0;
};

struct FusedCollector : FrameSink {
  std::vector<FusedSample>* out = nullptr;
  FrameSink* also = nullptr;
  void onFusedSample(const FusedSample& s) override {
    out->push_back(s);
    if (also) also->onFusedSample(s);
  }
};

struct Tee : FrameSink {
  fusion::Fuser* fuser = nullptr;
  fusion::Comparison* cmp = nullptr;
  RunResult* res = nullptr;
  const fusion::Mounting* m = nullptr;
  bool keepBoards = false;
  void onDeviceInfo(const DeviceInfo& i) override {
    fuser->onDeviceInfo(i);
    if (cmp) cmp->onDeviceInfo(i);
  }
  void onSensorFrame(const SensorFrame& f) override {
    ++res->frames;
    fuser->onSensorFrame(f);
    if (cmp) cmp->onSensorFrame(f);
    if (!keepBoards) return;
    for (int b = 0; b < f.n_boards && b < int(res->board.size()); ++b) {
      const auto& bm = m->boards[size_t(b)];
      const Eigen::Vector3d g = bm.R_bs * Eigen::Vector3d(f.boards[size_t(b)].gyr_radps[0],
                                                          f.boards[size_t(b)].gyr_radps[1],
                                                          f.boards[size_t(b)].gyr_radps[2]);
      const Eigen::Vector3d a = bm.R_bs * Eigen::Vector3d(f.boards[size_t(b)].acc_mps2[0],
                                                          f.boards[size_t(b)].acc_mps2[1],
                                                          f.boards[size_t(b)].acc_mps2[2]);
      for (int k = 0; k < 3; ++k) {
        res->board[size_t(b)][size_t(k)].push_back(g[k]);
        res->board[size_t(b)][size_t(3 + k)].push_back(a[k]);
      }
    }
  }
  void onStimSample(const StimSample& s) override {
    if (cmp) cmp->onStimSample(s);
  }
};

struct RunSpec {
  sim::SimConfig cfg = sim::defaultConfig();
  std::string profile = "static";
  double duration_s = 120;
  uint64_t seed = 7;
  std::vector<std::string> faults;
  W weights = W::InverseVariance;
  std::vector<std::string> exclude;  // boards given weight 0 (fusion::excludeBoards)
  fusion::FuserOptions fuser;
  bool keepBoards = false;
  bool truth = false;
  bool compare = false;
};

inline Result<RunResult> runFusion(const RunSpec& spec) {
  RunResult res;
  sim::SimOptions opt;
  opt.profile = spec.profile;
  opt.duration_s = spec.duration_s;
  opt.seed = spec.seed;
  opt.faults = spec.faults;
  auto sim = sim::Simulator::create(spec.cfg, opt);
  if (!sim) return sim.error();
  const fusion::Mounting m = mountingOf(spec.cfg);
  FusedCollector col;
  col.out = &res.fused;
  std::unique_ptr<fusion::Comparison> cmp;
  if (spec.compare) {
    cmp = std::make_unique<fusion::Comparison>(m, fusion::ComparisonOptions{});
    col.also = cmp.get();
  }
  auto table = fusion::excludeBoards(weightsOf(spec.cfg, spec.weights), spec.exclude);
  if (!table) return table.error();
  auto fuser = fusion::Fuser::create(m, *table, spec.fuser, &col);
  if (!fuser) return fuser.error();
  if (spec.truth) {
    const model::EarthModel earth{spec.cfg.earth.latitude_deg, spec.cfg.earth.height_m,
                                spec.cfg.earth.field_uT, spec.cfg.earth.inclination_deg,
                                spec.cfg.earth.declination_deg};
    const Eigen::Vector3d gn = earth.gravity_n();
    (*sim)->setTruthCallback([&res, gn](double t, const sim::Kinematics& k) {
      const Eigen::Vector3d f = k.q_nb.conjugate() * (k.a_n_mps2 - gn);
      res.truthF.push_back({t, f.x(), f.y(), f.z()});
    });
  }
  Tee tee;
  tee.fuser = fuser->get();
  tee.cmp = cmp.get();
  tee.res = &res;
  tee.m = &m;
  tee.keepBoards = spec.keepBoards;
  if (spec.keepBoards) res.board.resize(m.boards.size());
  RimuDecoder dec;
  std::vector<uint8_t> bytes;
  bool more = true;
  while (more) {
    bytes.clear();
    more = (*sim)->run((*sim)->time_s() + 10, bytes);
    dec.feed(bytes.data(), bytes.size(), tee);
  }
  dec.finish(tee);
  (*fuser)->finish();
  res.events = (*fuser)->events();
  if (cmp) res.report = cmp->report();
  return res;
}

inline std::string eventsText(const std::vector<fusion::FdiEvent>& ev, size_t max = 10) {
  std::string s;
  for (size_t i = 0; i < ev.size() && i < max; ++i) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.3f b%d %d %c %s %s; ", ev[i].t_s, ev[i].board + 1,
                  int(ev[i].sensor), "xyz"[ev[i].axis], ev[i].isolated ? "isolated" : "restored",
                  fusion::faultReasonName(ev[i].reason));
    s += buf;
  }
  return s;
}

}  // namespace rimu::test
