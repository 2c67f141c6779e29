// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/Files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

namespace rimu {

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

Status writeWholeFile(const std::string& path, const std::string& content) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return Error{"cannot write " + path + ": " + why()};
  const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) return Error{"cannot write " + path + ": " + why()};
  return okStatus();
}

Result<std::string> readWholeFile(const std::string& path, std::size_t max_bytes) {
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

}  // namespace rimu
