// SPDX-License-Identifier: GPL-3.0-or-later
#include "catalog/SessionDir.h"

#include <QCryptographicHash>
#include <QFile>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/Files.h"
#include "common/Time.h"
#include "fusion/WeightFiles.h"
#include "record/Manifest.h"

namespace rimu::catalog {

namespace {

// The recorder's manifest of a session directory (docs/recording.md): the
// start time (host clock) as UTC, the kind from the command that recorded it.
Status readManifest(SessionFiles& s, const std::filesystem::path& dir) {
  std::error_code ec;
  const std::filesystem::path mpath = dir / record::kManifestName;
  if (!std::filesystem::exists(mpath, ec)) return okStatus();
  auto m = readWholeFile(mpath.string());
  if (!m) return m.error();
  nlohmann::json j = nlohmann::json::parse(*m, nullptr, false);
  if (!j.is_object())
    return Error{mpath.string() + ": not valid JSON (expected the recorder's manifest object)"};
  for (const char* k : {"start_utc", "start"})
    if (j.contains(k) && j[k].is_string() && s.start_utc.empty())
      s.start_utc = j[k].get<std::string>();
  if (j.contains("kind") && j["kind"].is_string()) s.kind = j["kind"].get<std::string>();
  if (j.contains("duration_s") && j["duration_s"].is_number())
    s.duration_s = j["duration_s"].get<double>();
  // The recorder's own manifest: start_s (Unix s), configuration.command.
  if (auto rec = record::parseManifest(*m, mpath.string())) {
    if (s.start_utc.empty() && rec->start_s > 0)
      s.start_utc = isoTime(rec->start_s, false);
    if (s.kind.empty() && rec->configuration.is_object() &&
        rec->configuration.contains("command") && rec->configuration["command"] == "characterize")
      s.kind = "characterization";
    if (s.duration_s <= 0 && rec->stop_s && *rec->stop_s > rec->start_s)
      s.duration_s = *rec->stop_s - rec->start_s;
  }
  return okStatus();
}

// The recording (and its session's manifest) an Allan JSON names in "input",
// for the serials, faces and temperatures of DEVICE_INFO and the start time.
// Looked up as given and beside the JSON; not finding it is no error (a note).
Status findInput(SessionFiles& s, const std::string& json_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (s.allan.input.empty()) return okStatus();
  std::vector<fs::path> tries{fs::path(s.allan.input),
                              fs::path(json_path).parent_path() / s.allan.input,
                              fs::path(json_path).parent_path() /
                                  fs::path(s.allan.input).filename()};
  fs::path found;
  for (const auto& p : tries)
    if (!p.empty() && fs::exists(p, ec)) {
      found = p;
      break;
    }
  if (found.empty()) {
    s.note = "the recording \"" + s.allan.input + "\" that " + json_path +
             " names is not found: serials, faces and start time come from the options only";
    return okStatus();
  }
  fs::path stream = found, dir = found.parent_path();
  if (fs::is_directory(found, ec)) {
    dir = found;
    stream = found / record::kStreamName;
  }
  if (fs::exists(stream, ec) && !fs::is_directory(stream, ec)) {
    auto scan = record::scanRecording(stream.string());
    if (!scan) {
      s.note = "the recording " + stream.string() + " cannot be read (" + scan.error().message +
               "): serials, faces and start time come from the options only";
      return okStatus();
    }
    s.scan = std::move(*scan);
    if (s.duration_s <= 0) s.duration_s = s.scan->duration_s();
  }
  // Its manifest, when the recording is a session's stream.
  if (fs::exists(dir / record::kManifestName, ec) &&
      fs::equivalent(dir / record::kStreamName, stream, ec))
    return readManifest(s, dir);
  return okStatus();
}

enum class JsonKind { Allan, Weights, Other };
JsonKind kindOf(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object()) return JsonKind::Other;
  if (j.contains("channels")) return JsonKind::Allan;
  // docs/fusion.md: "format": "rimu-weights".
  if (j.contains("format") && j["format"] == "rimu-weights") return JsonKind::Weights;
  return JsonKind::Other;
}

Status addAllan(SessionFiles& s, const std::string& file, const std::string& text) {
  auto r = record::parseAllanResult(text, file);
  if (!r) return r.error();
  for (auto& c : r->channels) {
    const bool dup = std::any_of(s.allan.channels.begin(), s.allan.channels.end(),
                                 [&](const record::ChannelResult& m) { return m.name == c.name; });
    if (!dup) s.allan.channels.push_back(std::move(c));
  }
  if (s.allan.input.empty()) {
    s.allan.input = r->input;
    s.allan.dev = r->dev;
    s.allan.confidence = r->confidence;
    s.allan.skip_s = r->skip_s;
  }
  return okStatus();
}
}  // namespace

namespace {
// The source's checksum (SessionFiles::source_sha256).
Status hashSource(SessionFiles& s, const std::vector<std::string>& allan_texts) {
  QCryptographicHash h(QCryptographicHash::Sha256);
  if (s.scan) {
    QFile f(QString::fromStdString(s.scan->path));
    if (!f.open(QIODevice::ReadOnly) || !h.addData(&f))
      return Error{s.scan->path + ": cannot read: " + f.errorString().toStdString()};
  } else {
    for (const std::string& t : allan_texts) h.addData(QByteArrayView(t.data(), qsizetype(t.size())));
  }
  s.source_sha256 = h.result().toHex().toStdString();
  return okStatus();
}
}  // namespace

Result<SessionFiles> loadSession(const std::string& path) {
  SessionFiles s;
  s.path = path;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Error{path + ": no such file or directory"};
  if (!std::filesystem::is_directory(path, ec)) {
    auto text = readWholeFile(path);
    if (!text) return text.error();
    if (kindOf(*text) != JsonKind::Allan) {
      if (auto st = addAllan(s, path, *text); !st) return st.error();  // the parser's message
      return Error{path + ": not an Allan JSON"};
    }
    if (auto st = addAllan(s, path, *text); !st) return st.error();
    if (auto st = findInput(s, path); !st) return st.error();
    if (auto st = hashSource(s, {*text}); !st) return st.error();
    return s;
  }
  s.is_dir = true;
  const std::filesystem::path dir(path);
  if (std::filesystem::exists(dir / "stream.rimu", ec)) {
    auto scan = record::scanRecording((dir / "stream.rimu").string());
    if (!scan) return scan.error();
    s.scan = std::move(*scan);
    s.duration_s = s.scan->duration_s();
  }
  if (auto st = readManifest(s, dir); !st) return st.error();
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".json" && e.path().filename() != "manifest.json")
      files.push_back(e.path().string());
  if (ec) return Error{path + ": cannot list the directory: " + ec.message()};
  std::sort(files.begin(), files.end());
  std::vector<std::string> allanTexts;
  std::string firstAllan;
  for (const std::string& f : files) {
    auto text = readWholeFile(f);
    if (!text) return text.error();
    switch (kindOf(*text)) {
      case JsonKind::Allan:
        if (auto st = addAllan(s, f, *text); !st) return st.error();
        if (firstAllan.empty()) firstAllan = f;
        allanTexts.push_back(*text);
        break;
      case JsonKind::Weights: {
        auto t = fusion::parseWeightsJson(*text);
        if (!t) return Error{f + ": " + t.error().message};
        s.weights.emplace_back(f, std::move(*t));
        break;
      }
      case JsonKind::Other:
        break;
    }
  }
  if (s.allan.channels.empty())
    return Error{path + ": no Allan result (*.json with \"channels\") in the session directory"};
  // Results without their stream (`rimu characterize --input`): the
  // recording the Allan JSON names, as for a single file.
  if (!s.scan && !s.allan.input.empty())
    if (auto st = findInput(s, firstAllan); !st) return st.error();
  if (auto st = hashSource(s, allanTexts); !st) return st.error();
  return s;
}

Result<SessionImport> importSession(Catalog& cat, const SessionFiles& s, ImportOptions opt) {
  if (opt.kind.empty()) opt.kind = !s.kind.empty() ? s.kind : (s.is_dir ? "characterization" : "allan");
  if (opt.start_utc.empty()) opt.start_utc = s.start_utc;
  if (opt.file.empty()) opt.file = s.path;
  opt.duration_s = s.duration_s;
  opt.scan = s.scan ? &*s.scan : nullptr;
  opt.source_sha256 = s.source_sha256;
  SessionImport r;
  auto sum = cat.importAllan(s.allan, opt);
  if (!sum) return sum.error();
  r.session = *sum;
  if (sum->already) return r;  // its weight tables came with it the first time
  for (const auto& [f, t] : s.weights) {
    auto v = cat.importWeights(t, opt.batch, sum->session_id, f);
    if (!v) return Error{"session " + std::to_string(sum->session_id) + " imported, but its weight table " + f + ": " + v.error().message};
    r.weights.emplace_back(f, *v);
  }
  return r;
}

}  // namespace rimu::catalog
