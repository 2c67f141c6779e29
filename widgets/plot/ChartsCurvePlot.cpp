// SPDX-License-Identifier: GPL-3.0-or-later
#include "plot/ChartsCurvePlot.h"

#include <QAreaSeries>
#include <QCategoryAxis>
#include <QChart>
#include <QChartView>
#include <QFileDialog>
#include <QGraphicsLayout>
#include <QLabel>
#include <QLegendMarker>
#include <QLineSeries>
#include <QMenu>
#include <QMessageBox>
#include <QMouseEvent>
#include <QScatterSeries>
#include <QVBoxLayout>
#include <QValueAxis>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <limits>

#include "plot/PlotExport.h"

namespace rimu::widgets {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kHandleRadius_px = 9;

bool usable(double v, CurvePlot::Scale s) {
  return std::isfinite(v) && (s == CurvePlot::Scale::Linear || v > 0);
}

// Data to axis coordinates and back: a log axis works on log10 of the data.
double fwd(double v, CurvePlot::Scale s) { return s == CurvePlot::Scale::Log ? std::log10(v) : v; }
double inv(double u, CurvePlot::Scale s) {
  return s == CurvePlot::Scale::Log ? std::pow(10.0, u) : u;
}

// Both axis kinds are QValueAxis (QCategoryAxis derives from it).
void setAxisRange(QAbstractAxis* a, double lo, double hi, CurvePlot::Scale s) {
  if (auto* v = qobject_cast<QValueAxis*>(a)) v->setRange(fwd(lo, s), fwd(hi, s));
}

void axisRange(const QAbstractAxis* a, double& lo, double& hi, CurvePlot::Scale s) {
  if (auto* v = qobject_cast<const QValueAxis*>(a)) {
    lo = inv(v->min(), s);
    hi = inv(v->max(), s);
  }
}

QString superscript(int n) {
  static const QChar digits[] = {u'⁰', u'¹', u'²', u'³', u'⁴', u'⁵', u'⁶', u'⁷', u'⁸', u'⁹'};
  QString out;
  for (QChar c : QString::number(std::abs(n))) out += digits[c.digitValue()];
  return n < 0 ? QString(u'⁻') + out : out;
}

// Fits [lo, hi] with a margin: whole decades on a log axis, 5 % on a linear one.
void padded(double& lo, double& hi, CurvePlot::Scale s) {
  if (s == CurvePlot::Scale::Log) {
    lo = std::pow(10.0, std::floor(std::log10(lo)));
    hi = std::pow(10.0, std::ceil(std::log10(hi)));
    if (hi <= lo) hi = lo * 10;
    return;
  }
  const double pad = hi > lo ? (hi - lo) * 0.05 : std::max(1e-9, std::abs(hi) * 0.05 + 0.5);
  lo -= pad;
  hi += pad;
}
}  // namespace

QString logTickLabel(int mantissa, int exponent) {
  const QString m = QString::number(mantissa);
  if (exponent == 0) return m;
  if (exponent == 1) return m + QLatin1Char('0');
  const QString p = QStringLiteral("10") + superscript(exponent);
  return mantissa == 1 ? p : m + QStringLiteral("·") + p;
}

bool CurvePlot::exportTo(const QString& path, QString* error) {
  return renderWidgetTo(this, path, objectName(), error);
}

void CurvePlot::exportInteractively() {
  const QString path =
      QFileDialog::getSaveFileName(this, tr("Export plot"), objectName() + QStringLiteral(".png"),
                                   tr("PNG image (*.png);;SVG drawing (*.svg)"));
  if (path.isEmpty()) return;
  QString error;
  if (!exportTo(path, &error)) QMessageBox::warning(this, tr("Export plot"), error);
}

ChartsCurvePlot::ChartsCurvePlot(QWidget* parent) : CurvePlot(parent) {
  chart_ = new QChart;
  chart_->legend()->setAlignment(Qt::AlignRight);
  chart_->setMargins(QMargins(4, 8, 4, 4));  // room for the top tick label
  chart_->layout()->setContentsMargins(0, 0, 0, 0);
  view_ = new QChartView(chart_, this);
  view_->setRenderHint(QPainter::Antialiasing, true);
  view_->setRubberBand(QChartView::RectangleRubberBand);
  view_->viewport()->installEventFilter(this);
  view_->setToolTip(
      tr("Drag a marker to move its fit region; drag elsewhere to zoom; wheel: zoom; double click: "
         "fit; right click: export"));
  auto* lay = new QVBoxLayout(this);
  lay->setContentsMargins(0, 0, 0, 0);
  lay->addWidget(view_);
  auto* msg = new QLabel(view_);
  msg->setObjectName("message");
  msg->setAlignment(Qt::AlignCenter);
  msg->setAttribute(Qt::WA_TransparentForMouseEvents);
  msg->hide();
  view_->installEventFilter(this);
  // The log ticks thin out or fill in with the room the plot has.
  connect(chart_, &QChart::plotAreaChanged, this, [this] { updateLogTicks(); });
  setAxes(QString(), Scale::Linear, QString(), Scale::Linear);
}

QAbstractAxis* ChartsCurvePlot::makeAxis(Scale s, const QString& title) {
  QAbstractAxis* a;
  if (s == Scale::Log) {
    auto* l = new QCategoryAxis;  // over log10 of the data; ticks by updateLogTicks()
    l->setLabelsPosition(QCategoryAxis::AxisLabelsPositionOnValue);
    a = l;
  } else {
    auto* v = new QValueAxis;
    v->setTickCount(6);
    v->setLabelFormat(QStringLiteral("%.4g"));
    a = v;
  }
  a->setTitleText(title);
  a->setTruncateLabels(false);  // a tick label is read in full or not drawn
  return a;
}

void ChartsCurvePlot::updateLogTicks() {
  if (updatingTicks_) return;  // changing labels can move the plot area
  updatingTicks_ = true;
  const QRectF area = chart_->plotArea();
  for (QAbstractAxis* a : {ax_, ay_}) {
    auto* c = qobject_cast<QCategoryAxis*>(a);
    if (auto* v = qobject_cast<QValueAxis*>(a); v && !c) {
      // Linear: ticks at whole multiples of a 1-2-5 step from 0, so that 0
      // reads "0" and not "-2.776e-17" (the sum of steps from the minimum).
      const double span = v->max() - v->min();
      if (span > 0 && std::isfinite(span)) {
        const double raw = span / 5, p = std::pow(10.0, std::floor(std::log10(raw))), m = raw / p;
        const double step = (m < 1.5 ? 1 : m < 3 ? 2 : m < 7 ? 5 : 10) * p;
        v->setTickAnchor(0);
        v->setTickInterval(step);
        v->setTickType(QValueAxis::TicksDynamic);
      }
      continue;
    }
    if (!c) continue;
    const bool horizontal = a == ax_;
    const double lo = c->min(), hi = c->max();
    if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) continue;
    // Room per decade in pixels, and what one label needs.
    const double px = (horizontal ? area.width() : area.height()) / (hi - lo);
    const QFontMetricsF fm(c->labelsFont());
    const double need = horizontal ? fm.horizontalAdvance(QStringLiteral("10⁻⁰⁰")) + 6
                                   : fm.height() * 1.4;
    const double need125 = horizontal ? fm.horizontalAdvance(QStringLiteral("5·10⁻⁰⁰")) + 6 : need;
    // Decades (every k-th if crowded), or 1-2-5 when zoomed into few decades
    // (the closest of those ticks are log10(2) of a decade apart).
    std::vector<std::pair<double, QString>> ticks;
    const int n0 = int(std::floor(lo)) - 1, n1 = int(std::ceil(hi)) + 1;
    if (px * std::log10(2.0) >= need125 && hi - lo < 2.5) {
      for (int n = n0; n <= n1; ++n)
        for (int m : {1, 2, 5}) ticks.push_back({n + std::log10(double(m)), logTickLabel(m, n)});
    } else {
      const int k = int(std::clamp(std::ceil(need / std::max(px, 1e-3)), 1.0, 1000.0));
      for (int n = n0; n <= n1; ++n)
        if (((n % k) + k) % k == 0) ticks.push_back({double(n), logTickLabel(1, n)});
    }
    // Only ticks inside the range get a category: Qt Charts draws one outside
    // at the axis' end, over the last label. The first category starts below.
    const double eps = (hi - lo) * 1e-9;
    std::erase_if(ticks, [&](const auto& t) { return t.first < lo - eps || t.first > hi + eps; });
    QStringList labels;
    for (const auto& t : ticks) labels << t.second;
    if (c->categoriesLabels() == labels) continue;
    const bool wasSetting = settingRange_;
    settingRange_ = true;
    for (const QString& l : c->categoriesLabels()) c->remove(l);
    c->setStartValue(ticks.empty() ? lo - 1 : std::min(lo, ticks.front().first) - 1e-6);
    for (const auto& t : ticks) c->append(t.second, t.first);
    c->setRange(lo, hi);
    settingRange_ = wasSetting;
  }
  updatingTicks_ = false;
}

QStringList ChartsCurvePlot::tickLabels(Qt::Orientation o) const {
  QAbstractAxis* a = o == Qt::Horizontal ? ax_ : ay_;
  QStringList out;
  if (auto* c = qobject_cast<QCategoryAxis*>(a)) {
    for (const QString& l : c->categoriesLabels()) {
      const double v = c->endValue(l);
      if (v >= c->min() - 1e-9 && v <= c->max() + 1e-9) out << l;
    }
  } else if (auto* v = qobject_cast<QValueAxis*>(a)) {
    const int n = v->tickCount();
    for (int i = 0; i < n; ++i)
      out << QString::number(v->min() + (v->max() - v->min()) * i / std::max(1, n - 1), 'g', 4);
  }
  return out;
}

void ChartsCurvePlot::setAxes(const QString& xTitle, Scale x, const QString& yTitle, Scale y) {
  if (ax_ && ay_ && x == sx_ && y == sy_) {  // titles only: the user's zoom stays
    ax_->setTitleText(xTitle);
    ay_->setTitleText(yTitle);
    return;
  }
  chart_->removeAllSeries();
  handleSeries_ = nullptr;
  if (ax_) {
    chart_->removeAxis(ax_);
    delete ax_;
  }
  if (ay_) {
    chart_->removeAxis(ay_);
    delete ay_;
  }
  sx_ = x;
  sy_ = y;
  ax_ = makeAxis(x, xTitle);
  ay_ = makeAxis(y, yTitle);
  chart_->addAxis(ax_, Qt::AlignBottom);
  chart_->addAxis(ay_, Qt::AlignLeft);
  for (QAbstractAxis* a : {ax_, ay_}) {
    auto mark = [this] {
      if (!settingRange_) userRange_ = true;
      updateLogTicks();
    };
    if (auto* v = qobject_cast<QValueAxis*>(a)) connect(v, &QValueAxis::rangeChanged, this, mark);
  }
  userRange_ = false;
  rebuild();
}

void ChartsCurvePlot::setTitle(const QString& title) { chart_->setTitle(title); }

void ChartsCurvePlot::setMessage(const QString& message) {
  auto* msg = view_->findChild<QLabel*>("message");
  msg->setText(message);
  msg->setGeometry(view_->rect());
  msg->setVisible(!message.isEmpty());
}

void ChartsCurvePlot::setCurves(std::vector<Curve> curves) {
  curves_ = std::move(curves);
  rebuild();
}

void ChartsCurvePlot::setHandles(std::vector<Handle> handles) {
  handles_ = std::move(handles);
  rebuildHandles();
}

void ChartsCurvePlot::rebuild() {
  // Attaching series moves the axes by themselves: not the user's doing.
  double x0, x1, y0, y1;
  range(x0, x1, y0, y1);
  const bool keep = userRange_;
  settingRange_ = true;
  chart_->removeAllSeries();
  handleSeries_ = nullptr;
  for (const Curve& c : curves_) {
    const size_t n = std::min(c.x.size(), c.y.size());
    if (c.lo.size() == n && c.hi.size() == n && n > 0) {
      auto* upper = new QLineSeries;
      auto* lower = new QLineSeries;
      for (size_t i = 0; i < n; ++i)
        if (usable(c.x[i], sx_) && usable(c.lo[i], sy_) && usable(c.hi[i], sy_)) {
          upper->append(fwd(c.x[i], sx_), fwd(c.hi[i], sy_));
          lower->append(fwd(c.x[i], sx_), fwd(c.lo[i], sy_));
        }
      auto* band = new QAreaSeries(upper, lower);
      upper->setParent(band);
      lower->setParent(band);
      QColor fill = c.color;
      fill.setAlpha(45);
      band->setBrush(fill);
      band->setPen(Qt::NoPen);
      band->setName(c.name + tr(" (interval)"));
      chart_->addSeries(band);
      band->attachAxis(ax_);
      band->attachAxis(ay_);
    }
    QPen pen(c.color);
    pen.setWidthF(1.6);
    if (c.dashed) pen.setStyle(Qt::DashLine);
    // A NaN in x or y breaks the curve (a gap, a heading wrap): each run of
    // points between breaks is its own line series, the first one carrying
    // the legend entry. A point a log axis cannot show is skipped, not a break.
    bool first = true;
    QList<QPointF> pts;
    pts.reserve(qsizetype(n));
    auto flush = [&] {
      if (pts.isEmpty() && !first) return;
      auto* line = new QLineSeries;
      line->setName(c.name);
      line->setPen(pen);
      line->setProperty("rimu_continuation", !first);
      line->replace(pts);
      chart_->addSeries(line);
      line->attachAxis(ax_);
      line->attachAxis(ay_);
      first = false;
      pts.clear();
    };
    for (size_t i = 0; i < n; ++i) {
      if (std::isnan(c.x[i]) || std::isnan(c.y[i])) {
        if (!pts.isEmpty()) flush();
        continue;
      }
      if (usable(c.x[i], sx_) && usable(c.y[i], sy_))
        pts.append({fwd(c.x[i], sx_), fwd(c.y[i], sy_)});
    }
    flush();
  }
  // Only the curves go into the legend, each once.
  const auto markers = chart_->legend()->markers();
  for (QLegendMarker* m : markers) {
    auto* s = qobject_cast<QLineSeries*>(m->series());
    bool show = s != nullptr && !s->property("rimu_continuation").toBool();
    if (show)
      for (const Curve& c : curves_)
        if (c.name == s->name()) show = c.legend;
    m->setVisible(show);
  }
  rebuildHandles();
  settingRange_ = false;
  if (keep)
    setRange(x0, x1, y0, y1);
  else
    fitRange();
}

void ChartsCurvePlot::rebuildHandles() {
  const bool wasSetting = settingRange_;
  settingRange_ = true;
  if (!handleSeries_) {
    handleSeries_ = new QScatterSeries;
    handleSeries_->setName(tr("markers"));
    handleSeries_->setMarkerSize(2 * kHandleRadius_px - 4);
    handleSeries_->setBorderColor(Qt::black);
    chart_->addSeries(handleSeries_);
    handleSeries_->attachAxis(ax_);
    handleSeries_->attachAxis(ay_);
    for (QLegendMarker* m : chart_->legend()->markers(handleSeries_)) m->setVisible(false);
  }
  QList<QPointF> pts;
  for (const Handle& h : handles_)
    if (usable(h.x, sx_) && usable(h.y, sy_)) pts.append({fwd(h.x, sx_), fwd(h.y, sy_)});
  handleSeries_->replace(pts);
  handleSeries_->setColor(handles_.empty() ? Qt::black : handles_.front().color);
  settingRange_ = wasSetting;
}

void ChartsCurvePlot::setFitLimitsY(double y0, double y1) {
  fitY0_ = y0;
  fitY1_ = y1;
  if (!userRange_) fitRange();
}

std::vector<std::vector<QPointF>> ChartsCurvePlot::drawnLines() const {
  std::vector<std::vector<QPointF>> out;
  for (QAbstractSeries* a : chart_->series()) {
    auto* s = qobject_cast<QLineSeries*>(a);
    if (!s || a == handleSeries_) continue;
    const QList<QPointF> p = s->points();
    out.emplace_back(p.begin(), p.end());
  }
  return out;
}

QStringList ChartsCurvePlot::legendEntries() const {
  QStringList out;
  for (QLegendMarker* m : chart_->legend()->markers())
    if (m->isVisible()) out << m->label();
  return out;
}

void ChartsCurvePlot::fitRange() {
  double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
  for (const Curve& c : curves_)
    for (size_t i = 0; i < std::min(c.x.size(), c.y.size()); ++i) {
      if (!usable(c.x[i], sx_) || !usable(c.y[i], sy_)) continue;
      x0 = std::min(x0, c.x[i]);
      x1 = std::max(x1, c.x[i]);
      const double lo = c.lo.size() > i && usable(c.lo[i], sy_) ? c.lo[i] : c.y[i];
      const double hi = c.hi.size() > i && usable(c.hi[i], sy_) ? c.hi[i] : c.y[i];
      // Guides (the curves left out of the legend: slope lines, bands) do
      // not set the range; every listed curve does, dashed or not (the
      // attitude view's dashed AHRS trace must not fall off its plot).
      if (c.legend) {
        y0 = std::min(y0, lo);
        y1 = std::max(y1, hi);
      }
    }
  if (!(x1 >= x0)) {
    x0 = sx_ == Scale::Log ? 0.01 : 0;
    x1 = sx_ == Scale::Log ? 1000 : 1;
  }
  if (!(y1 >= y0)) {
    y0 = sy_ == Scale::Log ? 1e-5 : 0;
    y1 = sy_ == Scale::Log ? 1 : 1;
  }
  padded(x0, x1, sx_);
  padded(y0, y1, sy_);
  const bool fixedY = std::isfinite(fitY0_) && std::isfinite(fitY1_);
  if (fixedY) y0 = fitY0_, y1 = fitY1_;
  settingRange_ = true;
  setAxisRange(ax_, x0, x1, sx_);
  setAxisRange(ay_, y0, y1, sy_);
  // Linear axes on round numbers (1, 2, 5 steps) rather than on the data's ends.
  for (QAbstractAxis* a : {ax_, ay_})
    if (auto* v = qobject_cast<QValueAxis*>(a);
        v && !qobject_cast<QCategoryAxis*>(a) && !(a == ay_ && fixedY))
      v->applyNiceNumbers();
  settingRange_ = false;
  userRange_ = false;
  updateLogTicks();
}

void ChartsCurvePlot::setRange(double x0, double x1, double y0, double y1) {
  settingRange_ = true;
  setAxisRange(ax_, x0, x1, sx_);
  setAxisRange(ay_, y0, y1, sy_);
  settingRange_ = false;
  userRange_ = true;
  updateLogTicks();
}

void ChartsCurvePlot::range(double& x0, double& x1, double& y0, double& y1) const {
  axisRange(ax_, x0, x1, sx_);
  axisRange(ay_, y0, y1, sy_);
}

QPointF ChartsCurvePlot::toWidget(double x, double y) const {
  const QPointF scene =
      chart_->mapToScene(chart_->mapToPosition({fwd(x, sx_), fwd(y, sy_)}, handleSeries_));
  return view_->viewport()->mapTo(this, view_->mapFromScene(scene));
}

QPointF ChartsCurvePlot::toData(const QPointF& widgetPos) const {
  const QPoint vp = view_->viewport()->mapFrom(this, widgetPos.toPoint());
  const QPointF u = chart_->mapToValue(chart_->mapFromScene(view_->mapToScene(vp)), handleSeries_);
  return {inv(u.x(), sx_), inv(u.y(), sy_)};
}

int ChartsCurvePlot::handleAt(const QPointF& viewPos) const {
  const QPointF w = view_->viewport()->mapTo(this, viewPos.toPoint());
  int best = -1;
  double bestD = kHandleRadius_px;
  for (size_t i = 0; i < handles_.size(); ++i) {
    if (!usable(handles_[i].x, sx_) || !usable(handles_[i].y, sy_)) continue;
    const QPointF d = toWidget(handles_[i].x, handles_[i].y) - w;
    const double dist = std::hypot(d.x(), d.y());
    if (dist <= bestD) {
      bestD = dist;
      best = int(i);
    }
  }
  return best;
}

bool ChartsCurvePlot::eventFilter(QObject* o, QEvent* e) {
  if (o == view_ && e->type() == QEvent::Resize) {
    if (auto* msg = view_->findChild<QLabel*>("message")) msg->setGeometry(view_->rect());
    return false;
  }
  if (o != view_->viewport()) return false;
  switch (e->type()) {
    case QEvent::MouseButtonPress: {
      auto* m = static_cast<QMouseEvent*>(e);
      if (m->button() == Qt::RightButton) return true;  // the menu comes on release
      if (m->button() == Qt::LeftButton) {
        dragging_ = handleAt(m->position());
        if (dragging_ >= 0) return true;
      }
      return false;
    }
    case QEvent::MouseMove: {
      if (dragging_ < 0) return false;
      auto* m = static_cast<QMouseEvent*>(e);
      const QPointF d = toData(view_->viewport()->mapTo(this, m->position().toPoint()));
      Handle& h = handles_[size_t(dragging_)];
      h.x = d.x();
      h.y = d.y();
      rebuildHandles();
      emit handleMoved(h.id, h.x, h.y);
      return true;
    }
    case QEvent::MouseButtonRelease: {
      auto* m = static_cast<QMouseEvent*>(e);
      if (m->button() == Qt::RightButton) {
        QMenu menu(this);
        menu.addAction(tr("Export as PNG or SVG…"), this, &CurvePlot::exportInteractively);
        menu.addAction(tr("Fit to data"), this, &ChartsCurvePlot::fitRange);
        menu.exec(m->globalPosition().toPoint());
        return true;
      }
      if (dragging_ >= 0) {
        const Handle h = handles_[size_t(dragging_)];
        dragging_ = -1;
        emit handleReleased(h.id, h.x, h.y);
        return true;
      }
      return false;
    }
    case QEvent::MouseButtonDblClick:
      fitRange();
      return true;
    case QEvent::Wheel: {
      auto* w = static_cast<QWheelEvent*>(e);
      const double steps = w->angleDelta().y() / 120.0;
      if (steps == 0) return true;
      const double f = std::pow(0.8, steps);
      const QPointF c = toData(view_->viewport()->mapTo(this, w->position().toPoint()));
      double x0, x1, y0, y1;
      range(x0, x1, y0, y1);
      auto zoom = [f](double& lo, double& hi, double at, Scale s) {
        if (s == Scale::Log) {
          const double l = std::log10(at);
          lo = std::pow(10.0, l - (l - std::log10(lo)) * f);
          hi = std::pow(10.0, l + (std::log10(hi) - l) * f);
        } else {
          lo = at - (at - lo) * f;
          hi = at + (hi - at) * f;
        }
      };
      if (usable(c.x(), sx_) && usable(c.y(), sy_)) {
        zoom(x0, x1, c.x(), sx_);
        zoom(y0, y1, c.y(), sy_);
        setRange(x0, x1, y0, y1);
      }
      return true;
    }
    default:
      return false;
  }
}

}  // namespace rimu::widgets
