// SPDX-License-Identifier: GPL-3.0-or-later
#include "Pty.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace rimu::cli {

Result<Pty> Pty::open(const std::string& link) {
  Pty p;
  p.master_ = posix_openpt(O_RDWR | O_NOCTTY);
  if (p.master_ < 0 || grantpt(p.master_) != 0 || unlockpt(p.master_) != 0) {
    return Error{std::string("cannot create a pseudo-terminal: ") + std::strerror(errno)};
  }
  const char* name = ptsname(p.master_);
  if (!name) return Error{std::string("cannot name the pseudo-terminal: ") + std::strerror(errno)};
  p.path_ = name;
  p.slave_ = ::open(name, O_RDWR | O_NOCTTY);
  if (p.slave_ < 0) return Error{"cannot open " + p.path_ + ": " + std::strerror(errno)};
  termios t{};
  if (tcgetattr(p.slave_, &t) == 0) {
    cfmakeraw(&t);  // 8N1, no echo, no line discipline: bytes pass as they are
    cfsetispeed(&t, B115200);
    cfsetospeed(&t, B115200);
    tcsetattr(p.slave_, TCSANOW, &t);
  }
  const int fl = fcntl(p.master_, F_GETFL);
  fcntl(p.master_, F_SETFL, fl | O_NONBLOCK);
  if (!link.empty()) {
    // Replace the link atomically: a client never sees it missing.
    const std::string tmp = link + ".tmp" + std::to_string(getpid());
    ::unlink(tmp.c_str());
    if (::symlink(p.path_.c_str(), tmp.c_str()) != 0 ||
        std::rename(tmp.c_str(), link.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      ::unlink(tmp.c_str());
      return Error{"cannot create the link " + link + " -> " + p.path_ + ": " + why};
    }
    p.link_ = link;
  }
  return p;
}

Pty::Pty(Pty&& o) noexcept
    : master_(o.master_), slave_(o.slave_), path_(std::move(o.path_)), link_(std::move(o.link_)) {
  o.master_ = o.slave_ = -1;
  o.link_.clear();
}

Pty::~Pty() {
  if (!link_.empty()) {
    // Remove the link only if it still points at our pty (a newer simulator may own it).
    char buf[256];
    const ssize_t n = ::readlink(link_.c_str(), buf, sizeof buf - 1);
    if (n > 0 && std::string(buf, size_t(n)) == path_) ::unlink(link_.c_str());
  }
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
}

}  // namespace rimu::cli
