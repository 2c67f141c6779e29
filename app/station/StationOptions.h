// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// rimu-station's command line:
//   rimu-station [--demo | --port PATH | --replay FILE] [--speed X]
//                [--settings FILE] [--view NAME] [--tool mounting] [--characterize HOURS]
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
  QString sim_config;  // --sim-config FILE: the demo's simulator configuration
  QString settings;           // --settings FILE: an INI file instead of the user's settings
  double benchmark_s = 0;     // --benchmark-live
  QString view;               // --view: the tab to open on
  QString tool;               // --tool: a tool window to open ("mounting")
  QString weights;            // --weights: a weight file for the weights view
  double characterize_h = 0;  // --characterize: start a session of this many hours
  bool help = false, version = false;
  bool no_opengl = false;  // --no-opengl: accepted; nothing draws with OpenGL
  QString calibration;     // --calibration CAL.json: board calibration from rimu calibrate
};

// `args` without the program name.
Result<StationOptions> parseStationOptions(const QStringList& args);
QString stationUsage();
// The views --view accepts, in tab order: the names of stationViews()
// (station/Views.h), the table MainWindow makes its tabs from.
const QStringList& stationViewNames();

}  // namespace rimu::station
