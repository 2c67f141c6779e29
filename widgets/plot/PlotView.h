// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Our plot interface: decimated series in, a viewport, a title; no types of
// a plotting library leak out. Qt Charts is deprecated from Qt 6.10 and too
// slow under software rendering for 70+ live series (issue 8: 72 series x
// 800 points take 82 ms per frame), so the live view uses PainterPlot; a
// Qt Charts implementation can serve the slower plots behind the same face.
#include <QColor>
#include <QString>
#include <QWidget>
#include <cstdint>
#include <vector>

#include "plot/Envelope.h"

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

  using QWidget::QWidget;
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
};

}  // namespace rimu::widgets
