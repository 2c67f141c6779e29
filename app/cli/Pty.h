// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A pseudo-terminal that looks like the cube's USB CDC port: raw mode, no
// echo, and an optional symlink that keeps pointing at the current pty when
// the simulator is restarted. POSIX only.

#include <string>

#include "common/Result.h"

namespace rimu::cli {

class Pty {
 public:
  static Result<Pty> open(const std::string& link);
  Pty(Pty&& o) noexcept;
  Pty& operator=(Pty&&) = delete;
  Pty(const Pty&) = delete;
  ~Pty();
  int fd() const { return master_; }
  const std::string& path() const { return path_; }

 private:
  Pty() = default;
  int master_ = -1;
  int slave_ = -1;  // held open so the master never sees a hang-up between clients
  std::string path_, link_;
};

}  // namespace rimu::cli
