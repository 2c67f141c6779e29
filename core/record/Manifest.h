// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// manifest.json of a session directory (docs/recording.md): what was
// recorded, from where, when, with which device, and every loss of the link
// as a gap {start_s, end_s, reason} in host time (Unix seconds). The recorder
// rewrites it atomically (common/Files.h); parseManifest() reads it back
// and refuses anything malformed with one line naming the field.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/Result.h"
#include "protocol/Frames.h"

namespace rimu::record {

inline constexpr const char* kManifestName = "manifest.json";
inline constexpr const char* kStreamName = "stream.rimu";
inline constexpr const char* kHostTimesName = "host-times.bin";
inline constexpr int kManifestVersion = 1;

struct Gap {
  double start_s = 0;  // host time the link was lost (Unix s)
  double end_s = 0;    // host time it was back (Unix s); the stop time if it never came back
  std::string reason;
  uint64_t stream_offset = 0;  // bytes of stream.rimu before the gap
};

struct SessionEvent {
  double t_s = 0;    // host time, Unix s
  std::string kind;  // connected, link-lost, reconnected, device, command, error, stop, resumed,
                     // annotation (a flight tester's note from rimu-station)
  std::string text;
  // Device time of the event (annotations: the newest frame when it was
  // typed); absent in older manifests and for host-side events.
  std::optional<double> device_t_s = std::nullopt;
  // Corrections of a note, appended and never rewriting it: kinds
  // kAnnotationEdit (text: the new text) and kAnnotationDelete carry the
  // index in events[] of the "annotation" they correct (an earlier event).
  std::optional<uint64_t> ref = std::nullopt;
};

inline constexpr const char* kAnnotation = "annotation";
inline constexpr const char* kAnnotationEdit = "annotation-edit";
inline constexpr const char* kAnnotationDelete = "annotation-delete";

struct DeviceSummary {
  std::string firmware, build, serial;
  double rate_hz = 0;
  uint32_t flags = 0;
  struct Board {
    std::string serial;
    int face = 0;
    double acc_fs_g = 0, gyr_fs_dps = 0;
    bool operator==(const Board&) const = default;
  };
  std::vector<Board> boards;
  static DeviceSummary from(const DeviceInfo& info);
  bool operator==(const DeviceSummary&) const = default;
};

struct Manifest {
  int version = kManifestVersion;
  std::string stream = kStreamName;
  std::string host_times = kHostTimesName;
  nlohmann::json source = nlohmann::json::object();         // {"kind":"serial","path":..,"baud":..}
  nlohmann::json configuration = nlohmann::json::object();  // free-form: what the user asked for
  double start_s = 0;                                       // host time, Unix s
  std::optional<double> stop_s;                             // set when the recorder ended cleanly
  std::string stop_reason;  // "duration reached", "SIGINT", "disk full: ..."
  double updated_s = 0;     // host time of this version of the manifest
  bool complete = false;    // true only after a clean stop
  uint64_t bytes = 0;       // stream.rimu size when written
  uint64_t frames = 0;      // sensor frames decoded by the recorder
  uint64_t lost_packets = 0, crc_errors = 0;
  std::optional<DeviceSummary> device;
  std::vector<SessionEvent> events;
  uint64_t events_dropped = 0;  // beyond kMaxEvents (memory stays bounded)
  std::vector<Gap> gaps;

  static constexpr size_t kMaxEvents = 10000;
};

// The flight notes as they stand: every "annotation" event in order, with the
// text of its latest "annotation-edit" and without those an
// "annotation-delete" removed. The manifest itself keeps every version.
struct NoteView {
  size_t event = 0;   // index of the annotation in events[]
  SessionEvent note;  // t_s and device_t_s of the original, text as it stands
  bool edited = false;
};
std::vector<NoteView> currentNotes(const Manifest& m);

std::string toJson(const Manifest& m);
// `where` prefixes messages: "DIR/manifest.json".
Result<Manifest> parseManifest(const std::string& text, const std::string& where = kManifestName);

}  // namespace rimu::record
