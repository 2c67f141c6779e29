// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The recorder: one session directory (docs/recording.md) per recording.
//
//   stream.rimu     the bytes exactly as received, reconnections appended (the
//                   format of the cube's microSD log: one decoder reads both),
//                   whole packets only: each connection is recorded from its
//                   first packet delimiter (0x00) on, and the unfinished packet
//                   a link loss cuts is dropped (both counted in the events),
//                   so a join never produces a CRC error
//   host-times.bin  when the bytes arrived: 8-byte magic "RIMUHT1\n", then
//                   16-byte records {u64 stream offset, i64 host Unix time in
//                   microseconds}, little-endian, at most one per 20 ms
//   manifest.json   record/Manifest.h, replaced atomically (write, fsync, rename)
//
// Crash safety: bytes are buffered at most write_interval_s (0.25 s) and are
// written only up to the last packet delimiter, so after a SIGKILL the file
// ends at a packet boundary and at most that buffer is lost; both data files
// are fdatasync'ed every sync_interval_s (0.5 s) against power loss; the
// manifest is rewritten on every event and every manifest_interval_s (5 s).
// A failing write (disk full) truncates the file back to the last complete
// write, stops the recording and says so; what was written stays decodable.
// Memory: the buffers, one RimuDecoder and at most Manifest::kMaxEvents events.
//
// Not thread-safe; no Qt. The caller passes host times (Unix s), so tests and
// the benchmark can run 48 simulated hours in minutes.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/Result.h"
#include "protocol/RimuDecoder.h"
#include "record/Manifest.h"

namespace rimu::record {

struct RecorderOptions {
  std::string dir;
  bool resume = false;  // append to an existing session (after a crash); else the dir must be new
  nlohmann::json source = nlohmann::json::object();
  nlohmann::json configuration = nlohmann::json::object();
  double write_interval_s = 0.25;
  double sync_interval_s = 0.5;
  double manifest_interval_s = 5.0;
  double host_time_interval_s = 0.02;
  size_t buffer_bytes = 256 * 1024;  // written at once when this full
  bool sync = true;                  // fdatasync (off only for benchmarks of the logic)
  FrameSink* frames = nullptr;       // also gets every frame, the resumed ones first
};

class Recorder final : private FrameSink {
 public:
  static Result<std::unique_ptr<Recorder>> create(const RecorderOptions& opt, double now_s);
  ~Recorder() override;

  // Bytes as received at host time now_s. A failure is sticky (error()).
  Status append(const uint8_t* p, size_t n, double now_s);
  // The link went away / is back; a gap {start_s, end_s, reason} per loss.
  void linkLost(double now_s, const std::string& reason);
  void linkBack(double now_s, const std::string& text = "link back");
  void event(double now_s, const std::string& kind, const std::string& text);
  // A flight annotation: event kind "annotation" with its device time
  // (manifest events[].device_t_s; NaN: none yet, left out).
  // Returns its index in the manifest's events[] (nullopt: events full).
  std::optional<size_t> annotate(double now_s, double device_t_s, const std::string& text);
  // Corrections of note `event` (what annotate() returned), appended as
  // events "annotation-edit" (the new text) / "annotation-delete" with `ref`;
  // the note itself stays as typed (docs/recording.md). False: `event` is not
  // a note of this recording, or the events are full.
  bool editAnnotation(double now_s, size_t event, const std::string& text);
  bool deleteAnnotation(double now_s, size_t event);
  // Writes, syncs and rewrites the manifest when due; call every ~100 ms.
  Status poll(double now_s);
  // The clean end: everything written and synced, manifest complete.
  Status close(double now_s, const std::string& reason);

  // Every decoded ACK (commands sent on the link are answered through here).
  void setAckHandler(std::function<void(const Ack&)> h) { onAck_ = std::move(h); }
  void setDeviceInfoHandler(std::function<void(const DeviceInfo&)> h) { onInfo_ = std::move(h); }
  // Frames also go to this sink (a characterization engine, live views).
  void setFrameSink(FrameSink* s) { tee_ = s; }

  const record::Manifest& manifest() const { return m_; }
  const DecodeStats& stats() const { return decoder_.stats(); }
  const DeviceInfo* deviceInfo() const { return decoder_.deviceInfo(); }
  uint64_t bytes() const { return written_ + buf_.size(); }
  bool linkUp() const { return !lost_; }
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  std::string path(const std::string& name) const;
  size_t memoryBytes() const;

 private:
  explicit Recorder(const RecorderOptions& opt) : opt_(opt) {}
  Status open(double now_s);
  Status writeOut(bool all);
  Status syncNow();
  Status writeManifest(double now_s);
  Status fail(const std::string& what);
  void addEvent(double t, const std::string& kind, const std::string& text);

  void onDeviceInfo(const DeviceInfo& info) override;
  void onSensorFrame(const SensorFrame& f) override;
  void onStimSample(const StimSample& s) override;
  void onAhrsSample(const AhrsSample& a) override;
  void onAck(const Ack& a) override;
  void onEvent(const DeviceEvent& e) override;

  RecorderOptions opt_;
  record::Manifest m_;
  int fd_ = -1, times_fd_ = -1;
  std::vector<uint8_t> buf_;    // bytes not yet written
  std::vector<uint8_t> times_;  // host-time records not yet written
  uint64_t written_ = 0;        // bytes in stream.rimu
  double last_write_s_ = 0, last_sync_s_ = 0, last_manifest_s_ = 0, last_time_rec_s_ = -1e300;
  bool dirty_sync_ = false, dirty_manifest_ = false;
  bool lost_ = false;
  bool syncing_ = true;  // waiting for the first delimiter of a connection
  uint64_t skipped_ = 0;
  size_t fed_ = 0;  // bytes of buf_ given to the decoder (whole packets)
  double lost_s_ = 0, now_s_ = 0;
  std::string lost_reason_;
  uint64_t lost_offset_ = 0;
  std::string error_;
  RimuDecoder decoder_;
  std::function<void(const Ack&)> onAck_;
  std::function<void(const DeviceInfo&)> onInfo_;
  FrameSink* tee_ = nullptr;
};

}  // namespace rimu::record
