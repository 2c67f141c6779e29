// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The --truth file: `t_s,qw,qx,qy,qz,heading,pitch,roll` (body -> NED,
// degrees), one row per frame, written as the simulation runs.

#include <cstdio>
#include <string>

#include "common/Result.h"
#include "sim/Motion.h"

namespace rimu::sim {

class TruthWriter {
 public:
  static Result<std::unique_ptr<TruthWriter>> open(const std::string& path);
  ~TruthWriter();
  TruthWriter(const TruthWriter&) = delete;
  TruthWriter& operator=(const TruthWriter&) = delete;
  void write(double t_s, const Kinematics& k);
  Status close();  // flushes; reports a write error (disk full) as an Error

 private:
  TruthWriter(std::FILE* f, std::string path) : f_(f), path_(std::move(path)) {}
  std::FILE* f_ = nullptr;
  std::string path_;
};

}  // namespace rimu::sim
