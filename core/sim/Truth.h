// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The --truth file: `t_s,qw,qx,qy,qz,heading,pitch,roll` (body -> NED,
// degrees), one row per frame, written as the simulation runs. The quaternion
// is normalised with qw >= 0 (%.9f), angles are headingPitchRoll_deg()
// (%.6f), t_s %.6f.

#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "common/Result.h"
#include "sim/Motion.h"

namespace rimu::sim {

class TruthWriter {
 public:
  static Result<std::unique_ptr<TruthWriter>> open(const std::string& path);
  ~TruthWriter();
  TruthWriter(const TruthWriter&) = delete;
  TruthWriter& operator=(const TruthWriter&) = delete;
  void write(double t_s, const Kinematics& k);  // no-op after close()
  Status close();  // flushes; reports a write error (disk full) as an Error

 private:
  TruthWriter(std::FILE* f, std::string path) : f_(f), path_(std::move(path)) {}
  std::FILE* f_ = nullptr;
  std::string path_;
  int err_ = 0;  // errno of the first failed write
};

}  // namespace rimu::sim
