// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// rimu-station --benchmark-live S: fills a 10-minute window from the demo
// device at 125 Hz, then runs the main window's live view at its own tick
// for S seconds at 1600x1000 with every channel visible, and prints
//   fps=<frames painted per second> ui_busy=<% of wall time the UI thread was busy>
// (busy = the UI thread's CPU time: ticking, painting, handling events).
class QSettings;

namespace rimu::station {

struct BenchmarkResult {
  double fps = 0, ui_busy_pct = 0;
  int series = 0;
  bool ok = false;
};
BenchmarkResult runLiveBenchmark(double seconds, QSettings& settings, double window_s = 600);

}  // namespace rimu::station
