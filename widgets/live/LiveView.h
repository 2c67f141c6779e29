// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The live view: a channel picker (sources b1..bN / stim / ahrs, sensors,
// axes), a time window from 1 s to 1 h on device time, pause, autoscale,
// and one plot per sensor in display units (deg/s, g, uT, degC, deg). On
// every tick() it pulls envelopes at the plots' pixel width from its
// LiveData and repaints; it never touches samples one by one. The owner
// drives tick() (the station at 30 Hz).
//
// Zoom and pan (wheel, rubber band, drag, keys) in time pause the view and
// hold the chosen time range for every plot (time is shared); zoom in value
// turns autoscale off. "Follow live" (Home, double click) goes back to the
// newest window with autoscale. One time cursor is shared by all plots,
// each with its readout. Any plot exports as PNG or SVG.
#include <QKeySequence>
#include <QList>
#include <QStringList>
#include <QVariantMap>
#include <QWidget>
#include <set>
#include <string>
#include <vector>

#include "data/LiveData.h"
#include "plot/PlotView.h"

class QAction;
class QComboBox;
class QGridLayout;
class QHBoxLayout;
class QToolButton;

namespace rimu::widgets {

class LiveView : public QWidget {
  Q_OBJECT
 public:
  explicit LiveView(QWidget* parent = nullptr);
  void setData(const LiveData* source);  // not owned; nullptr: nothing to show

  // The time windows offered, in seconds (10 s ... 1 h).
  static const std::vector<double>& windowChoices();
  void setWindow_s(double s);  // snapped to the nearest choice
  double window_s() const;
  void setPaused(bool on);
  bool paused() const { return paused_; }
  void setAutoscale(bool on);
  bool autoscale() const { return autoscale_; }
  // A fixed time range (pauses); followLive() returns to the newest window.
  void holdRange(double x0_s, double x1_s);
  bool holding() const { return hold_; }
  void followLive();
  // Zoom / pan the shared time axis (keys): factor < 1 zooms in about the
  // middle; a fraction of the span to the right.
  void zoomTime(double factor);
  void panTime(double fraction);
  // The time cursor shared by the plots (NaN: none).
  void setCursorTime(double t_s);
  // The plot the user last pointed at (the export and zoom keys act on it).
  PlotView* currentPlot() const;
  // Exports one sensor's plot ("gyr") to a .png or .svg file.
  bool exportPlot(const QString& sensor, const QString& path, QString* error = nullptr);
  // The view's keyboard actions (autoscale A, follow live Home, zoom +/-,
  // pan Left/Right, export Ctrl+E), for the owner's menus.
  QList<QAction*> viewActions() const { return actions_; }
  // Show every channel of every source, sensor and axis.
  void selectAll();
  // Filters by name ("b1", "stim"; "gyr"; "x"): a channel is shown when its
  // source, sensor and axis (if any) are all enabled.
  void setEnabled(const QString& group, const QString& name, bool on);
  bool isEnabled(const QString& group, const QString& name) const;
  int visibleSeries() const { return visibleSeries_; }
  // Event markers (flight annotations, device time) drawn on every plot.
  void setMarkers(const std::vector<PlotView::Marker>& markers);

  // Pulls and repaints (the owner's timer calls this; so can tests).
  void tick();
  uint64_t framesPainted() const;  // frames painted by the busiest plot
  // For QSettings: window, pause/autoscale, disabled filters.
  QVariantMap saveState() const;
  void restoreState(const QVariantMap& state);

  struct SensorKind {
    const char* sensor;
    const char* title;
    const char* unit;
    double scale;  // display value = SI value * scale
  };
  static const std::vector<SensorKind>& sensorKinds();
  PlotView* plotFor(const QString& sensor) const;

  // The controls (window, pause, ...) were moved below the channel pickers
  // because the view is too narrow for one row (the groups wrap, never shrink).
  bool controlsOnSecondRow() const;

 signals:
  void pausedChanged(bool on);

 protected:
  void resizeEvent(QResizeEvent* e) override;

 private:
  void rebuildSources();
  void arrangeBars();  // controls beside the pickers, or below them when narrow
  QToolButton* addToggle(QHBoxLayout* row, const QString& group, const QString& name);
  QColor colorOf(const ChannelDesc& c) const;
  void onPlotEdited(PlotView* plot, const PlotView::Viewport& v, bool x, bool y);
  QAction* makeAction(const QString& text, const QKeySequence& key, const char* name);

  const LiveData* data_ = nullptr;
  uint64_t generation_ = ~uint64_t(0);
  std::vector<ChannelDesc> channels_;
  QStringList sources_;
  std::set<QString> disabled_;  // "group:name"
  QComboBox* window_ = nullptr;
  QToolButton* pause_ = nullptr;
  QToolButton* autoscaleBtn_ = nullptr;
  QHBoxLayout* sourceRow_ = nullptr;
  QWidget* pickers_ = nullptr;   // the source toggles ("livePickers")
  QWidget* filters_ = nullptr;   // sensor and axis toggles ("liveFilters")
  QWidget* controls_ = nullptr;  // window, pause, autoscale, follow ("liveControls")
  QWidget* barsBox_ = nullptr;
  QGridLayout* bars_ = nullptr;
  int arranged_ = -1;  // arrangeBars(): 0 one row … 3 three rows, -1 not yet
  std::vector<QToolButton*> sourceButtons_;
  std::vector<PlotView*> plots_;  // one per sensorKinds() entry
  bool paused_ = false, autoscale_ = true;
  double pausedEnd_s_ = 0;
  bool hold_ = false;
  double holdX0_ = 0, holdX1_ = 1;
  PlotView* current_ = nullptr;
  QList<QAction*> actions_;
  int visibleSeries_ = 0;
  std::vector<int> ids_;
  std::vector<Envelope> envs_;
};

}  // namespace rimu::widgets
