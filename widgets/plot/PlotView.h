// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Our plot interface: decimated series in, a viewport, a title; no types of
// a plotting library leak out. Qt Charts is deprecated from Qt 6.10 and too
// slow under software rendering for 70+ live series (issue 8: 72 series x
// 800 points take 82 ms per frame), so the live view uses PainterPlot; a
// Qt Charts implementation can serve the slower plots behind the same face.
//
// Interaction: the plot applies the user's zoom and pan to its own viewport
// and reports it (viewportEdited); the owner decides what it means (the live
// view pauses and holds that time range). The cursor is reported in data
// coordinates (cursorMoved) and can be set from outside (setCursorX) so that
// several plots share one time cursor. Every plot exports itself as PNG or
// SVG (exportTo; the context menu offers it).
#include <QColor>
#include <QString>
#include <QWidget>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "data/Envelope.h"

namespace rimu::widgets {

class PlotView : public QWidget {
  Q_OBJECT
 public:
  struct Series {
    QString name;
    QColor color;
    Envelope env;  // in display units; bucket i is drawn at pixel column i
  };
  // x in device seconds, y in the series' display unit.
  struct Viewport {
    double x0 = 0, x1 = 1, y0 = -1, y1 = 1;
  };
  // One series at the cursor: the bucket's min and max (equal for one sample).
  struct Readout {
    QString name;
    QColor color;
    double lo = std::numeric_limits<double>::quiet_NaN();
    double hi = std::numeric_limits<double>::quiet_NaN();
  };

  explicit PlotView(QWidget* parent = nullptr);
  virtual void setSeries(std::vector<Series> series) = 0;
  virtual void setViewport(const Viewport& v) = 0;
  virtual Viewport viewport() const = 0;
  virtual void setTitle(const QString& title) = 0;
  // Shown in the middle of the plot instead of data ("waiting for data").
  virtual void setMessage(const QString& message) = 0;
  // How many buckets a series should have: the plot area's width in device pixels.
  virtual int bucketsWanted() const = 0;
  // Frames painted so far (the benchmark's fps).
  virtual uint64_t paintCount() const = 0;
  // The time cursor in data x (NaN: none). Drawn with the readout box.
  virtual void setCursorX(double x) = 0;
  virtual double cursorX() const = 0;
  // Every series' value at data x (the bucket under x; empty buckets give NaN).
  virtual std::vector<Readout> readoutAt(double x) const = 0;
  // Vertical event markers at data x with a short label (flight annotations);
  // an implementation that cannot draw them keeps them for markers().
  struct Marker {
    double x = 0;
    QString label;
  };
  virtual void setMarkers(std::vector<Marker> markers) { markers_ = std::move(markers); }
  const std::vector<Marker>& markers() const { return markers_; }

  // Time labels relative to this device time (the newest sample shown, or
  // where the view was paused): ticks at round steps before it, "0" at it,
  // and the axis caption says so with the unit. NaN (default): absolute
  // device time.
  void setTimeOrigin(double t_s) { timeOrigin_s_ = t_s; }
  double timeOrigin() const { return timeOrigin_s_; }

  // Renders the plot at its current size into `path`: PNG for *.png, SVG
  // (QSvgGenerator) for *.svg. Errors name the file and the reason.
  bool exportTo(const QString& path, QString* error = nullptr);
  // Asks for a file name and exports (the context menu's action).
  void exportInteractively();

 signals:
  // The user zoomed or panned (wheel, rubber band, drag, keys); the new
  // viewport is already applied. xChanged / yChanged say which axis moved.
  void viewportEdited(const rimu::widgets::PlotView::Viewport& v, bool xChanged, bool yChanged);
  // The mouse is over data x (NaN: it left the plot).
  void cursorMoved(double x);
  // Double click / "Reset view": back to the owner's automatic viewport.
  void resetRequested();

 protected:
  void contextMenuEvent(QContextMenuEvent* e) override;
  double timeOrigin_s_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<Marker> markers_;
};

}  // namespace rimu::widgets
