// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// PlotView drawn directly with QPainter: one polyline per series through the
// bucket minima and maxima (two points per pixel column), integer device
// coordinates, no antialiasing. On this machine's software renderer that is
// several times faster than Qt Charts for the live view's 70+ series.
#include "plot/PlotView.h"

namespace rimu::widgets {

class PainterPlot : public PlotView {
  Q_OBJECT
 public:
  explicit PainterPlot(QWidget* parent = nullptr);
  void setSeries(std::vector<Series> series) override;
  void setViewport(const Viewport& v) override;
  Viewport viewport() const override { return view_; }
  void setTitle(const QString& title) override;
  void setMessage(const QString& message) override;
  int bucketsWanted() const override;
  uint64_t paintCount() const override { return paints_; }

  QSize minimumSizeHint() const override { return {240, 90}; }
  // The plot area inside the widget, in logical pixels (axes are outside it).
  QRect plotRect() const;

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  std::vector<Series> series_;
  Viewport view_;
  QString title_, message_;
  uint64_t paints_ = 0;
  std::vector<QPoint> points_;  // scratch, reused every frame
};

// "Nice" tick positions (1, 2, 5 x 10^k steps) covering [lo, hi], at most
// about `max_ticks` of them.
std::vector<double> niceTicks(double lo, double hi, int max_ticks);

}  // namespace rimu::widgets
