// SPDX-License-Identifier: GPL-3.0-or-later
// rimu decode: any recording to CSV in SI units, with the decoder's counters.
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "Args.h"
#include "Commands.h"
#include "InputFile.h"
#include "formats/FormatDetect.h"
#include "formats/FrameTable.h"

namespace rimu::cli {
namespace {

const std::vector<OptionSpec> kSpecs = withInputOptions({
    {"--csv", "OUT", "write the frames as CSV (SI units) to OUT ('-' = stdout)"},
    {"--stats", "",
     "print the decoder's counters (and a session directory's flight annotations, "
     "one line each, as corrected in the station: edits applied, deleted notes "
     "left out); the last line is frames=N crc_errors=N ..."},
});

}  // namespace

namespace {

int runDecode(const Args& args) {
  if (args.positional().size() != 1)
    return fail("rimu decode: expected exactly one FILE (see 'rimu decode --help')", 2);
  auto inOpt = inputOptions("decode", args);
  if (!inOpt) return fail(inOpt.error().message, 2);
  auto input = InputFile::open("decode", args.positional()[0], *inOpt);
  if (!input) return fail(input.error().message);
  const std::string name = input->path();
  const formats::Format fmt = input->format();

  const auto csvPath = args.get("--csv");
  auto csvOut = OutputFile::open("decode", csvPath);
  if (!csvOut) return fail(csvOut.error().message);
  std::FILE* out = csvOut->get();
  formats::CsvFrameWriter writer(out);
  // Counters only (--stats without --csv): frames go nowhere, nothing is formatted.
  FrameSink counterOnly;
  FrameSink& sink = out ? static_cast<FrameSink&>(writer) : counterOnly;
  if (auto st = input->decodeInto(sink); !st) return fail(st.error().message);
  if (auto st = writer.flush(csvPath ? *csvPath : "output"); !st)
    return fail("rimu decode: " + st.error().message);

  const DecodeStats& s = input->decoder().stats();
  if (!s.first_problem.empty())
    std::fprintf(stderr, "rimu decode: warning: %s: %s\n", name.c_str(), s.first_problem.c_str());
  if (auto* csv = dynamic_cast<CsvDecoder*>(&input->decoder());
      csv && !csv->ignoredColumns().empty()) {
    std::string cols;
    for (const auto& c : csv->ignoredColumns()) cols += (cols.empty() ? "" : ", ") + c;
    std::fprintf(stderr, "rimu decode: warning: %s: columns not used: %s\n", name.c_str(),
                 cols.c_str());
  }
  if (args.has("--stats") || !csvPath) {
    std::FILE* so = out == stdout ? stderr : stdout;
    // A session directory's flight notes (rimu-station), text JSON-quoted.
    for (const auto& a : input->annotations())
      std::fprintf(so, "annotation device_t_s=%s host_t_s=%.3f text=%s\n",
                   a.device_t_s ? std::to_string(*a.device_t_s).c_str() : "-", a.t_s,
                   nlohmann::json(a.text).dump().c_str());
    std::fprintf(so, "format=%s\n", formats::formatName(fmt).c_str());
    std::fprintf(so,
                 "details: lost_packets=%llu malformed=%llu held_dropped=%llu "
                 "invalid_samples=%llu\n",
                 (unsigned long long)s.lost_packets, (unsigned long long)s.malformed,
                 (unsigned long long)s.held_dropped, (unsigned long long)s.invalid_samples);
    std::fprintf(so,
                 "frames=%llu crc_errors=%llu gaps=%llu skipped_bytes=%llu unknown_packets=%llu "
                 "truncated=%llu\n",
                 (unsigned long long)s.frames, (unsigned long long)s.crc_errors,
                 (unsigned long long)s.gaps, (unsigned long long)s.skipped_bytes,
                 (unsigned long long)s.unknown_packets, (unsigned long long)s.truncated);
  }
  if (s.frames == 0)
    return fail("rimu decode: " + name + ": no frames decoded (is it really " +
                formats::formatName(fmt) + "? see the counters above)");
  return 0;
}

}  // namespace

const CommandSpec kDecodeCommand{"decode",
                                 "decode a recording (RIMU, STIM300, ST DataLog, CSV) to CSV",
                                 "rimu decode FILE|SESSION_DIR [OPTIONS]",
                                 "Decodes a RIMU recording, a raw STIM300 stream, an ST SensorTile "
                                 "DataLog CSV or a generic IMU CSV into time-stamped frames in SI "
                                 "units (rad/s, m/s^2, uT, degC; AHRS angles in deg).",
                                 kSpecs,
                                 "rimu decode run.rimu --csv run.csv --stats",
                                 runDecode};

}  // namespace rimu::cli
