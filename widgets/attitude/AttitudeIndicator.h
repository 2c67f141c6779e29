// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An artificial horizon (QPainter): sky and ground split by the horizon,
// which rotates with the roll and moves with the pitch (nose up: the horizon
// goes down), a pitch ladder every 5 deg, a roll scale (0, 10, 20, 30, 45,
// 60 deg) with the sky pointer, the fixed aircraft symbol, and optionally
// a reference attitude as a dashed second horizon. Angles in degrees.
#include <QWidget>
#include <cmath>

namespace rimu::widgets {

class AttitudeIndicator : public QWidget {
  Q_OBJECT
 public:
  using QWidget::QWidget;
  // NaN: no attitude (shown as such).
  void setAttitude(double pitch_deg, double roll_deg);
  void setReference(double pitch_deg, double roll_deg);
  double pitch() const { return pitch_; }
  double roll() const { return roll_; }
  // Vertical pixels per degree of pitch (+-30 deg fill the smaller side).
  double pixelsPerDegree() const;
  QSize sizeHint() const override { return {220, 220}; }
  QSize minimumSizeHint() const override { return {120, 120}; }
  static QColor skyColor() { return QColor(0x3a, 0x7b, 0xd5); }
  static QColor groundColor() { return QColor(0x8b, 0x5a, 0x2b); }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  double pitch_ = std::nan(""), roll_ = std::nan("");
  double refPitch_ = std::nan(""), refRoll_ = std::nan("");
};

}  // namespace rimu::widgets
