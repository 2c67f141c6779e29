// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The simulated cube through RimuDecoder -> Fuser -> AttitudeFeeder (ESKF),
// with the simulator's truth (body -> NED) at every frame.
#include <vector>

#include "FusionSim.h"
#include "attitude/AttitudeCompare.h"
#include "attitude/AttitudeFeeder.h"

namespace rimu::test {

struct AttitudeRun {
  std::vector<double> t;
  std::vector<Eigen::Quaterniond> est, truth;  // at the fused sample times
  std::vector<Eigen::Vector3d> gyr, biasEst;     // fused gyro [rad/s] and bias estimate, body
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  attitude::EskfCounters counters;
};

// The ESKF's gyro noise from the fused cube's Allan parameters, as `rimu
// attitude --weights` takes them: the weight table of the simulated cube
// (inverse variance, the true N and B of every board) with each board's true
// RRW (K) added, through fusion::predictFused.
inline attitude::GyroNoise fusedAllanNoise(const sim::SimConfig& cfg = sim::defaultConfig()) {
  fusion::WeightTable t = weightsOf(cfg, W::InverseVariance);
  for (size_t b = 0; b < cfg.boards.size(); ++b)
    for (int k = 0; k < 3; ++k) {
      const int a = sensorAxis(cfg.boards[b].rotation, k);
      t.noise[0][b][size_t(k)].K = cfg.boards[b].gyr.rrw[size_t(a)] / 3600 / 60 * kDeg;
    }
  return attitude::gyroNoiseOfTable(t, "the simulated cube");
}

// calibrated: the accelerometers' turn-on biases (18-36 mg per board in the
// default configuration, a 0.8 deg tilt of the fused cube that no attitude
// filter can see at rest) are taken out, as the sensor calibration
// (core/calib) does before the filter; noise, bias instability, temperature
// drift, scale factors and misalignments stay.
inline Result<AttitudeRun> runAttitude(const std::string& profile, double duration_s,
                                       const attitude::EskfParams& p, uint64_t seed = 3,
                                       bool calibrated = true,
                                       const std::vector<std::string>& disturbances = {}) {
  AttitudeRun run;
  sim::SimConfig cfg = sim::defaultConfig();
  if (calibrated)
    for (auto& b : cfg.boards) b.acc.bias = {0, 0, 0};
  sim::SimOptions opt;
  opt.profile = profile;
  opt.duration_s = duration_s;
  opt.seed = seed;
  opt.disturbances = disturbances;
  auto sim = sim::Simulator::create(cfg, opt);
  if (!sim) return sim.error();
  const fusion::Mounting m = mountingOf(cfg);
  std::vector<double> tt;
  std::vector<Eigen::Quaterniond> tq;
  (*sim)->setTruthCallback([&](double t, const sim::Kinematics& k) {
    tt.push_back(t);
    tq.push_back(k.q_nb);
  });
  attitude::AttitudeFeeder feeder(p, "fused", m);
  feeder.setEstimateCallback([&](const attitude::AttitudeEstimate& e) {
    run.t.push_back(e.t_s);
    run.est.push_back(e.q_nb);
    run.biasEst.push_back(e.bias_radps);
  });
  feeder.setSampleCallback(
      [&](const attitude::MotionSample& s) { run.gyr.push_back(s.gyr_radps); });
  auto fuser = fusion::Fuser::create(m, weightsOf(cfg, W::InverseVariance), {}, &feeder);
  if (!fuser) return fuser.error();
  struct In : FrameSink {
    fusion::Fuser* f = nullptr;
    void onDeviceInfo(const DeviceInfo& i) override { f->onDeviceInfo(i); }
    void onSensorFrame(const SensorFrame& s) override { f->onSensorFrame(s); }
  } in;
  in.f = fuser->get();
  RimuDecoder dec;
  std::vector<uint8_t> bytes;
  bool more = true;
  while (more) {
    bytes.clear();
    more = (*sim)->run((*sim)->time_s() + 10, bytes);
    dec.feed(bytes.data(), bytes.size(), in);
  }
  dec.finish(in);
  (*fuser)->finish();
  run.truth = attitude::interpolateQuat(tt, tq, run.t);
  run.bias = feeder.filter().gyroBias();
  run.counters = feeder.filter().counters();
  return run;
}

}  // namespace rimu::test
