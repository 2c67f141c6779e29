// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The attitude view: the ESKF's heading, pitch and roll against the AHRS
// of the stream (time plots and the difference plot, through the CurvePlot
// interface), the attitude indicator and the compass, the statistics
// (RMSE / mean / STD, trends in mdeg/s, windowed mean / STD, the constant
// heading offset) and the distribution comparison (weighted-fused vs
// simple-mean fused vs the best single board). It shows AttitudeSnapshots
// and emits requests (source, latitude, declination, reset, magnetometer
// calibration file); it runs nothing (app/station/AttitudeRunner does).
#include <QWidget>

#include "data/AttitudeData.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace rimu::widgets {

class AttitudeIndicator;
class Compass;
class CurvePlot;

class AttitudeView : public QWidget {
  Q_OBJECT
 public:
  explicit AttitudeView(QWidget* parent = nullptr);

  // Shows a snapshot (nothing is redrawn when its version is the one shown).
  void showSnapshot(const AttitudeSnapshot& s);
  AttitudeRequest request() const;
  // What the source selector should say (e.g. after --source); no signal.
  void setSource(const QString& source);
  QString statusText() const;
  // An error of the owner's (e.g. a calibration file it could not read).
  void showError(const QString& message);

  AttitudeIndicator* indicator() const { return indicator_; }
  Compass* compass() const { return compass_; }
  CurvePlot* anglePlot(int k) const { return angle_[k]; }  // 0 heading, 1 pitch, 2 roll
  CurvePlot* differencePlot() const { return diff_; }
  CurvePlot* distributionPlot() const { return distPlot_; }
  QTableWidget* statsTable() const { return stats_; }
  QTableWidget* windowsTable() const { return windows_; }
  QTableWidget* distributionTable() const { return distTable_; }
  QString offsetText() const;
  QString bestBoardText() const;
  QString smoothedText() const;  // the offline smoothing's result line
  // The heading plot's window starts here: both traces wrapped into [lo, lo + 360).
  double headingWindowStart() const { return headingLo_; }

 signals:
  void requestChanged(const rimu::widgets::AttitudeRequest& r);
  void resetRequested();
  void plotSpanChanged(double span_s);
  void alignTimeChanged(bool on);
  void magCalibrationChosen(const QString& path);  // empty: clear it
  void smoothRequested();                          // smooth the replayed recording offline

 private:
  void emitRequest();
  void showStatus(const AttitudeSnapshot& s);
  void showReadout(const std::array<double, 3>& est, const std::array<double, 3>& ref,
                   const std::array<double, 3>& bias);
  void showPlots(const AttitudeSnapshot& s);
  void showTables(const AttitudeSnapshot& s);
  void showDistribution();
  void showSmoothed(const AttitudeSnapshot& s);
  QString distributionLabel(const AttitudeSnapshot::Distribution& d,
                            const AttitudeSnapshot& s) const;

  QComboBox* source_;
  QDoubleSpinBox* latitude_;
  QDoubleSpinBox* declination_;
  QComboBox* span_;
  QCheckBox* alignTime_;
  QComboBox* window_;
  QComboBox* distAxis_;
  QLabel* magCal_;
  QLabel* status_;
  QPushButton* smooth_;
  QLabel* smoothed_;
  QLabel* readout_;
  QLabel* offset_;
  QLabel* best_;
  AttitudeIndicator* indicator_;
  Compass* compass_;
  CurvePlot* angle_[3];
  CurvePlot* diff_;
  CurvePlot* distPlot_;
  QTableWidget* stats_;
  QTableWidget* windows_;
  QTableWidget* distTable_;
  AttitudeSnapshot last_;
  double headingLo_ = 0;  // the heading plot shows [headingLo_, headingLo_ + 360)
  bool error_ = false;
};

}  // namespace rimu::widgets
