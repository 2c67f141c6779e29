// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A fixed-interval Rauch-Tung-Striebel smoother on the ESKF's error state
// (docs/attitude.md "Smoother"): a recorded run gets the attitude of every
// sample from all samples, before and after it.
//
// Forward: the Eskf runs as online (Eskf::setTrace on) and record() keeps,
// per sample, the posterior x_k = (q_k, b_k), P_k and the prediction to the
// next sample (dq, P_pred). Backward, from the last sample (Rauch, Tung and
// Striebel 1965; in error-state form e.g. Sola 2017 arXiv:1711.02508 and
// Simon, "Optimal State Estimation", 2006, sec. 9.4.2):
//   C_k   = P_k F_k+1^T P_pred,k+1^-1
//   d     = x_s,k+1 (-) x_pred,k+1   (angle: Log(q_pred^-1 (x) q_s), local; bias: b_s - b_k)
//   x_s,k = x_k (+) C_k d
//   P_s,k = P_k + C_k (P_s,k+1 - P_pred,k+1) C_k^T
// with F = [[R{dq}^T, -I dt], [0, I]] the filter's own transition. A sample
// without prediction (the first, a bad time step) keeps the next sample's
// smoothed state. Memory: bytesPerSample() per recorded sample; a caller
// that bounds it smooths overlapping blocks (AttitudeFeeder::setSmoothing).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <deque>
#include <vector>

#include "attitude/Eskf.h"

namespace rimu::attitude {

class RtsSmoother {
 public:
  // After each Eskf::step of a filter with setTrace(true).
  void record(double t_s, const Eskf& filter);
  // The backward pass over every recorded sample, from the last one (its
  // filtered state is its smoothed state). The records are kept: more
  // samples may follow and smooth() run again.
  void smooth();
  // Forgets the first n records (already used); the smoothed results go too.
  void dropFront(size_t n);

  size_t size() const { return steps_.size(); }
  double t_s(size_t i) const { return steps_[i].t_s; }
  bool valid(size_t i) const { return steps_[i].valid; }
  // Smoothed after smooth(), else filtered.
  const Eigen::Quaterniond& q_nb(size_t i) const { return out_.empty() ? steps_[i].q : out_[i].q; }
  const Eigen::Vector3d& gyroBias(size_t i) const { return out_.empty() ? steps_[i].b : out_[i].b; }
  // The attitude error sigma [rad] (sqrt of the trace of the angle block of
  // the smoothed covariance, else the filtered one).
  double angleSigma_rad(size_t i) const;
  static constexpr size_t bytesPerSample() { return sizeof(Step) + sizeof(Out); }

 private:
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  struct Step {
    double t_s = 0, dt_s = 0;
    bool valid = false, propagated = false;
    Eigen::Quaterniond q, dq;  // posterior; prediction increment into this sample
    Eigen::Vector3d b;
    Mat6 P, P_pred;  // posterior; prediction into this sample
  };
  struct Out {
    Eigen::Quaterniond q;
    Eigen::Vector3d b;
    double sigma_rad = 0;
  };
  std::deque<Step> steps_;
  std::vector<Out> out_;  // empty until smooth()
};

}  // namespace rimu::attitude
