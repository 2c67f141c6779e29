// SPDX-License-Identifier: GPL-3.0-or-later
#include "record/Manifest.h"

#include "common/JsonDescribe.h"
#include "common/Time.h"

#include <cmath>


namespace rimu::record {

using nlohmann::json;

DeviceSummary DeviceSummary::from(const DeviceInfo& info) {
  DeviceSummary d;
  d.firmware = std::to_string(info.fw_major) + "." + std::to_string(info.fw_minor) + "." +
               std::to_string(info.fw_patch);
  d.build = info.fw_build;
  d.serial = info.device_serial;
  d.rate_hz = info.rate_hz;
  d.flags = info.flags;
  for (const BoardInfo& b : info.boards)
    d.boards.push_back({b.serial, b.face, b.acc_fs_g, b.gyr_fs_dps});
  return d;
}

namespace {

json orNull(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

// The strict reader: every access checks the type and names the field.
class Reader {
 public:
  explicit Reader(std::string where) : where_(std::move(where)) {}
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }

  const json* field(const json& obj, const char* key, const std::string& path, bool required) {
    if (failed()) return nullptr;
    auto it = obj.find(key);
    if (it == obj.end() || (!required && it->is_null())) {
      if (required) fail(path + key, "is missing");
      return nullptr;
    }
    return &*it;
  }
  double number(const json& obj, const char* key, const std::string& path, double fallback,
                bool required = true) {
    const json* v = field(obj, key, path, required);
    if (!v) return fallback;
    if (!v->is_number() || !std::isfinite(v->get<double>())) {
      fail(path + key, "expected a finite number, got " + describe(*v));
      return fallback;
    }
    return v->get<double>();
  }
  uint64_t count(const json& obj, const char* key, const std::string& path, bool required = true) {
    const json* v = field(obj, key, path, required);
    if (!v) return 0;
    if (!v->is_number_unsigned()) {
      fail(path + key, "expected a non-negative integer, got " + describe(*v));
      return 0;
    }
    return v->get<uint64_t>();
  }
  std::string string(const json& obj, const char* key, const std::string& path,
                     bool required = true) {
    const json* v = field(obj, key, path, required);
    if (!v) return {};
    if (!v->is_string()) {
      fail(path + key, "expected a string, got " + describe(*v));
      return {};
    }
    return v->get<std::string>();
  }
  bool boolean(const json& obj, const char* key, const std::string& path) {
    const json* v = field(obj, key, path, true);
    if (!v) return false;
    if (!v->is_boolean()) {
      fail(path + key, "expected true or false, got " + describe(*v));
      return false;
    }
    return v->get<bool>();
  }
  const json* array(const json& obj, const char* key, const std::string& path) {
    const json* v = field(obj, key, path, true);
    if (v && !v->is_array()) {
      fail(path + key, "expected an array, got " + describe(*v));
      return nullptr;
    }
    return v;
  }
  const json* object(const json& obj, const char* key, const std::string& path, bool required) {
    const json* v = field(obj, key, path, required);
    if (v && !v->is_object()) {
      fail(path + key, "expected an object, got " + describe(*v));
      return nullptr;
    }
    return v;
  }
  void fail(const std::string& field, const std::string& what) {
    if (error_.empty()) error_ = oneLine(where_ + ": '" + field + "' " + what);
  }

 private:
  static std::string describe(const json& v) {
    switch (v.type()) {
      case json::value_t::null:
        return "null";
      case json::value_t::boolean:
        return "a boolean";
      case json::value_t::string:
        return "a string";
      case json::value_t::array:
        return "an array";
      case json::value_t::object:
        return "an object";
      default:
        return "a number out of range";
    }
  }
  std::string where_;
  std::string error_;
};

}  // namespace

std::vector<NoteView> currentNotes(const Manifest& m) {
  std::vector<NoteView> notes;
  std::vector<int64_t> at(m.events.size(), -1);  // event index -> position in notes
  std::vector<bool> gone;
  for (size_t i = 0; i < m.events.size(); ++i) {
    const SessionEvent& e = m.events[i];
    if (e.kind == kAnnotation) {
      at[i] = int64_t(notes.size());
      notes.push_back({i, e, false});
      gone.push_back(false);
    } else if ((e.kind == kAnnotationEdit || e.kind == kAnnotationDelete) && e.ref && *e.ref < i &&
               at[size_t(*e.ref)] >= 0) {
      const size_t k = size_t(at[size_t(*e.ref)]);
      if (e.kind == kAnnotationDelete) {
        gone[k] = true;
      } else {
        notes[k].note.text = e.text;
        notes[k].edited = true;
      }
    }
  }
  std::vector<NoteView> out;
  for (size_t k = 0; k < notes.size(); ++k)
    if (!gone[k]) out.push_back(std::move(notes[k]));
  return out;
}

std::string toJson(const Manifest& m) {
  json device = nullptr;
  if (m.device) {
    json boards = json::array();
    for (const auto& b : m.device->boards)
      boards.push_back({{"serial", b.serial},
                        {"face", b.face},
                        {"acc_fs_g", b.acc_fs_g},
                        {"gyr_fs_dps", b.gyr_fs_dps}});
    device = {{"firmware", m.device->firmware}, {"build", m.device->build},
              {"serial", m.device->serial},     {"rate_hz", m.device->rate_hz},
              {"flags", m.device->flags},       {"boards", boards}};
  }
  json events = json::array();
  for (const auto& e : m.events) {
    json je = {{"t_s", e.t_s}, {"kind", e.kind}, {"text", e.text}};
    if (e.device_t_s) je["device_t_s"] = *e.device_t_s;
    if (e.ref) je["ref"] = *e.ref;
    events.push_back(std::move(je));
  }
  json gaps = json::array();
  for (const auto& g : m.gaps)
    gaps.push_back({{"start_s", g.start_s},
                    {"end_s", g.end_s},
                    {"reason", g.reason},
                    {"stream_offset", g.stream_offset}});
  const json doc = {{"format", "rimu-session"},
                    {"version", m.version},
                    {"stream", m.stream},
                    {"host_times", m.host_times},
                    {"source", m.source},
                    {"configuration", m.configuration},
                    {"start_s", m.start_s},
                    {"start_utc", isoTime(m.start_s)},
                    {"stop_s", orNull(m.stop_s)},
                    {"stop_reason", m.stop_reason},
                    {"updated_s", m.updated_s},
                    {"complete", m.complete},
                    {"bytes", m.bytes},
                    {"frames", m.frames},
                    {"lost_packets", m.lost_packets},
                    {"crc_errors", m.crc_errors},
                    {"device", device},
                    {"events", events},
                    {"events_dropped", m.events_dropped},
                    {"gaps", gaps}};
  return doc.dump(1) + "\n";
}

Result<Manifest> parseManifest(const std::string& text, const std::string& where) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    return Error{where + ": not valid JSON (byte " + std::to_string(e.byte) +
                 "): is the file truncated or corrupted?"};
  } catch (const json::exception& e) {  // out_of_range 406: a number beyond double (fuzzer)
    return Error{where + ": not valid JSON (" + e.what() + "): is the file corrupted?"};
  }
  if (!doc.is_object()) return Error{where + ": expected a JSON object"};
  Reader r(where);
  Manifest m;
  if (r.string(doc, "format", "") != "rimu-session" && !r.failed())
    r.fail("format", "must be \"rimu-session\"");
  const uint64_t version = r.count(doc, "version", "");
  if (!r.failed() && version != uint64_t(kManifestVersion))
    r.fail("version", "is " + std::to_string(version) + "; this RIMU reads version " +
                          std::to_string(kManifestVersion));
  m.stream = r.string(doc, "stream", "");
  if (!r.failed() && (m.stream.empty() || m.stream.find('/') != std::string::npos))
    r.fail("stream", "must be a file name inside the session directory");
  m.host_times = r.string(doc, "host_times", "", false);
  if (const json* s = r.object(doc, "source", "", false)) m.source = *s;
  if (const json* c = r.object(doc, "configuration", "", false)) m.configuration = *c;
  m.start_s = r.number(doc, "start_s", "", 0);
  if (r.field(doc, "stop_s", "", false)) m.stop_s = r.number(doc, "stop_s", "", 0);
  m.stop_reason = r.string(doc, "stop_reason", "", false);
  m.updated_s = r.number(doc, "updated_s", "", m.start_s, false);
  m.complete = r.boolean(doc, "complete", "");
  m.bytes = r.count(doc, "bytes", "");
  m.frames = r.count(doc, "frames", "", false);
  m.lost_packets = r.count(doc, "lost_packets", "", false);
  m.crc_errors = r.count(doc, "crc_errors", "", false);
  if (const json* d = r.object(doc, "device", "", false)) {
    DeviceSummary s;
    s.firmware = r.string(*d, "firmware", "device.");
    s.build = r.string(*d, "build", "device.", false);
    s.serial = r.string(*d, "serial", "device.", false);
    s.rate_hz = r.number(*d, "rate_hz", "device.", 0);
    const uint64_t flags = r.count(*d, "flags", "device.", false);
    if (flags > 0xFFFFFFFFu && !r.failed()) r.fail("device.flags", "must be a 32-bit value");
    s.flags = uint32_t(flags);
    if (const json* bs = r.array(*d, "boards", "device.")) {
      for (size_t i = 0; i < bs->size() && !r.failed(); ++i) {
        const std::string p = "device.boards[" + std::to_string(i) + "].";
        const json& b = (*bs)[i];
        if (!b.is_object()) {
          r.fail(p.substr(0, p.size() - 1), "expected an object");
          break;
        }
        DeviceSummary::Board x;
        x.serial = r.string(b, "serial", p);
        const uint64_t face = r.count(b, "face", p, false);
        if (face > 6 && !r.failed()) r.fail(p + "face", "must be 0 .. 6 (docs/protocol.md 2)");
        x.face = int(face);
        x.acc_fs_g = r.number(b, "acc_fs_g", p, 0, false);
        x.gyr_fs_dps = r.number(b, "gyr_fs_dps", p, 0, false);
        s.boards.push_back(x);
      }
    }
    m.device = s;
  }
  if (const json* es = r.array(doc, "events", "")) {
    for (size_t i = 0; i < es->size() && !r.failed(); ++i) {
      const std::string p = "events[" + std::to_string(i) + "].";
      const json& e = (*es)[i];
      if (!e.is_object()) {
        r.fail(p.substr(0, p.size() - 1), "expected an object");
        break;
      }
      SessionEvent x;
      x.t_s = r.number(e, "t_s", p, 0);
      x.kind = r.string(e, "kind", p);
      x.text = r.string(e, "text", p, false);
      if (r.field(e, "device_t_s", p, false)) x.device_t_s = r.number(e, "device_t_s", p, 0);
      if (x.kind == kAnnotationEdit || x.kind == kAnnotationDelete) {
        // A correction names an earlier note of this manifest.
        const uint64_t ref = r.count(e, "ref", p);
        if (!r.failed() && (ref >= m.events.size() || m.events[size_t(ref)].kind != kAnnotation))
          r.fail(p + "ref", "expected the index of an earlier \"annotation\" event, got " +
                                std::to_string(ref));
        x.ref = ref;
      }
      if (m.events.size() < Manifest::kMaxEvents) m.events.push_back(x);
    }
  }
  m.events_dropped = r.count(doc, "events_dropped", "", false);
  if (const json* gs = r.array(doc, "gaps", "")) {
    for (size_t i = 0; i < gs->size() && !r.failed(); ++i) {
      const std::string p = "gaps[" + std::to_string(i) + "].";
      const json& g = (*gs)[i];
      if (!g.is_object()) {
        r.fail(p.substr(0, p.size() - 1), "expected an object {start_s, end_s, reason}");
        break;
      }
      Gap x;
      x.start_s = r.number(g, "start_s", p, 0);
      x.end_s = r.number(g, "end_s", p, 0);
      x.reason = r.string(g, "reason", p);
      x.stream_offset = r.count(g, "stream_offset", p, false);
      if (!r.failed() && x.end_s < x.start_s) r.fail(p + "end_s", "is before start_s");
      m.gaps.push_back(x);
    }
  }
  if (r.failed()) return Error{r.error()};
  return m;
}

}  // namespace rimu::record
