// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The station's views, in tab order: the one table MainWindow makes its tabs
// (and View menu) from and `--view NAME` accepts (StationOptions). A new
// view is one line in stationViews() (Views.cpp); MainWindow wires the ones
// that need the session or another view.
#include <vector>

class QSettings;
class QWidget;

namespace rimu::station {

struct StationView {
  const char* name;   // --view NAME, MainWindow::showView(NAME)
  const char* title;  // the tab's text, translated in MainWindow's context
  // A new view without a parent; `settings` (may be null) keeps its preferences.
  QWidget* (*create)(QSettings* settings);
};

const std::vector<StationView>& stationViews();

}  // namespace rimu::station
