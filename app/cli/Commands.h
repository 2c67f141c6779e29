// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The `rimu` subcommands, one CommandSpec each (Args.h), defined in its
// XCommand.cpp; main.cpp lists them in this order, prints their help and
// parses their options.
#include "Args.h"

namespace rimu::cli {
extern const CommandSpec kDecodeCommand;
extern const CommandSpec kSimulateCommand;
extern const CommandSpec kMonitorCommand;
extern const CommandSpec kAllanCommand;
extern const CommandSpec kWeightsCommand;
extern const CommandSpec kExportCommand;
extern const CommandSpec kCheckCommand;
extern const CommandSpec kFuseCommand;
extern const CommandSpec kCalibrateCommand;
extern const CommandSpec kRecordCommand;
extern const CommandSpec kCharacterizeCommand;
extern const CommandSpec kCatalogCommand;
extern const CommandSpec kReportCommand;
extern const CommandSpec kExportHdf5Command;
extern const CommandSpec kAttitudeCommand;
extern const CommandSpec kCompareCommand;
extern const CommandSpec kMagcalCommand;
}  // namespace rimu::cli
