// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// PlotView drawn directly with QPainter: one polyline per series through the
// bucket minima and maxima (two points per pixel column), integer device
// coordinates, no antialiasing. On this machine's software renderer that is
// several times faster than Qt Charts for the live view's 70+ series.
//
// Mouse: wheel zooms time about the cursor (Ctrl+wheel: the value axis),
// left drag pans, Shift+left drag zooms to the rubber band, double click
// resets; right click opens the context menu (export, reset). The cursor
// line carries a readout box: time and each series' value at the cursor.
#include <QPoint>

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
  void setCursorX(double x) override;
  double cursorX() const override { return cursor_; }
  std::vector<Readout> readoutAt(double x) const override;

  QSize minimumSizeHint() const override { return {240, 90}; }
  // The plot area inside the widget, in logical pixels (axes are outside it).
  QRect plotRect() const;
  // Data coordinates of a widget position and back.
  double xAt(double px) const;
  double yAt(double py) const;
  // Zooms about data point (cx, cy) by `factor` (< 1 zooms in) on the chosen
  // axes and reports viewportEdited, as the wheel does.
  void zoomBy(double factor, bool x, bool y, double cx, double cy);
  // Shifts the view by a fraction of its span (0.1 = a tenth to the right / up).
  void panBy(double fx, double fy);

  // The time axis' ticks for the viewport and width: device time and label
  // (relative to timeOrigin() when set); `step_s` gets the tick step,
  // `caption` the axis caption with the labels' unit ("… [s]", "[min:s]").
  struct XTick {
    double t_s;
    QString label;
  };
  std::vector<XTick> xTicks(double* step_s = nullptr, QString* caption = nullptr) const;

  // Smallest time span the user can zoom to, seconds.
  static constexpr double kMinSpan_s = 0.05;

 protected:
  void paintEvent(QPaintEvent*) override;
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;
  void leaveEvent(QEvent* e) override;

 private:
  void drawReadout(QPainter& p, const QRect& r);
  void edited(const Viewport& v, bool x, bool y);

  std::vector<Series> series_;
  Viewport view_;
  QString title_, message_;
  uint64_t paints_ = 0;
  std::vector<QPoint> points_;  // scratch, reused every frame
  double cursor_ = std::numeric_limits<double>::quiet_NaN();
  enum class Drag { None, Pan, Band } drag_ = Drag::None;
  QPoint pressPos_, dragPos_;
  Viewport pressView_;
};

// "Nice" tick positions (1, 2, 5 x 10^k steps) covering [lo, hi], at most
// about `max_ticks` of them.
std::vector<double> niceTicks(double lo, double hi, int max_ticks);
// Time tick steps: 1-2-5 below a minute, then 1, 2, 5, 10, 15, 30 min, 1, 2, 6, 12 h.
std::vector<double> timeTicks(double lo, double hi, int max_ticks);
// A time tick label: seconds below a minute ("12.5 s"), m:ss below an hour
// ("12:30"), h:mm:ss above ("1:02:30"); `step` chooses the decimals.
QString timeLabel(double t_s, double step_s);
// How many empty buckets between two filled ones still count as one line:
// 0 when the series fills at least 90 % of its buckets; otherwise (zoomed in
// below the sample period) twice the mean spacing of the filled buckets, so
// sparse samples join up while a real gap (a missing stretch longer than
// that) still shows.
int bridgeFor(const Envelope& e);

}  // namespace rimu::widgets
