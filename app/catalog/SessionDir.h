// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What a session directory (or a single Allan JSON) holds, read once for
// `rimu catalog import` and `rimu report`: the recorder's manifest.json
// (start, kind, duration), stream.rimu (scanned: DEVICE_INFO serials and
// faces, temperatures), every Allan JSON (*.json with "channels", merged) and
// every weight table (*.json with "format": "rimu-weights"). For a single
// Allan JSON the recording its "input" names (as given, else beside the JSON)
// is scanned the same way, with its session's manifest when it is one: so a
// plain `rimu allan --json` import gets DEVICE_INFO's serials and faces and
// the recorder's start time too; so does a session directory without a
// stream (`rimu characterize --input`'s results). The start is the manifest's start_s (host
// clock, Unix s) as UTC.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "record/AllanJsonReader.h"
#include "record/RecordingScan.h"
#include "common/Result.h"
#include "catalog/Catalog.h"
#include "fusion/WeightTable.h"

namespace rimu::catalog {

struct SessionFiles {
  std::string path;
  bool is_dir = false;
  std::string start_utc, kind;  // from the manifest (may be empty)
  double duration_s = 0;        // manifest, else the recording's span
  std::optional<record::RecordingScan> scan;
  record::AllanResult allan;
  std::vector<std::pair<std::string, fusion::WeightTable>> weights;  // file, table
  // SHA-256 (hex) of the recording the session was measured on (the scanned
  // stream), else of its Allan JSON files' bytes: what makes importing the
  // same session twice a no-op (Catalog ImportOptions::source_sha256).
  std::string source_sha256;
  // Why serials, faces or start are missing (an Allan JSON whose recording is
  // not found), for the user; empty when all is known.
  std::string note;
};

// A directory or an Allan JSON file. Errors: unreadable files, a manifest or
// JSON that does not parse, no Allan result at all.
Result<SessionFiles> loadSession(const std::string& path);

// A loaded session into the catalog, as `rimu catalog import`, `rimu
// characterize --catalog` and the station's import do it: kind, start and
// duration from the files unless `opt` names them, the scan's temperatures
// and DEVICE_INFO, the source's checksum (a second import of the same source
// into the batch writes nothing: `already`), then every weight table of the
// session with it. One transaction per table: an error leaves the session
// (and any table before) in place and names the table.
struct SessionImport {
  ImportSummary session;
  std::vector<std::pair<std::string, int>> weights;  // file, version
};
Result<SessionImport> importSession(Catalog& cat, const SessionFiles& s, ImportOptions opt);

}  // namespace rimu::catalog
