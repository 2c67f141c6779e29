// SPDX-License-Identifier: GPL-3.0-or-later
// rimu export: a weight table to the formats the firmware and other tools
// read: canonical JSON, C header, RIMW blob, Kalibr imu.yaml (docs/fusion.md).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "Args.h"
#include "Commands.h"
#include "common/Files.h"
#include "fusion/WeightFiles.h"

namespace rimu::cli {
namespace {

using namespace rimu::fusion;

const std::vector<OptionSpec> kSpecs = {
    {"--format", "F", "json, c-header, blob or kalibr (Kalibr imu.yaml of the fused IMU)"},
    {"--out", "FILE", "output file ('-' = stdout, not for blob)"},
    {"--rate", "HZ", "kalibr update_rate in Hz (default: the rate of the characterised data)"},
};

}  // namespace

namespace {

int runExport(const Args& args) {
  if (args.positional().size() != 1)
    return fail("rimu export: expected exactly one weight file (see 'rimu export --help')", 2);
  if (!args.has("--format"))
    return fail("rimu export: --format is required: json, c-header, blob or kalibr", 2);
  auto format = parseWeightFormat(*args.get("--format"));
  if (!format) return fail("rimu export: --" + format.error().message, 2);
  const auto outPath = args.get("--out");
  if (!outPath) return fail("rimu export: --out FILE is required", 2);
  if (*outPath == "-" && weightCodec(*format).binary)
    return fail("rimu export: a blob is binary: give a file for --out", 2);
  auto rate = args.number("--rate", 0, 1e-3, 1e6);
  if (!rate) return fail(rate.error().message, 2);

  const std::string in = args.positional()[0];
  auto text = readWholeFile(in);
  if (!text) return fail("rimu export: " + text.error().message);
  auto table = readWeightTable(*text);
  if (!table) return fail("rimu export: " + in + ": " + table.error().message);

  WeightEncodeOptions opt;
  opt.rate_hz = *rate;
  opt.comment = "from " + std::filesystem::path(in).filename().string() + ", method " +
                methodName(table->method) + (table->batch.empty() ? "" : ", batch " + table->batch);
  auto encoded = encodeWeights(*table, *format, opt);
  if (!encoded) return fail("rimu export: " + encoded.error().message);
  const std::string& bytes = *encoded;
  if (*outPath == "-") {
    std::fwrite(bytes.data(), 1, bytes.size(), stdout);
    return 0;
  }
  std::ofstream o(*outPath, std::ios::binary);
  if (!o) return fail("rimu export: cannot create " + *outPath + ": " + std::strerror(errno));
  o.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  o.close();
  if (!o) return fail("rimu export: cannot write " + *outPath);
  std::printf("wrote %s (%s, %zu bytes)\n", outPath->c_str(), formatName(*format), bytes.size());
  return 0;
}

}  // namespace

const CommandSpec kExportCommand{
    "export",
    "a weight table as JSON, C header, RIMW blob or Kalibr imu.yaml",
    "rimu export W.json --format F --out FILE [--rate HZ]",
    "Writes a weight table (from `rimu weights`) as canonical JSON, a C99 "
    "header for firmware (static const arrays and RIMU_WEIGHTS_CRC32), "
    "the compact RIMW blob, or a Kalibr imu.yaml with the fused noise "
    "predicted from the weights (refused when a K is not determined). "
    "The input is validated first.",
    kSpecs,
    "rimu export w.json --format c-header --out rimu_weights.h",
    runExport};

}  // namespace rimu::cli
