// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Our interface for the slower, analytical plots (Allan deviation, PSD,
// temperatures): x/y curves with optional confidence bands, straight guide
// lines, draggable handles, linear or logarithmic axes. No type of a plotting
// library leaks out: ChartsCurvePlot implements it with Qt Charts (deprecated
// from Qt 6.10, so it must stay replaceable), and a QPainter one could.
#include <QColor>
#include <QString>
#include <QWidget>
#include <vector>

namespace rimu::widgets {

class CurvePlot : public QWidget {
  Q_OBJECT
 public:
  enum class Scale { Linear, Log };
  struct Curve {
    QString name;
    QColor color;
    std::vector<double> x, y;
    std::vector<double> lo, hi;  // confidence band (same size as x) or empty
    bool dashed = false;
    bool legend = true;  // listed in the legend; unlisted curves are guides: fitRange() ignores them
  };
  // A point the user can drag (a slope marker's read-out point).
  struct Handle {
    int id = 0;
    QString label;
    QColor color;
    double x = 0, y = 0;
  };

  using QWidget::QWidget;
  virtual void setAxes(const QString& xTitle, Scale x, const QString& yTitle, Scale y) = 0;
  virtual void setTitle(const QString& title) = 0;
  virtual void setCurves(std::vector<Curve> curves) = 0;
  virtual void setHandles(std::vector<Handle> handles) = 0;
  // Shown instead of data ("no data yet").
  virtual void setMessage(const QString& message) = 0;
  virtual int curveCount() const = 0;
  // The data range shown; fitRange() fits it to the curves.
  virtual void setRange(double x0, double x1, double y0, double y1) = 0;
  virtual void fitRange() = 0;
  // Fitting puts y at [y0, y1] whatever the data (a heading's 0..360);
  // NaN, NaN: to the data (the default).
  virtual void setFitLimitsY(double y0, double y1) = 0;
  virtual void range(double& x0, double& x1, double& y0, double& y1) const = 0;
  // Widget position of a data point (for tests and tools), and back.
  virtual QPointF toWidget(double x, double y) const = 0;
  virtual QPointF toData(const QPointF& widgetPos) const = 0;

  // PNG or SVG by the file's suffix; errors name the file and the reason.
  bool exportTo(const QString& path, QString* error = nullptr);
  void exportInteractively();

 signals:
  // While a handle is dragged and when it is released, in data coordinates.
  void handleMoved(int id, double x, double y);
  void handleReleased(int id, double x, double y);
};

}  // namespace rimu::widgets
