// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/Views.h"

#include <QtGlobal>

#include "allan/CharacterizationView.h"
#include "attitude/AttitudeView.h"
#include "live/LiveView.h"
#include "magcal/MagCalView.h"
#include "psd/PsdView.h"
#include "station/CatalogView.h"
#include "weights/WeightsView.h"

namespace rimu::station {

namespace {

QWidget* named(QWidget* view, const char* objectName) {
  view->setObjectName(QString::fromLatin1(objectName));
  return view;
}

}  // namespace

const std::vector<StationView>& stationViews() {
  // The titles are MainWindow's strings: its tr() context in translations/rimu_it.ts.
  static const std::vector<StationView> views{
      {"live", QT_TRANSLATE_NOOP("rimu::station::MainWindow", "&Live"),
       [](QSettings*) { return named(new widgets::LiveView, "liveView"); }},
      {"characterization", QT_TRANSLATE_NOOP("rimu::station::MainWindow", "&Characterization"),
       [](QSettings*) { return named(new widgets::CharacterizationView, "characterizationView"); }},
      {"weights", QT_TRANSLATE_NOOP("rimu::station::MainWindow", "&Weights"),
       [](QSettings*) { return named(new widgets::WeightsView, "weightsView"); }},
      {"psd", QT_TRANSLATE_NOOP("rimu::station::MainWindow", "&PSD"),
       [](QSettings*) { return named(new widgets::PsdView, "psdView"); }},
      {"attitude", QT_TRANSLATE_NOOP("rimu::station::MainWindow", "&Attitude"),
       [](QSettings*) { return named(new widgets::AttitudeView, "attitudeView"); }},
      {"catalog", QT_TRANSLATE_NOOP("rimu::station::MainWindow", "Ca&talog"),
       [](QSettings* s) { return named(new CatalogView(s), "catalogView"); }},
      {"magcal", QT_TRANSLATE_NOOP("rimu::station::MainWindow", "&Magnetometer"),
       [](QSettings*) { return named(new widgets::MagCalView, "magCalView"); }},
  };
  return views;
}

}  // namespace rimu::station
