// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// rimu-station's command line:
//   rimu-station [--demo | --port PATH | --replay FILE] [--speed X]
//                [--settings FILE] [--view NAME] [--characterize HOURS]
//                [--benchmark-live SECONDS] [--version] [--help]
// Qt's own single-dash options (-platform offscreen, -style ...) are left
// to QApplication. A bad option is one line on stderr and exit code 2.
#include <QString>
#include <QStringList>

#include "common/Result.h"

namespace rimu::station {

struct StationOptions {
  enum class Start { None, Demo, Port, Replay };
  Start start = Start::None;
  QString path;      // --port PATH or --replay FILE
  double speed = 1;  // --speed, demo and replay
  bool speed_given = false;
  QString profile;  // --profile, demo motion (empty: the default, flight)
  QString settings;           // --settings FILE: an INI file instead of the user's settings
  double benchmark_s = 0;     // --benchmark-live
  QString view;               // --view: the tab to open on
  double characterize_h = 0;  // --characterize: start a session of this many hours
  bool help = false, version = false;
};

// `args` without the program name.
Result<StationOptions> parseStationOptions(const QStringList& args);
QString stationUsage();

}  // namespace rimu::station
