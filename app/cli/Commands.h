// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The `rimu` subcommands. Each takes the full argv and the index of its first
// own argument and returns the process exit code.
namespace rimu::cli {
int runDecode(int argc, char** argv, int first);
int runSimulate(int argc, char** argv, int first);
int runMonitor(int argc, char** argv, int first);
int runAllan(int argc, char** argv, int first);
int runWeights(int argc, char** argv, int first);
int runExport(int argc, char** argv, int first);
int runCheck(int argc, char** argv, int first);
int runFuse(int argc, char** argv, int first);
int runCalibrate(int argc, char** argv, int first);
int runRecord(int argc, char** argv, int first);
int runCharacterize(int argc, char** argv, int first);
int runCatalog(int argc, char** argv, int first);
int runReport(int argc, char** argv, int first);
int runExportHdf5(int argc, char** argv, int first);
int runAttitude(int argc, char** argv, int first);
int runCompare(int argc, char** argv, int first);
int runMagcal(int argc, char** argv, int first);
}  // namespace rimu::cli
