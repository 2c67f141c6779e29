// SPDX-License-Identifier: GPL-3.0-or-later
// rimu record: the headless recorder — a serial port or pseudo-terminal into
// a crash-safe session directory (docs/recording.md).
#include <cstring>

#include "Args.h"
#include "Commands.h"
#include "LiveRecording.h"
#include "common/Files.h"
#include "link/Source.h"

namespace rimu::cli {
namespace {

const std::vector<OptionSpec> kSpecs = {
    {"--port", "PATH", link::kPortHelp},
    {"--baud", "B", "baud rate in bit/s (default 115200; a USB VCP or a pty ignores it)"},
    {"--out", "DIR", "session directory to create (stream.rimu, host-times.bin, manifest.json)"},
    {"--duration", "S",
     "stop after S seconds of host wall-clock time (default: until SIGINT/SIGTERM)"},
    {"--resume", "", "append to DIR's recording (after a crash); the pause is recorded as a gap"},
    {"--rate", "HZ", "ask the device for this frame rate in Hz (SET_RATE) on every connection"},
    {"--no-start", "", "do not send START on connecting (record what the device sends anyway)"},
    {"--weights", "FILE",
     "upload this weight blob (rimu export --format blob) on connecting and verify its read-back"},
    {"--silence", "S",
     "seconds without a byte after which the link counts as lost and is reopened (default 3)"},
    {"--quiet", "", "print errors and link losses only"},
};

}  // namespace

namespace {

int runRecord(const Args& args) {
  if (!args.positional().empty())
    return fail("rimu record: unexpected argument '" + args.positional()[0] + "'", 2);
  const auto port = args.get("--port");
  const auto out = args.get("--out");
  if (!port || !out)
    return fail("rimu record: --port PATH and --out DIR are required (see 'rimu record --help')",
                2);
  LiveOptions lo;
  lo.command = "record";
  lo.port = *port;
  lo.dir = *out;
  auto baud = args.integer("--baud", 115200, 50, 20000000);
  if (!baud) return fail(baud.error().message, 2);
  lo.baud = int(*baud);
  auto duration = args.number("--duration", 0, 1e-3, 1e9);
  if (!duration) return fail(duration.error().message, 2);
  lo.duration_s = *duration;
  auto silence = args.number("--silence", 3, 0.1, 3600);
  if (!silence) return fail(silence.error().message, 2);
  lo.silence_s = *silence;
  if (args.has("--rate")) {
    auto rate = args.number("--rate", 125, 1e-3, 4294967);
    if (!rate) return fail(rate.error().message, 2);
    lo.rate_hz = *rate;
  }
  lo.resume = args.has("--resume");
  lo.start = !args.has("--no-start");
  lo.quiet = args.has("--quiet");
  if (auto w = args.get("--weights")) {
    auto blob = readWholeFile(*w, 1 << 20);
    if (!blob) return fail("rimu record: --weights: " + blob.error().message, 2);
    if (blob->empty() || blob->size() > RIMU_MAX_PAYLOAD)
      return fail("rimu record: --weights: " + *w + " has " + std::to_string(blob->size()) +
                      " bytes; a weight blob has 1 .. 4096",
                  2);
    lo.weights = std::vector<uint8_t>(blob->begin(), blob->end());
  }
  lo.configuration = {
      {"command", "record"},
      {"duration_s", lo.duration_s > 0 ? nlohmann::json(lo.duration_s) : nlohmann::json(nullptr)},
      {"rate_hz", lo.rate_hz ? nlohmann::json(*lo.rate_hz) : nlohmann::json(nullptr)},
      {"start", lo.start},
      {"weights", args.get("--weights").value_or("")}};
  return runLive(lo);
}

}  // namespace

const CommandSpec kRecordCommand{
    "record",
    "record a serial port / pty into a crash-safe session directory, reconnecting",
    "rimu record --port PATH --out DIR [OPTIONS]",
    "Records the cube's byte stream exactly as received into a session "
    "directory, crash-safe (at most the last second lost after a SIGKILL "
    "or power loss), reconnecting every 0.5 s after an unplug with the "
    "gap in manifest.json. On connecting it asks for DEVICE_INFO and "
    "sends START. SIGINT or SIGTERM end it cleanly.",
    kSpecs,
    "rimu record --port /dev/ttyACM0 --out run-2026-12-14 --duration 172800",
    runRecord};

}  // namespace rimu::cli
