// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/Truth.h"

#include <cerrno>
#include <cmath>
#include <cstring>

namespace rimu::sim {

namespace {
std::string osReason(int err) { return err != 0 ? std::strerror(err) : "unknown error"; }
// Values that print as zero are written as 0 (not "-0.000000").
double clean(double v, double half_ulp) { return std::abs(v) < half_ulp ? 0.0 : v; }
}  // namespace

Result<std::unique_ptr<TruthWriter>> TruthWriter::open(const std::string& path) {
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    return Error{"cannot open truth file '" + path + "' for writing: " + osReason(errno)};
  }
  std::unique_ptr<TruthWriter> w(new TruthWriter(f, path));
  std::fputs("t_s,qw,qx,qy,qz,heading,pitch,roll\n", f);
  return w;
}

TruthWriter::~TruthWriter() {
  if (f_ != nullptr) std::fclose(f_);
}

void TruthWriter::write(double t_s, const Kinematics& k) {
  if (f_ == nullptr) return;
  Eigen::Quaterniond q = k.q_nb.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  Eigen::Vector3d hpr = headingPitchRoll_deg(q);
  if (hpr.x() >= 360.0 - 0.5e-6) hpr.x() = 0.0;  // would print as 360.000000
  for (double& a : hpr) a = clean(a, 0.5e-6);
  for (double& c : q.coeffs()) c = clean(c, 0.5e-9);
  errno = 0;
  const int n = std::fprintf(f_, "%.6f,%.9f,%.9f,%.9f,%.9f,%.6f,%.6f,%.6f\n", t_s, q.w(), q.x(),
                             q.y(), q.z(), hpr.x(), hpr.y(), hpr.z());
  if (n < 0 && err_ == 0) err_ = errno != 0 ? errno : EIO;
}

Status TruthWriter::close() {
  if (f_ == nullptr) return okStatus();
  errno = 0;
  const bool flushFailed = std::fflush(f_) != 0;
  const int flushErr = errno;
  const bool streamFailed = std::ferror(f_) != 0;
  errno = 0;
  const bool closeFailed = std::fclose(f_) != 0;
  const int closeErr = errno;
  f_ = nullptr;
  if (flushFailed || streamFailed || closeFailed) {
    const int err = err_ != 0 ? err_ : (flushErr != 0 ? flushErr : closeErr);
    return Error{"error writing truth file '" + path_ + "': " + osReason(err)};
  }
  return okStatus();
}

}  // namespace rimu::sim
