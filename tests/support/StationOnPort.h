// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// RIMU Station's main window, shown and connected to a serial port or pty by
// path, for the station's end-to-end tests.
#include <QTest>

#include "link/Source.h"
#include "station/MainWindow.h"

namespace rimu::test {

// Shows `w` at `size`, waits until it is exposed, connects it to `path`.
// Returns false when the window never became visible.
inline bool showAndConnect(station::MainWindow& w, const QString& path, QSize size = {1200, 800},
                           bool reconnect = true) {
  w.resize(size);
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) return false;
  link::SourceSpec spec;
  spec.kind = link::SourceSpec::Serial;
  spec.path = path;
  spec.reconnect = reconnect;
  w.connectTo(spec);
  return true;
}

}  // namespace rimu::test
