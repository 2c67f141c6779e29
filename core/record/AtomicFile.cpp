// SPDX-License-Identifier: GPL-3.0-or-later
#include "record/AtomicFile.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>

namespace rimu::record {

namespace {
std::string why() { return std::strerror(errno); }
}  // namespace

Status writeFileAtomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Error{"cannot create " + tmp + ": " + why()};
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t w = ::write(fd, content.data() + done, content.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const std::string e = why();
      ::close(fd);
      ::unlink(tmp.c_str());
      return Error{"cannot write " + tmp + ": " + e};
    }
    done += size_t(w);
  }
  if (::fsync(fd) != 0) {
    const std::string e = why();
    ::close(fd);
    ::unlink(tmp.c_str());
    return Error{"cannot write " + tmp + ": " + e};
  }
  ::close(fd);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string e = why();
    ::unlink(tmp.c_str());
    return Error{"cannot replace " + path + ": " + e};
  }
  std::error_code ec;
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);  // makes the rename durable; some file systems refuse: not an error
    ::close(dfd);
  }
  return okStatus();
}

Result<std::string> readWholeFile(const std::string& path, size_t max_bytes) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), std::fclose);
  if (!f) return Error{"cannot open " + path + ": " + why()};
  std::string s;
  char buf[65536];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) {
    s.append(buf, n);
    if (s.size() > max_bytes)
      return Error{path + ": larger than " + std::to_string(max_bytes >> 20) + " MiB"};
  }
  if (std::ferror(f.get())) return Error{"cannot read " + path + ": " + why()};
  return s;
}

double hostNow_s() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

std::string isoTime(double unix_s, bool milliseconds) {
  // Years 0001..9999 only (ISO 8601 without extension); anything else,
  // e.g. a corrupt manifest's start_s, has no ISO form (and would overflow
  // time_t's conversion).
  if (!(unix_s >= -62135596800.0 && unix_s < 253402300800.0)) return "";
  const std::time_t t = std::time_t(std::floor(unix_s));
  std::tm tm{};
  if (!gmtime_r(&t, &tm)) return "";
  char buf[96];  // room for any int fields (gcc -Wformat-truncation)
  const int ms = std::min(999, int((unix_s - std::floor(unix_s)) * 1000));
  if (milliseconds)
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                  tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  else
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02dZ", tm.tm_year + 1900,
                  tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec);
  return buf;
}

}  // namespace rimu::record
