// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// CurvePlot with Qt Charts: QLineSeries per curve, a QAreaSeries per band,
// a QScatterSeries for the handles. A linear axis is a QValueAxis with nice
// numbers; a log axis is a QCategoryAxis over log10 of the data, so that its
// ticks read 10⁻², 10⁻¹, 1, 10, 10² … in full (QLogValueAxis only takes a
// printf format and elides its labels in a narrow plot). Mouse: drag a
// handle; elsewhere the rubber band zooms, double click fits the range, the
// wheel zooms about the cursor; right click: export / fit. A zoom stays
// until the user fits again (new curves or axis titles keep it).
#include <QPointer>

#include <limits>

#include "plot/CurvePlot.h"

QT_BEGIN_NAMESPACE
class QChart;
class QChartView;
class QAbstractAxis;
class QScatterSeries;
QT_END_NAMESPACE

namespace rimu::widgets {

class ChartsCurvePlot : public CurvePlot {
  Q_OBJECT
 public:
  explicit ChartsCurvePlot(QWidget* parent = nullptr);
  void setAxes(const QString& xTitle, Scale x, const QString& yTitle, Scale y) override;
  void setTitle(const QString& title) override;
  void setCurves(std::vector<Curve> curves) override;
  void setHandles(std::vector<Handle> handles) override;
  void setMessage(const QString& message) override;
  int curveCount() const override { return int(curves_.size()); }
  void setRange(double x0, double x1, double y0, double y1) override;
  void fitRange() override;
  void setFitLimitsY(double y0, double y1) override;
  void range(double& x0, double& x1, double& y0, double& y1) const override;
  QPointF toWidget(double x, double y) const override;
  QPointF toData(const QPointF& widgetPos) const override;
  QSize minimumSizeHint() const override { return {300, 200}; }
  // The tick labels shown on the x (Qt::Horizontal) or y axis, in order.
  QStringList tickLabels(Qt::Orientation o) const;
  // What is drawn, for tests: the line series' points (axis coordinates, one
  // entry per unbroken run of a curve) and the legend entries shown.
  std::vector<std::vector<QPointF>> drawnLines() const;
  QStringList legendEntries() const;

 protected:
  bool eventFilter(QObject* o, QEvent* e) override;

 private:
  void rebuild();
  void rebuildHandles();
  QAbstractAxis* makeAxis(Scale s, const QString& title);
  // Log axes: the decade ticks (1-2-5 when zoomed into a decade or two).
  void updateLogTicks();
  int handleAt(const QPointF& viewPos) const;

  QChart* chart_;
  QChartView* view_;
  QAbstractAxis* ax_ = nullptr;
  QAbstractAxis* ay_ = nullptr;
  Scale sx_ = Scale::Linear, sy_ = Scale::Linear;
  std::vector<Curve> curves_;
  double fitY0_ = std::numeric_limits<double>::quiet_NaN();
  double fitY1_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<Handle> handles_;
  QScatterSeries* handleSeries_ = nullptr;
  QString message_;
  bool userRange_ = false;
  bool settingRange_ = false;
  bool updatingTicks_ = false;
  int dragging_ = -1;
};

// The label of the tick at mantissa·10^exponent on a log axis: "10⁻²",
// "10⁻¹", "1", "10", "10²"; "2·10⁻³", "5", "20" between decades.
QString logTickLabel(int mantissa, int exponent);

}  // namespace rimu::widgets
