// SPDX-License-Identifier: GPL-3.0-or-later
#include "record/Recorder.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "common/Files.h"


namespace rimu::record {

namespace fs = std::filesystem;

namespace {
constexpr char kTimesMagic[8] = {'R', 'I', 'M', 'U', 'H', 'T', '1', '\n'};
constexpr size_t kTimeRecord = 16;

void putLe64(std::vector<uint8_t>& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(uint8_t(v >> (8 * i)));
}

Status writeAll(int fd, const uint8_t* p, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return Error{std::strerror(w < 0 ? errno : ENOSPC)};
    p += w;
    n -= size_t(w);
  }
  return okStatus();
}
}  // namespace

std::string Recorder::path(const std::string& name) const {
  return (fs::path(opt_.dir) / name).string();
}

Result<std::unique_ptr<Recorder>> Recorder::create(const RecorderOptions& opt, double now_s) {
  std::unique_ptr<Recorder> r(new Recorder(opt));
  r->tee_ = opt.frames;
  if (auto s = r->open(now_s); !s) return s.error();
  return r;
}

Recorder::~Recorder() {
  if (fd_ >= 0) ::close(fd_);
  if (times_fd_ >= 0) ::close(times_fd_);
}

Status Recorder::open(double now_s) {
  std::error_code ec;
  const std::string stream = path(record::kStreamName);
  const std::string manifest = path(record::kManifestName);
  const bool exists = fs::exists(stream, ec);
  if (exists && !opt_.resume)
    return Error{opt_.dir + " already holds a recording (" + record::kStreamName +
                 "); choose a new directory, or resume it"};
  if (!exists && opt_.resume) {
    // Resuming a directory that never got data: a fresh start.
    opt_.resume = false;
  }
  fs::create_directories(opt_.dir, ec);
  if (!fs::is_directory(opt_.dir, ec))
    return Error{"cannot create the session directory " + opt_.dir + ": " + ec.message()};

  m_.source = opt_.source;
  m_.configuration = opt_.configuration;
  m_.start_s = now_s;
  now_s_ = now_s;
  if (opt_.resume && fs::exists(manifest, ec)) {
    auto text = readWholeFile(manifest);
    if (!text) return text.error();
    auto old = record::parseManifest(*text, manifest);
    if (!old) return old.error();
    m_ = std::move(*old);
    m_.complete = false;
    m_.stop_s.reset();
    m_.stop_reason.clear();
  }
  fd_ = ::open(stream.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) return Error{"cannot create " + stream + ": " + std::strerror(errno)};
  struct stat st {};
  if (::fstat(fd_, &st) == 0) written_ = uint64_t(st.st_size);

  const std::string times = path(record::kHostTimesName);
  times_fd_ = ::open(times.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (times_fd_ < 0) return Error{"cannot create " + times + ": " + std::strerror(errno)};
  struct stat ts {};
  ::fstat(times_fd_, &ts);
  uint64_t tsize = uint64_t(ts.st_size);
  if (tsize < sizeof kTimesMagic) {
    if (::ftruncate(times_fd_, 0) != 0) return Error{"cannot truncate " + times};
    if (auto s =
            writeAll(times_fd_, reinterpret_cast<const uint8_t*>(kTimesMagic), sizeof kTimesMagic);
        !s)
      return Error{"cannot write " + times + ": " + s.error().message};
  } else {
    // A crash may have cut the last record: keep whole records only.
    tsize -= (tsize - sizeof kTimesMagic) % kTimeRecord;
    if (::ftruncate(times_fd_, off_t(tsize)) != 0) return Error{"cannot truncate " + times};
    ::lseek(times_fd_, 0, SEEK_END);
  }

  if (opt_.resume) {
    // Decode what is there (device info, counters), then separate the old
    // bytes from the new with one delimiter.
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(stream.c_str(), "rb"),
                                                       std::fclose);
    if (!in) return Error{"cannot read " + stream + ": " + std::strerror(errno)};
    std::vector<uint8_t> chunk(1 << 20);
    size_t n;
    while ((n = std::fread(chunk.data(), 1, chunk.size(), in.get())) > 0)
      decoder_.feed(chunk.data(), n, *this);
    // A file cut by power loss may end inside a packet: close it with a delimiter.
    const uint8_t zero = 0;
    buf_.push_back(zero);
    fed_ = buf_.size();
    decoder_.feed(&zero, 1, *this);
    const double since = m_.updated_s > 0 ? std::min(m_.updated_s, now_s) : now_s;
    if (m_.gaps.size() < record::Manifest::kMaxEvents)
      m_.gaps.push_back({since, now_s, "recorder restarted (it had stopped or crashed)", written_});
    addEvent(now_s, "resumed", "recording resumed at byte " + std::to_string(written_));
  }
  last_write_s_ = last_sync_s_ = now_s;
  if (auto s = writeOut(true); !s) return s;
  return writeManifest(now_s);
}

void Recorder::addEvent(double t, const std::string& kind, const std::string& text) {
  if (m_.events.size() < record::Manifest::kMaxEvents)
    m_.events.push_back({t, kind, text});
  else
    ++m_.events_dropped;
  dirty_manifest_ = true;
}

Status Recorder::fail(const std::string& what) {
  if (error_.empty()) error_ = what;
  return Error{error_};
}

Status Recorder::append(const uint8_t* p, size_t n, double now_s) {
  if (failed()) return Error{error_};
  now_s_ = now_s;
  if (syncing_) {
    // After a (re)connection the first bytes may be the tail of a packet sent
    // before we listened: start at the first delimiter.
    const void* z = std::memchr(p, 0, n);
    size_t skip = z ? size_t(static_cast<const uint8_t*>(z) - p) + 1 : n;
    if (z && skipped_ == 0) {
      // Unless they are a whole packet (a port that starts clean, as a pty does).
      RimuDecoder probe;
      FrameSink none;
      probe.feed(p, skip, none);
      if (probe.stats().skipped_bytes == 0 && probe.stats().crc_errors == 0) skip = 0;
    }
    skipped_ += skip;
    p += skip;
    n -= skip;
    if (!z) return okStatus();
    syncing_ = false;
    if (skipped_ > 0)
      addEvent(now_s, "sync",
               "skipped " + std::to_string(skipped_) +
                   " bytes before the first packet boundary of the connection");
    skipped_ = 0;
  }
  if (n == 0) return okStatus();
  if (now_s - last_time_rec_s_ >= opt_.host_time_interval_s) {
    putLe64(times_, bytes());
    putLe64(times_, uint64_t(int64_t(std::llround(now_s * 1e6))));
    last_time_rec_s_ = now_s;
  }
  buf_.insert(buf_.end(), p, p + n);
  // The decoder sees whole packets only: what the file will hold.
  if (const void* z = ::memrchr(p, 0, n)) {
    const size_t end = buf_.size() - n + size_t(static_cast<const uint8_t*>(z) - p) + 1;
    decoder_.feed(buf_.data() + fed_, end - fed_, *this);
    fed_ = end;
  }
  if (buf_.size() >= opt_.buffer_bytes || now_s - last_write_s_ >= opt_.write_interval_s) {
    last_write_s_ = now_s;
    return writeOut(false);
  }
  return okStatus();
}

Status Recorder::writeOut(bool all) {
  if (failed()) return Error{error_};
  size_t n = buf_.size();
  if (!all && n > 0) {
    // Up to the last packet delimiter: the file always ends between packets.
    const void* z = ::memrchr(buf_.data(), 0, n);
    if (z)
      n = size_t(static_cast<const uint8_t*>(z) - buf_.data()) + 1;
    else if (n < 2 * RIMU_MAX_WIRE)
      n = 0;  // an unfinished packet: wait for its end
  }
  if (n > fed_) {  // garbage without delimiters, or the final write
    decoder_.feed(buf_.data() + fed_, n - fed_, *this);
    fed_ = n;
  }
  if (n > 0) {
    if (auto s = writeAll(fd_, buf_.data(), n); !s) {
      const std::string why = s.error().message;
      // Cut a partial write off: the file ends where the last write ended.
      if (::ftruncate(fd_, off_t(written_)) != 0) {
      }
      return fail("cannot write " + path(record::kStreamName) + ": " + why +
                  (why == std::strerror(ENOSPC) ? " (disk full)" : "") +
                  "; the recording stopped at byte " + std::to_string(written_) +
                  ", everything before it is intact");
    }
    written_ += n;
    buf_.erase(buf_.begin(), buf_.begin() + std::ptrdiff_t(n));
    fed_ -= n;
    dirty_sync_ = true;
  }
  if (!times_.empty()) {
    if (auto s = writeAll(times_fd_, times_.data(), times_.size()); !s)
      return fail("cannot write " + path(record::kHostTimesName) + ": " + s.error().message +
                  "; the recording stopped at byte " + std::to_string(written_));
    times_.clear();
    dirty_sync_ = true;
  }
  return okStatus();
}

Status Recorder::syncNow() {
  if (!opt_.sync || !dirty_sync_) return okStatus();
  if (::fdatasync(fd_) != 0)
    return fail("cannot sync " + path(record::kStreamName) + ": " + std::strerror(errno));
  if (::fdatasync(times_fd_) != 0)
    return fail("cannot sync " + path(record::kHostTimesName) + ": " + std::strerror(errno));
  dirty_sync_ = false;
  return okStatus();
}

Status Recorder::writeManifest(double now_s) {
  m_.bytes = written_;
  m_.frames = decoder_.stats().frames;
  m_.lost_packets = decoder_.stats().lost_packets;
  m_.crc_errors = decoder_.stats().crc_errors;
  m_.updated_s = now_s;
  last_manifest_s_ = now_s;
  dirty_manifest_ = false;
  if (auto s = writeFileAtomically(path(record::kManifestName), record::toJson(m_)); !s)
    return fail(s.error().message);
  return okStatus();
}

Status Recorder::poll(double now_s) {
  if (failed()) return Error{error_};
  if (now_s - last_write_s_ >= opt_.write_interval_s) {
    last_write_s_ = now_s;
    if (auto s = writeOut(false); !s) return s;
  }
  if (now_s - last_sync_s_ >= opt_.sync_interval_s) {
    last_sync_s_ = now_s;
    if (auto s = syncNow(); !s) return s;
  }
  if (dirty_manifest_ || now_s - last_manifest_s_ >= opt_.manifest_interval_s)
    return writeManifest(now_s);
  return okStatus();
}

void Recorder::linkLost(double now_s, const std::string& reason) {
  if (lost_) return;
  lost_ = true;
  lost_s_ = now_s;
  lost_reason_ = reason;
  // The unfinished packet the link was cut in can never be completed: the
  // file keeps whole packets only.
  const size_t cut = buf_.size() - fed_;
  buf_.resize(fed_);
  lost_offset_ = bytes();
  if (!failed()) (void)writeOut(true);
  addEvent(now_s, "link-lost",
           reason + (cut ? " (" + std::to_string(cut) + " bytes of an unfinished packet dropped)"
                         : std::string()));
}

void Recorder::linkBack(double now_s, const std::string& text) {
  syncing_ = true;
  skipped_ = 0;
  if (!lost_) {
    addEvent(now_s, "connected", text);
    return;
  }
  lost_ = false;
  if (m_.gaps.size() < record::Manifest::kMaxEvents)
    m_.gaps.push_back({lost_s_, now_s, lost_reason_, lost_offset_});
  addEvent(now_s, "reconnected", text);
}

void Recorder::event(double now_s, const std::string& kind, const std::string& text) {
  addEvent(now_s, kind, text);
}

std::optional<size_t> Recorder::annotate(double now_s, double device_t_s, const std::string& text) {
  const size_t before = m_.events.size();
  addEvent(now_s, record::kAnnotation, text);
  if (m_.events.size() == before) return std::nullopt;
  if (std::isfinite(device_t_s)) m_.events.back().device_t_s = device_t_s;
  return before;
}

bool Recorder::editAnnotation(double now_s, size_t event, const std::string& text) {
  if (event >= m_.events.size() || m_.events[event].kind != record::kAnnotation) return false;
  const size_t before = m_.events.size();
  addEvent(now_s, record::kAnnotationEdit, text);
  if (m_.events.size() == before) return false;
  m_.events.back().ref = event;
  return true;
}

bool Recorder::deleteAnnotation(double now_s, size_t event) {
  if (event >= m_.events.size() || m_.events[event].kind != record::kAnnotation) return false;
  const size_t before = m_.events.size();
  addEvent(now_s, record::kAnnotationDelete, {});
  if (m_.events.size() == before) return false;
  m_.events.back().ref = event;
  return true;
}

Status Recorder::close(double now_s, const std::string& reason) {
  if (lost_) {
    if (m_.gaps.size() < record::Manifest::kMaxEvents)
      m_.gaps.push_back(
          {lost_s_, now_s, lost_reason_ + " (not back when the recording ended)", lost_offset_});
    lost_ = false;
  }
  // The packet the device was sending when we stopped listening can never
  // be completed: the file keeps whole packets only (as at a link loss).
  if (const size_t cut = buf_.size() - fed_; cut > 0 && !failed()) {
    const void* z = buf_.empty() ? nullptr : ::memrchr(buf_.data(), 0, buf_.size());
    const size_t keep = z ? size_t(static_cast<const uint8_t*>(z) - buf_.data()) + 1 : 0;
    if (keep >= fed_ && keep < buf_.size()) {
      addEvent(now_s, "stop-cut",
               std::to_string(buf_.size() - keep) +
                   " bytes of an unfinished packet dropped at the end of the recording");
      buf_.resize(keep);
    }
  }
  if (!failed()) (void)writeOut(true);
  if (!failed()) (void)syncNow();
  m_.stop_s = now_s;
  m_.stop_reason = failed() ? error_ : reason;
  m_.complete = !failed();
  addEvent(now_s, "stop", m_.stop_reason);
  const std::string err = error_;
  error_.clear();  // the manifest is still worth writing after a data-file failure
  auto s = writeManifest(now_s);
  if (!err.empty()) error_ = err;
  if (fd_ >= 0) ::close(fd_);
  if (times_fd_ >= 0) ::close(times_fd_);
  fd_ = times_fd_ = -1;
  if (!err.empty()) return Error{err};
  return s;
}

size_t Recorder::memoryBytes() const {
  size_t n = sizeof(*this) + buf_.capacity() + times_.capacity();
  n += m_.events.capacity() * sizeof(record::SessionEvent) +
       m_.gaps.capacity() * sizeof(record::Gap);
  for (const auto& e : m_.events) n += e.text.capacity() + e.kind.capacity();
  return n;
}

void Recorder::onDeviceInfo(const DeviceInfo& info) {
  auto d = record::DeviceSummary::from(info);
  if (!m_.device || !(*m_.device == d)) {
    const bool first = !m_.device;
    m_.device = d;
    addEvent(now_s_, "device",
             std::string(first ? "DEVICE_INFO: " : "DEVICE_INFO changed: ") + "firmware " +
                 d.firmware + ", " + std::to_string(d.boards.size()) + " boards, " +
                 std::to_string(d.rate_hz) + " Hz, serial " + d.serial);
  }
  if (onInfo_) onInfo_(info);
  if (tee_) tee_->onDeviceInfo(info);
}
void Recorder::onSensorFrame(const SensorFrame& f) {
  if (tee_) tee_->onSensorFrame(f);
}
void Recorder::onStimSample(const StimSample& s) {
  if (tee_) tee_->onStimSample(s);
}
void Recorder::onAhrsSample(const AhrsSample& a) {
  if (tee_) tee_->onAhrsSample(a);
}
void Recorder::onAck(const Ack& a) {
  if (onAck_) onAck_(a);
  if (tee_) tee_->onAck(a);
}
void Recorder::onEvent(const DeviceEvent& e) {
  addEvent(now_s_, "device-event", e.text);
  if (tee_) tee_->onEvent(e);
}

}  // namespace rimu::record
