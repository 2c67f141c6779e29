// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The live view: a channel picker (sources b1..bN / stim / ahrs, sensors,
// axes), a time window from 10 s to 1 h on device time, pause, autoscale,
// and one plot per sensor in display units (deg/s, g, uT, degC, deg). On
// every tick() it pulls envelopes at the plots' pixel width from its
// LiveData and repaints; it never touches samples one by one. The owner
// drives tick() (the station at 30 Hz).
#include <QStringList>
#include <QVariantMap>
#include <QWidget>
#include <set>
#include <string>
#include <vector>

#include "live/LiveData.h"
#include "plot/PlotView.h"

class QComboBox;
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
  // Show every channel of every source, sensor and axis.
  void selectAll();
  // Filters by name ("b1", "stim"; "gyr"; "x"): a channel is shown when its
  // source, sensor and axis (if any) are all enabled.
  void setEnabled(const QString& group, const QString& name, bool on);
  bool isEnabled(const QString& group, const QString& name) const;
  int visibleSeries() const { return visibleSeries_; }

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

 signals:
  void pausedChanged(bool on);

 private:
  void rebuildSources();
  QToolButton* addToggle(QHBoxLayout* row, const QString& group, const QString& name);
  QColor colorOf(const ChannelDesc& c) const;

  const LiveData* data_ = nullptr;
  uint64_t generation_ = ~uint64_t(0);
  std::vector<ChannelDesc> channels_;
  QStringList sources_;
  std::set<QString> disabled_;  // "group:name"
  QComboBox* window_ = nullptr;
  QToolButton* pause_ = nullptr;
  QToolButton* autoscaleBtn_ = nullptr;
  QHBoxLayout* sourceRow_ = nullptr;
  std::vector<QToolButton*> sourceButtons_;
  std::vector<PlotView*> plots_;  // one per sensorKinds() entry
  bool paused_ = false, autoscale_ = true;
  double pausedEnd_s_ = 0;
  int visibleSeries_ = 0;
  std::vector<int> ids_;
  std::vector<Envelope> envs_;
};

}  // namespace rimu::widgets
