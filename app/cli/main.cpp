// SPDX-License-Identifier: GPL-3.0-or-later
// rimu — the command line of RIMU Station, for lab PCs without a display and
// for every test.
#include <cstdio>
#include <cstring>
#include <string>

#include "Commands.h"

namespace {
using rimu::cli::CommandSpec;
// In the order of `rimu --help`.
const CommandSpec* const kCommands[] = {
    &rimu::cli::kDecodeCommand,  &rimu::cli::kSimulateCommand,     &rimu::cli::kMonitorCommand,
    &rimu::cli::kAllanCommand,   &rimu::cli::kWeightsCommand,      &rimu::cli::kExportCommand,
    &rimu::cli::kCheckCommand,   &rimu::cli::kFuseCommand,         &rimu::cli::kCalibrateCommand,
    &rimu::cli::kRecordCommand,  &rimu::cli::kCharacterizeCommand, &rimu::cli::kCatalogCommand,
    &rimu::cli::kReportCommand,  &rimu::cli::kExportHdf5Command,   &rimu::cli::kAttitudeCommand,
    &rimu::cli::kCompareCommand, &rimu::cli::kMagcalCommand,
};

void usage(FILE* out) {
  std::fprintf(out,
               "usage: rimu COMMAND [OPTIONS]\n\nRIMU %s: redundant MEMS IMU ground station and "
               "lab bench, command line.\n\ncommands:\n",
               RIMU_VERSION);
  for (const CommandSpec* c : kCommands) std::fprintf(out, "  %-10s %s\n", c->name, c->summary);
  std::fprintf(out, "\n'rimu COMMAND --help' lists a command's options.\n");
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    usage(stdout);
    return 0;
  }
  if (cmd == "--version") {
    std::printf("rimu %s\n", RIMU_VERSION);
    return 0;
  }
  for (const CommandSpec* c : kCommands) {
    if (cmd != c->name) continue;
    // Help wins wherever it stands; otherwise the options are parsed once,
    // here, and a usage error exits 2 before the command runs.
    for (int i = 2; i < argc; ++i)
      if (std::strcmp(argv[i], "--help") == 0) {
        std::fputs(rimu::cli::formatHelp(c->usage, c->description, c->options, c->example).c_str(),
                   stdout);
        return 0;
      }
    auto args = rimu::cli::Args::parse(c->name, c->options, argc, argv, 2);
    if (!args) return rimu::cli::fail(args.error().message, 2);
    return c->run(*args);
  }
  std::fprintf(stderr, "rimu: unknown command '%s' (see 'rimu --help')\n", cmd.c_str());
  return 2;
}
