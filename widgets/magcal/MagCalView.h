// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The magnetometer calibration view (MotionCal-like, docs/station.md): per
// magnetometer the sphere coverage as it grows (an equal-area map of the 8 x
// 16 cells core counts: azimuth across, z bands equal in area down), three
// orthographic projections of the raw (grey) and corrected (blue) points with
// the field circle, and the fit (hard iron [uT], soft iron, field [uT], fit
// error [%], coverage [%], largest gap [deg], samples) with core's pass/fail
// thresholds. "Fit now" and "Clear" are requests (the station fits on its own
// thread); "Save CAL.json" writes the fit as `rimu magcal` does, so `rimu
// attitude --mag-cal` reads it. The view takes snapshots and runs nothing.
#include <QWidget>

#include "data/MagCalData.h"

class QLabel;
class QPushButton;
class QTableWidget;

namespace rimu::widgets {

class MagSphereWidget;

class MagCalView : public QWidget {
  Q_OBJECT
 public:
  explicit MagCalView(QWidget* parent = nullptr);

  // Shows a snapshot (one with the shown version is ignored).
  void showSnapshot(const MagCalSnapshot& s);
  void setCurrentSource(const QString& name);
  QString currentSource() const;
  // The shown source's data, or null.
  const MagSourceSnapshot* current() const;
  // Writes the shown source's fit (MagCalibration::toJson) atomically; false
  // with the reason when there is no fit or the file cannot be written.
  bool saveTo(const QString& path, QString* error = nullptr) const;
  QString detailsText() const;
  QString statusText() const;
  QTableWidget* sourcesTable() const { return table_; }
  MagSphereWidget* sphere() const { return sphere_; }

 signals:
  void fitRequested();
  void clearRequested();

 private:
  void updateDetails();
  void saveInteractively();
  MagCalSnapshot snap_;
  int current_ = -1;
  QTableWidget* table_;
  MagSphereWidget* sphere_;
  QLabel* details_;
  QLabel* status_;
  QPushButton* save_;
};

// The coverage map and the three projections of one source.
class MagSphereWidget : public QWidget {
  Q_OBJECT
 public:
  explicit MagSphereWidget(QWidget* parent = nullptr);
  void setSource(const MagSourceSnapshot* s);  // not owned; null = nothing
  QSize sizeHint() const override { return {720, 620}; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  const MagSourceSnapshot* s_ = nullptr;
};

}  // namespace rimu::widgets
