// SPDX-License-Identifier: GPL-3.0-or-later
// rimu check: validates a weight file of any format (JSON, C header, RIMW
// blob, Kalibr imu.yaml; detected from the content). Exit 0 when valid,
// otherwise 1 and the first problem.
#include <cerrno>
#include <cstdio>
#include <cstring>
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

const std::vector<OptionSpec> kNoOptions;

int runCheck(const Args& args) {
  if (args.positional().size() != 1)
    return fail("rimu check: expected exactly one FILE (see 'rimu check --help')", 2);
  const std::string path = args.positional()[0];
  auto text = readWholeFile(path);
  if (!text) return fail("rimu check: " + text.error().message);
  auto c = fusion::checkWeightFile(*text);
  if (!c) return fail("rimu check: " + path + ": " + c.error().message);
  std::printf("%s: %s (%s)\n", path.c_str(), c->summary.c_str(), fusion::formatName(c->format));
  return 0;
}

}  // namespace

const CommandSpec kCheckCommand{
    "check",
    "validate a weight file of any format",
    "rimu check FILE",
    "Validates a weight file of any format (weights JSON, C header, RIMW "
    "blob, Kalibr imu.yaml; detected from the content): structure, board "
    "count, finite positive weights summing to 1 per axis, CRC. Exit 0 "
    "when valid, otherwise 1 and the first problem.",
    kNoOptions,
    "rimu check rimu_weights.bin",
    runCheck};

}  // namespace rimu::cli
