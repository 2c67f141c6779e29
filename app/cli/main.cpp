// SPDX-License-Identifier: GPL-3.0-or-later
// rimu — the command line of RIMU Station, for lab PCs without a display and
// for every test.
#include <cstdio>
#include <cstring>
#include <string>

#include "Commands.h"

namespace {
struct Command {
  const char* name;
  int (*run)(int, char**, int);
  const char* summary;
};
const Command kCommands[] = {
    {"decode", rimu::cli::runDecode, "decode a recording (RIMU, STIM300, ST DataLog, CSV) to CSV"},
    {"simulate", rimu::cli::runSimulate,
     "run the virtual cube: write a recording or serve a pseudo-terminal"},
    {"monitor", rimu::cli::runMonitor,
     "live text view of a device (serial, pty, tcp/udp, demo) with alarm lines"},
    {"allan", rimu::cli::runAllan,
     "Allan deviations with confidence intervals and IEEE 952 noise parameters"},
    {"weights", rimu::cli::runWeights,
     "fusion weights from Allan noise parameters, with the predicted fused noise"},
    {"export", rimu::cli::runExport,
     "a weight table as JSON, C header, RIMW blob or Kalibr imu.yaml"},
    {"check", rimu::cli::runCheck, "validate a weight file of any format"},
    {"fuse", rimu::cli::runFuse,
     "fuse the boards into one IMU with fault detection; events, Fig. 8 / Table 5 comparisons"},
    {"calibrate", rimu::cli::runCalibrate,
     "per-board accel / gyro / alignment / latency / thermal calibration (CAL.json)"},
    {"record", rimu::cli::runRecord,
     "record a serial port / pty into a crash-safe session directory, reconnecting"},
    {"characterize", rimu::cli::runCharacterize,
     "Allan characterization session: warm-up, temperature check, noise parameters"},
    {"catalog", rimu::cli::runCatalog,
     "the catalog of boards and batches: import, list, show (outliers), compare"},
    {"report", rimu::cli::runReport, "PDF characterization report of a session or a batch"},
    {"export-hdf5", rimu::cli::runExportHdf5, "a recording as HDF5 (SI channels, units, time)"},
    {"attitude", rimu::cli::runAttitude,
     "attitude (ESKF) of the fused cube or one IMU: quaternion, heading/pitch/roll, gyro bias"},
    {"compare", rimu::cli::runCompare,
     "two tables channel against channel: RMSE/mean/STD, trends, windows, BROAD errors"},
    {"magcal", rimu::cli::runMagcal, "magnetometer hard/soft-iron calibration with its quality"},
};

void usage(FILE* out) {
  std::fprintf(out,
               "usage: rimu COMMAND [OPTIONS]\n\nRIMU %s: redundant MEMS IMU ground station and "
               "lab bench, command line.\n\ncommands:\n",
               RIMU_VERSION);
  for (const auto& c : kCommands) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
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
  for (const auto& c : kCommands)
    if (cmd == c.name) return c.run(argc, argv, 2);
  std::fprintf(stderr, "rimu: unknown command '%s' (see 'rimu --help')\n", cmd.c_str());
  return 2;
}
