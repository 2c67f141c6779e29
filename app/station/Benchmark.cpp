// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/Benchmark.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QSettings>
#include <QTimer>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "live/LiveView.h"
#include "session/Session.h"
#include "station/MainWindow.h"

namespace rimu::station {

BenchmarkResult runLiveBenchmark(double seconds, QSettings& settings, double window_s) {
  BenchmarkResult r;
  MainWindow w(settings);
  w.resize(1600, 1000);
  w.show();
  widgets::LiveView* live = w.liveView();
  live->selectAll();
  live->setWindow_s(window_s);
  live->setAutoscale(true);
  link::SourceSpec spec;
  spec.kind = link::SourceSpec::Demo;
  spec.prefill_s = window_s;
  w.connectTo(spec);

  // Fill the window (the demo device produces its first window_s at once).
  QElapsedTimer fill;
  fill.start();
  while (!(w.session().store().latestTime_s() >= window_s) && fill.elapsed() < 600000)
    QApplication::processEvents(QEventLoop::AllEvents, 50);
  if (!(w.session().store().latestTime_s() >= window_s)) {
    std::fprintf(stderr, "rimu-station: benchmark: the demo device did not fill %g s in 10 min\n",
                 window_s);
    return r;
  }
  std::fprintf(stderr, "filled %g s of device time in %.1f s\n", window_s,
               double(fill.elapsed()) / 1000.0);

  // Busy = the UI thread's own CPU time over the wall time. (The event
  // dispatcher's awake/aboutToBlock signals are not emitted by the glib
  // dispatcher the xcb platform uses, so they cannot time this.)
  auto threadCpu_s = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + double(ts.tv_nsec) * 1e-9;
  };
  const uint64_t frames0 = live->framesPainted();
  QEventLoop loop;
  QTimer::singleShot(int(seconds * 1000), &loop, &QEventLoop::quit);
  QElapsedTimer wall;
  wall.start();
  const double cpu0 = threadCpu_s();
  loop.exec();
  const double busy_s = threadCpu_s() - cpu0;
  const double elapsed_s = double(wall.nsecsElapsed()) * 1e-9;
  r.fps = double(live->framesPainted() - frames0) / elapsed_s;
  r.ui_busy_pct = 100.0 * busy_s / elapsed_s;
  r.series = live->visibleSeries();
  r.ok = true;
  return r;
}

}  // namespace rimu::station
