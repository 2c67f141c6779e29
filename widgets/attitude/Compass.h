// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A compass (QPainter): a fixed heading card (north up, ticks every 10 deg,
// N E S W) with the estimate's heading as the main needle and the
// reference heading as a second, dashed needle; headings in degrees
// clockwise from north, NaN = none.
#include <QWidget>
#include <cmath>

namespace rimu::widgets {

class Compass : public QWidget {
  Q_OBJECT
 public:
  using QWidget::QWidget;
  void setHeading(double est_deg, double ref_deg = std::nan(""));
  double heading() const { return est_; }
  double referenceHeading() const { return ref_; }
  // Widget position at `fraction` of the card radius along a heading.
  QPointF pointAt(double heading_deg, double fraction) const;
  QSize sizeHint() const override { return {220, 220}; }
  QSize minimumSizeHint() const override { return {120, 120}; }
  static QColor needleColor() { return QColor(0xd0, 0x10, 0x10); }
  static QColor referenceColor() { return QColor(0x10, 0x90, 0x30); }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  double radius() const { return std::min(width(), height() - 18) / 2.0 - 2; }
  double est_ = std::nan(""), ref_ = std::nan("");
};

}  // namespace rimu::widgets
